//! CSV and JSON formats of trim grids and simulations (units in the column names).
use std::io::Write;
use tailsit_dynamics::sim::Sample;
use tailsit_dynamics::Diagnostics;
use tailsit_trim::constraints::ConstraintKind;
use tailsit_trim::grid::{GridPoint, TrimGrid};

/// Column names of a trim CSV, in order.
pub fn trim_columns() -> Vec<String> {
    let mut c: Vec<String> = [
        "airspeed_m_s",
        "gamma_deg",
        "hover",
        "status",
        "iterations",
        "evaluations",
        "residual",
        "feasible",
        "limiting",
        "alpha_deg",
        "theta_deg",
        "u_m_s",
        "w_m_s",
        "omega_rad_s",
        "elevator_deg",
        "throttle_v",
        "climb_rate_m_s",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    c.extend(diag_columns().iter().map(|s| s.to_string()));
    for k in ConstraintKind::ALL {
        c.push(format!("margin_{}_{}", k.name(), k.unit()));
    }
    c
}

/// Diagnostic columns (degrees for angles).
pub fn diag_columns() -> [&'static str; 18] {
    [
        "alpha_wing_free_deg",
        "alpha_wing_immersed_deg",
        "alpha_tail_deg",
        "alpha_tail_geometric_deg",
        "downwash_deg",
        "thrust_n",
        "prop_torque_nm",
        "inplane_force_n",
        "induced_velocity_m_s",
        "slipstream_speed_m_s",
        "motor_current_a",
        "electrical_power_w",
        "q_free_pa",
        "q_immersed_pa",
        "immersed_fraction",
        "tail_immersed_fraction",
        "pitch_moment_nm",
        "in_model_range",
    ]
}

fn diag_values(d: &Diagnostics) -> [f64; 18] {
    [
        d.alpha_wing_free_rad.to_degrees(),
        d.alpha_wing_immersed_rad.to_degrees(),
        d.alpha_tail_rad.to_degrees(),
        d.alpha_tail_geometric_rad.to_degrees(),
        d.downwash_rad.to_degrees(),
        d.thrust_n,
        d.prop_torque_nm,
        d.inplane_force_n,
        d.induced_velocity_m_s,
        d.slipstream_speed_m_s,
        d.motor_current_a,
        d.electrical_power_w,
        d.q_free_pa,
        d.q_immersed_pa,
        d.immersed_fraction,
        d.tail_immersed_fraction,
        d.pitch_moment_nm,
        d.in_model_range as u8 as f64,
    ]
}

/// A trim-CSV field: a number (None = empty: the solution of a non-converged point) or text.
#[derive(Debug, Clone, PartialEq)]
pub enum Field {
    /// A number (empty when None).
    Num(Option<f64>),
    /// Text (status, limiting constraint).
    Text(String),
}

impl Field {
    /// As written in the CSV.
    pub fn to_csv(&self) -> String {
        match self {
            Field::Num(Some(v)) => format!("{v}"),
            Field::Num(None) => String::new(),
            Field::Text(t) => t.clone(),
        }
    }
}

/// One trim point as typed fields in [`trim_columns`] order (non-converged points have
/// empty solution fields).
pub fn trim_fields(p: &GridPoint) -> Vec<Field> {
    let t = &p.trim;
    let ok = t.converged();
    let num = |v: f64| Field::Num(ok.then_some(v));
    let all = |v: f64| Field::Num(Some(v));
    let mut r = vec![
        all(t.airspeed_m_s),
        all(t.gamma_rad.to_degrees()),
        all(t.hover as u8 as f64),
        Field::Text(t.status.name().to_string()),
        all(t.iterations as f64),
        all(t.evaluations as f64),
        all(t.residual),
        all(p.feasible() as u8 as f64),
        Field::Text(if ok {
            p.margins.limiting().name().to_string()
        } else {
            String::new()
        }),
        num(if t.hover {
            f64::NAN
        } else {
            t.state.alpha_rad().to_degrees()
        }),
        num(t.state.theta_rad().to_degrees()),
        num(t.state.u_m_s()),
        num(t.state.w_m_s()),
        num(t.state.omega_rad_s()),
        num(t.control.elevator_rad().to_degrees()),
        num(t.control.throttle_v()),
        num(t.state.climb_rate_m_s()),
    ];
    r.extend(diag_values(&t.diag).iter().map(|v| num(*v)));
    r.extend(p.margins.values.iter().map(|v| num(*v)));
    r
}

/// One trim point as CSV fields.
pub fn trim_row(p: &GridPoint) -> Vec<String> {
    trim_fields(p).iter().map(Field::to_csv).collect()
}

/// Writes the grid as CSV, one row per point.
pub fn write_trim_csv(w: &mut impl Write, grid: &TrimGrid) -> std::io::Result<()> {
    write_trim_csv_header(w)?;
    write_trim_csv_rows(w, &grid.points)
}

/// Writes the header line of a trim CSV.
pub fn write_trim_csv_header(w: &mut impl Write) -> std::io::Result<()> {
    writeln!(w, "{}", trim_columns().join(","))
}

/// Writes trim points as CSV lines (streamed grids write one airspeed row at a time).
pub fn write_trim_csv_rows(w: &mut impl Write, points: &[GridPoint]) -> std::io::Result<()> {
    for p in points {
        writeln!(w, "{}", trim_row(p).join(","))?;
    }
    Ok(())
}

/// Column names of a simulation CSV.
pub fn sim_columns() -> Vec<String> {
    let mut c = vec![
        "time_s".to_string(),
        "u_m_s".into(),
        "w_m_s".into(),
        "theta_deg".into(),
        "q_deg_s".into(),
        "x_m".into(),
        "h_m".into(),
        "omega_rad_s".into(),
    ];
    c.extend(
        [
            "elevator_deg",
            "throttle_v",
            "airspeed_m_s",
            "alpha_deg",
            "gamma_deg",
            "climb_rate_m_s",
        ]
        .iter()
        .map(|s| s.to_string()),
    );
    c.extend(
        [
            "u_dot_m_s2",
            "w_dot_m_s2",
            "q_dot_rad_s2",
            "omega_dot_rad_s2",
        ]
        .iter()
        .map(|s| s.to_string()),
    );
    c.extend(diag_columns().iter().map(|s| s.to_string()));
    c
}

/// One simulation sample as CSV fields.
pub fn sim_row(s: &Sample) -> Vec<String> {
    sim_values(s).iter().map(|f| format!("{f}")).collect()
}

/// One simulation sample as numbers, in [`sim_columns`] order.
pub fn sim_values(s: &Sample) -> Vec<f64> {
    let x = &s.state;
    let mut v = vec![
        s.time_s,
        x.u_m_s(),
        x.w_m_s(),
        x.theta_rad().to_degrees(),
        x.q_rad_s().to_degrees(),
        x.x_m(),
        x.h_m(),
        x.omega_rad_s(),
        s.control.elevator_rad().to_degrees(),
        s.control.throttle_v(),
        x.airspeed_m_s(),
        x.alpha_rad().to_degrees(),
        x.gamma_rad().to_degrees(),
        x.climb_rate_m_s(),
        s.derivative.u_dot_m_s2(),
        s.derivative.w_dot_m_s2(),
        s.derivative.q_dot_rad_s2(),
        s.derivative.omega_dot_rad_s2(),
    ];
    v.extend(diag_values(&s.diag));
    v
}

/// Writes simulation samples as CSV (header and one row per sample).
pub fn write_sim_csv(w: &mut impl Write, samples: &[Sample]) -> std::io::Result<()> {
    writeln!(w, "{}", sim_columns().join(","))?;
    for s in samples {
        writeln!(w, "{}", sim_row(s).join(","))?;
    }
    Ok(())
}

/// Column names of a transition CSV.
pub fn transition_columns() -> Vec<String> {
    let mut c = sim_columns();
    c.extend(
        [
            "elevator_rate_deg_s",
            "throttle_rate_v_s",
            "margin_wing_stall_deg",
            "margin_tail_stall_deg",
            "margin_climb_rate_m_s",
        ]
        .iter()
        .map(|s| s.to_string()),
    );
    c
}

/// A transition node as a simulation sample (state derivative recomputed).
pub fn node_sample(
    v: &dyn tailsit_dynamics::Dynamics,
    n: &tailsit_transition::solve::Node,
) -> Sample {
    let (xd, diag) = v.derivative(&n.state, &n.control);
    Sample {
        time_s: n.time_s,
        state: n.state,
        control: n.control,
        derivative: xd,
        diag,
    }
}

/// Writes a transition's nodes as CSV.
pub fn write_transition_csv(
    w: &mut impl Write,
    v: &tailsit_dynamics::Vehicle,
    r: &tailsit_transition::TransitionResult,
) -> std::io::Result<()> {
    writeln!(w, "{}", transition_columns().join(","))?;
    let margins = r.margins(v);
    for (n, m) in r.nodes.iter().zip(&margins.nodes) {
        let s = node_sample(v, n);
        let mut row = sim_row(&s);
        for x in [
            n.rates[0].to_degrees(),
            n.rates[1],
            m.wing_stall_deg,
            m.tail_stall_deg,
            m.climb_rate_m_s,
        ] {
            row.push(format!("{x}"));
        }
        writeln!(w, "{}", row.join(","))?;
    }
    Ok(())
}

/// Columns of the stability-map CSV (`tailsit stability --csv`).
pub fn stability_columns() -> [&'static str; 8] {
    [
        "airspeed_m_s",
        "gamma_deg",
        "feasible",
        "max_real_1_s",
        "least_stable_imag_rad_s",
        "least_stable_mode",
        "unstable_modes",
        "regime",
    ]
}

/// Writes a stability map as CSV (one row per grid point; empty fields where a point
/// was not linearised).
pub fn write_stability_csv(
    w: &mut impl Write,
    map: &tailsit_linear::StabilityMap,
) -> std::io::Result<()> {
    writeln!(w, "{}", stability_columns().join(","))?;
    let num = |v: f64| Field::Num(Some(v).filter(|v| v.is_finite())).to_csv();
    for p in &map.points {
        writeln!(
            w,
            "{},{},{},{},{},{},{},{}",
            num(p.airspeed_m_s),
            num(p.gamma_deg),
            p.feasible,
            num(p.max_real_1_s),
            num(p.least_stable_imag_rad_s),
            p.least_stable.map(|k| k.name()).unwrap_or(""),
            if p.max_real_1_s.is_finite() {
                p.unstable_modes.to_string()
            } else {
                String::new()
            },
            p.regime.map(|r| r.name()).unwrap_or(""),
        )?;
    }
    Ok(())
}

/// The design summary as the lines `tailsit design` prints (and the report shows).
pub fn design_lines(d: &tailsit_linear::DesignSummary) -> Vec<String> {
    let f = |x: f64, p: usize| {
        if x.is_finite() {
            format!("{x:.p$}")
        } else {
            "-".to_string()
        }
    };
    let mut out = vec![
        format!("design summary: {} with {}", d.vehicle, d.hld),
        format!(
            "mass {} kg, weight {} N; wing span {} m, area {} m^2, aspect ratio {}, wing loading {} N/m^2",
            f(d.mass_kg, 3), f(d.weight_n, 2), f(d.wing_span_m, 3), f(d.wing_area_m2, 4),
            f(d.aspect_ratio, 2), f(d.wing_loading_n_m2, 1)
        ),
        format!("horizontal-tail volume {}", f(d.tail_volume, 3)),
        format!(
            "gear and other components: C_D {} on the wing area{}",
            f(d.gear_cd_on_wing_area, 4),
            if d.gear_components.is_empty() {
                String::new()
            } else {
                format!(
                    " (built up: {}; leakage and protuberances on top)",
                    d.gear_components
                        .iter()
                        .map(|(n, a)| format!("{n} {} cm^2", f(a * 1e4, 2)))
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            }
        ),
        format!(
            "static thrust at full throttle {} N (thrust/weight {}{})",
            f(d.static_thrust_n, 2),
            f(d.thrust_to_weight, 2),
            if d.static_thrust_in_model_range { "" } else { ", outside the propeller model's range" }
        ),
        format!(
            "hover: throttle {} V, {} A per motor, {} W, pitch {} deg",
            f(d.hover_throttle_v, 3), f(d.hover_current_a, 2), f(d.hover_power_w, 1), f(d.hover_pitch_deg, 2)
        ),
        format!(
            "level flight feasible from {} to {} m/s{}",
            f(d.level_speed_range_m_s[0], 2),
            f(d.level_speed_range_m_s[1], 2),
            if d.level_gaps_m_s.is_empty() {
                ", at every step".to_string()
            } else {
                format!(
                    ", not at {}",
                    d.level_gaps_m_s.iter().map(|g| format!("{}..{} m/s", g[0], g[1])).collect::<Vec<_>>().join(", ")
                )
            }
        ),
        format!("free-wing stall speed in level flight {} m/s", f(d.free_wing_stall_speed_m_s, 2)),
        format!(
            "best power-off glide (propellers folded): L/D {} at {} m/s (gamma {} deg)",
            f(d.best_glide_ratio, 2), f(d.best_glide_speed_m_s, 2), f(d.best_glide_gamma_deg, 2)
        ),
        "static margin along level flight (neutral point where dM/d alpha = 0, thrust held):".to_string(),
    ];
    for m in &d.static_margin {
        out.push(format!(
            "  {:>6} m/s: {:>7} % c (neutral point {} m behind the CG)",
            f(m.airspeed_m_s, 2),
            f(100.0 * m.static_margin, 1),
            f(m.neutral_point_aft_of_cg_m, 4)
        ));
    }
    let modes = |title: String, ms: &[tailsit_linear::Mode], out: &mut Vec<String>| {
        out.push(title);
        for m in ms
            .iter()
            .filter(|m| m.kind != tailsit_linear::ModeKind::AltitudeNeutral)
        {
            out.push(format!(
                "  {:<24} lambda {:>9.4} {:+9.4}i  wn {:>7.3} rad/s  zeta {:>6}  {}",
                m.kind.name(),
                m.real_1_s,
                m.imag_rad_s,
                m.natural_frequency_rad_s,
                f(m.damping_ratio, 3),
                if m.unstable() {
                    format!("doubles in {} s", f(m.time_to_double_s, 2))
                } else {
                    format!("halves in {} s", f(m.time_to_half_s, 2))
                }
            ));
        }
    };
    modes("hover modes:".into(), &d.hover_modes, &mut out);
    modes(
        format!(
            "modes in fast level flight ({} m/s):",
            f(d.cruise_airspeed_m_s, 2)
        ),
        &d.cruise_modes,
        &mut out,
    );
    out
}

/// Columns of a closed-loop flight CSV (`tailsit fly --csv`).
pub fn fly_columns() -> Vec<String> {
    let mut c: Vec<String> = ["time_s"].iter().map(|s| s.to_string()).collect();
    c.extend(tailsit_dynamics::State::NAMES.iter().map(|s| s.to_string()));
    c.extend(["elevator_rad", "throttle_v"].iter().map(|s| s.to_string()));
    c.extend(
        [
            "u_ref_m_s",
            "w_ref_m_s",
            "theta_ref_rad",
            "q_ref_rad_s",
            "h_ref_m",
            "omega_ref_rad_s",
            "airspeed_m_s",
            "airspeed_ref_m_s",
            "wind_x_m_s",
            "wind_up_m_s",
            "ground_vx_m_s",
            "ground_vup_m_s",
            "alpha_wing_immersed_deg",
            "alpha_tail_deg",
            "thrust_n",
            "motor_current_a",
        ]
        .iter()
        .map(|s| s.to_string()),
    );
    c
}

/// Writes the samples of a closed-loop flight as CSV.
pub fn write_fly_csv(
    w: &mut impl Write,
    samples: &[tailsit_fly::FlySample],
) -> std::io::Result<()> {
    writeln!(w, "{}", fly_columns().join(","))?;
    for s in samples {
        let r = &s.reference;
        let mut v: Vec<f64> = vec![s.time_s];
        v.extend(s.state.0.iter());
        v.extend(s.control.0.iter());
        v.extend([
            r.u_m_s(),
            r.w_m_s(),
            r.theta_rad(),
            r.q_rad_s(),
            r.h_m(),
            r.omega_rad_s(),
            s.state.airspeed_m_s(),
            r.airspeed_m_s(),
            s.wind_m_s[0],
            s.wind_m_s[1],
            s.ground_velocity_m_s[0],
            s.ground_velocity_m_s[1],
            s.diag.alpha_wing_immersed_rad.to_degrees(),
            s.diag.alpha_tail_rad.to_degrees(),
            s.diag.thrust_n,
            s.diag.motor_current_a,
        ]);
        let line: Vec<String> = v.iter().map(|x| format!("{x}")).collect();
        writeln!(w, "{}", line.join(","))?;
    }
    Ok(())
}
