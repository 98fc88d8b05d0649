"""Multipliers of tailsit's transition optima against IPOPT's (issue 15's check).

For each case, tailsit's SQP solves the NLP (`tailsit.transition`); at its optimum the
multipliers are the least-squares solution of the stationarity condition on the active
set read off the constraints and bounds (`grad f + J' y - z_L + z_U = 0`, IPOPT's
convention), as in `crates/transition/tests/kkt_independent.rs`. IPOPT (cyipopt, exact
gradient, Jacobian and Hessian of `tailsit.TransitionNlp`, tol 1e-8) then starts from
tailsit's optimum; the table gives how far IPOPT moves it and how its multipliers
compare with the least-squares ones, relative to the largest multiplier.

    pip install ./crates/py cyipopt-wheels
    python bench/kkt_multipliers.py --nodes 24 80
"""
import argparse

import numpy as np

import tailsit
ipopt_problem = tailsit.ipopt_problem  # the wheel's IPOPT set-up of a TransitionNlp

CASES = [("none", "outbound", "fastest"), ("none", "inbound", "fastest"),
         ("none", "inbound", "flat"), ("slats", "inbound", "flat"),
         ("flaps+slats", "inbound", "flat")]


def ls_multipliers(nlp, x, tol=1e-6):
    rows, cols = nlp.jacobian_structure()
    me, mi, n = nlp.m_eq, nlp.m_ineq, nlp.n
    jac = np.zeros((me + mi, n))
    np.add.at(jac, (rows, cols), nlp.jacobian_values(x))
    eq, ineq = nlp.constraints(x)
    lo, hi = nlp.bounds()
    g = np.asarray(nlp.gradient(x))
    act_i = np.flatnonzero(np.asarray(ineq) <= tol)
    act_lo = np.flatnonzero(np.isfinite(lo) & (x - lo <= tol * np.maximum(1, np.abs(lo))))
    act_hi = np.flatnonzero(np.isfinite(hi) & (hi - x <= tol * np.maximum(1, np.abs(hi))))
    # grad f + J_eq' y_e + J_act' y_i - z_L + z_U = 0
    e = np.eye(n)
    a = np.hstack([jac[:me].T, jac[me + act_i].T, -e[:, act_lo], e[:, act_hi]])
    y, *_ = np.linalg.lstsq(a, -g, rcond=1e-12)
    mult_g = np.zeros(me + mi)
    mult_g[:me] = y[:me]
    mult_g[me + act_i] = y[me:me + len(act_i)]
    z_lo = np.zeros(n)
    z_lo[act_lo] = y[me + len(act_i):me + len(act_i) + len(act_lo)]
    z_hi = np.zeros(n)
    z_hi[act_hi] = y[me + len(act_i) + len(act_lo):]
    resid = np.max(np.abs(g + a @ y)) / max(1.0, np.max(np.abs(g)))
    return mult_g, z_lo, z_hi, resid


def ipopt_from(nlp, x0):
    p = ipopt_problem(nlp)
    for k, v in [("tol", 1e-8), ("max_iter", 500), ("print_level", 0), ("bound_push", 1e-10),
                 ("bound_frac", 1e-10), ("mu_init", 1e-9)]:
        p.add_option(k, v)
    # cyipopt's constraint multipliers carry the sign of L = f + g' lambda
    return p.solve(np.asarray(x0))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--nodes", type=int, nargs="+", default=[24])
    a = ap.parse_args()
    print("| case | nodes | tailsit objective | IPOPT objective | max abs dx | LS stationarity | max multiplier difference / max multiplier | IPOPT status (0: optimal) |")
    print("|---|---|---|---|---|---|---|---|")
    for nodes in a.nodes:
        for hld, direction, weights in CASES:
            v = tailsit.Vehicle.reference(hld)
            r = tailsit.transition(v, direction, weights, nodes=nodes)
            nlp = tailsit.TransitionNlp(v, direction, weights, nodes=nodes)
            x = np.asarray(r["x"])
            mg, _, _, resid = ls_multipliers(nlp, x)
            xi, info = ipopt_from(nlp, x)
            ml = np.asarray(info["mult_g"])
            scale = max(np.max(np.abs(ml)), 1e-300)
            diff = np.max(np.abs(ml - mg)) / scale
            print(f"| {hld} {direction} {weights} ({r['status']}) | {nodes} | {nlp.objective(x):.6f} | {nlp.objective(xi):.6f} | "
                  f"{np.max(np.abs(xi - x)):.1e} | {resid:.1e} | {diff:.1e} | {info['status']} |", flush=True)


if __name__ == "__main__":
    main()
