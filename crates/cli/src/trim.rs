//! `tailsit trim`: one trim point in full, or the envelope grid streamed to files.
use crate::common::{finite, input, load_vehicle, solver, Failure, GridArgs, VehicleArgs};
use anyhow::Context;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;
use tailsit_dynamics::Vehicle;
use tailsit_io::atomic::write_atomic;
use tailsit_io::atomic::AtomicFile;
use tailsit_io::output;
use tailsit_trim::grid::{GridError, RunControl, TrimGrid, STREAM_BATCH_ROWS};
use tailsit_trim::solver::TrimSettings;
use tailsit_trim::GridSummary;

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub(crate) struct TrimArgs {
    #[command(flatten)]
    pub(crate) vehicle: VehicleArgs,
    /// Solve one point at this airspeed, m/s (with --gamma).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) v: Option<f64>,
    /// Flight-path angle of the single point, deg (default 0; needs --v: the grid's range
    /// is --gamma-range).
    #[arg(long, allow_hyphen_values = true, requires = "v")]
    pub(crate) gamma: Option<f64>,
    #[command(flatten)]
    pub(crate) grid: GridArgs,
    /// Write every grid point to this CSV file.
    #[arg(long)]
    pub(crate) csv: Option<PathBuf>,
    /// Write the envelope lines and summary to this JSON file.
    #[arg(long)]
    pub(crate) json: Option<PathBuf>,
    /// Draw the envelope figure (SVG).
    #[arg(long)]
    pub(crate) plot: Option<PathBuf>,
    /// Also report hover and vertical descent (1 and 2 m/s) over a point in this steady
    /// headwind, m/s, and the largest headwind for each; with --plot the envelope is
    /// drawn over the ground (ground speed and ground-relative climb rate).
    #[arg(long)]
    pub(crate) wind: Option<f64>,
}

