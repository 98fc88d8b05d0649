"""Closed-loop flight from the wheel: the same flight as the library's, the Monte
Carlo summary, the wind limits, and bad input."""
import numpy as np
import pytest

import tailsit


@pytest.fixture(scope="module")
def vehicle():
    return tailsit.Vehicle.reference("none")


def test_hover_hold_and_outbound_ramp(vehicle):
    h = tailsit.fly(vehicle, "hover", duration_s=5.0)
    assert h["success"], h["failures"]
    assert np.max(np.abs(h["h_m"])) < 0.01
    r = tailsit.fly(vehicle, "outbound", speed_m_s=16.0)
    assert r["success"], r["failures"]
    assert abs(r["airspeed_m_s"][-1] - 16.0) < 1.0
    assert len(r["time_s"]) == len(r["theta_rad_ref"]) == len(r["wind_x_m_s"])


def test_hover_holds_altitude_in_an_updraft(vehicle):
    # a steady 1 m/s updraft: at first the vehicle rises with the air (ground climb rate
    # = air-relative + 1 m/s); the altitude hold then sinks it through the air at 1 m/s
    r = tailsit.fly(vehicle, "hover", duration_s=20.0, up_m_s=1.0)
    assert abs(r["ground_vup_m_s"][0] - 1.0) < 1e-9
    th, u, w = r["theta_rad"][-1], r["u_m_s"][-1], r["w_m_s"][-1]
    air_climb = u * np.sin(th) - w * np.cos(th)
    assert abs(air_climb + 1.0) < 0.05, air_climb
    assert abs(r["ground_vup_m_s"][-1]) < 0.05
    # no integral action: a steady offset (1.5 m per m/s of updraft), inside the
    # verdict's 2 m
    assert 1.0 < r["h_m"][-1] < 2.0


def test_monte_carlo_summary_is_reproducible(vehicle):
    a = tailsit.fly(vehicle, "outbound", turbulence="light", duration_s=3.0, runs=4, seed=5)
    b = tailsit.fly(vehicle, "outbound", turbulence="light", duration_s=3.0, runs=4, seed=5)
    assert a == b
    assert a["runs"] == 4 and len(a["per_run"]) == 4


def test_wind_limits(vehicle):
    lim = tailsit.wind_limits(vehicle, [0.0, 2.0], max_wind_m_s=10.0, step_m_s=1.0)
    assert [l["descent_rate_m_s"] for l in lim] == [0.0, 2.0]
    assert len(lim[0]["points"]) == 11
    assert lim[0]["points"][0]["feasible"]


def test_bad_input(vehicle):
    with pytest.raises(tailsit.InputError):
        tailsit.fly(vehicle, "sideways")
    with pytest.raises(tailsit.InputError):
        tailsit.fly(vehicle, turbulence="hurricane")
    with pytest.raises(tailsit.InputError):
        tailsit.fly(vehicle, speed_m_s=float("nan"))
    with pytest.raises(tailsit.InputError):
        tailsit.wind_limits(vehicle, [-1.0])
