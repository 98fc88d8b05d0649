//! The optimal transition problem and its transcription.
//!
//! **Optimal control problem** (Section V of the paper). States
//! `x = (U, W, theta, Q, X, H, omega)`, controls `u = (delta_e, delta_thr)`. The
//! objective (11) penalises control *rates*, so the controls are made states
//! driven by their rates `r = (d delta_e/dt, d delta_thr/dt)`, piecewise constant
//! over each shooting interval: the controls are then exactly piecewise linear and
//! the rate terms of (11) are integrated exactly:
//!
//! `J = w1 t_f + w2 int (H - H0)^2 dt + int (w3 r_e^2 + w4 r_thr^2) dt` (rates in rad/s, V/s),
//!
//! with free final time. Boundary conditions come from trim: the start is a trim
//! (hover or level flight at the target speed; fixed), and the end must be a trim
//! at the other end: `U' = W' = Q' = omega' = 0`, `Q = 0`, and either airspeed =
//! target with zero rate of climb (outbound) or `U = W = 0` (inbound). Path
//! constraints (Table 2) at every node: immersed main-wing angle of attack within
//! the configuration's stall angles (Table 1), effective horizontal-tail angle of
//! attack within +-15 deg, rate of climb >= 0, pitch within -10..+100 deg,
//! throttle within 4..9.5 V and the elevator within its limits (the last three as
//! variable bounds).
//!
//! **Transcription: direct multiple shooting with RK4 sub-steps.** We chose
//! shooting over collocation because the model is only C1 (table lookups), which
//! suits an integrator better than high-order collocation polynomials; because the
//! same RK4 that the simulator uses then defines the transcription, so the replay
//! check (feeding the optimal controls to the simulator) agrees to integration
//! error; and because the NLP stays small (nine values per node) with a
//! block-diagonal Lagrangian Hessian that the partitioned BFGS of [`crate::sqp`]
//! exploits. The `(H - H0)^2` integral uses the trapezoidal rule on the nodes.
//!
//! **Variables** (scaled to order one): per node `k = 0..N-1` the augmented state
//! `y_k = (x_k, u_k)` and the rates `r_k`; the last node `y_N`; then `t_f`.
//! **Derivatives**, exact, no finite differences: each shooting interval, each path
//! and final-trim row is written once, generic over the model's scalar
//! ([`tailsit_dynamics::ModelScalar`]); evaluated in first-order dual numbers seeded on
//! the interval's own `y_k`, `r_k` and `t_f` it gives the Jacobian's blocks (through
//! every RK4 stage), and the element Lagrangian in second-order duals gives the SQP's
//! element Hessians ([`crate::nlp::Nlp::element_hessian`]). The objective gradient is
//! analytic.
use crate::nlp::Nlp;
use serde::{Deserialize, Serialize};
use tailsit_aero::real::{gradient, gradient_hessian};
use tailsit_dynamics::integrate::{step_generic_from, Rk4};
use tailsit_dynamics::Dynamics;
use tailsit_dynamics::{Dual1, Dual2, ModelScalar};
use tailsit_trim::grid::trim_family;
use tailsit_trim::solver::TrimSettings;
use tailsit_trim::{ConstraintKind, Margins, TrimPoint};

/// Transition direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    /// Hover to level flight.
    Outbound,
    /// Level flight to hover.
    Inbound,
}

impl std::str::FromStr for Direction {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "outbound" => Ok(Direction::Outbound),
            "inbound" => Ok(Direction::Inbound),
            o => Err(format!(
                "unknown direction '{o}' (expected outbound or inbound)"
            )),
        }
    }
}

/// Weights `(w1, w2, w3, w4)` of the objective (11).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Weights(pub [f64; 4]);

impl Weights {
    /// The paper's "fastest" set, w = (1, 0, 1e-3, 1e-7).
    pub const FASTEST: Weights = Weights([1.0, 0.0, 1e-3, 1e-7]);
    /// The paper's "flat" set, w = (0.1, 1, 0.1, 1e-5).
    pub const FLAT: Weights = Weights([0.1, 1.0, 0.1, 1e-5]);
}

impl std::str::FromStr for Weights {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "fastest" => Ok(Weights::FASTEST),
            "flat" => Ok(Weights::FLAT),
            _ => {
                let v: Result<Vec<f64>, _> =
                    s.split(',').map(|x| x.trim().parse::<f64>()).collect();
                match v {
                    Ok(v) if v.len() == 4 && v.iter().all(|x| x.is_finite() && *x >= 0.0) && v[0] > 0.0 => Ok(Weights([v[0], v[1], v[2], v[3]])),
                    _ => Err(format!("weights '{s}': expected fastest, flat or four non-negative numbers W1,W2,W3,W4 with W1 > 0")),
                }
            }
        }
    }
}

/// Transition settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TransitionSettings {
    /// Direction (default outbound).
    pub direction: Direction,
    /// Forward-flight speed at the forward end, m/s (default 16).
    pub speed_m_s: f64,
    /// Weights (default fastest).
    pub weights: Weights,
    /// Shooting intervals N (default 80: doubling to 160 changes the fastest outbound t_f by 0.9 %).
    pub nodes: usize,
    /// RK4 sub-steps per interval (default 2).
    pub substeps: usize,
    /// Initial guess of the final time, s (default 5).
    pub t_f_guess_s: f64,
    /// Bounds on the final time, s (default 0.5..40).
    pub t_f_bounds_s: [f64; 2],
}

impl Default for TransitionSettings {
    fn default() -> Self {
        TransitionSettings {
            direction: Direction::Outbound,
            speed_m_s: 16.0,
            weights: Weights::FASTEST,
            nodes: 80,
            substeps: 2,
            t_f_guess_s: 5.0,
            t_f_bounds_s: [0.5, 40.0],
        }
    }
}

impl TransitionSettings {
    /// Checks the settings: speed within the metamodel's range (2..24 m/s), 4..400
    /// nodes, 1..20 sub-steps, positive increasing final-time bounds containing the
    /// guess, `w1 > 0` and `w2..w4 >= 0`.
    pub fn validate(&self) -> Result<(), TransitionError> {
        let s = self;
        if !(s.speed_m_s.is_finite() && s.speed_m_s >= 2.0 && s.speed_m_s <= 24.0) {
            return Err(TransitionError::Settings(format!(
                "speed {} m/s must be within 2..24 m/s (the metamodel's range)",
                s.speed_m_s
            )));
        }
        if !(4..=400).contains(&s.nodes) || !(1..=20).contains(&s.substeps) {
            return Err(TransitionError::Settings(format!(
                "nodes {} must be 4..400 and substeps {} 1..20",
                s.nodes, s.substeps
            )));
        }
        if !(s.t_f_bounds_s[0] > 0.0
            && s.t_f_bounds_s[1] > s.t_f_bounds_s[0]
            && (s.t_f_bounds_s[0]..=s.t_f_bounds_s[1]).contains(&s.t_f_guess_s))
        {
            return Err(TransitionError::Settings(format!(
                "final-time bounds {:?} must be increasing, positive and contain the guess {}",
                s.t_f_bounds_s, s.t_f_guess_s
            )));
        }
        if s.weights.0.iter().any(|w| !w.is_finite() || *w < 0.0) || s.weights.0[0] <= 0.0 {
            return Err(TransitionError::Settings(format!(
                "weights {:?}: need w1 > 0 and w2..w4 >= 0",
                s.weights.0
            )));
        }
        Ok(())
    }
}

/// Errors building the problem.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TransitionError {
    /// Bad settings.
    #[error("{0}")]
    Settings(String),
    /// A boundary trim could not be found.
    #[error("no trim at {what} ({})", status.name())]
    NoTrim {
        /// Which trim (hover, or level flight at the forward speed).
        what: String,
        /// The trim solver's status there.
        status: tailsit_trim::TrimStatus,
    },
    /// A boundary trim violates a constraint of Table 2 that the NLP imposes (a path
    /// constraint or a variable bound): the transition cannot start (or end) there,
    /// whatever the solver does in between.
    #[error(
        "{what} violates the {constraint} limit by {:.3} {unit} (Table 2): no feasible transition starts or ends there",
        -margin
    )]
    InfeasibleBoundary {
        /// Which trim (hover, or level flight at the forward speed).
        what: String,
        /// The violated constraint (`tailsit_trim::ConstraintKind::name`:
        /// `immersed_wing_stall`, `tail_stall`, `pitch`, `elevator`, `full_throttle` or
        /// `min_throttle`).
        constraint: &'static str,
        /// Its margin (negative), in `unit`.
        margin: f64,
        /// The margin's unit (`deg` or `V`).
        unit: &'static str,
    },
}

#[cfg(test)]
mod error_tests {
    #[test]
    fn errors_are_send_sync() {
        fn f<T: Send + Sync + std::error::Error>() {}
        f::<super::TransitionError>();
        f::<tailsit_trim::GridError>();
    }
}

