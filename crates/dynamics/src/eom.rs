//! The equations of motion (1)-(7) of the paper, with the virtual mass in (2) only:
//!
//! ```text
//! U'     = -Q W - g sin(theta) + X_a / m
//! W'     =  Q U + g cos(theta) + Z_a / (m + m_v)
//! theta' =  Q
//! Q'     =  M_a / J_Y
//! X'     =  U cos(theta) + W sin(theta)
//! H'     =  U sin(theta) - W cos(theta)
//! omega' = (T_m - Q_p) / J_pm
//! ```
use crate::model::{Diagnostics, Dual1, Dual2, Dual4, Dynamics, FlightLimits, ModelScales};
use crate::state::{Control, State, StateDerivative};
use crate::vehicle::Vehicle;
use nalgebra::SVector;
use tailsit_aero::Real;

impl Vehicle {
    /// The equations of motion in any scalar of the model (values, or dual numbers
    /// for exact derivatives): the state derivative `(U', W', theta', Q', X', H',
    /// omega')` and the diagnostics at states `x` and controls `u` (ordered as in
    /// [`State`] and [`Control`]).
    pub fn derivative_generic<T: Real>(&self, x: &[T; 7], u: &[T; 2]) -> ([T; 7], Diagnostics<T>) {
        let d = self.forces_generic(x, u);
        let s = &self.spec;
        let (m, g) = (s.mass.mass_kg, s.environment.g_m_s2);
        let (uu, ww, th, q) = (x[0], x[1], x[2], x[3]);
        let (st, ct) = th.sin_cos();
        let xd = [
            -(q * ww) - st * g + d.x_force_n / m,
            q * uu + ct * g + d.z_force_n / (m + self.virtual_mass_kg),
            q,
            d.pitch_moment_nm / s.mass.pitch_inertia_kg_m2,
            uu * ct + ww * st,
            uu * st - ww * ct,
            (d.motor_torque_nm - d.prop_torque_nm) / s.propulsion.motor.inertia_kg_m2,
        ];
        (xd, d)
    }
}

impl Dynamics for Vehicle {
    fn derivative(&self, x: &State, u: &Control) -> (StateDerivative, Diagnostics) {
        let (xd, d) = self.derivative_generic::<f64>(&x.0.into(), &u.0.into());
        (StateDerivative(SVector::from(xd)), d)
    }

    fn derivative_dual(&self, x: &[Dual1; 7], u: &[Dual1; 2]) -> ([Dual1; 7], Diagnostics<Dual1>) {
        self.derivative_generic(x, u)
    }

    fn derivative_dual4(&self, x: &[Dual4; 7], u: &[Dual4; 2]) -> ([Dual4; 7], Diagnostics<Dual4>) {
        self.derivative_generic(x, u)
    }

    fn derivative_dual2(&self, x: &[Dual2; 7], u: &[Dual2; 2]) -> ([Dual2; 7], Diagnostics<Dual2>) {
        self.derivative_generic(x, u)
    }

    fn limits(&self) -> FlightLimits {
        let l = &self.spec.limits;
        FlightLimits {
            throttle_v: l.throttle_v,
            elevator_deg: self.spec.tail.elevator_limits_deg,
            tail_alpha_deg: l.tail_alpha_deg,
            pitch_deg: l.pitch_deg,
            min_climb_rate_m_s: l.min_climb_rate_m_s,
            wing_stall_rad: self.wing_stall_rad(),
        }
    }

    fn scales(&self) -> ModelScales {
        let s = &self.spec;
        ModelScales {
            mass_kg: s.mass.mass_kg,
            pitch_inertia_kg_m2: s.mass.pitch_inertia_kg_m2,
            chord_m: s.wing.chord_m,
            rotor_inertia_kg_m2: s.propulsion.motor.inertia_kg_m2,
        }
    }

    fn shaft_speed_range_rad_s(&self) -> Option<[f64; 2]> {
        self.metamodel().map(|m| m.settings().omega_rad_s)
    }

    fn no_load_speed_rad_s(&self, throttle_v: f64) -> f64 {
        self.spec.propulsion.motor.no_load_speed_rad_s(throttle_v)
    }
}
