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


def test_hessian_for_ipopt_is_exact_and_on_its_structure(nlp):
    # IPOPT's convention: obj_factor * grad^2 f + sum lagrange_i grad^2 g_i, checked
    # against central differences of obj_factor * grad f + J' lagrange (exact Jacobian)
    x = nlp.initial_guess() + 1e-3
    n, m = nlp.n, nlp.m_eq + nlp.m_ineq
    lam = np.sin(np.arange(m) * 1.7) * 0.5
    sigma = 0.6
    hr, hc = nlp.hessian_structure()
    assert np.all(hr >= hc) and len(set(zip(hr, hc))) == len(hr)
    hv = nlp.hessian_values(x, lam, sigma)
    h = np.zeros((n, n))
    h[hr, hc] = hv
    h[hc, hr] = hv
    jr, jc = nlp.jacobian_structure()

    def grad_l(z):
        g = sigma * nlp.gradient(z)
        np.add.at(g, jc, lam[jr] * nlp.jacobian_values(z))
        return g

    # a small step: node 0 sits 0.01 m/s from hover, where the free-stream forces
    # V^2 C(alpha) curve on the scale of V (at 1e-6 the differences are 1.4e-3 off there)
    d = 1e-7
    fd = np.empty((n, n))
    for b in range(n):
        e = np.zeros(n)
        e[b] = d
        fd[:, b] = (grad_l(x + e) - grad_l(x - e)) / (2 * d)
    err = np.abs(fd - h).max() / np.abs(h).max()
    assert err < 1e-5, err
    with pytest.raises(tailsit.InputError, match="lagrange"):
        nlp.hessian_values(x, lam[:-1], 1.0)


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
    # from the same initial guess: SLSQP finds no feasible point better than ours (the
    # problem is non-convex; measured on the earlier reconstruction: SLSQP 1.89 s,
    # built-in 1.53 s; with the measured 11x4.7 SLSQP stops in a line-search failure at
    # t_f 1.595 s with the constraints violated by 0.66, the built-in SQP 1.940 s)
    r0 = scipy_optimize.minimize(nlp.objective, nlp.initial_guess(), jac=nlp.gradient, bounds=list(zip(lo, hi)), constraints=cons, method="SLSQP", options=opts)
    eq, ineq = nlp.constraints(r0.x)
    viol0 = float(max(np.max(np.abs(eq)), np.max(np.maximum(-ineq, 0.0))))
    print(f"SLSQP from the guess: success {r0.success}, {r0.nit} iterations, t_f {nlp.t_f(r0.x):.4f} s, violation {viol0:.1e}; built-in SQP t_f {builtin['t_f_s']:.4f} s")
    assert nlp.t_f(r0.x) >= builtin["t_f_s"] * (1 - 1e-3) or viol0 > 1e-6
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


def test_nlp_trajectory_decodes_a_solution_vector_as_the_solve_reports_it():
    v = tailsit.Vehicle.reference("none")
    r = tailsit.transition(v, "outbound", "fastest", nodes=10)
    nlp = tailsit.TransitionNlp(v, "outbound", "fastest", nodes=10)
    tr = nlp.trajectory(r["x"])
    for k in ["time_s", "u_m_s", "w_m_s", "theta_rad", "h_m", "x_m", "omega_rad_s", "elevator_rad", "throttle_v"]:
        assert np.allclose(tr[k], r[k], rtol=1e-12, atol=1e-12), k
    assert abs(nlp.t_f(r["x"]) - r["t_f_s"]) < 1e-12
    # a shorter final-time guess moves the start, not the NLP
    short = tailsit.TransitionNlp(v, "outbound", "fastest", nodes=10, t_f_guess_s=3.5)
    assert abs(short.t_f(short.initial_guess()) - 3.5) < 1e-9
    assert short.n == nlp.n and short.m_eq == nlp.m_eq
    with pytest.raises(tailsit.InputError):
        tailsit.TransitionNlp(v, "outbound", "fastest", nodes=10, t_f_guess_s=float("nan"))
    # the default solve is the best of its starts (each twice, the copy with active-set
    # QPs, when COARSE_ACTIVE_SET_TRIES is not 0) and of the re-timed solves that follow
    # them (RETIME_ROUNDS); without the search, of the starts alone; one factor is one
    # start
    copies = 2 if tailsit.COARSE_ACTIVE_SET_TRIES else 1
    n = copies * len(tailsit.START_FACTORS)
    assert not any("re-timed" in s["name"] for s in r["starts"][:n])
    assert all("re-timed" in s["name"] for s in r["starts"][n:])
    plain = tailsit.transition(v, "outbound", "fastest", nodes=10, retime_rounds=0)
    assert [s["name"] for s in plain["starts"]] == [s["name"] for s in r["starts"][:n]]
    assert r["objective"] <= plain["objective"]
    one = tailsit.transition(v, "outbound", "fastest", nodes=10, start_factors=[1.0])
    assert one["starts"] == [] and one["iterations"] < r["iterations"]
    for bad in ([], [0.0], [1.0, float("inf")]):
        with pytest.raises(tailsit.InputError, match="start factors"):
            tailsit.transition(v, "outbound", "fastest", nodes=10, start_factors=bad)


