//! `tailsit fly`: a closed-loop transition (or hover) in wind, once or as a Monte Carlo.
use crate::common::{input, load_vehicle, solver, Failure, VehicleArgs};
use anyhow::Context;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;
use tailsit_dynamics::wind::Intensity;
use tailsit_fly::{ControllerKind, Feedforward, FlightPlan, FlyError, Manoeuvre, WindSettings};
use tailsit_io::atomic::write_atomic;

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub(crate) struct FlyArgs {
    #[command(flatten)]
    pub(crate) vehicle: VehicleArgs,
    /// outbound (hover to forward flight), inbound, or hover.
    #[arg(long, default_value = "outbound")]
    pub(crate) direction: Manoeuvre,
    /// lqr (gain-scheduled, feed-forward), lqi (lqr with integral action on altitude and airspeed) or baseline (PX4-style pitch ramp).
    #[arg(long, default_value = "lqr")]
    pub(crate) controller: ControllerKind,
    /// Feed-forward: trim (the level trim family, ramped) or optimal (the fastest SQP transition).
    #[arg(long, default_value = "trim")]
    pub(crate) feedforward: Feedforward,
    /// Forward-flight speed, m/s.
    #[arg(long, default_value_t = 16.0)]
    pub(crate) speed: f64,
    /// Airspeed rate of the trim ramp, m/s^2.
    #[arg(long, default_value_t = 2.0)]
    pub(crate) rate: f64,
    /// Steady headwind, m/s (negative: tailwind).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub(crate) wind: f64,
    /// Steady vertical wind, m/s (up positive).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub(crate) wind_up: f64,
    /// Wind-shear profile: the steady wind is given at this height above the ground, m.
    #[arg(long)]
    pub(crate) shear_height: Option<f64>,
    /// Height of the start above the ground, m (shear and turbulence scales).
    #[arg(long, default_value_t = 10.0)]
    pub(crate) altitude: f64,
    /// Vertical 1-cosine gust peak, m/s.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub(crate) gust: f64,
    /// Gust start, s.
    #[arg(long, default_value_t = 2.0)]
    pub(crate) gust_start: f64,
    /// Dryden turbulence: light, moderate or severe.
    #[arg(long)]
    pub(crate) turbulence: Option<Intensity>,
    /// Turbulence seed (Monte Carlo run k uses seed + k).
    #[arg(long, default_value_t = 1)]
    pub(crate) seed: u64,
    /// Duration, s (default: the manoeuvre plus 5 s).
    #[arg(long)]
    pub(crate) duration: Option<f64>,
    /// Monte Carlo: fly this many runs over turbulence seeds and gust timings.
    #[arg(long)]
    pub(crate) runs: Option<usize>,
    /// Worker threads of the Monte Carlo (0 = all cores).
    #[arg(long, default_value_t = 0)]
    pub(crate) threads: usize,
    /// Write the flight as CSV.
    #[arg(long)]
    pub(crate) csv: Option<PathBuf>,
    /// Write the flight as MCAP (Foxglove; with /setpoint and /wind).
    #[arg(long)]
    pub(crate) mcap: Option<PathBuf>,
    /// Draw the flight (SVG).
    #[arg(long)]
    pub(crate) plot: Option<PathBuf>,
    /// Write the Monte Carlo summary and every run to this JSON file.
    #[arg(long)]
    pub(crate) json: Option<PathBuf>,
}

fn fly_failure(e: FlyError) -> Failure {
    match e {
        FlyError::Input(_) => input(e),
        FlyError::Cancelled => Failure {
            code: 130,
            err: anyhow::anyhow!("interrupted: no file written"),
        },
        FlyError::Dynamics(tailsit_dynamics::DynamicsError::Interrupted { .. }) => Failure {
            code: 130,
            err: anyhow::anyhow!("interrupted: no file written"),
        },
        e => solver(e),
    }
}

