//! The design summary of a vehicle: what a designer checks at a glance.
//!
//! Geometry comes from the vehicle file; everything else is computed from the model:
//! - static margin and neutral point by `tailsit_trim::static_margin` (the neutral
//!   point is where dM/d(alpha) vanishes with throttle and shaft speed held) at level
//!   trims, not from the file's comments;
//! - static thrust at full throttle: the shaft speed at which the motor torque balances
//!   the propeller's at rest (bisection on `omega' = 0`);
//! - hover throttle, current and power from the hover trim;
//! - the level-flight speed range from the level trim family (feasible points);
//! - the free wing's stall speed: the lowest level-flight speed from which on the free
//!   (non-immersed) wing's angle of attack stays within its stall angles;
//! - best glide ratio and speed with the propellers stopped and folded (propulsion
//!   switched off): a glide trim (angle of attack, flight-path angle and elevator
//!   such that `U' = W' = Q' = 0`) solved by Newton with the exact Jacobian along the
//!   airspeed, unstalled and within the elevator limits;
//! - the modes in hover and in fast level flight.
use crate::linearize::linearize;
use crate::modes::{modes, Mode};
use crate::LinearError;
use serde::{Deserialize, Serialize};
use tailsit_aero::real::gradient;
use tailsit_dynamics::{Control, Dual4, Dynamics, ModelScalar, State, Vehicle};
use tailsit_trim::{static_margin, trim_family, Margins, TrimSettings};

/// Settings of the summary.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DesignSettings {
    /// Top of the level-flight speed range searched, m/s (default 20, the grid's).
    pub airspeed_max_m_s: f64,
    /// Step of the static-margin table, m/s (default 2: every 2 m/s from the free
    /// wing's stall speed to `airspeed_max_m_s`).
    pub margin_step_m_s: f64,
}

impl Default for DesignSettings {
    fn default() -> Self {
        DesignSettings {
            airspeed_max_m_s: 20.0,
            margin_step_m_s: 2.0,
        }
    }
}

impl DesignSettings {
    /// Checks the settings.
    pub fn validate(&self) -> Result<(), LinearError> {
        if !(self.airspeed_max_m_s.is_finite()
            && self.airspeed_max_m_s >= 1.0
            && self.airspeed_max_m_s <= 100.0)
        {
            return Err(LinearError::Input(format!(
                "airspeed_max_m_s = {} must be in 1..100",
                self.airspeed_max_m_s
            )));
        }
        if !(self.margin_step_m_s.is_finite() && self.margin_step_m_s >= 0.25) {
            return Err(LinearError::Input(format!(
                "margin_step_m_s = {} must be >= 0.25",
                self.margin_step_m_s
            )));
        }
        Ok(())
    }
}

/// Static margin at one level-flight trim.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MarginAt {
    /// Airspeed, m/s.
    pub airspeed_m_s: f64,
    /// Static margin, fraction of the reference chord (positive = stable; NaN past the
    /// lift peak or where the level trim failed).
    pub static_margin: f64,
    /// Neutral point behind the CG, m.
    pub neutral_point_aft_of_cg_m: f64,
}

