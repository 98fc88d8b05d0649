//! Solving a transition: build the NLP, run the SQP, and return time histories.
use crate::problem::{TransitionError, TransitionNlp, TransitionSettings};
use crate::sqp::{Convexify, HessianKind, IterationInfo, Sqp, SqpSettings, SqpStatus};
use std::sync::atomic::AtomicBool;
use tailsit_dynamics::integrate::Method;
use tailsit_dynamics::sim::{simulate, ControlSchedule, SimSettings};
use tailsit_dynamics::{Control, Diagnostics, Dynamics, State};

/// One node of the optimal trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Node {
    /// Time, s.
    pub time_s: f64,
    /// State.
    pub state: State,
    /// Control.
    pub control: Control,
    /// Control rates over the following interval (elevator rad/s, throttle V/s; zero at the last node).
    pub rates: [f64; 2],
    /// Diagnostics.
    pub diag: Diagnostics,
}

/// Constraint margins at one node (positive = satisfied).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodeMargins {
    /// Immersed main wing to its stall angles (Table 1), deg.
    pub wing_stall_deg: f64,
    /// Horizontal tail to its angle-of-attack limits (Table 2), deg.
    pub tail_stall_deg: f64,
    /// Rate of climb above its lower limit (Table 2), m/s.
    pub climb_rate_m_s: f64,
}

/// Margins of a transition: per node and the worst over the nodes.
#[derive(Debug, Clone, PartialEq)]
pub struct TransitionMargins {
    /// Per node, in node order.
    pub nodes: Vec<NodeMargins>,
    /// The smallest of each over the nodes.
    pub worst: NodeMargins,
}

/// Result of a transition solve.
#[derive(Debug, Clone)]
pub struct TransitionResult {
    /// SQP status.
    pub status: SqpStatus,
    /// SQP iterations.
    pub iterations: usize,
    /// Final time, s.
    pub t_f_s: f64,
    /// Objective (11).
    pub objective: f64,
    /// Largest constraint violation (scaled units).
    pub violation: f64,
    /// Scaled KKT stationarity.
    pub kkt: f64,
    /// The nodes.
    pub nodes: Vec<Node>,
    /// Wall time, s.
    pub time_s: f64,
    /// Time in Clarabel, s.
    pub qp_time_s: f64,
    /// Time in model evaluations and derivatives, s.
    pub eval_time_s: f64,
    /// Of which in the finite-difference element Hessians, s.
    pub hessian_time_s: f64,
    /// QPs solved (the elastic ones apart), over every solve like the iterations.
    pub qp_solves: usize,
    /// Of which solved on a predicted active set (`SqpSettings::active_set_tries`).
    pub qp_active_set_solves: usize,
    /// Settings used.
    pub settings: TransitionSettings,
    /// The NLP solution vector (scaled variables of [`TransitionNlp`]).
    pub x: Vec<f64>,
    /// The starts of a multi-start solve and their outcomes (empty for one start).
    pub starts: Vec<StartOutcome>,
}

impl TransitionResult {
    /// Largest altitude change from the start, m (signed extreme).
    pub fn max_altitude_change_m(&self) -> f64 {
        self.nodes
            .iter()
            .map(|n| n.state.h_m())
            .fold(0.0, |m: f64, h| if h.abs() > m.abs() { h } else { m })
    }
    /// Highest altitude above the start, m.
    pub fn max_climb_m(&self) -> f64 {
        self.nodes
            .iter()
            .map(|n| n.state.h_m())
            .fold(f64::NEG_INFINITY, f64::max)
    }
    /// Smallest rate of climb over the nodes, m/s.
    pub fn min_climb_rate_m_s(&self) -> f64 {
        self.nodes
            .iter()
            .map(|n| n.state.climb_rate_m_s())
            .fold(f64::INFINITY, f64::min)
    }
    /// Mean throttle over time, V.
    pub fn mean_throttle_v(&self) -> f64 {
        self.nodes
            .iter()
            .map(|n| n.control.throttle_v())
            .sum::<f64>()
            / self.nodes.len() as f64
    }
    /// The constraint margins of Table 2 at every node and their worst values
    /// (positive = satisfied): the one place they are computed, for the CLI, the
    /// CSV writer and the findings.
    pub fn margins(&self, vehicle: &dyn Dynamics) -> TransitionMargins {
        let lim = vehicle.limits();
        let (lo, hi) = lim.wing_stall_rad;
        let t = lim.tail_alpha_deg;
        let min_climb = lim.min_climb_rate_m_s;
        let nodes: Vec<NodeMargins> = self
            .nodes
            .iter()
            .map(|n| {
                let a = n.diag.alpha_wing_immersed_rad;
                let at = n.diag.alpha_tail_rad.to_degrees();
                NodeMargins {
                    wing_stall_deg: (a - lo).min(hi - a).to_degrees(),
                    tail_stall_deg: (at - t[0]).min(t[1] - at),
                    climb_rate_m_s: n.state.climb_rate_m_s() - min_climb,
                }
            })
            .collect();
        let worst = |f: fn(&NodeMargins) -> f64| nodes.iter().map(f).fold(f64::INFINITY, f64::min);
        TransitionMargins {
            worst: NodeMargins {
                wing_stall_deg: worst(|m| m.wing_stall_deg),
                tail_stall_deg: worst(|m| m.tail_stall_deg),
                climb_rate_m_s: worst(|m| m.climb_rate_m_s),
            },
            nodes,
        }
    }
    /// The control schedule (piecewise linear through the nodes).
    pub fn schedule(&self) -> ControlSchedule {
        ControlSchedule {
            time_s: self.nodes.iter().map(|n| n.time_s).collect(),
            controls: self.nodes.iter().map(|n| n.control).collect(),
        }
    }
}

/// One start of a multi-start solve and how it ended.
#[derive(Debug, Clone, PartialEq)]
pub struct StartOutcome {
    /// Which start (`trim family, t_f 5 s` or `trim family, t_f 8 s`).
    pub name: String,
    /// SQP status.
    pub status: SqpStatus,
    /// Objective (11) at its end.
    pub objective: f64,
    /// Final time at its end, s.
    pub t_f_s: f64,
    /// SQP iterations.
    pub iterations: usize,
}

/// The starts of every multi-start solve, as factors of `t_f_guess_s` (the trim-family
/// guess at each final time): from half to twice the guess in steps of about sqrt 2
/// (2.5, 3.5, 5, 7 and 10 s by default), the guess itself first. Solved on
/// [`COARSE_NODES`] intervals when the solve has more; then the coarse best, refined,
/// and the first start, on the solve's mesh (see [`solve_transition_from`] and the last
/// rule below, by which this set replaced the three starts 1, 0.7 and 1.6 solved on the
/// solve's own mesh).
///
/// **Rule for a fourth start with clipped Hessian eigenvalues** (issue 15; written
/// before the starts were measured one by one): an earlier session measured, at 24
/// nodes, the three starts solved with clipped instead of mirrored element-Hessian
/// eigenvalues, and the best of the six improved two paper cases at twice the CPU time.
/// The candidate set `S4` is the three starts above plus one clipped start at the
/// default guess (factor 1). It is adopted if, over the five paper cases at 24 nodes
/// (outbound clean fastest, inbound clean fastest, flat inbound clean, slats, flaps
/// and slats): (i) its best objective is no worse than the three starts' on any case,
/// (ii) lower by more than 1e-4 relative on at least one, and (iii) the summed wall
/// time of the five solves on two cores is at most 1.25 x the three starts' (four
/// starts fill two cores in two rounds, as three do). Otherwise the set stays.
///
/// **Measured (2026-12-18, `STARTS=4` of the transition example, two alternated rounds):
/// not adopted.** (i) met: the clipped start never made a case worse; (ii) met: the
/// inbound clean fastest falls from 2.467829 to 2.455251 (IPOPT's optimum from the same
/// start); the other four cases are unchanged (outbound 1.469793 from every start; the
/// flat inbounds clean 35.458215, slats 61.297677, flaps and slats 7.987481, each from
/// the 8 s or the 5 s start; the clipped start reached 59.116, 61.298 and 11.557);
/// (iii) not met: the five solves took 7.35 s and 7.29 s against 5.56 s and 5.58 s,
/// 1.31 x (the clipped start needs more iterations, 77 against 50 on the inbound
/// fastest, and four threads share the two cores). Measured again after the tables'
/// Lindenburg post-stall region (the same day): (ii) not met either, the clipped start
/// reaching each case's best of the three (outbound 1.471993, inbound fastest 2.449585,
/// flat inbound clean 62.093297, slats 60.750608, flaps and slats 11.239658) and
/// lowering none; 1.18 x the wall time. A clipped start stays available through
/// [`solve_transition_starts`] and [`crate::sqp::Convexify`].
///
/// **Rule for a fourth start with the shared final time's curvature** (issue 15;
/// written before the set was run on the paper cases; seen before: from the 8 s guess
/// `Convexify::Shared` reached 42.72 on the 24-node clean flat inbound, against 62.09
/// from the three starts and IPOPT's 53.76, and at 80 nodes, on an earlier build, no
/// lower optimum on any case): the candidate set is the three starts above plus one
/// `Shared` start at the long factor 1.6. It is adopted if, over the five paper
/// cases (as above), (i) its best objective is lower by more than 1e-4 relative on at
/// least one case at 24 or at 80 nodes, and (ii) the summed wall time of the five
/// solves on two cores is at most 1.25 x the three starts' at 24 nodes and at 80
/// nodes (a best of more starts is never higher, so no case can get worse).
///
/// **Measured (`STARTS=4s` of the transition example; 24 nodes two alternated rounds,
/// 80 nodes one): not adopted.** (i) met at 24 nodes: the clean flat inbound falls
/// from 62.09330 to 42.72153 (the shared start ends `acceptable`; IPOPT's best from
/// the three starts 53.759) and flaps and slats from 5.59451 to 5.34356; the other
/// three unchanged (the shared start reached 1.471993, 2.449585 and 36.213883). At 80
/// nodes no case is lower (the shared start: 1.401739, 2.478769, 39.622087,
/// 37.585420, 10.563138 at the iteration limit). (ii) not met: 24 nodes 25.73 s
/// against 19.66 s for the two rounds (1.31 x; 1.52 x and 1.12 x by round), 80 nodes
/// 85.4 s against 62.2 s (1.37 x).
///
/// **Rule for a wider start set solved coarse-to-fine** (issue 15; written on
/// 2026-12-21 before any 80-node figure of it was run). Seen before, at 24 nodes, the
/// built-in SQP and IPOPT (exact Hessian, tol 1e-8) each from the trim-family guess at
/// ten final-time factors 0.5, 0.6, 0.7, 0.85, 1.0, 1.2, 1.4, 1.6, 2.0, 2.4 on the five
/// paper cases: the SQP's optima ranged 66.39..42.56 (clean flat inbound, the lowest
/// from 10 and 12 s), 90.08..36.93 (slats), 28.86..6.21 (flaps and slats),
/// 2.5334..2.4583 (inbound fastest), and 1.462585 from every start (outbound);
/// IPOPT's 120.6..60.38, 53.94..18.40 (from 7 s), 35.65..5.54 (from 12 s),
/// 2.5297..2.4605, and 1.462585. The candidate: the five factors 0.5, 0.7, 1.0, 1.4,
/// 2.0 (final-time guesses from half to twice the default, in steps of about
/// sqrt 2: 2.5 to 10 s), each solved at `min(nodes, 24)` nodes on a pool of one worker
/// per core; when the solve has more nodes, the best of them (a usable status first,
/// then the lowest objective) is interpolated onto the solve's mesh and solved there,
/// and that solve is the result. The set was chosen after the 24-node scan, so the
/// 24-node global-quality test (`tests/python/test_global_quality.py`) is no held-out
/// check of it; the 80-node figures are. Adopted if, over the five paper cases at 80
/// nodes: (a) the objective is lower than the three starts' best (session 16: 1.3936,
/// 2.4352, 45.06, 30.41, 11.23) by more than 1e-4 relative on at least three cases
/// and higher by more than 1 % on none, and (b) the summed wall time of the five
/// solves on two cores is at most 1.25 x the three starts' (the two alternated).
/// Otherwise the three starts stay.
///
/// **Measured (2026-12-21, `STARTS=5` of the transition example against the three
/// starts, two alternated rounds, 80 nodes): not adopted, by (a).** Objectives: outbound
/// 1.393603 and inbound fastest 2.435160 unchanged (the refinement of the coarse best
/// reaches the three starts' optimum), slats flat 30.40531 unchanged (optimal, where the
/// three starts end `acceptable`), flaps and slats flat 11.23236 -> 10.64991 (lower), but
/// the clean flat inbound 45.06207 -> 59.43843 (32 % higher: its coarse best, 44.212 from
/// 10 s, refined in 200 iterations to another optimum at t_f 7.02 s, where each of the
/// three starts on the fine mesh reaches 45.062 at 8.54 s). (b) met: 45.6 and 51.1 s
/// against 83.3 and 96.4 s (0.55 x and 0.53 x; 7 to 22 s per case against 4 to 29 s).
/// The coarse-to-fine solve stays available ([`solve_transition_coarse_to_fine`]).
///
/// **Rule for the coarse-to-fine solve with the default start beside the refinement**
/// (issue 15; written on 2026-12-21 after the measurement above, before this candidate
/// was run; its objectives follow largely from solves measured above, its wall time
/// does not). The candidate: the five factors above on 24 intervals, then on the
/// solve's mesh two solves in parallel, the refinement of the coarse best and the
/// trim-family guess at factor 1 (5 s), the better reported. Adopted if, over the
/// five paper cases at 80 nodes, (a) no objective is higher than the three starts'
/// best by more than 1e-4 relative, and (b) the summed wall time of the five solves on
/// two cores is at most 0.85 x the three starts' (two alternated rounds).
///
/// **Measured (the same day, `STARTS=5 FINE=1` of the transition example, two alternated
/// rounds, 80 nodes): adopted.** (a) met: outbound 1.393603, inbound fastest 2.435160,
/// clean flat 45.06207 (the 5 s start on the fine mesh; the refinement 59.438), slats flat
/// 30.40531 (now `optimal`, the three starts `acceptable`), all unchanged; flaps and
/// slats flat 11.23236 -> 10.64991 (the refinement). (b) met: 54.2 and 64.7 s against
/// 77.0 and 86.9 s (0.70 x and 0.74 x). The default set is this one, with the guess
/// itself first ([`START_FACTORS`]).
///
/// **Rule for a longer start** (issue 15, session 27; written before any solve from it).
/// Seen before: with the measured 11x4.7 the default's reported flat-inbound optima at 80
/// nodes end at t_f 9.6, 13.9 and 12.8 s (clean, slats, flaps and slats), beyond the
/// longest start (10 s), and at 24 nodes IPOPT's lower optima from the same starts end
/// at 10.7 s (clean, 3.883 against the SQP's 4.488 at 8.83 s) and 11.2 s (slats, 1.598
/// against 2.928 at 8.34 s), while every SQP start ends at or below 9.7 s. The set no
/// longer spans the optima's final times. The candidate: a sixth factor, 2.8 (14 s, the
/// longest reported optimum rounded up to a whole second), appended. Adopted if: (a) over
/// the five paper cases at 80 nodes (default multi-start) no reported objective is
/// higher than today's by more than 1e-4 relative (1.74532, 2.32096, 6.49284, 1.45329,
/// 1.47629) and at least one is lower by more than that; (b) at 24 nodes the number of
/// cases where IPOPT from the same starts (the six) finds a lower objective
/// (`tests/python/test_global_quality.py`) does not grow (three today); (c) the summed
/// wall time of the five 80-node solves on two cores is at most 1.25 x today's (two
/// rounds alternated). Otherwise the five factors stay.
///
/// **Measured (`examples/transition.rs`, the five and six factors alternated, two rounds,
/// 80 nodes, two cores): not adopted, by (c).** (a) met: flaps and slats flat 1.47629 ->
/// 1.32205 (t_f 12.83 -> 8.25 s: the 14 s coarse start's optimum, refined), the other
/// four the same. (c) not met: summed wall 32.4 / 34.2 s against 53.3 / 54.6 s (1.62 x):
/// the slats flat inbound's 14 s coarse start runs to the 300-iteration limit (J 30.61)
/// and takes the case from 9..12 s to 29..30 s. (b) was not run. The five factors stay.
pub const START_FACTORS: [f64; 5] = [1.0, 0.5, 0.7, 1.4, 2.0];

