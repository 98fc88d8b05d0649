#!/usr/bin/env python3
"""Side-by-side: tailsit against what a Python user would otherwise run.

Trim: the default grid (0.25 m/s x 1 deg, four configurations) by tailsit's parallel
grid against scipy.optimize.root (MINPACK hybrid) point by point on the wheel's trim
residual, with the same continuation (each point starts from its neighbour's
solution, rows start from the gamma = 0 spine). Transitions: the same NLP
(tailsit.TransitionNlp) by tailsit's SQP, IPOPT (cyipopt, exact gradient and sparse
exact Jacobian; with the limited-memory Hessian and with the NLP's exact Hessian,
`hessian_structure`/`hessian_values`) and SLSQP (stopped after 60 s), at the given
node counts, for the cases given by --cases (direction:configuration:weights, default
the fastest clean outbound). Run with RAYON_NUM_THREADS=1 for one core each. The
contenders run alternately --reps times; the table gives medians and min..max.

    pip install ./crates/py scipy cyipopt-wheels
    python bench/compare.py --reps 3 --csv bench/results.csv
    python bench/compare.py --reps 3 --nodes 80 --skip-trim --no-slsqp \
        --cases inbound:none:fastest inbound:none:flat inbound:slats:flat
"""
import argparse
import csv
import statistics
import time

import numpy as np
import scipy.optimize as so

import tailsit

TOL = 1e-9
SLSQP_LIMIT_S = 60.0  # SLSQP's dense QP grows as n^3: beyond this it is reported as timed out


def scipy_grid(vehicle, v_step=0.25, g_step=1.0):
    vs = np.arange(0.0, 20.0 + 1e-9, v_step)
    gs = np.arange(-90.0, 90.0 + 1e-9, g_step)
    j0 = int(np.argmin(np.abs(gs)))
    converged = 0
    hover = tailsit.trim_point(vehicle, 0.0)
    z_prev = np.array([np.radians(hover["theta_deg"]), hover["omega_rad_s"], np.radians(hover["elevator_deg"]), hover["throttle_v"]])
    spine = []
    for v in vs:  # the spine at gamma = 0
        if v == 0.0:
            spine.append(z_prev.copy())
            continue
        z0 = z_prev.copy()
        if len(spine) == 1:
            z0[0] = z0[0] - 0.0  # theta -> alpha at gamma = 0
        r = so.root(lambda z: tailsit.trim_residual(vehicle, v, 0.0, z), z0, method="hybr", tol=1e-12)
        ok = r.success and np.max(np.abs(tailsit.trim_residual(vehicle, v, 0.0, r.x))) <= TOL
        if ok:
            z_prev = r.x
        spine.append(r.x if ok else z_prev.copy())
    for i, v in enumerate(vs):
        if v == 0.0:
            converged += len(gs)
            continue
        for step in (1, -1):
            z = spine[i].copy()
            j = j0 if step == 1 else j0 - 1
            while 0 <= j < len(gs):
                r = so.root(lambda zz: tailsit.trim_residual(vehicle, v, gs[j], zz), z, method="hybr", tol=1e-12)
                if r.success and np.max(np.abs(tailsit.trim_residual(vehicle, v, gs[j], r.x))) <= TOL:
                    converged += 1
                    z = r.x
                j += step
    return converged, len(vs) * len(gs)


ipopt_problem = tailsit.ipopt_problem  # the wheel's cyipopt set-up of a TransitionNlp


def nlp_solvers(nlp):
    rows, cols = nlp.jacobian_structure()
    me = nlp.m_eq
    lo, hi = nlp.bounds()

    def jac_dense(x):
        m = np.zeros((nlp.m_eq + nlp.m_ineq, nlp.n))
        np.add.at(m, (rows, cols), nlp.jacobian_values(x))
        return m

    def violation(x):
        e, i = nlp.constraints(x)
        return max(np.max(np.abs(e)), max(0.0, -np.min(i)))

    def slsqp():
        cons = [{"type": "eq", "fun": lambda x: nlp.constraints(x)[0], "jac": lambda x: jac_dense(x)[:me]},
                {"type": "ineq", "fun": lambda x: nlp.constraints(x)[1], "jac": lambda x: jac_dense(x)[me:]}]
        t0 = time.perf_counter()

        def stop_at_limit(_x):
            if time.perf_counter() - t0 > SLSQP_LIMIT_S:
                raise TimeoutError(f"SLSQP timed out after {SLSQP_LIMIT_S:.0f} s")

        r = so.minimize(nlp.objective, nlp.initial_guess(), jac=nlp.gradient, bounds=list(zip(lo, hi)), constraints=cons, method="SLSQP", callback=stop_at_limit, options={"maxiter": 1000, "ftol": 1e-9})
        return r.x, r.nit, bool(r.success)


    def ipopt(exact_hessian=False):
        count = {"it": 0}

        def on_iteration():
            count["it"] += 1

        p = ipopt_problem(nlp, on_iteration)
        p.add_option("hessian_approximation", "exact" if exact_hessian else "limited-memory")
        p.add_option("tol", 1e-6)
        p.add_option("max_iter", 3000)
        p.add_option("print_level", 0)
        x, info = p.solve(nlp.initial_guess())
        return x, count["it"], info["status"] in (0, 1)

    return {"SLSQP": slsqp, "IPOPT": ipopt, "IPOPT exact Hessian": lambda: ipopt(True)}, violation


