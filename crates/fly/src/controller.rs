//! Controllers: the gain-scheduled LQR and a PX4-style baseline.
//!
//! # LQR
//! `u = u_ref(t) - K(V_ref(t)) (x - x_ref(t))` on the deviations of
//! `(U, W, theta, Q, H, omega)`, with `K` the LQR gain of the level trim at the
//! reference's airspeed ([`crate::GainSchedule`], interpolated), `x_ref, u_ref` the
//! reference's feed-forward. The commands are clamped to Table 2's throttle range
//! (4..9.5 V) and the elevator limits; there is no integral state, so no wind-up, and
//! a steady disturbance (an updraft) leaves a steady offset.
//!
//! # LQI
//! The same with integral action on the altitude and airspeed deviations:
//! `u = u_ref - K_x (x - x_ref) - K_z z`, `z' = (H - H_ref, V - V_ref)`, the gains from
//! the level trims' models augmented with the integrals
//! ([`tailsit_linear::lqi_model`], [`crate::schedule::INTEGRAL_MAX`]; no airspeed
//! integral below 1 m/s). Anti-windup by conditional integration: the integrals stand
//! still while a command is at its limit, and are bounded to 10 times their Bryson
//! bounds.
//!
//! # Baseline (PX4-style tailsitter transition)
//! As PX4's tailsitter front transition does it: the pitch setpoint ramps linearly from
//! the hover attitude to the forward-flight trim attitude over `ramp_s` (PX4's
//! transition duration), the throttle holding altitude meanwhile (PI on altitude,
//! plus the trim throttle of the current reference speed); after the ramp a
//! fixed-wing mode holds airspeed with the throttle (PI) and altitude with the pitch
//! setpoint (P on altitude error and climb rate). The pitch attitude loop is a PD on
//! the elevator (`delta_e = -k_theta (theta_sp - theta) + k_q Q`, trailing edge down
//! pitching nose down). Its gains are fixed numbers stated in [`BaselineSettings`],
//! not tuned per flight; inbound runs the ramp backwards and holds altitude with
//! the throttle throughout.
use crate::reference::Reference;
use crate::schedule::{GainSchedule, INTEGRAL_MAX};
use serde::{Deserialize, Serialize};
use tailsit_dynamics::{Control, FlightLimits, State};

/// Which controller.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ControllerKind {
    /// Gain-scheduled LQR with feed-forward.
    Lqr,
    /// Gain-scheduled LQR with integral action on altitude and airspeed.
    Lqi,
    /// PX4-style pitch ramp with PI airspeed and altitude hold.
    Baseline,
}

impl std::str::FromStr for ControllerKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "lqr" => Ok(ControllerKind::Lqr),
            "lqi" => Ok(ControllerKind::Lqi),
            "baseline" => Ok(ControllerKind::Baseline),
            _ => Err(format!("unknown controller '{s}' (lqr, lqi or baseline)")),
        }
    }
}

/// Gains and timing of the baseline.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BaselineSettings {
    /// Pitch-ramp duration, s (default 4; PX4's VT_F_TRANS_DUR is 5 s by default).
    pub ramp_s: f64,
    /// Fixed-wing mode from this fraction of the target airspeed on (default 0.7; PX4's
    /// VT_ARSP_TRANS 10 m/s against a 15 m/s cruise).
    pub transition_fraction: f64,
    /// Pitch PD: elevator per pitch error, rad/rad (default 1.0).
    pub k_theta: f64,
    /// Pitch PD: elevator per pitch rate, rad/(rad/s) (default 0.12).
    pub k_q: f64,
    /// Altitude hold on throttle: V per m (default 0.8) and V per (m s) (default 0.2),
    /// plus V per (m/s) of climb rate (default 1.0).
    pub k_h_thr: [f64; 3],
    /// Airspeed hold on throttle after the ramp: V per (m/s) (default 0.5), V per m (default 0.2).
    pub k_v_thr: [f64; 2],
    /// Altitude hold on pitch after the ramp: rad per m (default 0.05), rad per (m/s) (default 0.05).
    pub k_h_pitch: [f64; 2],
}

impl Default for BaselineSettings {
    fn default() -> Self {
        BaselineSettings {
            ramp_s: 4.0,
            transition_fraction: 0.7,
            k_theta: 1.0,
            k_q: 0.12,
            k_h_thr: [0.8, 0.2, 1.0],
            k_v_thr: [0.5, 0.2],
            k_h_pitch: [0.05, 0.05],
        }
    }
}

/// The baseline controller's state.
#[derive(Debug, Clone, PartialEq)]
pub struct Baseline {
    /// Settings.
    pub settings: BaselineSettings,
    int_h: f64,
    int_v: f64,
    fixed_wing: bool,
}

impl Baseline {
    /// A baseline with its integrators at zero.
    pub fn new(settings: BaselineSettings) -> Self {
        Baseline {
            settings,
            int_h: 0.0,
            int_v: 0.0,
            fixed_wing: false,
        }
    }
}

