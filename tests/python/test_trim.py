"""The wheel's trim grid agrees with the CLI's CSV for the same input."""
import csv
import subprocess

import numpy as np

import tailsit


def test_trim_grid_matches_cli_csv(cli, tmp_path):
    out = tmp_path / "grid.csv"
    subprocess.run([cli, "trim", "--hld", "slats", "--v-step", "2", "--gamma-step", "10", "--csv", str(out)], check=True, capture_output=True)
    with open(out) as f:
        rows = list(csv.DictReader(f))
    g = tailsit.trim_grid(tailsit.Vehicle.reference("slats"), v_step=2.0, gamma_step=10.0)
    assert set(g.keys()) == set(rows[0].keys())
    assert all(len(v) == len(rows) for v in g.values())
    for k in ["airspeed_m_s", "gamma_deg", "theta_deg", "throttle_v", "elevator_deg", "margin_immersed_wing_stall_deg"]:
        cli_vals = np.array([float(r[k]) if r[k] != "" else np.nan for r in rows])
        assert np.allclose(cli_vals, g[k], equal_nan=True, rtol=0, atol=1e-12), k
    assert [r["status"] for r in rows] == list(g["status"])


def test_envelope_lines_and_point():
    v = tailsit.Vehicle.reference("none")
    e = tailsit.trim_envelope(v, v_step=1.0, gamma_step=2.0)
    n = len(e["airspeed_m_s"])
    assert len(e["gamma_min_deg"]) == n and len(e["level_feasible"]) == n
    # the clean stall band (Fig. 2's "about 4 to 8 m/s"; 5.75..6.75 m/s on the 0.25 m/s
    # grid): level flight infeasible somewhere, and only, inside 4..8 m/s
    band = [s for s, ok in zip(e["airspeed_m_s"], e["level_feasible"]) if not ok]
    assert band and 4.0 <= min(band) and max(band) <= 8.0
    assert len(e["line_immersed_wing_stall"]) > 0
    p = tailsit.trim_point(v, 6.0, 0.0)
    assert p["status"] == "converged" and p["feasible"] == 0.0


def test_trim_residual_vanishes_at_the_trim():
    v = tailsit.Vehicle.reference("none")
    for speed in (0.0, 12.0):
        p = tailsit.trim_point(v, speed, 0.0)
        first = np.radians(p["theta_deg"] if speed == 0.0 else p["alpha_deg"])
        z = np.array([first, p["omega_rad_s"], np.radians(p["elevator_deg"]), p["throttle_v"]])
        r = tailsit.trim_residual(v, speed, 0.0, z)
        assert r.shape == (4,) and np.max(np.abs(r)) <= 1e-8
        z[3] += 0.5
        assert np.max(np.abs(tailsit.trim_residual(v, speed, 0.0, z))) > 1e-3
