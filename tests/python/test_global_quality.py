"""Global quality of the reported transition optima: IPOPT, with the same exact
derivatives (exact Hessian) and run from each start of the solve's start set, finds no
lower objective than the one tailsit reports (issue 15). At 24 nodes, to keep the suite
short.

Since session 17 the start set is five final-time guesses, 2.5..10 s (at these 24
nodes no refinement follows: the solve's mesh is the coarse one). That set was chosen
after a scan at 24 nodes of ten factors with both solvers (the rule and the scan at
`solve::START_FACTORS`), so this test is no held-out check of it. Not met on one
case on the earlier reconstruction (the synthetic 11x7), marked as an expected failure
(strict: the mark fails the suite once the gap closes, so that it is taken off): the
slats flat inbound, IPOPT from 7 s 18.400
against tailsit's 36.929 (the SQP from the five starts 36.93..90.08). Passing from
the scan: inbound clean fastest, tailsit 2.458281 (from 2.5 s) against IPOPT's best
2.460465; the clean flat inbound, 44.212 against 60.378; flaps and slats, 6.209
against 6.841.

With the reference's measured APC Slow Flyer 11x4.7 (session 26) three cases are not
met and marked so: the clean flat inbound, IPOPT from 10 s 3.883 against tailsit's
4.488 (the SQP's best, from 10 s); the slats flat inbound (still); the flaps+slats flat
inbound, IPOPT from 5 s 1.021 against 1.136. The fastest outbound and inbound pass.
With the propeller network of session 28 (training samples on the operating slab, the
domain cut at the inflow ratio 0.3) the clean fastest inbound fails too and is marked:
IPOPT from 2.5 s 2.343531 against tailsit's 2.345595 (every one of the SQP's five starts
ends at 2.345595, -0.088 %); the three flat inbounds still fail, the fastest outbound
passes.

Since session 31 each start is solved twice, the copy with the SQP's QPs on predicted
active sets (`solve::COARSE_ACTIVE_SET_TRIES`, adopted by its rule, whose (a) this test
judged): the clean fastest inbound now reports 2.343531 (the copy from 2.5 s; IPOPT's
best 2.343531) and the clean flat inbound 5.474411 (the copy from 10 s; IPOPT's best
5.995626, from 3.5 s), so their marks are off; the slats flat inbound (3.244630
against IPOPT's 2.740243) and the flaps+slats flat inbound (1.174329 against 1.068030)
still fail. Before, with the three starts 5, 3.5 and 8 s, four cases failed.

Since session 32 the best of those solves is re-timed on the same mesh (the start trim
prepended, the final trim appended, the first or last 1 or 2 intervals dropped) and
solved again while that lowers it (`solve::RETIME_ROUNDS`, adopted by its second rule,
whose (a) this test judged): all five cases pass and both marks are off. The clean
fastest inbound reports 2.329776 (IPOPT's best 2.343531), the clean flat inbound
4.243985 (5.995626), the slats flat inbound 1.720999 (2.740243), the flaps+slats flat
inbound 1.068030 (IPOPT's best, the same), the fastest outbound 1.841070 (the same).
The local optima there differ in the node at which the flare falls: IPOPT's 2.740243
and the SQP's 3.244630 on the slats case have the same shape, the flare one interval
apart. Measured after the
network's quadratic polynomial tail (session 16), 24 nodes: inbound clean fastest, IPOPT
from t_f 8 s 2.463761 against tailsit's 2.476666; the clean flat inbound, IPOPT from 5 s
60.378 against 66.388; the slats flat inbound, IPOPT from 5 s 36.834 against 40.037; the
flaps+slats flat inbound, IPOPT from 5 s 8.116 against 8.226 (it had passed since the
trust radius 1, below). Before the tail, after the SQP's initial trust
radius became 1 and the network's vectorised evaluation, 24 nodes: inbound clean
fastest, IPOPT from t_f 5 s 2.446937 against tailsit's 2.449585; the clean flat
inbound, IPOPT from 3.5 s 53.759 against 62.093; the slats flat inbound, IPOPT 33.904
(every start) against 34.495. The flaps+slats flat inbound then passed: tailsit 5.595,
IPOPT's best 14.257 (from 3.5 s; 7.118 from 8 s before those changes, against
tailsit's 11.240). Earlier, with the tables' Lindenburg post-stall region and radius
10: inbound fastest 2.443268 against 2.449585, clean flat 53.773 against 62.093,
slats 33.904 against 60.751; with the flat-plate tables: inbound fastest 2.455251
against 2.467829, slats 32.207 against 61.298, flaps+slats 5.626 against 7.200 (the
clean flat inbound passed: tailsit 35.458, IPOPT 56.975). Both solvers' local optima
move with round-off (the network's vectorised evaluation, a round-off change, alone
moved IPOPT's best flaps+slats optimum from 7.118 to 14.257).
Each is a KKT point of the
NLP (`bench/kkt_multipliers.py` starts IPOPT at tailsit's optimum and it does not
move): the NLPs have many local optima, and the SQP's path from the same start ends in
a worse one than IPOPT's barrier path."""
import numpy as np
import pytest

