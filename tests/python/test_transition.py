"""The transition NLP object: derivatives against finite differences, and scipy's
SLSQP reaching the built-in SQP's optimum on a coarse outbound transition."""
import numpy as np
import pytest

import tailsit

scipy_optimize = pytest.importorskip("scipy.optimize")


@pytest.fixture(scope="module")
def nlp():
    return tailsit.TransitionNlp(tailsit.Vehicle.reference("none"), "outbound", "fastest", nodes=10)


def test_gradient_and_jacobian_match_finite_differences(nlp):
    x = nlp.initial_guess() + 1e-3
    g = nlp.gradient(x)
    rows, cols = nlp.jacobian_structure()
    vals = nlp.jacobian_values(x)
    jac = np.zeros((nlp.m_eq + nlp.m_ineq, nlp.n))
    np.add.at(jac, (rows, cols), vals)
    h = 1e-6
    worst_g, worst_j = 0.0, 0.0
    for j in range(nlp.n):
        xp, xm = x.copy(), x.copy()
        xp[j] += h
        xm[j] -= h
        worst_g = max(worst_g, abs(g[j] - (nlp.objective(xp) - nlp.objective(xm)) / (2 * h)))
        ep, ip = nlp.constraints(xp)
        em, im = nlp.constraints(xm)
        col = np.concatenate([ep - em, ip - im]) / (2 * h)
        worst_j = max(worst_j, np.max(np.abs(col - jac[:, j]) / (1 + np.abs(col))))
    assert worst_g < 1e-6
    assert worst_j < 1e-3


def test_slsqp_confirms_the_builtin_sqp_optimum(nlp):
    builtin = tailsit.transition(tailsit.Vehicle.reference("none"), "outbound", "fastest", nodes=10)
    assert builtin["status"] == "optimal"
    rows, cols = nlp.jacobian_structure()
    me = nlp.m_eq

    def jac(x):
        m = np.zeros((nlp.m_eq + nlp.m_ineq, nlp.n))
        np.add.at(m, (rows, cols), nlp.jacobian_values(x))
        return m

    lo, hi = nlp.bounds()
    cons = [
        {"type": "eq", "fun": lambda x: nlp.constraints(x)[0], "jac": lambda x: jac(x)[:me]},
        {"type": "ineq", "fun": lambda x: nlp.constraints(x)[1], "jac": lambda x: jac(x)[me:]},
    ]
    opts = {"maxiter": 500, "ftol": 1e-10}
    # from the same initial guess: SLSQP finds a local optimum no better than ours
    # (the problem is non-convex; measured: SLSQP 1.89 s, built-in 1.53 s)
    r0 = scipy_optimize.minimize(nlp.objective, nlp.initial_guess(), jac=nlp.gradient, bounds=list(zip(lo, hi)), constraints=cons, method="SLSQP", options=opts)
    print(f"SLSQP from the guess: success {r0.success}, {r0.nit} iterations, t_f {nlp.t_f(r0.x):.4f} s; built-in SQP t_f {builtin['t_f_s']:.4f} s")
    assert nlp.t_f(r0.x) >= builtin["t_f_s"] * (1 - 1e-3)
    # started next to the built-in optimum, SLSQP stays there: the same NLP, the same KKT point
    x1 = np.clip(builtin["x"] + 1e-4, lo, hi)
    r1 = scipy_optimize.minimize(nlp.objective, x1, jac=nlp.gradient, bounds=list(zip(lo, hi)), constraints=cons, method="SLSQP", options=opts)
    print(f"SLSQP from the built-in optimum (+1e-4): success {r1.success}, {r1.nit} iterations, t_f {nlp.t_f(r1.x):.5f} s")
    assert r1.success
    assert abs(nlp.t_f(r1.x) - builtin["t_f_s"]) < 1e-3 * builtin["t_f_s"]


def test_wheel_transition_matches_cli_csv(cli, tmp_path):
    import csv
    import subprocess

    out = tmp_path / "t.csv"
    subprocess.run([cli, "transition", "--direction", "outbound", "--nodes", "10", "--csv", str(out)], check=True, capture_output=True)
    with open(out) as f:
        rows = list(csv.DictReader(f))
    r = tailsit.transition(tailsit.Vehicle.reference("none"), "outbound", "fastest", nodes=10)
    assert len(rows) == len(r["time_s"]) == 11
    for k_cli, k_py, scale in [("time_s", "time_s", 1.0), ("h_m", "h_m", 1.0), ("x_m", "x_m", 1.0), ("throttle_v", "throttle_v", 1.0), ("theta_deg", "theta_rad", np.pi / 180)]:
        a = np.array([float(x[k_cli]) for x in rows]) * scale
        assert np.allclose(a, r[k_py], rtol=1e-9, atol=1e-9), k_cli
