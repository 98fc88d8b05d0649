//! The trim envelope over airspeed and flight-path angle, in parallel.
//!
//! The grid is solved row by row (one airspeed per row). A serial "spine" first
//! solves the row nearest `gamma = 0` for every airspeed, from hover upwards, each
//! point warm-started from the previous one. The rows are then solved in parallel
//! (rayon), each marching outwards from its spine point in both directions with
//! warm starts from its neighbour (a secant predictor from the last two); a failed
//! point is retried from the spine point and from the default guess, and past two
//! failures in a row the march probes for trims on branches continuation cannot
//! reach (the `PROBES_DEG` guesses), whose finds fill passes spread along the row. Every
//! row depends only on the spine, never on the scheduling of other rows, so the
//! output is bit-identical on 1 and N threads.
use crate::constraints::{ConstraintKind, Margins};
use crate::solver::{
    default_guess, solve_trim, solve_trim_from, ResidualJacobian, TrimGuess, TrimPoint,
    TrimSettings, TrimStatus,
};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use tailsit_dynamics::Dynamics;

/// Grid settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GridSettings {
    /// Airspeed range, m/s (default 0..20).
    pub airspeed_m_s: [f64; 2],
    /// Airspeed step, m/s (default 0.25).
    pub airspeed_step_m_s: f64,
    /// Flight-path-angle range, deg (default -90..90).
    pub gamma_deg: [f64; 2],
    /// Flight-path-angle step, deg (default 1).
    pub gamma_step_deg: f64,
    /// Worker threads; 0 = one per core (default 0); at most
    /// [`tailsit_dynamics::parallel::MAX_THREADS`].
    pub threads: usize,
    /// Trim solver settings.
    pub trim: TrimSettings,
    /// Chord steps in the rows' marches, retries and probes
    /// ([`TrimSettings::chord_residual`] there; default [`ROW_CHORD_RESIDUAL`]); the
    /// spine (the level row, the trim family's continuation bit for bit) takes
    /// `trim`'s own.
    pub row_chord_residual: f64,
    /// Whether the rows' converged trims are polished to round-off
    /// ([`TrimSettings::polish`] there; default [`ROW_POLISH`]); the spine takes
    /// `trim`'s own.
    pub row_polish: bool,
    /// The descending probe-only points (past two failures in a row) probe at every
    /// `probe_stride`-th point of the row (default [`PROBE_STRIDE`]; 1: every point).
    pub probe_stride: usize,
    /// Largest number of fill passes per row; they stop earlier at the first pass that
    /// changes nothing (default [`FILL_PASSES`]).
    pub fill_passes: usize,
}

impl Default for GridSettings {
    fn default() -> Self {
        GridSettings {
            airspeed_m_s: [0.0, 20.0],
            airspeed_step_m_s: 0.25,
            gamma_deg: [-90.0, 90.0],
            gamma_step_deg: 1.0,
            threads: 0,
            trim: TrimSettings::default(),
            row_chord_residual: ROW_CHORD_RESIDUAL,
            row_polish: ROW_POLISH,
            probe_stride: PROBE_STRIDE,
            fill_passes: FILL_PASSES,
        }
    }
}

/// The default [`GridSettings::row_chord_residual`], adopted by the rule at
/// [`crate::solver::LAST_STEP_RESIDUAL`] (session 20): on the eight default grids (both
/// model sets) the same converged and feasible points (every unknown within 1.1e-8) with
/// 7 % fewer weighted evaluations (a dual counted as 2.6 values; 23 % fewer duals), and
/// the four grids' criterion median 481 -> 370 ms over four alternated rounds.
pub const ROW_CHORD_RESIDUAL: f64 = 1e-2;

/// The default [`GridSettings::row_polish`]: the rows' trims end at the tolerance
/// (max |r_i| <= 1e-9), the spine's and the trim family's are polished to round-off.
/// Adopted by the rule at [`crate::solver::LAST_STEP_RESIDUAL`] (session 20): the same
/// converged and feasible points on the eight default grids (every unknown within
/// 1.04e-7), 5.1 % fewer weighted evaluations, the four grids 347 / 361 -> 305 / 311 ms
/// (alternated).
pub const ROW_POLISH: bool = false;

/// The default [`GridSettings::probe_stride`]: every point (a stride of 2 was measured
/// and not adopted, by the rule at `PROBES_DEG`).
pub const PROBE_STRIDE: usize = 1;

/// The default [`GridSettings::fill_passes`] (64 with a probe stride of 2 was measured
/// and not adopted, by the rule at `PROBES_DEG`).
pub const FILL_PASSES: usize = 4;

/// The trim crate's errors (grid and point settings, the run, its output).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum GridError {
    /// A range or step is invalid.
    #[error("{0}")]
    Settings(String),
    /// The thread pool could not be built.
    #[error("thread pool: {0}")]
    Threads(String),
    /// The run was cancelled (Ctrl-C) before it finished.
    #[error("interrupted before the grid was finished")]
    Cancelled,
    /// The row sink refused a row (e.g. rows out of order).
    #[error("{0}")]
    Output(String),
    /// The row sink could not write a file.
    #[error("writing {path}: {cause}")]
    Write {
        /// The file.
        path: std::path::PathBuf,
        /// The cause.
        #[source]
        cause: std::io::Error,
    },
}

