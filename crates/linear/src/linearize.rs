//! The state-space model at a trim point.
use crate::LinearError;
use nalgebra::DMatrix;
use tailsit_dynamics::{Control, Dynamics, State};
use tailsit_trim::{trim_from_hover, TrimPoint, TrimSettings};

/// Names (with units) of the linear model's states, in matrix order.
pub const STATE_NAMES: [&str; 6] = [
    "u_m_s",
    "w_m_s",
    "theta_rad",
    "q_rad_s",
    "h_m",
    "omega_rad_s",
];
/// Names (with units) of the inputs, in matrix order.
pub const INPUT_NAMES: [&str; 2] = ["elevator_rad", "throttle_v"];
/// Index into the model's full state `(U, W, theta, Q, X, H, omega)` of each linear state.
const FROM_FULL: [usize; 6] = [0, 1, 2, 3, 5, 6];
/// The size of a "unit" perturbation of each state, used to compare the states of a mode
/// and to balance `A` before its eigen-decomposition: 1 m/s of velocity, 0.1 rad
/// (5.7 deg) of attitude, 0.1 rad/s of pitch rate, 1 m of altitude, 20 rad/s of shaft
/// speed (about 3 % of the hover speed, the change a 1 m/s gust of axial inflow causes).
pub const STATE_SCALES: [f64; 6] = [1.0, 1.0, 0.1, 0.1, 1.0, 20.0];
/// The "unit" input: 0.1 rad (5.7 deg) of elevator, 1 V of throttle.
pub const INPUT_SCALES: [f64; 2] = [0.1, 1.0];

/// `d(dx)/dt = A dx + B du` at one trim point (SI units; states [`STATE_NAMES`], inputs
/// [`INPUT_NAMES`], or without `omega_rad_s` when residualised).
#[derive(Debug, Clone, PartialEq)]
pub struct LinearModel {
    /// Airspeed of the trim, m/s.
    pub airspeed_m_s: f64,
    /// Flight-path angle of the trim, rad.
    pub gamma_rad: f64,
    /// Whether the trim is the hover (V = 0).
    pub hover: bool,
    /// The trim state.
    pub state: State,
    /// The trim control.
    pub control: Control,
    /// Free-stream main-wing angle of attack at the trim, rad.
    pub alpha_wing_free_rad: f64,
    /// Main-wing stall angles of the configuration, rad.
    pub wing_stall_rad: (f64, f64),
    /// The state matrix (n x n).
    pub a: DMatrix<f64>,
    /// The input matrix (n x 2).
    pub b: DMatrix<f64>,
    /// State names in matrix order.
    pub states: Vec<&'static str>,
    /// Unit perturbation of each state (see [`STATE_SCALES`]).
    pub scales: Vec<f64>,
    /// Whether the motor state has been eliminated ([`LinearModel::motor_residualised`]).
    pub residualised: bool,
}

/// Linearises the model about a converged trim point.
pub fn linearize(model: &dyn Dynamics, trim: &TrimPoint) -> Result<LinearModel, LinearError> {
    let gamma_deg = trim.gamma_rad.to_degrees();
    if !trim.converged() {
        return Err(LinearError::NotTrimmed {
            airspeed_m_s: trim.airspeed_m_s,
            gamma_deg,
            status: trim.status.name(),
        });
    }
    let j = model.jacobians(&trim.state, &trim.control);
    let a = DMatrix::from_fn(6, 6, |r, c| j.a[(FROM_FULL[r], FROM_FULL[c])]);
    let b = DMatrix::from_fn(6, 2, |r, c| j.b[(FROM_FULL[r], c)]);
    if !(a.iter().all(|v| v.is_finite()) && b.iter().all(|v| v.is_finite())) {
        return Err(LinearError::NonFinite {
            airspeed_m_s: trim.airspeed_m_s,
            gamma_deg,
        });
    }
    Ok(LinearModel {
        airspeed_m_s: trim.airspeed_m_s,
        gamma_rad: trim.gamma_rad,
        hover: trim.hover,
        state: trim.state,
        control: trim.control,
        alpha_wing_free_rad: trim.diag.alpha_wing_free_rad,
        wing_stall_rad: model.limits().wing_stall_rad,
        a,
        b,
        states: STATE_NAMES.to_vec(),
        scales: STATE_SCALES.to_vec(),
        residualised: false,
    })
}