/// The active-set tries ([`SqpSettings::active_set_tries`]) of a second copy of every
/// coarse start in the default multi-start (0: no copy, the starts as before).
///
/// Rule (issue 15's global quality, session 31), written after the active-set QPs failed
/// their own rule as a default (at `SqpSettings::active_set_tries`) and before this
/// change was run at 80 nodes. Seen before: at 24 nodes, where the default solve is the
/// best of its five coarse starts and `tests/python/test_global_quality.py` compares it
/// with IPOPT (exact Hessian) from the same five starts, the five paper cases by the
/// default multi-start with `active_set_tries` 0 / 6 against IPOPT's best: outbound
/// 1.841070 / 1.841070 / 1.841070; fastest inbound 2.345595 / **2.343531** / 2.343531;
/// clean flat 8.042178 / **5.474411** / 5.995626; slats flat 3.244630 / 3.313340 /
/// 2.740243; flaps+slats flat 1.174329 / 1.174329 / 1.068030: the QPs' round-off
/// moves the SQP's paths to other local optima, on two of the four cases that fail the
/// global-quality test below IPOPT's. At 80 nodes with 6 in every solve (the rule at
/// the setting): the clean flat inbound 6.61722 against 7.90553, the slats 1.79825
/// against 1.72418. The change: each coarse start also solved with 6 tries (ten coarse
/// solves, in parallel), the best of the ten refined as now; the refinement, the fine
/// start and the fallbacks as now (the caller's tries). So at 24 nodes the reported
/// optimum can only fall; at 80 nodes it falls or rises with the coarse best. Adopted
/// (6 replacing 0) if (a) at 24 nodes the global-quality test passes on more cases
/// than today (one of five), (b) over the ten cases at 80 nodes (the five paper cases
/// of the paper and of the validated model set, the default multi-start) every case
/// ends optimal or acceptable and no reported objective is higher than today's by more
/// than 1e-4 relative (today: paper 1.74910, 2.32792, 7.90553, 1.72418, 1.96580;
/// validated 1.83719, 2.31826, 40.38304, 27.93784, 1.89295); (c) over the held-out
/// fourteen (the seven other solvable combinations, both sets, 80 nodes, one run each)
/// no case usable today ends unusable and no reported objective is higher than today's
/// by more than 1e-4 relative; (d) the summed wall time of the ten, by the medians of
/// two alternated rounds (old, new, old, new; two cores, `examples/transition.rs`), is
/// at most 1.3 x today's, the price of the second copy stated before it is measured;
/// (e) the workspace's tests pass (`scripts/test-all.sh`, the global-quality marks
/// taken off where the cases pass and the pinned figures that move re-pinned with this
/// rule's measurement), and the findings' verdicts of `tailsit reproduce
/// --compare-models validated` are reported as they come out.
///
/// Measured (session 31; two binaries, 0 and 6, alternated, two cores): (b) every case
/// of the ten optimal, nine the same optima, the paper's clean flat inbound **6.61722**
/// against 7.90553 (the optimum IPOPT's exact Hessian finds from the NLP's default start
/// in `bench/compare.py`); the paper's slats flat inbound 1.72418 as before (its coarse
/// best is the plain copy's 3.5 s start, so its chain runs as before). (c) the fourteen
/// held out: every objective the same; the validated flaps+slats fastest outbound
/// `acceptable` instead of `optimal` at the same 2.39640; their summed wall 139.3 ->
/// 176.8 s (one run each). (d) summed wall of the ten 89.82 / 79.87 s today against
/// 98.89 / 93.21 s (medians 84.85 / 96.05 s, 1.13 x). (a) at 24 nodes the test passes
/// on three of the five (one before): the clean fastest inbound 2.343531 (the copy from
/// 2.5 s; IPOPT's best 2.343531), the clean flat inbound 5.474411 (the copy from 10 s;
/// IPOPT's best 5.995626); the slats and flaps+slats flat inbounds still fail (3.244630
/// and 1.174329 against 2.740243 and 1.068030). (e) every Rust test passed, pytest 54
/// passed with the two cases' strict marks reporting XPASS (taken off, then 3 passed, 2
/// expected failures); `tailsit reproduce --compare-models validated` gives every verdict
/// as before (finding 8's clean climb 3.18 -> 2.87 m on the paper set). **Adopted.**
pub const COARSE_ACTIVE_SET_TRIES: usize = 6;

/// Rounds of the re-timed local search on the coarse mesh (0: none; the default of
/// [`SqpSettings::retime_rounds`], which the multi-start solves read). After the coarse
/// starts, the best usable coarse optimum is re-timed onto the same mesh by each of
/// [`RETIME_MOVES`] ([`TransitionNlp::retimed_guess`]) and each is solved like the start
/// it came from, all in parallel; the best usable one lower by more than 1e-6 relative
/// becomes the coarse best and the moves repeat from it, at most this many rounds; the
/// refinement (or, at or below the coarse mesh, the result) then follows as before.
///
/// Rule (issue 15, global quality; session 32), written after the exploration below
/// and before any 80-node run or the global-quality test was run with it. Seen before
/// (`examples/retime_probe.rs`, 24 nodes, the best of the ten coarse starts re-timed
/// by the eight moves, four rounds): the paper's slats flat inbound 3.244630 ->
/// 2.771627 -> 2.353710 -> 2.194584 -> 1.720999, flaps+slats 1.174329 -> 1.068030
/// (IPOPT's best from the same starts 2.740243 and 1.068030). The NLP's local optima
/// there differ in the node at which the manoeuvre's fast phase (the flare) falls: the
/// 3.244630 and 2.740243 optima have the same shape, the flare one interval apart, so
/// a solver started from one stays there. Adopted (the constant set to 4) if (a) at 24
/// nodes `tests/python/test_global_quality.py` passes on at least four of the five
/// paper cases (three today); (b) at 80 nodes the ten cases (the paper and validated
/// sets' fastest outbound, fastest inbound and clean, slats and flaps+slats flat
/// inbounds) end usable and none higher than today's objective by more than 1e-4
/// relative; (c) the fourteen other solvable cases of both sets (held out) none higher
/// by more than 1e-4 relative; (d) the ten's summed wall at 80 nodes, two cores, two
/// rounds alternated with today's build, at most 1.6 times today's (medians); (e) the
/// tests pass, the findings tests and `tailsit reproduce` re-judged with their verdict
/// rules unchanged (pinned figures that move are updated and reported). Otherwise it
/// stays 0.
///
/// Measured (session 32, `examples/transition.rs`, two cores, two rounds alternated
/// with today's build): **not adopted**, by (b). The ten cases' objectives the same but
/// two: the paper's flaps+slats flat inbound 1.96580 -> **1.45239**, but the paper's
/// slats flat inbound 1.72418 -> 1.72883 (+0.27 %): its re-timed coarse optimum (1.72
/// at 24 nodes, against 3.24) refines to a usable 80-node optimum, so the fallback that
/// finds today's 1.72418 (the fine start with the exact element Hessians, run only where
/// no fine solve is usable, [`FINE_START_FIRST_FALLBACK`]) no longer runs. (d) summed
/// wall 108.1 / 118.3 s today against 161.0 / 165.6 s (medians 1.44 x). (a) and (c)
/// were not run.
///
/// Rule for a second variant (session 32), written after the first failed and after
/// its figures above: the search's best is refined on the solve's mesh *beside*
/// today's solves instead of in place of today's refinement: today's coarse best is
/// refined as today, beside the fine start, with today's fallbacks decided on those
/// solves alone, so every solve of today's default runs as today, bit for bit; where
/// the search found a lower coarse optimum its refinement is one more fine solve (run
/// in parallel with today's), and the result is the best of all. Then no reported
/// objective can be higher than today's; at or below the coarse mesh it is the first
/// variant (the best of the starts and the re-timed solves). Adopted (the constant set
/// to 4) if (a) as above; (b') the ten cases' and the fourteen held-out cases'
/// objectives are today's or lower (by construction, checked); (d') the ten's summed
/// wall at most 1.8 times today's (medians, two rounds alternated; the first variant
/// measured 1.44 x); (e) as above.
///
/// Measured (session 32, two cores): **adopted**. (a) at 24 nodes all five paper cases
/// pass (IPOPT exact from the same five starts finds nothing lower): the clean fastest
/// inbound 2.343531 -> 2.329776 (IPOPT's best 2.343531), the clean flat inbound
/// 5.474411 -> 4.243985 (5.995626), the slats flat inbound 3.244630 -> 1.720999
/// (2.740243), the flaps+slats flat inbound 1.174329 -> 1.068030 (1.068030), the
/// fastest outbound 1.841070 (the same); the test's two strict marks came off. (b') at
/// 80 nodes the ten cases today's optima but one lower: the paper's flaps+slats flat
/// inbound 1.96580 -> **1.45239**; the fourteen held out every objective today's. (d')
/// summed wall of the ten, alternated (today, new, today, new, ...): today 108.1 /
/// 118.3 / 99.8 s, new 169.0 / 146.2 s (medians 1.45 x). (e) below, in the commit that
/// set it.
///
/// Seen after the adoption (not a rule yet): at 80 nodes IPOPT exact from the five
/// starts still finds a lower flaps+slats flat inbound (1.37518 against 1.45239); the
/// same moves applied on the 80-node mesh to the reported optimum
/// (`examples/retime_probe.rs` with `NODES=80 X0=...`), each a warm-started solve of
/// 1..2.5 s there, reach 1.375179 in the first round (the last interval dropped) and
/// 1.287162 in the second: a search on the solve's own mesh is the next step (session
/// 33: [`FINE_RETIME_ROUNDS`], adopted by the third variant of its rule).
pub const RETIME_ROUNDS: usize = 4;