/// Checks a single trim point's airspeed (0..60 m/s, the range of the grid) and
/// flight-path angle (-90..90 deg), as the CLI and the wheel accept them.
pub fn validate_point(airspeed_m_s: f64, gamma_deg: f64) -> Result<(), GridError> {
    if !(0.0..=60.0).contains(&airspeed_m_s) || !(-90.0..=90.0).contains(&gamma_deg) {
        return Err(GridError::Settings(format!(
            "need 0 <= airspeed <= 60 m/s and -90 <= gamma <= 90 deg, got {airspeed_m_s} m/s and {gamma_deg} deg"
        )));
    }
    Ok(())
}

impl GridSettings {
    /// Checks the ranges and steps.
    pub fn validate(&self) -> Result<(), GridError> {
        let [v0, v1] = self.airspeed_m_s;
        let [g0, g1] = self.gamma_deg;
        let all = [v0, v1, g0, g1, self.airspeed_step_m_s, self.gamma_step_deg];
        if all.iter().any(|x| !x.is_finite()) {
            return Err(GridError::Settings(format!("grid values must be finite numbers, got airspeed {v0}..{v1} step {}, gamma {g0}..{g1} step {}", self.airspeed_step_m_s, self.gamma_step_deg)));
        }
        if v0 < 0.0 || v1 < v0 {
            return Err(GridError::Settings(format!(
                "airspeed range {v0}..{v1} m/s must satisfy 0 <= min <= max"
            )));
        }
        if v1 > 60.0 {
            return Err(GridError::Settings(format!(
                "airspeed {v1} m/s is beyond the model's range (<= 60 m/s)"
            )));
        }
        if g0 < -90.0 || g1 > 90.0 || g1 < g0 {
            return Err(GridError::Settings(format!(
                "gamma range {g0}..{g1} deg must satisfy -90 <= min <= max <= 90"
            )));
        }
        if !(self.airspeed_step_m_s > 0.0) || !(self.gamma_step_deg > 0.0) {
            return Err(GridError::Settings(format!(
                "steps must be positive, got {} m/s and {} deg",
                self.airspeed_step_m_s, self.gamma_step_deg
            )));
        }
        if self.probe_stride == 0 {
            return Err(GridError::Settings(
                "probe_stride must be at least 1 (1: probe at every point)".into(),
            ));
        }
        tailsit_dynamics::parallel::check_threads(self.threads)
            .map_err(|e| GridError::Settings(e.to_string()))?;
        let n = self.n_airspeed() * self.n_gamma();
        if n > 50_000_000 {
            return Err(GridError::Settings(format!(
                "{n} grid points is too many (limit 5e7)"
            )));
        }
        Ok(())
    }
    /// Number of airspeeds.
    pub fn n_airspeed(&self) -> usize {
        ((self.airspeed_m_s[1] - self.airspeed_m_s[0]) / self.airspeed_step_m_s + 1e-9).floor()
            as usize
            + 1
    }
    /// Number of flight-path angles.
    pub fn n_gamma(&self) -> usize {
        ((self.gamma_deg[1] - self.gamma_deg[0]) / self.gamma_step_deg + 1e-9).floor() as usize + 1
    }
    /// Airspeed of row `i`, m/s.
    pub fn airspeed(&self, i: usize) -> f64 {
        self.airspeed_m_s[0] + i as f64 * self.airspeed_step_m_s
    }
    /// Flight-path angle of column `j`, deg.
    pub fn gamma(&self, j: usize) -> f64 {
        self.gamma_deg[0] + j as f64 * self.gamma_step_deg
    }
}

/// One grid point: the trim and its constraint margins.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridPoint {
    /// The trim.
    pub trim: TrimPoint,
    /// Constraint margins (meaningful when converged).
    pub margins: Margins,
}

impl GridPoint {
    /// Converged and inside every feasibility-bounding constraint.
    pub fn feasible(&self) -> bool {
        self.trim.converged() && self.margins.feasible()
    }
}

/// Per-airspeed envelope summary.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EnvelopeRow {
    /// Airspeed, m/s.
    pub airspeed_m_s: f64,
    /// Lowest feasible gamma, deg (NaN if none).
    pub gamma_min_deg: f64,
    /// Highest feasible gamma, deg (NaN if none).
    pub gamma_max_deg: f64,
    /// Largest feasible descent rate -V sin(gamma), m/s (NaN if none).
    pub max_descent_rate_m_s: f64,
    /// The constraint that limits the lowest feasible gamma.
    pub limiting_low: Option<ConstraintKind>,
    /// Whether level flight (gamma = 0, or the grid's gamma nearest 0) is feasible.
    pub level_feasible: bool,
    /// Converged points in the row.
    pub converged: usize,
}

/// A solved grid.
#[derive(Debug, Clone)]
pub struct TrimGrid {
    /// Settings it was solved with.
    pub settings: GridSettings,
    /// Points, row-major (airspeed rows, gamma columns).
    pub points: Vec<GridPoint>,
}

/// How a long grid run reports progress and is stopped.
#[derive(Clone, Copy)]
pub struct RunControl<'a> {
    /// Called with the number of rows done after each row (from worker threads).
    pub progress: &'a (dyn Fn(usize) + Sync),
    /// When set to `true` (e.g. by a Ctrl-C handler) the run stops before the next
    /// row and returns [`GridError::Cancelled`].
    pub cancel: Option<&'a AtomicBool>,
}