pub(crate) fn run_trim(a: TrimArgs) -> Result<(), Failure> {
    let vehicle = load_vehicle(&a.vehicle)?;
    if let Some(w) = a.wind {
        let w = finite("wind", w)?;
        if !(0.0..=30.0).contains(&w) {
            return Err(input(anyhow::anyhow!(
                "--wind {w} m/s must be a headwind in 0..30"
            )));
        }
        wind_report(&vehicle, w);
    }
    if let Some(v) = a.v {
        let v = finite("v", v)?;
        let g = finite("gamma", a.gamma.unwrap_or(0.0))?;
        tailsit_trim::validate_point(v, g).map_err(input)?;
        return trim_point(&vehicle, v, g);
    }
    let s = a.grid.settings()?;
    let nv = s.n_airspeed();
    let bar = ProgressBar::new(nv as u64);
    bar.set_style(
        ProgressStyle::with_template("trim {bar:40} {pos}/{len} airspeeds {elapsed}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let t0 = std::time::Instant::now();
    let cancel = tailsit_cli::interrupt::install();
    // rows stream into the CSV (a temporary file, renamed when the grid is done) and a
    // row-by-row summary: memory stays bounded however fine the grid
    let mut csv = match &a.csv {
        Some(p) => {
            let mut f = AtomicFile::create(p)
                .with_context(|| format!("writing {}", p.display()))
                .map_err(input)?;
            output::write_trim_csv_header(f.writer())
                .with_context(|| format!("writing {}", p.display()))
                .map_err(input)?;
            Some((p.clone(), f))
        }
        None => None,
    };
    let mut summary = GridSummary::new(&s);
    let ctl = RunControl {
        progress: &|n| bar.set_position(n as u64),
        cancel: Some(cancel),
    };
    let solved = TrimGrid::solve_streaming(&vehicle, &s, ctl, STREAM_BATCH_ROWS, &mut |i, row| {
        if let Some((p, f)) = &mut csv {
            output::write_trim_csv_rows(f.writer(), row).map_err(|cause| GridError::Write {
                path: p.clone(),
                cause,
            })?;
        }
        summary.push_row(i, row)
    });
    bar.finish_and_clear();
    match solved {
        Ok(()) => {}
        Err(GridError::Cancelled) => {
            return Err(Failure {
                code: 130,
                err: anyhow::anyhow!("interrupted: the grid was not finished, no file written"),
            })
        }
        Err(e @ (GridError::Output(_) | GridError::Write { .. })) => return Err(input(e)),
        Err(e) => return Err(solver(e)),
    }
    let elapsed = t0.elapsed().as_secs_f64();
    let env = &summary.envelope;
    let (conv, feas, npoints) = (summary.converged, summary.feasible, summary.points);
    say!(
        "tailsit trim: {} with {} ({})",
        vehicle.spec.name,
        vehicle.hld(),
        vehicle.source.display()
    );
    say!(
        "grid: V {}..{} m/s step {}, gamma {}..{} deg step {}; {} points, {} converged, {} feasible; {:.2} s",
        s.airspeed_m_s[0], s.airspeed_m_s[1], s.airspeed_step_m_s, s.gamma_deg[0], s.gamma_deg[1], s.gamma_step_deg, npoints, conv, feas, elapsed
    );
    say!(
        "{:>8} {:>10} {:>10} {:>12} {:>6}  limiting (lowest gamma)",
        "V m/s",
        "gmin deg",
        "gmax deg",
        "descent m/s",
        "level"
    );
    let every = ((1.0 / s.airspeed_step_m_s).round() as usize).max(1);
    for r in env.iter().step_by(every) {
        let f = |x: f64| {
            if x.is_nan() {
                "-".to_string()
            } else {
                format!("{x:.1}")
            }
        };
        say!(
            "{:>8.2} {:>10} {:>10} {:>12} {:>6}  {}",
            r.airspeed_m_s,
            f(r.gamma_min_deg),
            f(r.gamma_max_deg),
            f(r.max_descent_rate_m_s),
            if r.level_feasible { "yes" } else { "no" },
            r.limiting_low
                .map(|k| k.name())
                .unwrap_or("no feasible trim")
        );
    }
    if let Some((p, f)) = csv {
        f.commit()
            .with_context(|| format!("writing {}", p.display()))
            .map_err(input)?;
        say!("wrote {}", p.display());
    }
    if let Some(p) = &a.json {
        let lines: serde_json::Map<String, serde_json::Value> = tailsit_trim::ConstraintKind::ALL
            .iter()
            .filter(|k| k.bounds_feasibility())
            .map(|k| {
                (
                    k.name().to_string(),
                    serde_json::to_value(summary.constraint_line(*k)).unwrap_or_default(),
                )
            })
            .collect();
        let doc = serde_json::json!({
            "vehicle": vehicle.spec.name, "hld": vehicle.hld().name(), "settings": s,
            "points": npoints, "converged": conv, "feasible": feas, "solve_time_s": elapsed,
            "envelope": env, "constraint_lines_v_m_s_gamma_deg": lines,
        });
        write_atomic(p, |w| {
            serde_json::to_writer_pretty(&mut *w, &doc).map_err(std::io::Error::other)
        })
        .with_context(|| format!("writing {}", p.display()))
        .map_err(input)?;
        say!("wrote {}", p.display());
    }
    if let Some(p) = &a.plot {
        match a.wind.filter(|w| *w != 0.0) {
            Some(w) => {
                let title = format!(
                    "Trims over the ground in a {w} m/s headwind ({})",
                    vehicle.hld()
                );
                let svg = tailsit_io::plot::trim_envelope_svg_in_wind(&summary, &title, w)
                    .map_err(input)?;
                tailsit_io::plot::write_svg(p, &svg).map_err(input)?;
            }
            None => {
                let title = format!("Trimmed pitch attitude and constraints ({})", vehicle.hld());
                tailsit_io::plot::write_trim_envelope_svg(p, &summary, &title).map_err(input)?;
            }
        }
        say!("wrote {}", p.display());
    }
    if let Some(b) = tailsit_cli::interrupt::peak_rss_bytes() {
        say!("peak memory (resident): {:.1} MiB", b as f64 / 1048576.0);
    }
    Ok(())
}

fn wind_report(vehicle: &Vehicle, w: f64) {
    let ts = TrimSettings::default();
    say!(
        "in a steady {w} m/s headwind ({} with {}), facing the wind:",
        vehicle.spec.name,
        vehicle.hld()
    );
    let lims = tailsit_trim::wind_limits(vehicle, &[0.0, 1.0, 2.0], 20.0f64.max(w), 0.5, &ts);
    for l in &lims {
        let p = tailsit_trim::hover_in_wind(vehicle, w, l.descent_rate_m_s, &ts);
        let what = if l.descent_rate_m_s == 0.0 {
            "hover over a point".to_string()
        } else {
            format!("vertical descent at {} m/s", l.descent_rate_m_s)
        };
        say!(
            "  {what}: trim at {:.2} m/s, gamma {:.1} deg: {}{}; feasible in every headwind up to {} m/s{}",
            p.airspeed_m_s,
            p.gamma_deg,
            if p.feasible { "feasible" } else { "NOT feasible" },
            p.limiting.filter(|_| !p.feasible).map(|k| format!(" ({})", k.name())).unwrap_or_default(),
            l.largest_wind_m_s,
            l.limited_by.map(|k| format!(" (then {})", k.name())).unwrap_or_default()
        );
    }
}

fn trim_point(vehicle: &Vehicle, v: f64, g: f64) -> Result<(), Failure> {
    let p = tailsit_trim::trim_from_hover(vehicle, v, g.to_radians(), &TrimSettings::default());
    let m = tailsit_trim::Margins::at(vehicle, &p);
    say!(
        "tailsit trim at V = {v} m/s, gamma = {g} deg ({} with {})",
        vehicle.spec.name,
        vehicle.hld()
    );
    say!(
        "status: {} after {} iterations, {} evaluations, residual {:.2e}",
        p.status.name(),
        p.iterations,
        p.evaluations,
        p.residual
    );
    if !p.converged() {
        return Err(solver(anyhow::anyhow!(
            "no trim found at V = {v} m/s, gamma = {g} deg: {}",
            p.status.name()
        )));
    }
    let x = &p.state;
    let d = &p.diag;
    if p.hover {
        say!("hover: gamma is meaningless at V = 0 (reported as asked)");
    }
    say!(
        "alpha {:.3} deg, theta {:.3} deg, U {:.3} m/s, W {:.3} m/s",
        x.alpha_rad().to_degrees(),
        x.theta_rad().to_degrees(),
        x.u_m_s(),
        x.w_m_s()
    );
    say!(
        "omega {:.1} rad/s ({:.0} rpm), elevator {:.3} deg, throttle {:.3} V",
        x.omega_rad_s(),
        x.omega_rad_s() * 60.0 / std::f64::consts::TAU,
        p.control.elevator_rad().to_degrees(),
        p.control.throttle_v()
    );
    say!(
        "thrust {:.3} N per propeller, motor current {:.2} A per motor, electrical power {:.1} W",
        d.thrust_n,
        d.motor_current_a,
        d.electrical_power_w
    );
    say!(
        "main wing alpha: free {:.2} deg, immersed {:.2} deg ({:.0} % immersed, slipstream {:.2} m/s); tail alpha {:.2} deg (geometric {:.2}); downwash {:.2} deg",
        d.alpha_wing_free_rad.to_degrees(), d.alpha_wing_immersed_rad.to_degrees(), 100.0 * d.immersed_fraction, d.slipstream_speed_m_s,
        d.alpha_tail_rad.to_degrees(), d.alpha_tail_geometric_rad.to_degrees(), d.downwash_rad.to_degrees()
    );
    say!(
        "dynamic pressure: free {:.2} Pa, immersed {:.2} Pa",
        d.q_free_pa,
        d.q_immersed_pa
    );
    say!("constraint margins (positive = satisfied):");
    for (k, val) in tailsit_trim::ConstraintKind::ALL.iter().zip(m.values) {
        say!(
            "  {:<20} {:>9.3} {}{}",
            k.name(),
            val,
            k.unit(),
            if k.bounds_feasibility() {
                ""
            } else {
                "  (reported only)"
            }
        );
    }
    say!(
        "feasible: {} (limiting: {})",
        if m.feasible() { "yes" } else { "no" },
        m.limiting().name()
    );
    Ok(())
}
