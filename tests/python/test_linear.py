"""Linear models from the wheel: usable directly with python-control (its poles are
tailsit's eigenvalues, its LQR gain is tailsit's), the stability grid, the summary."""
import numpy as np
import pytest

import tailsit

control = pytest.importorskip("control")


@pytest.fixture(scope="module")
def vehicle():
    return tailsit.Vehicle.reference("none")


@pytest.mark.parametrize("v", [0.0, 8.0, 16.0])
def test_python_control_poles_are_tailsits_eigenvalues(vehicle, v):
    d = tailsit.linearize(vehicle, v, 0.0)
    a, b = d["a"], d["b"]
    assert a.shape == (6, 6) and b.shape == (6, 2)
    assert d["states"] == ["u_m_s", "w_m_s", "theta_rad", "q_rad_s", "h_m", "omega_rad_s"]
    sys = control.ss(a, b, np.eye(6), np.zeros((6, 2)))
    poles = np.sort_complex(np.asarray(control.poles(sys)))
    ours = np.sort_complex(d["eigenvalues"])
    scale = np.abs(ours).max()
    # matched pole by pole (nearest), to round-off of the eigen-solvers
    for p in poles:
        assert np.min(np.abs(ours - p)) < 1e-9 * scale, (p, ours)
    # every mode's eigenvalue is one of them
    for m in d["modes"]:
        lam = complex(m["real_1_s"], m["imag_rad_s"])
        assert np.min(np.abs(poles - lam)) < 1e-9 * scale


def test_lqr_gain_matches_python_control(vehicle):
    d = tailsit.linearize(vehicle, 0.0, 0.0)
    w = d["lqr_weights"]
    q = np.diag(1.0 / np.asarray(w["state_max"]) ** 2)
    r = np.diag(1.0 / np.asarray(w["input_max"]) ** 2)
    k, _, e = control.lqr(d["a"], d["b"], q, r)
    np.testing.assert_allclose(d["lqr_k"], k, rtol=1e-6, atol=1e-9 * np.abs(k).max())
    assert np.all(np.real(e) < 0)


def test_hover_unstable_and_reduced_model(vehicle):
    d = tailsit.linearize(vehicle, 0.0)
    kinds = {m["kind"] for m in d["modes"]}
    assert "hover_pitch_divergence" in kinds and "motor_lag" in kinds
    r = tailsit.linearize(vehicle, 0.0, reduced=True)
    assert r["a"].shape == (5, 5) and "omega_rad_s" not in r["states"]
    assert d["controllability"]["rank"] == 6


def test_stability_grid_columns(vehicle):
    g = tailsit.stability_grid(vehicle, v_step=4.0, gamma_step=30.0)
    n = len(g["airspeed_m_s"])
    assert n == 6 * 7
    assert all(len(g[k]) == n for k in g)
    lin = np.isfinite(g["max_real_1_s"])
    assert np.array_equal(lin, g["feasible"])
    hover = (g["airspeed_m_s"] == 0.0) & g["feasible"]
    assert hover.any() and np.all(g["max_real_1_s"][hover] > 0)


def test_summary_and_errors(vehicle):
    s = vehicle.summary()
    assert abs(s["aspect_ratio"] - 4.0) < 1e-12
    assert s["hover_throttle_v"] > 4.0
    assert any(m["kind"] == "short_period" for m in s["cruise_modes"])
    with pytest.raises(tailsit.InputError):
        tailsit.linearize(vehicle, float("nan"))
    with pytest.raises(tailsit.SolverError):
        tailsit.linearize(vehicle, 20.0, -80.0)