/// The moves of the re-timed search on the solve's own mesh ([`FINE_RETIME_ROUNDS`],
/// the third variant of its rule): each of [`RETIME_MOVES`]' by one interval.
pub const FINE_RETIME_MOVES: [(RetimeMove, usize); 4] = [
    (RetimeMove::Prepend, 1),
    (RetimeMove::Append, 1),
    (RetimeMove::DropStart, 1),
    (RetimeMove::DropEnd, 1),
];

/// At most this many rounds of the re-timed search on the solve's own mesh, by
/// [`FINE_RETIME_MOVES`] (0: none; at most [`SqpSettings::retime_rounds`]).
///
/// The rules below name the switches their runs were built with: the first variant's
/// `RETIME_ON_FINE_MESH` (all [`RETIME_MOVES`], [`SqpSettings::retime_rounds`] rounds)
/// and the third's `FINE_RETIME_ONE_INTERVAL` (the moves [`FINE_RETIME_MOVES`]); both
/// were removed after the third was adopted, leaving this constant at 1 and those moves.
///
/// Whether the re-timed local search ([`RETIME_ROUNDS`], [`RETIME_MOVES`]) also runs on
/// the solve's own mesh when it is finer than the coarse one: after every fine solve of
/// [`solve_transition_coarse_to_fine`], the best usable one is re-timed by each move and
/// each is solved again like the solve it came from (its settings, so the fine mesh's
/// Hessian), all in parallel, while the best lowers by more than 1e-6 relative, at most
/// [`SqpSettings::retime_rounds`] rounds; the result is the best of all, so never higher
/// than without it.
///
/// Rule (issue 15, global quality at 80 nodes; session 33), written before any run of it
/// but this one. Seen before (`examples/retime_probe.rs` with `NODES=80 X0=...
/// OBJECTIVE=1`, from the reported 80-node optimum of the paper's flaps+slats flat
/// inbound, 1.452393, the moves solved with the fine mesh's objective Hessians): round 0
/// 1.375179 (the last interval dropped) and 1.311273 (two dropped), round 1 1.287162,
/// round 2 nothing lower; each solve 0.4..1.3 s on one core (IPOPT exact from the five
/// starts: best 1.37518). Adopted (the constant set to true) if (a) at 80 nodes, for
/// each of the five paper cases (the fastest outbound, the fastest inbound and the clean,
/// slats and flaps+slats flat inbounds), IPOPT with the exact Hessian from each of the
/// five starts (`TransitionNlp.initial_guess()` at the five final-time guesses) finds no
/// objective lower than the reported one by more than 1e-4 relative; (b) the ten cases'
/// (the paper and validated sets) and the fourteen held-out cases' objectives are
/// today's or lower (by construction; checked) and every one usable; (c) the ten's
/// summed wall at 80 nodes, two cores, at most 1.5 times today's (medians of two
/// rounds alternated with today's build); (d) the tests pass, the findings tests and
/// `tailsit reproduce` re-judged with their verdict rules unchanged (pinned figures that
/// move are updated and reported). Otherwise false, and the failure reported.
///
/// Measured (session 33, `examples/transition.rs`, two cores, two rounds alternated with
/// today's build): **not adopted**, by (c). (b) every one of the ten usable, today's or
/// lower: the paper's clean flat inbound 6.61722 -> 5.56762, slats flat 1.72418 ->
/// 1.72400 (acceptable), flaps+slats flat 1.45239 -> **1.28716**; the validated clean
/// flat 40.38304 -> 37.90190, slats flat 27.93784 -> 26.80166; the other five the same.
/// (c) summed wall of the ten: today 137.8 / 166.3 s, with it 446.6 / 504.2 s (medians
/// 3.13 x): the validated clean and slats flat inbounds take 120..153 s (20..26 s
/// today), several rounds of eight fine solves each. (a) was not run.
///
/// Rule for a second variant (session 33), written after the first's figures above and
/// before its own runs: the search on the solve's mesh runs at most
/// [`FINE_RETIME_ROUNDS`] rounds (the first ran up to [`SqpSettings::retime_rounds`],
/// four). Seen in the first variant: the paper's flaps+slats flat inbound's first round
/// alone reaches 1.311273 (IPOPT's best 1.37518); a case whose search stopped after one
/// round cost 4..10 s more (the fastest outbound and inbound). Adopted (the constant set
/// to 1) if (a), (b) and (d) as above, and (c') the ten's summed wall at most 1.8 times
/// today's (medians of two rounds alternated with today's build): global quality at the
/// default mesh is a requirement of the issue, and the speed target (0.5 s a case) is
/// out of reach by other means today. Otherwise 0, and the failure reported.
///
/// Measured (session 33, two rounds alternated): **not adopted**, by (c'). (b) the ten
/// usable, today's or lower: the paper's clean flat inbound 6.61722 -> 5.56762, slats
/// flat 1.72418 -> 1.72400 (acceptable), flaps+slats flat 1.45239 -> 1.31127; the
/// validated clean flat 40.38304 -> 39.76973, slats flat 27.93784 -> 27.47742; the
/// other five the same. (c') summed wall: today 161.8 / 164.5 s, with it 304.5 / 324.8 s
/// (medians 1.93 x); one round costs 4..8 s on the paper's fastest cases and 35..45 s on
/// the validated clean and slats flat inbounds, whose re-timed solves take up to 244
/// iterations (the validated clean flat: 244, 31, 18, 211 for the one-interval moves,
/// 173, 35, 215, 38 for the two-interval ones). (a) was not run.
///
/// Rule for a third variant (session 33), written after the second's figures above and
/// before its own runs: the one round on the solve's mesh with the four one-interval
/// moves alone ([`FINE_RETIME_MOVES`]; half the solves, the smallest re-timings of the
/// finer mesh). Seen before it: from the second variant's outcomes, the one-interval
/// moves reach 1.375179 on the paper's flaps+slats flat inbound (the probe; IPOPT's best
/// 1.37518), 6.111566 on the paper's clean flat inbound (IPOPT's best 6.61722; the
/// two-interval moves 5.567624), 39.904144 on the validated clean flat (39.769729).
/// Adopted (the constants set to 1 round of [`FINE_RETIME_MOVES`]) if (a), (b), (c')
/// and (d) as above. Otherwise [`FINE_RETIME_ROUNDS`] stays 0, and the failure reported.
///
/// Measured (session 33, two cores, two rounds alternated with today's build):
/// **adopted**. (a) at 80 nodes IPOPT exact from the five starts finds nothing lower on
/// any of the five paper cases: the fastest outbound 1.74910 (IPOPT 1.749099 from every
/// start), the fastest inbound 2.32792 (2.327920), the clean flat inbound 6.61722 ->
/// 6.11157 (IPOPT's best 6.61722), the slats flat inbound 1.72418 -> 1.72402 (1.72418),
/// the flaps+slats flat inbound 1.45239 -> **1.375179** (1.37518; the last interval
/// dropped). (b) the ten usable, today's or lower: those three and the validated clean
/// flat 40.38304 -> 39.90414, slats flat 27.93784 -> 27.47742, the other five the same;
/// the fourteen held out usable (two were acceptable), today's or lower: the paper's
/// flaps+slats fastest outbound 2.03031 (acceptable) -> 2.02914 (optimal), fastest
/// inbound 1.83403 -> 1.83286, the validated flaps+slats fastest outbound 2.39640
/// (acceptable) -> 2.39629 (optimal), flat outbound 0.29130 -> 0.29124, the other ten the
/// same. (c') summed wall of the ten: today 176.8 / 173.2 s, with it 242.7 / 213.3 s
/// (medians 1.30 x). (d) in the commit that set it.
pub const FINE_RETIME_ROUNDS: usize = 1;

/// The re-timing moves of the local search ([`RETIME_ROUNDS`]): the start trim
/// prepended for 1 or 2 intervals, the final trim appended for 1 or 2, the first 1 or 2
/// intervals dropped, the last 1 or 2 dropped; `(move, intervals)`.
pub const RETIME_MOVES: [(RetimeMove, usize); 8] = [
    (RetimeMove::Prepend, 1),
    (RetimeMove::Append, 1),
    (RetimeMove::DropStart, 1),
    (RetimeMove::DropEnd, 1),
    (RetimeMove::Prepend, 2),
    (RetimeMove::Append, 2),
    (RetimeMove::DropStart, 2),
    (RetimeMove::DropEnd, 2),
];

/// One re-timing of a transition on its own mesh (interval length `h = t_f / N`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RetimeMove {
    /// The start trim held for `k h` first (final time `t_f + k h`).
    Prepend,
    /// The final trim held for `k h` at the end (final time `t_f + k h`).
    Append,
    /// The first `k h` left out (final time `t_f - k h`).
    DropStart,
    /// The last `k h` left out, the final trim kept as the last node (final time `t_f - k h`).
    DropEnd,
}

impl RetimeMove {
    /// The move's name, as in the start outcomes.
    pub fn name(self) -> &'static str {
        match self {
            RetimeMove::Prepend => "start trim prepended",
            RetimeMove::Append => "final trim appended",
            RetimeMove::DropStart => "first intervals dropped",
            RetimeMove::DropEnd => "last intervals dropped",
        }
    }

    /// The warm start of `nlp` from its solution `z` re-timed by `k` intervals, or
    /// `None` where the new final time would not be positive.
    pub fn guess(self, nlp: &TransitionNlp, z: &[f64], k: usize) -> Option<Vec<f64>> {
        let tf = nlp.t_f(z);
        let d = k as f64 * tf / nlp.settings.nodes as f64;
        let r = match self {
            RetimeMove::Prepend => nlp.retimed_guess(z, tf + d, |t| t - d),
            RetimeMove::Append => nlp.retimed_guess(z, tf + d, |t| t),
            RetimeMove::DropStart => nlp.retimed_guess(z, tf - d, |t| t + d),
            RetimeMove::DropEnd => {
                let end = tf - d;
                nlp.retimed_guess(z, end, |t| if t >= end * (1.0 - 1e-12) { tf } else { t })
            }
        };
        r.ok()
    }
}