def med(xs):
    return statistics.median(xs), min(xs), max(xs)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--nodes", type=int, nargs="+", default=[20, 40])
    ap.add_argument("--skip-trim", action="store_true")
    ap.add_argument("--skip-transitions", action="store_true")
    ap.add_argument("--csv", default="bench/results.csv")
    ap.add_argument("--cases", nargs="+", default=["outbound:none:fastest"],
                    help="transitions as direction:configuration:weights")
    ap.add_argument("--no-slsqp", action="store_true",
                    help="leave SLSQP out (it times out at 80 nodes)")
    ap.add_argument("--active-set", type=int, default=0, metavar="K",
                    help="also tailsit's SQP with its QPs on predicted active sets, K tries "
                         "(active_set_tries; off by default in tailsit)")
    a = ap.parse_args()
    cases = []
    for c in a.cases:
        parts = c.split(":")
        if len(parts) != 3:
            ap.error(f"case {c!r}: expected direction:configuration:weights, e.g. inbound:slats:flat")
        cases.append(tuple(parts))
    table = []
    if not a.skip_trim:
        vs = {h: tailsit.Vehicle.reference(h) for h in ["none", "flaps", "slats", "flaps+slats"]}
        t_ts, t_sp, n_ts, n_sp = [], [], 0, 0
        for _ in range(a.reps):
            t0 = time.perf_counter()
            n_ts = sum(int(np.sum(np.array(tailsit.trim_grid(v, threads=2)["status"]) == "converged")) for v in vs.values())
            t_ts.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            n_sp = sum(scipy_grid(v)[0] for v in vs.values())
            t_sp.append(time.perf_counter() - t0)
        m_ts, m_sp = med(t_ts), med(t_sp)
        table.append(["trim grid x4", "tailsit", f"{m_ts[0]:.2f}", f"{m_ts[1]:.2f}..{m_ts[2]:.2f}", n_ts, "", "", "1.0"])
        table.append(["trim grid x4", "scipy root (hybr)", f"{m_sp[0]:.2f}", f"{m_sp[1]:.2f}..{m_sp[2]:.2f}", n_sp, "", "", f"{m_sp[0] / m_ts[0]:.1f}"])
    predicted = f"tailsit SQP, active-set {a.active_set}"
    names = (["tailsit SQP"] + ([predicted] if a.active_set > 0 else [])
             + ["IPOPT", "IPOPT exact Hessian"] + ([] if a.no_slsqp else ["SLSQP"]))
    for (direction, hld, weights) in ([] if a.skip_transitions else cases):
        v = tailsit.Vehicle.reference(hld)
        for nodes in a.nodes:
            nlp = tailsit.TransitionNlp(v, direction, weights, nodes=nodes)
            solvers, violation = nlp_solvers(nlp)
            times = {name: [] for name in names}
            res = {}
            label = f"{direction} {hld} {weights} {nodes} nodes"
            for _ in range(a.reps):
                # one start, the same as every contender's (the default solve is the best of
                # len(tailsit.START_FACTORS) starts)
                r = tailsit.transition(v, direction, weights, nodes=nodes, start_factors=[1.0])
                times["tailsit SQP"].append(r["solve_time_s"])
                res["tailsit SQP"] = (r["x"], r["iterations"], r["status"] == "optimal")
                if a.active_set > 0:
                    r = tailsit.transition(v, direction, weights, nodes=nodes, start_factors=[1.0],
                                           active_set_tries=a.active_set)
                    times[predicted].append(r["solve_time_s"])
                    res[predicted] = (r["x"], r["iterations"], r["status"] == "optimal")
                for name in names:
                    if name.startswith("tailsit"):
                        continue
                    t0 = time.perf_counter()
                    try:
                        res[name] = solvers[name]()
                    except Exception as e:  # a failed (or timed-out) contender is a result too
                        res[name] = (nlp.initial_guess(), -1, False)
                        print(f"{name} failed: {e}", flush=True)
                    times[name].append(time.perf_counter() - t0)
            base = med(times["tailsit SQP"])[0]
            for name in names:
                x, it, ok = res[name]
                m = med(times[name])
                j = nlp.objective(x)
                table.append([label, name, f"{m[0]:.3f}", f"{m[1]:.3f}..{m[2]:.3f}", it, f"{j:.5f}" + ("" if ok else " (failed)"), f"{violation(x):.1e}", f"{m[0] / base:.1f}"])
                print(", ".join(str(c) for c in table[-1]), flush=True)
    head = ["problem", "solver", "median s", "min..max s", "iterations / converged points", "objective", "violation", "time / tailsit"]
    w = [max(len(str(r[i])) for r in table + [head]) for i in range(len(head))]
    for r in [head] + table:
        print("  ".join(str(c).ljust(w[i]) for i, c in enumerate(r)))
    with open(a.csv, "w", newline="") as f:
        csv.writer(f).writerows([head] + table)


if __name__ == "__main__":
    main()