/// Trims at `(airspeed_m_s, gamma_rad)` by the continuation from hover
/// (`tailsit_trim::trim_from_hover`, the trim the CLI and the wheel report) and
/// linearises there.
pub fn linearize_at(
    model: &dyn Dynamics,
    airspeed_m_s: f64,
    gamma_rad: f64,
    settings: &TrimSettings,
) -> Result<LinearModel, LinearError> {
    if !(airspeed_m_s.is_finite() && airspeed_m_s >= 0.0 && gamma_rad.is_finite()) {
        return Err(LinearError::Input(format!(
            "airspeed {airspeed_m_s} m/s must be finite and >= 0 and gamma {gamma_rad} rad finite"
        )));
    }
    let p = trim_from_hover(model, airspeed_m_s, gamma_rad, settings);
    linearize(model, &p)
}

impl LinearModel {
    /// Number of states.
    pub fn n(&self) -> usize {
        self.a.nrows()
    }
    /// Index of a state by name.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.states.iter().position(|s| *s == name)
    }
    /// `A~ = D^-1 A D` and `B~ = D^-1 B D_u` in the unit perturbations of the states
    /// ([`LinearModel::scales`]) and inputs ([`INPUT_SCALES`]): the balanced form the
    /// eigen-decomposition, the controllability measures and the LQR work in.
    pub fn scaled(&self) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = self.n();
        let s = &self.scales;
        let a = DMatrix::from_fn(n, n, |i, j| self.a[(i, j)] * s[j] / s[i]);
        let b = DMatrix::from_fn(n, self.b.ncols(), |i, j| {
            self.b[(i, j)] * INPUT_SCALES[j] / s[i]
        });
        (a, b)
    }

    /// The reduced model with the shaft speed eliminated: the motor and propeller are
    /// taken to settle instantly (`d(omega)/dt = 0`, so
    /// `d omega = -(a_21^T dx + b_2^T du) / a_22`), which is accurate when the motor
    /// lag is much faster than the other modes. Fails when `a_22` is not negative (the
    /// motor is not a stable lag there) or the model is already reduced.
    pub fn motor_residualised(&self) -> Result<LinearModel, LinearError> {
        let Some(k) = self.index("omega_rad_s") else {
            return Err(LinearError::Input(
                "the model has no shaft-speed state to eliminate".into(),
            ));
        };
        let a22 = self.a[(k, k)];
        if !(a22 < 0.0) {
            return Err(LinearError::Input(format!(
                "d(omega')/d(omega) = {a22} 1/s is not negative: the motor is not a stable lag, it cannot be residualised"
            )));
        }
        let keep: Vec<usize> = (0..self.n()).filter(|i| *i != k).collect();
        let n = keep.len();
        let a = DMatrix::from_fn(n, n, |r, c| {
            let (i, j) = (keep[r], keep[c]);
            self.a[(i, j)] - self.a[(i, k)] * self.a[(k, j)] / a22
        });
        let b = DMatrix::from_fn(n, self.b.ncols(), |r, c| {
            let i = keep[r];
            self.b[(i, c)] - self.a[(i, k)] * self.b[(k, c)] / a22
        });
        Ok(LinearModel {
            a,
            b,
            states: keep.iter().map(|i| self.states[*i]).collect(),
            scales: keep.iter().map(|i| self.scales[*i]).collect(),
            residualised: true,
            ..self.clone()
        })
    }
}