/// The coarse mesh of the coarse-to-fine rule at [`START_FACTORS`] (intervals; see
/// [`solve_transition_coarse_to_fine`]).
///
/// Rule for another coarse mesh (session 18, written before either was run; chosen
/// from one scan in session 17): 16 or 40 intervals replace 24 if, over the five paper
/// cases at 80 nodes (the default multi-start otherwise unchanged), (a) no reported
/// objective is higher than with 24 by more than 1e-4 relative, (b) at 24 nodes (where
/// 16 refines and 40 does not apply) the number of cases where IPOPT's best from the
/// same starts is lower (`tests/python/test_global_quality.py`) does not grow (one
/// today), and (c) the summed wall time at 80 nodes (two cores, alternated) is at most
/// 0.85 times 24's; of two that pass, the faster.
///
/// Measured (a local build, `examples/transition.rs`): **neither adopted**, 24 kept.
/// 16 fails (b): at 24 nodes, refined from 16, the optima rise (inbound fastest 2.47667,
/// clean flat 66.38752, slats 42.17484, flaps+slats 13.76351), so IPOPT is lower on
/// four cases. 40 fails (c): at 80 nodes the optima are the same or within 1e-4
/// (inbound fastest 2.43527 against 2.43516, flaps+slats lower, 10.42763) but the wall
/// time 70.5 / 70.3 s against 46.9 / 47.4 s (1.49 x).
pub const COARSE_NODES: usize = 24;

/// The Hessian of the default multi-start's solves on the solve's own mesh (the
/// refinement of the coarse best and the fine start) when the SQP's is the default
/// ([`HessianKind::ExactElements`]): the objective's element Hessians, a generalised
/// Gauss-Newton Hessian, at the refreshes, with the Lagrangian's BFGS updates between.
/// The coarse starts keep the mirrored element Hessians.
///
/// Adopted in session 22 by the rule at [`HessianKind`] ("the objective's Hessians on
/// the fine mesh only", written before it was run): the five paper cases at 80 nodes
/// reach today's optima, every one (1.39360, 2.43516, 45.06207, 30.40531, 10.64991),
/// as do the held-out `validated` model set's five (1.49166, 2.40110, 60.11422,
/// 44.39796, 12.90599); summed wall time on two cores, two alternated rounds, 45.0 /
/// 41.3 s before against 32.2 / 32.1 s (0.74 x; the validated set, one round, 106.0 ->
/// 76.7 s). By case (paper set, first round, before -> after): outbound 2.6 -> 3.1 s,
/// fastest inbound 11.9 -> 4.2 s, flat inbounds clean 11.1 -> 5.0 s, slats 13.7 -> 7.2
/// s, flaps and slats 5.7 -> 12.7 s (its fine 5 s start takes 253 iterations to another
/// optimum, 16.468, against 58 to 21.418; the refinement reports).
///
/// Found after the adoption, on a case outside the rule's ten (session 22): the flaps
/// and slats fastest outbound at 80 nodes ended both fine solves and the fallback at the
/// iteration limit (violation 1.5e-3, J 1.50889) where the exact element Hessians had
/// reached `acceptable` at 1.60912: a fastest transition's objective is nearly linear
/// (`w1 t_f`), so its curvature is the constraints', which these Hessians drop (as on
/// HS10, `tests/hock_schittkowski.rs`). Since then, where no fine solve is usable the
/// refinement is solved again with the coarse solves' Hessian (the case: `acceptable`
/// at 1.60912 again, in 51 s of wall against 24 s before the adoption); the paper's and
/// the validated set's five cases never reach that fallback, so their figures above
/// stand.
///
/// Measured afterwards on the seven other solvable combinations of direction,
/// configuration and weights (paper set, 80 nodes, two cores, one run each; outside the
/// rule, reported, not judged): every objective the same, wall time before -> after
/// outbound clean flat 4.1 -> 3.4 s, outbound slats fastest 2.3 -> 2.5 s, outbound slats
/// flat 12.6 -> 12.2 s, outbound flaps and slats fastest 26.8 -> 48.1 s (the fallback),
/// outbound flaps and slats flat 10.6 -> 13.4 s, inbound slats fastest 5.0 -> 4.6 s,
/// inbound flaps and slats fastest 29.1 -> 36.4 s: 90.4 -> 120.7 s in all (1.34 x), the
/// flaps and slats cases slower (the flapped configurations' fine solves need the
/// constraints' curvature). The flapped cases fail at their boundary trims either way.
/// The same seven on the validated model set: 270.2 -> 370.7 s (1.37 x), the same
/// optima but the inbound slats fastest's (lower, 2.30061 -> 2.29795, in 8.1 s against
/// 36.7 s), the flaps and slats outbounds failing either way (docs/performance-history.md).
pub const FINE_HESSIAN: HessianKind = HessianKind::Objective;

/// [`SqpSettings::qp_refinement_below_kkt`] of the default solve's solves on the fine
/// mesh (those that take [`FINE_HESSIAN`]) and of a single solve, where the caller's
/// is `None`; the coarse starts of a multi-start and their re-timed search keep the
/// caller's (`None`: every QP refined).
///
/// Rule for `Some(1e-4)` (issue 15, session 36), written after the same threshold in
/// every solve failed its rule (at [`SqpSettings::qp_refinement_below_kkt`]: 0.59 x
/// the wall, but the clean flat inbound's coarse solves took other paths to another
/// best, and the case ended at 6.61722 against 6.11157) and before this was run. The
/// coarse solves are then the same bits, so the refinement starts from today's
/// coarse optimum, and only the fine solves' paths move; at 24 nodes nothing changes.
/// Adopted if, over the five paper cases at 80 nodes each solved by the default
/// multi-start (today 1.74910, 2.32792, 6.11157, 1.72402, 1.37518), (a) every case
/// ends with today's status and no reported objective is higher than today's by more
/// than 1e-4 relative; (b) the summed wall time of the five (two cores,
/// `examples/transition.rs`, two alternated rounds, old, new, old, new) is at most
/// 0.85 times today's by the medians. (The 24-node global-quality test judges
/// nothing here: it solves no fine mesh.) Reported beside it and not judging: the
/// validated set's five cases.
///
/// Measured (session 36, `examples/transition.rs` built with None and with
/// `Some(1e-4)`, two cores, old, new, old, new): **adopted**. (a) every case
/// optimal at today's objective (1.74910, 2.32792, 6.11157, 1.72402, 1.37518; SQP
/// iterations over all solves 542 / 2174 / 2237 / 2951 / 2164 -> 535 / 2175 / 2234 /
/// 2922 / 2162). (b) summed wall 118.3 / 87.3 s against 86.4 / 78.5 s (medians 102.8
/// -> 82.5 s, 0.80 x; the two pairs 0.73 and 0.90 x, the machine's phase moving
/// between them); by case, first pair, 8.8 -> 7.2, 19.2 -> 14.8, 27.2 -> 19.2, 48.4
/// -> 35.2, 14.7 -> 10.0 s. Held out, the validated set (one run each): summed wall
/// 118.7 -> 95.1 s (0.80 x); three cases the same optima, optimal; the clean flat
/// inbound the same objective (39.90414) but `acceptable` (KKT 3.5e-5) instead of
/// optimal, and the slats flat inbound higher, 27.47742 -> **27.98690** (+1.9 %):
/// the fine solves' paths moved, and so did the local optimum the search reached.
///
/// Rule for single solves (one start: [`solve_transition_starts`] with one start,
/// [`solve_transition_from`] with one factor, the wheel's `start_factors=[1.0]` that
/// `bench/compare.py` times) taking this threshold too where the caller's is `None`
/// (issue 15's target of 0.5 s a case is for one solve from the default start),
/// written after the adoption above and before it was run. Seen before: the single
/// starts with refinement off in every QP (the figures at
/// [`SqpSettings::qp_refinement_below_kkt`]). Adopted if, over the five paper cases
/// from the default start (factor 1) at 80 nodes on one core (`examples/transition.rs`
/// with `STARTS=1` and `RAYON_NUM_THREADS=1`, without and with `QPREF=1e-4`, two
/// alternated rounds), (a) every case ends with today's status and no objective is
/// higher than today's by more than 1e-4 relative, and (b) the summed time of the five
/// is at most 0.85 times today's by the medians. Reported beside it and not judging:
/// the validated set's five.
///
/// Measured (session 36, one binary, alternated): **adopted**. (a) every case optimal
/// at today's objective (1.74910, 2.33297, 7.90553, 1.72418, 1.96580) in 25 / 103 /
/// 81 / 166 / 93 SQP iterations against 25 / 108 / 81 / 172 / 96; (b) summed time
/// 19.79 / 19.19 s against 15.12 / 13.25 s (medians 19.49 -> 14.19 s, 0.73 x): the
/// clean fastest outbound 1.18 / 1.26 -> 0.94 / 0.94 s (Clarabel 0.69 -> 0.44 s), the
/// fastest inbound 4.81 / 4.46 -> 3.38 / 3.33 s, clean flat 3.28 / 2.97 -> 2.53 / 2.43
/// s, slats flat 6.57 / 6.62 -> 5.22 / 4.14 s, flaps+slats flat 3.96 / 3.89 -> 3.05 /
/// 2.41 s. Held out, the validated set (one run each): three the same optima
/// (optimal), 16.7 -> 19.3 s in all; the slats flat inbound from a line-search
/// failure (J 55.82, violation 1.6) to optimal at 36.79826, the flaps+slats flat
/// inbound from optimal (1.89295) to a line-search failure (violation 2.7): a single
/// start's outcome moves with its path either way.
pub const FINE_QP_REFINEMENT_BELOW_KKT: Option<f64> = Some(1e-4);

