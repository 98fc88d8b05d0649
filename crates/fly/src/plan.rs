//! A flight described by its settings, the one way the CLI (`tailsit fly`) and the
//! wheel (`tailsit.fly`) build a closed-loop flight: manoeuvre, controller,
//! feed-forward, wind and turbulence.
use crate::controller::{Baseline, BaselineSettings, Controller, ControllerKind};
use crate::flight::{fly, monte_carlo, FlightResult, FlySettings, MonteCarloSummary};
use crate::reference::Reference;
use crate::schedule::GainSchedule;
use crate::FlyError;
use serde::{Deserialize, Serialize};
use std::sync::atomic::AtomicBool;
use tailsit_dynamics::wind::{Gust, Intensity, Turbulence, TurbulenceSettings, Wind};
use tailsit_dynamics::{Dynamics, State, Vehicle};

/// The manoeuvre.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Manoeuvre {
    /// Hover to forward flight at the plan's speed.
    Outbound,
    /// Forward flight to hover.
    Inbound,
    /// Hold the hover.
    Hover,
}

impl std::str::FromStr for Manoeuvre {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "outbound" => Ok(Manoeuvre::Outbound),
            "inbound" => Ok(Manoeuvre::Inbound),
            "hover" => Ok(Manoeuvre::Hover),
            _ => Err(format!(
                "unknown manoeuvre '{s}' (outbound, inbound or hover)"
            )),
        }
    }
}

/// Where the feed-forward comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Feedforward {
    /// The level trim family, ramped at `rate_m_s2`.
    Trim,
    /// The optimal (fastest) transition of the SQP.
    Optimal,
}

impl std::str::FromStr for Feedforward {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "trim" => Ok(Feedforward::Trim),
            "optimal" => Ok(Feedforward::Optimal),
            _ => Err(format!("unknown feed-forward '{s}' (trim or optimal)")),
        }
    }
}

/// The wind of a flight.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WindSettings {
    /// Steady headwind, m/s (negative: tailwind; default 0).
    pub headwind_m_s: f64,
    /// Steady vertical wind, m/s (up positive; default 0).
    pub up_m_s: f64,
    /// Height above the ground at which the steady wind is given; with it the wind
    /// follows the 1/7 power law with height (default none: uniform).
    pub shear_reference_height_m: Option<f64>,
    /// Height of the start above the ground, m (shear profile and Dryden scales; default 10).
    pub altitude_m: f64,
    /// Vertical 1-cosine gust peak, m/s (default 0: none).
    pub gust_up_m_s: f64,
    /// Gust start, s (default 2; the Monte Carlo draws it per run over the manoeuvre).
    pub gust_start_s: f64,
    /// Gust half length, s (default 0.5).
    pub gust_half_length_s: f64,
    /// Dryden turbulence (default none).
    pub turbulence: Option<Intensity>,
    /// Seed of the turbulence (the Monte Carlo's run k uses seed + k; default 1).
    pub seed: u64,
}

impl Default for WindSettings {
    fn default() -> Self {
        WindSettings {
            headwind_m_s: 0.0,
            up_m_s: 0.0,
            shear_reference_height_m: None,
            altitude_m: 10.0,
            gust_up_m_s: 0.0,
            gust_start_s: 2.0,
            gust_half_length_s: 0.5,
            turbulence: None,
            seed: 1,
        }
    }
}

/// A closed-loop flight plan.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FlightPlan {
    /// Manoeuvre (default outbound).
    pub manoeuvre: Manoeuvre,
    /// Controller (default LQR).
    pub controller: ControllerKind,
    /// Feed-forward (default trim).
    pub feedforward: Feedforward,
    /// Forward-flight speed, m/s (default 16, the transitions').
    pub speed_m_s: f64,
    /// Airspeed rate of the trim ramp, m/s^2 (default 2).
    pub rate_m_s2: f64,
    /// Duration, s (default: the manoeuvre plus 5 s).
    pub duration_s: Option<f64>,
    /// Step, s (default 0.001).
    pub step_s: f64,
    /// Log every n-th step (default 10).
    pub log_every: usize,
    /// Wind.
    pub wind: WindSettings,
}

