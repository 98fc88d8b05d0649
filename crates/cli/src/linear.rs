//! `tailsit linearize`, `tailsit stability` and `tailsit design`.
use crate::common::{finite, input, load_vehicle, solver, Failure, GridArgs, VehicleArgs};
use anyhow::Context;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};
use tailsit_io::atomic::write_atomic;
use tailsit_linear::{LinearModel, LqrWeights, Mode};
use tailsit_trim::grid::{GridError, RunControl, TrimGrid};
use tailsit_trim::solver::TrimSettings;

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub(crate) struct LinearizeArgs {
    #[command(flatten)]
    pub(crate) vehicle: VehicleArgs,
    /// Airspeed of the trim, m/s.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) v: f64,
    /// Flight-path angle of the trim, deg (default 0).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub(crate) gamma: f64,
    /// Eliminate the motor state (omega' = 0): the reduced five-state model.
    #[arg(long)]
    pub(crate) reduced: bool,
    /// Write A, B, the modes, controllability and the LQR gain to this JSON file.
    #[arg(long)]
    pub(crate) json: Option<PathBuf>,
}

fn matrix_rows(m: &nalgebra::DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| m.row(i).iter().copied().collect())
        .collect()
}

fn print_matrix(
    name: &str,
    m: &nalgebra::DMatrix<f64>,
    rows: &[&str],
    cols: &[&str],
    prefix: &str,
) {
    say!("{name}:");
    let head: Vec<String> = cols.iter().map(|c| format!("{c:>13}")).collect();
    say!("{:>13}{}", "", head.join(""));
    for (i, r) in rows.iter().enumerate() {
        let vals: Vec<String> = m.row(i).iter().map(|v| format!("{v:>13.5e}")).collect();
        say!("{:>13}{}", format!("{prefix}{r}"), vals.join(""));
    }
}

fn print_modes(modes: &[Mode]) {
    say!(
        "{:<24} {:>10} {:>10} {:>9} {:>7} {:>8} {:>8}  {:<9} dominant states",
        "mode",
        "Re 1/s",
        "Im rad/s",
        "wn rad/s",
        "zeta",
        "t2 s",
        "t1/2 s",
        "ctrb"
    );
    let f = |x: f64| {
        if x.is_finite() {
            format!("{x:.3}")
        } else {
            "-".into()
        }
    };
    for m in modes {
        say!(
            "{:<24} {:>10.4} {:>10.4} {:>9.3} {:>7} {:>8} {:>8}  {:<9.2e} {}",
            m.kind.name(),
            m.real_1_s,
            m.imag_rad_s,
            m.natural_frequency_rad_s,
            f(m.damping_ratio),
            f(m.time_to_double_s),
            f(m.time_to_half_s),
            m.controllability,
            m.dominant_states.join(", ")
        );
    }
}

fn model_json(m: &LinearModel) -> Result<serde_json::Value, Failure> {
    let modes = tailsit_linear::modes(m).map_err(solver)?;
    let c = tailsit_linear::controllability(m);
    let lqr = tailsit_linear::lqr_model(m, &LqrWeights::default_for(m));
    Ok(serde_json::json!({
        "states": m.states, "inputs": tailsit_linear::INPUT_NAMES,
        "a": matrix_rows(&m.a), "b": matrix_rows(&m.b),
        "modes": modes, "controllability": c,
        "lqr": match lqr {
            Ok(l) => serde_json::json!({
                "weights": LqrWeights::default_for(m),
                "k": matrix_rows(&l.k),
                "closed_loop_eigenvalues": l.closed_loop_eigenvalues.iter().map(|z| [z.re, z.im]).collect::<Vec<_>>(),
                "relative_residual": l.relative_residual,
            }),
            Err(e) => serde_json::json!({ "error": e.to_string() }),
        },
    }))
}

fn write_json(p: &Path, doc: &serde_json::Value) -> Result<(), Failure> {
    write_atomic(p, |w| {
        serde_json::to_writer_pretty(&mut *w, doc).map_err(std::io::Error::other)
    })
    .with_context(|| format!("writing {}", p.display()))
    .map_err(input)?;
    say!("wrote {}", p.display());
    Ok(())
}