impl Default for RunControl<'_> {
    fn default() -> Self {
        RunControl {
            progress: &|_| {},
            cancel: None,
        }
    }
}

impl std::fmt::Debug for RunControl<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RunControl")
            .field("cancel", &self.cancel)
            .finish_non_exhaustive()
    }
}

impl RunControl<'_> {
    fn cancelled(&self) -> bool {
        self.cancel
            .map(|c| c.load(Ordering::Relaxed))
            .unwrap_or(false)
    }
}

/// The spine of a grid: the hover trim, the column nearest `gamma = 0` and its trims.
struct Spine {
    j0: usize,
    hover: TrimPoint,
    points: Vec<TrimPoint>,
}

/// Column nearest `gamma = 0`.
pub(crate) fn level_column(settings: &GridSettings) -> usize {
    (0..settings.n_gamma())
        .min_by(|a, b| {
            settings
                .gamma(*a)
                .abs()
                .total_cmp(&settings.gamma(*b).abs())
        })
        .unwrap_or(0)
}

fn solve_spine(vehicle: &dyn Dynamics, settings: &GridSettings) -> Spine {
    let nv = settings.n_airspeed();
    let j0 = level_column(settings);
    let speeds: Vec<f64> = (0..nv).map(|i| settings.airspeed(i)).collect();
    let (hover, points) = continue_from_hover(
        vehicle,
        &speeds,
        settings.gamma(j0).to_radians(),
        &settings.trim,
    );
    Spine { j0, hover, points }
}

/// The continuation every trim family starts with: hover first (from the default
/// guess), then upwards through `airspeeds_m_s` at the flight-path angle `gamma_rad`,
/// each point warm-started from the last converged one (and from the default guess
/// when that fails). Returns the hover trim and one trim per airspeed.
fn continue_from_hover(
    vehicle: &dyn Dynamics,
    airspeeds_m_s: &[f64],
    gamma_rad: f64,
    ts: &TrimSettings,
) -> (TrimPoint, Vec<TrimPoint>) {
    let g = gamma_rad;
    let hover = solve_with_retries(vehicle, 0.0, g, &[default_guess(vehicle, 0.0)], None, ts).0;
    let mut points = Vec::with_capacity(airspeeds_m_s.len());
    let mut last: Option<TrimPoint> = Some(hover).filter(|p| p.converged());
    for &v in airspeeds_m_s {
        let p = if v == 0.0 {
            hover
        } else {
            let mut guesses = Vec::new();
            if let Some(l) = last {
                let mut gl = l.guess();
                if l.hover {
                    gl.0[0] = l.state.theta_rad() - g; // theta -> alpha
                }
                guesses.push(gl);
            }
            guesses.push(default_guess(vehicle, v));
            let p = solve_with_retries(vehicle, v, g, &guesses, None, ts).0;
            if p.converged() {
                p
            } else {
                // past a fold of the branch (the clean-stall branch ending, e.g. level
                // flight with flaps and slats at 19 m/s, where the trim jumps from -8 to
                // -18 deg): a small multistart in the angle of attack from the last trim's
                // shaft speed, elevator and throttle; the converged trim nearest to it
                let base = guesses[0];
                let near = |t: &TrimPoint| (t.guess().0[0] - base.0[0]).abs();
                let mut best: Option<TrimPoint> = None;
                for a_deg in [-20.0f64, -10.0, 0.0, 10.0, 20.0] {
                    let mut gs = base;
                    gs.0[0] = a_deg.to_radians();
                    let q = solve_trim(vehicle, v, g, gs, ts);
                    if q.converged() && best.as_ref().is_none_or(|b| near(&q) < near(b)) {
                        best = Some(q);
                    }
                }
                best.unwrap_or(p)
            }
        };
        if p.converged() {
            last = Some(p);
        }
        points.push(p);
    }
    (hover, points)
}

/// Airspeed step of the continuation from hover, m/s (the default grid's step, so a
/// single point and the grid's level row agree bit for bit).
pub const CONTINUATION_STEP_M_S: f64 = 0.25;

/// The trims at `gamma_rad` from hover up to `airspeed_m_s`, every
/// [`CONTINUATION_STEP_M_S`] (the last step shorter when `airspeed_m_s` is not a
/// multiple of it): the trim family a transition starts from.
pub fn trim_family(
    vehicle: &dyn Dynamics,
    airspeed_m_s: f64,
    gamma_rad: f64,
    ts: &TrimSettings,
) -> Vec<TrimPoint> {
    // a negative or non-finite airspeed ends the family in a `diverged` point
    let v = if airspeed_m_s.is_finite() && airspeed_m_s >= 0.0 {
        airspeed_m_s
    } else {
        f64::NAN
    };
    let mut speeds: Vec<f64> = (0..)
        .map(|i| i as f64 * CONTINUATION_STEP_M_S)
        .take_while(|s| *s < v - 1e-9)
        .collect();
    speeds.push(v);
    continue_from_hover(vehicle, &speeds, gamma_rad, ts).1
}