// Rule for QPs on predicted active sets near the solution (issue 15, session 39;
// written before it is built or run). Seen before (session 39, the five single-start
// paper cases at 80 nodes, one core): 144 of their 468 SQP iterations are taken at
// iterates whose KKT measure is at most 1e-2 (16 / 54 / 14 / 31 / 29), each QP an
// interior-point solve of ~20 Clarabel iterations (12..15 ms), where an equality QP on
// a predicted active set costs ~1.5 ms (session 31, at `SqpSettings::active_set_tries`,
// where tries in every QP moved the multi-start's optima: the early iterations choose
// the basin, the late ones do not). The change: a setting
// `SqpSettings::qp_active_set_below_kkt` (`None`, today's: never), under which the QPs
// of iterates whose KKT measure is at most the threshold are first tried on the last
// QP's active set with 6 corrections (`COARSE_ACTIVE_SET_TRIES`' number), the others
// as today; taken, with 1e-2, by the solves that take `FINE_QP_REFINEMENT_BELOW_KKT`
// (the default solve's fine-mesh solves and single solves) where the caller gives
// none and no active-set tries of its own. Adopted if (a) the five paper cases from
// the default start at 80 nodes on one core (`examples/transition.rs`, `STARTS=1`,
// `RAYON_NUM_THREADS=1`) end with today's statuses, no objective higher than today's
// by more than 1e-4 relative, and their summed time, by the medians of three
// alternated rounds (old, new, ...), at most 0.92 times today's; (b) the five paper
// cases by the default multi-start at 80 nodes (two cores) end with today's statuses,
// no objective higher than today's by more than 1e-4 relative, and their summed wall,
// by the medians of two alternated rounds, not higher than today's; (c) the
// workspace's tests and the README's test command pass (pinned figures that move
// re-pinned with this measurement). Reported beside it and not judging: the
// validated set's five single starts.
//
// Measured (session 39, old and new builds alternated): **not adopted**, by (b)'s
// wall clause. (a) held: the five single starts optimal at today's objectives
// (1.74910, 2.33297, 7.90553, 1.72418, 1.96580) in 25 / 107 / 81 / 167 / 90 SQP
// iterations against 25 / 103 / 81 / 166 / 93; summed time, old / new in three
// rounds, 12.17 / 10.97, 12.39 / 9.97, 12.38 / 11.23 s (medians 12.38 -> 10.97 s,
// 0.886 x; Clarabel's time on the slats flat inbound 2.08 -> 1.53..1.88 s). (b) every
// case optimal at today's objective (1.74910, 2.32792, 6.11157, 1.72402, 1.37518;
// SQP iterations over all solves 535 / 2175 / 2234 / 2922 / 2162 -> 530 / 2172 / 2234
// / 2922 / 2158), but the summed wall, old / new in two rounds, 75.94 / 71.52 and
// 74.66 / 80.98 s: medians 75.30 against 76.25 s, higher (the second new round in a
// slower phase: its slats flat inbound 35.7 s against 31.6..32.4 s in the other three,
// at the same iterations). (c) was not run. The setting stays an option
// ([`SqpSettings::qp_active_set_below_kkt`], `QPAS=k` in `examples/transition.rs`),
// not a default.
//
// Rule for single solves alone (issue 15, session 39; written after the rule above
// failed and before this is run). Seen before: the rule above's single-start figures
// (1e-2: the same optima in 0.886 x the time), and one exploratory run of the five
// single starts, not alternated, with the option set by `QPAS`: summed 8.3 s with
// 1e-1, 11.2 s with the tries in every QP (`QPAS=inf`: the early QPs' active sets
// change, and failed tries cost equality QPs; the flaps+slats flat inbound then ends
// at another optimum, 2.07375), against 10.0..12.4 s for 1e-2 and today over the
// session. The change: in a single solve (one start: the `starts.len() <= 1` branch
// of `solve_transition_coarse_to_fine`, which `bench/compare.py`, the wheel's
// `start_factors=[1.0]` and one-start runs take), where the caller gives no threshold
// and no active-set tries, the QPs of iterates whose KKT measure is at most `k` first
// tried on the last QP's active set (`ACTIVE_SET_TRIES_BELOW_KKT` corrections); a
// multi-start's solves as today. `k` from {1e-2, 1e-1}. Judged by instruction counts,
// which the machine's phase does not move (the wall clause of the rule above was
// decided by one): adopted if (a) the five paper cases from the default start at 80
// nodes on one thread (`examples/transition.rs`, `STARTS=1`, `RAYON_NUM_THREADS=1`)
// end with today's statuses and no objective higher than today's by more than 1e-4
// relative; (b) their summed instructions (`valgrind --tool=callgrind`) are at least
// 8 % below today's; (c) a multi-start case (the clean fastest outbound by the
// default solve) ends at today's objective in today's iterations; (d) the
// workspace's tests and the README's test command pass. Of two that pass, the one
// with fewer instructions. Reported beside it and not judging: the summed wall of
// three alternated rounds; the validated set's five single starts.
//
// Measured (session 39; `QPAS=k` in one binary for the instruction counts, which
// takes the same path as the constant): **1e-1 adopted**. (a) both thresholds end the
// five cases optimal at today's objectives (1.74910, 2.33297, 7.90553, 1.72418,
// 1.96580): SQP iterations today 25 / 103 / 81 / 166 / 93, 1e-2 25 / 107 / 81 / 167 /
// 90, 1e-1 25 / 107 / 81 / 158 / 90. (b) summed instructions today 244.01e9 (15.77,
// 56.34, 40.57, 82.00, 49.33e9; a repeat 15.771422e9 against 15.771418e9 on the
// first case), 1e-2 210.48e9 (-13.7 %: 12.43, 51.26, 36.76, 71.02, 39.01e9), 1e-1
// 206.01e9 (-15.6 %: 13.99, 51.40, 36.99, 66.23, 37.40e9). (c) the default solve's
// clean fastest outbound optimal at 1.74910 in 535 iterations, as today. Reported:
// summed wall of the five, old / new in three alternated rounds, 11.73 / 9.26, 14.36
// / 10.23, 13.11 / 11.68 s (medians 13.11 -> 10.23 s, 0.78 x); the validated set's
// five, one run each, the same statuses and objectives (1.83719, 2.32423, 39.89264,
// 36.79826 optimal, the flaps+slats flat inbound a line-search failure either way),
// 18.26 -> 15.32 s. (d) passed: the fresh-clone CI on 22b8849 (1 237 s).

/// [`SqpSettings::qp_active_set_below_kkt`] of a single solve (one start) where the
/// caller gives no threshold and no active-set tries of its own (the second rule
/// above; by the first, a multi-start's solves take none).
pub const SINGLE_QP_ACTIVE_SET_BELOW_KKT: Option<f64> = Some(1e-1);

/// `sq` for a single solve: [`SINGLE_QP_ACTIVE_SET_BELOW_KKT`] where the caller gave no
/// active-set threshold or tries.
fn single_solve_active_sets(sq: SqpSettings) -> SqpSettings {
    SqpSettings {
        qp_active_set_below_kkt: match sq.active_set_tries {
            0 => sq
                .qp_active_set_below_kkt
                .or(SINGLE_QP_ACTIVE_SET_BELOW_KKT),
            _ => sq.qp_active_set_below_kkt,
        },
        ..sq
    }
}

/// `sq` for a solve on the solve's own mesh: [`FINE_QP_REFINEMENT_BELOW_KKT`] where
/// the caller gave no refinement threshold.
fn on_solve_mesh_refinement(sq: SqpSettings) -> SqpSettings {
    SqpSettings {
        qp_refinement_below_kkt: sq.qp_refinement_below_kkt.or(FINE_QP_REFINEMENT_BELOW_KKT),
        ..sq
    }
}

/// Whether, where no fine solve of [`solve_transition_coarse_to_fine`] is usable with
/// [`FINE_HESSIAN`], the fine starts are solved with the coarse solves' Hessian (the
/// mirrored exact element Hessians) before the refinement is (the first fallback
/// since session 22).
///
/// Rule (session 29), written after the fine start with both Hessians (below) failed its
/// rule by 0.2 % of time, and before this was run. That measurement predicts the paper set: four
/// of its cases never reach the fallback (the same bits), and on the slats flat inbound
/// the fine start with the exact element Hessians is optimal at 1.72418 in 172
/// iterations against the refinement's 2.04154 in 254. So the rule judges both model
/// sets, and the validated set's five are the test the paper set cannot be: adopted
/// if, over the ten cases at 80 nodes (the five paper cases of the paper and the
/// validated model sets) by the default multi-start, (a) every case ends optimal or
/// acceptable, (b) no reported objective is higher than today's by more than 1e-4
/// relative (paper 1.74910, 2.32792, 7.90553, 2.04154, 1.96580; validated 1.83719,
/// 2.31826, 40.38304, 27.93784, 1.91489), and (c) the summed wall time of the ten is at
/// most today's, by the medians of two alternated rounds (two cores,
/// `examples/transition.rs`).
///
/// Measured: **adopted**. (a) every case optimal; (b) eight cases the same bits (they
/// never reach the fallback), the paper set's slats flat inbound **1.72418** (t_f 16.33
/// s) against 2.04154 and the validated set's flaps and slats flat inbound **1.89295**
/// (t_f 12.55 s) against 1.91489 (there the exact fine start is optimal where session
/// 28's last fallback had been needed); (c) the summed wall of the ten 131.36 / 135.19 s
/// today against 113.95 / 119.75 s (medians 133.27 / 116.85 s, 0.88 x): the paper slats
/// case 21.66 / 22.41 -> 17.65 / 19.32 s, the validated flaps and slats case 27.86 /
/// 28.91 -> 14.68 / 14.61 s.
///
/// Measured before it in session 29, each by its own rule, and not adopted (their code
/// removed; the figures stay here):
///
/// *The coarse starts' iteration limit 150* (with the restoration phase,
/// `SqpSettings::restoration_max_iter`).
///
/// Rule for 150 (session 29; written after the feasibility-restoration phase failed its
/// own rule by time, `SqpSettings::restoration_max_iter`, and after seeing the coarse
/// starts' iteration counts of the five paper cases: every coarse start that ends
/// usable takes at most 132 iterations but the flaps+slats flat inbound's 3.5 s start,
/// 214, optimal at 1.24252 where the case's best coarse optimum is 1.17433; the slats
/// flat inbound's 10 s start runs to the 300-iteration limit, unusable): a limit of 150
/// together with `SqpSettings::restoration_max_iter` 50 replace 300 and 0 if, over the
/// five paper cases at 80 nodes by the default multi-start, (a) every case ends optimal
/// or acceptable, (b) no reported objective is higher than today's (1.74910, 2.32792,
/// 7.90553, 2.04154, 1.96580) by more than 1e-4 relative, and (c) the summed wall time
/// of the five falls by at least 10 %, by the medians of two alternated rounds (old,
/// new, old, new; two cores, `examples/transition.rs`). Held out and reported, not
/// judging: the validated set's five cases and the 24-node cases (which have no coarse
/// mesh).
///
/// Measured (two cores, alternated): **not adopted**, by (c). (a) and (b) met: four cases
/// the same optima, the slats flat inbound lower (1.76698, acceptable, against 2.04154);
/// the summed wall 36.23 / 36.99 s today against 34.87 / 35.15 s (medians 36.61 /
/// 35.01 s: 4.4 % less, the rule asked 10 %). The flaps and slats case 5.19 / 5.25 ->
/// 4.55 / 4.54 s (713 -> 649 iterations), the slats case 21.56 / 22.49 -> 21.16 /
/// 21.39 s: its two fine solves (224 and 245 iterations, in parallel) are its time now.
///
/// *The fine start solved with both Hessians*, beside the refinement: each fine start
/// also with the coarse solves' Hessian.
///
/// Rule (session 29, written before the default solve was run with it). Seen before:
/// `bench/compare.py` (one core, each solver from the NLP's default start at 80 nodes)
/// measured tailsit's SQP with the exact element Hessians on the paper's slats flat
/// inbound at J **1.72418** (optimal, 172 iterations, 6.75 s), IPOPT with the exact
/// Hessian 1.72760, while the default multi-start reports 2.04154 (22 s of wall on two
/// cores): its fine factor-1 start with the objective's Hessians ends in a line-search
/// failure (J 1.76808, 63 iterations), as does the refinement, and the exact-Hessian
/// fallback refines the coarse best to the higher optimum. The change: the fine start
/// twice, with each Hessian; the reported optimum is the best usable of the fine solves
/// as now, so it can only fall. Adopted if, over the five paper cases at 80 nodes by
/// the default multi-start, (a) every case ends optimal or acceptable, (b) no reported
/// objective is higher than today's (1.74910, 2.32792, 7.90553, 2.04154, 1.96580) by
/// more than 1e-4 relative, and (c) the summed wall time of the five is at most
/// today's, by the medians of two alternated rounds (old, new, old, new; two cores,
/// `examples/transition.rs`). Held out and reported, not judging: the validated set's
/// five cases, and `tailsit reproduce`'s time.
///
/// Measured (two cores, alternated): **not adopted**, by (c), by 0.2 %. (a) and (b)
/// met: four cases the same optima, the slats flat inbound **1.72418** (optimal, the
/// new solve, 172 iterations; t_f 16.33 s, highest climb 0.16 m) against 2.04154. The
/// summed wall 36.77 / 37.05 s today against 37.05 / 36.92 s (medians 36.91 / 36.98 s,
/// 1.002 x): the slats case 22.22 / 22.35 -> 14.42 / 14.10 s (no fallback runs), the
/// other four slower by the third fine solve on two cores (outbound 2.19 -> 2.82 s,
/// fastest inbound 4.50 -> 7.13 s, clean flat 2.69 -> 4.73 s, flaps and slats 5.18 ->
/// 7.94 s).
pub const FINE_START_FIRST_FALLBACK: bool = true;

