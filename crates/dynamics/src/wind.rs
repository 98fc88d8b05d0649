//! Wind: steady components, a wind-shear profile near the ground, discrete gusts
//! (1-cosine) and continuous Dryden turbulence, as a seeded, reproducible field; and the
//! equations of motion in it.
//!
//! # Frames and equations
//! The wind is given in earth axes: `w_x` along +X (the direction the vehicle flies,
//! so a headwind is negative), `w_h` upward. In body axes it is
//! `u_w = w_x cos(theta) + w_h sin(theta)`, `w_w = w_x sin(theta) - w_h cos(theta)`
//! (the inverse of the kinematics (5)-(6)). The states `U, W` stay **air-relative**
//! (so the force build-up, trim and every diagnostic are unchanged); the ground
//! velocity is the air velocity plus the wind. For air-relative states the inertial
//! equations (1)-(2) become (the rotation of the body axes cancels against the
//! Coriolis term of the wind):
//!
//! ```text
//! U' = (1) - dw_u/dt,   W' = (2) - dw_w/dt,   X' = (5) + w_x,   H' = (6) + w_h
//! ```
//!
//! with `dw/dt` the earth-axis wind's rate of change along the flight path
//! (`d w/dt = dw/dt|_fixed point + dw/dh H'`) projected on the body axes. The virtual
//! mass of (2) is kept as the paper has it (on `Z_a` only). A steady uniform wind
//! therefore changes nothing but the ground track: the steady-wind trim is the
//! no-wind trim, shifted by the wind.
//!
//! # Turbulence
//! Dryden spectra of MIL-F-8785C (MIL-HDBK-1797) for low altitude (h < 1000 ft),
//! longitudinal `u` and vertical `w` components, in time at the mean airspeed `V`:
//!
//! ```text
//! Phi_u(w) = sigma_u^2 (2 L_u / (pi V)) / (1 + (L_u w / V)^2)
//! Phi_w(w) = sigma_w^2 (L_w / (pi V)) (1 + 3 (L_w w / V)^2) / (1 + (L_w w / V)^2)^2
//! ```
//!
//! (one-sided, rad/s), `L_w = h`, `L_u = h / (0.177 + 0.000823 h)^1.2`,
//! `sigma_w = 0.1 W_20`, `sigma_u = sigma_w / (0.177 + 0.000823 h)^0.4` (h in ft),
//! `W_20` = 15 / 30 / 45 knots for light / moderate / severe. The shaping filters
//! `sigma_u sqrt(2 tau_u) / (1 + tau_u s)` and
//! `sigma_w sqrt(tau_w) (1 + sqrt(3) tau_w s) / (1 + tau_w s)^2` (`tau = L / V`) are
//! driven by unit white noise and discretised exactly (Van Loan) at the sample step;
//! between samples the field is linear in time. The noise comes from ChaCha8 with the
//! given seed, so a field is the same on every machine and thread count.
use crate::DynamicsError;
use nalgebra::{DMatrix, DVector};
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

/// Turbulence intensity of MIL-F-8785C (wind speed at 20 ft: 15, 30, 45 knots).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Intensity {
    /// W_20 = 15 knots.
    Light,
    /// W_20 = 30 knots.
    Moderate,
    /// W_20 = 45 knots.
    Severe,
}

impl Intensity {
    /// Wind speed at 20 ft, m/s.
    pub fn w20_m_s(self) -> f64 {
        0.514444
            * match self {
                Intensity::Light => 15.0,
                Intensity::Moderate => 30.0,
                Intensity::Severe => 45.0,
            }
    }
    /// Name as written on command lines and in files.
    pub fn name(self) -> &'static str {
        match self {
            Intensity::Light => "light",
            Intensity::Moderate => "moderate",
            Intensity::Severe => "severe",
        }
    }
}

impl std::str::FromStr for Intensity {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "light" => Ok(Intensity::Light),
            "moderate" => Ok(Intensity::Moderate),
            "severe" => Ok(Intensity::Severe),
            _ => Err(format!(
                "unknown turbulence intensity '{s}' (light, moderate or severe)"
            )),
        }
    }
}