const NY: usize = 9; // augmented state (x, u)
const NR: usize = 2; // control rates
const NB: usize = NY + NR; // variables per node (except the last)
const NPATH: usize = 5; // path inequalities per node
const NFINAL: usize = 7; // final-trim equalities
const SY: [f64; NY] = [10.0, 10.0, 1.0, 1.0, 50.0, 10.0, 500.0, 0.3, 5.0];
const SR: [f64; NR] = [1.0, 10.0];
const ST: f64 = 5.0;

/// The limits of Table 2 the NLP imposes at every node (path constraints and variable
/// bounds), in the order [`TransitionNlp::new`] checks them at the boundary trims: the
/// first one a boundary trim violates is reported as
/// [`TransitionError::InfeasibleBoundary`].
pub const BOUNDARY_LIMITS: [ConstraintKind; 6] = [
    ConstraintKind::ImmersedWingStall,
    ConstraintKind::TailStall,
    ConstraintKind::Pitch,
    ConstraintKind::Elevator,
    ConstraintKind::FullThrottle,
    ConstraintKind::MinThrottle,
];

/// The transcribed transition NLP (see the module docs).
#[derive(Debug, Clone)]
pub struct TransitionNlp {
    vehicle: std::sync::Arc<dyn Dynamics>,
    /// Settings.
    pub settings: TransitionSettings,
    start: [f64; NY],
    guess: Vec<f64>,
    /// Trim at the start.
    pub start_trim: TrimPoint,
    /// Trim at the end (used for the guess; the end condition is a trim constraint).
    pub end_trim: TrimPoint,
    stall: (f64, f64),
    tail: (f64, f64),
    min_climb: f64,
}