/// The curvature added to the diagonal of the control rates' (scaled) Hessian at every
/// refresh in the last fallback of [`solve_transition_coarse_to_fine`]
/// ([`SqpSettings::damping`]).
///
/// Rule for that fallback (session 23, written after exploring it on the validated
/// model set's flaps+slats fastest outbound, the case that chose the value among 0.001,
/// 0.01, 0.1 and 1 from the 5 s start, and checked once on the flat outbound at 0.01;
/// there, from IPOPT's optima, the undamped SQP converges in 2 and the damped end point
/// polishes in 40 iterations): where no solve on the fine mesh is usable after the
/// fallbacks before it, the best start's own guess on the fine mesh is solved with the
/// rates damped by this value (a proximal term on the steps, which moves the SQP's
/// path but not the NLP's optima), and then undamped from that end point; the best of
/// all the solves is the result. Adopted if (a) every case whose default solve is
/// usable today is unchanged bit for bit (by construction: the fallback runs only where
/// none is; checked on the paper set's five cases by their objectives and iteration
/// counts), (b) the validated set's flaps+slats fastest and flat outbounds at 80 nodes
/// end usable (`optimal` or `acceptable`) with objectives within 5 % of IPOPT's best
/// from the five starts (2.48650 and 0.30382), (c) the workspace's tests pass.
///
/// Measured (session 23; the rule was committed while the first judging run, started
/// after it was written, was under way): **adopted**. (a) the paper set's five cases at
/// 80 nodes end as before (177, 312, 425, 509, 626 iterations; 1.39360, 2.43516,
/// 45.06207, 30.40531, 10.64991). (b) The fastest outbound: every solve before the
/// fallback fails as before, the damped solve ends `acceptable` at J 2.55013 and the
/// undamped one from it `acceptable` at 2.52480 (violation 3.9e-7, KKT 1.4e-5; IPOPT's
/// best 2.48650: +1.5 %); the flat outbound: the damped solve stops at a line-search
/// failure (J 0.71836), the undamped one from it ends `optimal` at 0.30382, IPOPT's
/// best (124 iterations). The fallback costs its two solves' time only where nothing
/// else is usable (the fastest outbound 387 s of wall in all, the flat 160 s, with the
/// fresh-clone CI running beside them). (c) `scripts/test-all.sh` passed.
pub const RATE_DAMPING: f64 = 0.01;

/// Solves a transition, calling `observe` after every SQP iteration.
///
/// The transition NLPs have many local optima, so the reported optimum is the best
/// of a fixed set of starts, the same for every case: the trim-family guess at the
/// final times of [`START_FACTORS`] (5, 2.5, 3.5, 7 and 10 s by default), each also
/// with the QPs on predicted active sets ([`COARSE_ACTIVE_SET_TRIES`], since session
/// 31), solved in parallel on [`COARSE_NODES`] intervals (the first observed, on this
/// thread); on a
/// finer solve the coarse best is resampled onto the solve's mesh and solved there
/// beside the 5 s start, and the better of the two is the result. Every solve's
/// outcome is in [`TransitionResult::starts`] (the coarse starts, then the two fine
/// solves), and the reported iterations and times are the sums over all of them (CPU
/// time, not wall time). Measured on the paper's cases at 80 nodes (2026-12-21): the
/// fastest outbound 1.393603 (1.462585 from each coarse start, the refinement and the
/// 5 s start alike); the fastest inbound 2.435160 (both fine solves); flat inbound
/// clean 45.06207 (the 5 s start; the refinement of the coarse best, 44.212 from 10 s,
/// ends at 59.438); slats 30.40531; flaps and slats 10.64991 (the refinement). With
/// three starts on the solve's own mesh (the set before): 1.393603, 2.435160,
/// 45.06207, 30.40531 and 11.23236 at 1.35 x the wall time (rules and figures at
/// [`START_FACTORS`]). A start from the fastest transition's solution (a homotopy in
/// the weights) was tried for the flat weights on an earlier build and never won.
/// With one start ([`solve_transition_from`] with one factor) only the guess is
/// solved.
pub fn solve_transition<M: Dynamics + Clone + 'static>(
    vehicle: &M,
    settings: TransitionSettings,
    sqp: SqpSettings,
    observe: &mut dyn FnMut(&IterationInfo),
) -> Result<TransitionResult, TransitionError> {
    solve_transition_with_cancel(vehicle, settings, sqp, observe, None)
}

/// [`solve_transition`] that stops with [`SqpStatus::Interrupted`] at the next SQP
/// iteration once `cancel` is set (e.g. by a Ctrl-C handler).
pub fn solve_transition_with_cancel<M: Dynamics + Clone + 'static>(
    vehicle: &M,
    settings: TransitionSettings,
    sqp: SqpSettings,
    observe: &mut dyn FnMut(&IterationInfo),
    cancel: Option<&AtomicBool>,
) -> Result<TransitionResult, TransitionError> {
    solve_transition_from(vehicle, settings, sqp, &START_FACTORS, observe, cancel)
}

/// [`solve_transition_with_cancel`] over the given start factors (final-time guesses
/// `t_f_guess_s` times each, solved with `sqp`'s convexification): with more than one,
/// [`solve_transition_coarse_to_fine`] on [`COARSE_NODES`] intervals with the first
/// factor's start also on the solve's mesh (at or below that mesh, the plain best of
/// the starts). One factor gives a single solve with no start outcomes; an empty list,
/// or a factor that is not a positive number, is a [`TransitionError::Settings`].
pub fn solve_transition_from<M: Dynamics + Clone + 'static>(
    vehicle: &M,
    settings: TransitionSettings,
    sqp: SqpSettings,
    factors: &[f64],
    observe: &mut dyn FnMut(&IterationInfo),
    cancel: Option<&AtomicBool>,
) -> Result<TransitionResult, TransitionError> {
    let all = default_starts(factors, &sqp);
    let starts = &all[..factors.len()];
    if starts.len() <= 1 {
        return solve_transition_starts(vehicle, settings, sqp, starts, observe, cancel);
    }
    let fine_hessian = if sqp.hessian == HessianKind::ExactElements {
        FINE_HESSIAN
    } else {
        sqp.hessian
    };
    solve_transition_coarse_to_fine(
        vehicle,
        settings,
        sqp,
        &all,
        COARSE_NODES,
        &starts[..1],
        fine_hessian,
        observe,
        cancel,
    )
}

/// The starts of [`solve_transition_from`] at `factors`: one per factor with `sqp`'s
/// convexification and active-set tries, and, with more than one factor and no
/// active-set tries of the caller's, a second copy of each with
/// [`COARSE_ACTIVE_SET_TRIES`] (none while it is 0).
pub fn default_starts(factors: &[f64], sqp: &SqpSettings) -> Vec<Start> {
    let starts = factors.iter().map(|&t_f_factor| Start {
        t_f_factor,
        convexify: sqp.convexify,
        active_set_tries: sqp.active_set_tries,
    });
    let copy = factors.len() > 1 && COARSE_ACTIVE_SET_TRIES != 0 && sqp.active_set_tries == 0;
    let copies = starts.clone().filter(|_| copy).map(|s| Start {
        active_set_tries: COARSE_ACTIVE_SET_TRIES,
        ..s
    });
    starts.chain(copies).collect()
}

/// One start of a solve: the trim-family guess at `t_f_guess_s` times `t_f_factor`,
/// solved with the element Hessians convexified by `convexify`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Start {
    /// Factor on the final-time guess.
    pub t_f_factor: f64,
    /// How the SQP makes the element Hessians positive definite.
    pub convexify: Convexify,
    /// The SQP's QPs on predicted active sets ([`SqpSettings::active_set_tries`]; 0: none).
    pub active_set_tries: usize,
}

/// [`solve_transition_with_cancel`] over the given starts (the first is the observed
/// one, each other runs on a thread of its own). One start gives a single solve with no
/// start outcomes; an empty list, or a factor that is not a positive number, is a
/// [`TransitionError::Settings`].
pub fn solve_transition_starts<M: Dynamics + Clone + 'static>(
    vehicle: &M,
    settings: TransitionSettings,
    sqp: SqpSettings,
    starts: &[Start],
    observe: &mut dyn FnMut(&IterationInfo),
    cancel: Option<&AtomicBool>,
) -> Result<TransitionResult, TransitionError> {
    solve_transition_coarse_to_fine(
        vehicle,
        settings,
        sqp,
        starts,
        settings.nodes,
        &[],
        sqp.hessian,
        observe,
        cancel,
    )
}

