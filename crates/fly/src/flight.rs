//! The closed-loop simulation in wind, its verdict, and the Monte Carlo.
//!
//! RK4 at `step_s` with the command computed at the start of every step and held
//! over it (a digital controller at 1/step_s), the wind entering through
//! [`tailsit_dynamics::wind::derivative_in_wind`] at every stage.
//!
//! # Verdict (success)
//! Written from Table 2 and the paper's constraints before any run: over the whole
//! flight the horizontal tail's angle of attack stays within its limits (+-15 deg),
//! the pitch angle within -10..100 deg and the immersed main wing within its stall
//! angles (Table 1); and at the end the airspeed is within 1 m/s of the reference's
//! final airspeed, the pitch rate below 0.1 rad/s and the altitude within 2 m of the
//! reference's. Throttle and elevator cannot leave their limits (the commands are
//! clamped); the time they spend saturated is reported. The paper's minimum rate of
//! climb (0 m/s) is a constraint of the open-loop optimisation; in turbulence the
//! instantaneous climb rate changes sign with every gust, so the closed loop
//! reports the altitude lost instead.
use crate::controller::Controller;
use crate::reference::Reference;
use crate::schedule::GainSchedule;
use crate::FlyError;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicBool, Ordering};
use tailsit_dynamics::integrate::{step_with_first_stage, Method};
use tailsit_dynamics::wind::{derivative_in_wind, Wind};
use tailsit_dynamics::{Control, Diagnostics, Dynamics, State};

/// Settings of a flight.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FlySettings {
    /// Duration, s (default 10).
    pub duration_s: f64,
    /// Integration and control step, s (default 0.001).
    pub step_s: f64,
    /// Keep every n-th sample (default 10).
    pub log_every: usize,
}

impl Default for FlySettings {
    fn default() -> Self {
        FlySettings {
            duration_s: 10.0,
            step_s: 1e-3,
            log_every: 10,
        }
    }
}

impl FlySettings {
    /// Checks the settings.
    pub fn validate(&self) -> Result<(), FlyError> {
        if !(self.duration_s.is_finite() && self.duration_s > 0.0 && self.duration_s <= 3600.0) {
            return Err(FlyError::Input(format!(
                "duration {} s must be in (0, 3600]",
                self.duration_s
            )));
        }
        if !(self.step_s.is_finite() && self.step_s >= 1e-5 && self.step_s <= 0.02) {
            return Err(FlyError::Input(format!(
                "step {} s must be in 1e-5..0.02",
                self.step_s
            )));
        }
        if self.log_every == 0 {
            return Err(FlyError::Input("log_every must be >= 1".into()));
        }
        Ok(())
    }
}

/// One logged sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlySample {
    /// Time, s.
    pub time_s: f64,
    /// State (U, W air-relative; X, H over the ground).
    pub state: State,
    /// Command.
    pub control: Control,
    /// Reference state.
    pub reference: State,
    /// Wind, earth axes (along X, up), m/s.
    pub wind_m_s: [f64; 2],
    /// Ground velocity (along X, up), m/s.
    pub ground_velocity_m_s: [f64; 2],
    /// Diagnostics.
    pub diag: Diagnostics,
}

/// Success and the reasons against it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Verdict {
    /// Whether every rule held.
    pub success: bool,
    /// The rules that did not, with when and by how much.
    pub failures: Vec<String>,
}

/// A flown trajectory and its measures.
#[derive(Debug, Clone, PartialEq)]
pub struct FlightResult {
    /// Logged samples.
    pub samples: Vec<FlySample>,
    /// The verdict.
    pub verdict: Verdict,
    /// Largest immersed-wing angle of attack, deg.
    pub peak_alpha_wing_deg: f64,
    /// Largest |tail angle of attack|, deg.
    pub peak_tail_alpha_deg: f64,
    /// Lowest altitude reached, m (start 0).
    pub min_altitude_m: f64,
    /// Final altitude, m.
    pub final_altitude_m: f64,
    /// Largest |elevator|, deg.
    pub peak_elevator_deg: f64,
    /// Largest throttle, V.
    pub peak_throttle_v: f64,
    /// Fraction of steps with a saturated command.
    pub saturated_fraction: f64,
    /// Final airspeed, m/s.
    pub final_airspeed_m_s: f64,
    /// Time at which the airspeed first came within 1 m/s of the final reference
    /// airspeed and stayed there, s (NaN if never).
    pub settle_time_s: f64,
}