impl TransitionNlp {
    /// Builds the NLP: boundary trims and the initial guess from the trim manifold
    /// (level trims interpolated along a linear speed schedule).
    pub fn new<M: Dynamics + Clone + 'static>(
        vehicle: &M,
        settings: TransitionSettings,
    ) -> Result<Self, TransitionError> {
        settings.validate()?;
        let s = &settings;
        let manifold = trim_family(vehicle, s.speed_m_s, 0.0, &TrimSettings::default());
        let hover = manifold[0];
        let level = *manifold.last().expect("non-empty");
        for (p, what) in [
            (hover, "hover".to_string()),
            (level, format!("level flight at {} m/s", s.speed_m_s)),
        ] {
            if !p.converged() {
                return Err(TransitionError::NoTrim {
                    what,
                    status: p.status,
                });
            }
            // every limit the NLP imposes at the nodes: the angle-of-attack path
            // constraints, and the pitch, elevator and throttle bounds (a start
            // outside a bound cannot be node 0: the SQP would only find its violation
            // stuck, as it did at 0.11 rad for the flapped level trim at -16 deg pitch)
            let m = Margins::at(vehicle, &p);
            for k in BOUNDARY_LIMITS {
                let margin = m.get(k);
                if margin < 0.0 {
                    return Err(TransitionError::InfeasibleBoundary {
                        what,
                        constraint: k.name(),
                        margin,
                        unit: if k.unit() == "v" { "V" } else { k.unit() },
                    });
                }
            }
        }
        let (start_trim, end_trim) = match s.direction {
            Direction::Outbound => (hover, level),
            Direction::Inbound => (level, hover),
        };
        let y_of = |p: &TrimPoint, x_m: f64| -> [f64; NY] {
            let x = p.state;
            [
                x.u_m_s(),
                x.w_m_s(),
                x.theta_rad(),
                0.0,
                x_m,
                0.0,
                x.omega_rad_s(),
                p.control.elevator_rad(),
                p.control.throttle_v(),
            ]
        };
        let start = y_of(&start_trim, 0.0);
        // initial guess: speed linear in time along the manifold
        let n = s.nodes;
        let tf = s.t_f_guess_s;
        let conv: Vec<&TrimPoint> = manifold.iter().filter(|p| p.converged()).collect();
        let at_speed = |v: f64| -> [f64; NY] {
            let i = conv
                .partition_point(|p| p.airspeed_m_s < v)
                .min(conv.len() - 1);
            let (a, b) = (conv[i.saturating_sub(1)], conv[i]);
            let t = if b.airspeed_m_s > a.airspeed_m_s {
                ((v - a.airspeed_m_s) / (b.airspeed_m_s - a.airspeed_m_s)).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let (ya, yb) = (y_of(a, 0.0), y_of(b, 0.0));
            // hover has alpha meaningless: take its theta, and U = W = 0 consistently
            let mut y = [0.0; NY];
            for k in 0..NY {
                y[k] = ya[k] + t * (yb[k] - ya[k]);
            }
            y
        };
        let mut nodes_y = Vec::with_capacity(n + 1);
        let mut xpos = 0.0;
        for k in 0..=n {
            let frac = k as f64 / n as f64;
            let v = match s.direction {
                Direction::Outbound => frac * s.speed_m_s,
                Direction::Inbound => (1.0 - frac) * s.speed_m_s,
            };
            let mut y = at_speed(v);
            if k > 0 {
                xpos += v * tf / n as f64;
            }
            y[4] = xpos;
            y[5] = 0.0;
            nodes_y.push(y);
        }
        nodes_y[0] = start;
        let h = tf / n as f64;
        for k in 0..=n {
            let th_next = nodes_y[(k + 1).min(n)][2];
            let th_prev = nodes_y[k.saturating_sub(1)][2];
            let span = if k == 0 || k == n { h } else { 2.0 * h };
            if k > 0 {
                nodes_y[k][3] = (th_next - th_prev) / span;
            }
        }
        nodes_y[n][3] = 0.0;
        let mut guess = vec![0.0; n * NB + NY + 1];
        for k in 0..=n {
            for i in 0..NY {
                guess[k * NB + i] = nodes_y[k][i] / SY[i];
            }
            if k < n {
                for j in 0..NR {
                    guess[k * NB + NY + j] =
                        (nodes_y[k + 1][7 + j] - nodes_y[k][7 + j]) / h / SR[j];
                }
            }
        }
        guess[n * NB + NY] = tf / ST;
        let lim = vehicle.limits();
        Ok(TransitionNlp {
            vehicle: std::sync::Arc::new(vehicle.clone()),
            settings,
            start,
            guess,
            start_trim,
            end_trim,
            stall: lim.wing_stall_rad,
            tail: (
                lim.tail_alpha_deg[0].to_radians(),
                lim.tail_alpha_deg[1].to_radians(),
            ),
            min_climb: lim.min_climb_rate_m_s,
        })
    }

    /// Replaces the initial guess by another solution of the same size (a warm start,
    /// e.g. the fastest transition as the start for a flatter one).
    pub fn with_initial_guess(mut self, z: Vec<f64>) -> Result<Self, TransitionError> {
        if z.len() != self.guess.len() || z.iter().any(|v| !v.is_finite()) {
            return Err(TransitionError::Settings(format!(
                "warm start has {} values, need {} finite ones",
                z.len(),
                self.guess.len()
            )));
        }
        self.guess = z;
        Ok(self)
    }

    /// The solution `z` of `coarse` (the same problem on another mesh) carried onto this
    /// NLP's mesh, as a warm start ([`TransitionNlp::with_initial_guess`]): each node's
    /// state and controls those of `coarse`'s shooting trajectory at the node's time
    /// (integrated by [`TransitionNlp::shoot`] from the coarse node before it with that
    /// interval's rates: the controls stay `coarse`'s piecewise-linear ones), the rates
    /// the controls' differences over this mesh's intervals (so every rate lies between
    /// two of `coarse`'s), `t_f` kept, the first node this NLP's start trim exactly and
    /// the last `coarse`'s last. Where that integration leaves finite numbers the node is
    /// the linear interpolation of the coarse nodes around it. An error when `z` does not
    /// fit `coarse` or the two NLPs differ in direction, speed or weights.
    ///
    /// **Rule for resampling along the coarse trajectory** (issue 15, session 27; written
    /// after one diagnostic and before the variant was implemented or run on any case).
    /// The diagnostic (`REFINE_FROM=1.4 examples/transition inbound flaps+slats flat 80`):
    /// the coarse optimum from the 7 s start (J 1.13604, t_f 7.81 s, violation 4e-13) carried
    /// onto 80 intervals by the linear interpolation above has a largest equality
    /// violation of 1.85 (scaled; a defect at interval ~59) and the refinement's first
    /// step jumps to J 14.07, after which the SQP ends at J 1.50610, t_f 12.95 s, while
    /// the SQP started at IPOPT's 80-node optimum (J 1.23159, t_f 7.99 s) stays at
    /// t_f 8.0 s (1.23158 with the exact element Hessians, 1.20533 with the objective's).
    /// Linear interpolation of the states is not a trajectory of the dynamics (the hover
    /// is unstable and the pitch rate changes sign within a coarse interval). The
    /// variant: each fine node's state is the coarse shooting trajectory's at that time
    /// (`shoot` from the coarse node before it, with that interval's rates, over the
    /// time since it: the controls stay the coarse piecewise-linear ones exactly), the
    /// rates as above. It replaces the linear interpolation if, on the five paper cases
    /// (fastest outbound and inbound, clean; flat inbound clean, slats, flaps and slats)
    /// at 80 nodes: (a) the resampled guess of the coarse best has a lower largest
    /// equality violation than the linear one on every case (the mechanism); (b) no
    /// objective of the default multi-start is higher than today's by more than 1e-4
    /// relative (today 1.74532, 2.32096, 6.49284, 1.45690, 1.47629); (c) the summed wall
    /// time of the five default solves (two cores, two rounds alternated with today's) is
    /// at most 1.25 x today's. Otherwise the linear interpolation stays. (At 24 nodes the
    /// default solve has no refinement: nothing changes there.)
    ///
    /// Measured (two cores, `examples/transition.rs`, the old and new builds alternated,
    /// two rounds): **adopted.** (a) the largest equality violation of the resampled
    /// coarse best, linear against along the trajectory: outbound 0.339 -> 0.036, fastest
    /// inbound 0.614 -> 0.096, clean flat 3.81 -> 1.10, slats flat 1.44 -> 0.54, flaps
    /// and slats flat 1.85 -> 0.16 (what remains is the coarse mesh's own RK4 error; the
    /// largest path-inequality violation grows, 0.0003..0.047 -> 0.0018..0.95, because
    /// the coarse optimum meets its path constraints only at its own nodes). (b) the
    /// default multi-start's objectives 1.74532, 2.32096, 6.49284, 1.45329 (lower: the
    /// refinement now ends optimal at 1.453287 where it ended in a line-search failure,
    /// and beats the fine start's 1.45690), 1.47629. (c) summed wall 24.13 / 22.75 s
    /// before against 27.68 / 27.25 s: 1.17 x (the clean flat refinement takes 103
    /// iterations to a higher local optimum, 8.008, where it took 43 to 6.493, and the
    /// fine start stays the best there).
    /// Checked afterwards on the `validated` model set's five cases (held out, one round
    /// each, two cores; it does not change the rule's verdict): outbound 1.83590 and slats
    /// flat 26.93830 the same, but three reported optima higher: fastest inbound 2.32431
    /// against 2.32000 (+0.19 %), clean flat 39.48714 against 37.71840 (+4.7 %), flaps
    /// and slats flat 1.63823 against 1.63153 (+0.41 %): a warm start closer to a
    /// trajectory of the dynamics is not closer to the better local optimum, whose basin
    /// the coarse optimum often lies outside (it meets its path constraints only at its
    /// nodes: the flaps and slats flat coarse optimum, carried along its trajectory,
    /// exceeds the tail's upper stall limit at fine node 62 by 0.95, scaled).
    pub fn resampled_guess(
        &self,
        coarse: &TransitionNlp,
        z: &[f64],
    ) -> Result<Vec<f64>, TransitionError> {
        let (a, b) = (&self.settings, &coarse.settings);
        if a.direction != b.direction || a.speed_m_s != b.speed_m_s || a.weights != b.weights {
            return Err(TransitionError::Settings(
                "a resampled guess needs the same direction, speed and weights".into(),
            ));
        }
        if z.len() != coarse.guess.len() || z.iter().any(|v| !v.is_finite()) {
            return Err(TransitionError::Settings(format!(
                "the coarse solution has {} values, need {} finite ones",
                z.len(),
                coarse.guess.len()
            )));
        }
        let (n, m) = (self.n_nodes(), coarse.n_nodes());
        let tf = coarse.t_f(z);
        let ys: Vec<[f64; NY]> = (0..=n)
            .map(|k| {
                if k == 0 {
                    self.start
                } else if k == n {
                    coarse.node(z, m)
                } else {
                    // the coarse interval the node's time falls in, and the time into it
                    coarse.along(z, k as f64 * m as f64 / n as f64)
                }
            })
            .collect();
        Ok(self.variables_from_nodes(&ys, tf))
    }

    /// The solution `z` of this NLP re-timed onto the same mesh (a warm start): the new
    /// final time `t_f_new_s`, and node `k` at new time `t_k` taking the solution at
    /// its time `map(t_k)` (along its shooting trajectory, as
    /// [`TransitionNlp::resampled_guess`]); a time before 0 takes the start, one after
    /// the final time the last node (both trims). Node 0 is always the start.
    pub fn retimed_guess(
        &self,
        z: &[f64],
        t_f_new_s: f64,
        map: impl Fn(f64) -> f64,
    ) -> Result<Vec<f64>, TransitionError> {
        if z.len() != self.guess.len() || z.iter().any(|v| !v.is_finite()) {
            return Err(TransitionError::Settings(format!(
                "the solution has {} values, need {} finite ones",
                z.len(),
                self.guess.len()
            )));
        }
        if !(t_f_new_s.is_finite() && t_f_new_s > 0.0) {
            return Err(TransitionError::Settings(format!(
                "a re-timed guess needs a positive final time, got {t_f_new_s}"
            )));
        }
        let n = self.n_nodes();
        let tf = self.t_f(z);
        let h0 = tf / n as f64;
        let ys: Vec<[f64; NY]> = (0..=n)
            .map(|k| {
                let tau = map(k as f64 * t_f_new_s / n as f64);
                if k == 0 || !(tau > 0.0) {
                    self.start
                } else if tau >= tf {
                    self.node(z, n)
                } else {
                    self.along(z, tau / h0)
                }
            })
            .collect();
        Ok(self.variables_from_nodes(&ys, t_f_new_s))
    }

    /// The solution `z` at `s` intervals from the start (`s` in `[0, N]`): node
    /// `floor(s)` shot along its interval's rates for the fraction `s - floor(s)` of the
    /// interval (the nodes' linear interpolation where that trajectory leaves the
    /// model's numbers, so that a warm start is always finite).
    fn along(&self, z: &[f64], s: f64) -> [f64; NY] {
        let m = self.n_nodes();
        let j = (s.floor() as usize).min(m - 1);
        let t = s - j as f64;
        if t == 0.0 {
            return self.node(z, j);
        }
        let (y0, y1) = (self.node(z, j), self.node(z, j + 1));
        let y = self.shoot(&y0, &self.rates(z, j), t * (self.t_f(z) / m as f64));
        if y.iter().all(|v| v.is_finite()) {
            y
        } else {
            std::array::from_fn(|i| y0[i] + t * (y1[i] - y0[i]))
        }
    }

    /// This NLP's variables from node values `ys` (one per node) and the final time:
    /// each interval's control rates those that join its nodes' controls.
    fn variables_from_nodes(&self, ys: &[[f64; NY]], tf: f64) -> Vec<f64> {
        let n = self.n_nodes();
        let h = tf / n as f64;
        let mut out = vec![0.0; self.guess.len()];
        for (k, y) in ys.iter().enumerate() {
            for i in 0..NY {
                out[k * NB + i] = y[i] / SY[i];
            }
            if k < n {
                for j in 0..NR {
                    out[k * NB + NY + j] = (ys[k + 1][7 + j] - y[7 + j]) / h / SR[j];
                }
            }
        }
        out[self.i_tf()] = tf / ST;
        out
    }

    fn n_nodes(&self) -> usize {
        self.settings.nodes
    }
    fn i_tf(&self) -> usize {
        self.n_nodes() * NB + NY
    }
    /// Physical augmented state of node `k` from the variables.
    pub fn node(&self, z: &[f64], k: usize) -> [f64; NY] {
        let mut y = [0.0; NY];
        for i in 0..NY {
            y[i] = z[k * NB + i] * SY[i];
        }
        y
    }
    /// Physical control rates of interval `k`.
    pub fn rates(&self, z: &[f64], k: usize) -> [f64; NR] {
        [z[k * NB + NY] * SR[0], z[k * NB + NY + 1] * SR[1]]
    }
    /// Final time, s.
    pub fn t_f(&self, z: &[f64]) -> f64 {
        z[self.i_tf()] * ST
    }

    /// Element `e`'s exact Hessian of `sigma f_e + lambda . c_e - mu . g_e` over its
    /// variables (see [`crate::nlp::Nlp::elements`]).
    fn element_hessian_scaled(
        &self,
        z: &[f64],
        e: usize,
        sigma: f64,
        lambda: &[f64],
        mu: &[f64],
    ) -> nalgebra::DMatrix<f64> {
        let mut m = self.element_block(
            e,
            &self.element_lagrangian_generic::<Dual2>(z, e, sigma, lambda, mu),
        );
        self.add_altitude_curvature(z, e, sigma, &mut m);
        m
    }

    /// The Hessian carried by `l` (seeded by [`TransitionNlp::seeded`] at node `e`) over
    /// element `e`'s variables.
    //
    // Rule for second-order duals over ten directions (issue 15, session 38; written
    // before it is built or measured). Seen before: the element Hessians are the
    // largest share of a single start's time after the QP (41 % of the clean fastest
    // outbound before session 37's per-node evaluation, which took 10 % of them off);
    // an element's Lagrangian is carried in num-dual's second-order duals over twelve
    // directions (nine augmented states, two rates, t_f), 1 256 bytes a number, and
    // num-dual's arithmetic on the Hessian part is entry by entry (each entry from the
    // same entries, gradient components and real parts of its operands). Two of the
    // twelve, X and H, enter neither the model (the build-up reads U, W, Q, omega and
    // the controls, the equations of motion U, W, theta, Q) nor a path or final row:
    // the interval map passes them on with unit slope and no curvature, and only the
    // objective's w2 dH^2 term (with its t_f factor) curves in H. The change: `Dual2`
    // carries ten directions (every element variable but X and H); the element Hessian's
    // X and H rows and columns are zero but for H's entries with itself and with t_f,
    // which come from the objective's share evaluated in a two-direction second-order
    // dual (H, t_f), through the same expression, so the same arithmetic entry for entry.
    // Every number is then the same, bit for bit (but the sign of a zero). Adopted if
    // (1) every element Hessian of the five paper cases (outbound clean fastest, inbound
    // clean fastest, inbound flat clean, slats, flaps+slats) at 80 nodes at their
    // initial guesses and at a perturbed point, with random multipliers, equals today's
    // bit for bit up to the sign of zeros (today's dumped before the change), the five
    // cases from one start on one thread end with today's iterations and objectives
    // (25 / 103 / 81 / 166 / 93; 1.74910, 2.33297, 7.90553, 1.72418, 1.96580) and the
    // workspace's tests pass (the dynamics' tests seeding twelve second-order directions
    // seed ten); (2) the five single-start cases on one thread, the old and new builds
    // alternated over three rounds: the new build's median summed Hessian time at least
    // 10 % below the old's and its median summed wall time lower; (3) the README's test
    // command (`scripts/test-all.sh`) passes.
    //
    // Measured (session 38): **adopted**: (3) passed (the fresh-clone CI on 3f90a3c,
    // 1 318 s). (1)
    // `examples/hessian_bits.rs`, old and new builds: the same hash of every entry of
    // the 810 element Hessians (23 240 entries a case) in each of the five cases; the
    // five cases' iterations, objectives, violations and KKT measures as before (25 /
    // 103 / 81 / 166 / 93; 1.74910, 2.33297, 7.90553, 1.72418, 1.96580); the dynamics'
    // and transition's tests pass, and a test checks the X and H rows against
    // differences of the first-order gradient
    // (`position_and_altitude_curvature_match_the_first_order_gradient`, which fails
    // without `add_altitude_curvature`). (2) three alternated rounds, summed over the
    // five cases, old / new: Hessian time 4.628 / 4.199 / 5.398 s against 4.044 / 4.009
    // / 4.063 s (median -12.6 %), wall 12.53 / 11.69 / 14.41 s against 11.94 / 11.48 /
    // 12.40 s (median -4.7 %).
    fn element_block(&self, e: usize, l: &Dual2) -> nalgebra::DMatrix<f64> {
        let (_, h) = gradient_hessian(l);
        let ne = if e < self.n_nodes() { NB + 1 } else { NY + 1 };
        nalgebra::DMatrix::from_fn(ne, ne, |a, b| match (DIR2[a], DIR2[b]) {
            (Some(i), Some(j)) => h[(i, j)],
            // X and H: no curvature through the model (`add_altitude_curvature`)
            _ => 0.0,
        })
    }

    /// Adds to element `e`'s Hessian `m` (from [`TransitionNlp::element_block`]) the
    /// entries [`Dual2`] does not carry: the altitude's with itself and with `t_f`,
    /// those of the objective's `w2 dH^2` term (times `sigma`, as in the element
    /// Lagrangian), from the objective's share in a two-direction second-order dual
    /// (H, t_f) through the same expression, so the same arithmetic entry for entry.
    /// Neither the interval map, nor a path or final row, curves in X or H (the model
    /// reads neither).
    fn add_altitude_curvature(
        &self,
        z: &[f64],
        e: usize,
        sigma: f64,
        m: &mut nalgebra::DMatrix<f64>,
    ) {
        type D = tailsit_aero::real::Dual2SVec64<2>;
        let n = self.n_nodes();
        let t = if e < n { NB } else { NY }; // t_f's place among the element's variables
        let (y, r, tf) = self.seeded_by(z, e, n, |v, place| match place {
            5 => D::from_re(v).derivative(0),
            p if p == t => D::from_re(v).derivative(1),
            _ => D::from_re(v),
        });
        let mut l = self.element_objective_generic(e, &y, &r, tf);
        if sigma != 1.0 {
            l *= sigma;
        }
        let (_, h) = gradient_hessian(&l);
        m[(5, 5)] = h[(0, 0)];
        m[(5, t)] = h[(0, 1)];
        m[(t, 5)] = h[(1, 0)];
    }

    /// The sparsity of the Hessian of the Lagrangian, lower triangle (`row >= col`),
    /// as IPOPT's interface expects it: the union of the element blocks (each shooting
    /// interval's variables with `t_f`).
    pub fn hessian_structure(&self) -> Vec<(usize, usize)> {
        let mut s: Vec<(usize, usize)> = self
            .elements()
            .iter()
            .flat_map(|(vars, _)| {
                let v = vars.clone();
                (0..v.len()).flat_map(move |a| {
                    let v = v.clone();
                    (0..=a).map(move |b| (v[a].max(v[b]), v[a].min(v[b])))
                })
            })
            .collect();
        s.sort_unstable();
        s.dedup();
        s
    }

    /// The exact Hessian of IPOPT's Lagrangian `obj_factor f + sum_i lambda_i g_i`
    /// at `z`, with the constraints ordered as [`crate::nlp::Nlp::constraints`] gives
    /// them (the `m_eq` equalities, then the `m_ineq` inequalities `g >= 0`): values on
    /// [`TransitionNlp::hessian_structure`], written into `out`. From second-order dual
    /// numbers through the RK4 sub-steps, element by element (in parallel).
    pub fn hessian_values(&self, z: &[f64], obj_factor: f64, lambda: &[f64], out: &mut [f64]) {
        use rayon::prelude::*;
        let me = self.m_eq();
        let (eq, ineq) = lambda.split_at(me);
        // the element Lagrangian subtracts mu . g: IPOPT's + lambda_i g_i is mu = -lambda
        let mu: Vec<f64> = ineq.iter().map(|v| -v).collect();
        let structure = self.hessian_structure();
        let index: std::collections::HashMap<(usize, usize), usize> = structure
            .iter()
            .enumerate()
            .map(|(k, &rc)| (rc, k))
            .collect();
        let els = self.elements();
        let blocks: Vec<nalgebra::DMatrix<f64>> = (0..els.len())
            .into_par_iter()
            .map(|e| self.element_hessian_scaled(z, e, obj_factor, eq, &mu))
            .collect();
        out.iter_mut().for_each(|v| *v = 0.0);
        for ((vars, _), h) in els.iter().zip(&blocks) {
            for a in 0..vars.len() {
                for b in 0..=a {
                    let (r, c) = (vars[a].max(vars[b]), vars[a].min(vars[b]));
                    out[index[&(r, c)]] += h[(a, b)];
                }
            }
        }
    }

    /// Node `k`'s augmented state, rates and the final time in the scalar `T`, each
    /// seeded (for dual numbers) with its own direction in the scaled variables:
    /// `y` on directions 0..NY, the rates on NY..NB and `t_f` on NB (on NY at the last
    /// node, which has no rates): the order of an element's variables ([`Dual2`] maps
    /// these places onto its ten directions by `DIR2`).
    fn seeded<T: Seed>(&self, z: &[f64], k: usize, n: usize) -> ([T; NY], [T; NR], T) {
        self.seeded_by(z, k, n, T::seed)
    }

    /// [`TransitionNlp::seeded`] in any scalar, each variable made by `seed(value,
    /// place)` (its place in an element's variables, as there).
    fn seeded_by<T: tailsit_aero::Real>(
        &self,
        z: &[f64],
        k: usize,
        n: usize,
        seed: impl Fn(f64, usize) -> T,
    ) -> ([T; NY], [T; NR], T) {
        let y = std::array::from_fn(|i| seed(z[k * NB + i], i) * SY[i]);
        let r = if k < n {
            std::array::from_fn(|j| seed(z[k * NB + NY + j], NY + j) * SR[j])
        } else {
            [T::cst(0.0); NR]
        };
        let tf = seed(z[self.i_tf()], if k < n { NB } else { NY }) * ST;
        (y, r, tf)
    }

    /// One element's share of the Lagrangian (objective, the multipliers times its
    /// constraint rows), in any seedable scalar: the value for `f64`, its gradient and
    /// Hessian over the element's variables for [`Dual2`].
    //
    // Rule for one model evaluation at each node (issue 15, session 37; written before
    // it was built or measured). Seen before: the element Hessians are 41 % of the
    // single-start clean fastest outbound at 80 nodes on one thread (0.464 of 1.135 s);
    // an element evaluates the model nine times in second-order duals (two RK4
    // sub-steps of four stages, and its node's path rows), and the path rows' evaluation
    // is at the very point, in the very seeded scalar, of the first stage of the
    // interval's first sub-step; likewise in the constraint Jacobian (first-order duals)
    // and the constraint values. The change: that evaluation is made once, its state
    // derivative taken as the first stage (`step_generic_from`) and its diagnostics as
    // the path rows' (the state derivative with the diagnostics is the state
    // derivative alone bit for bit, a tested property of the model), in the element
    // Lagrangian, the constraint Jacobian (whose path rows then run in the intervals'
    // parallel loop) and the constraint values. Every number is then the same, bit for
    // bit. Adopted if (1) the five paper cases at 80 nodes from one start on one
    // thread end with today's iterations and objectives (25 / 103 / 81 / 166 / 93;
    // 1.74910, 2.33297, 7.90553, 1.72418, 1.96580) and the workspace's transition tests
    // pass unchanged; (2) the five single-start cases on one thread, the old and new
    // builds alternated over three rounds: the new build's median summed Hessian time at
    // least 3 % below the old's and its median summed wall time lower; (3)
    // `scripts/test-all.sh` passes.
    //
    // Measured (session 37): **adopted**. (1) the five cases' iterations, objectives,
    // violations and KKT measures as printed before (25 / 103 / 81 / 166 / 93), the
    // transition crate's tests pass, and a test pins the bits
    // (`one_evaluation_per_node_gives_the_separate_evaluations_numbers`); (2) three
    // alternated rounds, summed over the five cases, old / new: Hessian time 6.168 /
    // 6.235 / 6.167 s against 5.545 / 5.274 / 5.724 s (median -10.1 %), wall 15.37 /
    // 15.72 / 15.92 s against 14.78 / 14.24 / 15.07 s (median -6.0 %); (3) passed
    // (the fresh-clone CI on a282266, 1 313 s).
    fn element_lagrangian_generic<T: Seed>(
        &self,
        z: &[f64],
        e: usize,
        sigma: f64,
        lambda: &[f64],
        mu: &[f64],
    ) -> T {
        let n = self.n_nodes();
        let (y, r, tf) = self.seeded::<T>(z, e, n);
        // the objective's share, times sigma (1 for the SQP; IPOPT's obj_factor)
        let h = tf / n as f64;
        let mut l = self.element_objective_generic(e, &y, &r, tf);
        if sigma != 1.0 {
            l *= sigma;
        }
        // node e's model evaluation: the first RK4 stage of its interval and its path rows
        let (yn, p) = self.shoot_and_path_generic(e, &y, &r, h);
        if let Some(yn) = yn {
            let y1 = self.node(z, e + 1);
            for i in 0..NY {
                l += (yn[i] - y1[i]) * lambda[e * NY + i] / SY[i];
            }
            if e == 0 {
                for i in 0..NY {
                    l += (y[i] - self.start[i]) * lambda[n * NY + i] / SY[i];
                }
            }
        } else {
            let f = self.final_eq_generic(&y);
            for i in 0..NFINAL {
                l += f[i] * lambda[n * NY + NY + i];
            }
        }
        for i in 0..NPATH {
            l -= p[i] * mu[e * NPATH + i];
        }
        l
    }

    /// Node `k`'s interval map (for `k < N`) and its path rows from one model
    /// evaluation at `y`: its state derivative is the first RK4 stage of the interval's
    /// first sub-step (`step_generic_from`), its diagnostics the path rows' (the state
    /// derivative with the diagnostics is the state derivative alone bit for bit, so
    /// both are [`TransitionNlp::shoot_generic`]'s and
    /// [`TransitionNlp::path_generic`]'s numbers; the rule at
    /// `element_lagrangian_generic`).
    fn shoot_and_path_generic<T: ModelScalar>(
        &self,
        k: usize,
        y: &[T; NY],
        r: &[T; NR],
        h: T,
    ) -> (Option<[T; NY]>, [T; NPATH]) {
        let n = self.n_nodes();
        if k == 0 || k == n {
            // node 0's path rows are constants; node N has no interval
            let yn = (k < n).then(|| self.shoot_generic(y, r, h));
            return (yn, self.path_generic(k, y));
        }
        let x: [T; 7] = std::array::from_fn(|i| y[i]);
        let (xd, d) = T::evaluate(&*self.vehicle, &x, &[y[7], y[8]]);
        let k0 = std::array::from_fn(|i| if i < 7 { xd[i] } else { r[i - 7] });
        (
            Some(self.shoot_generic_from(y, r, h, Some(k0))),
            self.path_from_diagnostics(k, y, &d),
        )
    }

    /// Element `e`'s share of the objective (11) at its node's seeded variables: `w1
    /// t_f / (N + 1)`, the node's trapezoid weight of `w2 dH^2` and, but at the last
    /// node, its rates' `w3, w4` terms, each times the interval `t_f / N`.
    fn element_objective_generic<T: tailsit_aero::Real>(
        &self,
        e: usize,
        y: &[T; NY],
        r: &[T; NR],
        tf: T,
    ) -> T {
        let n = self.n_nodes();
        let h = tf / n as f64;
        let w = self.settings.weights.0;
        let dh = y[5] - self.start[5];
        let wt = if e == 0 || e == n { 0.5 } else { 1.0 };
        let mut l = tf * w[0] / (n + 1) as f64 + h * w[1] * wt * dh * dh;
        if e < n {
            l += h * (r[0] * w[2] * r[0] + r[1] * w[3] * r[1]);
        }
        l
    }

    /// Integrates one interval of length `h` from `y` with rates `r` (RK4 sub-steps).
    pub fn shoot(&self, y: &[f64; NY], r: &[f64; NR], h: f64) -> [f64; NY] {
        self.shoot_generic(y, r, h)
    }

    /// [`TransitionNlp::shoot`] in any scalar of the model: in dual numbers it gives
    /// the exact derivatives of the discrete interval map (through every RK4 stage).
    fn shoot_generic<T: ModelScalar>(&self, y: &[T; NY], r: &[T; NR], h: T) -> [T; NY] {
        self.shoot_generic_from(y, r, h, None)
    }

    /// [`TransitionNlp::shoot_generic`] with the first sub-step's first stage, the
    /// augmented state derivative at `y`, given where the caller has it.
    fn shoot_generic_from<T: ModelScalar>(
        &self,
        y: &[T; NY],
        r: &[T; NR],
        h: T,
        first_stage: Option<[T; NY]>,
    ) -> [T; NY] {
        let m = self.settings.substeps;
        let hs = h / m as f64;
        let model = &*self.vehicle;
        let mut f = |_t: T, v: &[T; NY]| -> [T; NY] {
            let x: [T; 7] = std::array::from_fn(|i| v[i]);
            let xd = T::state_derivative(model, &x, &[v[7], v[8]]);
            std::array::from_fn(|i| if i < 7 { xd[i] } else { r[i - 7] })
        };
        let mut v = *y;
        let mut first = first_stage;
        for _ in 0..m {
            v = step_generic_from::<Rk4, T, NY>(&mut f, T::cst(0.0), &v, hs, first.take());
        }
        v
    }

    /// Path-constraint values at node `k` (>= 0 when satisfied), scaled. At node 0 the
    /// state is fixed by the initial condition and at node N the rate of climb by the
    /// final trim condition: those rows are the constant 1 (never active), which keeps
    /// the constraint gradients linearly independent (no degenerate multipliers).
    fn path(&self, k: usize, y: &[f64; NY], out: &mut [f64]) {
        out[..NPATH].copy_from_slice(&self.path_generic(k, y));
    }

    fn path_generic<T: ModelScalar>(&self, k: usize, y: &[T; NY]) -> [T; NPATH] {
        if k == 0 {
            return [T::cst(1.0); NPATH];
        }
        let x: [T; 7] = std::array::from_fn(|i| y[i]);
        let d = T::evaluate(&*self.vehicle, &x, &[y[7], y[8]]).1;
        self.path_from_diagnostics(k, y, &d)
    }

    /// [`TransitionNlp::path_generic`] at a node `k > 0` from the model's diagnostics
    /// at `y`.
    fn path_from_diagnostics<T: ModelScalar>(
        &self,
        k: usize,
        y: &[T; NY],
        d: &tailsit_dynamics::Diagnostics<T>,
    ) -> [T; NPATH] {
        let x: [T; 3] = [y[0], y[1], y[2]];
        let a = d.alpha_wing_immersed_rad;
        let at = d.alpha_tail_rad;
        let climb = x[0] * x[2].sin() - x[1] * x[2].cos();
        [
            (a - self.stall.0) * 5.0,
            (-a + self.stall.1) * 5.0,
            (at - self.tail.0) * 5.0,
            (-at + self.tail.1) * 5.0,
            if k == self.n_nodes() {
                T::cst(1.0)
            } else {
                (climb - self.min_climb) / 2.0
            },
        ]
    }

    /// Final-trim equalities, scaled.
    fn final_eq(&self, y: &[f64; NY], out: &mut [f64]) {
        out[..NFINAL].copy_from_slice(&self.final_eq_generic(y));
    }

    fn final_eq_generic<T: ModelScalar>(&self, y: &[T; NY]) -> [T; NFINAL] {
        let x: [T; 7] = std::array::from_fn(|i| y[i]);
        let e = T::state_derivative(&*self.vehicle, &x, &[y[7], y[8]]); // U', W', Q', omega' = e[0, 1, 3, 6]
        let (a, b) = match self.settings.direction {
            Direction::Outbound => (
                (x[0].hypot_r(x[1]) - self.settings.speed_m_s) / 10.0,
                (x[0] * x[2].sin() - x[1] * x[2].cos()) / 10.0,
            ),
            Direction::Inbound => (x[0] / 10.0, x[1] / 10.0),
        };
        [e[0], e[1], e[3], e[6] / 500.0, x[3], a, b]
    }

    /// Names of constraint rows, for messages.
    fn row_name(&self, row: usize) -> String {
        let n = self.n_nodes();
        let names = [
            "U", "W", "theta", "Q", "X", "H", "omega", "elevator", "throttle",
        ];
        if row < NY * n {
            format!(
                "continuity of {} over interval {}",
                names[row % NY],
                row / NY
            )
        } else if row < NY * n + NY {
            format!("initial {}", names[row - NY * n])
        } else if row < NY * n + NY + NFINAL {
            let f = ["U'", "W'", "Q'", "omega'", "Q", "speed/U", "climb rate/W"];
            format!("final trim {}", f[row - NY * n - NY])
        } else {
            let k = row - NY * n - NY - NFINAL;
            let p = [
                "immersed-wing stall (lower)",
                "immersed-wing stall (upper)",
                "tail stall (lower)",
                "tail stall (upper)",
                "rate of climb",
            ];
            format!("{} at node {}", p[k % NPATH], k / NPATH)
        }
    }
}