/// Dryden scales at an altitude: (sigma_u, sigma_w, L_u, L_w) in m/s and m.
pub fn dryden_scales(intensity: Intensity, altitude_m: f64) -> (f64, f64, f64, f64) {
    let h_ft = (altitude_m / 0.3048).clamp(10.0, 1000.0);
    let k = 0.177 + 0.000823 * h_ft;
    let l_w = h_ft * 0.3048;
    let l_u = h_ft / k.powf(1.2) * 0.3048;
    let sigma_w = 0.1 * intensity.w20_m_s();
    let sigma_u = sigma_w / k.powf(0.4);
    (sigma_u, sigma_w, l_u, l_w)
}

/// Settings of a Dryden turbulence field.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TurbulenceSettings {
    /// Intensity.
    pub intensity: Intensity,
    /// Altitude the scales are taken at, m (clamped to 10..1000 ft as the standard's
    /// low-altitude model; default 10 m).
    pub altitude_m: f64,
    /// Mean airspeed the spatial spectra are turned into time with, m/s (>= 1).
    pub airspeed_m_s: f64,
    /// Seed of the noise.
    pub seed: u64,
    /// Duration of the field, s (after it the last value is held).
    pub duration_s: f64,
    /// Sample step, s (default 0.01).
    pub step_s: f64,
}

/// A sampled Dryden field: earth-axis longitudinal (along X) and vertical (up)
/// components.
#[derive(Debug, Clone, PartialEq)]
pub struct Turbulence {
    /// Settings it was made with.
    pub settings: TurbulenceSettings,
    /// Longitudinal component at each sample, m/s.
    pub u_m_s: Vec<f64>,
    /// Vertical component at each sample, m/s.
    pub w_m_s: Vec<f64>,
}

/// Exact discretisation of `x' = F x + G n` (unit white noise) at step `dt`: the
/// transition matrix and the Cholesky factor of the process-noise covariance.
fn discretise(f: &DMatrix<f64>, g: &DVector<f64>, dt: f64) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = f.nrows();
    let mut m = DMatrix::zeros(2 * n, 2 * n);
    m.view_mut((0, 0), (n, n)).copy_from(&(-f * dt));
    m.view_mut((0, n), (n, n))
        .copy_from(&(g * g.transpose() * dt));
    m.view_mut((n, n), (n, n)).copy_from(&(f.transpose() * dt));
    let e = m.exp();
    let phi = e.view((n, n), (n, n)).transpose();
    let q = &phi * e.view((0, n), (n, n));
    let q = (&q + q.transpose()) * 0.5;
    let l = q
        .clone()
        .cholesky()
        .map(|c| c.l())
        .unwrap_or_else(|| DMatrix::from_diagonal(&q.diagonal().map(|v| v.max(0.0).sqrt())));
    (phi, l)
}

