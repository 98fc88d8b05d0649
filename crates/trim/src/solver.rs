//! Trim at one airspeed and flight-path angle.
//!
//! With `V` and `gamma` given, the unknowns are the angle of attack `alpha`, the
//! shaft speed `omega`, the elevator `delta_e` and the throttle `delta_thr`
//! (`U = V cos alpha`, `W = V sin alpha`, `theta = gamma + alpha`, `Q = 0`), and the
//! equations are `U' = W' = Q' = omega' = 0`. In hover (`V = 0`) `alpha` and `gamma`
//! are meaningless and the pitch angle `theta` replaces `alpha` as the first
//! unknown; a hover trim is reported with `hover = true` and the `gamma` it was
//! asked for (every gamma of the `V = 0` row is the same hover).
//!
//! The residual is scaled to comparable units: `U'` and `W'` in m/s^2,
//! `Q' J_Y / (m c)` (m/s^2) and `omega' J_pm / 0.05 N m` (dimensionless torque
//! imbalance per 0.05 N m). Newton with the exact 4 x 4 Jacobian (the model in
//! four-direction dual numbers, [`Dynamics::derivative_dual4`]; each trial point
//! carries it, so an accepted full step costs one evaluation, except a last step from
//! a residual below [`LAST_STEP_RESIDUAL`], taken by values alone), a backtracking
//! (Armijo) line search on `|r|^2`, and a Levenberg-Marquardt step when the Jacobian
//! is singular (no Newton direction).
//! Converged means `max |r_i| <= tol` (default 1e-9).
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use tailsit_aero::real::gradient;
use tailsit_dynamics::{Control, Diagnostics, Dual4, Dynamics, ModelScalar, State};

/// Solver settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrimSettings {
    /// Convergence tolerance on the largest scaled residual (default 1e-9).
    pub tol: f64,
    /// Iteration limit (default 60).
    pub max_iter: usize,
    /// How the Newton iteration gets its Jacobian (default [`TrimJacobian::Exact`]).
    pub jacobian: TrimJacobian,
    /// Chord steps below this residual (max |r_i|; default 0: none): an uncapped Newton
    /// step from an iterate whose residual is at most this is evaluated by values
    /// alone and, when it contracts the residual by [`CHORD_CONTRACTION`], taken with
    /// the Jacobian kept (see the rule at [`LAST_STEP_RESIDUAL`]).
    pub chord_residual: f64,
    /// Whether a converged trim is polished by one more Newton step with the Jacobian at
    /// hand, from the tolerance to round-off (default true).
    pub polish: bool,
}

impl Default for TrimSettings {
    fn default() -> Self {
        TrimSettings {
            tol: 1e-9,
            max_iter: 60,
            jacobian: TrimJacobian::Exact,
            chord_residual: 0.0,
            polish: true,
        }
    }
}

/// The Jacobian of the Newton iteration.
///
/// A model evaluation with the four-direction duals of the exact Jacobian costs about
/// 2.6 times one of the values alone (3.1 against 1.2 us, criterion, this machine), and
/// a point of a grid's continuation starts next to a neighbour whose Jacobian is
/// known. `Broyden` starts from the exact Jacobian (or the neighbour's, when the grid
/// passes one), evaluates every trial point by values alone and updates the Jacobian by
/// Broyden's rank-one secant formula; the exact Jacobian is evaluated again wherever a
/// Broyden direction fails (no Newton direction, no descent within the line search, or
/// the stagnation test), so the verdict `singular` always rests on an exact Jacobian;
/// `out of range` (two iterates in a row outside the model's range) may follow Broyden
/// steps. From the default guess the two iterations take different paths: with the
/// polynomial-tailed metamodel, at 9 m/s and -20 deg clean, Newton converges in 10
/// iterations while Broyden's path leaves the metamodel's box (out of range at 132 rad/s
/// after 7 iterations).
///
/// Rule for the grid's default, written before the measurement: the four default
/// grids switch to `Broyden` if, against `Exact`, (a) no configuration loses more than
/// 0.1 % of its converged points and every point converged by both agrees within 1e-6
/// in each unknown (rad, rad/s / 1000, rad, V / 10), (b) the coverage test
/// (`crates/trim/tests/coverage.rs`) and the trim and findings tests pass unchanged, and
/// (c) the criterion median of `trim_grid_default_all_four` falls by at least 10 %,
/// the two builds alternated.
///
/// Measured (`cargo run --release -p tailsit-trim --example jacobian_rule`, with the
/// metamodel of session 15, before its polynomial tail): not
/// adopted, by (a). Broyden converges every point `Exact` converges and 64 more
/// (clean 10 796 / 10 796, flaps 10 918 / 10 926, slats 10 347 / 10 368, flaps and
/// slats 10 661 / 10 696), but 11 of the points converged by both end on another trim
/// branch (clean 0, flaps 2, slats 1, flaps and slats 8; largest difference 0.74 of a
/// scaled unknown), and the feasible points of flaps and slats fall from 7 431 to
/// 7 430. It takes 1.6 to 2.0 times the model evaluations (values instead of duals)
/// and one run of the four grids 0.79 s against 0.94 s (16 %, single runs, not the
/// criterion median of (c), which was not needed).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TrimJacobian {
    /// The exact Jacobian at every accepted iterate (the model in dual numbers).
    Exact,
    /// Broyden's updates between exact Jacobians (see the type's docs).
    Broyden,
}