impl Nlp for TransitionNlp {
    fn n(&self) -> usize {
        self.n_nodes() * NB + NY + 1
    }
    fn m_eq(&self) -> usize {
        NY * self.n_nodes() + NY + NFINAL
    }
    fn m_ineq(&self) -> usize {
        NPATH * (self.n_nodes() + 1)
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        let n = self.n_nodes();
        let lim = self.vehicle.limits();
        let el = lim.elevator_deg;
        let mut lo = vec![f64::NEG_INFINITY; self.n()];
        let mut hi = vec![f64::INFINITY; self.n()];
        // shaft speed bounded below by the propeller model's range (the metamodel's
        // training box; 50 rad/s for a model valid everywhere). The upper edge (1000
        // rad/s) is not a bound: tried, it made the coarse clean inbound transitions end
        // in line_search_failure though no optimum comes near it (the paper cases reach
        // 376..811 rad/s); every node of a solution is checked inside the box instead
        // (`in_model_range`, asserted by the findings tests)
        let omega = self
            .vehicle
            .shaft_speed_range_rad_s()
            .unwrap_or([50.0, f64::INFINITY]);
        for k in 0..=n {
            let o = k * NB;
            lo[o + 2] = lim.pitch_deg[0].to_radians() / SY[2];
            hi[o + 2] = lim.pitch_deg[1].to_radians() / SY[2];
            lo[o + 6] = omega[0].max(50.0) / SY[6];
            lo[o + 7] = el[0].to_radians() / SY[7];
            hi[o + 7] = el[1].to_radians() / SY[7];
            lo[o + 8] = lim.throttle_v[0] / SY[8];
            hi[o + 8] = lim.throttle_v[1] / SY[8];
        }
        lo[self.i_tf()] = self.settings.t_f_bounds_s[0] / ST;
        hi[self.i_tf()] = self.settings.t_f_bounds_s[1] / ST;
        (lo, hi)
    }
    fn initial_guess(&self) -> Vec<f64> {
        self.guess.clone()
    }
    fn objective(&self, z: &[f64]) -> f64 {
        let n = self.n_nodes();
        let tf = self.t_f(z);
        let h = tf / n as f64;
        let w = self.settings.weights.0;
        let h0 = self.start[5];
        let mut j = w[0] * tf;
        for k in 0..=n {
            let dh = z[k * NB + 5] * SY[5] - h0;
            let wt = if k == 0 || k == n { 0.5 } else { 1.0 };
            j += w[1] * h * wt * dh * dh;
        }
        for k in 0..n {
            let r = self.rates(z, k);
            j += h * (w[2] * r[0] * r[0] + w[3] * r[1] * r[1]);
        }
        j
    }
    fn gradient(&self, z: &[f64], g: &mut [f64]) {
        g.iter_mut().for_each(|v| *v = 0.0);
        let n = self.n_nodes();
        let tf = self.t_f(z);
        let h = tf / n as f64;
        let w = self.settings.weights.0;
        let h0 = self.start[5];
        let mut dj_dtf = w[0];
        for k in 0..=n {
            let dh = z[k * NB + 5] * SY[5] - h0;
            let wt = if k == 0 || k == n { 0.5 } else { 1.0 };
            g[k * NB + 5] += 2.0 * w[1] * h * wt * dh * SY[5];
            dj_dtf += w[1] * wt * dh * dh / n as f64;
        }
        for k in 0..n {
            let r = self.rates(z, k);
            g[k * NB + NY] += 2.0 * h * w[2] * r[0] * SR[0];
            g[k * NB + NY + 1] += 2.0 * h * w[3] * r[1] * SR[1];
            dj_dtf += (w[2] * r[0] * r[0] + w[3] * r[1] * r[1]) / n as f64;
        }
        g[self.i_tf()] = dj_dtf * ST;
    }
    fn constraints(&self, z: &[f64], eq: &mut [f64], ineq: &mut [f64]) {
        use rayon::prelude::*;
        let n = self.n_nodes();
        let h = self.t_f(z) / n as f64;
        // the shooting intervals are independent: in parallel (same result on any thread
        // count), each with its node's path rows from the same model evaluation
        eq[..n * NY]
            .par_chunks_mut(NY)
            .zip(ineq[..n * NPATH].par_chunks_mut(NPATH))
            .with_min_len(4)
            .enumerate()
            .for_each(|(k, (out, path))| {
                let y = self.node(z, k);
                let y1 = self.node(z, k + 1);
                let (yn, p) = self.shoot_and_path_generic(k, &y, &self.rates(z, k), h);
                let yn = yn.expect("an interval from every node before the last");
                for i in 0..NY {
                    out[i] = (yn[i] - y1[i]) / SY[i];
                }
                path.copy_from_slice(&p);
            });
        let y0 = self.node(z, 0);
        for i in 0..NY {
            eq[n * NY + i] = (y0[i] - self.start[i]) / SY[i];
        }
        self.final_eq(&self.node(z, n), &mut eq[n * NY + NY..]);
        self.path(n, &self.node(z, n), &mut ineq[n * NPATH..(n + 1) * NPATH]);
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        let n = self.n_nodes();
        let mut s = Vec::new();
        let itf = self.i_tf();
        for k in 0..n {
            for i in 0..NY {
                let row = k * NY + i;
                for j in 0..NB {
                    s.push((row, k * NB + j));
                }
                s.push((row, (k + 1) * NB + i));
                s.push((row, itf));
            }
        }
        for i in 0..NY {
            s.push((n * NY + i, i));
        }
        for i in 0..NFINAL {
            for j in 0..NY {
                s.push((n * NY + NY + i, n * NB + j));
            }
        }
        let me = self.m_eq();
        for k in 0..=n {
            for i in 0..NPATH {
                for j in 0..NY {
                    s.push((me + k * NPATH + i, k * NB + j));
                }
            }
        }
        s
    }
    fn jacobian_values(&self, z: &[f64], v: &mut [f64]) {
        use rayon::prelude::*;
        let n = self.n_nodes();
        // per shooting interval: NY rows of (NB + 2) entries, independent, in parallel;
        // exact: the interval map in dual numbers seeded on (y_k, r_k, t_f), scaled
        const BLOCK: usize = NY * (NB + 2);
        const PATH: usize = NPATH * NY;
        let (intervals, rest) = v.split_at_mut(n * BLOCK);
        // the path rows follow the initial-condition and final-trim rows
        let (head, paths) = rest.split_at_mut(NY + NFINAL * NY);
        intervals
            .par_chunks_mut(BLOCK)
            .zip(paths[..n * PATH].par_chunks_mut(PATH))
            .enumerate()
            .for_each(|(k, (out, path))| {
                let (y, r, tf) = self.seeded::<Dual1>(z, k, n);
                // with node k's path rows from the same model evaluation
                let (o, p) = self.shoot_and_path_generic(k, &y, &r, tf / n as f64);
                let o = o.expect("an interval from every node before the last");
                grad_rows(&p, path);
                let mut idx = 0;
                for i in 0..NY {
                    let g = gradient(&(o[i] / SY[i]));
                    for j in 0..NB {
                        out[idx] = g[j];
                        idx += 1;
                    }
                    out[idx] = -1.0;
                    idx += 1;
                    out[idx] = g[NB];
                    idx += 1;
                }
            });
        head[..NY].fill(1.0);
        // the final trim, and the last node's path rows: functions of its y only
        let (yn, _, _) = self.seeded::<Dual1>(z, n, n);
        let mut idx = NY + grad_rows(&self.final_eq_generic(&yn), &mut head[NY..]);
        debug_assert_eq!(idx, head.len());
        idx = grad_rows(&self.path_generic(n, &yn), &mut paths[n * PATH..]);
        debug_assert_eq!(n * PATH + idx, paths.len());
    }
    fn damped_variables(&self) -> Vec<usize> {
        // the control rates r_k of every interval
        (0..self.n_nodes())
            .flat_map(|k| (0..NR).map(move |j| k * NB + NY + j))
            .collect()
    }
    fn elements(&self) -> Vec<(Vec<usize>, Vec<usize>)> {
        // element k < N: node k's variables (y_k, r_k) and t_f; its continuity rows and
        // path rows. Element N: (y_N, t_f) with the initial... final-trim and last path rows.
        // The initial-condition rows (linear) go to element 0.
        let n = self.n_nodes();
        let me = self.m_eq();
        let itf = self.i_tf();
        let mut out = Vec::with_capacity(n + 1);
        for k in 0..n {
            let mut vars: Vec<usize> = (k * NB..(k + 1) * NB).collect();
            vars.push(itf);
            let mut rows: Vec<usize> = (k * NY..(k + 1) * NY).collect();
            rows.extend((0..NPATH).map(|i| me + k * NPATH + i));
            if k == 0 {
                rows.extend(n * NY..n * NY + NY);
            }
            out.push((vars, rows));
        }
        let mut vars: Vec<usize> = (n * NB..n * NB + NY).collect();
        vars.push(itf);
        let mut rows: Vec<usize> = (n * NY + NY..n * NY + NY + NFINAL).collect();
        rows.extend((0..NPATH).map(|i| me + n * NPATH + i));
        out.push((vars, rows));
        out
    }
    fn element_lagrangian(&self, z: &[f64], e: usize, lambda: &[f64], mu: &[f64]) -> Option<f64> {
        Some(self.element_lagrangian_generic::<f64>(z, e, 1.0, lambda, mu))
    }
    fn element_hessian(
        &self,
        z: &[f64],
        e: usize,
        lambda: &[f64],
        mu: &[f64],
    ) -> Option<nalgebra::DMatrix<f64>> {
        // exact: the element Lagrangian in second-order duals over its variables
        // (y_e, r_e, t_f), or (y_N, t_f) for the last element
        Some(self.element_hessian_scaled(z, e, 1.0, lambda, mu))
    }
    fn element_objective_hessian(&self, z: &[f64], e: usize) -> Option<nalgebra::DMatrix<f64>> {
        // the objective's share alone in second-order duals: no shooting
        let n = self.n_nodes();
        let (y, r, tf) = self.seeded::<Dual2>(z, e, n);
        let mut m = self.element_block(e, &self.element_objective_generic(e, &y, &r, tf));
        self.add_altitude_curvature(z, e, 1.0, &mut m);
        Some(m)
    }
    fn element_objective_gradient(&self, z: &[f64], e: usize, g: &mut [f64]) {
        // element e's objective share: node e's trapezoid and rate terms, plus w1 t_f / (N+1)
        let n = self.n_nodes();
        let tf = self.t_f(z);
        let h = tf / n as f64;
        let w = self.settings.weights.0;
        g.iter_mut().for_each(|v| *v = 0.0);
        let last = g.len() - 1; // t_f is the last element variable
        let dh = z[e * NB + 5] * SY[5] - self.start[5];
        let wt = if e == 0 || e == n { 0.5 } else { 1.0 };
        g[5] = 2.0 * w[1] * h * wt * dh * SY[5];
        let mut dtf = w[0] / (n + 1) as f64 + w[1] * wt * dh * dh / n as f64;
        if e < n {
            let r = self.rates(z, e);
            g[NY] = 2.0 * h * w[2] * r[0] * SR[0];
            g[NY + 1] = 2.0 * h * w[3] * r[1] * SR[1];
            dtf += (w[2] * r[0] * r[0] + w[3] * r[1] * r[1]) / n as f64;
        }
        g[last] = dtf * ST;
    }
    fn constraint_name(&self, row: usize) -> String {
        self.row_name(row)
    }
}