impl Turbulence {
    /// Generates the field.
    pub fn generate(s: &TurbulenceSettings) -> Result<Self, DynamicsError> {
        let bad = |what: &str| Err(DynamicsError::Input(format!("turbulence: {what}")));
        if !(s.airspeed_m_s.is_finite() && s.airspeed_m_s >= 1.0) {
            return bad(&format!("airspeed {} m/s must be >= 1", s.airspeed_m_s));
        }
        if !(s.altitude_m.is_finite() && s.altitude_m >= 0.0) {
            return bad(&format!("altitude {} m must be >= 0", s.altitude_m));
        }
        if !(s.step_s.is_finite() && s.step_s > 0.0 && s.step_s <= 1.0) {
            return bad(&format!("sample step {} s must be in (0, 1]", s.step_s));
        }
        if !(s.duration_s.is_finite() && s.duration_s >= 0.0 && s.duration_s / s.step_s <= 1e8) {
            return bad(&format!(
                "duration {} s must be >= 0 and at most 1e8 steps",
                s.duration_s
            ));
        }
        let (su, sw, lu, lw) = dryden_scales(s.intensity, s.altitude_m);
        let (tu, tw) = (lu / s.airspeed_m_s, lw / s.airspeed_m_s);
        let dt = s.step_s;
        // u: x' = -x/tau + n, y = sigma sqrt(2/tau) x
        let (pu, lu_c) = discretise(
            &DMatrix::from_element(1, 1, -1.0 / tu),
            &DVector::from_element(1, 1.0),
            dt,
        );
        // w: x1' = x2, x2' = -p^2 x1 - 2 p x2 + n, y = sigma tau^-1.5 (x1 + sqrt3 tau x2)
        let p = 1.0 / tw;
        let (pw, lw_c) = discretise(
            &DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -p * p, -2.0 * p]),
            &DVector::from_vec(vec![0.0, 1.0]),
            dt,
        );
        let cu = su * (2.0 / tu).sqrt();
        let cw = sw * tw.powf(-1.5);
        let n = (s.duration_s / dt).ceil() as usize + 1;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(s.seed);
        let mut normal = || -> f64 { StandardNormal.sample(&mut rng) };
        // start in the stationary distribution: run the filters for 10 time constants
        let (pu, lu_c) = (pu[(0, 0)], lu_c[(0, 0)]);
        let pw = nalgebra::Matrix2::from_fn(|i, j| pw[(i, j)]);
        let lw_c = nalgebra::Matrix2::from_fn(|i, j| lw_c[(i, j)]);
        let mut xu = 0.0;
        let mut xw = nalgebra::Vector2::zeros();
        let warm = ((10.0 * tu.max(tw)) / dt).ceil() as usize;
        let mut u = Vec::with_capacity(n);
        let mut w = Vec::with_capacity(n);
        for k in 0..warm + n {
            if k >= warm {
                u.push(cu * xu);
                w.push(cw * (xw[0] + 3f64.sqrt() * tw * xw[1]));
            }
            let nu = normal();
            let nw = nalgebra::Vector2::new(normal(), normal());
            xu = pu * xu + lu_c * nu;
            xw = pw * xw + lw_c * nw;
        }
        Ok(Turbulence {
            settings: *s,
            u_m_s: u,
            w_m_s: w,
        })
    }

    /// The field and its time derivative at time `t` (linear between samples).
    pub fn at(&self, t: f64) -> ([f64; 2], [f64; 2]) {
        let dt = self.settings.step_s;
        let n = self.u_m_s.len();
        if n == 0 {
            return ([0.0; 2], [0.0; 2]);
        }
        let x = (t / dt).max(0.0);
        let k = (x.floor() as usize).min(n - 1);
        if k + 1 >= n {
            return ([self.u_m_s[n - 1], self.w_m_s[n - 1]], [0.0; 2]);
        }
        let f = x - k as f64;
        let lerp = |v: &[f64]| v[k] + f * (v[k + 1] - v[k]);
        let slope = |v: &[f64]| (v[k + 1] - v[k]) / dt;
        (
            [lerp(&self.u_m_s), lerp(&self.w_m_s)],
            [slope(&self.u_m_s), slope(&self.w_m_s)],
        )
    }
}

/// A discrete 1-cosine gust (MIL-F-8785C form in time): `w = A/2 (1 - cos(pi t'/d))`
/// for `0 <= t' = t - start <= 2 d`: it rises to the peak `A` over the half length `d`
/// and falls back over the same time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Gust {
    /// Start time, s.
    pub start_s: f64,
    /// Half length (time to the peak), s.
    pub half_length_s: f64,
    /// Peak, earth axes (along X, up), m/s.
    pub peak_m_s: [f64; 2],
}

impl Gust {
    fn at(&self, t: f64) -> ([f64; 2], [f64; 2]) {
        let tt = t - self.start_s;
        let d = self.half_length_s;
        if !(tt > 0.0 && tt < 2.0 * d) {
            return ([0.0; 2], [0.0; 2]);
        }
        let a = std::f64::consts::PI / d;
        let s = 0.5 * (1.0 - (a * tt).cos());
        let ds = 0.5 * a * (a * tt).sin();
        (
            [self.peak_m_s[0] * s, self.peak_m_s[1] * s],
            [self.peak_m_s[0] * ds, self.peak_m_s[1] * ds],
        )
    }
}

