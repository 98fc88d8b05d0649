//! A sequential-quadratic-programming solver for [`Nlp`]s, with Clarabel as the QP
//! solver.
//!
//! * **Hessian**: per element of a partially separable Lagrangian ([`Nlp::elements`])
//!   a dense matrix in its own variables; the QP's Hessian is their sum. The elements'
//!   Hessians ([`Nlp::element_hessian`], or second differences of
//!   [`Nlp::element_lagrangian`]) made positive definite, at the first five iterations
//!   and every `hessian_refresh`-th, with partitioned damped BFGS updates (Griewank and
//!   Toint) in between and for NLPs without element Lagrangians. Powell's damping keeps
//!   every element positive definite, so Clarabel always gets a convex QP. For
//!   multiple shooting an element is one shooting interval with the final time, which
//!   keeps the QP sparse (block-arrow structure).
//! * **Globalisation**: a filter line search (Fletcher and Leyffer; the switching rule
//!   and the sufficient-decrease tests of Waechter and Biegler) on the objective and
//!   the l1 violation `|c|_1 + |min(g, 0)|_1`, with a second-order correction of the
//!   full step, inside a box trust region on the step (its rows in the QP only where
//!   they bind: [`crate::qp::TrustRegionQp`]); where the line search fails, a
//!   feasibility-restoration step (the elastic QP), accepted if it reduces the
//!   violation and the filter accepts it. An inconsistent QP is replaced by its
//!   elastic version (penalty `nu`, kept above the multipliers).
//! * **Termination** on the scaled KKT conditions: `|grad L|_inf <= tol max(1, |grad f|_inf)`
//!   (the bound multipliers of the variables' real bounds only, never the trust
//!   region's), constraint violation `<= tol_constraint`, complementarity of the
//!   inequalities and of the bounds `<= tol`, with the multipliers of an accurately
//!   solved QP.
//! * Written as init / step / terminate over a state struct, driven by a loop that
//!   calls an observer after every iteration (progress output, logging).
use crate::nlp::Nlp;
use crate::qp::{QpStatus, TrustRegionQp};
use serde::{Deserialize, Serialize};