/// Flies `reference` from `x0` with `controller` in `wind`.
pub fn fly(
    model: &dyn Dynamics,
    sched: &GainSchedule,
    controller: &mut Controller,
    reference: &Reference,
    wind: &Wind,
    x0: &State,
    s: &FlySettings,
    cancel: Option<&AtomicBool>,
) -> Result<FlightResult, FlyError> {
    s.validate()?;
    if !x0.is_finite() {
        return Err(FlyError::Input(format!(
            "initial state is not finite: {x0}"
        )));
    }
    let lim = model.limits();
    let n = (s.duration_s / s.step_s).round() as usize;
    let h = s.step_s;
    let mut x = *x0;
    let mut samples = Vec::with_capacity(n / s.log_every + 2);
    let (mut peak_aw, mut peak_ta, mut min_h) = (f64::NEG_INFINITY, 0.0f64, f64::INFINITY);
    let (mut peak_e, mut peak_thr, mut saturated) = (0.0f64, f64::NEG_INFINITY, 0usize);
    let mut failures: Vec<String> = Vec::new();
    let mut fail_once = |what: &str, t: f64, v: f64| {
        if !failures.iter().any(|f| f.starts_with(what)) {
            failures.push(format!("{what} at t = {t:.2} s ({v:.2})"));
        }
    };
    let (lo, hi) = lim.wing_stall_rad;
    let el = [
        lim.elevator_deg[0].to_radians(),
        lim.elevator_deg[1].to_radians(),
    ];
    let (_, _, v_final) = reference.at(sched, reference.duration_s() + s.duration_s);
    let mut settle = f64::NAN;
    for k in 0..=n {
        let t = k as f64 * h;
        if k % 1000 == 0 && cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
            return Err(FlyError::Cancelled);
        }
        // climb rate over the ground (kinematics (6) plus the wind)
        let (st, ct) = x.theta_rad().sin_cos();
        let climb = x.u_m_s() * st - x.w_m_s() * ct + wind.at(t, x.h_m()).wind_m_s[1];
        let u = controller.command(sched, reference, &lim, t, &x, climb, h);
        let (xd, d) = derivative_in_wind(model, wind, t, &x, &u);
        if !xd.is_finite() {
            return Err(FlyError::Dynamics(
                tailsit_dynamics::DynamicsError::NonFinite {
                    time_s: t,
                    state: x.to_string(),
                    what: "closed-loop state derivative".into(),
                },
            ));
        }
        if u.elevator_rad() <= el[0]
            || u.elevator_rad() >= el[1]
            || u.throttle_v() <= lim.throttle_v[0]
            || u.throttle_v() >= lim.throttle_v[1]
        {
            saturated += 1;
        }
        peak_aw = peak_aw.max(d.alpha_wing_immersed_rad.to_degrees());
        peak_ta = peak_ta.max(d.alpha_tail_rad.to_degrees().abs());
        min_h = min_h.min(x.h_m());
        peak_e = peak_e.max(u.elevator_rad().to_degrees().abs());
        peak_thr = peak_thr.max(u.throttle_v());
        let ta = d.alpha_tail_rad.to_degrees();
        if ta < lim.tail_alpha_deg[0] || ta > lim.tail_alpha_deg[1] {
            fail_once("tail angle of attack outside its limits", t, ta);
        }
        let th = x.theta_rad().to_degrees();
        if th < lim.pitch_deg[0] || th > lim.pitch_deg[1] {
            fail_once("pitch outside its limits", t, th);
        }
        if d.alpha_wing_immersed_rad < lo || d.alpha_wing_immersed_rad > hi {
            fail_once(
                "immersed wing stalled",
                t,
                d.alpha_wing_immersed_rad.to_degrees(),
            );
        }
        let vnow = x.airspeed_m_s();
        if (vnow - v_final).abs() <= 1.0 {
            if settle.is_nan() {
                settle = t;
            }
        } else {
            settle = f64::NAN;
        }
        if k % s.log_every == 0 || k == n {
            let w = wind.at(t, x.h_m());
            let (xr, _, _) = reference.at(sched, t);
            samples.push(FlySample {
                time_s: t,
                state: x,
                control: u,
                reference: xr,
                wind_m_s: w.wind_m_s,
                ground_velocity_m_s: [xd.0[4], xd.0[5]],
                diag: d,
            });
        }
        if k == n {
            break;
        }
        let mut f = |tt: f64, y: &nalgebra::SVector<f64, 7>| {
            derivative_in_wind(model, wind, tt, &State(*y), &u)
                .0
                .to_vector()
        };
        // the derivative at (t, x) evaluated above for the diagnostics is RK4's first
        // stage: the same step with three more evaluations instead of four
        x = State(step_with_first_stage(
            Method::Rk4,
            &mut f,
            t,
            &x.0,
            h,
            &xd.to_vector(),
        ));
    }
    let (xr_end, _, _) = reference.at(sched, s.duration_s);
    let tend = s.duration_s;
    if (x.airspeed_m_s() - v_final).abs() > 1.0 {
        fail_once(
            "final airspeed more than 1 m/s from the reference",
            tend,
            x.airspeed_m_s(),
        );
    }
    if x.q_rad_s().abs() > 0.1 {
        fail_once("final pitch rate above 0.1 rad/s", tend, x.q_rad_s());
    }
    if (x.h_m() - xr_end.h_m()).abs() > 2.0 {
        fail_once(
            "final altitude more than 2 m from the reference",
            tend,
            x.h_m(),
        );
    }
    Ok(FlightResult {
        verdict: Verdict {
            success: failures.is_empty(),
            failures,
        },
        samples,
        peak_alpha_wing_deg: peak_aw,
        peak_tail_alpha_deg: peak_ta,
        min_altitude_m: min_h,
        final_altitude_m: x.h_m(),
        peak_elevator_deg: peak_e,
        peak_throttle_v: peak_thr,
        saturated_fraction: saturated as f64 / (n + 1) as f64,
        final_airspeed_m_s: x.airspeed_m_s(),
        settle_time_s: settle,
    })
}