import tailsit

cyipopt = pytest.importorskip("cyipopt")

NODES = 24
# the paper's cases: Fig. 4 and 5 (fastest, clean) and Fig. 6 (flat inbound)
CASES = [
    ("none", "outbound", "fastest"),
    ("none", "inbound", "fastest"),
    ("none", "inbound", "flat"),
    ("slats", "inbound", "flat"),
    ("flaps+slats", "inbound", "flat"),
]


def ipopt_from(vehicle, direction, weights, t_f_guess_s, nodes=NODES):
    nlp = tailsit.TransitionNlp(vehicle, direction, weights, nodes=nodes, t_f_guess_s=t_f_guess_s)
    p = tailsit.ipopt_problem(nlp)
    p.add_option("print_level", 0)
    p.add_option("tol", 1e-8)
    p.add_option("max_iter", 3000)
    p.add_option("max_cpu_time", 120.0)
    x, info = p.solve(nlp.initial_guess())
    eq, ineq = nlp.constraints(x)
    violation = float(max(np.max(np.abs(eq)), np.max(np.maximum(-ineq, 0.0))))
    return info["status"], float(info["obj_val"]), violation


@pytest.mark.parametrize("hld,direction,weights", CASES)
def test_no_ipopt_start_beats_the_reported_optimum(hld, direction, weights):
    v = tailsit.Vehicle.reference(hld)
    r = tailsit.transition(v, direction, weights, nodes=NODES)
    assert r["status"] in ("optimal", "acceptable"), r["status_detail"]
    # the reported optimum is the best of its own starts (each start twice, the copy
    # with active-set QPs, when COARSE_ACTIVE_SET_TRIES is not 0) and of the re-timed
    # solves that follow them (RETIME_ROUNDS)
    copies = 2 if tailsit.COARSE_ACTIVE_SET_TRIES else 1
    n = copies * len(tailsit.START_FACTORS)
    assert not any("re-timed" in s["name"] for s in r["starts"][:n])
    retimed = r["starts"][n:]
    assert all("re-timed" in s["name"] for s in retimed)
    assert len(retimed) <= 8 * tailsit.RETIME_ROUNDS
    ok = [s["objective"] for s in r["starts"] if s["status"] in ("optimal", "acceptable")]
    assert r["objective"] == min(ok)
    assert_no_ipopt_start_beats(v, direction, weights, r, NODES)


def assert_no_ipopt_start_beats(v, direction, weights, r, nodes):
    """IPOPT from each of the solve's starts on `nodes` intervals: none of those that
    converge ends lower than `r`'s objective by more than 1e-4 relative, and one
    converges at least."""
    lines = [f"{direction} {weights}, {nodes} nodes: tailsit {r['objective']:.6f}"]
    converged = 0
    for f in tailsit.START_FACTORS:
        status, obj, viol = ipopt_from(v, direction, weights, 5.0 * f, nodes=nodes)
        lines.append(f"  IPOPT from t_f {5.0 * f:g} s: status {status}, objective {obj:.6f}, violation {viol:.1e}")
        if status in (0, 1) and viol <= 1e-6:
            converged += 1
            assert obj >= r["objective"] * (1.0 - 1e-4), "\n".join(lines)
    print("\n".join(lines))
    assert converged >= 1, "no IPOPT run converged:\n" + "\n".join(lines)


def test_no_ipopt_start_beats_the_reported_optimum_at_the_default_mesh():
    """The same check on the default 80 nodes for the one paper case where it had failed
    there: the flaps+slats flat inbound, tailsit 1.45239 against IPOPT's 1.375179 (from
    5 and 7 s) before the re-timed search on the solve's own mesh
    (`solve::FINE_RETIME_ROUNDS`, adopted by the third variant of its rule, session 33);
    with it 1.375179, IPOPT's optimum. The other four paper cases pass at 80 nodes without it (session
    33: IPOPT's best from the five starts the reported optimum or higher), and are left
    out to keep the suite short."""
    v = tailsit.Vehicle.reference("flaps+slats")
    r = tailsit.transition(v, "inbound", "flat")
    assert r["status"] in ("optimal", "acceptable"), r["status_detail"]
    assert any("re-timed at 80 nodes" in s["name"] for s in r["starts"])
    assert_no_ipopt_start_beats(v, "inbound", "flat", r, 80)