/// SQP settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SqpSettings {
    /// KKT tolerance (default 1e-6).
    pub tol: f64,
    /// Constraint-violation tolerance, in the NLP's (scaled) units (default 1e-6).
    pub tol_constraint: f64,
    /// Looser tolerance for the "acceptable" status (default 1e-4).
    pub tol_acceptable: f64,
    /// Iteration limit (default 300).
    pub max_iter: usize,
    /// Wall-time limit, s (default 600): a safety net for a solve that does not end,
    /// not a budget. The iteration limit ends every paper case first (the longest,
    /// the slats flat inbound at 80 nodes, takes its 300 iterations in ~22 s of one
    /// core), but a solve shares the cores with the other starts and cases that run
    /// beside it (`tailsit reproduce`: up to six solver threads on two cores), so a
    /// limit near that (60 s until this session) could end a start by the machine's
    /// load, and the result would then depend on it. A limit that binds is reported
    /// (`time_limit`, or `acceptable` with the best acceptable point).
    pub max_time_s: f64,
    /// Hessian approximation (default: element Hessians where the NLP provides element
    /// Lagrangians, exact when it also gives them, partitioned BFGS otherwise).
    pub hessian: HessianKind,
    /// With element Hessians: recompute them at the first five iterations and then every
    /// n-th, with BFGS updates in between (default 3). Measured (issue 15, 80 nodes, one
    /// core, three alternated runs): the median total single-start time of five paper
    /// cases (outbound clean fastest, inbound clean fastest, flat inbound clean, slats,
    /// flaps and slats) every 3rd 47.7 s (41.8..48.2), 5th 35.9 s (34.1..39.1), 8th
    /// 36.8 s (27.2..37.1), 12th 38.0 s (33.0..38.5); but with the three starts of a
    /// solve the clean fastest inbound takes 16.1 s (optimal, J 2.48557) every 3rd
    /// against 55.7 s every 5th and 49.0 s every 8th (acceptable, a lower optimum,
    /// J 2.43060): no uniform gain, 3 kept.
    pub hessian_refresh: usize,
    /// Initial box trust region on the step, scaled variables (default 1).
    ///
    /// Rule for another default, written before the alternatives were run on the paper
    /// cases (issue 15's global quality: the first full steps from the trim-family
    /// guess may carry a start into another basin than IPOPT's): a radius from
    /// {0.1, 0.3, 1, 3} replaces 10 if, over the five paper cases each the best of the
    /// three starts, (a) at 24 nodes the number of cases where IPOPT's best from the
    /// same starts is lower (`tests/python/test_global_quality.py`, 4 of 5 today)
    /// falls, (b) no reported objective at 24 or at 80 nodes is higher by more than
    /// 1e-4 relative, and (c) the summed wall time at 80 nodes is at most 1.25 times
    /// today's; of several, the one with the fewest such cases, then the fastest.
    ///
    /// Measured (`examples/transition.rs`, `TR=r`, two cores): at 24 nodes the
    /// reported objectives for radius 10 / 0.1 / 0.3 / 1 / 3 are, outbound clean
    /// fastest 1.47199 for all; inbound clean fastest 2.44958 / 2.44958 / 2.46025 /
    /// 2.44958 / 2.44958; clean flat 62.09330 for all; slats flat 34.49484 /
    /// 34.49484 / 48.70948 / 34.49484 / 34.49484; flaps and slats flat 11.23966 /
    /// **5.34356** / 7.79568 / **5.59451** / 11.23966 (IPOPT's best from the same
    /// starts: 7.118, so the cases where it is lower fall from 4 to 3 with 0.1 and 1).
    /// At 80 nodes, 10 / 1 / 0.1: the same objectives (1.40174, 2.42290, 39.62209,
    /// 27.65859, 10.46354) except 0.1's flaps and slats 9.81335; summed wall 64.0 /
    /// 67.0 / 120.8 s. Radius 1 meets (a), (b) and (c) (1.05 x); 0.1 fails (c)
    /// (1.89 x): **1 adopted**. The starts' outcomes are sensitive to round-off (the
    /// network's vectorised evaluation alone moved the 24-node slats inbound from
    /// 60.751 to 34.495 and the 80-node clean fastest inbound from 2.44034 to 2.42290),
    /// so a gain from one setting on one case is weak evidence; the rule judges all
    /// five cases at both node counts.
    pub trust_radius: f64,
    /// How the element Hessians' negative eigenvalues are made positive (default
    /// mirrored).
    pub convexify: Convexify,
    /// Curvature added, at every element-Hessian refresh, to the diagonal of each
    /// variable the NLP marks as damped ([`Nlp::damped_variables`]: the transition's
    /// control rates); default 0 (none). A proximal term on those variables' steps: it
    /// moves the SQP's path, not the NLP's optima (the default solve's last fallback,
    /// `tailsit_transition::solve::RATE_DAMPING`).
    pub damping: f64,
    /// Iterations of the feasibility-restoration phase (default 0: none). Where the
    /// filter line search and the single restoration step both fail, the solve enters
    /// a phase that minimises the l1 violation alone (the elastic QP of each iterate
    /// with no objective, its step cut back until the violation falls by an Armijo
    /// fraction of the linearised reduction), the iterate's (violation, objective)
    /// added to the filter on entry, and leaves it at the first iterate the filter
    /// accepts with at most 0.9 of the entry's violation (Waechter and Biegler 2006,
    /// section 3.3, with the elastic QP in place of their interior-point restoration).
    /// A phase that ends without such a point ends the solve as before: locally
    /// infeasible where the violation is stationary, a line-search failure otherwise.
    ///
    /// Rule for a default of 50, written before the paper cases were run with it
    /// (what was seen: the slats flat inbound's refinement from the 3.5 s coarse
    /// optimum ends in a line-search failure at J 1.93450 with violation 0.57 after
    /// 117 iterations, blocked by the filter's entries near J 1.937 at violation
    /// 0.016; the factor-1 start on 80 nodes fails the same way at J 1.76808; the
    /// case then takes 981 SQP iterations, 24.7 s of its wall, in the fallbacks): 50
    /// replaces 0 if, over the five paper cases at 80 nodes each solved by the
    /// default multi-start (`solve::solve_transition_from` with
    /// `solve::START_FACTORS`; today 1.74910, 2.32792, 7.90553, 2.04154, 1.96580),
    /// (a) every case ends optimal or acceptable, (b) no reported objective is higher
    /// than today's by more than 1e-4 relative, and (c) the summed wall time of the
    /// five (two cores, `examples/transition.rs`) falls, by the medians of two
    /// alternated rounds (old, new, old, new). Reported beside it and not judging:
    /// the validated set's five cases and the 24-node global-quality test.
    ///
    /// Measured (session 29; the rule's text was in the file before the first run, and
    /// committed after one diagnostic run of the slats case): **not adopted**, by (c).
    /// (a) and (b) met: four cases take the same path to the same optima (none of
    /// their reported solves met a failed line search); the slats flat inbound
    /// reaches **1.76698** (acceptable, KKT 3.8e-6, t_f 16.68 s) against 2.04154
    /// (optimal, t_f 16.89 s), 13 % lower: its refinement from the 3.5 s coarse optimum
    /// now leaves the blocked region after 5 restoration iterations and ends acceptable
    /// at J 1.93269 (224 iterations), the factor-1 start on 80 nodes at 1.76698 (245),
    /// so the exact-Hessian fallback (254 iterations) is not needed. (c) not met: the
    /// summed wall of the five 37.93 / 38.88 s without against 38.90 / 40.31 s with
    /// (medians 38.40 / 39.60 s, 1.03 x): both fine solves now spend their last ~80
    /// iterations with the violation below 1e-8 and the KKT residual between 1e-6 and
    /// 2e-3, the steps cut by the line search (the fine mesh's objective-only Hessian,
    /// `solve::FINE_HESSIAN`). The 24-node start that needed the phase is the test
    /// `the_restoration_phase_carries_a_blocked_solve_to_an_optimum` (line-search
    /// failure at J 16.79872 without, optimal at 16.25674 with). Held out (after the
    /// verdict): the validated set's five cases at 80 nodes without / with, 1.83719,
    /// 2.31826, 40.38304 the same, slats flat 27.93784 / **26.25203**, flaps and slats
    /// flat 1.91489 / 1.91939 (2.3e-3 higher); summed wall 95.7 / 107.5 s (one round);
    /// at 24 nodes (no refinement) all ten objectives the same. Since the default
    /// solve's first fallback solves the fine start with the exact element Hessians
    /// (`solve::FINE_START_FIRST_FALLBACK`, adopted after this verdict), the phase does
    /// worse there: the slats flat inbound 1.76698 (acceptable, 23.6 s) with it against
    /// 1.72418 (optimal, 18.5 s) without, because its fine solves end acceptable and the
    /// fallback does not run.
    pub restoration_max_iter: usize,
    /// Consecutive elastic iterations after which a solve whose violation has not
    /// fallen by [`STALL_DECREASE`] over them ends as [`SqpStatus::Stalled`] (or
    /// `acceptable`, with the best acceptable point it passed); 0: never (default 20).
    ///
    /// Rule for a default of 20 (issue 15, session 30), written after the per-iteration
    /// traces of the ten cases below were seen and before the change was implemented
    /// or run. Seen: the validated set's fastest inbound at 80 nodes takes 41 s of
    /// wall on two cores (the others 2..17 s) because its refinement of the coarse
    /// best takes the elastic QP's step in 294 of its 300 iterations, the violation
    /// 2.09e-4 -> 2.05e-4, the objective creeping up (its fine start is optimal in 59
    /// iterations and is the result), and its 10 s coarse start does the same (268
    /// elastic iterations, 0.30 -> 0.28); so does the validated slats flat inbound's 7 s
    /// coarse start (299). Over every solve of the ten cases (76 solves), a window of
    /// 20 consecutive elastic iterations occurs in six; in the three that end at the
    /// iteration limit the violation falls by at most 2.5 % over some window, in the
    /// other three (two optimal, one a line-search failure) by at least 34 % over
    /// every window. The change: the limit 20 with a decrease of 0.1 (both fixed here
    /// from those traces, not tuned afterwards). Adopted if (a) over the ten cases at
    /// 80 nodes (the five paper cases of the paper and the validated model sets) by
    /// the default multi-start every case ends optimal or acceptable with its reported
    /// objective no higher than today's by more than 1e-4 relative (paper 1.74910,
    /// 2.32792, 7.90553, 1.72418, 1.96580; validated 1.83719, 2.31826, 40.38304,
    /// 27.93784, 1.89295); (b) over the held-out fourteen (the seven other solvable
    /// combinations of direction, configuration and weights at 80 nodes, on both model
    /// sets; one run each) no case that ends usable today ends unusable and no
    /// reported objective is higher than today's by more than 1e-4 relative; (c) the
    /// summed wall time of the ten, by the medians of two alternated rounds (old, new,
    /// old, new; two cores, `examples/transition.rs`), is at most 0.9 x today's; (d)
    /// the workspace's tests pass (`scripts/test-all.sh`).
    ///
    /// Measured (session 30, one binary with `STALL=20` and without, alternated):
    /// **adopted**. (a) every case optimal, every objective the same (all ten to the
    /// printed digits and iteration counts the same but two: the validated fastest
    /// inbound 835 -> 333 SQP iterations in all, the validated slats flat inbound 750
    /// -> 561; the paper set's five the same path: no window of theirs stalls). (b)
    /// the fourteen held out end as before, every status and objective the same
    /// (the paper flaps+slats fastest outbound acceptable at 2.03031 both ways, the
    /// other thirteen optimal); their summed wall, one run each, 326.6 -> 149.3 s
    /// (the validated flaps+slats fastest outbound 107.3 -> 63.8 s, flat 35.8 -> 9.2 s;
    /// the paper flaps+slats flat outbound 28.4 -> 9.2 s, fastest inbound 29.6 -> 5.8
    /// s; the first three of the old runs overlapped a test build). (c) the summed
    /// wall of the ten 132.78 / 123.95 s without against 90.86 / 87.18 s with
    /// (medians 128.36 / 89.02 s, 0.69 x): the validated fastest inbound 40.25 / 37.64
    /// -> 7.06 / 6.70 s, the validated slats flat inbound 15.20 / 13.82 -> 8.56 /
    /// 9.11 s. (d) `scripts/test-all.sh` passed with the default 20 (every Rust test;
    /// pytest 53 passed, 4 strict xfails).
    pub stall_iterations: usize,
    /// Corrections of a predicted active set per QP (0: none, every QP solved by
    /// Clarabel's interior-point method on all its rows). With `k > 0` each QP is
    /// first solved as an equality QP on the rows active at the previous QP (Clarabel,
    /// zero cones only: one factorisation of the KKT system), its solution verified
    /// against every dropped row and every active row's multiplier sign, and the set
    /// corrected by the primal-dual active-set rule at most `k - 1` times before the
    /// full solve ([`crate::qp::TrustRegionQp::with_active_set_tries`]). A verified
    /// solution is a KKT point of the convex QP, so the QP's solution, to the linear
    /// solve's accuracy rather than the interior point's tolerance.
    ///
    /// Rule for a default (issue 15, session 31), written before any case but the one
    /// below was run with it. Seen before (a local build, the paper set's slats flat
    /// inbound, the fine start with exact element Hessians alone, 80 nodes, one core;
    /// not alternated): every interior-point QP of the solve takes ~24 Clarabel
    /// iterations and ~25 ms, an equality QP ~1.5 ms (Clarabel solves it in 0
    /// iterations); with one try 51 of 156 QPs verified, the same optimum (J 1.72418)
    /// in 152 iterations against 172, QP time 3.41 against 4.40 s; with 6 tries 145 of
    /// 171 verified, QP time 2.38 s, but another optimum (J 1.74169, 165 iterations);
    /// where both solutions were computed, the equality QP's step and multipliers agree
    /// with Clarabel's full solve to its tolerance (1e-8..1e-4 of the step, the latter
    /// where the interior point is least accurate). So the change moves the SQP's paths
    /// by the QP's own round-off, which on these NLPs with many local optima moves some
    /// reported optima either way (as every round-off change of sessions 18..20 did);
    /// (a) therefore judges the optima as a set. `k` from {1, 6} replaces 0 if (a) over
    /// the ten cases (the five paper cases of the paper and of the validated model set,
    /// 80 nodes, the default multi-start) every case ends optimal or acceptable, no
    /// reported objective is higher than today's by more than 1e-2 relative, and the
    /// cases higher than today's by more than 1e-4 relative are no more than those
    /// lower by more than 1e-4 relative (today: paper 1.74910, 2.32792, 7.90553,
    /// 1.72418, 1.96580; validated 1.83719, 2.31826, 40.38304, 27.93784, 1.89295); (b)
    /// over the held-out fourteen (the seven other solvable combinations of direction,
    /// configuration and weights, both sets, 80 nodes, one run each) no case usable
    /// today ends unusable, and the same two conditions on their objectives hold; (c)
    /// the summed wall time of the ten, by the medians of two alternated rounds (old,
    /// new, old, new; two cores, `examples/transition.rs`), is at most 0.85 x today's;
    /// (d) every finding's verdict of `tailsit reproduce --compare-models validated` is
    /// the same, and the workspace's tests pass (`scripts/test-all.sh`; the pinned
    /// objectives of the moved cases re-pinned with this rule's measurement); of two
    /// that pass, the faster by (c).
    ///
    /// Measured (session 31, one binary with `ACTIVE=0, 1, 6` alternated, two rounds,
    /// two cores): **neither adopted**, by (a). Every case of the ten ends optimal and
    /// each variant took the same path in both rounds. `k = 1`: eight cases the same
    /// optima, the validated flaps+slats flat inbound lower (1.89152 against 1.89295),
    /// but the paper's slats flat inbound **1.87259** against 1.72418 (8.6 % higher):
    /// its refinement, a line-search failure today (J 1.93450), now ends optimal, so
    /// the exact-Hessian fine start that finds 1.72418 ([`crate::solve::FINE_START_FIRST_FALLBACK`])
    /// no longer runs. `k = 6`: the paper's clean flat inbound lower (**6.61722**
    /// against 7.90553, the optimum IPOPT's exact Hessian finds in `bench/compare.py`:
    /// the 10 s coarse start now converges to a better basin), the slats flat inbound
    /// 1.79825 (4.3 % higher, the same mechanism), the others the same. Summed wall of
    /// the ten, rounds 1 / 2: today 69.50 / 56.85 s, `k = 1` 57.25 / 44.14 s (medians
    /// 0.80 x), `k = 6` 57.69 / 52.32 s (0.87 x); the paper slats case alone 14.32 /
    /// 13.34 -> 7.73 / 6.29 s (`k = 1`). (b) and (d) were not run. Kept as an option
    /// (`tailsit transition --active-set K`, `tailsit.transition(...,
    /// active_set_tries=K)`) for the faster QPs, with the caution that it moves the
    /// multi-start's optima. Since, the default multi-start solves a second copy of each
    /// coarse start with 6 tries ([`crate::solve::COARSE_ACTIVE_SET_TRIES`], adopted by
    /// its own rule for the global quality of the reported optima).
    pub active_set_tries: usize,
    /// Rounds of the multi-start's re-timed local search on its coarse mesh (default
    /// [`crate::solve::RETIME_ROUNDS`]; 0: none), and on a finer solve's own mesh at
    /// most [`crate::solve::FINE_RETIME_ROUNDS`] of them. A setting of the multi-start solves
    /// ([`crate::solve::solve_transition_coarse_to_fine`] and the default solve that
    /// calls it), not of one SQP, which ignores it; its rules and figures are at
    /// [`crate::solve::RETIME_ROUNDS`].
    pub retime_rounds: usize,
    /// Clarabel's iterative refinement of its KKT solves: `None` (default), in every
    /// QP (Clarabel's own default), except in the default multi-start's solves on the
    /// fine mesh and in a single solve of `crate::solve`, which then take
    /// [`crate::solve::FINE_QP_REFINEMENT_BELOW_KKT`] (`Some(1e-4)`);
    /// `Some(f64::INFINITY)`, in every QP of every solve; `Some(k)`,
    /// only in the QPs of iterates whose KKT
    /// measure is at or below `k` (the first iterate's counts as infinite), every
    /// other QP taking each KKT solve as factorised. Refinement corrects the solves
    /// for Clarabel's static regularisation (1e-8), one residual product and one more
    /// solve at a time; far from the solution the SQP needs a direction, not a QP
    /// solved to round-off.
    ///
    /// Rule for `Some(1e-4)` (`tol_acceptable`) as the default (issue 15: "looser QP
    /// tolerances far from the solution"), written before the paper cases were run
    /// with it by the default solve. Seen before, refinement off in every QP of one
    /// start at 80 nodes on one core (one run each): the clean fastest outbound 25
    /// SQP iterations either way, Clarabel's time 0.81 -> 0.44 s, the same optimum;
    /// the clean fastest inbound with the objective's Hessians 58 -> 53 iterations,
    /// 2.76 -> 1.42 s, the same optimum; the clean flat inbound 2.27 -> 1.48 s, the
    /// same optimum; the slats flat inbound 4.32 -> 2.86 s at the same objective but
    /// `acceptable` (KKT 4.6e-6) instead of `optimal` (9.3e-7), and `acceptable` too
    /// with one refinement step (2.2e-6), so refinement is kept near the solution.
    /// Adopted if, over the five paper cases at 80 nodes each solved by the default
    /// multi-start (`solve::solve_transition_from` with `solve::START_FACTORS`, today
    /// 1.74910, 2.32792, 6.11157, 1.72402, 1.37518), (a) every case ends with today's
    /// status and no reported objective is higher than today's by more than 1e-4
    /// relative; (b) at 24 nodes the global-quality test
    /// (`tests/python/test_global_quality.py`, IPOPT from the same starts) passes on
    /// as many cases as today; (c) the summed wall time of the five (two cores,
    /// `examples/transition.rs`, two alternated rounds, old, new, old, new) is at most
    /// 0.85 times today's by the medians. Reported beside it and not judging: the
    /// validated set's five cases.
    ///
    /// Measured (session 36, same binary, `QPREF=1e-4` against none): **not
    /// adopted**, by (a). (c) met: summed wall 117.0 / 93.5 s against 67.2 / 58.0 s
    /// (medians 105.3 -> 62.6 s, 0.59 x; per case in the second round 7.3 -> 5.2,
    /// 16.7 -> 9.5, 22.2 -> 12.9, 36.4 -> 21.1, 10.9 -> 9.3 s). Four cases reach
    /// today's optima, optimal; the clean flat inbound 6.11157 -> **6.61722** (+8.3
    /// %), optimal: its coarse solves take other paths, their best is another coarse
    /// optimum (the 10 s start re-timed, against the 10 s active-set copy re-timed),
    /// whose refinement ends at 14.42887, and the search on the fine mesh from the 5 s
    /// fine start (7.90553) finds 6.61722 but not 6.11157. (b) was not run. Kept as
    /// an option; the variant on the fine mesh alone is
    /// [`crate::solve::FINE_QP_REFINEMENT_BELOW_KKT`].
    pub qp_refinement_below_kkt: Option<f64>,
    /// The KKT measure at or below which an iterate's QP is first tried on the last
    /// QP's active set, with [`SqpSettings::active_set_tries`] corrections where those
    /// are set and [`ACTIVE_SET_TRIES_BELOW_KKT`] otherwise (`None`, the default:
    /// every QP as `active_set_tries` says). A single solve takes
    /// [`crate::solve::SINGLE_QP_ACTIVE_SET_BELOW_KKT`] (1e-1) where the caller gives
    /// none; the multi-start's solves none (the rules and figures before
    /// [`crate::solve::SINGLE_QP_ACTIVE_SET_BELOW_KKT`]).
    pub qp_active_set_below_kkt: Option<f64>,
}

/// The active-set corrections of the QPs below [`SqpSettings::qp_active_set_below_kkt`]
/// where [`SqpSettings::active_set_tries`] is 0 (the number of
/// [`crate::solve::COARSE_ACTIVE_SET_TRIES`]).
pub const ACTIVE_SET_TRIES_BELOW_KKT: usize = 6;

/// The fraction by which the violation must fall over [`SqpSettings::stall_iterations`]
/// consecutive elastic iterations for a solve to go on.
pub const STALL_DECREASE: f64 = 0.1;