impl Default for FlightPlan {
    fn default() -> Self {
        FlightPlan {
            manoeuvre: Manoeuvre::Outbound,
            controller: ControllerKind::Lqr,
            feedforward: Feedforward::Trim,
            speed_m_s: 16.0,
            rate_m_s2: 2.0,
            duration_s: None,
            step_s: 1e-3,
            log_every: 10,
            wind: WindSettings::default(),
        }
    }
}

/// A plan made ready to fly: the schedule, the reference, the start and the settings.
#[derive(Debug, Clone)]
pub struct Prepared {
    /// The gain schedule.
    pub schedule: GainSchedule,
    /// The reference.
    pub reference: Reference,
    /// The start state.
    pub start: State,
    /// The controller in its initial state.
    pub controller: Controller,
    /// Flight settings.
    pub settings: FlySettings,
}

impl FlightPlan {
    /// Checks the plan.
    pub fn validate(&self) -> Result<(), FlyError> {
        let bad = |m: String| Err(FlyError::Input(m));
        if !(self.speed_m_s.is_finite() && (2.0..=24.0).contains(&self.speed_m_s)) {
            return bad(format!("speed {} m/s must be in 2..24", self.speed_m_s));
        }
        if !(self.rate_m_s2.is_finite() && self.rate_m_s2 > 0.0 && self.rate_m_s2 <= 20.0) {
            return bad(format!(
                "airspeed rate {} m/s^2 must be in (0, 20]",
                self.rate_m_s2
            ));
        }
        let w = &self.wind;
        for (n, v) in [
            ("headwind", w.headwind_m_s),
            ("vertical wind", w.up_m_s),
            ("gust", w.gust_up_m_s),
        ] {
            if !(v.is_finite() && v.abs() <= 30.0) {
                return bad(format!("{n} {v} m/s must be within +-30"));
            }
        }
        if !(w.altitude_m.is_finite() && w.altitude_m >= 0.0 && w.altitude_m <= 300.0) {
            return bad(format!("altitude {} m must be in 0..300", w.altitude_m));
        }
        if !(w.gust_half_length_s.is_finite()
            && w.gust_half_length_s > 0.0
            && w.gust_start_s.is_finite())
        {
            return bad("the gust needs a finite start and a positive half length".into());
        }
        if let Some(h) = w.shear_reference_height_m {
            if !(h.is_finite() && h > 0.0) {
                return bad(format!("shear reference height {h} m must be > 0"));
            }
        }
        if let Some(d) = self.duration_s {
            if !(d.is_finite() && d > 0.0) {
                return bad(format!("duration {d} s must be > 0"));
            }
        }
        Ok(())
    }

    /// Builds the schedule, the reference (solving the optimal transition when asked),
    /// the start and the settings.
    pub fn prepare(&self, vehicle: &Vehicle) -> Result<Prepared, FlyError> {
        self.validate()?;
        let schedule = GainSchedule::level(vehicle, self.speed_m_s)?;
        let v = schedule.top_m_s();
        let (reference, start) = match (self.manoeuvre, self.feedforward) {
            (Manoeuvre::Hover, _) => (Reference::Hold { airspeed_m_s: 0.0 }, schedule.trim(0.0).0),
            (m, Feedforward::Trim) => {
                let (from, to) = if m == Manoeuvre::Outbound {
                    (0.0, v)
                } else {
                    (v, 0.0)
                };
                (
                    Reference::Ramp {
                        from_m_s: from,
                        to_m_s: to,
                        rate_m_s2: self.rate_m_s2,
                    },
                    schedule.trim(from).0,
                )
            }
            (m, Feedforward::Optimal) => {
                let settings = tailsit_transition::TransitionSettings {
                    direction: if m == Manoeuvre::Outbound {
                        tailsit_transition::Direction::Outbound
                    } else {
                        tailsit_transition::Direction::Inbound
                    },
                    speed_m_s: self.speed_m_s,
                    ..Default::default()
                };
                let r = tailsit_transition::solve_transition(
                    vehicle,
                    settings,
                    Default::default(),
                    &mut |_| {},
                )
                .map_err(|e| FlyError::Schedule(format!("optimal transition: {e}")))?;
                if !matches!(
                    r.status,
                    tailsit_transition::SqpStatus::Optimal
                        | tailsit_transition::SqpStatus::Acceptable
                ) {
                    return Err(FlyError::Schedule(format!(
                        "the optimal transition did not converge ({})",
                        r.status.name()
                    )));
                }
                let x0 = r.nodes[0].state;
                (Reference::optimal(&r), x0)
            }
        };
        let duration_s = self.duration_s.unwrap_or(reference.duration_s() + 5.0);
        let settings = FlySettings {
            duration_s,
            step_s: self.step_s,
            log_every: self.log_every,
        };
        settings.validate()?;
        let controller = match self.controller {
            ControllerKind::Lqr => Controller::Lqr,
            ControllerKind::Lqi => Controller::Lqi {
                int_h: 0.0,
                int_v: 0.0,
            },
            ControllerKind::Baseline => {
                Controller::Baseline(Baseline::new(BaselineSettings::default()))
            }
        };
        Ok(Prepared {
            schedule,
            reference,
            start,
            controller,
            settings,
        })
    }

