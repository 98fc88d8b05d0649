//! What the controller tracks.
use crate::schedule::GainSchedule;
use tailsit_dynamics::{Control, State};
use tailsit_transition::TransitionResult;

/// A reference trajectory: state, control (feed-forward) and the scheduling airspeed
/// at each time.
#[derive(Debug, Clone, PartialEq)]
pub enum Reference {
    /// Hold a trim (hover or any level trim of the schedule) at altitude 0.
    Hold {
        /// Airspeed of the held trim, m/s.
        airspeed_m_s: f64,
    },
    /// Along the level trim family at a constant rate of airspeed change, from one
    /// airspeed to another, then hold (feed-forward from the trims; altitude 0).
    Ramp {
        /// Start airspeed, m/s.
        from_m_s: f64,
        /// End airspeed, m/s.
        to_m_s: f64,
        /// Rate of airspeed change, m/s^2 (> 0).
        rate_m_s2: f64,
    },
    /// An optimal transition's nodes (feed-forward from the SQP), then hold its end.
    Optimal {
        /// Node times, s.
        time_s: Vec<f64>,
        /// Node states.
        states: Vec<State>,
        /// Node controls.
        controls: Vec<Control>,
    },
}

impl Reference {
    /// The reference of an optimal transition.
    pub fn optimal(r: &TransitionResult) -> Self {
        Reference::Optimal {
            time_s: r.nodes.iter().map(|n| n.time_s).collect(),
            states: r.nodes.iter().map(|n| n.state).collect(),
            controls: r.nodes.iter().map(|n| n.control).collect(),
        }
    }

    /// How long the manoeuvre lasts before the final hold, s.
    pub fn duration_s(&self) -> f64 {
        match self {
            Reference::Hold { .. } => 0.0,
            Reference::Ramp {
                from_m_s,
                to_m_s,
                rate_m_s2,
            } => (to_m_s - from_m_s).abs() / rate_m_s2,
            Reference::Optimal { time_s, .. } => time_s.last().copied().unwrap_or(0.0),
        }
    }

    /// Reference state (X is not tracked), control and scheduling airspeed at `t`.
    pub fn at(&self, sched: &GainSchedule, t: f64) -> (State, Control, f64) {
        match self {
            Reference::Hold { airspeed_m_s } => {
                let (x, u) = sched.trim(*airspeed_m_s);
                (x, u, *airspeed_m_s)
            }
            Reference::Ramp {
                from_m_s,
                to_m_s,
                rate_m_s2,
            } => {
                let dv = (rate_m_s2 * t.max(0.0)).min((to_m_s - from_m_s).abs());
                let v = from_m_s + dv * (to_m_s - from_m_s).signum();
                let (x, u) = sched.trim(v);
                (x, u, v)
            }
            Reference::Optimal {
                time_s,
                states,
                controls,
            } => {
                let n = time_s.len();
                let k = time_s.partition_point(|s| *s <= t).clamp(1, n.max(2) - 1);
                let (i, j) = (k - 1, k.min(n - 1));
                let f = if j > i {
                    ((t - time_s[i]) / (time_s[j] - time_s[i])).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let x = State(states[i].0 * (1.0 - f) + states[j].0 * f);
                let u = Control(controls[i].0 * (1.0 - f) + controls[j].0 * f);
                let v = x.airspeed_m_s();
                (x, u, v)
            }
        }
    }
}