/// How an element Hessian's negative eigenvalues are made positive (every eigenvalue is
/// then floored at `1e-6` of the largest magnitude, and at `1e-6`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Convexify {
    /// `|lambda|`: a negative curvature keeps its size as the step's curvature along
    /// that direction (the default; see the measurements at the convexification).
    ///
    /// Rule for a scaled mirror, written before the paper cases were run with it (the
    /// slats flat inbound's descent phase, seen before: full steps led by the elevator
    /// rates, 2..5 scaled units, each gaining ~0.4 of objective; `Clip` took that case
    /// in 224 iterations against 300): negative eigenvalues become `beta |lambda|`
    /// (floored as now), `beta` from {0.1, 0.3} replacing Mirror's 1 if, over the five
    /// paper cases each the best of the three starts then in `START_FACTORS` (1, 0.7, 1.6),
    /// (a) no reported objective at 24 or at 80 nodes is higher than Mirror's by more
    /// than 1e-4 relative, and (b) the summed wall time at 80 nodes (two cores, the
    /// starts in parallel, alternated with Mirror's runs) is at most 0.9 times Mirror's,
    /// or at least one objective is lower by more than 1e-3 relative with the summed
    /// wall at most 1.25 times; of two that pass, the faster.
    ///
    /// Measured (`examples/transition.rs`, the negative eigenvalues scaled in a local
    /// build; two cores): at 24 nodes Mirror / 0.3 / 0.1 reach 1.47199 for all, 2.44958
    /// for all, 62.09330 for all, slats flat 34.49484 / **45.85722** / **45.85722** and
    /// flaps and slats 5.59451 / 5.34356 / 5.34356; at 80 nodes Mirror / 0.3 the same
    /// objectives (1.40174, 2.42290, 39.62209, 27.65859, 10.46354) in 80.3 / 65.9 s
    /// summed wall (0.82 x; the slats flat inbound 29.1 / 22.4 s). Both fail (a) on the
    /// 24-node slats flat inbound: **not adopted**, Mirror kept.
    ///
    /// Rule for the same question under the coarse-to-fine multi-start (session 18,
    /// written before any of the variants was run with it; what was seen before: the
    /// flat inbounds' fine solves spend most of their 200..270 iterations in full
    /// steps that each gain ~0.1..0.4 of objective, the mirrored curvature, not the
    /// trust region, keeping the steps short): negative eigenvalues become `beta
    /// |lambda|` (floored as now) with `beta` from {0.3, 0.1, 0 (`Clip`)}, replacing
    /// Mirror's 1 if, over the five paper cases each solved by the default multi-start
    /// at 80 nodes (`solve::START_FACTORS`, coarse to fine), (a) no reported objective
    /// is higher than Mirror's by more than 1e-4 relative, (b) at 24 nodes (the
    /// global-quality test's mesh, `tests/python/test_global_quality.py`) the number
    /// of cases where IPOPT from the same starts is lower does not grow (one today),
    /// and (c) the summed wall time at 80 nodes (two cores, alternated with Mirror's
    /// runs) is at most 0.85 times Mirror's; of several that pass, the fastest.
    ///
    /// Measured (`examples/transition.rs`, the scaled mirror in a local build, two
    /// cores; 0.1 failed (b) at 24 nodes and was not run at 80): **not adopted**,
    /// Mirror kept. At 24 nodes Mirror / 0.3 / 0.1 / 0 report 1.46258 for all;
    /// 2.45828 / 2.46046 / **2.47175** / 2.45828 (IPOPT's best 2.460465); 44.21208 /
    /// 44.21208 / 44.21208 / 39.61992 (60.378); 36.92875 / 24.42714 / 24.42714 /
    /// 24.46892 (18.400: lower than all); 6.20873 / 6.79575 / **8.22516** / 6.24077
    /// (6.841). At 80 nodes Mirror / 0.3 / 0: 1.39360 for all; 2.43516 / 2.43468 /
    /// 2.43516; 45.06207 for all; 30.40531 for all; 10.64991 / **11.98568** /
    /// 10.60166, so 0.3 fails (a); summed wall of the two alternated rounds 56.7, 58.0
    /// / 50.3, 50.7 / 61.5, 57.2 s, so 0 (clipping) fails (c) at 1.03 x (fewer
    /// iterations on the flat inbounds, 601 -> 470 clean, 728 -> 645 slats, but 507 ->
    /// 683 on the fastest inbound).
    ///
    /// Rule for an adaptive scale (session 18, written before it was run, after the
    /// fixed scales above): `beta` starts at 1, is halved after every full step the
    /// line search accepts (down to 0.05) and multiplied by 4 after a shorter one (up
    /// to 1), and scales the negative eigenvalues at each exact refresh, so that a
    /// solve marching along a valley in accepted full steps lets the QP follow the
    /// negative curvature further (the trust region then bounds the step), and one
    /// whose steps are cut returns to the mirror. Adopted by the same (a), (b) and (c)
    /// as the fixed scales.
    ///
    /// Measured (two cores, two alternated rounds): **not adopted**, by (a); kept as
    /// [`Convexify::Adaptive`]. (b) met: at 24 nodes 1.46258, 2.46046 (IPOPT's best
    /// 2.460465), 39.61533 (lower than Mirror's 44.21208), 21.72315 (lower than 36.92875;
    /// IPOPT's 18.400 still lower), 6.20873: IPOPT lower on one case, as with Mirror.
    /// (c) met: 33.6 / 34.2 s against 47.1 / 45.3 s (0.73 x; the fastest inbound 3.9
    /// against 11.3 s, 267 against 507 SQP iterations over its seven solves). (a) not
    /// met: 1.39360, 2.43468 (lower), 45.06207, 30.40531 the same or lower, but
    /// flaps+slats 10.65326 against 10.64991 (3.1e-4 higher).
    #[default]
    Mirror,
    /// `max(lambda, floor)`: negative curvature becomes the floor.
    Clip,
    /// As `Mirror` on each element's own variables, but the curvature of the
    /// variables that several elements share (the transition's final time) kept as the
    /// elements' signed sum: with `B_e` element `e`'s own block mirrored, `C_e` its
    /// exact coupling to the shared variables and `S_e` its exact shared block, the
    /// Schur complement `sum_e (S_e - C_e' B_e^-1 C_e)` of the assembled Hessian is
    /// mirrored and floored as one matrix, and each element's shared block set to
    /// `C_e' B_e^-1 C_e` plus an equal share of it. The assembled Hessian is then
    /// positive definite with the exact coupling and the exact net curvature of the
    /// shared variables (up to the mirroring of the complement); element-wise
    /// mirroring instead adds up every element's |curvature| of a shared variable
    /// (measured at the flat slats inbound, 80 nodes: `d2L/dt_f2` summed exactly
    /// -18e-3..-8.0 over the first 40 iterations, mirrored element by element
    /// 1.0e3..3.4e3). Applied when every element that holds a shared variable holds
    /// all of them (else as `Mirror`).
    ///
    /// Rule for making it the default, written before the paper cases were run with
    /// it: over the five paper cases at 80 nodes (outbound clean fastest, inbound
    /// clean fastest, flat inbounds clean, slats, flaps and slats), each the best of
    /// the three starts then in `START_FACTORS` (1, 0.7, 1.6), adopted if (a) the summed
    /// wall time is lower and no reported objective is higher by more than 1e-4
    /// relative, or (b) no reported objective is higher by more than 1e-4 relative, at
    /// least one is lower by more than 1e-3 relative, and the summed wall time is at
    /// most 1.25 times `Mirror`'s.
    ///
    /// Measured (`examples/transition.rs`, `SHARED=1`, two cores, the three starts in
    /// parallel), Mirror / Shared: wall 3.4 / 5.5 s, 12.6 / 24.2 s, 13.1 / 22.2 s,
    /// 24.5 / 23.1 s, 9.0 / 20.6 s (62.5 / 95.7 s in all); objectives 1.401739 /
    /// 1.401739, 2.440341 / **2.422895**, 39.622087 / 39.622087, 27.658586 / 37.585420,
    /// 10.463540 / 14.377485; SQP iterations of the three starts 69 / 109, 324 / 815,
    /// 393 / 804, 865 / 801, 281 / 685. Neither (a) nor (b) holds (two objectives
    /// higher, 1.5 x the time): **not adopted**, kept as an option (it finds the lower
    /// clean fastest inbound). The exact net curvature of the final time is not what
    /// holds the flat inbounds to ~0.3 of objective per iteration.
    ///
    /// Also measured in that session and not kept: the exact Hessian with `rho J_e'J_e`
    /// added (an augmented-Lagrangian convexification, `rho` raised until a QDLDL
    /// factorisation has only positive pivots, the QP's active set counted as
    /// equalities). Used everywhere it ends the clean fastest outbound (one start, 80
    /// nodes) at a line-search failure after 45 iterations (Mirror: optimal in 22);
    /// used only near a solution (violation <= 1e-3, KKT <= 1e-2) acceptable in 28
    /// iterations and 2.8 s against optimal in 22 and 1.1 s, and the slats flat
    /// inbound at the iteration limit (J 27.66123 against optimal 27.65859 in 299).
    /// Measured cause: the reduced Hessian is nearly singular (QP steps 25..36 scaled
    /// units against ~0.2), and the `rho` it needs (1e3..7e5, against `J_e'J_e`
    /// diagonals up to 2.9e4 from the final time's column) makes Clarabel's QPs 2..5 x
    /// longer and leaves the KKT residual at ~1e-5.
    ///
    /// Measured in session 18 and not kept: the stage-wise convexification of
    /// Verschueren, Zanon, Quirynen and Diehl (SIAM J. Optim. 27, 2017), which moves
    /// curvature between neighbouring shooting intervals so that each element is
    /// positive semi-definite while the Hessian along the linearised dynamics stays
    /// exact where it is positive definite (backwards from the last node: `M = H_e +
    /// T_e' P T_e`, the rate block `M_vv` mirrored only where indefinite, `P` the
    /// Schur complement on `(y_e, t_f)`; exact element Hessians at every iteration).
    /// As published it fails on the paper cases: at the second iteration of the clean
    /// fastest inbound (80 nodes, one start) `P`'s most negative eigenvalue grows
    /// from -1.4e5 at the last interval to -3.5e28 at the eighth (the negative state
    /// curvature of the far-from-optimal multipliers carried back through the
    /// unstable hover), the mirrored rate blocks reach 1e26 and Clarabel fails
    /// (`qp_failure` after 2 iterations; the clean fastest outbound after 3). Applied
    /// only where every rate block and the first interval's free block are positive
    /// definite (Mirror otherwise) it never applies: the last interval's rate block is
    /// indefinite at every iteration of both cases (the final-trim rows fix 7 of
    /// node N's 9 states, which the recursion does not see); with `rho C'C` of those
    /// rows added to the last node's block (`rho` 1e2..1e4 of its largest entry) the
    /// first indefinite rate block moves to intervals 56..66 of the inbound (71 of
    /// the outbound), where bounds and path rows are active. Either way the solve ran
    /// Mirror with exact element Hessians at every iteration: 134 iterations, 12.8..15.8
    /// s for the inbound (193 and 13.6 s with the default refresh) and 57 iterations,
    /// 6.1 s for the outbound (22 and 1.9 s); the outbound's optimum the same (1.39360),
    /// the inbound's another, higher one (2.50555 against 2.49521). Making it apply needs the QP's active set in the
    /// recursion (penalties on the active rows, with the multipliers corrected), which
    /// is the augmented-Lagrangian variant above with its nearly singular reduced
    /// Hessian.
    Shared,
    /// As `Mirror`, with the mirrored negative eigenvalues scaled by a factor that
    /// follows the line search: halved after every accepted full step (down to 0.05),
    /// multiplied by 4 after a shorter one (up to 1), applied at each exact refresh (the
    /// rule and the measurement at `Mirror`). Not the default: at 80 nodes it reached
    /// the five paper cases' optima in 0.73 x the wall time, but the flaps and slats
    /// flat inbound's 3.1e-4 higher (10.65326 against 10.64991), against the rule's
    /// 1e-4. Checked afterwards on the `validated` model set's five cases (held out, one
    /// round each, two cores): 71.7 s against 106.0 s (0.68 x), every optimum the same
    /// or lower (inbound fastest 2.39073 against 2.40110, clean flat 58.44807 against
    /// 60.11422; outbound 1.49166, slats 44.39796, flaps+slats 12.90599 the same). That
    /// check came after the rule's verdict and does not change it.
    ///
    /// Explored in session 20 and dropped before any rule was committed (a local
    /// build, the 24-node clean fastest outbound from one start, where Mirror is
    /// optimal in 23 iterations): the exact Hessian unmodified plus `rho J_e' J_e +
    /// delta I` (`delta` the smallest of an IPOPT-like sequence making the assembled
    /// matrix definite by its LDL' pivots, the QP's equality multipliers corrected by
    /// `rho J_e d`), motivated by the spectra along IPOPT's path on the 24-node slats
    /// flat inbound (full-space smallest eigenvalue -701..-101 839, on the equality
    /// null space -4.1..-116, with `rho` 1e4 -5.6..-193). Without a cap the shift grew
    /// with the multipliers (1e2 -> 2e16 in eight iterations); capped at 1e4 (mirroring
    /// beyond), `rho` 1e4 gave shifts 0.02..0.4 and full steps that zig-zag (the
    /// violation alternating 1e-3 / 5e-3) and `rho` 1e2 shifts 500..3 000 and steps
    /// gaining 1e-4 of objective each: both at the 300-iteration limit.
    Adaptive,
}

impl Convexify {
    /// Every variant, in the order of [`Convexify::NAMES`].
    pub const ALL: [Convexify; 4] = [
        Convexify::Mirror,
        Convexify::Clip,
        Convexify::Shared,
        Convexify::Adaptive,
    ];
    /// The names as written in files and on the command line.
    pub const NAMES: [&'static str; 4] = ["mirror", "clip", "shared", "adaptive"];
}

impl std::str::FromStr for Convexify {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::NAMES
            .iter()
            .position(|n| n.eq_ignore_ascii_case(s.trim()))
            .map(|k| Self::ALL[k])
            .ok_or_else(|| {
                format!(
                    "unknown Hessian convexification '{s}' (expected one of {})",
                    Self::NAMES.join(", ")
                )
            })
    }
}

