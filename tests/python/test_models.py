"""Vectorised model calls agree with scalar ones; basic physics through the wheel."""
import numpy as np
import pytest

import tailsit


@pytest.fixture(scope="module")
def vehicle():
    return tailsit.Vehicle.reference("none")


def test_vectorised_forces_equal_scalar_calls(vehicle):
    rng = np.random.default_rng(1)
    n = 25
    states = np.column_stack([
        rng.uniform(0, 16, n), rng.uniform(-3, 3, n), rng.uniform(0, 1.5, n), rng.uniform(-0.5, 0.5, n),
        np.zeros(n), np.zeros(n), rng.uniform(400, 800, n),
    ])
    controls = np.column_stack([rng.uniform(-0.3, 0.3, n), rng.uniform(4, 9.5, n)])
    many = vehicle.forces(states, controls)
    for i in range(n):
        one = vehicle.forces(states[i:i + 1], controls[i:i + 1])
        for k, v in many.items():
            assert v[i] == one[k][0], k
    xd = vehicle.derivative(states, controls)
    assert xd.shape == (n, 7)
    for i in range(n):
        assert np.array_equal(xd[i], vehicle.derivative(states[i:i + 1], controls[i:i + 1])[0])


def test_propeller_metamodel_close_to_bemt_and_motor_physics(vehicle):
    om = np.linspace(400, 900, 11)
    up = np.linspace(0, 15, 11)
    wp = np.linspace(0, 8, 11)
    meta = vehicle.propeller(om, up, wp, model="metamodel")
    bemt = vehicle.propeller(om, up, wp, model="bemt")
    assert np.max(np.abs(meta["thrust_n"] - bemt["thrust_n"])) < 0.6
    scalar = [vehicle.propeller(om[i:i + 1], up[i:i + 1], wp[i:i + 1], model="bemt")["thrust_n"][0] for i in range(11)]
    assert np.array_equal(np.array(scalar), bemt["thrust_n"])
    assert meta["in_model_range"].dtype == bool and meta["in_model_range"].all()
    assert bemt["in_model_range"].all()
    # outside the training box (250..1000 rad/s, U_p -5..24 m/s, |W_p| <= 22 m/s) the
    # network's outputs are those of the box's face: flagged, not silently passed on
    out_om = np.array([100.0, 5000.0, 500.0, 500.0, 500.0])
    out_up = np.array([0.0, 0.0, -20.0, 30.0, 0.0])
    out_wp = np.array([0.0, 0.0, 0.0, 0.0, 40.0])
    out = vehicle.propeller(out_om, out_up, out_wp)
    assert not out["in_model_range"].any()
    face = vehicle.propeller(np.array([250.0, 1000.0]), np.array([0.0, 0.0]), np.array([0.0, 0.0]))
    assert np.array_equal(out["thrust_n"][:2], face["thrust_n"])
    assert face["in_model_range"].all()
    # the direct BEMT describes any turning propeller, not a stopped or reversed one
    d = vehicle.propeller(np.array([-100.0, 0.0, 5000.0]), np.zeros(3), np.zeros(3), model="bemt")
    assert d["in_model_range"].tolist() == [False, False, True]
    kt = 60 / (2 * np.pi) / 985.0
    m = vehicle.motor(np.array([9.5]), np.array([9.5 / kt]))
    assert abs(m["torque_nm"][0]) < 1e-12


def test_naca0012_table_is_symmetric(vehicle_dir):
    a = np.linspace(-180, 180, 721)
    c = tailsit.airfoil_coefficients(vehicle_dir / "airfoils/naca0012_re150k.csv", a)
    assert np.allclose(c["cl"], -c["cl"][::-1], atol=1e-9)
    assert np.allclose(c["cd"], c["cd"][::-1], atol=1e-9)


def test_vehicle_parameters_can_be_read_and_changed(vehicle):
    text = vehicle.spec_toml()
    assert "mass_kg = 2.0" in text
    heavier = vehicle.with_spec_toml(text.replace("mass_kg = 2.0", "mass_kg = 2.2"))
    assert heavier.mass_kg == 2.2
    a = tailsit.trim_point(vehicle, 0.0)
    b = tailsit.trim_point(heavier, 0.0)
    assert b["throttle_v"] > a["throttle_v"]