    /// The wind of Monte Carlo run `run` (run 0 is the plan's own wind): turbulence seed
    /// `seed + run`, and for `run > 0` the gust start drawn uniformly over the
    /// manoeuvre from the same seed.
    pub fn wind_for_run(&self, p: &Prepared, run: usize) -> Result<Wind, FlyError> {
        let w = &self.wind;
        let seed = w.seed.wrapping_add(run as u64);
        let mut wind = Wind {
            steady_m_s: [-w.headwind_m_s, w.up_m_s],
            shear_reference_height_m: w.shear_reference_height_m,
            ground_offset_m: w.altitude_m,
            ..Default::default()
        };
        if w.gust_up_m_s != 0.0 {
            let start = if run == 0 {
                w.gust_start_s
            } else {
                // SplitMix64 of the seed: a uniform number in [0, 1)
                let mut z = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
                z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
                z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
                z ^= z >> 31;
                (z >> 11) as f64 / (1u64 << 53) as f64 * p.reference.duration_s().max(1.0)
            };
            wind.gusts.push(Gust {
                start_s: start,
                half_length_s: w.gust_half_length_s,
                peak_m_s: [0.0, w.gust_up_m_s],
            });
        }
        if let Some(i) = w.turbulence {
            wind.turbulence = Some(Turbulence::generate(&TurbulenceSettings {
                intensity: i,
                altitude_m: w.altitude_m,
                airspeed_m_s: self.speed_m_s.max(1.0),
                seed,
                duration_s: p.settings.duration_s,
                step_s: 0.01,
            })?);
        }
        Ok(wind)
    }
}

/// Flies a plan once (its own wind, run 0).
pub fn fly_plan(
    vehicle: &Vehicle,
    plan: &FlightPlan,
    cancel: Option<&AtomicBool>,
) -> Result<(Prepared, Wind, FlightResult), FlyError> {
    let p = plan.prepare(vehicle)?;
    let wind = plan.wind_for_run(&p, 0)?;
    let mut c = p.controller.clone();
    let r = fly(
        vehicle,
        &p.schedule,
        &mut c,
        &p.reference,
        &wind,
        &p.start,
        &p.settings,
        cancel,
    )?;
    Ok((p, wind, r))
}

/// Flies a plan `runs` times over turbulence seeds and gust timings.
pub fn monte_carlo_plan(
    vehicle: &Vehicle,
    plan: &FlightPlan,
    runs: usize,
    progress: &(dyn Fn(usize) + Sync),
    cancel: Option<&AtomicBool>,
) -> Result<MonteCarloSummary, FlyError> {
    let p = plan.prepare(vehicle)?;
    let make = |i: usize| plan.wind_for_run(&p, i);
    let model: &dyn Dynamics = vehicle;
    monte_carlo(
        model,
        &p.schedule,
        &p.controller,
        &p.reference,
        &make,
        &p.start,
        runs,
        &p.settings,
        progress,
        cancel,
    )
}