/// Trim at one airspeed and flight-path angle, reached by the grid's continuation
/// from hover ([`trim_family`]): the one way the CLI, the wheel and the simulator's
/// start find "the trim at (V, gamma)". Where the continuation converges the result
/// is the grid's spine point bit for bit. Where it loses the branch (a fold of the
/// trim family; the grid recovers such points from neighbouring flight-path angles),
/// a small multistart follows and the converged trim nearest the last one of the
/// family in angle of attack is returned. A non-finite or negative airspeed gives a
/// `diverged` status.
pub fn trim_from_hover(
    vehicle: &dyn Dynamics,
    airspeed_m_s: f64,
    gamma_rad: f64,
    ts: &TrimSettings,
) -> TrimPoint {
    let mut family = trim_family(vehicle, airspeed_m_s, gamma_rad, ts);
    let p = family.pop().unwrap_or_else(|| {
        solve_trim(
            vehicle,
            airspeed_m_s,
            gamma_rad,
            default_guess(vehicle, 0.0),
            ts,
        )
    });
    if p.converged() || !(airspeed_m_s.is_finite() && airspeed_m_s > 0.0) {
        return p;
    }
    let base = family
        .iter()
        .rev()
        .find(|q| q.converged() && !q.hover)
        .map(|q| q.guess())
        .unwrap_or_else(|| default_guess(vehicle, airspeed_m_s));
    let lim = vehicle.limits().throttle_v;
    let mut best: Option<TrimPoint> = None;
    for a_deg in [-15.0f64, -10.0, -5.0, 0.0, 5.0, 10.0, 20.0, 40.0] {
        for thr in [0.5 * (lim[0] + lim[1]), lim[1] - 0.5] {
            let mut g = base;
            g.0[0] = a_deg.to_radians();
            g.0[3] = thr;
            let q = solve_trim(vehicle, airspeed_m_s, gamma_rad, g, ts);
            let near = |t: &TrimPoint| (t.guess().0[0] - base.0[0]).abs();
            if q.converged() && best.as_ref().is_none_or(|b| near(&q) < near(b)) {
                best = Some(q);
            }
        }
    }
    best.unwrap_or(p)
}

/// Guesses (angle of attack, elevator) in deg that probe for trims on branches the
/// march cannot reach by continuation: the stalled high-incidence branch of steep
/// descents, and the negative-incidence branch of the flapped wings at speed (where
/// the flaps' lift is trimmed at -8..-32 deg; without the two negative probes the
/// default grids with flaps and with flaps and slats converged 96.9 % and 93.2 % of
/// their trimmable points, with them 99.7 % and 99.6 %: `tests/coverage.rs`).
///
/// Rule for sparser descending probes (issue 14, session 21: "fewer retries for points
/// beyond the envelope", coverage >= 99 %), written before it was run. Seen before:
/// session 18 measured probing only every 2nd point (with four fill passes, no rule
/// written) at 17.8 % fewer weighted evaluations and 52 converged points lost on the
/// eight default grids; this session, before the rule, the probe-only solves were 31 %
/// of the paper set's four grids' evaluations (94 755 of ~308 000, a dual counted as
/// one), and the probes' converged points lie 2..71 failures past the row's last trim.
/// The change: the descending probe-only points probe at every 2nd point of the row
/// (`j` even), cycling [`PROBES_DEG`] over the probed points (probe `(j / 2) % 5`), and
/// the fill passes run until a pass changes nothing (at most 64, instead of 4), so
/// that a branch a probe finds later is still spread back towards the march. Adopted if
/// (a) on the eight default grids (both model sets) at most 0.1 % of each grid's
/// converged points are lost, and for every airspeed the lowest and highest feasible
/// flight-path angle (the envelope's edges in the trim figure) are unchanged; (b) the
/// coverage test (>= 99 % in every configuration), the continuation, trim-findings and
/// transition-findings tests pass unchanged; (c) the weighted evaluations of the eight
/// grids (a dual counted as 2.6 values) fall by at least 10 %; (d) the criterion
/// median of `trim_grid_default_all_four` falls by at least 8 % (old and new
/// alternated, two runs each).
///
/// Measured (`examples/grid_cost.rs` with `PROBE_STRIDE=2 FILL_PASSES=64`, `MODELS` and
/// `DUMP`, session 21): **not adopted**, by (a). The weighted evaluations fall by 22.7 %
/// (1 467 410 -> 1 134 485; 9.2..23.3 % per paper grid, 19.1..33.7 % per validated
/// one), and the paper set's feasible points and envelope edges are unchanged, but
/// the converged points lost are 0 / 5 / 5 / 19 (paper: clean, flaps, slats, flaps and
/// slats; 0.178 % of the last) and 11 / 30 / 24 / 4 (validated; up to 0.311 %, 5 of
/// them feasible, 17 points gained elsewhere, some on other branches up to 5.8 scaled
/// units away), and one envelope edge moves on each of the validated clean and flaps
/// grids. (b)..(d) were not run. [`GridSettings::probe_stride`] and
/// [`GridSettings::fill_passes`] stay options, defaults unchanged, for a coarser and
/// faster envelope where a few narrow branches do not matter.
const PROBES_DEG: [(f64, f64); 5] = [
    (20.0, -15.0),
    (45.0, -15.0),
    (-20.0, -15.0),
    (30.0, 10.0),
    (-20.0, 10.0),
];