/// Percentiles (5, 50, 95) of a measure over the runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Percentiles {
    /// 5th percentile.
    pub p5: f64,
    /// Median.
    pub p50: f64,
    /// 95th percentile.
    pub p95: f64,
}

fn percentiles(mut v: Vec<f64>) -> Percentiles {
    v.retain(|x| x.is_finite());
    v.sort_by(f64::total_cmp);
    let q = |p: f64| {
        if v.is_empty() {
            return f64::NAN;
        }
        let i = (p * (v.len() - 1) as f64).round() as usize;
        v[i]
    };
    Percentiles {
        p5: q(0.05),
        p50: q(0.5),
        p95: q(0.95),
    }
}

/// One Monte Carlo run's measures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunMeasures {
    /// Run index.
    pub run: usize,
    /// Success.
    pub success: bool,
    /// Failures.
    pub failures: Vec<String>,
    /// Lowest altitude, m.
    pub min_altitude_m: f64,
    /// Time to settle on the final airspeed, s.
    pub settle_time_s: f64,
    /// Peak immersed-wing angle of attack, deg.
    pub peak_alpha_wing_deg: f64,
    /// Peak |elevator|, deg.
    pub peak_elevator_deg: f64,
    /// Peak throttle, V.
    pub peak_throttle_v: f64,
}

/// The Monte Carlo summary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MonteCarloSummary {
    /// Runs.
    pub runs: usize,
    /// Fraction of successful runs.
    pub success_rate: f64,
    /// Lowest altitude over each run, m.
    pub min_altitude_m: Percentiles,
    /// Settle time, s.
    pub settle_time_s: Percentiles,
    /// Peak immersed-wing angle of attack, deg.
    pub peak_alpha_wing_deg: Percentiles,
    /// Peak |elevator|, deg.
    pub peak_elevator_deg: Percentiles,
    /// Peak throttle, V.
    pub peak_throttle_v: Percentiles,
    /// Every run, in run order.
    pub per_run: Vec<RunMeasures>,
}

/// Runs `runs` flights with the wind of `make_wind(run)` (e.g. a turbulence seed and a
/// gust timing derived from the run index), in parallel; the result depends only on
/// the inputs, not on the thread count (every run is independent and collected in
/// run order).
pub fn monte_carlo(
    model: &dyn Dynamics,
    sched: &GainSchedule,
    controller: &Controller,
    reference: &Reference,
    make_wind: &(dyn Fn(usize) -> Result<Wind, FlyError> + Sync),
    x0: &State,
    runs: usize,
    s: &FlySettings,
    progress: &(dyn Fn(usize) + Sync),
    cancel: Option<&AtomicBool>,
) -> Result<MonteCarloSummary, FlyError> {
    if runs == 0 || runs > 1_000_000 {
        return Err(FlyError::Input(format!("runs = {runs} must be in 1..1e6")));
    }
    let done = std::sync::atomic::AtomicUsize::new(0);
    let per_run: Vec<RunMeasures> = (0..runs)
        .into_par_iter()
        .map(|i| {
            let wind = make_wind(i)?;
            let mut c = controller.clone();
            let r = fly(
                model,
                sched,
                &mut c,
                reference,
                &wind,
                x0,
                &FlySettings {
                    log_every: usize::MAX,
                    ..*s
                },
                cancel,
            )?;
            progress(done.fetch_add(1, Ordering::Relaxed) + 1);
            Ok(RunMeasures {
                run: i,
                success: r.verdict.success,
                failures: r.verdict.failures,
                min_altitude_m: r.min_altitude_m,
                settle_time_s: r.settle_time_s,
                peak_alpha_wing_deg: r.peak_alpha_wing_deg,
                peak_elevator_deg: r.peak_elevator_deg,
                peak_throttle_v: r.peak_throttle_v,
            })
        })
        .collect::<Result<_, FlyError>>()?;
    let col = |f: fn(&RunMeasures) -> f64| percentiles(per_run.iter().map(f).collect());
    Ok(MonteCarloSummary {
        runs,
        success_rate: per_run.iter().filter(|r| r.success).count() as f64 / runs as f64,
        min_altitude_m: col(|r| r.min_altitude_m),
        settle_time_s: col(|r| r.settle_time_s),
        peak_alpha_wing_deg: col(|r| r.peak_alpha_wing_deg),
        peak_elevator_deg: col(|r| r.peak_elevator_deg),
        peak_throttle_v: col(|r| r.peak_throttle_v),
        per_run,
    })
}
