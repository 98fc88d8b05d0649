//! The gain schedule: LQR and LQI gains along the level trim family.
use crate::FlyError;
use nalgebra::DMatrix;
use nalgebra::{SMatrix, SVector};
use tailsit_dynamics::{Control, Dynamics, State};
use tailsit_linear::{linearize, lqi_model, lqr_model, LqrWeights};
use tailsit_trim::{trim_family, TrimSettings};

/// One scheduled point: the level trim at an airspeed and its LQR gain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scheduled {
    /// Airspeed, m/s.
    pub airspeed_m_s: f64,
    /// Trim state.
    pub state: State,
    /// Trim control.
    pub control: Control,
    /// LQR gain on `(U, W, theta, Q, H, omega)` deviations (2 x 6).
    pub gain: SMatrix<f64, 2, 6>,
    /// LQI gain on the same deviations and the integrals of the altitude and airspeed
    /// deviations (2 x 8; [`INTEGRAL_MAX`]). Below 1 m/s the airspeed integral is left
    /// out (its column is zero): in hover the airspeed is not steerable to first order.
    /// Where the LQI design fails, the LQR gain with zero integral columns.
    pub gain_i: SMatrix<f64, 2, 8>,
}

/// Bryson's-rule bounds of the LQI's integrals: altitude deviation 2 m s, airspeed
/// deviation 2 m.
pub const INTEGRAL_MAX: [f64; 2] = [2.0, 2.0];

/// LQR gains of the level trim family from hover to a top speed, interpolated linearly
/// in airspeed.
#[derive(Debug, Clone, PartialEq)]
pub struct GainSchedule {
    /// The points, increasing airspeed (points whose trim or LQR failed are left out).
    pub points: Vec<Scheduled>,
}

impl GainSchedule {
    /// Builds the schedule along level flight from hover to `airspeed_max_m_s`, every
    /// trim-family step, with Bryson's-rule weights (`LqrWeights::default_for`).
    pub fn level(model: &dyn Dynamics, airspeed_max_m_s: f64) -> Result<Self, FlyError> {
        if !(airspeed_max_m_s.is_finite() && (0.0..=30.0).contains(&airspeed_max_m_s)) {
            return Err(FlyError::Input(format!(
                "schedule top speed {airspeed_max_m_s} m/s must be in 0..30"
            )));
        }
        let family = trim_family(model, airspeed_max_m_s, 0.0, &TrimSettings::default());
        let mut points = Vec::new();
        for p in family.iter().filter(|p| p.converged()) {
            let Ok(m) = linearize(model, p) else { continue };
            let w = LqrWeights::default_for(&m);
            let Ok(l) = lqr_model(&m, &w) else {
                continue;
            };
            let gain = SMatrix::from_fn(|i, j| l.k[(i, j)]);
            // integrated outputs: H (state 4), and the airspeed (U0 dU + W0 dW)/V0
            let v0 = p.airspeed_m_s;
            let mut rows = vec![[0.0, 0.0, 0.0, 0.0, 1.0, 0.0]];
            if v0 >= 1.0 {
                rows.push([
                    p.state.u_m_s() / v0,
                    p.state.w_m_s() / v0,
                    0.0,
                    0.0,
                    0.0,
                    0.0,
                ]);
            }
            let c = DMatrix::from_fn(rows.len(), 6, |i, j| rows[i][j]);
            let gain_i = match lqi_model(&m, &w, &c, &INTEGRAL_MAX[..rows.len()]) {
                Ok(li) => {
                    SMatrix::from_fn(|i, j| if j < li.k.ncols() { li.k[(i, j)] } else { 0.0 })
                }
                Err(_) => SMatrix::from_fn(|i, j| if j < 6 { gain[(i, j)] } else { 0.0 }),
            };
            points.push(Scheduled {
                airspeed_m_s: p.airspeed_m_s,
                state: p.state,
                control: p.control,
                gain,
                gain_i,
            });
        }
        if points.is_empty() {
            return Err(FlyError::Schedule(
                "no level trim with an LQR design between hover and the top speed".into(),
            ));
        }
        Ok(GainSchedule { points })
    }

    fn bracket(&self, v: f64) -> (usize, usize, f64) {
        let p = &self.points;
        if v <= p[0].airspeed_m_s {
            return (0, 0, 0.0);
        }
        let last = p.len() - 1;
        if v >= p[last].airspeed_m_s {
            return (last, last, 0.0);
        }
        let k = p.partition_point(|s| s.airspeed_m_s <= v).saturating_sub(1);
        let (a, b) = (p[k].airspeed_m_s, p[k + 1].airspeed_m_s);
        (k, k + 1, (v - a) / (b - a))
    }

    /// The gain at an airspeed (linear between scheduled points, held beyond them).
    pub fn gain(&self, v: f64) -> SMatrix<f64, 2, 6> {
        let (i, j, f) = self.bracket(v);
        self.points[i].gain * (1.0 - f) + self.points[j].gain * f
    }

    /// The LQI gain at an airspeed (linear between scheduled points, held beyond them).
    pub fn gain_i(&self, v: f64) -> SMatrix<f64, 2, 8> {
        let (i, j, f) = self.bracket(v);
        self.points[i].gain_i * (1.0 - f) + self.points[j].gain_i * f
    }

    /// The level trim at an airspeed, interpolated (state with X = H = 0, control).
    pub fn trim(&self, v: f64) -> (State, Control) {
        let (i, j, f) = self.bracket(v);
        let (a, b) = (&self.points[i], &self.points[j]);
        let x: SVector<f64, 7> = a.state.0 * (1.0 - f) + b.state.0 * f;
        let u: SVector<f64, 2> = a.control.0 * (1.0 - f) + b.control.0 * f;
        (State(x), Control(u))
    }

    /// Top airspeed of the schedule, m/s.
    pub fn top_m_s(&self) -> f64 {
        self.points[self.points.len() - 1].airspeed_m_s
    }
}