pub(crate) fn run_linearize(a: LinearizeArgs) -> Result<(), Failure> {
    let vehicle = load_vehicle(&a.vehicle)?;
    let v = finite("v", a.v)?;
    let g = finite("gamma", a.gamma)?;
    tailsit_trim::validate_point(v, g).map_err(input)?;
    let full = tailsit_linear::linearize_at(&vehicle, v, g.to_radians(), &TrimSettings::default())
        .map_err(solver)?;
    let m = if a.reduced {
        full.motor_residualised().map_err(solver)?
    } else {
        full.clone()
    };
    say!(
        "tailsit linearize at V = {v} m/s, gamma = {g} deg ({} with {}); regime: {}",
        vehicle.spec.name,
        vehicle.hld(),
        tailsit_linear::Regime::of(&m).name()
    );
    say!(
        "trim: alpha {:.3} deg, theta {:.3} deg, omega {:.1} rad/s, elevator {:.3} deg, throttle {:.3} V",
        m.state.alpha_rad().to_degrees(),
        m.state.theta_rad().to_degrees(),
        m.state.omega_rad_s(),
        m.control.elevator_rad().to_degrees(),
        m.control.throttle_v()
    );
    say!(
        "states {} (X left out: nothing depends on it){}",
        m.states.join(", "),
        if a.reduced {
            "; motor residualised (omega' = 0)"
        } else {
            ""
        }
    );
    print_matrix("A", &m.a, &m.states, &m.states, "d/dt ");
    print_matrix("B", &m.b, &m.states, &tailsit_linear::INPUT_NAMES, "d/dt ");
    let modes = tailsit_linear::modes(&m).map_err(solver)?;
    say!("modes (t2: time to double, t1/2: time to halve; ctrb: PBH controllability):");
    print_modes(&modes);
    let c = tailsit_linear::controllability(&m);
    say!(
        "controllability: rank {} of {} ({}), smallest relative singular value of the scaled controllability matrix {:.2e}",
        c.rank,
        c.states,
        if c.controllable() { "controllable" } else { "NOT controllable" },
        c.relative_smallest_singular_value
    );
    match tailsit_linear::lqr_model(&m, &LqrWeights::default_for(&m)) {
        Ok(l) => {
            let w = LqrWeights::default_for(&m);
            say!(
                "LQR (Bryson's rule, largest deviations {:?} in state units, inputs {:?}): u = -K dx",
                w.state_max, w.input_max
            );
            print_matrix("K", &l.k, &tailsit_linear::INPUT_NAMES, &m.states, "");
            let worst = l
                .closed_loop_eigenvalues
                .iter()
                .map(|z| z.re)
                .fold(f64::NEG_INFINITY, f64::max);
            say!("closed loop: slowest Re(lambda) {worst:.3} 1/s");
        }
        Err(e) => say!("LQR: {e}"),
    }
    if let Some(p) = &a.json {
        let mut doc = model_json(&m)?;
        doc["vehicle"] = serde_json::json!(vehicle.spec.name);
        doc["hld"] = serde_json::json!(vehicle.hld().name());
        doc["airspeed_m_s"] = serde_json::json!(v);
        doc["gamma_deg"] = serde_json::json!(g);
        doc["regime"] = serde_json::json!(tailsit_linear::Regime::of(&m).name());
        doc["trim_state"] = serde_json::json!(m.state.0.as_slice());
        doc["trim_control"] = serde_json::json!(m.control.0.as_slice());
        write_json(p, &doc)?;
    }
    Ok(())
}

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub(crate) struct StabilityArgs {
    #[command(flatten)]
    pub(crate) vehicle: VehicleArgs,
    #[command(flatten)]
    pub(crate) grid: GridArgs,
    /// Write one row per grid point to this CSV file.
    #[arg(long)]
    pub(crate) csv: Option<PathBuf>,
    /// Draw the stability map (SVG).
    #[arg(long)]
    pub(crate) plot: Option<PathBuf>,
    /// Draw the eigenvalues along the level-flight line (SVG).
    #[arg(long)]
    pub(crate) locus_plot: Option<PathBuf>,
}