/// Outcome of a trim solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TrimStatus {
    /// Converged to the tolerance, inside the model's range.
    Converged,
    /// The iteration limit was reached.
    IterationLimit,
    /// The Jacobian is singular: no descent step was found, or the residual stalled at a
    /// non-zero local minimum of |r|^2 (where J^T r = 0), i.e. no trim nearby.
    SingularJacobian,
    /// The iterate left the physical domain (non-positive shaft speed or throttle, NaN).
    Diverged,
    /// A propeller operating point of the (converged or final) iterate lies outside the
    /// metamodel's training box: no trim inside the model's range was found.
    OutOfRange,
    /// Not solved: a point of a grid row beyond the envelope that the march did not
    /// probe ([`crate::grid::GridSettings::probe_stride`]) and no fill pass reached;
    /// its values are the row's last trim's, its residual infinite.
    NotSearched,
}

impl TrimStatus {
    /// Name as written in files.
    pub fn name(self) -> &'static str {
        match self {
            TrimStatus::Converged => "converged",
            TrimStatus::IterationLimit => "iteration_limit",
            TrimStatus::SingularJacobian => "singular_jacobian",
            TrimStatus::Diverged => "diverged",
            TrimStatus::OutOfRange => "out_of_range",
            TrimStatus::NotSearched => "not_searched",
        }
    }
}

/// The trim unknowns: `(alpha or theta [rad], omega [rad/s], elevator [rad], throttle [V])`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrimGuess(pub [f64; 4]);

/// A solved (or failed) trim point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrimPoint {
    /// Airspeed, m/s.
    pub airspeed_m_s: f64,
    /// Flight-path angle asked for, rad.
    pub gamma_rad: f64,
    /// Whether this is the hover trim (V = 0).
    pub hover: bool,
    /// Status.
    pub status: TrimStatus,
    /// Newton iterations.
    pub iterations: usize,
    /// Model evaluations.
    pub evaluations: usize,
    /// Largest scaled residual at the end.
    pub residual: f64,
    /// The state (X = H = 0).
    pub state: State,
    /// The control.
    pub control: Control,
    /// Diagnostics at the final iterate.
    pub diag: Diagnostics,
}

impl TrimPoint {
    /// Whether the point is a valid trim.
    pub fn converged(&self) -> bool {
        self.status == TrimStatus::Converged
    }
    /// The unknowns, to warm-start a neighbour.
    pub fn guess(&self) -> TrimGuess {
        let first = if self.hover {
            self.state.theta_rad()
        } else {
            self.state.alpha_rad()
        };
        TrimGuess([
            first,
            self.state.omega_rad_s(),
            self.control.elevator_rad(),
            self.control.throttle_v(),
        ])
    }
}

struct Problem<'a> {
    v: &'a dyn Dynamics,
    airspeed: f64,
    gamma: f64,
    hover: bool,
    scale: [f64; 4],
}

impl Problem<'_> {
    /// States and controls of the unknowns `z` (see the module docs), in any scalar.
    fn state_control_generic<T: ModelScalar>(&self, z: &[T; 4]) -> ([T; 7], [T; 2]) {
        let zero = T::cst(0.0);
        let (theta, u, w) = if self.hover {
            (z[0], zero, zero)
        } else {
            (
                z[0] + self.gamma,
                z[0].cos() * self.airspeed,
                z[0].sin() * self.airspeed,
            )
        };
        ([u, w, theta, zero, zero, zero, z[1]], [z[2], z[3]])
    }

    fn state_control(&self, z: &[f64; 4]) -> (State, Control) {
        let (x, u) = self.state_control_generic(z);
        (State(x.into()), Control(u.into()))
    }

    /// The scaled residual `(U', W', Q', omega')` and the diagnostics, in any scalar.
    fn residual_generic<T: ModelScalar>(&self, z: &[T; 4]) -> ([T; 4], Diagnostics<T>) {
        let (x, u) = self.state_control_generic(z);
        let (xd, d) = T::evaluate(self.v, &x, &u);
        let e = [xd[0], xd[1], xd[3], xd[6]]; // U', W', Q', omega'
        (std::array::from_fn(|i| e[i] * self.scale[i]), d)
    }

    fn residual(&self, z: &[f64; 4]) -> ([f64; 4], Diagnostics) {
        self.residual_generic(z)
    }

    /// The scaled residual, its exact Jacobian with respect to the unknowns (the
    /// model in four-direction dual numbers; columns in the solver's scaled variables
    /// `z_k / xs_k`) and the diagnostics. The residual is bit for bit that of
    /// [`Problem::residual`].
    fn residual_jacobian(
        &self,
        z: &[f64; 4],
        xs: &[f64; 4],
    ) -> ([f64; 4], nalgebra::Matrix4<f64>, Diagnostics) {
        let zd: [Dual4; 4] = std::array::from_fn(|k| Dual4::from_re(z[k]).derivative(k));
        let (e, d) = self.residual_generic(&zd);
        let mut j = nalgebra::Matrix4::<f64>::zeros();
        for i in 0..4 {
            let g = gradient(&e[i]);
            for k in 0..4 {
                j[(i, k)] = g[k] * xs[k];
            }
        }
        (e.map(|v| v.re), j, d.map(|v| v.re))
    }
}

