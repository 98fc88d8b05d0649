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
    /// Drag coefficient of the gear and other components on the wing area (the paper's
    /// `C_Dg`, given or built up: `tailsit_dynamics::spec::GearSpec`).
    pub gear_cd_on_wing_area: f64,
    /// The build-up's components: name and drag area `count * cd * area`, m^2 (empty
    /// when the coefficient is given directly).
    pub gear_components: Vec<(String, f64)>,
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

/// The free wing's stall speed in level flight along a level trim family: the lowest
/// airspeed from which on the free (non-immersed) wing's angle of attack stays within
/// its stall angles (NaN if it never does).
fn free_wing_stall_speed(v: &Vehicle, family: &[tailsit_trim::TrimPoint]) -> f64 {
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
    match free_ok.iter().rposition(|ok| !ok) {
        Some(i) if i + 1 < family.len() => family[i + 1].airspeed_m_s,
        Some(_) => f64::NAN,
        None => family.get(1).map(|p| p.airspeed_m_s).unwrap_or(f64::NAN),
    }
}

/// The static margin at the family's trim nearest to `airspeed_m_s`.
fn margin_at(v: &Vehicle, family: &[tailsit_trim::TrimPoint], airspeed_m_s: f64) -> MarginAt {
    let p = family
        .iter()
        .min_by(|a, b| {
            (a.airspeed_m_s - airspeed_m_s)
                .abs()
                .total_cmp(&(b.airspeed_m_s - airspeed_m_s).abs())
        })
        .copied();
    let sm = p.map(|p| static_margin(v, &p)).unwrap_or(f64::NAN);
    MarginAt {
        airspeed_m_s,
        static_margin: sm,
        neutral_point_aft_of_cg_m: sm * v.spec.wing.chord_m,
    }
}

/// A CG rule: the static margin in clean level flight is at least `min_static_margin`
/// at every airspeed of a `step_m_s` grid from `stall_speed_factor` times the free
/// wing's level-flight stall speed to `top_speed_m_s`. The reference vehicle's CG is
/// placed by the default (data/vehicles/README.md, "Design rules for the parasite drag
/// and the CG"): 5 % c (the low end of Raymer's 5..15 %), from 1.2 V_s to 20 m/s,
/// every 0.5 m/s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MarginRule {
    /// Smallest static margin allowed, fraction of the wing chord.
    pub min_static_margin: f64,
    /// The grid starts at this multiple of the free wing's stall speed.
    pub stall_speed_factor: f64,
    /// The grid's top, m/s.
    pub top_speed_m_s: f64,
    /// The grid's step, m/s.
    pub step_m_s: f64,
}

impl Default for MarginRule {
    fn default() -> Self {
        MarginRule {
            min_static_margin: 0.05,
            stall_speed_factor: 1.2,
            top_speed_m_s: 20.0,
            step_m_s: 0.5,
        }
    }
}

/// A vehicle's static margins on a [`MarginRule`]'s grid.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MarginCheck {
    /// Free wing's stall speed in level flight, m/s.
    pub free_wing_stall_speed_m_s: f64,
    /// The margins on the grid (from the first grid speed at or above
    /// `stall_speed_factor * free_wing_stall_speed_m_s`).
    pub margins: Vec<MarginAt>,
    /// The smallest of them (NaN where a level trim failed: the rule is then not met).
    pub min_static_margin: f64,
    /// Whether the rule is met.
    pub met: bool,
}

/// The static margins of `v` (clean, as loaded: the caller picks the configuration) on
/// the rule's grid.
pub fn margin_check(v: &Vehicle, rule: &MarginRule) -> Result<MarginCheck, LinearError> {
    if !(rule.step_m_s >= 0.1
        && rule.stall_speed_factor >= 1.0
        && rule.top_speed_m_s.is_finite()
        && rule.top_speed_m_s <= 100.0
        && rule.min_static_margin.is_finite())
    {
        return Err(LinearError::Input(format!(
            "margin rule {rule:?}: need step_m_s >= 0.1, stall_speed_factor >= 1, top_speed_m_s <= 100"
        )));
    }
    let family = trim_family(v, rule.top_speed_m_s, 0.0, &TrimSettings::default());
    let vs = free_wing_stall_speed(v, &family);
    if !vs.is_finite() {
        return Ok(MarginCheck {
            free_wing_stall_speed_m_s: vs,
            margins: Vec::new(),
            min_static_margin: f64::NAN,
            met: false,
        });
    }
    let first = (rule.stall_speed_factor * vs / rule.step_m_s - 1e-9).ceil() * rule.step_m_s;
    let n = ((rule.top_speed_m_s - first) / rule.step_m_s + 1e-9)
        .floor()
        .max(-1.0) as i64
        + 1;
    let margins: Vec<MarginAt> = (0..n)
        .map(|k| margin_at(v, &family, first + k as f64 * rule.step_m_s))
        .collect();
    let min = margins
        .iter()
        .map(|m| m.static_margin)
        .fold(f64::INFINITY, |a, b| {
            if b.is_nan() || a.is_nan() {
                f64::NAN
            } else {
                a.min(b)
            }
        });
    Ok(MarginCheck {
        free_wing_stall_speed_m_s: vs,
        met: !margins.is_empty() && min >= rule.min_static_margin,
        margins,
        min_static_margin: min,
    })
}

/// The most aft CG meeting `rule`: the forward shift of the CG, m (negative = aft),
/// on a grid of `round_m` (the first grid shift, searched from the file's CG, at which
/// the rule is met while one step further aft it is not), with the margins there.
/// Searches at most `max_shift_m` either way.
pub fn most_aft_cg(
    v: &Vehicle,
    rule: &MarginRule,
    round_m: f64,
    max_shift_m: f64,
) -> Result<(f64, MarginCheck), LinearError> {
    if !(round_m > 0.0 && max_shift_m >= round_m && max_shift_m <= 1.0) {
        return Err(LinearError::Input(format!(
            "CG search: need 0 < round_m ({round_m}) <= max_shift_m ({max_shift_m}) <= 1 m"
        )));
    }
    let at = |shift: f64| -> Result<MarginCheck, LinearError> {
        let mut spec = v.spec.clone();
        spec.move_cg_forward(shift);
        let mut moved = Vehicle::build(spec, &v.source)
            .map_err(|e| LinearError::Input(format!("CG moved forward by {shift} m: {e}")))?;
        moved.switches = v.switches;
        margin_check(&moved, rule)
    };
    let steps = (max_shift_m / round_m).round() as i64;
    let here = at(0.0)?;
    if here.met {
        // move aft while the rule holds
        let mut best = (0.0, here);
        for k in 1..=steps {
            let c = at(-(k as f64) * round_m)?;
            if !c.met {
                return Ok(best);
            }
            best = (-(k as f64) * round_m, c);
        }
        Ok(best)
    } else {
        for k in 1..=steps {
            let c = at(k as f64 * round_m)?;
            if c.met {
                return Ok((k as f64 * round_m, c));
            }
        }
        Err(LinearError::Input(format!(
            "no CG within {max_shift_m} m forward of the file's meets the margin rule"
        )))
    }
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
    let free_wing_stall_speed_m_s = free_wing_stall_speed(v, &family);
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
        static_margins.push(margin_at(v, &family, sp));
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
        gear_cd_on_wing_area: spec.gear.cd_on_wing_area(area),
        gear_components: spec
            .gear
            .components
            .iter()
            .map(|c| (c.name.clone(), c.drag_area_m2()))
            .collect(),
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