pub(crate) fn run_stability(a: StabilityArgs) -> Result<(), Failure> {
    let vehicle = load_vehicle(&a.vehicle)?;
    let s = a.grid.settings()?;
    let bar = ProgressBar::new(s.n_airspeed() as u64);
    bar.set_style(
        ProgressStyle::with_template("trim {bar:40} {pos}/{len} airspeeds {elapsed}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let cancel = tailsit_cli::interrupt::install();
    let t0 = std::time::Instant::now();
    let ctl = RunControl {
        progress: &|n| bar.set_position(n as u64),
        cancel: Some(cancel),
    };
    let grid = TrimGrid::solve_with_control(&vehicle, &s, ctl);
    bar.finish_and_clear();
    let grid = match grid {
        Ok(g) => g,
        Err(GridError::Cancelled) => {
            return Err(Failure {
                code: 130,
                err: anyhow::anyhow!("interrupted: the grid was not finished, no file written"),
            })
        }
        Err(e) => return Err(solver(e)),
    };
    let pool = crate::common::worker_pool(a.grid.threads)?;
    let map = pool.install(|| tailsit_linear::stability_map(&vehicle, &grid));
    let locus = pool
        .install(|| {
            tailsit_linear::level_locus(&vehicle, s.airspeed_m_s[1], &TrimSettings::default())
        })
        .map_err(input)?;
    let elapsed = t0.elapsed().as_secs_f64();
    let lin = map.linearised().count();
    say!(
        "tailsit stability: {} with {} ({})",
        vehicle.spec.name,
        vehicle.hld(),
        vehicle.source.display()
    );
    say!(
        "grid: {} points, {} feasible trims linearised ({} failed), {} with an unstable mode; {:.2} s",
        map.points.len(),
        lin,
        map.failed,
        map.unstable_count(),
        elapsed
    );
    say!("level flight (gamma = 0): least stable mode (the neutral altitude mode left out)");
    say!(
        "{:>7} {:>9} {:<13} {:<24} {:>10} {:>10}",
        "V m/s",
        "feasible",
        "regime",
        "least stable",
        "Re 1/s",
        "Im rad/s"
    );
    for l in locus.iter().step_by(4) {
        match tailsit_linear::map::least_stable(&l.modes) {
            Some(m) => say!(
                "{:>7.2} {:>9} {:<13} {:<24} {:>10.4} {:>10.4}",
                l.airspeed_m_s,
                if l.feasible { "yes" } else { "no" },
                l.regime.map(|r| r.name()).unwrap_or("-"),
                m.kind.name(),
                m.real_1_s,
                m.imag_rad_s
            ),
            None => say!("{:>7.2} no trim", l.airspeed_m_s),
        }
    }
    if let Some(p) = &a.csv {
        write_atomic(p, |w| tailsit_io::output::write_stability_csv(w, &map))
            .with_context(|| format!("writing {}", p.display()))
            .map_err(input)?;
        say!("wrote {}", p.display());
    }
    if let Some(p) = &a.plot {
        let title = format!(
            "Least stable eigenvalue over the trim envelope ({})",
            vehicle.hld()
        );
        let svg = tailsit_io::plot::stability_map_svg(
            &tailsit_trim::GridSummary::from_grid(&grid),
            &map,
            &title,
        )
        .map_err(input)?;
        tailsit_io::plot::write_svg(p, &svg).map_err(input)?;
        say!("wrote {}", p.display());
    }
    if let Some(p) = &a.locus_plot {
        let title = format!(
            "Eigenvalues along level flight, 0..{} m/s ({})",
            s.airspeed_m_s[1],
            vehicle.hld()
        );
        let svg = tailsit_io::plot::level_locus_svg(&locus, &title).map_err(input)?;
        tailsit_io::plot::write_svg(p, &svg).map_err(input)?;
        say!("wrote {}", p.display());
    }
    Ok(())
}

#[derive(Args, Debug)]
pub(crate) struct DesignArgs {
    #[command(flatten)]
    pub(crate) vehicle: VehicleArgs,
    /// Write the summary to this JSON file.
    #[arg(long)]
    pub(crate) json: Option<PathBuf>,
}

pub(crate) fn run_design(a: DesignArgs) -> Result<(), Failure> {
    let vehicle = load_vehicle(&a.vehicle)?;
    let d = tailsit_linear::design_summary(&vehicle, &Default::default()).map_err(solver)?;
    for line in tailsit_io::output::design_lines(&d) {
        say!("{line}");
    }
    if let Some(p) = &a.json {
        write_json(p, &serde_json::to_value(&d).map_err(solver)?)?;
    }
    Ok(())
}