/// Solves row `i` (one airspeed) from its spine point.
fn solve_row(
    vehicle: &dyn Dynamics,
    settings: &GridSettings,
    spine: &Spine,
    i: usize,
) -> Vec<GridPoint> {
    let ng = settings.n_gamma();
    let ts = &TrimSettings {
        chord_residual: settings.row_chord_residual,
        polish: settings.row_polish && settings.trim.polish,
        ..settings.trim
    };
    let (j0, hover, spine_i) = (spine.j0, spine.hover, spine.points[i]);
    let v = settings.airspeed(i);
    let mut row: Vec<Option<TrimPoint>> = vec![None; ng];
    if v == 0.0 {
        for j in 0..ng {
            let mut p = hover;
            p.gamma_rad = settings.gamma(j).to_radians();
            row[j] = Some(p);
        }
    } else {
        row[j0] = Some(spine_i);
        for dir in [1isize, -1] {
            let mut prev = spine_i;
            // the Jacobian at `prev` (with `TrimJacobian::Broyden`, the next point's
            // start); the spine's is not kept
            let mut prev_jac: Option<ResidualJacobian> = None;
            // the converged point before `prev`, when the two are neighbours
            let mut before: Option<TrimPoint> = None;
            let mut failures = 0usize;
            let mut j = j0 as isize + dir;
            while j >= 0 && (j as usize) < ng {
                let g = settings.gamma(j as usize).to_radians();
                let mut guesses = vec![];
                // Rule for a quadratic predictor through the last three trims (issue 14),
                // written before it was run on the grids (seen before: along the
                // converged rows of the clean and flaps+slats paper grids, the secant's
                // largest scaled error in the unknowns has a median of 8.8e-5 / 9.8e-5,
                // a quadratic's 1.1e-5 / 1.8e-5, so Newton from it would more often
                // converge in one step): it is tried first where three converged
                // neighbours precede the point, the secant kept where two do, and
                // adopted if (a) on the four default grids of both model sets every
                // point converged before converges, every unknown within 1e-6 (rad,
                // rad/s / 1000, rad, V / 10), none converges only with it, and the
                // feasible points are the same; (b) the coverage, continuation,
                // trim-findings and transition-findings tests pass unchanged; (c) the
                // model evaluations of the eight grids, a dual evaluation counted as
                // 2.6 values (their cost ratio), fall by at least 5 %.
                //
                // Measured (`examples/grid_cost.rs`, session 18): **not adopted**, by (a)
                // and (c). The converged points' evaluations fall (4.14 -> 3.74 per point
                // on the clean paper grid), but 4..30 points per grid (135 of the
                // eight grids' ~80 000 converged) end on another trim of their (V,
                // gamma), up to 45 scaled units away (the three-point extrapolation
                // overshoots where a row's branch turns), one more slats point
                // converges and one validated flaps+slats point changes feasibility;
                // the weighted evaluations fall by 3.9 % (2.7..6.7 % per grid).
                //
                // Rule for fewer retries at the envelope's edge (issue 14, session 21:
                // "fewer retries for points beyond the envelope"), written before it
                // was run. Seen before (this session, the clean paper grid,
                // instrumented): where the march's first guess (the secant) fails
                // (780 points), the last trim converges 7 times in 780 tries for 11 743
                // evaluations (a dual counted as one), the spine point 10 in 761 for
                // 12 116, the default guess 87 in 761, the probe 39 in 381; the
                // validated clean grid alike (11 / 938, 16 / 899, 77, 33); and the fill
                // passes retry every point still failed from its converged neighbours,
                // the last trim among them. The change: (alpha) the last trim is not
                // tried where the secant was; (beta) nor the spine point there. Adopted
                // if (a) on the eight default grids every point converged before
                // converges, every unknown within 1e-6 (rad, rad/s / 1000, rad, V / 10),
                // and the feasible points are the same; (b) the weighted evaluations
                // of the eight grids (a dual counted as 2.6 values) fall by at least 5
                // %; (c) the criterion median of `trim_grid_default_all_four` is lower
                // than today's over four runs of each build, alternated; of (alpha) and
                // (beta), if both pass, the one with fewer weighted evaluations.
                //
                // Measured (`examples/grid_cost.rs`, session 21): **neither adopted**.
                // (alpha): no converged point lost, the feasible points the same, but
                // one flaps+slats point of each model set ends 0.017 scaled units from
                // its trim before (another root), against (a)'s 1e-6, and the weighted
                // evaluations fall by 1.87 % (1 467 410 -> 1 439 913; rule 5 %). (beta):
                // 3.92 % fewer (1 409 905), but a feasible paper flaps+slats point is
                // lost and the same point moves. (c) was not run.
                if prev.converged() {
                    // secant predictor along the march: extrapolate the last two trims
                    if let Some(b) = before {
                        let (p0, p1) = (b.guess().0, prev.guess().0);
                        let sec = TrimGuess(std::array::from_fn(|k| 2.0 * p1[k] - p0[k]));
                        if sec.0[1] > 0.0 && sec.0[3] > 0.0 {
                            guesses.push(sec);
                        }
                    }
                    guesses.push(prev.guess());
                }
                // past two failures in a row the march has left the trimmable
                // region: climbing, keep trying from the last trim (from the spine point
                // and the default guess when there is none); descending (where the last
                // trim did not come back on the four default grids) only probe.
                // Each point tries one probe of [`PROBES_DEG`], cycled along the row;
                // the fill passes below spread what a probe finds. These descending
                // probes are most of a grid's failed solves (clean paper grid: 3 710
                // probe-only points, 32 340 of its 85 160 evaluations, 8 of them
                // converging), but probing only every 2nd / 3rd / 5th point (measured in
                // session 18 on the eight default grids, no rule written: 17.8 / 23.9 /
                // 29.6 % fewer weighted evaluations) loses 52 / 208 / 1 005 converged
                // points: what the probes find is often narrow. Session 20 (with the rows'
                // chord steps), the probe-only solves of the four default grids: paper
                // set 14 107 solves, 94 785 evaluations (~27 % of the grids'), 30
                // converging in 4..18 iterations, the others out of range (11 626,
                // median 2 iterations) or singular (2 416, median 5, 90th percentile 13);
                // validated set 17 878 solves, 229 355 evaluations, 60 converging in
                // 4..45 iterations, 1 017 at the iteration limit (67 217 evaluations).
                let probe_only = failures >= 2 && dir < 0;
                let stride = settings.probe_stride;
                if probe_only && !(j as usize).is_multiple_of(stride) {
                    // not a probed point: left failed (the fill passes may reach it)
                    row[j as usize] = Some(TrimPoint {
                        gamma_rad: g,
                        status: TrimStatus::NotSearched,
                        iterations: 0,
                        evaluations: 0,
                        residual: f64::INFINITY,
                        ..prev
                    });
                    failures += 1;
                    j += dir;
                    continue;
                }
                if probe_only {
                    guesses.clear();
                } else if failures < 2 || guesses.is_empty() {
                    if spine_i.converged() {
                        guesses.push(spine_i.guess());
                    }
                    guesses.push(default_guess(vehicle, v));
                }
                let mut high = if prev.converged() {
                    prev.guess()
                } else {
                    default_guess(vehicle, v)
                };
                let (a_deg, de_deg) = PROBES_DEG[(j as usize / stride) % PROBES_DEG.len()];
                high.0[0] = a_deg.to_radians();
                high.0[2] = de_deg.to_radians();
                guesses.push(high);
                let (p, jac) = solve_with_retries(vehicle, v, g, &guesses, prev_jac, ts);
                if p.converged() {
                    before = (failures == 0 && prev.converged()).then_some(prev);
                    prev = p;
                    prev_jac = jac;
                    failures = 0;
                } else {
                    failures += 1;
                    before = None;
                    prev_jac = None;
                }
                row[j as usize] = Some(p);
                j += dir;
            }
        }
        // fill passes: retry failed points from converged neighbours in the row
        // (picks up branches the outward march entered from the far side)
        for _ in 0..settings.fill_passes {
            let mut changed = false;
            for j in 0..ng {
                if row[j].map(|p| p.converged()).unwrap_or(false) {
                    continue;
                }
                let nbrs: Vec<TrimGuess> = [j.wrapping_sub(1), j + 1]
                    .iter()
                    .filter(|&&k| k < ng)
                    .filter_map(|&k| row[k].filter(|p| p.converged()).map(|p| p.guess()))
                    .collect();
                if nbrs.is_empty() {
                    continue;
                }
                let g = settings.gamma(j).to_radians();
                let (p, _) = solve_with_retries(vehicle, v, g, &nbrs, None, ts);
                if p.converged() {
                    row[j] = Some(p);
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
    }
    row.into_iter()
        .map(|p| {
            let trim = p.unwrap_or(spine_i);
            GridPoint {
                trim,
                margins: Margins::at(vehicle, &trim),
            }
        })
        .collect()
}

/// The grid's worker pool, after the settings are validated and the cancel flag checked.
fn worker_pool(
    settings: &GridSettings,
    ctl: &RunControl<'_>,
) -> Result<rayon::ThreadPool, GridError> {
    settings.validate()?;
    let pool = tailsit_dynamics::parallel::pool(settings.threads)
        .map_err(|e| GridError::Threads(e.to_string()))?;
    if ctl.cancelled() {
        return Err(GridError::Cancelled);
    }
    Ok(pool)
}

/// Receives the rows of a streamed grid: `(row index, points)`.
pub type RowSink<'a> = dyn FnMut(usize, &[GridPoint]) -> Result<(), GridError> + 'a;

/// Rows solved in parallel per batch when streaming.
pub const STREAM_BATCH_ROWS: usize = 16;

impl TrimGrid {
    /// Solves the grid (see the module docs).
    pub fn solve(vehicle: &dyn Dynamics, settings: &GridSettings) -> Result<Self, GridError> {
        Self::solve_with_control(vehicle, settings, RunControl::default())
    }

    /// Solves the grid with progress reporting and cancellation, keeping it in memory.
    pub fn solve_with_control(
        vehicle: &dyn Dynamics,
        settings: &GridSettings,
        ctl: RunControl<'_>,
    ) -> Result<Self, GridError> {
        let mut points = Vec::with_capacity(settings.n_airspeed() * settings.n_gamma());
        Self::solve_streaming(vehicle, settings, ctl, usize::MAX, &mut |_, row| {
            points.extend_from_slice(row);
            Ok(())
        })?;
        Ok(TrimGrid {
            settings: *settings,
            points,
        })
    }

    /// Solves the grid and hands each row to `sink(i, row)` in airspeed order, holding
    /// at most `batch_rows` rows (solved in parallel) in memory at a time: memory stays
    /// bounded however fine the grid. Every row depends only on the spine, so the rows
    /// are bit-identical to [`TrimGrid::solve`]'s for any batch size and thread count.
    /// A sink error stops the run and is returned.
    pub fn solve_streaming(
        vehicle: &dyn Dynamics,
        settings: &GridSettings,
        ctl: RunControl<'_>,
        batch_rows: usize,
        sink: &mut RowSink<'_>,
    ) -> Result<(), GridError> {
        let pool = worker_pool(settings, &ctl)?;
        let nv = settings.n_airspeed();
        let spine = solve_spine(vehicle, settings);
        let done = AtomicUsize::new(0);
        let batch = batch_rows.clamp(1, nv.max(1));
        let mut start = 0;
        while start < nv {
            let end = (start + batch).min(nv);
            let rows: Vec<Option<Vec<GridPoint>>> = pool.install(|| {
                (start..end)
                    .into_par_iter()
                    .map(|i| {
                        if ctl.cancelled() {
                            return None;
                        }
                        let r = solve_row(vehicle, settings, &spine, i);
                        (ctl.progress)(done.fetch_add(1, Ordering::Relaxed) + 1);
                        Some(r)
                    })
                    .collect()
            });
            if ctl.cancelled() {
                return Err(GridError::Cancelled);
            }
            for (k, r) in rows.into_iter().enumerate() {
                let r = r.ok_or(GridError::Cancelled)?;
                sink(start + k, &r)?;
            }
            start = end;
        }
        Ok(())
    }

    /// Solves one grid per vehicle, all on one pool of `settings.threads` workers: the
    /// vehicles' spines in parallel (one task each), then every row of every vehicle
    /// as one parallel loop, so a core that finishes one vehicle's rows takes the next
    /// vehicle's instead of waiting. Each grid is bit for bit the one
    /// [`TrimGrid::solve`] gives (every row depends only on its own vehicle's spine).
    /// `ctl.progress` counts rows over all the vehicles; cancelling stops before the
    /// next row and returns [`GridError::Cancelled`].
    ///
    /// Rule for using it instead of a loop over [`TrimGrid::solve`] (issue 14, session
    /// 22; written before it was run): it replaces the serial loop over the four
    /// configurations in `tailsit reproduce` and in the four-grid benchmark if (a)
    /// every grid it returns is bit for bit the one `TrimGrid::solve` gives (a test)
    /// and (b) the four default grids on two threads take, as the median of 10 rounds
    /// alternating the two in one process (`examples/pool_rule.rs`), at least 2 % less
    /// wall time than the serial loop. Otherwise it stays available and the loop is
    /// kept.
    ///
    /// Measured (session 22): **not adopted**, by (b). (a) holds (the test
    /// `grids_of_several_vehicles_in_one_pool_are_each_vehicles_own_bit_for_bit`);
    /// the medians are 349.7 ms (318.2..523.3) for the loop against 364.3 ms
    /// (336.5..589.8) in one pool, +4.2 %: the spines' parallelism (~1.5 ms a grid)
    /// and the three fewer end-of-grid waits do not show above the machine's noise.
    pub fn solve_all(
        vehicles: &[&dyn Dynamics],
        settings: &GridSettings,
        ctl: RunControl<'_>,
    ) -> Result<Vec<Self>, GridError> {
        let pool = worker_pool(settings, &ctl)?;
        let nv = settings.n_airspeed();
        let spines: Vec<Spine> = pool.install(|| {
            vehicles
                .par_iter()
                .with_max_len(1)
                .map(|v| solve_spine(*v, settings))
                .collect()
        });
        if ctl.cancelled() {
            return Err(GridError::Cancelled);
        }
        let done = AtomicUsize::new(0);
        let rows: Vec<Option<Vec<GridPoint>>> = pool.install(|| {
            (0..vehicles.len() * nv)
                .into_par_iter()
                .map(|k| {
                    if ctl.cancelled() {
                        return None;
                    }
                    let (g, i) = (k / nv, k % nv);
                    let r = solve_row(vehicles[g], settings, &spines[g], i);
                    (ctl.progress)(done.fetch_add(1, Ordering::Relaxed) + 1);
                    Some(r)
                })
                .collect()
        });
        if ctl.cancelled() {
            return Err(GridError::Cancelled);
        }
        let ng = settings.n_gamma();
        let mut grids: Vec<Self> = (0..vehicles.len())
            .map(|_| TrimGrid {
                settings: *settings,
                points: Vec::with_capacity(nv * ng),
            })
            .collect();
        for (k, r) in rows.into_iter().enumerate() {
            grids[k / nv.max(1)]
                .points
                .extend(r.ok_or(GridError::Cancelled)?);
        }
        Ok(grids)
    }

    /// Point at row `i` (airspeed) and column `j` (gamma).
    pub fn at(&self, i: usize, j: usize) -> &GridPoint {
        &self.points[i * self.settings.n_gamma() + j]
    }

    /// Row `i` (one airspeed).
    pub fn row(&self, i: usize) -> &[GridPoint] {
        let ng = self.settings.n_gamma();
        &self.points[i * ng..(i + 1) * ng]
    }

    /// Envelope summary per airspeed.
    pub fn envelope(&self) -> Vec<EnvelopeRow> {
        let s = &self.settings;
        let j0 = level_column(s);
        (0..s.n_airspeed())
            .map(|i| envelope_row(s, j0, i, self.row(i)))
            .collect()
    }

    /// Zero-margin contour of a constraint as line segments in (airspeed m/s, gamma deg).
    pub fn constraint_line(&self, k: ConstraintKind) -> Vec<[(f64, f64); 2]> {
        self.contour(|p| constraint_value(p, k), 0.0)
    }

    /// Contour at `level` of a per-point value (NaN cells skipped), as segments in (V, gamma deg).
    pub fn contour(&self, value: impl Fn(&GridPoint) -> f64, level: f64) -> Vec<[(f64, f64); 2]> {
        let s = &self.settings;
        let mut segs = Vec::new();
        for i in 0..s.n_airspeed().saturating_sub(1) {
            contour_between_rows(s, i, self.row(i), self.row(i + 1), &value, level, &mut segs);
        }
        segs
    }
}

/// A constraint's margin at a converged point, NaN elsewhere (the contour input).
pub(crate) fn constraint_value(p: &GridPoint, k: ConstraintKind) -> f64 {
    if p.trim.converged() {
        p.margins.get(k)
    } else {
        f64::NAN
    }
}

/// The envelope summary of row `i`.
pub(crate) fn envelope_row(
    s: &GridSettings,
    j0: usize,
    i: usize,
    row: &[GridPoint],
) -> EnvelopeRow {
    let v = s.airspeed(i);
    let (mut gmin, mut gmax, mut dmax) = (f64::NAN, f64::NAN, f64::NAN);
    let mut lim = None;
    let mut conv = 0;
    for (j, p) in row.iter().enumerate() {
        conv += p.trim.converged() as usize;
        if p.feasible() {
            let g = s.gamma(j);
            if gmin.is_nan() {
                gmin = g;
                // the constraint that fails just below (or the tightest here)
                lim = Some(if j > 0 && row[j - 1].trim.converged() {
                    tightest_violated(&row[j - 1].margins)
                } else {
                    p.margins.limiting()
                });
            }
            gmax = g;
            let rate = if v == 0.0 {
                0.0
            } else {
                -v * g.to_radians().sin()
            };
            dmax = if dmax.is_nan() { rate } else { dmax.max(rate) };
        }
    }
    EnvelopeRow {
        airspeed_m_s: v,
        gamma_min_deg: gmin,
        gamma_max_deg: gmax,
        max_descent_rate_m_s: dmax,
        limiting_low: lim,
        level_feasible: row[j0].feasible(),
        converged: conv,
    }
}

/// Marching squares over the cells between rows `i` and `i + 1`.
pub(crate) fn contour_between_rows(
    s: &GridSettings,
    i: usize,
    lo: &[GridPoint],
    hi: &[GridPoint],
    value: &impl Fn(&GridPoint) -> f64,
    level: f64,
    segs: &mut Vec<[(f64, f64); 2]>,
) {
    let ng = lo.len().min(hi.len());
    for j in 0..ng.saturating_sub(1) {
        let c = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
        let f = [
            value(&lo[j]) - level,
            value(&hi[j]) - level,
            value(&hi[j + 1]) - level,
            value(&lo[j + 1]) - level,
        ];
        if f.iter().any(|x| !x.is_finite()) {
            continue;
        }
        let mut pts = Vec::with_capacity(4);
        for e in 0..4 {
            let (a, b) = (e, (e + 1) % 4);
            if (f[a] < 0.0) != (f[b] < 0.0) {
                let t = f[a] / (f[a] - f[b]);
                let (ia, ja) = c[a];
                let (ib, jb) = c[b];
                let vv = s.airspeed(ia) + t * (s.airspeed(ib) - s.airspeed(ia));
                let gg = s.gamma(ja) + t * (s.gamma(jb) - s.gamma(ja));
                pts.push((vv, gg));
            }
        }
        for k in (0..pts.len() / 2 * 2).step_by(2) {
            segs.push([pts[k], pts[k + 1]]);
        }
    }
}

fn tightest_violated(m: &Margins) -> ConstraintKind {
    let mut best = (m.limiting(), f64::INFINITY);
    for (k, v) in ConstraintKind::ALL.iter().zip(&m.values) {
        if k.bounds_feasibility() && *v < 0.0 && *v < best.1 {
            best = (*k, *v);
        }
    }
    best.0
}

fn solve_with_retries(
    vehicle: &dyn Dynamics,
    v: f64,
    g: f64,
    guesses: &[TrimGuess],
    jacobian: Option<ResidualJacobian>,
    ts: &TrimSettings,
) -> (TrimPoint, Option<ResidualJacobian>) {
    let mut first = None;
    for gs in guesses {
        let (p, j) = solve_trim_from(vehicle, v, g, *gs, jacobian, ts);
        if p.converged() {
            return (p, j);
        }
        first.get_or_insert(p);
    }
    match first {
        Some(p) => (p, None),
        None => (
            solve_trim(vehicle, v, g, default_guess(vehicle, v), ts),
            None,
        ),
    }
}