/// The design summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignSummary {
    /// Vehicle name.
    pub vehicle: String,
    /// High-lift configuration.
    pub hld: String,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Weight, N.
    pub weight_n: f64,
    /// Wing span, m.
    pub wing_span_m: f64,
    /// Wing area, m^2.
    pub wing_area_m2: f64,
    /// Aspect ratio b^2/S.
    pub aspect_ratio: f64,
    /// Wing loading W/S, N/m^2.
    pub wing_loading_n_m2: f64,
    /// Horizontal-tail volume S_h l_h / (S c), l_h from the wing's to the tail's
    /// reference point.
    pub tail_volume: f64,
    /// Static margin along level flight.
    pub static_margin: Vec<MarginAt>,
    /// Static thrust of all propellers at full throttle, N.
    pub static_thrust_n: f64,
    /// Static thrust over weight at full throttle.
    pub thrust_to_weight: f64,
    /// Whether the full-throttle static point lies inside the propeller model's range.
    pub static_thrust_in_model_range: bool,
    /// Hover throttle, V (NaN if the hover does not trim).
    pub hover_throttle_v: f64,
    /// Hover current per motor, A.
    pub hover_current_a: f64,
    /// Hover electrical power of all motors, W.
    pub hover_power_w: f64,
    /// Hover pitch attitude, deg.
    pub hover_pitch_deg: f64,
    /// Lowest and highest feasible level-flight airspeed, m/s (NaN if none).
    pub level_speed_range_m_s: [f64; 2],
    /// Whether every level trim between them is feasible.
    pub level_range_continuous: bool,
    /// Airspeed bands inside that range where level flight is not feasible (the first
    /// and last infeasible step of each), m/s: the stall band of Fig. 2 for the clean
    /// wing.
    pub level_gaps_m_s: Vec<[f64; 2]>,
    /// Free-wing stall speed in level flight, m/s (NaN if the free wing stays stalled).
    pub free_wing_stall_speed_m_s: f64,
    /// Best power-off glide ratio L/D (NaN if no glide trims).
    pub best_glide_ratio: f64,
    /// Airspeed of the best glide, m/s.
    pub best_glide_speed_m_s: f64,
    /// Flight-path angle of the best glide, deg.
    pub best_glide_gamma_deg: f64,
    /// Modes of the hover trim.
    pub hover_modes: Vec<Mode>,
    /// The fast level-flight speed the cruise modes are taken at (the highest feasible
    /// level-flight speed), m/s.
    pub cruise_airspeed_m_s: f64,
    /// Modes in fast level flight.
    pub cruise_modes: Vec<Mode>,
}

fn static_thrust(v: &Vehicle) -> (f64, bool) {
    let thr = v.limits().throttle_v[1];
    let f = |om: f64| {
        let x = State::new(0.0, 0.0, std::f64::consts::FRAC_PI_2, 0.0, 0.0, 0.0, om);
        v.derivative(&x, &Control(nalgebra::SVector::from([0.0, thr])))
    };
    let (mut lo, mut hi) = (1.0, v.no_load_speed_rad_s(thr));
    if !(f(lo).0 .0[6] > 0.0 && f(hi).0 .0[6] < 0.0) {
        return (f64::NAN, false);
    }
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if f(mid).0 .0[6] > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let d = f(0.5 * (lo + hi)).1;
    (
        d.thrust_n * v.spec.propulsion.mounts.len() as f64,
        d.in_model_range,
    )
}

/// The glide residual `(U', W', Q')` at `(alpha, gamma, elevator)` and airspeed `v`.
fn glide_residual<T: ModelScalar>(model: &dyn Dynamics, v: f64, z: &[T; 3]) -> ([T; 3], bool) {
    let vv = T::cst(v);
    let x = [
        vv * z[0].cos(),
        vv * z[0].sin(),
        z[1] + z[0],
        T::cst(0.0),
        T::cst(0.0),
        T::cst(0.0),
        T::cst(0.0),
    ];
    let (f, d) = T::evaluate(model, &x, &[z[2], T::cst(0.0)]);
    ([f[0], f[1], f[3]], d.in_model_range)
}