/// Wind at one place and time, earth axes (along X, up).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WindSample {
    /// Wind, m/s.
    pub wind_m_s: [f64; 2],
    /// Rate of change at a fixed point, m/s^2.
    pub rate_m_s2: [f64; 2],
    /// Gradient with altitude (shear), 1/s.
    pub shear_1_s: [f64; 2],
}

/// A wind field: steady wind with a shear profile near the ground, gusts and
/// turbulence, all optional.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Wind {
    /// Steady wind at the reference height, earth axes (along X, up), m/s.
    pub steady_m_s: [f64; 2],
    /// Shear: the horizontal steady wind follows the 1/7 power law
    /// `w(h) = w_ref ((h + h0) / (h_ref + h0))^(1/7)` with `h = altitude + h_ground`;
    /// `None` = uniform. Reference height above the ground, m.
    pub shear_reference_height_m: Option<f64>,
    /// Height of the vehicle's H = 0 above the ground, m (for the shear profile).
    pub ground_offset_m: f64,
    /// Gusts.
    pub gusts: Vec<Gust>,
    /// Turbulence.
    pub turbulence: Option<Turbulence>,
}

/// Roughness length of the shear profile's regularisation (1/7 law blended to zero at
/// the ground), m.
const SHEAR_H0_M: f64 = 0.1;

impl Wind {
    /// A steady, uniform wind.
    pub fn steady(along_x_m_s: f64, up_m_s: f64) -> Self {
        Wind {
            steady_m_s: [along_x_m_s, up_m_s],
            ..Default::default()
        }
    }
    /// Whether the field is zero everywhere.
    pub fn is_calm(&self) -> bool {
        self.steady_m_s == [0.0, 0.0] && self.gusts.is_empty() && self.turbulence.is_none()
    }
    /// The wind at time `t` and altitude `h_m`.
    pub fn at(&self, t: f64, h_m: f64) -> WindSample {
        let mut s = WindSample::default();
        let (mut wx, mut shear) = (self.steady_m_s[0], 0.0);
        if let Some(href) = self.shear_reference_height_m {
            let z = (h_m + self.ground_offset_m).max(0.0) + SHEAR_H0_M;
            let zr = href + SHEAR_H0_M;
            let f = (z / zr).powf(1.0 / 7.0);
            shear = self.steady_m_s[0] * f / (7.0 * z);
            wx = self.steady_m_s[0] * f;
        }
        s.wind_m_s = [wx, self.steady_m_s[1]];
        s.shear_1_s = [shear, 0.0];
        for g in &self.gusts {
            let (w, r) = g.at(t);
            for i in 0..2 {
                s.wind_m_s[i] += w[i];
                s.rate_m_s2[i] += r[i];
            }
        }
        if let Some(tb) = &self.turbulence {
            let (w, r) = tb.at(t);
            for i in 0..2 {
                s.wind_m_s[i] += w[i];
                s.rate_m_s2[i] += r[i];
            }
        }
        s
    }
}

/// The state derivative of air-relative states in a wind (see the module docs): the
/// model's derivative with the wind's inertial terms and the ground track added.
pub fn derivative_in_wind(
    model: &(impl crate::Dynamics + ?Sized),
    wind: &Wind,
    t: f64,
    x: &crate::State,
    u: &crate::Control,
) -> (crate::StateDerivative, crate::Diagnostics) {
    let (mut xd, d) = model.derivative(x, u);
    if wind.is_calm() {
        return (xd, d);
    }
    let w = wind.at(t, x.h_m());
    let (st, ct) = x.theta_rad().sin_cos();
    let h_dot = xd.0[5] + w.wind_m_s[1];
    let dw = [
        w.rate_m_s2[0] + w.shear_1_s[0] * h_dot,
        w.rate_m_s2[1] + w.shear_1_s[1] * h_dot,
    ];
    let dwu = dw[0] * ct + dw[1] * st;
    let dww = dw[0] * st - dw[1] * ct;
    xd.0[0] -= dwu;
    xd.0[1] -= dww;
    xd.0[4] += w.wind_m_s[0];
    xd.0[5] = h_dot;
    (xd, d)
}