/// A model scalar that can be seeded with one derivative direction.
trait Seed: ModelScalar {
    /// `v` as a variable along direction `dir` (a constant for `f64`).
    fn seed(v: f64, dir: usize) -> Self;
}

impl Seed for f64 {
    fn seed(v: f64, _: usize) -> f64 {
        v
    }
}

impl Seed for Dual1 {
    fn seed(v: f64, dir: usize) -> Self {
        Dual1::from_re(v).derivative(dir)
    }
}

impl Seed for Dual2 {
    fn seed(v: f64, dir: usize) -> Self {
        match DIR2[dir] {
            Some(k) => Dual2::from_re(v).derivative(k),
            None => Dual2::from_re(v),
        }
    }
}

/// Where each of an element's variables (its place in [`TransitionNlp::seeded`]'s
/// order: `y`, the rates, `t_f`; at the last node `y`, `t_f`) carries its derivative
/// in [`Dual2`]'s ten directions: X and H none, since neither enters the model, a
/// path row or a final row but linearly (their one curvature, the objective's `w2
/// dH^2`, is added by `TransitionNlp::add_altitude_curvature`).
const DIR2: [Option<usize>; NB + 1] = [
    Some(0),
    Some(1),
    Some(2),
    Some(3),
    None,
    None,
    Some(4),
    Some(5),
    Some(6),
    Some(7),
    Some(8),
    Some(9),
];