fn norm2(r: &[f64; 4]) -> f64 {
    r.iter().map(|v| v * v).sum()
}
fn norm_inf(r: &[f64; 4]) -> f64 {
    r.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// Scales of the four residual components (see the module docs).
fn residual_scale(vehicle: &dyn Dynamics) -> [f64; 4] {
    let s = vehicle.scales();
    [
        1.0,
        1.0,
        s.pitch_inertia_kg_m2 / (s.mass_kg * s.chord_m),
        s.rotor_inertia_kg_m2 / 0.05,
    ]
}

/// The scaled trim residual the solver drives to zero (`U'`, `W'`, `Q' J_Y/(m c)`,
/// `omega' J_pm/0.05 N m`), at unknowns `z` = (alpha, or theta in hover, rad; omega rad/s;
/// elevator rad; throttle V). For other solvers (the benchmark against scipy).
pub fn trim_residual(
    vehicle: &dyn Dynamics,
    airspeed_m_s: f64,
    gamma_rad: f64,
    z: &[f64; 4],
) -> [f64; 4] {
    let p = Problem {
        v: vehicle,
        airspeed: airspeed_m_s,
        gamma: gamma_rad,
        hover: airspeed_m_s == 0.0,
        scale: residual_scale(vehicle),
    };
    p.residual(z).0
}

/// A default first guess for a trim at airspeed `v` (used by the grid's first point).
pub fn default_guess(vehicle: &dyn Dynamics, airspeed_m_s: f64) -> TrimGuess {
    let lim = vehicle.limits().throttle_v;
    let thr = 0.5 * (lim[0] + lim[1]) + 0.5;
    let om = 0.75 * vehicle.no_load_speed_rad_s(thr);
    if airspeed_m_s == 0.0 {
        TrimGuess([80f64.to_radians(), om, 0.0, thr])
    } else {
        TrimGuess([5f64.to_radians(), om, 0.0, thr])
    }
}

/// The largest scaled residual from which Newton's full step is evaluated by values
/// alone (see the rule at the line search in [`solve_trim`]'s iteration): measured on
/// the eight default grids (both model sets), the same converged points (every unknown
/// within 1e-9) and feasible points, and the weighted evaluations (a dual counted as
/// 2.6 values) 6.4 % fewer (4.9..9.0 % per grid; 5.2 % with 1e-6).
pub const LAST_STEP_RESIDUAL: f64 = 1e-5;

/// The contraction of the largest residual a chord step must reach to keep its
/// Jacobian ([`TrimSettings::chord_residual`]).
pub const CHORD_CONTRACTION: f64 = 0.1;

// Rule for chord steps in the grid (issue 14, session 20), written before they were
// implemented or run. Seen before: the four default grids spend ~47 000 four-direction
// evaluations and ~40 000 value evaluations each, a converged point 4.1 kept evaluations
// on average, a dual costing ~2.4 values (2.2 against 0.9 us); the value-only last step
// above is taken once, from a residual below 1e-5. The change: where the current
// residual is at most `rho` (max |r_i|) and Newton's full step is taken uncapped, its
// trial is evaluated by values alone; if the trial converges, the polish uses the
// Jacobian at hand (as now); if it does not but contracts the residual by at least
// `kappa = 0.1` (max |r_i| <= 0.1 of the current one) and passes the Armijo test, it is
// accepted with the Jacobian kept (a chord step: the iterate's Jacobian is then marked
// not exact, so the stagnation and failed-search verdicts first re-evaluate the exact
// one, as for Broyden's); otherwise the Jacobian at the accepted point follows as now.
// Applied where the grid solves (its `GridSettings::trim`), not to single trims or the
// trim family (`TrimSettings::default()` unchanged, so the transitions' boundary trims,
// the linear models and the flights keep today's bits). `rho` from {1e-3, 1e-2}.
// Adopted if (a) on the four default grids of both model sets every point converged
// before converges, none converges only with it, every unknown within 1e-6 (rad,
// rad/s / 1000, rad, V / 10), and the feasible points are the same; (b) the coverage,
// continuation, trim-findings and transition-findings tests pass unchanged; (c) the
// model evaluations of the eight grids, a dual counted as 2.6 values (as in the rules
// above), fall by at least 5 %; (d) the criterion median of
// `trim_grid_default_all_four` is lower than today's (old and new builds alternated,
// two runs each); of two that pass, the one with fewer weighted evaluations.
//
// Measured (session 20, `examples/grid_cost.rs` with `CHORD`, `MODELS` and `DUMP`):
// **not adopted**, by (b). (a) holds for both: no point lost or gained on the eight
// grids, every unknown within 1.1e-8, the same feasible points; (c) 1e-2 gives 7.1 %
// fewer weighted evaluations (1 663 724 -> 1 545 581; paper set 641 774 -> 579 581,
// validated 1 021 950 -> 966 000), 1e-3 1.8 %. But the continuation test
// `single_point_equals_the_grid_level_row_bit_for_bit` fails: the grid's level row is
// the trim family's bit for bit (one continuation from hover for every consumer), and
// chord steps in the grid alone break that by design (at V = 0 already), which the
// rule overlooked.
//
// Rule for chord steps everywhere (session 20, written after the grid-only variant
// above was measured, so (a) and (c) below are known to hold for the grids, whose
// solves are the same in both variants; what is not yet seen is every other
// consumer): `TrimSettings::default()` takes `chord_residual = 1e-2`, so single
// trims, the trim family and the grid share one iteration again. Adopted if (a) and
// (c) above hold (as measured), (b) every test of `scripts/test-all.sh` passes
// unchanged (the findings, the transitions' pinned figures, the linear models and
// flights), (d) the five paper transitions at 80 nodes (`examples/transition.rs`,
// default multi-start) report objectives within 1e-4 relative of today's (1.39360,
// 2.43516, 45.06207, 30.40531, 10.64991), and (e) the criterion medians of
// `trim_grid_default_all_four` and `trim_point_v12_level` are lower than today's (old
// and new alternated, two runs each).
//
// Measured (session 20): **not adopted**, by (d). The five paper transitions (old /
// new builds, default multi-start, two cores): 1.39360 / 1.39360, 2.43516 / 2.43468,
// 45.06207 / 45.06207, 30.40531 / 30.40531, but flaps+slats flat 10.64991 / 10.65326
// (3.1e-4 relative higher: the same neighbouring local optimum that other round-off
// changes reach, see `tailsit_transition::qp`'s settings); SQP iterations 156 / 159,
// 507 / 499, 601 / 593, 728 / 914, 432 / 395. (b) and (e) were not run.
//
// Rule for chord steps in the grid's rows (session 20, written after the two variants
// above were measured; (a) and (c) are then known to within the spine's share, 81 of
// each grid's 14 661 points, and what is unseen is the tests and the timing): the rows'
// marches, retries and probes take chord steps (`GridSettings::row_chord_residual`,
// 1e-2), the spine (the level row, which is the trim family's continuation bit for
// bit), single trims and the trim family take none (`TrimSettings::default()`
// unchanged). Adopted if (a) and (c) of the first rule hold (measured again), (b)
// every test of `scripts/test-all.sh` passes unchanged, and (e) the criterion median
// of `trim_grid_default_all_four` is lower than today's by at least 3 % (old and new
// alternated, two runs each).
//
// Measured (session 20): **adopted** ([`crate::grid::ROW_CHORD_RESIDUAL`]). (a) no
// point lost or gained on the eight grids, every unknown within 1.1e-8, the same
// feasible points; (c) 7.05 % fewer weighted evaluations (1 663 724 -> 1 546 363: duals
// 47 853 -> 36 929 and values 37 312 -> 49 802 on the clean paper grid); (b)
// `scripts/test-all.sh` passed; (e) the four grids old / new / old / new 526.5 / 339.2
// / 499.4 / 346.8 ms (two more rounds in a noisier phase, new first: 393.5 / 462.9 /
// 448.0 / 380.9 ms; the four rounds' medians 481 against 370 ms).
//
// Rule for the neighbour's Jacobian at the predictor (session 20, written before it
// was implemented or run; seen before: the secant predictor's largest scaled error has
// a median of ~1e-4, session 18, and with the row chord steps each converged point
// still starts with a four-direction evaluation at its first guess): in the grid's rows,
// where the march hands on the Jacobian of the point just solved, the first guess is
// evaluated by values alone; if its residual is at most the row chord residual the
// iteration starts with the neighbour's Jacobian as a chord Jacobian (not exact: the
// contraction test, the stagnation and failed-search verdicts apply as for a chord
// step), else the exact Jacobian at the guess follows (the value evaluation spent);
// the row's other guesses (retries, probes) start as now, and Broyden's iteration is
// unchanged. Adopted if, against the row chord steps (today's), (a) on the four default
// grids of both model sets every point converged before converges, none converges only
// with it, every unknown within 1e-6 (rad, rad/s / 1000, rad, V / 10), and the feasible
// points are the same; (b) every test of `scripts/test-all.sh` passes unchanged; (c)
// the weighted evaluations of the eight grids (a dual counted as 2.6 values) fall by at
// least 5 %; (d) the criterion median of `trim_grid_default_all_four` is lower by at
// least 3 % (old and new alternated, two runs each).
//
// Measured (session 20, `examples/grid_cost.rs`): **not adopted**, by (c). (a) holds (no
// point lost or gained, every unknown within 1.1e-8, the same feasible points), but the
// weighted evaluations rise by 6.6 % (1 546 363 -> 1 645 651): on the clean paper grid
// duals 36 929 -> 28 930 and values 49 802 -> 83 732, the neighbour's Jacobian
// contracting too little for the chord steps to pay (or the first guess's residual
// above 1e-2, its value evaluation spent).
//
// Rule for reusing the Jacobian's LU factorisation (session 20, written before it was
// implemented; seen before: in `trim_point_v12_level_row_march`, a row point of 3
// iterations and 5 evaluations at 7.7 us, nalgebra's 4 x 4 LU factorisation and solve
// take ~7 % of the samples, and a chord step factorises the same Jacobian again): the
// factorisation is kept with the matrix it factorises and reused while the Jacobian is
// unchanged (bit for bit). Adopted if (a) the eight default grids' dumps
// (`examples/grid_cost.rs`, `DUMP`) are bit-identical, (b) the trim crate's tests pass,
// and (c) the criterion median of `trim_point_v12_level_row_march` falls by at least
// 2 % (old and new alternated, two runs each).
//
// Measured (session 20): **not adopted**, by (c). (a) the dumps bit-identical, (b) the
// tests passed, but old / new / old / new 7.27 / 7.32 / 7.28 / 9.01 us: keeping and
// comparing the factorisation costs what refactorising a 4 x 4 matrix does.
//
// Rule for the grid's rows without the polish (session 20, written before it was
// implemented or run; seen before: a converged point of a row's march costs one
// four-direction and ~3.3 value evaluations with the rows' chord steps, one of the values
// the polish, which takes a converged trim from the tolerance (max |r_i| <= 1e-9) to
// round-off so that a trim is the same point whichever guess found it; the spine and the
// trim family, whose trims the transitions start and end at, need that, a row's points
// feed the envelope, the margins and the stability map at the tolerance): the rows'
// solves (march, retries, probes and fill passes) end at convergence without the polish;
// the spine, single trims and the trim family keep it. Adopted if, against the rows'
// chord steps (today's), (a) on the four default grids of both model sets every point
// converged before converges, none converges only without the polish, every unknown
// within 1e-6 (rad, rad/s / 1000, rad, V / 10), and the feasible points are the same;
// (b) every test of `scripts/test-all.sh` passes unchanged; (c) the weighted evaluations
// of the eight grids (a dual counted as 2.6 values) fall by at least 5 %; (d) the
// criterion median of `trim_grid_default_all_four` is lower by at least 3 % (old and new
// alternated, two runs each).
//
// Measured (session 20): **adopted** ([`crate::grid::ROW_POLISH`] = false). (a) no point
// lost or gained on the eight grids, every unknown within 1.04e-7 (1.2e-8 on the paper
// set's), the same feasible points; (c) 1 546 363 -> 1 467 410 weighted evaluations
// (-5.1 %); (d) old / new / old / new 346.6 / 304.6 / 361.4 / 311.3 ms (-13 %); (b)
// `scripts/test-all.sh` passed.
//
// Rule for a 4 x 4 LU solve written out (session 20, written before it was implemented;
// seen before: nalgebra's generic LU factorisation and solve are ~3 % of the four grids'
// samples): the Newton, polish and Levenberg-Marquardt solves use a 4 x 4 copy of
// nalgebra 0.33's partial-pivoting LU and triangular solves, the same operations in the
// same order. Adopted if (a) it gives nalgebra's bits on random, pivoting, singular and
// non-finite matrices (a unit test), (b) the eight default grids' dumps are
// bit-identical, (c) the trim crate's tests pass, and (d) the criterion median of
// `trim_grid_default_all_four` falls by at least 2 % (old and new alternated, two runs
// each).
//
// Measured (session 20): **not adopted**, by (d). (a) nalgebra's bits on 20 000 random,
// pivoting, singular and non-finite systems; (b) the dumps bit-identical; (c) the tests
// passed; but old / new / old / new 324.8 / 344.2 / 338.4 / 323.4 ms: no gain beyond
// the machine's noise.

/// Solves one trim point from a guess.
pub fn solve_trim(
    vehicle: &dyn Dynamics,
    airspeed_m_s: f64,
    gamma_rad: f64,
    guess: TrimGuess,
    s: &TrimSettings,
) -> TrimPoint {
    solve_trim_from(vehicle, airspeed_m_s, gamma_rad, guess, None, s).0
}

/// The Jacobian of the scaled residual with respect to the solver's scaled unknowns, as
/// a neighbour hands it on (see [`TrimJacobian::Broyden`]).
pub(crate) type ResidualJacobian = nalgebra::Matrix4<f64>;

/// [`solve_trim`] with, for [`TrimJacobian::Broyden`], a starting Jacobian (a
/// neighbour's); returns the Jacobian at the final iterate (exact or updated; after a
/// value-only last step, the previous iterate's), or `None` when the iteration stopped
/// before any.
pub(crate) fn solve_trim_from(
    vehicle: &dyn Dynamics,
    airspeed_m_s: f64,
    gamma_rad: f64,
    guess: TrimGuess,
    jacobian: Option<ResidualJacobian>,
    s: &TrimSettings,
) -> (TrimPoint, Option<ResidualJacobian>) {
    let hover = airspeed_m_s == 0.0;
    let p = Problem {
        v: vehicle,
        airspeed: airspeed_m_s,
        gamma: gamma_rad,
        hover,
        scale: residual_scale(vehicle),
    };
    let broyden = s.jacobian == TrimJacobian::Broyden;
    let xs = [1.0, 1000.0, 1.0, 10.0]; // variable scales
    let mut z = guess.0;
    let mut evals = 0usize;
    let finish =
        |z: [f64; 4], status: TrimStatus, it: usize, evals: usize, res: f64, d: Diagnostics| {
            let (x, u) = p.state_control(&z);
            TrimPoint {
                airspeed_m_s,
                gamma_rad,
                hover,
                status,
                iterations: it,
                evaluations: evals,
                residual: res,
                state: x,
                control: u,
                diag: d,
            }
        };
    if !(airspeed_m_s.is_finite()
        && airspeed_m_s >= 0.0
        && gamma_rad.is_finite()
        && z.iter().all(|v| v.is_finite()))
    {
        let p = finish(
            z,
            TrimStatus::Diverged,
            0,
            0,
            f64::NAN,
            Diagnostics::default(),
        );
        return (p, None);
    }
    // `exact`: whether `jac` is the exact Jacobian at `z` (always, unless Broyden)
    let (mut r, mut jac, mut d, mut exact) = match jacobian {
        Some(j) if broyden && j.iter().all(|v| v.is_finite()) => {
            let (r, d) = p.residual(&z);
            (r, j, d, false)
        }
        _ => {
            let (r, j, d) = p.residual_jacobian(&z, &xs);
            (r, j, d, true)
        }
    };
    evals += 1;
    let mut f = norm2(&r);
    let mut outside = 0usize;
    let mut history = [f64::INFINITY; 4];
    // the exact Jacobian at `z` in place of a Broyden estimate (the residual is bit for
    // bit the same, so only the Jacobian is taken)
    let refresh = |z: &[f64; 4], evals: &mut usize| {
        *evals += 1;
        p.residual_jacobian(z, &xs).1
    };
    let mut it = 0usize;
    while it <= s.max_iter {
        // stagnation at a non-zero minimum of |r|^2 (where J^T r = 0 with r != 0, so J is
        // singular): no trim nearby; less than 1 % decrease over the last two iterations
        history.rotate_left(1);
        history[3] = f;
        // (from the third iterate on: from the fourth, as before, the default grids spent
        // 1.0 % more evaluations for the same converged points).
        //
        // Rule for a stronger stagnation test (issue 14), written before it was run on
        // the grids (seen before, `examples/grid_cost.rs` on the clean paper grid: the
        // 1 129 points that end singular cost 21 751 of the grid's 85 160 evaluations,
        // 19.4 per kept solve, those stopping after 8 or more iterations about 30 each,
        // their |r|^2 falling 1..5 % per two iterations before the test ends them): the
        // required decrease over two iterations of 1 % becomes 5 % or 10 %, adopted if
        // (a) on the four default grids of both model sets every point converged before
        // converges, every unknown within 1e-6 (rad, rad/s / 1000, rad, V / 10), and
        // the feasible points are the same; (b) the coverage, continuation,
        // trim-findings and transition-findings tests pass unchanged; (c) the model
        // evaluations of the eight grids, a dual evaluation counted as 2.6 values,
        // fall by at least 5 %; of two that pass, the one with fewer evaluations.
        //
        // Measured (session 18): **neither adopted**, by (a). With 5 % the weighted
        // evaluations fall by 12.5 % (4.6..7.7 % on the paper set's grids, 13.9..20.0 %
        // on the validated set's) but 14 converged points are lost (paper flaps 5, all
        // five feasible; validated clean 9, where 2 others converge only with it and
        // the feasible points differ at 2) and validated points end on other trims; with
        // 10 % 19.4 % fewer evaluations and 83 points lost.
        if it >= 2 && history[3] > (1.0 - 1e-2) * history[1] && norm_inf(&r) > 1e3 * s.tol {
            if !exact {
                // a Broyden estimate may stall where Newton would not: judge with the
                // exact Jacobian
                jac = refresh(&z, &mut evals);
                exact = true;
                history = [f64::INFINITY; 4];
                history[3] = f;
                it += 1;
                continue;
            }
            let st = if d.in_model_range {
                TrimStatus::SingularJacobian
            } else {
                TrimStatus::OutOfRange
            };
            return (finish(z, st, it, evals, norm_inf(&r), d), Some(jac));
        }
        let res = norm_inf(&r);
        if !res.is_finite() || z[1] <= 0.0 || z[3] <= 0.0 {
            return (finish(z, TrimStatus::Diverged, it, evals, res, d), None);
        }
        // the iterate keeps leaving the metamodel's box (two iterations in a row): the
        // trim (if any) is outside the model (four in a row found no more trims on the
        // four default grids than two, at 8 % more evaluations).
        //
        // Rule for stopping at the first iterate outside (issue 14), written before
        // the wider check was run (seen before, session 17: on the four default grids
        // the same converged points with 7 % fewer evaluations): adopted if (a) on the
        // four default grids of both model sets (`paper`, `validated`) every point
        // converged with two converges with one, every unknown within 1e-6 (rad,
        // rad/s / 1000, rad, V / 10), and none converges with one only; (b) the
        // coverage, continuation and trim-findings tests and the transition findings
        // pass unchanged (the same verdicts and pinned figures); (c) the model
        // evaluations of the eight grids fall by at least 5 %.
        //
        // Measured (`examples/grid_cost.rs` with `MODELS` and `DUMP`, session 18): (a)
        // holds (the same converged points on all eight grids, bit for bit, the same
        // feasible points; one failed flaps+slats point's status moves from singular to
        // out of range); but the evaluations fall by 4.5 % (854 834 -> 816 029: 4.8..6.1
        // % on the paper set's grids, 3.3..4.3 % on the validated set's, whose failed
        // points cost more evaluations each: 14.7 against 8.8 in the kept solve of the
        // clean grids, with 327 iteration limits against 7): (c) fails, **not
        // adopted**, so (b) was not run.
        outside = if d.in_model_range { 0 } else { outside + 1 };
        if outside >= 2 && res > s.tol {
            return (
                finish(z, TrimStatus::OutOfRange, it, evals, res, d),
                Some(jac),
            );
        }
        if res <= s.tol {
            let st = if d.in_model_range {
                TrimStatus::Converged
            } else {
                TrimStatus::OutOfRange
            };
            // polish: one more Newton step with the Jacobian at hand (this point's),
            // values only: Newton converges quadratically, so it takes the trim from
            // the tolerance to round-off, and a trim is then the same point whichever
            // guess found it (the SQP's boundary trims depend on it)
            let (mut z, mut r, mut d, mut evals) = (z, r, d, evals);
            let polish = if s.polish {
                jac.lu().solve(&(-nalgebra::Vector4::from(r)))
            } else {
                None
            };
            if let Some(dz) = polish {
                let mut zn = z;
                for k in 0..4 {
                    zn[k] += dz[k] * xs[k];
                }
                let (rn, dn) = p.residual(&zn);
                evals += 1;
                if norm_inf(&rn) < norm_inf(&r) && dn.in_model_range == d.in_model_range {
                    (z, r, d) = (zn, rn, dn);
                }
            }
            return (finish(z, st, it, evals, norm_inf(&r), d), Some(jac));
        }
        if it == s.max_iter {
            return (
                finish(z, TrimStatus::IterationLimit, it, evals, res, d),
                Some(jac),
            );
        }
        let rv = nalgebra::Vector4::from(r);
        let newton = jac.lu().solve(&(-rv));
        let mut accepted = false;
        for attempt in 0..2 {
            let dir = match (attempt, &newton) {
                (0, Some(dz)) if dz.iter().all(|v| v.is_finite()) => *dz,
                (0, _) => continue,
                // the Newton direction descends |r|^2 wherever it exists (its slope is
                // -2 |r|^2), so a failed search along it is a kink or the model's edge,
                // not a direction problem: the Levenberg-Marquardt step is kept for a
                // singular Jacobian (after a failed Newton search it rescued no point
                // of the four default grids and cost 9 % of their evaluations)
                (_, Some(dz)) if dz.iter().all(|v| v.is_finite()) => break,
                // a singular Broyden estimate: the exact Jacobian decides (below)
                _ if !exact => break,
                _ => {
                    // Levenberg-Marquardt step
                    let jt = jac.transpose();
                    let mu = 1e-3 * (jt * jac).diagonal().max().max(1e-12);
                    match (jt * jac + nalgebra::Matrix4::identity() * mu)
                        .lu()
                        .solve(&(-(jt * rv)))
                    {
                        Some(dz) => dz,
                        None => break,
                    }
                }
            };
            // limit the step: 0.3 rad in angles, 30 % in omega and throttle
            let mut lim = 1.0f64;
            let caps = [
                0.3,
                0.3 * z[1].abs().max(50.0) / xs[1],
                0.3,
                0.3 * z[3].abs().max(1.0) / xs[3],
            ];
            for k in 0..4 {
                if dir[k].abs() > caps[k] {
                    lim = lim.min(caps[k] / dir[k].abs());
                }
            }
            let mut t = lim;
            for _ in 0..8 {
                let mut zn = z;
                for k in 0..4 {
                    zn[k] += t * dir[k] * xs[k];
                }
                if !p.hover {
                    zn[0] = wrap(zn[0]);
                }
                if zn[1] > 0.0 && zn[3] > 0.0 {
                    // exact: the first trial carries the Jacobian (the full Newton step
                    // is the common case, and then it is ready for the next iteration);
                    // backtracking trials are values only, and the Jacobian follows
                    // at the point accepted. Broyden: values only.
                    //
                    // Rule for a value-only last step (issue 14), written before it was
                    // run: where the current residual is already small (max |r_i| <= rho,
                    // rho from {1e-5, 1e-6}), Newton's full step is expected to converge,
                    // so its trial is evaluated by values alone; if it converges, the
                    // polish uses the Jacobian at hand (the previous iterate's: a chord
                    // step), else the Jacobian at the accepted point follows as after a
                    // backtracking trial. Adopted if (a) on the four default grids of both
                    // model sets every point converged before converges, every unknown
                    // within 1e-6 (rad, rad/s / 1000, rad, V / 10), none converges only
                    // with it, and the feasible points are the same; (b) the coverage,
                    // continuation, trim-findings and transition-findings tests pass
                    // unchanged; (c) the model evaluations of the eight grids, a dual
                    // evaluation counted as 2.6 values, fall by at least 5 %; of two that
                    // pass, the one with fewer evaluations. Measured (session 18): both
                    // pass (a) and (c) (6.4 % and 5.2 % fewer); 1e-5 adopted
                    // ([`LAST_STEP_RESIDUAL`]), with (b) run on it.
                    //
                    // Rule for a value-only step from outside the metamodel's box
                    // (issue 14), written before it was run: where the current iterate
                    // is outside the box, the full step's trial is evaluated by values
                    // alone; if the accepted point is outside too the solve stops there
                    // (two in a row, as now) without its Jacobian, else the Jacobian
                    // follows. Every converged point's iteration is then the same bit for
                    // bit, so it is adopted if (a) the converged points of the eight
                    // default grids are bit-identical, (b) the weighted evaluations fall,
                    // and (c) the criterion median of the four grids is not higher (old
                    // and new alternated, two runs each). Measured (session 18): (a) the
                    // converged points bit-identical (`examples/grid_cost.rs`, `DUMP`);
                    // (b) 2.9 % fewer weighted evaluations (1.9..4.5 % per grid); (c) the
                    // four grids 470 / 470 and 575 / 498 ms (old / new, alternated, a
                    // noisy phase): adopted.
                    //
                    // Rule for a lazy first trial after a rejected one (issue 14,
                    // session 21), written before it was run. Seen before: in session
                    // 20, 17..38 % of all first trials were rejected (clean paper grid,
                    // by residual decade), below the ~38 % at which a lazy first trial
                    // pays (a dual costing 2.6 values); this session, before the rule,
                    // the solves that end singular cost 18..26 evaluations each and are
                    // ~31 % of the paper grids' evaluations (45 % of the validated
                    // set's), with the iteration limit another 15 % there. The change:
                    // within one solve, a first trial is evaluated by values alone
                    // (its Jacobian then follows at the accepted point, as after a
                    // backtracking trial) (i) once any first trial of the solve has
                    // been rejected, or (ii) when the previous iteration's first trial
                    // was rejected. The residual of a value evaluation is the dual
                    // evaluation's bit for bit, so every iterate, every decision and
                    // every trim is the same; only the evaluations move. Adopted if (a)
                    // the eight default grids' dumps are bit-identical but for the
                    // evaluation counts, (b) the weighted evaluations of the eight
                    // grids (a dual counted as 2.6 values) fall by at least 4 %, and
                    // (c) the criterion median of `trim_grid_default_all_four` falls
                    // by at least 3 % (old and new alternated, two runs each); of (i)
                    // and (ii), if both pass, the one with fewer weighted evaluations.
                    //
                    // Measured (`examples/grid_cost.rs`, session 21): **neither
                    // adopted**, by (b): the weighted evaluations fall by 1.52 % (i)
                    // and 2.92 % (ii) (1 467 410 -> 1 445 139 / 1 424 508). (a) held on
                    // the paper set's four grids but not on the validated set's: there
                    // a value evaluation's residual differs from the dual evaluation's
                    // in the last bits, so 39 clean-grid trims moved by round-off
                    // (the premise above holds for the paper set only). (c) was not
                    // run.
                    //
                    // Rule for lazy first trials in the grid's probes (issue 14, session
                    // 21), written before it was run. Seen before: the two variants
                    // above (1.5 / 2.9 % fewer weighted evaluations over all solves);
                    // the validated set's rounding difference has since been fixed
                    // (the immersed span fraction's `div_r`), so a value evaluation's
                    // residual is the dual one's bit for bit in both sets; the
                    // probe-only solves (descending points past two failures, which
                    // try one probe guess each) are ~31 % of the paper grids'
                    // evaluations, and their stagnating solves reject most first
                    // trials. The change: (iii) every first trial of a probe-only
                    // solve is evaluated by values alone (its Jacobian then at the
                    // accepted point), all other solves unchanged; (iv) the same, with
                    // (ii) above in every other solve of the grid. Adopted if (a) the
                    // eight default grids' dumps are bit-identical but for the
                    // evaluation counts; (b) the weighted evaluations of the eight
                    // grids fall by at least 3 %; (c) the criterion median of
                    // `trim_grid_default_all_four` is lower than today's over four runs
                    // of each build, alternated; of (iii) and (iv), if both pass, the
                    // one with fewer weighted evaluations.
                    //
                    // Measured (`examples/grid_cost.rs`, session 21): **neither
                    // adopted**, by (b). (a) held: the eight grids' dumps bit-identical
                    // but for the evaluation counts (the validated set too, now), but the
                    // weighted evaluations rise, by 6.75 % (iii) and 5.18 % (iv) (1 467
                    // 410 -> 1 566 525 / 1 543 361): most first trials of the probes are
                    // accepted (each then costs a value and a dual), the stagnating
                    // iterations being fewer than their evaluations suggested. (c) was
                    // not run.
                    let last = !broyden && t == 1.0 && norm_inf(&r) <= LAST_STEP_RESIDUAL;
                    let chord = !broyden && t == 1.0 && norm_inf(&r) <= s.chord_residual;
                    let from_outside = !broyden && t == lim && outside >= 1;
                    let first = t == lim && !broyden && !last && !chord && !from_outside;
                    let (rn, jn, dn) = if first {
                        let (rn, jn, dn) = p.residual_jacobian(&zn, &xs);
                        (rn, Some(jn), dn)
                    } else {
                        let (rn, dn) = p.residual(&zn);
                        (rn, None, dn)
                    };
                    evals += 1;
                    let fnew = norm2(&rn);
                    if fnew.is_finite() && fnew <= (1.0 - 1e-4 * t) * f {
                        let mut chord_kept = false;
                        jac = match jn {
                            Some(j) => j,
                            None if broyden => {
                                // Broyden's update on the step taken, in the scaled
                                // variables of the Jacobian's columns (the wrap of the
                                // angle is a multiple of 2 pi: the step is `t dir`)
                                let sk = dir * t;
                                let yk = nalgebra::Vector4::from(rn) - rv;
                                let ss = sk.dot(&sk);
                                if ss > 0.0 {
                                    jac + (yk - jac * sk) * sk.transpose() / ss
                                } else {
                                    jac
                                }
                            }
                            // the value-only last step converged: the Jacobian at
                            // hand polishes it
                            None if (last || chord) && norm_inf(&rn) <= s.tol => jac,
                            // a chord step: contracted enough, the Jacobian kept
                            None if chord && norm_inf(&rn) <= CHORD_CONTRACTION * norm_inf(&r) => {
                                chord_kept = true;
                                jac
                            }
                            // outside again: the solve stops there, its Jacobian unused
                            None if from_outside && !dn.in_model_range => jac,
                            None => {
                                evals += 1;
                                p.residual_jacobian(&zn, &xs).1
                            }
                        };
                        exact = !broyden && !chord_kept;
                        z = zn;
                        r = rn;
                        d = dn;
                        f = fnew;
                        accepted = true;
                        break;
                    }
                }
                t *= 0.5;
            }
            if accepted {
                break;
            }
        }
        if !accepted {
            if !exact {
                // the Broyden direction failed: retry this iterate with the exact Jacobian
                jac = refresh(&z, &mut evals);
                exact = true;
                it += 1;
                continue;
            }
            let res = norm_inf(&r);
            if !d.in_model_range {
                return (
                    finish(z, TrimStatus::OutOfRange, it, evals, res, d),
                    Some(jac),
                );
            }
            if res <= s.tol * 1e3 {
                // stagnated at round-off just above the tolerance: not a trim
                return (
                    finish(z, TrimStatus::IterationLimit, it, evals, res, d),
                    Some(jac),
                );
            }
            return (
                finish(z, TrimStatus::SingularJacobian, it, evals, res, d),
                Some(jac),
            );
        }
        it += 1;
    }
    let res = norm_inf(&r);
    (
        finish(z, TrimStatus::IterationLimit, s.max_iter, evals, res, d),
        Some(jac),
    )
}

fn wrap(a: f64) -> f64 {
    (a + PI).rem_euclid(2.0 * PI) - PI
}