/// Best power-off glide: (ratio, speed, gamma_deg).
fn best_glide(v: &Vehicle) -> (f64, f64, f64) {
    let mut glider = v.clone();
    glider.switches.propulsion = false;
    let lim = glider.limits();
    let (lo, hi) = lim.wing_stall_rad;
    let el = [
        lim.elevator_deg[0].to_radians(),
        lim.elevator_deg[1].to_radians(),
    ];
    let mut z = [5f64.to_radians(), -5f64.to_radians(), 0.0];
    let mut best = (f64::NAN, f64::NAN, f64::NAN);
    let mut speed = 30.0;
    // from fast to slow: the glide branch starts at small angles of attack
    while speed >= 3.0 {
        let mut ok = false;
        for _ in 0..30 {
            let zd: [Dual4; 3] = std::array::from_fn(|i| Dual4::from_re(z[i]).derivative(i));
            let (r, _) = glide_residual(&glider, speed, &zd);
            let rv: [f64; 3] = std::array::from_fn(|i| r[i].re);
            if rv.iter().map(|x| x.abs()).fold(0.0, f64::max) < 1e-10 {
                ok = true;
                break;
            }
            let j = nalgebra::Matrix3::from_fn(|i, k| gradient(&r[i])[k]);
            let Some(step) = j.lu().solve(&nalgebra::Vector3::from(rv)) else {
                break;
            };
            let mut t = 1.0;
            let norm = |r: &[f64; 3]| r.iter().map(|x| x * x).sum::<f64>();
            let n0 = norm(&rv);
            loop {
                let trial: [f64; 3] = std::array::from_fn(|i| z[i] - t * step[i]);
                let (rt, _) = glide_residual::<f64>(&glider, speed, &trial);
                if norm(&rt) < n0 || t < 1e-3 {
                    z = trial;
                    break;
                }
                t *= 0.5;
            }
        }
        if ok {
            let (_, in_range) = glide_residual::<f64>(&glider, speed, &z);
            let x = State::new(
                speed * z[0].cos(),
                speed * z[0].sin(),
                z[1] + z[0],
                0.0,
                0.0,
                0.0,
                0.0,
            );
            let d = glider
                .derivative(&x, &Control(nalgebra::SVector::from([z[2], 0.0])))
                .1;
            let unstalled = d.alpha_wing_free_rad >= lo && d.alpha_wing_free_rad <= hi;
            let elev_ok = z[2] >= el[0] && z[2] <= el[1];
            let ratio = -1.0 / z[1].tan();
            if in_range && unstalled && elev_ok && z[1] < 0.0 && !(ratio <= best.0) {
                best = (ratio, speed, z[1].to_degrees());
            }
        } else {
            z = [5f64.to_radians(), -5f64.to_radians(), 0.0];
        }
        speed -= 0.25;
    }
    best
}