/// The gradients of `K` functions of one node's variables (seeded as in
/// [`TransitionNlp::seeded`]: the first NY directions), row-major (K x NY) into `out`;
/// returns the number of values written.
fn grad_rows<const K: usize>(f: &[Dual1; K], out: &mut [f64]) -> usize {
    for i in 0..K {
        let g = gradient(&f[i]);
        for j in 0..NY {
            out[i * NY + j] = g[j];
        }
    }
    K * NY
}

#[cfg(test)]
mod hessian_tests {
    use super::*;
    use tailsit_aero::HldConfig;
    use tailsit_dynamics::Vehicle;

    /// One model evaluation per node serves its interval's first RK4 stage and its path
    /// rows: the interval map and the path rows are the separate evaluations' numbers
    /// bit for bit, values, first and second derivatives (and the model's state
    /// derivative with the diagnostics is its state derivative alone: if it were not,
    /// this fails).
    #[test]
    fn one_evaluation_per_node_gives_the_separate_evaluations_numbers() {
        for models in ["paper", "validated"] {
            let v = Vehicle::reference(HldConfig::FlapsSlats)
                .unwrap()
                .with_models(models.parse().unwrap())
                .unwrap();
            let nlp = TransitionNlp::new(
                &v,
                TransitionSettings {
                    nodes: 8,
                    direction: Direction::Inbound,
                    ..Default::default()
                },
            )
            .unwrap();
            let mut z = nlp.initial_guess();
            for (i, x) in z.iter_mut().enumerate() {
                *x += 1e-2 * ((i * 7919) % 13) as f64 / 13.0;
            }
            let n = nlp.n_nodes();
            let bits0 = |d: &f64| vec![d.to_bits()];
            let bits1 = |d: &Dual1| -> Vec<u64> {
                std::iter::once(d.re)
                    .chain(gradient(d).iter().copied())
                    .map(f64::to_bits)
                    .collect()
            };
            let bits2 = |d: &Dual2| -> Vec<u64> {
                let (g, h) = gradient_hessian(d);
                std::iter::once(d.re)
                    .chain(g.iter().copied())
                    .chain(h.iter().copied())
                    .map(f64::to_bits)
                    .collect()
            };
            for k in 0..=n {
                same_as_separate(&nlp, &z, k, bits0, models);
                same_as_separate(&nlp, &z, k, bits1, models);
                same_as_separate(&nlp, &z, k, bits2, models);
            }
        }
    }