/// [`solve_transition_starts`] with the starts solved on a mesh of
/// `min(coarse_nodes, settings.nodes)` intervals; when that is coarser than the
/// solve's, the best of them (a usable status first, then the lowest objective) is
/// carried onto the solve's mesh ([`TransitionNlp::resampled_guess`]) and solved there
/// beside each of `fine_starts` (in parallel), and the best of these is the result
/// (should none be usable, each of `fine_starts` is solved again with the starts' own
/// Hessian when `fine_hessian` differs from it ([`FINE_START_FIRST_FALLBACK`]), then,
/// if still none is, the refinement is solved again with it, and then, if still none
/// is, the best start's
/// own guess on the solve's mesh, and if still none is, that guess with the control
/// rates damped by [`RATE_DAMPING`] and then undamped from its end point, and if still
/// none is, the refinement from each other usable coarse optimum in turn, in the order
/// of their objectives, until one is usable). When the
/// solve's mesh is no finer than
/// `coarse_nodes`, only `starts` are solved, on it. Settings that
/// [`SqpSettings::validate`] refuses are a [`TransitionError::Settings`]. Every solve on the solve's mesh
/// takes the Hessian `fine_hessian` (the default solve: [`FINE_HESSIAN`]) but those
/// fallbacks. `fine_starts` are validated like `starts`. The outcomes are named with
/// their mesh, the refinement's `refined at N nodes from ...`. The default solve
/// is this one with [`START_FACTORS`], [`COARSE_NODES`] and the first start as the
/// fine start and [`FINE_HESSIAN`] on the fine mesh ([`solve_transition_from`]);
/// without a fine start, measured, it is not (the rules at [`START_FACTORS`]).
///
/// With [`SqpSettings::retime_rounds`] (the default [`RETIME_ROUNDS`]) the starts are
/// followed by the re-timed local search from their best (its solves named after the
/// solve they came from, `..., re-timed: <move>`); on or below the coarse mesh the
/// result is the best of the starts and the re-timed solves; on a finer one the chain
/// above runs from the best of the starts alone, as without the search, and where the
/// search found a lower coarse optimum its refinement is one more fine solve, so the
/// result is never higher than without it; then the best solve on the solve's mesh is
/// re-timed there by [`FINE_RETIME_MOVES`] for at most [`FINE_RETIME_ROUNDS`] rounds
/// (named `..., re-timed at N nodes: <move>`, the last outcomes; a chain of moves on one
/// mesh is one list, `..., re-timed: <move>; <move>`), and the result is the
/// best of all.
pub fn solve_transition_coarse_to_fine<M: Dynamics + Clone + 'static>(
    vehicle: &M,
    settings: TransitionSettings,
    sqp: SqpSettings,
    starts: &[Start],
    coarse_nodes: usize,
    fine_starts: &[Start],
    fine_hessian: HessianKind,
    observe: &mut dyn FnMut(&IterationInfo),
    cancel: Option<&AtomicBool>,
) -> Result<TransitionResult, TransitionError> {
    sqp.validate().map_err(TransitionError::Settings)?;
    if starts.is_empty()
        || starts
            .iter()
            .chain(fine_starts)
            .any(|s| !(s.t_f_factor.is_finite() && s.t_f_factor > 0.0))
    {
        let factors: Vec<f64> = starts
            .iter()
            .chain(fine_starts)
            .map(|s| s.t_f_factor)
            .collect();
        return Err(TransitionError::Settings(format!(
            "start factors: one or more positive numbers, got {factors:?}"
        )));
    }
    let at = |s: &Start| {
        (
            TransitionSettings {
                t_f_guess_s: settings.t_f_guess_s * s.t_f_factor,
                ..settings
            },
            SqpSettings {
                convexify: s.convexify,
                active_set_tries: s.active_set_tries,
                ..sqp
            },
        )
    };
    let (first_settings, first_sqp) = at(&starts[0]);
    if starts.len() <= 1 {
        // a single solve: on the solve's mesh, refined only near the solution
        // (`FINE_QP_REFINEMENT_BELOW_KKT`'s second rule) unless the caller says otherwise
        // and on predicted active sets near it (`SINGLE_QP_ACTIVE_SET_BELOW_KKT`)
        let first_sqp = single_solve_active_sets(on_solve_mesh_refinement(first_sqp));
        let nlp = TransitionNlp::new(vehicle, first_settings)?;
        let direct = Sqp::new(&nlp, first_sqp).with_cancel(cancel).solve(observe);
        return Ok(finish(&nlp, vehicle, direct, Vec::new(), None));
    }
    // the starts, on the coarse mesh when the solve's is finer
    let coarse_nodes = settings.nodes.min(coarse_nodes.max(1));
    let refine = settings.nodes > coarse_nodes;
    let problems: Vec<(TransitionSettings, SqpSettings, TransitionNlp)> = starts
        .iter()
        .map(|s| {
            let (st, sq) = at(s);
            let st = TransitionSettings {
                nodes: coarse_nodes,
                ..st
            };
            TransitionNlp::new(vehicle, st).map(|p| (st, sq, p))
        })
        .collect::<Result<_, _>>()?;
    let mut problems = problems;
    // the starts' own solves come first; the re-timed ones follow them
    let n_starts = problems.len();
    let mut results = solve_each(&problems, observe, cancel);
    // the re-timed local search from the coarse best (`RETIME_ROUNDS`)
    let retimed = retime_search(
        &mut problems,
        &mut results,
        &RETIME_MOVES,
        sqp.retime_rounds,
        cancel,
    );
    // a start's name, with its mesh when the solve has two
    let start_name = |guess_s: f64, sq: &SqpSettings, nodes: usize| {
        let mesh = if refine {
            format!(", {nodes} nodes")
        } else {
            String::new()
        };
        let mesh = if sq.active_set_tries > 0 {
            format!("{mesh}, active-set QPs")
        } else {
            mesh
        };
        match sq.convexify {
            Convexify::Mirror => format!("trim family, t_f {guess_s} s{mesh}"),
            Convexify::Clip => format!("trim family, t_f {guess_s} s{mesh}, clipped Hessian"),
            Convexify::Shared => {
                format!("trim family, t_f {guess_s} s{mesh}, shared t_f curvature")
            }
            Convexify::Adaptive => {
                format!("trim family, t_f {guess_s} s{mesh}, adaptive mirror")
            }
        }
    };
    let outcome = |name: String, r: &crate::sqp::SqpResult, p: &TransitionNlp| StartOutcome {
        name,
        status: r.status.clone(),
        objective: r.objective,
        t_f_s: p.t_f(&r.x),
        iterations: r.iterations,
    };
    let mut outcomes: Vec<StartOutcome> = Vec::with_capacity(problems.len());
    for (k, ((st, sq, p), r)) in problems.iter().zip(&results).enumerate() {
        let name = match retimed.iter().find(|(i, _, _)| *i == k) {
            // a re-timed solve follows the solve it came from
            Some((_, from, label)) => retimed_name(&outcomes[*from].name, ", re-timed: ", label),
            None => start_name(st.t_f_guess_s, sq, coarse_nodes),
        };
        outcomes.push(outcome(name, r, p));
    }
    let interrupted = results.iter().any(|r| r.status == SqpStatus::Interrupted);
    // the starts' best and the best of all (the re-timed solves too)
    let k_best = best_index(&results[..n_starts]);
    let k_search = best_index(&results);
    let sum = |rs: &mut dyn Iterator<Item = &crate::sqp::SqpResult>| {
        rs.fold(Totals::default(), |t, o| Totals {
            iterations: t.iterations + o.iterations,
            time_s: t.time_s + o.time_s,
            qp_time_s: t.qp_time_s + o.qp_time_s,
            eval_time_s: t.eval_time_s + o.eval_time_s,
            hessian_time_s: t.hessian_time_s + o.hessian_time_s,
            qp_solves: t.qp_solves + o.qp_solves,
            qp_active_set_solves: t.qp_active_set_solves + o.qp_active_set_solves,
        })
    };
    if !refine || interrupted {
        let totals = sum(&mut results
            .iter()
            .enumerate()
            .filter(|(k, _)| *k != k_search)
            .map(|(_, r)| r));
        let mut results = results;
        let mut best = results.swap_remove(k_search);
        if interrupted {
            best.status = SqpStatus::Interrupted;
        }
        return Ok(finish(
            &problems[k_search].2,
            vehicle,
            best,
            outcomes,
            Some(totals),
        ));
    }
    // coarse start `k` carried onto the solve's mesh: its settings there, the fine NLP
    // and the warm start along its optimum's trajectory
    let carried = |k: usize| -> Result<_, TransitionError> {
        let (st, _, coarse) = &problems[k];
        let fs = TransitionSettings {
            nodes: settings.nodes,
            ..*st
        };
        let f = TransitionNlp::new(vehicle, fs)?;
        let warm = f.resampled_guess(coarse, &results[k].x)?;
        Ok((fs, f, warm))
    };
    let on_fine_mesh = |sq: SqpSettings| SqpSettings {
        hessian: fine_hessian,
        ..on_solve_mesh_refinement(sq)
    };
    // coarse solve `k`'s refinement on the solve's mesh: the problem (warm-started, with
    // the fine mesh's Hessian and the caller's active-set tries) and its name
    let refinement = |k: usize| -> Result<_, TransitionError> {
        let (fs, f, warm) = carried(k)?;
        let sq = on_fine_mesh(SqpSettings {
            active_set_tries: sqp.active_set_tries,
            ..problems[k].1
        });
        let name = format!(
            "refined at {} nodes from {}",
            settings.nodes, outcomes[k].name
        );
        Ok(((fs, sq, f.with_initial_guess(warm)?), name))
    };
    // the best start carried onto the solve's mesh and solved there, beside the fine starts
    let best_sqp = &problems[k_best].1;
    let (fine_settings, fine, warm) = carried(k_best)?;
    // the refinement and the fallbacks with the caller's active-set tries, whichever
    // copy of the starts is the best (`COARSE_ACTIVE_SET_TRIES`)
    let coarse_sqp = SqpSettings {
        active_set_tries: sqp.active_set_tries,
        ..*best_sqp
    };
    let best_sqp = &on_fine_mesh(coarse_sqp);
    let mut fine_problems = vec![(
        fine_settings,
        *best_sqp,
        fine.clone().with_initial_guess(warm.clone())?,
    )];
    let mut names = vec![format!(
        "refined at {} nodes from {}",
        settings.nodes, outcomes[k_best].name
    )];
    let on_fine =
        |st: &TransitionSettings, sq: &SqpSettings| start_name(st.t_f_guess_s, sq, settings.nodes);
    for s in fine_starts {
        let (st, sq) = at(s);
        let sq = on_fine_mesh(sq);
        names.push(on_fine(&st, &sq));
        fine_problems.push((st, sq, TransitionNlp::new(vehicle, st)?));
    }
    // the re-timed coarse best's refinement, beside the chain's solves (the second rule
    // at `RETIME_ROUNDS`): solved with them, but kept apart until the chain's fallbacks,
    // decided on its own solves alone, are done
    let extra_name = if k_search != k_best {
        let (p, name) = refinement(k_search)?;
        fine_problems.push(p);
        Some(name)
    } else {
        None
    };
    let mut fine_results = solve_each(&fine_problems, observe, cancel);
    let extra_solved = extra_name.and_then(|name| {
        let p = fine_problems.pop()?;
        let r = fine_results.pop()?;
        Some((p, r, name))
    });
    let stopped =
        |rs: &[crate::sqp::SqpResult]| rs.iter().any(|r| r.status == SqpStatus::Interrupted);
    let none_usable =
        |rs: &[crate::sqp::SqpResult]| !stopped(rs) && !rs.iter().any(|r| r.status.success());
    if FINE_START_FIRST_FALLBACK && none_usable(&fine_results) && fine_hessian != sqp.hessian {
        // none usable with the fine mesh's Hessian: first the fine starts with the coarse
        // solves' (`FINE_START_FIRST_FALLBACK`)
        for s in fine_starts {
            let (st, sq) = at(s);
            let p = TransitionNlp::new(vehicle, st)?;
            let r = Sqp::new(&p, sq).with_cancel(cancel).solve(observe);
            names.push(format!(
                "{}, {} Hessian",
                on_fine(&st, &sq),
                sq.hessian.name()
            ));
            fine_problems.push((st, sq, p));
            fine_results.push(r);
        }
    }
    if none_usable(&fine_results) && fine_hessian != coarse_sqp.hessian {
        // none usable with the fine mesh's Hessian: the refinement again with the coarse
        // solves' (the objective's Hessians drop the constraints' curvature, which a
        // nearly linear objective needs: measured, the flaps and slats fastest outbound
        // ended all three of its fine solves at the iteration limit with them)
        let p = fine.clone().with_initial_guess(warm)?;
        let r = Sqp::new(&p, coarse_sqp).with_cancel(cancel).solve(observe);
        names.push(format!(
            "refined at {} nodes from {}, {} Hessian",
            settings.nodes,
            outcomes[k_best].name,
            coarse_sqp.hessian.name()
        ));
        fine_problems.push((fine_settings, coarse_sqp, p));
        fine_results.push(r);
    }
    if none_usable(&fine_results) {
        // none usable: the best start's own guess on the solve's mesh
        let p = TransitionNlp::new(vehicle, fine_settings)?;
        let r = Sqp::new(&p, coarse_sqp).with_cancel(cancel).solve(observe);
        names.push(on_fine(&fine_settings, &coarse_sqp));
        fine_problems.push((fine_settings, coarse_sqp, p));
        fine_results.push(r);
    }
    if none_usable(&fine_results) {
        // still none usable: that guess with the control rates damped (`RATE_DAMPING`,
        // and its rule), then undamped from the damped solve's end point
        let damped = SqpSettings {
            damping: RATE_DAMPING,
            ..coarse_sqp
        };
        let p = TransitionNlp::new(vehicle, fine_settings)?;
        let r = Sqp::new(&p, damped).with_cancel(cancel).solve(observe);
        let polish = (r.status != SqpStatus::Interrupted)
            .then(|| p.clone().with_initial_guess(r.x.clone()).ok())
            .flatten();
        let name = on_fine(&fine_settings, &coarse_sqp);
        names.push(format!("{name}, damped rates"));
        fine_problems.push((fine_settings, damped, p));
        fine_results.push(r);
        if let Some(p) = polish {
            let r = Sqp::new(&p, coarse_sqp).with_cancel(cancel).solve(observe);
            names.push(format!("{name}, from the damped solve"));
            fine_problems.push((fine_settings, coarse_sqp, p));
            fine_results.push(r);
        }
    }
    // Rule for a further fallback (issue 15, session 28), written before it was run.
    // Seen before: with the propeller network of the eighth metamodel rule
    // (`tests/metamodel_operating_points.rs`), the validated set's flaps+slats flat
    // inbound at 80 nodes ends unusable from every solve above (line_search_failure,
    // violation 0.98; the refinement from the 3.5 s coarse optimum, J 2.89672, fails
    // after 34 iterations), while with `--t-f-guess 8` it is optimal (J 1.89295), from
    // the refinement of a coarse optimum of the same objective reached from another
    // start. The change: where still none is usable, the refinement (as the first, with
    // the fine mesh's Hessian) from each other usable coarse optimum in turn, in the
    // order of their objectives, until one is usable. It runs only where no other solve
    // is usable, so every case that ends usable today is unchanged bit for bit. Adopted
    // if (a) the validated flaps+slats flat inbound ends usable; (b) the five paper
    // cases of both model sets give the same outcomes and optima as without it; (c) the
    // tests pass. If (a) fails it is not adopted and the failure is reported.
    // Measured (session 28): (a) the validated flaps+slats flat inbound ends optimal,
    // J 1.91489 at t_f 12.64 s (climb 0.87 m), from the 5 s coarse optimum's refinement
    // (51 iterations; 38.8 s wall for the whole solve, two cores); (b) holds by
    // construction (the other nine cases end usable before it: `tailsit reproduce
    // --compare-models validated` gives them as before it); (c) the tests pass, with
    // `where_every_fallback_fails_the_next_coarse_optimum_is_refined` in
    // `tests/coarse_to_fine.rs`. **Adopted.**
    if none_usable(&fine_results) {
        let mut others: Vec<usize> = (0..n_starts)
            .filter(|&k| k != k_best && results[k].status.success())
            .collect();
        others.sort_by(|&a, &b| results[a].objective.total_cmp(&results[b].objective));
        for k in others {
            if !none_usable(&fine_results) {
                break;
            }
            let ((fs, sq, p), name) = refinement(k)?;
            let r = Sqp::new(&p, sq).with_cancel(cancel).solve(observe);
            names.push(name);
            fine_problems.push((fs, sq, p));
            fine_results.push(r);
        }
    }
    if let Some((p, r, name)) = extra_solved {
        fine_problems.push(p);
        fine_results.push(r);
        names.push(name);
    }
    // the re-timed local search on the solve's mesh, from the best fine solve
    // (`FINE_RETIME_ROUNDS`), named with their mesh (a coarse re-timed solve's
    // refinement is `refined at N nodes from ..., re-timed: <move>`)
    let rounds = sqp.retime_rounds.min(FINE_RETIME_ROUNDS);
    let moves = &FINE_RETIME_MOVES;
    let found = retime_search(&mut fine_problems, &mut fine_results, moves, rounds, cancel);
    for (_, from, label) in found {
        let tag = format!(", re-timed at {} nodes: ", settings.nodes);
        names.push(retimed_name(&names[from], &tag, &label));
    }
    for ((_, _, p), (r, name)) in fine_problems.iter().zip(fine_results.iter().zip(names)) {
        outcomes.push(outcome(name, r, p));
    }
    let k_fine = best_index(&fine_results);
    let totals = sum(&mut results.iter().chain(
        fine_results
            .iter()
            .enumerate()
            .filter(|(k, _)| *k != k_fine)
            .map(|(_, r)| r),
    ));
    let interrupted = stopped(&fine_results);
    let mut best = fine_results.swap_remove(k_fine);
    if interrupted {
        best.status = SqpStatus::Interrupted;
    }
    Ok(finish(
        &fine_problems[k_fine].2,
        vehicle,
        best,
        outcomes,
        Some(totals),
    ))
}