def test_jacobian_is_exact_vectorised_and_matches_differences():
    # A, B from the model's dual numbers against central differences of `derivative`
    # (the metamodel's rounding noise, ~4e-13 relative, limits the differences to
    # about 1e-6 of a row; see crates/dynamics/tests/derivatives.rs)
    v = tailsit.Vehicle.reference("slats")
    xs = np.array([
        [0.3, 0.1, 1.4, 0.0, 0.0, 0.0, 540.0],
        [6.0, 2.5, 0.5, 0.1, 0.0, 0.0, 600.0],
        [16.0, 0.8, 0.05, 0.0, 0.0, 0.0, 520.0],
    ])
    us = np.array([[0.03, 5.9], [0.1, 6.5], [0.15, 5.2]])
    a, b = v.jacobian(xs, us)
    assert a.shape == (3, 7, 7) and b.shape == (3, 7, 2)
    for k in range(3):
        z = np.concatenate([xs[k], us[k]])
        for j in range(9):
            h = 1e-5 * max(1.0, abs(z[j]))
            zp, zm = z.copy(), z.copy()
            zp[j] += h
            zm[j] -= h
            fd = (v.derivative(zp[None, :7], zp[None, 7:])[0] - v.derivative(zm[None, :7], zm[None, 7:])[0]) / (2 * h)
            exact = a[k][:, j] if j < 7 else b[k][:, j - 7]
            scale = np.maximum(np.abs(np.concatenate([a[k], b[k]], axis=1)).max(axis=1), 1e-9)
            assert np.all(np.abs(fd - exact) <= 1e-5 * scale), (k, j, fd, exact)
    # theta' = Q and X' = U cos(theta) + W sin(theta): rows known in closed form
    assert np.array_equal(a[:, 2, :], np.tile(np.eye(7)[3], (3, 1)))
    th = xs[:, 2]
    np.testing.assert_allclose(a[:, 4, 0], np.cos(th), rtol=0, atol=1e-15)
    np.testing.assert_allclose(a[:, 4, 1], np.sin(th), rtol=0, atol=1e-15)
    # empty input gives empty arrays of the right shape
    a0, b0 = v.jacobian(np.zeros((0, 7)), np.zeros((0, 2)))
    assert a0.shape == (0, 7, 7) and b0.shape == (0, 7, 2)


def test_model_sets_move_the_tail_out_of_the_skewed_slipstream(vehicle):
    assert vehicle.models == "paper"
    val = vehicle.with_models("validated")
    assert val.models == "validated" and val.hld == vehicle.hld
    a = np.radians([0.0, 45.0])
    states = np.column_stack(
        [8 * np.cos(a), 8 * np.sin(a), a, 0 * a, 0 * a, 0 * a, 650 + 0 * a]
    )
    controls = np.tile([0.0, 7.0], (2, 1))
    fp = vehicle.forces(states, controls)
    fv = val.forces(states, controls)
    # immersed at zero incidence in both (the share differs by the tube's contraction:
    # tip loss changes the induced velocity); at 45 deg the skewed stream has left it
    assert fv["tail_immersed_fraction"][0] > 0.5 and fp["tail_immersed_fraction"][0] > 0.5
    assert fv["tail_immersed_fraction"][0] == pytest.approx(fp["tail_immersed_fraction"][0], rel=0.05)
    assert fp["tail_immersed_fraction"][1] > 0.5
    assert fv["tail_immersed_fraction"][1] < 1e-9
    with pytest.raises(tailsit.InputError, match="paper or validated"):
        vehicle.with_models("exact")


def test_tabulated_bemt_is_closer_to_the_bemt_than_the_network(vehicle):
    # "metamodel" evaluates the vehicle's surrogate: the RBF network, or with
    # with_propeller_model("bemt_table") the tabulated BEMT
    table = vehicle.with_propeller_model("bemt_table")
    om = np.linspace(300, 950, 41)
    up = np.linspace(-3, 20, 41)
    wp = np.linspace(-10, 10, 41)
    bemt = vehicle.propeller(om, up, wp, model="bemt")["thrust_n"]
    net = vehicle.propeller(om, up, wp, model="metamodel")["thrust_n"]
    tab = table.propeller(om, up, wp, model="metamodel")["thrust_n"]
    scale = np.max(np.abs(bemt))
    assert np.max(np.abs(tab - bemt)) <= 0.01 * scale
    assert np.max(np.abs(tab - bemt)) < np.max(np.abs(net - bemt))
    with pytest.raises(tailsit.InputError, match="bemt_table"):
        vehicle.with_propeller_model("bemt_tabel")