/// Which Hessian of the Lagrangian the QP uses.
///
/// Rule for the objective's element Hessians (issue 15, session 22; written before it
/// was run by the default multi-start): a generalised Gauss-Newton Hessian, every
/// element's Hessian of its objective share alone (the multipliers' constraint
/// curvature dropped), convexified as the Lagrangian's is. Seen before, in a local
/// exploratory build, one start (5 s) at 80 nodes, the objective's Hessians at every
/// iteration / at the refreshes with the BFGS updates between: outbound clean fastest
/// 22 -> 156 / 29 SQP iterations, the same J; inbound clean fastest 193 -> 145 / 55,
/// J 2.49521 -> 2.49725 / 2.49777; clean flat inbound 159 -> 49 / 74, the same J;
/// slats flat 273 -> 110 / 149, the same J; flaps and slats flat (at the refreshes
/// only) 58 -> 253, J 21.418 -> 16.468. The candidates: the objective's Hessians with
/// `hessian_refresh` 1 (every iteration) and 3 (today's BFGS between). One replaces
/// `ExactElements` as the default if, over the five paper cases each solved by the
/// default multi-start at 80 nodes (`solve::START_FACTORS`, coarse to fine), (a) no
/// reported objective is higher than today's by more than 1e-4 relative, (b) at 24
/// nodes the number of cases where IPOPT's best from the same starts
/// (`tests/python/test_global_quality.py`: 1.46258, 2.460465, 60.378, 18.400, 6.841)
/// is lower than the reported objective does not grow (one today, the slats flat
/// inbound), and (c) the summed wall time at 80 nodes (two cores, two alternated
/// rounds with today's) is at most 0.85 times today's; of two that pass, the faster.
///
/// Measured (session 22, `GN=1` and `GN=1 REFRESH=1` of `examples/transition.rs`, two
/// cores, one round; (a) decides it, so the second round and the 24-node runs were not
/// needed): **neither adopted**, by (a). Summed wall of the five cases: today's 48.1 s,
/// every iteration 56.4 s, at the refreshes 31.7 s (0.66 x). Objectives: 1.39360,
/// 2.43516, 45.06207 and 30.40531 for all three (every iteration: the fastest inbound
/// `acceptable`), but the flaps and slats flat inbound 10.64991 today against 18.13420
/// (every iteration) and 11.98568 (at the refreshes; the neighbouring optimum the scaled
/// mirror 0.3 found in session 18). SQP iterations of the five cases' seven solves,
/// today / every iteration / at the refreshes: 156 / 589 / 194, 507 / 745 / 308, 601 /
/// 166 / 240, 728 / 877 / 494, 432 / 630 / 545; the Hessians' time falls from 25 s of
/// CPU to 1..5 s (the objective's Hessians need no shooting). Kept as an option.
///
/// Rule for the objective's Hessians on the fine mesh only (session 22; written after
/// the measurement above and after reading its starts' outcomes, before this candidate
/// was run). Seen: with the objective's Hessians everywhere the coarse starts end in
/// other optima (the flaps and slats flat inbound's coarse best 7.52257 against
/// 6.20873, refined to 11.98568 against 10.64991), while the 5 s start on the 80-node
/// mesh reaches today's fine optimum in fewer iterations on three cases (clean flat
/// 159 -> 74, slats flat 273 -> 149, outbound 22 -> 29 the other way) and another on two
/// (inbound fastest 2.49521 -> 2.49777, flaps and slats flat 21.418 -> 16.468, neither
/// the reported one). The candidate: the coarse starts as today (mirrored element
/// Hessians), the two solves on the solve's mesh (the refinement of the coarse best and
/// the 5 s start) with the objective's Hessians at the refreshes and the BFGS updates
/// between. Adopted as the default multi-start if (a) over the five paper cases at 80
/// nodes (the paper model set) no reported objective is higher than today's by more
/// than 1e-4 relative, (b) the same holds on the `validated` model set's five cases
/// (held out: none of its solves has been run with the objective's Hessians), and (c)
/// the summed wall time of the paper set's five cases at 80 nodes (two cores, two
/// alternated rounds) is at most 0.85 times today's. At 24 nodes the default solve has
/// no fine mesh, so the global-quality count there cannot change.
///
/// Measured (session 22): **adopted**, (a), (b) and (c) met: every objective of both
/// sets the same, 0.74 x the wall time (figures at
/// [`crate::solve::FINE_HESSIAN`], with a fallback found needed afterwards).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum HessianKind {
    /// Element Hessians of the element Lagrangians, exact where the NLP gives them
    /// ([`Nlp::element_hessian`]; the transition NLP does, by second-order dual
    /// numbers) and by second-order finite differences otherwise, eigenvalues made
    /// positive ("convexified exact" Hessian); BFGS where unavailable.
    #[default]
    ExactElements,
    /// Partitioned damped BFGS only.
    Bfgs,
    /// A generalised Gauss-Newton Hessian: the element Hessians of the objective's
    /// shares alone (the element Lagrangians with every multiplier zero, so the
    /// constraints' curvature is dropped), made positive as `ExactElements`' are, at the
    /// same refreshes, with the same BFGS updates between. Not the SQP's default; the
    /// default multi-start's solves on the fine mesh take it
    /// ([`crate::solve::FINE_HESSIAN`]; the rules and measurements above).
    Objective,
}

impl HessianKind {
    /// Short name, as in a start's outcome: `exact element`, `BFGS`, `objective`.
    pub fn name(self) -> &'static str {
        match self {
            HessianKind::ExactElements => "exact element",
            HessianKind::Bfgs => "BFGS",
            HessianKind::Objective => "objective",
        }
    }
}

impl Default for SqpSettings {
    fn default() -> Self {
        SqpSettings {
            tol: 1e-6,
            tol_constraint: 1e-6,
            tol_acceptable: 1e-4,
            max_iter: 300,
            max_time_s: 600.0,
            hessian: HessianKind::ExactElements,
            hessian_refresh: 3,
            trust_radius: 1.0,
            convexify: Convexify::Mirror,
            damping: 0.0,
            restoration_max_iter: 0,
            stall_iterations: 20,
            active_set_tries: 0,
            retime_rounds: crate::solve::RETIME_ROUNDS,
            qp_refinement_below_kkt: None,
            qp_active_set_below_kkt: None,
        }
    }
}

impl SqpSettings {
    /// Checks the settings: positive finite tolerances, at least one iteration, a
    /// positive time limit (infinity allowed), a positive finite trust radius, a
    /// finite, non-negative damping and a refinement threshold >= 0 where one is
    /// given; the message names the field and its value.
    pub fn validate(&self) -> Result<(), String> {
        let positive = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(format!(
                    "SQP setting {name} = {v}: a positive number expected"
                ))
            }
        };
        positive("tol", self.tol)?;
        positive("tol_constraint", self.tol_constraint)?;
        positive("tol_acceptable", self.tol_acceptable)?;
        positive("trust_radius", self.trust_radius)?;
        if self.max_iter == 0 {
            return Err("SQP setting max_iter = 0: at least one iteration expected".into());
        }
        if !(self.max_time_s > 0.0) {
            return Err(format!(
                "SQP setting max_time_s = {}: a positive number of seconds expected",
                self.max_time_s
            ));
        }
        if !(self.damping.is_finite() && self.damping >= 0.0) {
            return Err(format!(
                "SQP setting damping = {}: a finite number >= 0 expected",
                self.damping
            ));
        }
        for (name, v) in [
            ("qp_refinement_below_kkt", self.qp_refinement_below_kkt),
            ("qp_active_set_below_kkt", self.qp_active_set_below_kkt),
        ] {
            if let Some(k) = v {
                if !(k >= 0.0) {
                    return Err(format!("SQP setting {name} = {k}: a number >= 0 expected"));
                }
            }
        }
        Ok(())
    }
}

/// Final status of a solve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SqpStatus {
    /// KKT conditions met to `tol`.
    Optimal,
    /// Stopped (line search or iteration limit) at a point meeting `tol_acceptable`.
    Acceptable,
    /// Iteration limit.
    IterationLimit,
    /// Time limit.
    TimeLimit,
    /// The elastic QP could not reduce the constraint violation: locally infeasible.
    LocallyInfeasible {
        /// The most violated constraint.
        most_violated: String,
        /// Its violation.
        violation: f64,
    },
    /// The line search found no acceptable step.
    LineSearchFailure,
    /// The elastic QP's steps stopped reducing the constraint violation
    /// ([`SqpSettings::stall_iterations`]): not shown infeasible, but going nowhere.
    Stalled,
    /// Clarabel failed on the QP.
    QpFailure(String),
    /// A model evaluation produced a non-finite number.
    NonFinite {
        /// Which quantity (objective, a named constraint or Jacobian entry) and the
        /// variables it depends on.
        what: String,
    },
    /// Stopped by the caller's cancel flag (e.g. Ctrl-C).
    Interrupted,
}

impl SqpStatus {
    /// Short name.
    pub fn name(&self) -> &'static str {
        match self {
            SqpStatus::Optimal => "optimal",
            SqpStatus::Acceptable => "acceptable",
            SqpStatus::IterationLimit => "iteration_limit",
            SqpStatus::TimeLimit => "time_limit",
            SqpStatus::LocallyInfeasible { .. } => "locally_infeasible",
            SqpStatus::LineSearchFailure => "line_search_failure",
            SqpStatus::Stalled => "stalled",
            SqpStatus::QpFailure(_) => "qp_failure",
            SqpStatus::NonFinite { .. } => "non_finite",
            SqpStatus::Interrupted => "interrupted",
        }
    }
    /// Whether the result is a usable optimum.
    pub fn success(&self) -> bool {
        matches!(self, SqpStatus::Optimal | SqpStatus::Acceptable)
    }
}

impl std::fmt::Display for SqpStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SqpStatus::LocallyInfeasible {
                most_violated,
                violation,
            } => write!(
                f,
                "locally_infeasible (most violated: {most_violated}, by {violation:.3e})"
            ),
            SqpStatus::QpFailure(m) => write!(f, "qp_failure ({m})"),
            SqpStatus::NonFinite { what } => write!(f, "non_finite: {what}"),
            s => f.write_str(s.name()),
        }
    }
}

/// What the observer sees after each iteration.
#[derive(Debug, Clone, PartialEq)]
pub struct IterationInfo {
    /// Iteration number (1-based).
    pub iteration: usize,
    /// Objective.
    pub objective: f64,
    /// Largest constraint violation.
    pub violation: f64,
    /// Scaled stationarity.
    pub kkt: f64,
    /// Step length taken.
    pub step: f64,
    /// Whether the elastic QP was used.
    pub elastic: bool,
    /// The constraint with the largest violation (its name, as in
    /// [`SqpStatus::LocallyInfeasible`]).
    pub most_violated: String,
}

/// Result of a solve: always the best iterate, with its status.
#[derive(Debug, Clone)]
pub struct SqpResult {
    /// Status.
    pub status: SqpStatus,
    /// The final (best) iterate.
    pub x: Vec<f64>,
    /// Objective there.
    pub objective: f64,
    /// Largest constraint violation there.
    pub violation: f64,
    /// Scaled stationarity there.
    pub kkt: f64,
    /// Equality multipliers.
    pub lambda: Vec<f64>,
    /// Inequality multipliers.
    pub mu: Vec<f64>,
    /// Iterations.
    pub iterations: usize,
    /// Wall time, s.
    pub time_s: f64,
    /// Time in Clarabel, s.
    pub qp_time_s: f64,
    /// Time in NLP function and derivative evaluations, s (Hessians included).
    pub eval_time_s: f64,
    /// Of which in the element Hessians, s.
    pub hessian_time_s: f64,
    /// QPs solved (the elastic ones apart).
    pub qp_solves: usize,
    /// Of which solved on a predicted active set ([`SqpSettings::active_set_tries`]).
    pub qp_active_set_solves: usize,
}

#[derive(Clone)]
struct State {
    x: Vec<f64>,
    f: f64,
    grad: Vec<f64>,
    ceq: Vec<f64>,
    cin: Vec<f64>,
    jac: Vec<f64>,
    lambda: Vec<f64>,
    mu: Vec<f64>,
    mu_lo: Vec<f64>,
    mu_hi: Vec<f64>,
}

/// The identity split among the elements: each element's share of a variable held by
/// `share[i]` elements is `1/share[i]`.
fn initial_elements(blocks: &[Vec<usize>], share: &[usize]) -> Vec<nalgebra::DMatrix<f64>> {
    blocks
        .iter()
        .map(|bl| {
            nalgebra::DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(
                bl.len(),
                bl.iter().map(|&i| 1.0 / share[i] as f64),
            ))
        })
        .collect()
}