    /// Node `k`'s interval map and path rows from [`TransitionNlp::shoot_and_path_generic`]
    /// against [`TransitionNlp::shoot_generic`] and [`TransitionNlp::path_generic`] in
    /// the scalar `T`, every part's bits (`bits`) equal.
    fn same_as_separate<T: Seed>(
        nlp: &TransitionNlp,
        z: &[f64],
        k: usize,
        bits: impl Fn(&T) -> Vec<u64>,
        models: &str,
    ) {
        let n = nlp.n_nodes();
        let (y, r, tf) = nlp.seeded::<T>(z, k, n);
        let (yn, p) = nlp.shoot_and_path_generic(k, &y, &r, tf / n as f64);
        assert_eq!(yn.is_some(), k < n);
        if let Some(yn) = yn {
            let sep = nlp.shoot_generic(&y, &r, tf / n as f64);
            for i in 0..NY {
                assert_eq!(bits(&yn[i]), bits(&sep[i]), "{models} node {k} state {i}");
            }
        }
        let sep = nlp.path_generic(k, &y);
        for i in 0..NPATH {
            assert_eq!(bits(&p[i]), bits(&sep[i]), "{models} node {k} path {i}");
        }
    }

    /// The exact element Hessians (second-order duals through the RK4 sub-steps)
    /// against one-sided, Richardson-extrapolated differences of the exact element
    /// gradient (first-order duals), the better side of each. The step is small (1e-7
    /// in the scaled variables): the Lagrangian sums dozens of table lookups and clamps
    /// through eight RK4 stages, and its curvature changes on scales down to 1e-6 (one
    /// entry of about 4.6e4 measured -2.2e5 and +1.1e5 by forward and backward
    /// differences at 1e-3, converging to the exact value only below 1e-7); second
    /// differences of values cannot resolve that, differences of the exact gradient can.
    #[test]
    fn element_hessians_match_differences_of_the_exact_gradient() {
        let v = Vehicle::reference(HldConfig::Slats).unwrap();
        let nlp = TransitionNlp::new(
            &v,
            TransitionSettings {
                nodes: 6,
                ..Default::default()
            },
        )
        .unwrap();
        let mut z = nlp.initial_guess();
        for (i, x) in z.iter_mut().enumerate() {
            *x += 1e-3 * ((i * 7919) % 13) as f64 / 13.0;
        }
        let (me, mi) = (nlp.m_eq(), nlp.m_ineq());
        let lambda: Vec<f64> = (0..me)
            .map(|i| ((i * 37) % 11) as f64 / 11.0 - 0.5)
            .collect();
        let mu: Vec<f64> = (0..mi).map(|i| ((i * 53) % 7) as f64 / 7.0).collect();
        let mut worst: f64 = 0.0;
        let mut checked = 0;
        for (e, (vars, _)) in nlp.elements().iter().enumerate() {
            // near hover (the end nodes) the free-stream forces V^2 C(alpha) curve on the
            // scale of V itself: compared where V > 1 m/s
            let y = nlp.node(&z, e);
            if y[0].hypot(y[1]) < 1.0 {
                continue;
            }
            checked += 1;
            let h = nlp.element_hessian(&z, e, &lambda, &mu).unwrap();
            assert!((&h - h.transpose()).amax() <= 1e-12 * h.amax());
            let ne = vars.len();
            let grad = |x: &[f64]| -> Vec<f64> {
                let l = nlp.element_lagrangian_generic::<Dual1>(x, e, 1.0, &lambda, &mu);
                let g = gradient(&l);
                (0..ne).map(|a| g[a]).collect()
            };
            let g0 = grad(&z);
            let scale = h.amax().max(1e-12);
            for b in 0..ne {
                let d = 1e-7;
                let q = |s: f64, k: f64| {
                    let mut x = z.clone();
                    x[vars[b]] += s * d / k;
                    let g = grad(&x);
                    (0..ne)
                        .map(|a| (g[a] - g0[a]) / (s * d / k))
                        .collect::<Vec<f64>>()
                };
                let rich = |s: f64| {
                    let (d1, d2, d4) = (q(s, 1.0), q(s, 2.0), q(s, 4.0));
                    (0..ne)
                        .map(|a| {
                            let (r1, r2) = (2.0 * d2[a] - d1[a], 2.0 * d4[a] - d2[a]);
                            (4.0 * r2 - r1) / 3.0
                        })
                        .collect::<Vec<f64>>()
                };
                let (fw, bw) = (rich(1.0), rich(-1.0));
                for a in 0..ne {
                    let err = (fw[a] - h[(a, b)]).abs().min((bw[a] - h[(a, b)]).abs()) / scale;
                    worst = worst.max(err);
                    assert!(
                        err < 1e-5,
                        "element {e}: H[{a},{b}] {} vs {} / {}",
                        h[(a, b)],
                        fw[a],
                        bw[a]
                    );
                }
            }
        }
        assert!(checked >= 4, "only {checked} elements away from hover");
        println!(
            "element Hessians: {checked} elements, worst error {worst:.2e} of the largest entry"
        );
    }