def test_the_hessian_convexification_is_an_argument():
    v = tailsit.Vehicle.reference("none")
    r = tailsit.transition(v, "outbound", "fastest", nodes=10, hessian="adaptive")
    assert r["status"] == "optimal"
    # every start, and every re-timed solve of one (named after it)
    assert all(s["name"].split(", re-timed")[0].endswith("adaptive mirror") for s in r["starts"])
    mirror = tailsit.transition(v, "outbound", "fastest", nodes=10)
    assert not any("adaptive" in s["name"] for s in mirror["starts"])
    assert abs(r["objective"] - mirror["objective"]) < 1e-6 * mirror["objective"]
    with pytest.raises(tailsit.InputError, match="unknown Hessian convexification"):
        tailsit.transition(v, "outbound", "fastest", nodes=10, hessian="flipped")


def test_a_finer_solve_refines_the_best_coarse_start_beside_the_first():
    # more nodes than tailsit.COARSE_NODES: the starts on the coarse mesh, then the best of
    # them refined and the first start on the solve's own mesh; the result is the better
    # of those two
    v = tailsit.Vehicle.reference("none")
    nodes = tailsit.COARSE_NODES + 6
    r = tailsit.transition(v, "outbound", "fastest", nodes=nodes)
    assert r["status"] == "optimal", r["status_detail"]
    n = (2 if tailsit.COARSE_ACTIVE_SET_TRIES else 1) * len(tailsit.START_FACTORS)
    names = [s["name"] for s in r["starts"]]
    coarse = r["starts"][:n]
    # then the re-timed solves on the coarse mesh (RETIME_ROUNDS), then the fine ones, the
    # last of them the best fine solve re-timed on the solve's own mesh (FINE_RETIME_ROUNDS
    # rounds of at most four moves)
    k = len(r["starts"]) - sum(f"re-timed at {nodes} nodes" in s["name"] for s in r["starts"])
    on_fine = r["starts"][k:]
    assert all(f"re-timed at {nodes} nodes" in s["name"] for s in on_fine), names
    assert len(on_fine) <= 4 * tailsit.FINE_RETIME_ROUNDS
    retimed = [s for s in r["starts"][n:k] if "re-timed" in s["name"] and not s["name"].startswith("refined")]
    fine = r["starts"][n + len(retimed):k]
    assert all(f"{tailsit.COARSE_NODES} nodes" in s["name"] for s in retimed), names
    assert all(f"{tailsit.COARSE_NODES} nodes" in s["name"] for s in coarse)
    assert fine[0]["name"].startswith(f"refined at {nodes} nodes from "), names
    assert fine[1]["name"] == f"trim family, t_f 5 s, {nodes} nodes"
    # where the search lowered the coarse best, its refinement is one more fine solve
    assert len(fine) in (2, 3), names
    if len(fine) == 3:
        assert fine[2]["name"].startswith(f"refined at {nodes} nodes from ") and "re-timed" in fine[2]["name"], names
    usable = [s["objective"] for s in fine + on_fine if s["status"] in ("optimal", "acceptable")]
    assert r["objective"] == min(usable)
    assert len(r["time_s"]) == nodes + 1
    assert r["iterations"] == sum(s["iterations"] for s in r["starts"])


def test_the_restoration_phase_is_an_argument():
    # the start that needs it (the SQP's test `the_restoration_phase_carries_a_blocked_solve_to_an_optimum`):
    # the slats flat inbound on 24 intervals from a 7 s guess ends in a line-search
    # failure without the phase and optimal with it, with every QP refined as when it
    # was measured (a single solve's default since session 36 refines only near the
    # solution, and on that path this start ends optimal without the phase)
    v = tailsit.Vehicle.reference("slats")
    kw = dict(nodes=24, t_f_guess_s=7.0, start_factors=[1.0], qp_refinement_below_kkt=float("inf"))
    without = tailsit.transition(v, "inbound", "flat", **kw)
    with_phase = tailsit.transition(v, "inbound", "flat", restoration_iterations=50, **kw)
    assert without["status"] == "line_search_failure"
    assert with_phase["status"] == "optimal"
    assert with_phase["violation"] < 1e-6
    with pytest.raises(OverflowError):
        tailsit.transition(v, "inbound", "flat", restoration_iterations=-1, **kw)