/// The design summary of a vehicle (its configuration as loaded).
pub fn design_summary(v: &Vehicle, s: &DesignSettings) -> Result<DesignSummary, LinearError> {
    s.validate()?;
    let ts = TrimSettings::default();
    let spec = &v.spec;
    let g = spec.environment.g_m_s2;
    let mass = spec.mass.mass_kg;
    let weight = mass * g;
    let area = v.wing_area_m2();
    let c = spec.wing.chord_m;
    let l_h = spec.wing.x_m - spec.tail.x_m;
    let family = trim_family(v, s.airspeed_max_m_s, 0.0, &ts);
    let feasible: Vec<bool> = family
        .iter()
        .map(|p| p.converged() && Margins::at(v, p).feasible())
        .collect();
    let speeds: Vec<f64> = family
        .iter()
        .zip(&feasible)
        .filter(|(_, f)| **f)
        .map(|(p, _)| p.airspeed_m_s)
        .collect();
    let range = match (speeds.first(), speeds.last()) {
        (Some(a), Some(b)) => [*a, *b],
        _ => [f64::NAN, f64::NAN],
    };
    let continuous = family
        .iter()
        .zip(&feasible)
        .filter(|(p, _)| p.airspeed_m_s >= range[0] && p.airspeed_m_s <= range[1])
        .all(|(_, f)| *f);
    let mut level_gaps_m_s: Vec<[f64; 2]> = Vec::new();
    let mut open: Option<[f64; 2]> = None;
    for (p, f) in family.iter().zip(&feasible) {
        if p.airspeed_m_s < range[0] || p.airspeed_m_s > range[1] {
            continue;
        }
        match (f, &mut open) {
            (false, None) => open = Some([p.airspeed_m_s; 2]),
            (false, Some(g)) => g[1] = p.airspeed_m_s,
            (true, Some(g)) => {
                level_gaps_m_s.push(*g);
                open = None;
            }
            (true, None) => {}
        }
    }
    let (lo, hi) = v.limits().wing_stall_rad;
    let free_ok: Vec<bool> = family
        .iter()
        .map(|p| {
            !p.hover
                && p.converged()
                && p.diag.alpha_wing_free_rad >= lo
                && p.diag.alpha_wing_free_rad <= hi
        })
        .collect();
    let free_wing_stall_speed_m_s = match free_ok.iter().rposition(|ok| !ok) {
        Some(i) if i + 1 < family.len() => family[i + 1].airspeed_m_s,
        Some(_) => f64::NAN,
        None => family.get(1).map(|p| p.airspeed_m_s).unwrap_or(f64::NAN),
    };
    let mut static_margins = Vec::new();
    // along wing-borne level flight: from the free wing's stall speed up (below it the
    // wing's lift slope is small and the neutral point meaningless)
    let start = if free_wing_stall_speed_m_s.is_finite() {
        (free_wing_stall_speed_m_s / s.margin_step_m_s).ceil() * s.margin_step_m_s
    } else {
        s.airspeed_max_m_s
    };
    let mut sp = start.min(s.airspeed_max_m_s);
    while sp <= s.airspeed_max_m_s + 1e-9 {
        let p = family
            .iter()
            .min_by(|a, b| {
                (a.airspeed_m_s - sp)
                    .abs()
                    .total_cmp(&(b.airspeed_m_s - sp).abs())
            })
            .copied();
        let sm = p.map(|p| static_margin(v, &p)).unwrap_or(f64::NAN);
        static_margins.push(MarginAt {
            airspeed_m_s: sp,
            static_margin: sm,
            neutral_point_aft_of_cg_m: sm * c,
        });
        sp += s.margin_step_m_s;
    }
    let (static_thrust_n, static_in_range) = static_thrust(v);
    let hover = family.first().filter(|p| p.converged());
    let hover_modes = match hover {
        Some(p) => modes(&linearize(v, p)?)?,
        None => Vec::new(),
    };
    let cruise = family
        .iter()
        .zip(&feasible)
        .rev()
        .find(|(p, f)| **f && !p.hover)
        .map(|(p, _)| *p);
    let (cruise_airspeed_m_s, cruise_modes) = match cruise {
        Some(p) => (p.airspeed_m_s, modes(&linearize(v, &p)?)?),
        None => (f64::NAN, Vec::new()),
    };
    let (best_glide_ratio, best_glide_speed_m_s, best_glide_gamma_deg) = best_glide(v);
    let nan = f64::NAN;
    Ok(DesignSummary {
        vehicle: spec.name.clone(),
        hld: v.hld().name().to_string(),
        mass_kg: mass,
        weight_n: weight,
        wing_span_m: spec.wing.span_m,
        wing_area_m2: area,
        aspect_ratio: spec.wing.span_m.powi(2) / area,
        wing_loading_n_m2: weight / area,
        tail_volume: v.tail_area_m2() * l_h / (area * c),
        static_margin: static_margins,
        static_thrust_n,
        thrust_to_weight: static_thrust_n / weight,
        static_thrust_in_model_range: static_in_range,
        hover_throttle_v: hover.map(|p| p.control.throttle_v()).unwrap_or(nan),
        hover_current_a: hover.map(|p| p.diag.motor_current_a).unwrap_or(nan),
        hover_power_w: hover.map(|p| p.diag.electrical_power_w).unwrap_or(nan),
        hover_pitch_deg: hover
            .map(|p| p.state.theta_rad().to_degrees())
            .unwrap_or(nan),
        level_speed_range_m_s: range,
        level_range_continuous: continuous,
        level_gaps_m_s,
        free_wing_stall_speed_m_s,
        best_glide_ratio,
        best_glide_speed_m_s,
        best_glide_gamma_deg,
        hover_modes,
        cruise_airspeed_m_s,
        cruise_modes,
    })
}