/// The solver.
#[derive(Debug)]
pub struct Sqp<'a, P: Nlp + ?Sized> {
    nlp: &'a P,
    settings: SqpSettings,
    structure: Vec<(usize, usize)>,
    // per block, the local positions of the NLP's damped variables (empty without
    // `SqpSettings::damping`)
    damped: Vec<Vec<usize>>,
    blocks: Vec<Vec<usize>>,
    // for each Jacobian entry: (element, local column) of the row's element
    entry_elem: Vec<(usize, usize)>,
    hess_entries: Vec<(usize, usize)>,
    b: Vec<nalgebra::DMatrix<f64>>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    eval_time: f64,
    hess_time: f64,
    /// [`Convexify::Adaptive`]'s current scale of the negative curvature.
    beta: f64,
    cancel: Option<&'a std::sync::atomic::AtomicBool>,
    /// The element matrices of the start (shares of the identity).
    b_start: Vec<nalgebra::DMatrix<f64>>,
    /// For [`Convexify::Shared`]: per element, the local positions of its own and of
    /// its shared variables (in the order of the shared list), and how many elements
    /// hold the shared variables; `None` where the rule does not apply.
    shared: Option<SharedSplit>,
}

/// The split of the element blocks into own and shared variables.
#[derive(Debug, Clone)]
struct SharedSplit {
    own: Vec<Vec<usize>>,
    shared: Vec<Vec<usize>>,
    holders: usize,
}

impl SharedSplit {
    /// The split when every element holding a shared variable holds all of them.
    fn new(blocks: &[Vec<usize>], share: &[usize]) -> Option<Self> {
        let mut all: Vec<usize> = (0..share.len()).filter(|&i| share[i] > 1).collect();
        all.sort_unstable();
        if all.is_empty() {
            return None;
        }
        let mut own = Vec::with_capacity(blocks.len());
        let mut shared = Vec::with_capacity(blocks.len());
        let mut holders = 0;
        for b in blocks {
            let o: Vec<usize> = (0..b.len()).filter(|&a| share[b[a]] <= 1).collect();
            let mut sh: Vec<usize> = (0..b.len()).filter(|&a| share[b[a]] > 1).collect();
            sh.sort_by_key(|&a| b[a]);
            if !sh.is_empty() {
                let vars: Vec<usize> = sh.iter().map(|&a| b[a]).collect();
                if vars != all {
                    return None;
                }
                holders += 1;
            }
            own.push(o);
            shared.push(sh);
        }
        Some(SharedSplit {
            own,
            shared,
            holders,
        })
    }
}

impl std::fmt::Debug for State {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "State(f {})", self.f)
    }
}

fn inf_norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

impl<'a, P: Nlp + ?Sized> Sqp<'a, P> {
    /// Prepares a solver for an NLP.
    pub fn new(nlp: &'a P, settings: SqpSettings) -> Self {
        let n = nlp.n();
        let elements = nlp.elements();
        let structure = nlp.jacobian_structure();
        let m = nlp.m_eq() + nlp.m_ineq();
        let mut row_elem = vec![usize::MAX; m];
        let mut blocks = Vec::with_capacity(elements.len());
        for (e, (vars, rows)) in elements.iter().enumerate() {
            for &r in rows {
                row_elem[r] = e;
            }
            blocks.push(vars.clone());
        }
        // a variable in no element gets an element of its own
        let mut covered = vec![false; n];
        for b in &blocks {
            for &i in b {
                covered[i] = true;
            }
        }
        for (i, c) in covered.iter().enumerate() {
            if !c {
                blocks.push(vec![i]);
            }
        }
        let entry_elem: Vec<(usize, usize)> = structure
            .iter()
            .map(|&(r, c)| {
                let e = row_elem[r];
                let local = if e == usize::MAX {
                    usize::MAX
                } else {
                    blocks[e].iter().position(|&v| v == c).unwrap_or(usize::MAX)
                };
                (e, local)
            })
            .collect();
        let mut hess_entries = Vec::new();
        for b in &blocks {
            for (a, &i) in b.iter().enumerate() {
                for &j in &b[a..] {
                    hess_entries.push((i.min(j), i.max(j)));
                }
            }
        }
        // variables shared by several elements: split the initial identity among them
        let mut share = vec![0usize; n];
        for b in &blocks {
            for &i in b {
                share[i] += 1;
            }
        }
        let b = initial_elements(&blocks, &share);
        let b_start = b.clone();
        let shared = if settings.convexify == Convexify::Shared {
            SharedSplit::new(&blocks, &share)
        } else {
            None
        };
        let (lo, hi) = nlp.bounds();
        // each block's local positions of the damped variables (none without damping)
        let damped = if settings.damping > 0.0 {
            let mut is_damped = vec![false; n];
            for i in nlp.damped_variables() {
                if i < n {
                    is_damped[i] = true;
                }
            }
            blocks
                .iter()
                .map(|b| (0..b.len()).filter(|&l| is_damped[b[l]]).collect())
                .collect()
        } else {
            Vec::new()
        };
        Sqp {
            nlp,
            settings,
            structure,
            damped,
            blocks,
            entry_elem,
            hess_entries,
            b,
            lo,
            hi,
            eval_time: 0.0,
            hess_time: 0.0,
            beta: 1.0,
            cancel: None,
            b_start,
            shared,
        }
    }

    fn evaluate(&mut self, x: Vec<f64>) -> State {
        let t0 = std::time::Instant::now();
        let p = self.nlp;
        let (n, me, mi) = (p.n(), p.m_eq(), p.m_ineq());
        let f = p.objective(&x);
        let mut grad = vec![0.0; n];
        p.gradient(&x, &mut grad);
        let mut ceq = vec![0.0; me];
        let mut cin = vec![0.0; mi];
        p.constraints(&x, &mut ceq, &mut cin);
        let mut jac = vec![0.0; self.structure.len()];
        p.jacobian_values(&x, &mut jac);
        self.eval_time += t0.elapsed().as_secs_f64();
        State {
            x,
            f,
            grad,
            ceq,
            cin,
            jac,
            lambda: vec![0.0; me],
            mu: vec![0.0; mi],
            mu_lo: vec![0.0; n],
            mu_hi: vec![0.0; n],
        }
    }

    fn merit_parts(&mut self, x: &[f64]) -> (f64, f64, bool) {
        let t0 = std::time::Instant::now();
        let p = self.nlp;
        let f = p.objective(x);
        let mut ceq = vec![0.0; p.m_eq()];
        let mut cin = vec![0.0; p.m_ineq()];
        p.constraints(x, &mut ceq, &mut cin);
        self.eval_time += t0.elapsed().as_secs_f64();
        let v = l1_violation(&ceq, &cin);
        let finite = f.is_finite() && v.is_finite();
        (f, v, finite)
    }

    fn violation(s: &State) -> f64 {
        inf_norm(&s.ceq).max(s.cin.iter().fold(0.0f64, |m, g| m.max(-g)))
    }

    /// Gradient of the Lagrangian with the given multipliers.
    fn grad_lagrangian(
        &self,
        s: &State,
        lambda: &[f64],
        mu: &[f64],
        mu_lo: &[f64],
        mu_hi: &[f64],
    ) -> Vec<f64> {
        let me = self.nlp.m_eq();
        let mut g = s.grad.clone();
        for (k, &(r, c)) in self.structure.iter().enumerate() {
            if r < me {
                g[c] += s.jac[k] * lambda[r];
            } else {
                g[c] -= s.jac[k] * mu[r - me];
            }
        }
        for i in 0..g.len() {
            g[i] += mu_hi[i] - mu_lo[i];
        }
        g
    }

    /// Replaces every element matrix by its Hessian (the NLP's exact element Hessian,
    /// else second differences of its element Lagrangian), with eigenvalues mirrored
    /// and floored to stay positive definite. Returns false when the NLP does not
    /// provide element Lagrangians.
    fn exact_hessians(&mut self, s: &State) -> bool {
        let p = self.nlp;
        let n_el = p.elements().len();
        if self.settings.hessian == HessianKind::Bfgs
            || p.element_lagrangian(&s.x, 0, &s.lambda, &s.mu).is_none()
        {
            return false;
        }
        let t0 = std::time::Instant::now();
        // elements are independent: evaluated in parallel, each with the same arithmetic
        // whatever the thread count (bit-identical results)
        use rayon::prelude::*;
        let blocks = &self.blocks;
        let convexify = self.settings.convexify;
        let beta = self.beta;
        let objective_only = self.settings.hessian == HessianKind::Objective;
        // each element's exact Hessian, None where it is not finite
        let exact: Vec<Option<nalgebra::DMatrix<f64>>> = (0..n_el.min(blocks.len()))
            .into_par_iter()
            .map(|e| {
                let hm = if objective_only {
                    p.element_objective_hessian(&s.x, e).unwrap_or_else(|| {
                        let (zl, zm) = (vec![0.0; s.lambda.len()], vec![0.0; s.mu.len()]);
                        fd_element_hessian(p, &s.x, &blocks[e], e, &zl, &zm)
                    })
                } else {
                    match p.element_hessian(&s.x, e, &s.lambda, &s.mu) {
                        Some(hm) => hm,
                        None => fd_element_hessian(p, &s.x, &blocks[e], e, &s.lambda, &s.mu),
                    }
                };
                hm.iter().all(|v| v.is_finite()).then_some(hm)
            })
            .collect();
        if let Some(split) = &self.shared {
            // all elements or none: the complement needs every element's share
            if exact.iter().all(|h| h.is_some()) {
                let exact: Vec<nalgebra::DMatrix<f64>> = exact.into_iter().flatten().collect();
                if let Some(new) = shared_convexified(&exact, split) {
                    for (e, m) in new.into_iter().enumerate() {
                        self.b[e] = m;
                        self.damp(e);
                    }
                }
            }
            let dt = t0.elapsed().as_secs_f64();
            self.eval_time += dt;
            self.hess_time += dt;
            return true;
        }
        // convexify: eigenvalues mirrored (|lambda|), then floored at a small positive
        // value. Mirroring rather than clipping keeps the size of a negative curvature
        // as the step's curvature along that direction, so the QP does not run to the
        // trust region's edge along it (a clipped, tiny curvature would); on a convex
        // element both leave it unchanged. Clipping measured (issue 15), single start
        // at 80 nodes: fewer SQP iterations on the flat inbounds (slats 239 -> 175, the
        // validated set's flaps+slats 525 -> 375) and a lower inbound clean fastest
        // optimum from three starts (2.43060 against 2.46), but that solve 3.5 x slower
        // (8.6 -> 30.5 s, two starts at "acceptable") and, at 24 nodes, a worse clean
        // flat inbound optimum (59.116 against 35.458; IPOPT 56.975): no uniform gain,
        // not adopted. Both leave the iteration at a linear rate in these NLPs' flat
        // valleys (see `Convexify::Shared` for two Hessians measured against it since).
        let new: Vec<Option<nalgebra::DMatrix<f64>>> = exact
            .into_par_iter()
            .map(|h| h.map(|hm| convexified_scaled(hm, negative_scale(convexify, beta))))
            .collect();
        for (e, m) in new.into_iter().enumerate() {
            if let Some(m) = m {
                self.b[e] = m;
                self.damp(e);
            }
        }
        let dt = t0.elapsed().as_secs_f64();
        self.eval_time += dt;
        self.hess_time += dt;
        true
    }

    /// Adds [`SqpSettings::damping`] to the diagonal of element `e`'s damped variables
    /// (after a refresh of its matrix).
    fn damp(&mut self, e: usize) {
        if let Some(locals) = self.damped.get(e) {
            for &l in locals {
                self.b[e][(l, l)] += self.settings.damping;
            }
        }
    }

    /// Gradient of every element's Lagrangian share in its local variables (bounds are
    /// linear and carry no curvature).
    fn element_gradients(&self, s: &State, lambda: &[f64], mu: &[f64]) -> Vec<Vec<f64>> {
        let me = self.nlp.m_eq();
        let n_elem_nlp = self.nlp.elements().len();
        let mut g: Vec<Vec<f64>> = self.blocks.iter().map(|b| vec![0.0; b.len()]).collect();
        for (e, ge) in g.iter_mut().enumerate().take(n_elem_nlp) {
            self.nlp.element_objective_gradient(&s.x, e, ge);
        }
        for (k, &(r, _)) in self.structure.iter().enumerate() {
            let (e, local) = self.entry_elem[k];
            if e == usize::MAX || local == usize::MAX {
                continue;
            }
            let m = if r < me { lambda[r] } else { -mu[r - me] };
            g[e][local] += m * s.jac[k];
        }
        g
    }

    /// The elastic QP's step towards feasibility from `s`: no objective, the current
    /// Hessian as the step's metric, the violation penalised by 1, within the box
    /// `d_lo..d_hi`.
    fn feasibility_step(
        &self,
        qp: &mut TrustRegionQp,
        hv: &[f64],
        s: &State,
        d_lo: &[f64],
        d_hi: &[f64],
    ) -> crate::qp::QpSolution {
        qp.elastic().solve_elastic(
            &self.hess_entries,
            hv,
            &vec![0.0; s.x.len()],
            &self.structure,
            &s.jac,
            &s.ceq,
            &s.cin,
            d_lo,
            d_hi,
            1.0,
        )
    }