    /// The flat inbound with slats on six intervals (so that the objective's w2 dH^2
    /// curves), and a point off its initial guess.
    fn flat_inbound_slats_off_the_guess() -> (TransitionNlp, Vec<f64>) {
        let v = Vehicle::reference(HldConfig::Slats).unwrap();
        let nlp = TransitionNlp::new(
            &v,
            TransitionSettings {
                nodes: 6,
                direction: Direction::Inbound,
                weights: Weights::FLAT,
                ..Default::default()
            },
        )
        .unwrap();
        let mut z = nlp.initial_guess();
        for (i, x) in z.iter_mut().enumerate() {
            *x += 1e-2 * ((i * 7919) % 13) as f64 / 13.0;
        }
        (nlp, z)
    }

    #[test]
    fn position_and_altitude_curvature_match_the_first_order_gradient() {
        // `Dual2` carries no X or H direction: the element Hessian's X and H rows come
        // from `add_altitude_curvature`. Checked against central differences of the
        // element Lagrangian's gradient in first-order duals, which carry every
        // variable through the whole element (flat weights, so w2 dH^2 curves; an
        // objective factor other than one, as IPOPT's; every element, the last too)
        let (nlp, z) = flat_inbound_slats_off_the_guess();
        let (me, mi) = (nlp.m_eq(), nlp.m_ineq());
        let lambda: Vec<f64> = (0..me)
            .map(|i| ((i * 37) % 11) as f64 / 11.0 - 0.5)
            .collect();
        let mu: Vec<f64> = (0..mi).map(|i| ((i * 53) % 7) as f64 / 7.0).collect();
        let sigma = 0.7;
        let mut largest_hh: f64 = 0.0;
        for (e, (vars, _)) in nlp.elements().iter().enumerate() {
            let h = nlp.element_hessian_scaled(&z, e, sigma, &lambda, &mu);
            let ne = vars.len();
            let grad = |x: &[f64]| -> Vec<f64> {
                let l = nlp.element_lagrangian_generic::<Dual1>(x, e, sigma, &lambda, &mu);
                let g = gradient(&l);
                (0..ne).map(|a| g[a]).collect()
            };
            // the gradient is linear in X and H and in t_f at fixed H: central
            // differences are exact there but for round-off
            for b in [4, 5, ne - 1] {
                let d = 1e-4;
                let (mut xp, mut xm) = (z.clone(), z.clone());
                xp[vars[b]] += d;
                xm[vars[b]] -= d;
                let (gp, gm) = (grad(&xp), grad(&xm));
                for a in [4, 5] {
                    let fd = (gp[a] - gm[a]) / (2.0 * d);
                    let scale = h[(a, a)].abs().max(h[(b, b)].abs()).max(1.0);
                    assert!(
                        (fd - h[(a, b)]).abs() <= 1e-6 * scale,
                        "element {e}: H[{a},{b}] {} against differences {fd}",
                        h[(a, b)]
                    );
                    // symmetric to num-dual's round-off (its products add a symmetric
                    // pair's terms in two orders)
                    assert!(
                        (h[(a, b)] - h[(b, a)]).abs() <= 1e-12 * scale,
                        "element {e}: H[{a},{b}] not symmetric"
                    );
                }
            }
            // X curves nowhere; H only through the objective's term
            assert!((0..ne).all(|b| h[(4, b)] == 0.0 && h[(b, 4)] == 0.0));
            largest_hh = largest_hh.max(h[(5, 5)].abs());
        }
        assert!(
            largest_hh > 1e-3,
            "w2 dH^2 gives H curvature: {largest_hh:.2e}"
        );
    }

    #[test]
    fn objective_hessians_are_the_differences_of_the_objective_gradient() {
        // the objective's element Hessians (HessianKind::Objective) against central
        // differences of the hand-written element objective gradient, and against the
        // element Lagrangian's Hessian with every multiplier zero
        let (nlp, z) = flat_inbound_slats_off_the_guess();
        let (zl, zm) = (vec![0.0; nlp.m_eq()], vec![0.0; nlp.m_ineq()]);
        let mut nonzero = 0;
        for (e, (vars, _)) in nlp.elements().iter().enumerate() {
            let h = nlp.element_objective_hessian(&z, e).unwrap();
            let full = nlp.element_hessian(&z, e, &zl, &zm).unwrap();
            assert!(
                (&h - &full).amax() <= 1e-14 * full.amax().max(1.0),
                "element {e}"
            );
            let ne = vars.len();
            let grad = |x: &[f64]| {
                let mut g = vec![0.0; ne];
                nlp.element_objective_gradient(x, e, &mut g);
                g
            };
            for b in 0..ne {
                let d = 1e-5;
                let (mut xp, mut xm) = (z.clone(), z.clone());
                xp[vars[b]] += d;
                xm[vars[b]] -= d;
                let (gp, gm) = (grad(&xp), grad(&xm));
                for a in 0..ne {
                    // the objective is a polynomial of degree 3 in its variables:
                    // central differences of its gradient are exact but for round-off
                    let fd = (gp[a] - gm[a]) / (2.0 * d);
                    assert!(
                        (fd - h[(a, b)]).abs() <= 1e-7 * h.amax().max(1e-3),
                        "element {e}: H[{a},{b}] {} against {fd}",
                        h[(a, b)]
                    );
                }
            }
            nonzero += usize::from(h.amax() > 0.0);
        }
        assert_eq!(nonzero, nlp.elements().len());
    }
}