pub(crate) fn run_fly(a: FlyArgs) -> Result<(), Failure> {
    // the pool is built before the flights' preparation, so that a bad count is
    // reported at once
    let pool = match a.runs {
        Some(_) => Some(crate::common::worker_pool(a.threads)?),
        None => None,
    };
    let vehicle = load_vehicle(&a.vehicle)?;
    let plan = FlightPlan {
        manoeuvre: a.direction,
        controller: a.controller,
        feedforward: a.feedforward,
        speed_m_s: a.speed,
        rate_m_s2: a.rate,
        duration_s: a.duration,
        wind: WindSettings {
            headwind_m_s: a.wind,
            up_m_s: a.wind_up,
            shear_reference_height_m: a.shear_height,
            altitude_m: a.altitude,
            gust_up_m_s: a.gust,
            gust_start_s: a.gust_start,
            turbulence: a.turbulence,
            seed: a.seed,
            ..Default::default()
        },
        ..Default::default()
    };
    plan.validate().map_err(input)?;
    let cancel = tailsit_cli::interrupt::install();
    say!(
        "tailsit fly: {:?} with the {:?} controller ({:?} feed-forward) at {} m/s; {} with {}",
        a.direction,
        a.controller,
        a.feedforward,
        a.speed,
        vehicle.spec.name,
        vehicle.hld()
    );
    say!(
        "wind: headwind {} m/s, up {} m/s{}{}{}",
        a.wind,
        a.wind_up,
        a.shear_height
            .map(|h| format!(", 1/7-power shear from {h} m"))
            .unwrap_or_default(),
        if a.gust != 0.0 {
            format!(", 1-cosine gust {} m/s at {} s", a.gust, a.gust_start)
        } else {
            String::new()
        },
        a.turbulence
            .map(|i| format!(", {} Dryden turbulence (seed {})", i.name(), a.seed))
            .unwrap_or_default()
    );
    if let (Some(runs), Some(pool)) = (a.runs, pool) {
        let bar = ProgressBar::new(runs as u64);
        bar.set_style(
            ProgressStyle::with_template("fly {bar:40} {pos}/{len} runs {elapsed} eta {eta}")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        let t0 = std::time::Instant::now();
        let mc = pool
            .install(|| {
                tailsit_fly::monte_carlo_plan(
                    &vehicle,
                    &plan,
                    runs,
                    &|n| bar.set_position(n as u64),
                    Some(cancel),
                )
            })
            .map_err(fly_failure)?;
        bar.finish_and_clear();
        say!(
            "{} runs in {:.2} s: success rate {:.1} %",
            runs,
            t0.elapsed().as_secs_f64(),
            100.0 * mc.success_rate
        );
        say!(
            "{:<28} {:>9} {:>9} {:>9}",
            "percentiles",
            "5 %",
            "50 %",
            "95 %"
        );
        for (n, p) in [
            ("lowest altitude, m", mc.min_altitude_m),
            ("settle time, s", mc.settle_time_s),
            ("peak wing alpha, deg", mc.peak_alpha_wing_deg),
            ("peak |elevator|, deg", mc.peak_elevator_deg),
            ("peak throttle, V", mc.peak_throttle_v),
        ] {
            say!("{n:<28} {:>9.3} {:>9.3} {:>9.3}", p.p5, p.p50, p.p95);
        }
        let mut reasons: std::collections::BTreeMap<String, usize> = Default::default();
        for r in &mc.per_run {
            for f in &r.failures {
                *reasons
                    .entry(f.split(" at t =").next().unwrap_or(f).to_string())
                    .or_default() += 1;
            }
        }
        for (r, n) in reasons {
            say!("  failed: {r} ({n} runs)");
        }
        if let Some(p) = &a.json {
            let doc = serde_json::json!({"plan": plan, "summary": mc});
            write_atomic(p, |w| {
                serde_json::to_writer_pretty(&mut *w, &doc).map_err(std::io::Error::other)
            })
            .with_context(|| format!("writing {}", p.display()))
            .map_err(input)?;
            say!("wrote {}", p.display());
        }
        return Ok(());
    }
    let (prep, _wind, r) =
        tailsit_fly::fly_plan(&vehicle, &plan, Some(cancel)).map_err(fly_failure)?;
    say!(
        "{}: {:.2} s flown; final airspeed {:.2} m/s, altitude {:.2} m (lowest {:.2} m); peak wing alpha {:.1} deg, tail {:.1} deg; peak |elevator| {:.1} deg, throttle {:.2} V ({:.1} % of steps saturated); settled on the final airspeed at {:.2} s",
        if r.verdict.success { "success" } else { "FAILED" },
        prep.settings.duration_s, r.final_airspeed_m_s, r.final_altitude_m, r.min_altitude_m,
        r.peak_alpha_wing_deg, r.peak_tail_alpha_deg, r.peak_elevator_deg, r.peak_throttle_v,
        100.0 * r.saturated_fraction, r.settle_time_s
    );
    for f in &r.verdict.failures {
        say!("  failed: {f}");
    }
    if let Some(p) = &a.csv {
        write_atomic(p, |w| tailsit_io::output::write_fly_csv(w, &r.samples))
            .with_context(|| format!("writing {}", p.display()))
            .map_err(input)?;
        say!("wrote {}", p.display());
    }
    if let Some(p) = &a.mcap {
        let mut log = tailsit_io::mcap_log::McapLog::create_closed_loop(p)
            .with_context(|| format!("writing {}", p.display()))
            .map_err(input)?;
        for s in &r.samples {
            let smp = tailsit_dynamics::sim::Sample {
                time_s: s.time_s,
                state: s.state,
                control: s.control,
                derivative: Default::default(),
                diag: s.diag,
            };
            log.log_closed_loop(&smp, &s.reference, s.wind_m_s, s.ground_velocity_m_s)
                .map_err(input)?;
        }
        log.finish().map_err(input)?;
        say!("wrote {}", p.display());
    }
    if let Some(p) = &a.plot {
        let title = format!(
            "Closed-loop {:?} ({:?} controller, {})",
            a.direction,
            a.controller,
            vehicle.hld()
        );
        let svg = tailsit_io::plot::flight_svg(&r.samples, &title).map_err(input)?;
        tailsit_io::plot::write_svg(p, &svg).map_err(input)?;
        say!("wrote {}", p.display());
    }
    if !r.verdict.success {
        return Err(solver(anyhow::anyhow!(
            "the closed-loop flight failed its verdict"
        )));
    }
    Ok(())
}