/// Whether solve `a` is better than `b`: a usable status before an unusable one; of two
/// usable ones the lower objective; of two unusable ones the lower constraint violation,
/// then the lower objective (a failed solve's lower objective is often bought by
/// violating the constraints: measured, the validated set's flaps and slats flat
/// outbound reported J 0.32406 at violation 3.2e-3 beside J 0.36743 at 1.3e-7).
fn better(a: &crate::sqp::SqpResult, b: &crate::sqp::SqpResult) -> bool {
    match (a.status.success(), b.status.success()) {
        (true, false) => true,
        (false, true) => false,
        (true, true) => a.objective < b.objective,
        (false, false) => {
            a.violation < b.violation || (a.violation == b.violation && a.objective < b.objective)
        }
    }
}

/// The re-timed local search ([`RETIME_ROUNDS`]) from the best of `results` (solved from
/// `problems`, on one mesh): each round re-times the best by each of `moves`
/// and solves them all (in parallel, like the solve they came from), appending them to
/// `problems` and `results`, while the best lowers by more than 1e-6 relative, at most
/// `rounds` rounds, none once a solve is interrupted. Returns each re-timed solve's
/// index, the index of the solve it came from and its move's name.
fn retime_search(
    problems: &mut Vec<(TransitionSettings, SqpSettings, TransitionNlp)>,
    results: &mut Vec<crate::sqp::SqpResult>,
    moves: &[(RetimeMove, usize)],
    rounds: usize,
    cancel: Option<&AtomicBool>,
) -> Vec<(usize, usize, String)> {
    let mut retimed = Vec::new();
    for _ in 0..rounds {
        if results.iter().any(|r| r.status == SqpStatus::Interrupted) {
            break;
        }
        let kb = best_index(results);
        if !results[kb].status.success() {
            break;
        }
        let (st, sq, p) = &problems[kb];
        let (moved, labels): (Vec<_>, Vec<_>) = moves
            .iter()
            .filter_map(|&(m, k)| {
                let g = m.guess(p, &results[kb].x, k)?;
                let q = p.clone().with_initial_guess(g).ok()?;
                let unit = if k == 1 { "interval" } else { "intervals" };
                Some(((*st, *sq, q), format!("{} ({k} {unit})", m.name())))
            })
            .unzip();
        if moved.is_empty() {
            break;
        }
        let rs = solve_each(&moved, &mut |_| {}, cancel);
        let before = results[kb].objective;
        for ((q, r), label) in moved.into_iter().zip(rs).zip(labels) {
            retimed.push((problems.len(), kb, label));
            problems.push(q);
            results.push(r);
        }
        let kn = best_index(results);
        if !(results[kn].status.success() && results[kn].objective < before * (1.0 - 1e-6)) {
            break;
        }
    }
    retimed
}

/// The name of a solve re-timed by move `label` from the solve named `from`: `from`, `tag`
/// and the move, or where `from` was re-timed on the same mesh already, `from`, `; ` and
/// the move (a chain of moves in one list: `..., re-timed: a; b`).
fn retimed_name(from: &str, tag: &str, label: &str) -> String {
    if from.contains(tag) {
        format!("{from}; {label}")
    } else {
        format!("{from}{tag}{label}")
    }
}

/// The first of the best of `rs` (a usable status first, then the lowest objective; of
/// unusable ones the least violated: [`better`]).
fn best_index(rs: &[crate::sqp::SqpResult]) -> usize {
    (1..rs.len()).fold(0, |kb, k| if better(&rs[k], &rs[kb]) { k } else { kb })
}

/// Solves every problem from its own initial guess, the first on this thread (observed),
/// each other on a thread of its own; the results in the problems' order.
fn solve_each(
    problems: &[(TransitionSettings, SqpSettings, TransitionNlp)],
    observe: &mut dyn FnMut(&IterationInfo),
    cancel: Option<&AtomicBool>,
) -> Vec<crate::sqp::SqpResult> {
    let (first, rest) = problems.split_first().expect("at least one start");
    std::thread::scope(|sc| {
        let handles: Vec<_> = rest
            .iter()
            .map(|(_, sq, p)| {
                let sq = *sq;
                sc.spawn(move || Sqp::new(p, sq).with_cancel(cancel).solve(&mut |_| {}))
            })
            .collect();
        let direct = Sqp::new(&first.2, first.1)
            .with_cancel(cancel)
            .solve(observe);
        std::iter::once(direct)
            .chain(
                handles
                    .into_iter()
                    .map(|h| h.join().expect("a start's solve panicked")),
            )
            .collect()
    })
}

/// The other solves' iterations, times and QP counts, summed.
#[derive(Debug, Clone, Copy, Default)]
struct Totals {
    iterations: usize,
    time_s: f64,
    qp_time_s: f64,
    eval_time_s: f64,
    hessian_time_s: f64,
    qp_solves: usize,
    qp_active_set_solves: usize,
}

/// The result of the chosen solve, with the starts' outcomes and the other solves'
/// iterations and times added.
fn finish(
    nlp: &TransitionNlp,
    vehicle: &dyn Dynamics,
    best: crate::sqp::SqpResult,
    starts: Vec<StartOutcome>,
    others: Option<Totals>,
) -> TransitionResult {
    let o = others.unwrap_or_default();
    let mut r = result_from(
        nlp,
        vehicle,
        &best.x,
        best.status,
        best.iterations + o.iterations,
        best.objective,
        best.violation,
        best.kkt,
        best.time_s + o.time_s,
        best.qp_time_s + o.qp_time_s,
        best.eval_time_s + o.eval_time_s,
    );
    r.hessian_time_s = best.hessian_time_s + o.hessian_time_s;
    r.qp_solves = best.qp_solves + o.qp_solves;
    r.qp_active_set_solves = best.qp_active_set_solves + o.qp_active_set_solves;
    r.starts = starts;
    r
}

/// Builds the result from a solution vector.
#[allow(clippy::too_many_arguments)]
pub fn result_from(
    nlp: &TransitionNlp,
    vehicle: &dyn Dynamics,
    z: &[f64],
    status: SqpStatus,
    iterations: usize,
    objective: f64,
    violation: f64,
    kkt: f64,
    time_s: f64,
    qp_time_s: f64,
    eval_time_s: f64,
) -> TransitionResult {
    let n = nlp.settings.nodes;
    let tf = nlp.t_f(z);
    let nodes = (0..=n)
        .map(|k| {
            let y = nlp.node(z, k);
            let state = State::new(y[0], y[1], y[2], y[3], y[4], y[5], y[6]);
            let control = Control::new(y[7], y[8]);
            Node {
                time_s: tf * k as f64 / n as f64,
                state,
                control,
                rates: if k < n { nlp.rates(z, k) } else { [0.0; 2] },
                diag: vehicle.derivative(&state, &control).1,
            }
        })
        .collect();
    TransitionResult {
        status,
        iterations,
        t_f_s: tf,
        objective,
        violation,
        kkt,
        nodes,
        time_s,
        qp_time_s,
        eval_time_s,
        hessian_time_s: 0.0,
        qp_solves: 0,
        qp_active_set_solves: 0,
        settings: nlp.settings,
        x: z.to_vec(),
        starts: Vec::new(),
    }
}

/// Replays the optimal controls open-loop through the RK4 simulator with `refine`
/// steps per shooting sub-step; returns the largest difference of the end state
/// (U, W m/s; theta deg; X, H m) from the optimised one.
pub fn replay_end_difference(
    vehicle: &dyn Dynamics,
    r: &TransitionResult,
    refine: usize,
) -> Result<f64, tailsit_dynamics::DynamicsError> {
    let n = r.settings.nodes;
    let h = r.t_f_s / (n * r.settings.substeps * refine.max(1)) as f64;
    let mut last = r.nodes[0].state;
    simulate(
        vehicle,
        &r.nodes[0].state,
        &r.schedule(),
        &SimSettings {
            duration_s: r.t_f_s,
            step_s: h,
            log_every: usize::MAX,
            method: Method::Rk4,
        },
        &mut |s| last = s.state,
    )?;
    let e = &r.nodes[n].state;
    let d = [
        (last.u_m_s() - e.u_m_s()).abs(),
        (last.w_m_s() - e.w_m_s()).abs(),
        (last.theta_rad() - e.theta_rad()).abs().to_degrees(),
        (last.x_m() - e.x_m()).abs(),
        (last.h_m() - e.h_m()).abs(),
    ];
    Ok(d.iter().fold(0.0f64, |m, v| m.max(*v)))
}

#[cfg(test)]
mod selection_tests {
    use super::better;
    use crate::sqp::{SqpResult, SqpStatus};

    fn result(status: SqpStatus, objective: f64, violation: f64) -> SqpResult {
        SqpResult {
            status,
            x: vec![],
            objective,
            violation,
            kkt: 0.0,
            lambda: vec![],
            mu: vec![],
            iterations: 1,
            time_s: 0.0,
            qp_time_s: 0.0,
            eval_time_s: 0.0,
            hessian_time_s: 0.0,
            qp_solves: 1,
            qp_active_set_solves: 0,
        }
    }

    #[test]
    fn usable_first_then_the_objective_and_of_failures_the_least_violated() {
        let ok = |j| result(SqpStatus::Optimal, j, 1e-9);
        let failed = |j, v| result(SqpStatus::IterationLimit, j, v);
        assert!(better(&ok(5.0), &failed(1.0, 0.0)));
        assert!(!better(&failed(1.0, 0.0), &ok(5.0)));
        assert!(better(&ok(1.0), &ok(2.0)) && !better(&ok(2.0), &ok(1.0)));
        // two failures: the feasible one, even at a higher objective
        assert!(better(&failed(0.36743, 1.3e-7), &failed(0.32406, 3.2e-3)));
        assert!(!better(&failed(0.32406, 3.2e-3), &failed(0.36743, 1.3e-7)));
        assert!(better(&failed(1.0, 1e-3), &failed(2.0, 1e-3)));
        let acceptable = result(SqpStatus::Acceptable, 3.0, 1e-7);
        assert!(better(&acceptable, &failed(0.1, 0.0)));
    }
}