    /// The iterate at `x`, or the non-finite status naming where its values or
    /// derivatives are not finite.
    fn evaluate_finite(&mut self, x: Vec<f64>) -> Result<State, SqpStatus> {
        let s = self.evaluate(x);
        if s.f.is_finite() && s.grad.iter().chain(&s.jac).all(|v| v.is_finite()) {
            Ok(s)
        } else {
            Err(SqpStatus::NonFinite {
                what: self.non_finite_where(&s),
            })
        }
    }

    /// The verdict where no step makes progress from `s`: locally infeasible where its
    /// l1 violation is stationary, a line-search failure otherwise.
    fn no_progress_status(&self, qp: &mut TrustRegionQp, s: &State) -> SqpStatus {
        if self.infeasibility_stationary(qp, s) {
            let (row, v) = most_violated(s);
            SqpStatus::LocallyInfeasible {
                most_violated: self.nlp.constraint_name(row),
                violation: v,
            }
        } else {
            SqpStatus::LineSearchFailure
        }
    }

    /// Whether `s` is a stationary point of the l1 infeasibility: the linearised
    /// violation cannot be reduced by 0.1 % within a wide box (the elastic QP with a
    /// vanishing Hessian and no objective, i.e. its linear programme).
    fn infeasibility_stationary(&self, qp: &mut TrustRegionQp, s: &State) -> bool {
        let (n, me) = (s.x.len(), s.ceq.len());
        let w_lo: Vec<f64> = (0..n).map(|i| (self.lo[i] - s.x[i]).max(-1e3)).collect();
        let w_hi: Vec<f64> = (0..n).map(|i| (self.hi[i] - s.x[i]).min(1e3)).collect();
        let hv_small: Vec<f64> = self.hess_values().iter().map(|v| 1e-8 * v).collect();
        let r = qp.elastic().solve_elastic(
            &self.hess_entries,
            &hv_small,
            &vec![0.0; n],
            &self.structure,
            &s.jac,
            &s.ceq,
            &s.cin,
            &w_lo,
            &w_hi,
            1.0,
        );
        let theta = l1_violation(&s.ceq, &s.cin);
        r.status == QpStatus::Solved && {
            let mut lin: Vec<f64> = s.ceq.iter().chain(&s.cin).copied().collect();
            for (k, &(row, c)) in self.structure.iter().enumerate() {
                lin[row] += s.jac[k] * r.d[c];
            }
            let theta_lin = l1_violation(&lin[..me], &lin[me..]);
            theta_lin > (1.0 - 1e-3) * theta
        }
    }

    /// The scaled KKT residual: stationarity of the Lagrangian with the iterate's
    /// multipliers (bound multipliers only of the variables' real bounds: those of the
    /// trust region are dropped when the step is taken), and complementarity of the
    /// inequalities and of the real bounds.
    fn kkt(&self, s: &State) -> f64 {
        let gl = self.grad_lagrangian(s, &s.lambda, &s.mu, &s.mu_lo, &s.mu_hi);
        let stat = inf_norm(&gl) / inf_norm(&s.grad).max(1.0);
        let comp = s
            .cin
            .iter()
            .zip(&s.mu)
            .fold(0.0f64, |m, (g, u)| m.max((g * u).abs()));
        let mut comp_b = 0.0f64;
        for i in 0..s.x.len() {
            if s.mu_lo[i] != 0.0 {
                comp_b = comp_b.max((s.mu_lo[i] * (s.x[i] - self.lo[i])).abs());
            }
            if s.mu_hi[i] != 0.0 {
                comp_b = comp_b.max((s.mu_hi[i] * (self.hi[i] - s.x[i])).abs());
            }
        }
        stat.max(comp).max(comp_b)
    }

    /// Resets every element matrix to its share of the identity (the start).
    fn reset_hessian(&mut self) {
        self.b.clone_from(&self.b_start);
    }

    fn hess_values(&self) -> Vec<f64> {
        let mut v = Vec::with_capacity(self.hess_entries.len());
        for (bi, b) in self.blocks.iter().enumerate() {
            for a in 0..b.len() {
                for c in a..b.len() {
                    v.push(self.b[bi][(a, c)]);
                }
            }
        }
        v
    }

    /// Names the first non-finite quantity of an evaluation and the variables it
    /// depends on (for a transition: the node's state, controls and t_f).
    fn non_finite_where(&self, s: &State) -> String {
        let show = |cols: &[usize]| -> String {
            let v: Vec<String> = cols
                .iter()
                .take(16)
                .map(|&c| format!("x[{c}] = {:.6e}", s.x[c]))
                .collect();
            v.join(", ")
        };
        let row_cols = |row: usize| -> Vec<usize> {
            self.structure
                .iter()
                .filter(|(r, _)| *r == row)
                .map(|(_, c)| *c)
                .collect()
        };
        if !s.f.is_finite() {
            return format!("objective = {}", s.f);
        }
        if let Some(i) = s.grad.iter().position(|v| !v.is_finite()) {
            return format!("objective gradient at {}", show(&[i]));
        }
        let me = self.nlp.m_eq();
        let c = s.ceq.iter().chain(&s.cin).position(|v| !v.is_finite());
        let row = c.or_else(|| {
            s.jac
                .iter()
                .position(|v| !v.is_finite())
                .map(|k| self.structure[k].0)
        });
        match row {
            Some(r) => {
                let val = if r < me { s.ceq[r] } else { s.cin[r - me] };
                format!(
                    "constraint '{}' = {val} (or its Jacobian row) at {}",
                    self.nlp.constraint_name(r),
                    show(&row_cols(r))
                )
            }
            None => "an evaluation".into(),
        }
    }

    /// Stops the solve (status [`SqpStatus::Interrupted`]) at the start of the next
    /// iteration once `cancel` is set, e.g. by a Ctrl-C handler.
    pub fn with_cancel(mut self, cancel: Option<&'a std::sync::atomic::AtomicBool>) -> Self {
        self.cancel = cancel;
        self
    }