def test_the_stall_limit_is_an_argument():
    # the start that showed the need (the SQP's test
    # `the_stall_limit_ends_an_elastic_solve_that_goes_nowhere`): the validated fastest
    # inbound on 24 intervals from a 10 s guess takes elastic steps that do not reduce
    # the violation; the default limit ends it as stalled, 0 lets it run on (with every
    # QP refined, as measured: on the path of a single solve's default since session
    # 36, refined only near the solution, the unlimited run ends in a line-search
    # failure instead of the iteration limit)
    v = tailsit.Vehicle.reference().with_models("validated")
    kw = dict(nodes=24, t_f_guess_s=10.0, start_factors=[1.0], qp_refinement_below_kkt=float("inf"))
    default = tailsit.transition(v, "inbound", "fastest", **kw)
    never = tailsit.transition(v, "inbound", "fastest", stall_iterations=0, **kw)
    assert default["status"] == "stalled"
    assert never["status"] == "iteration_limit"
    assert default["iterations"] < never["iterations"] == 300
    assert default["violation"] > 1e-2 and never["violation"] > 1e-2


def test_the_active_set_prediction_is_an_argument():
    # the clean fastest outbound from one start on 24 intervals: with no active-set
    # threshold (0.0) every QP is an interior-point solve; with active_set_tries=6 most
    # are solved on the previous QP's active set (verified against the full QP), the
    # same optimum
    v = tailsit.Vehicle.reference()
    kw = dict(nodes=24, start_factors=[1.0])
    plain = tailsit.transition(v, "outbound", "fastest", qp_active_set_below_kkt=0.0, **kw)
    predicted = tailsit.transition(v, "outbound", "fastest", active_set_tries=6, **kw)
    assert plain["status"] == predicted["status"] == "optimal"
    assert plain["qp_active_set_solves"] == 0 and plain["qp_solves"] >= plain["iterations"]
    assert predicted["qp_solves"] // 2 < predicted["qp_active_set_solves"] <= predicted["qp_solves"]
    assert abs(predicted["objective"] - plain["objective"]) < 1e-6 * plain["objective"]
    with pytest.raises(OverflowError):
        tailsit.transition(v, "outbound", "fastest", active_set_tries=-1, **kw)


def test_the_qp_refinement_threshold_is_an_argument():
    # the clean fastest outbound from one start on 24 intervals with Clarabel's
    # iterative refinement in every QP (inf), in none (0.0: no iterate's KKT measure is
    # at or below it), from the KKT measure 1e-4 on and by default (a single solve's
    # default is that threshold): the same optimum each way
    v = tailsit.Vehicle.reference()
    kw = dict(nodes=24, start_factors=[1.0])
    refined = tailsit.transition(v, "outbound", "fastest", qp_refinement_below_kkt=float("inf"), **kw)
    assert tailsit.FINE_QP_REFINEMENT_BELOW_KKT == 1e-4
    for k in (0.0, tailsit.FINE_QP_REFINEMENT_BELOW_KKT, None):
        r = tailsit.transition(v, "outbound", "fastest", qp_refinement_below_kkt=k, **kw)
        assert r["status"] == refined["status"] == "optimal", k
        assert abs(r["objective"] - refined["objective"]) < 1e-6 * refined["objective"], k
    with pytest.raises(tailsit.InputError, match="qp_refinement_below_kkt"):
        tailsit.transition(v, "outbound", "fastest", qp_refinement_below_kkt=-1.0, **kw)


def test_the_active_set_threshold_is_an_argument():
    # the clean fastest outbound from one start on 24 intervals with the QPs below the
    # KKT measure 1e-2 first tried on predicted active sets, and by default (a single
    # solve's default is SINGLE_QP_ACTIVE_SET_BELOW_KKT): the same optimum as with none
    # (0.0), some QPs solved on a predicted set, a negative threshold refused
    v = tailsit.Vehicle.reference()
    kw = dict(nodes=24, start_factors=[1.0])
    plain = tailsit.transition(v, "outbound", "fastest", qp_active_set_below_kkt=0.0, **kw)
    assert tailsit.SINGLE_QP_ACTIVE_SET_BELOW_KKT == 1e-1
    assert plain["qp_active_set_solves"] == 0
    for k in (1e-2, None):
        near = tailsit.transition(v, "outbound", "fastest", qp_active_set_below_kkt=k, **kw)
        assert plain["status"] == near["status"] == "optimal", k
        assert 0 < near["qp_active_set_solves"] < near["qp_solves"], k
        assert abs(near["objective"] - plain["objective"]) < 1e-6 * plain["objective"], k
    with pytest.raises(tailsit.InputError, match="qp_active_set_below_kkt"):
        tailsit.transition(v, "outbound", "fastest", qp_active_set_below_kkt=-1.0, **kw)