/// A controller with its state.
#[derive(Debug, Clone, PartialEq)]
pub enum Controller {
    /// Gain-scheduled LQR.
    Lqr,
    /// Gain-scheduled LQI with its integrals (altitude m s, airspeed m).
    Lqi {
        /// Integral of the altitude deviation, m s.
        int_h: f64,
        /// Integral of the airspeed deviation, m.
        int_v: f64,
    },
    /// The baseline.
    Baseline(Baseline),
}

fn clamp_control(u: [f64; 2], lim: &FlightLimits) -> Control {
    let e = [
        lim.elevator_deg[0].to_radians(),
        lim.elevator_deg[1].to_radians(),
    ];
    Control::new(
        u[0].clamp(e[0], e[1]),
        u[1].clamp(lim.throttle_v[0], lim.throttle_v[1]),
    )
}

impl Controller {
    /// The command at time `t` for the (air-relative) state `x`, with the ground-relative
    /// climb rate `climb_m_s`, held over the next step `dt`.
    pub fn command(
        &mut self,
        sched: &GainSchedule,
        reference: &Reference,
        lim: &FlightLimits,
        t: f64,
        x: &State,
        climb_m_s: f64,
        dt: f64,
    ) -> Control {
        let (xr, ur, vr) = reference.at(sched, t);
        match self {
            Controller::Lqr => {
                let k = sched.gain(vr);
                let idx = [0usize, 1, 2, 3, 5, 6];
                let dx = nalgebra::SVector::<f64, 6>::from_fn(|i, _| x.0[idx[i]] - xr.0[idx[i]]);
                let du = k * dx;
                clamp_control([ur.0[0] - du[0], ur.0[1] - du[1]], lim)
            }
            Controller::Lqi { int_h, int_v } => {
                let k = sched.gain_i(vr);
                let idx = [0usize, 1, 2, 3, 5, 6];
                let z = nalgebra::SVector::<f64, 8>::from_fn(|i, _| match i {
                    0..=5 => x.0[idx[i]] - xr.0[idx[i]],
                    6 => *int_h,
                    _ => *int_v,
                });
                let du = k * z;
                let raw = [ur.0[0] - du[0], ur.0[1] - du[1]];
                let u = clamp_control(raw, lim);
                // conditional integration: only while no command is at its limit
                if u.0[0] == raw[0] && u.0[1] == raw[1] {
                    let bound = |v: f64, m: f64| v.clamp(-10.0 * m, 10.0 * m);
                    *int_h = bound(*int_h + (x.h_m() - xr.h_m()) * dt, INTEGRAL_MAX[0]);
                    *int_v = bound(
                        *int_v + (x.airspeed_m_s() - xr.airspeed_m_s()) * dt,
                        INTEGRAL_MAX[1],
                    );
                }
                u
            }
            Controller::Baseline(b) => {
                let s = b.settings;
                let total = reference.duration_s();
                let (x_end, _, v_end) = reference.at(sched, total + 1.0);
                let (x_start, _, _) = reference.at(sched, 0.0);
                let ramp = (t / s.ramp_s).clamp(0.0, 1.0);
                let forward = v_end > 1.0;
                let theta_sp_ramp =
                    x_start.theta_rad() + ramp * (x_end.theta_rad() - x_start.theta_rad());
                let h_err = -x.h_m();
                if forward && t >= s.ramp_s && x.airspeed_m_s() >= s.transition_fraction * v_end {
                    b.fixed_wing = true;
                }
                let in_ramp = !b.fixed_wing;
                let (theta_sp, thr) = if in_ramp {
                    b.int_h += h_err * dt;
                    let thr = ur.throttle_v() + s.k_h_thr[0] * h_err + s.k_h_thr[1] * b.int_h
                        - s.k_h_thr[2] * climb_m_s;
                    (theta_sp_ramp, thr)
                } else {
                    let v_err = v_end - x.airspeed_m_s();
                    b.int_v += v_err * dt;
                    let (_, u_end, _) = reference.at(sched, total + 1.0);
                    let thr = u_end.throttle_v() + s.k_v_thr[0] * v_err + s.k_v_thr[1] * b.int_v;
                    let th =
                        x_end.theta_rad() + s.k_h_pitch[0] * h_err - s.k_h_pitch[1] * climb_m_s;
                    (th, thr)
                };
                // integrators held when the throttle saturates (anti-windup)
                if !(lim.throttle_v[0]..=lim.throttle_v[1]).contains(&thr) {
                    if in_ramp {
                        b.int_h -= h_err * dt;
                    } else {
                        b.int_v -= (v_end - x.airspeed_m_s()) * dt;
                    }
                }
                let de = ur.elevator_rad() - s.k_theta * (theta_sp - x.theta_rad())
                    + s.k_q * x.q_rad_s();
                clamp_control([de, thr], lim)
            }
        }
    }
}