    /// Runs to termination, calling `observe` after every iteration.
    pub fn solve(mut self, observe: &mut dyn FnMut(&IterationInfo)) -> SqpResult {
        let t_start = std::time::Instant::now();
        let p = self.nlp;
        let (n, me, mi) = (p.n(), p.m_eq(), p.m_ineq());
        let mut x0 = p.initial_guess();
        for i in 0..n {
            x0[i] = x0[i].clamp(self.lo[i], self.hi[i]);
        }
        let mut s = self.evaluate(x0);
        let mut qp = TrustRegionQp::new(
            n,
            me,
            mi,
            &self.hess_entries,
            &self.structure,
            &self.lo,
            &self.hi,
        )
        .with_active_set_tries(self.settings.active_set_tries);
        let mut nu = 1.0f64;
        let mut filter: Vec<(f64, f64)> = Vec::new();
        let theta_ref = l1_violation(&s.ceq, &s.cin).max(1.0);
        let mut status = SqpStatus::IterationLimit;
        let mut iterations = 0;
        let finish = |s: &State,
                      status: SqpStatus,
                      it: usize,
                      kkt: f64,
                      qp: &TrustRegionQp,
                      times: (f64, f64)| {
            SqpResult {
                status,
                x: s.x.clone(),
                objective: s.f,
                violation: Self::violation(s),
                kkt,
                lambda: s.lambda.clone(),
                mu: s.mu.clone(),
                iterations: it,
                time_s: t_start.elapsed().as_secs_f64(),
                qp_time_s: qp.time_s(),
                eval_time_s: times.0,
                hessian_time_s: times.1,
                qp_solves: qp.counts.0,
                qp_active_set_solves: qp.active_set_counts().0,
            }
        };
        if !(s.f.is_finite()
            && s.grad
                .iter()
                .chain(&s.ceq)
                .chain(&s.cin)
                .chain(&s.jac)
                .all(|v| v.is_finite()))
        {
            let what = self.non_finite_where(&s);
            return finish(
                &s,
                SqpStatus::NonFinite { what },
                0,
                f64::NAN,
                &qp,
                (self.eval_time, self.hess_time),
            );
        }
        let mut kkt = f64::INFINITY;
        let mut best_acceptable: Option<(State, f64)> = None;
        // box trust region on the step (scaled variables): doubled after a full step,
        // shrunk to the accepted length after a short one
        let mut radius = self.settings.trust_radius;
        let mut scaled = vec![false; self.blocks.len()];
        // the feasibility-restoration phase (`SqpSettings::restoration_max_iter`): the
        // entry's violation and the phase's iterations so far
        let mut restore: Option<(f64, usize)> = None;
        // the violation after each iteration (the first: the start's) and the number
        // of elastic iterations in a row (`SqpSettings::stall_iterations`)
        let mut viol_after = vec![Self::violation(&s)];
        let mut elastic_run = 0usize;
        for it in 1..=self.settings.max_iter {
            iterations = it;
            if t_start.elapsed().as_secs_f64() > self.settings.max_time_s {
                status = SqpStatus::TimeLimit;
                break;
            }
            if self
                .cancel
                .is_some_and(|c| c.load(std::sync::atomic::Ordering::Relaxed))
            {
                status = SqpStatus::Interrupted;
                break;
            }
            // QP
            let d_lo: Vec<f64> = (0..n).map(|i| (self.lo[i] - s.x[i]).max(-radius)).collect();
            let d_hi: Vec<f64> = (0..n).map(|i| (self.hi[i] - s.x[i]).min(radius)).collect();
            // which box rows are the trust region's rather than the variable's bounds
            let trust_lo: Vec<bool> = (0..n).map(|i| self.lo[i] - s.x[i] < -radius).collect();
            let trust_hi: Vec<bool> = (0..n).map(|i| self.hi[i] - s.x[i] > radius).collect();
            qp.set_refinement(
                self.settings
                    .qp_refinement_below_kkt
                    .is_none_or(|k| kkt <= k),
            );
            if let Some(k) = self.settings.qp_active_set_below_kkt {
                qp.set_active_set_tries(match self.settings.active_set_tries {
                    _ if kkt > k => self.settings.active_set_tries,
                    0 => ACTIVE_SET_TRIES_BELOW_KKT,
                    t => t,
                });
            }
            let mut hv = self.hess_values();
            if let Some((theta_entry, k)) = restore {
                // a restoration iteration: the elastic QP's step with no objective, cut
                // back until the violation falls by an Armijo fraction of its
                // linearised reduction
                let theta0 = l1_violation(&s.ceq, &s.cin);
                let r = self.feasibility_step(&mut qp, &hv, &s, &d_lo, &d_hi);
                let mut step: Option<(Vec<f64>, f64)> = None;
                if matches!(r.status, QpStatus::Solved | QpStatus::Inaccurate) {
                    let mut lin: Vec<f64> = s.ceq.iter().chain(&s.cin).copied().collect();
                    for (e, &(row, c)) in self.structure.iter().enumerate() {
                        lin[row] += s.jac[e] * r.d[c];
                    }
                    let predicted = theta0 - l1_violation(&lin[..me], &lin[me..]);
                    let mut alpha = 1.0;
                    while predicted > 0.0 && alpha >= 1e-8 {
                        let xt: Vec<f64> = (0..n)
                            .map(|i| (s.x[i] + alpha * r.d[i]).clamp(self.lo[i], self.hi[i]))
                            .collect();
                        let (_, v, finite) = self.merit_parts(&xt);
                        if finite && v <= theta0 - 1e-4 * alpha * predicted {
                            step = Some((xt, alpha));
                            break;
                        }
                        alpha *= 0.5;
                    }
                }
                let Some((xr, alpha)) = step else {
                    // the phase cannot reduce the violation any further
                    status = self.no_progress_status(&mut qp, &s);
                    break;
                };
                let mut sn = match self.evaluate_finite(xr) {
                    Ok(sn) => sn,
                    Err(e) => {
                        status = e;
                        break;
                    }
                };
                // the phase's QPs have no multipliers of the NLP: the last ones are kept,
                // and so is the Hessian
                sn.lambda = s.lambda.clone();
                sn.mu = s.mu.clone();
                sn.mu_lo = s.mu_lo.clone();
                sn.mu_hi = s.mu_hi.clone();
                let dn = inf_norm(&r.d);
                radius = next_radius(radius, alpha, dn);
                s = sn;
                let theta = l1_violation(&s.ceq, &s.cin);
                kkt = self.kkt(&s);
                observe(&IterationInfo {
                    iteration: it,
                    objective: s.f,
                    violation: Self::violation(&s),
                    kkt,
                    step: alpha,
                    elastic: true,
                    most_violated: p.constraint_name(most_violated(&s).0),
                });
                viol_after.push(Self::violation(&s));
                elastic_run = 0;
                if theta <= 0.9 * theta_entry && !filter_rejects(&filter, theta, s.f) {
                    restore = None;
                } else if k + 1 >= self.settings.restoration_max_iter {
                    status = SqpStatus::LineSearchFailure;
                    break;
                } else {
                    restore = Some((theta_entry, k + 1));
                }
                continue;
            }
            let mut sol = qp.solve(&hv, &s.grad, &s.jac, &s.ceq, &s.cin, &d_lo, &d_hi);
            let mut elastic = false;
            let mut qp_accurate = true;
            if sol.status == QpStatus::Inaccurate {
                // a nearly solved QP still gives a useful direction (the line search
                // judges it), but not multipliers to trust
                sol.status = QpStatus::Solved;
                qp_accurate = false;
            }
            if sol.status == QpStatus::Failed {
                // a numerical failure of Clarabel: regularise the Hessian (each element
                // + delta I, delta = 1e-3 of its largest diagonal) and retry once
                for bm in self.b.iter_mut() {
                    let delta = 1e-3 * bm.diagonal().iter().fold(1e-6f64, |m, v| m.max(v.abs()));
                    for k in 0..bm.nrows() {
                        bm[(k, k)] += delta;
                    }
                }
                hv = self.hess_values();
                sol = qp.solve(&hv, &s.grad, &s.jac, &s.ceq, &s.cin, &d_lo, &d_hi);
                if sol.status == QpStatus::Inaccurate {
                    sol.status = QpStatus::Solved;
                    qp_accurate = false;
                }
            }
            if sol.status == QpStatus::Failed {
                // still failing: restart the Hessian approximation from the scaled
                // identity of the start (the elements' curvature is rebuilt by the next
                // exact Hessians or BFGS updates)
                self.reset_hessian();
                scaled.iter_mut().for_each(|v| *v = false);
                hv = self.hess_values();
                sol = qp.solve(&hv, &s.grad, &s.jac, &s.ceq, &s.cin, &d_lo, &d_hi);
                if sol.status == QpStatus::Inaccurate {
                    sol.status = QpStatus::Solved;
                    qp_accurate = false;
                }
            }
            if sol.status != QpStatus::Solved {
                elastic = true;
                // the penalty above the QP multipliers; where those have grown so large
                // that Clarabel cannot solve the elastic QP (measured: nu 2.4e10 reported
                // dual infeasible on the flat flaps+slats inbound from t_f 3.5 s), once
                // more with the penalty's floor, whose step the line search still judges
                for nu_e in [(10.0 * nu).max(100.0), 100.0] {
                    sol = qp.elastic().solve_elastic(
                        &self.hess_entries,
                        &hv,
                        &s.grad,
                        &self.structure,
                        &s.jac,
                        &s.ceq,
                        &s.cin,
                        &d_lo,
                        &d_hi,
                        nu_e,
                    );
                    if sol.status == QpStatus::Inaccurate {
                        sol.status = QpStatus::Solved;
                        qp_accurate = false;
                    }
                    if sol.status == QpStatus::Solved {
                        break;
                    }
                }
                if sol.status != QpStatus::Solved {
                    status = SqpStatus::QpFailure(format!("{:?}", sol.status));
                    break;
                }
            }
            let d = sol.d.clone();
            // penalty parameter: above the multipliers of the (non-elastic) QP; it may
            // come down slowly when they fall, so that round-off in the violation does not
            // dominate the merit function near the solution
            if !elastic {
                let target = 2.0 * inf_norm(&sol.lambda).max(inf_norm(&sol.mu)) + 1.0;
                if nu < target {
                    nu = target;
                } else if nu > 10.0 * target {
                    nu = (0.25 * nu).max(target);
                }
            }
            // filter line search (Fletcher-Leyffer; Waechter-Biegler's switching rule):
            // a trial point is accepted if the filter does not dominate it and it reduces
            // either the violation theta (l1) or, in f-type iterations, the objective (Armijo)
            let theta0 = l1_violation(&s.ceq, &s.cin);
            let f0 = s.f;
            let gd: f64 = s.grad.iter().zip(&d).map(|(a, b)| a * b).sum();
            let (theta_min, theta_max) = (1e-4 * theta_ref, 1e4 * theta_ref);
            let tol_f = 10.0 * f64::EPSILON * f0.abs().max(1.0);
            let judge =
                |alpha: f64, f: f64, v: f64, finite: bool, filter: &[(f64, f64)]| -> Option<bool> {
                    if !finite || v > theta_max {
                        return None;
                    }
                    if filter_rejects(filter, v, f) {
                        return None;
                    }
                    let switching = gd < 0.0 && alpha * (-gd).powf(2.3) > theta0.powf(1.1);
                    if switching && theta0 <= theta_min {
                        return (f <= f0 + 1e-4 * alpha * gd + tol_f).then_some(true);
                    }
                    (v <= (1.0 - 1e-5) * theta0 || f <= f0 - 1e-5 * theta0 + tol_f).then_some(false)
                };
            let mut alpha = 1.0;
            let mut accepted: Option<(Vec<f64>, bool)> = None;
            // full step, then a second-order correction (against the Maratos effect):
            // the QP again with the constraints' constant terms moved to x + d
            let x_full: Vec<f64> = (0..n)
                .map(|i| (s.x[i] + d[i]).clamp(self.lo[i], self.hi[i]))
                .collect();
            let (f1, v1, fin1) = self.merit_parts(&x_full);
            if let Some(ft) = judge(1.0, f1, v1, fin1, &filter) {
                accepted = Some((x_full, ft));
            } else if fin1 && !elastic && v1 > theta0 {
                let t0 = std::time::Instant::now();
                let mut ce = vec![0.0; me];
                let mut ci = vec![0.0; mi];
                p.constraints(&x_full, &mut ce, &mut ci);
                self.eval_time += t0.elapsed().as_secs_f64();
                // c(x+d) - J d
                let mut jd = vec![0.0; me + mi];
                for (k, &(r, c)) in self.structure.iter().enumerate() {
                    jd[r] += s.jac[k] * d[c];
                }
                let ce2: Vec<f64> = (0..me).map(|r| ce[r] - jd[r]).collect();
                let ci2: Vec<f64> = (0..mi).map(|r| ci[r] - jd[me + r]).collect();
                let soc = qp.solve(&hv, &s.grad, &s.jac, &ce2, &ci2, &d_lo, &d_hi);
                if soc.status == QpStatus::Solved {
                    let xs: Vec<f64> = (0..n)
                        .map(|i| (s.x[i] + soc.d[i]).clamp(self.lo[i], self.hi[i]))
                        .collect();
                    let (f2, v2, fin2) = self.merit_parts(&xs);
                    if let Some(ft) = judge(1.0, f2, v2, fin2, &filter) {
                        accepted = Some((xs, ft));
                    }
                }
            }
            if accepted.is_none() {
                alpha = 0.5;
            }
            for _ in 0..40 {
                if accepted.is_some() || alpha < 1e-10 {
                    break;
                }
                let xt: Vec<f64> = (0..n)
                    .map(|i| (s.x[i] + alpha * d[i]).clamp(self.lo[i], self.hi[i]))
                    .collect();
                let (f, v, finite) = self.merit_parts(&xt);
                if let Some(ft) = judge(alpha, f, v, finite, &filter) {
                    accepted = Some((xt, ft));
                    break;
                }
                alpha *= 0.5;
            }
            if accepted.is_none() && theta0 > 0.0 {
                // feasibility restoration: the elastic QP's step, accepted if it reduces theta
                let r = self.feasibility_step(&mut qp, &hv, &s, &d_lo, &d_hi);
                if matches!(r.status, QpStatus::Solved | QpStatus::Inaccurate) {
                    let xr: Vec<f64> = (0..n)
                        .map(|i| (s.x[i] + r.d[i]).clamp(self.lo[i], self.hi[i]))
                        .collect();
                    let (fr, vr, fin) = self.merit_parts(&xr);
                    // accepted only if it reduces theta and the filter accepts it
                    if fin && vr < (1.0 - 1e-5) * theta0 && !filter_rejects(&filter, vr, fr) {
                        filter.push((theta0, f0));
                        accepted = Some((xr, true));
                        alpha = 1.0;
                    }
                }
            }
            if let Some((_, ft)) = &accepted {
                if !ft {
                    filter.push(((1.0 - 1e-5) * theta0, f0 - 1e-5 * theta0));
                }
            }
            let accepted = accepted.map(|a| a.0);
            let Some(xn) = accepted else {
                // no progress possible along d
                kkt = self.kkt(&s);
                let viol = Self::violation(&s);
                let acceptable =
                    kkt <= self.settings.tol_acceptable && viol <= self.settings.tol_acceptable;
                if !acceptable && self.settings.restoration_max_iter > 0 && theta0 > 0.0 {
                    // into the restoration phase, the iterate added to the filter, the
                    // trust region back to its start where it had shrunk
                    filter.push((theta0, f0));
                    restore = Some((theta0, 0));
                    radius = radius.max(self.settings.trust_radius);
                    continue;
                }
                status = if acceptable {
                    SqpStatus::Acceptable
                } else if viol > self.settings.tol_acceptable {
                    self.no_progress_status(&mut qp, &s)
                } else {
                    SqpStatus::LineSearchFailure
                };
                break;
            };
            let mut sn = match self.evaluate_finite(xn) {
                Ok(sn) => sn,
                Err(e) => {
                    status = e;
                    break;
                }
            };
            // multipliers: the step's QP multipliers, but of the box rows only those
            // where the row was a real bound of the variable: where it was the trust
            // region's limit, its multiplier says nothing about optimality (it would
            // cancel the gradient at a point that is not stationary). An inaccurate QP
            // (Clarabel's iteration limit) gives no multipliers: the last ones are kept
            // and the iteration cannot end the solve.
            if qp_accurate {
                sn.lambda = sol.lambda.clone();
                sn.mu = sol.mu.clone();
                sn.mu_lo = (0..n)
                    .map(|i| if trust_lo[i] { 0.0 } else { sol.mu_lo[i] })
                    .collect();
                sn.mu_hi = (0..n)
                    .map(|i| if trust_hi[i] { 0.0 } else { sol.mu_hi[i] })
                    .collect();
            } else {
                sn.lambda = s.lambda.clone();
                sn.mu = s.mu.clone();
                sn.mu_lo = s.mu_lo.clone();
                sn.mu_hi = s.mu_hi.clone();
            }
            if self.settings.convexify == Convexify::Adaptive {
                // see `Convexify::Adaptive`
                self.beta = if alpha >= 1.0 {
                    (0.5 * self.beta).max(ADAPTIVE_BETA_MIN)
                } else {
                    (4.0 * self.beta).min(1.0)
                };
            }
            let refresh = self.settings.hessian_refresh.max(1);
            let exact = (it <= 5 || it % refresh == 0) && self.exact_hessians(&sn);
            if !exact {
                // partitioned damped BFGS, element by element
                let ge_new = self.element_gradients(&sn, &sn.lambda, &sn.mu);
                let ge_old = self.element_gradients(&s, &sn.lambda, &sn.mu);
                for (bi, blk) in self.blocks.iter().enumerate() {
                    let sv = nalgebra::DVector::from_iterator(
                        blk.len(),
                        blk.iter().map(|&i| sn.x[i] - s.x[i]),
                    );
                    let mut yv = nalgebra::DVector::from_iterator(
                        blk.len(),
                        (0..blk.len()).map(|a| ge_new[bi][a] - ge_old[bi][a]),
                    );
                    let ss = sv.dot(&sv);
                    if ss < 1e-20 {
                        continue;
                    }
                    let bm = &mut self.b[bi];
                    if !scaled[bi] {
                        // Shanno-Phua initial scaling of the element
                        let sy0 = sv.dot(&yv);
                        if sy0 > 1e-16 {
                            *bm = nalgebra::DMatrix::identity(blk.len(), blk.len())
                                * (yv.dot(&yv) / sy0).clamp(1e-4, 1e6);
                            scaled[bi] = true;
                        }
                    }
                    let bs = &*bm * &sv;
                    let sbs = sv.dot(&bs);
                    let sy = sv.dot(&yv);
                    if sy < 0.2 * sbs {
                        let theta = 0.8 * sbs / (sbs - sy);
                        yv = &yv * theta + &bs * (1.0 - theta);
                    }
                    let sy = sv.dot(&yv);
                    if sy > 1e-16 && sbs > 1e-16 {
                        *bm += &yv * yv.transpose() / sy - &bs * bs.transpose() / sbs;
                    }
                }
            }
            let dn = inf_norm(&d);
            radius = next_radius(radius, alpha, dn);
            s = sn;
            kkt = self.kkt(&s);
            let viol = Self::violation(&s);
            observe(&IterationInfo {
                iteration: it,
                objective: s.f,
                violation: viol,
                kkt,
                step: alpha,
                elastic,
                most_violated: p.constraint_name(most_violated(&s).0),
            });
            if qp_accurate && kkt <= self.settings.tol && viol <= self.settings.tol_constraint {
                status = SqpStatus::Optimal;
                break;
            }
            if qp_accurate
                && kkt <= self.settings.tol_acceptable
                && viol <= self.settings.tol_acceptable
                && best_acceptable.as_ref().is_none_or(|b| kkt < b.1)
            {
                best_acceptable = Some((s.clone(), kkt));
            }
            if elastic && it > 3 && viol > 1e-3 && alpha < 1e-3 {
                // short elastic steps suggest infeasibility; the verdict needs a
                // stationary point of the l1 infeasibility
                let stationary = self.infeasibility_stationary(&mut qp, &s);
                if stationary {
                    let (row, v) = most_violated(&s);
                    status = SqpStatus::LocallyInfeasible {
                        most_violated: p.constraint_name(row),
                        violation: v,
                    };
                    break;
                }
                // not stationary: the trust region was too small to see the way out
                radius = radius.max(1.0);
            }
            viol_after.push(viol);
            elastic_run = if elastic { elastic_run + 1 } else { 0 };
            let k = self.settings.stall_iterations;
            if k > 0
                && elastic_run >= k
                && viol >= (1.0 - STALL_DECREASE) * viol_after[viol_after.len() - 1 - k]
            {
                status = SqpStatus::Stalled;
                break;
            }
        }
        if status == SqpStatus::IterationLimit || status == SqpStatus::TimeLimit {
            let viol = Self::violation(&s);
            if kkt <= self.settings.tol_acceptable && viol <= self.settings.tol_acceptable {
                status = SqpStatus::Acceptable;
            }
        }
        // a solve that fails after passing through acceptable points (KKT and violation
        // within tol_acceptable) returns the best of them, as `acceptable`, rather than
        // the failed last iterate (an acceptable point also refutes infeasibility)
        let failed = matches!(
            status,
            SqpStatus::IterationLimit
                | SqpStatus::TimeLimit
                | SqpStatus::LineSearchFailure
                | SqpStatus::Stalled
                | SqpStatus::QpFailure(_)
                | SqpStatus::LocallyInfeasible { .. }
        );
        if failed {
            if let Some((b, bk)) = best_acceptable.take() {
                s = b;
                kkt = bk;
                status = SqpStatus::Acceptable;
            }
        }
        finish(
            &s,
            status,
            iterations,
            kkt,
            &qp,
            (self.eval_time, self.hess_time),
        )
    }
}

/// The box trust region after a step of length `alpha` along a QP step of largest
/// component `dn`: doubled (up to 1e3) after a full step, shrunk to the accepted length
/// (at least a quarter of the step, at least 1e-4) after a short one.
fn next_radius(radius: f64, alpha: f64, dn: f64) -> f64 {
    if alpha >= 1.0 {
        (2.0 * radius).min(1e3)
    } else {
        (alpha.max(0.25) * dn).clamp(1e-4, radius)
    }
}

/// The smallest scale of [`Convexify::Adaptive`].
const ADAPTIVE_BETA_MIN: f64 = 0.05;

/// The factor a convexification multiplies a negative eigenvalue's magnitude by: 1
/// (mirrored) for `Mirror` and `Shared`, 0 (clipped) for `Clip`, `Adaptive`'s current
/// scale `beta`.
fn negative_scale(how: Convexify, beta: f64) -> f64 {
    match how {
        Convexify::Mirror | Convexify::Shared => 1.0,
        Convexify::Clip => 0.0,
        Convexify::Adaptive => beta,
    }
}

/// A symmetric matrix with its eigenvalues made positive: a negative one becomes
/// `scale |lambda|` ([`negative_scale`]), then every one is floored at `1e-6` of the
/// largest magnitude, and at `1e-6`.
fn convexified_scaled(hm: nalgebra::DMatrix<f64>, scale: f64) -> nalgebra::DMatrix<f64> {
    let eig = nalgebra::SymmetricEigen::new(hm);
    let top = eig.eigenvalues.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let floor = (1e-6 * top).max(1e-6);
    let d = nalgebra::DMatrix::from_diagonal(&eig.eigenvalues.map(|v| {
        if v < 0.0 {
            (scale * v.abs()).max(floor)
        } else {
            v.max(floor)
        }
    }));
    &eig.eigenvectors * d * eig.eigenvectors.transpose()
}

/// [`convexified_scaled`] with `how`'s scale (`Adaptive` at its largest, 1).
fn convexified(hm: nalgebra::DMatrix<f64>, how: Convexify) -> nalgebra::DMatrix<f64> {
    convexified_scaled(hm, negative_scale(how, 1.0))
}

/// The element matrices of [`Convexify::Shared`] from the exact element Hessians
/// (`None` if an own block cannot be factored, which its floor should prevent).
fn shared_convexified(
    exact: &[nalgebra::DMatrix<f64>],
    split: &SharedSplit,
) -> Option<Vec<nalgebra::DMatrix<f64>>> {
    use nalgebra::DMatrix;
    let ns = split.shared.iter().map(|s| s.len()).max().unwrap_or(0);
    let pick = |h: &DMatrix<f64>, r: &[usize], c: &[usize]| {
        DMatrix::from_fn(r.len(), c.len(), |i, j| h[(r[i], c[j])])
    };
    let mut complement = DMatrix::<f64>::zeros(ns, ns);
    // per element: own block convexified, coupling, C' B^-1 C
    let mut parts = Vec::with_capacity(exact.len());
    for (e, h) in exact.iter().enumerate() {
        let (o, sh) = (&split.own[e], &split.shared[e]);
        let b = convexified(pick(h, o, o), Convexify::Mirror);
        if sh.is_empty() {
            parts.push((b, None));
            continue;
        }
        let c = pick(h, o, sh);
        let k = if o.is_empty() {
            DMatrix::zeros(sh.len(), sh.len())
        } else {
            let chol = b.clone().cholesky()?;
            c.transpose() * chol.solve(&c)
        };
        complement += pick(h, sh, sh) - &k;
        parts.push((b, Some((c, k))));
    }
    let complement = convexified(complement, Convexify::Mirror) / split.holders as f64;
    Some(
        parts
            .into_iter()
            .enumerate()
            .map(|(e, (b, ck))| {
                let (o, sh) = (&split.own[e], &split.shared[e]);
                let n = o.len() + sh.len();
                let mut m = DMatrix::<f64>::zeros(n, n);
                for (i, &a) in o.iter().enumerate() {
                    for (j, &c) in o.iter().enumerate() {
                        m[(a, c)] = b[(i, j)];
                    }
                }
                if let Some((c, k)) = ck {
                    for (j, &sj) in sh.iter().enumerate() {
                        for (i, &a) in o.iter().enumerate() {
                            m[(a, sj)] = c[(i, j)];
                            m[(sj, a)] = c[(i, j)];
                        }
                        for (l, &sl) in sh.iter().enumerate() {
                            m[(sj, sl)] = k[(j, l)] + complement[(j, l)];
                        }
                    }
                }
                m
            })
            .collect(),
    )
}

/// The l1 constraint violation `|c|_1 + |min(g, 0)|_1`.
fn l1_violation(ceq: &[f64], cin: &[f64]) -> f64 {
    ceq.iter().map(|c| c.abs()).sum::<f64>() + cin.iter().map(|g| (-g).max(0.0)).sum::<f64>()
}

/// Whether a point of violation `v` and objective `f` is dominated by (not acceptable
/// to) the filter's entries, with their envelope margins.
fn filter_rejects(filter: &[(f64, f64)], v: f64, f: f64) -> bool {
    filter
        .iter()
        .any(|&(tj, fj)| !(v < (1.0 - 1e-5) * tj || f < fj - 1e-5 * tj))
}

fn most_violated(s: &State) -> (usize, f64) {
    let mut best = (0, 0.0);
    for (i, c) in s.ceq.iter().enumerate() {
        if c.abs() > best.1 {
            best = (i, c.abs());
        }
    }
    for (i, g) in s.cin.iter().enumerate() {
        if -g > best.1 {
            best = (s.ceq.len() + i, -g);
        }
    }
    best
}

/// Element Hessian by second-order finite differences of the element Lagrangian
/// (for NLPs that do not give [`Nlp::element_hessian`]).
fn fd_element_hessian<P: Nlp + ?Sized>(
    p: &P,
    x0: &[f64],
    vars: &[usize],
    e: usize,
    lambda: &[f64],
    mu: &[f64],
) -> nalgebra::DMatrix<f64> {
    let mut x = x0.to_vec();
    let ne = vars.len();

    let h: Vec<f64> = vars.iter().map(|&i| 1e-4 * (1.0 + x0[i].abs())).collect();
    let l = |x: &[f64]| p.element_lagrangian(x, e, lambda, mu).unwrap_or(f64::NAN);
    let l0 = l(&x);
    let mut li = vec![0.0; ne];
    for a in 0..ne {
        x[vars[a]] += h[a];
        li[a] = l(&x);
        x[vars[a]] = x0[vars[a]];
    }
    let mut hm = nalgebra::DMatrix::<f64>::zeros(ne, ne);
    for a in 0..ne {
        for b in a..ne {
            x[vars[a]] += h[a];
            x[vars[b]] += h[b];
            let lab = l(&x);
            x[vars[a]] = x0[vars[a]];
            x[vars[b]] = x0[vars[b]];
            let v = (lab - li[a] - li[b] + l0) / (h[a] * h[b]);
            hm[(a, b)] = v;
            hm[(b, a)] = v;
        }
    }
    hm
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    /// A random symmetric matrix (deterministic generator), entries in -1..1.
    fn symmetric(n: usize, seed: u64) -> DMatrix<f64> {
        let mut r = tailsit_aero::rbf::SplitMix64::new(seed);
        let mut m = DMatrix::<f64>::zeros(n, n);
        for i in 0..n {
            for j in i..n {
                let v = 2.0 * r.next_f64() - 1.0;
                m[(i, j)] = v;
                m[(j, i)] = v;
            }
        }
        m
    }

    #[test]
    fn shared_convexification_keeps_the_coupling_and_the_net_shared_curvature() {
        // four elements of three own variables each and one shared (last) variable
        let blocks: Vec<Vec<usize>> = (0..4)
            .map(|e| vec![3 * e, 3 * e + 1, 3 * e + 2, 12])
            .collect();
        let mut share = vec![1usize; 13];
        share[12] = 4;
        let split = SharedSplit::new(&blocks, &share).expect("uniform sharing");
        let exact: Vec<DMatrix<f64>> = (0..4).map(|e| symmetric(4, 11 + e as u64)).collect();
        let got = shared_convexified(&exact, &split).unwrap();
        let n = 13;
        let assemble = |els: &[DMatrix<f64>]| {
            let mut m = DMatrix::<f64>::zeros(n, n);
            for (b, h) in blocks.iter().zip(els) {
                for (a, &i) in b.iter().enumerate() {
                    for (c, &j) in b.iter().enumerate() {
                        m[(i, j)] += h[(a, c)];
                    }
                }
            }
            m
        };
        let (h_exact, h) = (assemble(&exact), assemble(&got));
        // positive definite, and every element too (BFGS updates start from them)
        assert!(h.clone().cholesky().is_some());
        assert!(got.iter().all(|m| m.clone().cholesky().is_some()));
        // own blocks mirrored, couplings exact
        for (e, b) in blocks.iter().enumerate() {
            let own = DMatrix::from_fn(3, 3, |i, j| exact[e][(i, j)]);
            let mirrored = convexified(own, Convexify::Mirror);
            for i in 0..3 {
                for j in 0..3 {
                    assert!((h[(b[i], b[j])] - mirrored[(i, j)]).abs() < 1e-12);
                }
                assert!((h[(b[i], 12)] - h_exact[(b[i], 12)]).abs() < 1e-12);
            }
        }
        // the shared variable's Schur complement is the mirrored exact one
        let schur = |m: &DMatrix<f64>, own: &DMatrix<f64>| {
            let c = m.view((0, 12), (12, 1)).into_owned();
            m[(12, 12)] - (c.transpose() * own.clone().cholesky().unwrap().solve(&c))[(0, 0)]
        };
        let own_h = h.view((0, 0), (12, 12)).into_owned();
        let exact_net: f64 = (0..4)
            .map(|e| {
                let own = convexified(
                    DMatrix::from_fn(3, 3, |i, j| exact[e][(i, j)]),
                    Convexify::Mirror,
                );
                let c = DMatrix::from_fn(3, 1, |i, _| exact[e][(i, 3)]);
                exact[e][(3, 3)] - (c.transpose() * own.cholesky().unwrap().solve(&c))[(0, 0)]
            })
            .sum();
        assert!(
            (schur(&h, &own_h) - exact_net.abs().max(1e-6)).abs() < 1e-10,
            "{} against {}",
            schur(&h, &own_h),
            exact_net
        );
    }

    #[test]
    fn shared_split_needs_uniform_sharing() {
        // variable 4 in elements 0 and 1, variable 5 in elements 1 and 2
        let blocks = vec![vec![0, 4], vec![1, 4, 5], vec![2, 5]];
        let share = vec![1, 1, 1, 1, 2, 2];
        assert!(SharedSplit::new(&blocks, &share).is_none());
        assert!(SharedSplit::new(&[vec![0, 1]], &[1, 1]).is_none());
    }
}
