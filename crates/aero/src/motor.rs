//! Brushless DC motor (Section III.C, equation (8)).
//!
//! `T_m = K_t (V_e/R_m - I_0) (1 - (K_t/V_e) omega)`, `K_t = (60/2 pi)/K_V`.
//! The input voltage equals the throttle setting. Equation (8) is singular at
//! `V_e = 0`; voltages below 1 mV are evaluated at 1 mV (the trim and transition
//! problems keep the throttle within 4..9.5 V, Table 2). The current is the one that
//! produces that torque, `I = T_m/K_t + I_0`, and the electrical power is `V_e I`.
use crate::real::Real;
use crate::AeroError;
use serde::{Deserialize, Serialize};

/// Motor constants.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Motor {
    /// Speed constant K_V, rpm/V (default 985).
    pub kv_rpm_per_v: f64,
    /// Winding resistance R_m, ohm (default 0.04).
    pub resistance_ohm: f64,
    /// No-load current I_0, A (default 2).
    pub no_load_current_a: f64,
    /// Equivalent axial inertia of rotor, propeller and spinner J_pm, kg m^2 (default 5.7e-4).
    pub inertia_kg_m2: f64,
}

impl Default for Motor {
    fn default() -> Self {
        Motor {
            kv_rpm_per_v: 985.0,
            resistance_ohm: 0.04,
            no_load_current_a: 2.0,
            inertia_kg_m2: 5.7e-4,
        }
    }
}

/// Motor operating point.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MotorOutput<T = f64> {
    /// Shaft torque, N m.
    pub torque_nm: T,
    /// Current, A.
    pub current_a: T,
    /// Electrical input power, W.
    pub power_w: T,
}

impl Motor {
    /// Torque constant K_t = (60 / 2 pi) / K_V, N m/A.
    pub fn kt_nm_per_a(&self) -> f64 {
        60.0 / (2.0 * std::f64::consts::PI) / self.kv_rpm_per_v
    }

    /// Speed at which equation (8) gives zero torque, rad/s.
    pub fn no_load_speed_rad_s(&self, voltage_v: f64) -> f64 {
        voltage_v / self.kt_nm_per_a()
    }

    /// Torque, current and power at a voltage and shaft speed.
    #[inline]
    pub fn eval<T: Real>(&self, voltage_v: T, omega_rad_s: T) -> MotorOutput<T> {
        let kt = self.kt_nm_per_a();
        let v = voltage_v.max_r(T::cst(1e-3));
        let torque = (v / self.resistance_ohm - self.no_load_current_a)
            * kt
            * (-(T::cst(kt).div_r(v) * omega_rad_s) + 1.0);
        let current = torque / kt + self.no_load_current_a;
        MotorOutput {
            torque_nm: torque,
            current_a: current,
            power_w: v * current,
        }
    }

    /// Checks the constants.
    pub fn validate(&self) -> Result<(), AeroError> {
        for (n, v) in [
            ("kv_rpm_per_v", self.kv_rpm_per_v),
            ("resistance_ohm", self.resistance_ohm),
            ("inertia_kg_m2", self.inertia_kg_m2),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(AeroError::param(n, v, "must be positive"));
            }
        }
        if !(self.no_load_current_a.is_finite() && self.no_load_current_a >= 0.0) {
            return Err(AeroError::param(
                "no_load_current_a",
                self.no_load_current_a,
                "must be >= 0",
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    #[test]
    fn torque_zero_at_no_load_speed() {
        let m = Motor::default();
        for v in [4.0, 7.0, 9.5] {
            let w0 = m.no_load_speed_rad_s(v);
            assert_abs_diff_eq!(m.eval(v, w0).torque_nm, 0.0, epsilon = 1e-12);
            assert!(m.eval(v, 0.5 * w0).torque_nm > 0.0);
            assert!(m.eval(v, 1.1 * w0).torque_nm < 0.0);
        }
    }

    #[test]
    fn constants_of_the_paper() {
        let m = Motor::default();
        assert_abs_diff_eq!(m.kt_nm_per_a(), 9.5493 / 985.0, epsilon = 1e-6);
        // stall torque at 9.5 V: K_t (V/R - I0)
        assert_abs_diff_eq!(
            m.eval(9.5, 0.0).torque_nm,
            m.kt_nm_per_a() * (9.5 / 0.04 - 2.0),
            epsilon = 1e-12
        );
        let o = m.eval(9.5, 500.0);
        assert_abs_diff_eq!(o.power_w, 9.5 * o.current_a, epsilon = 1e-12);
        assert!(Motor {
            resistance_ohm: 0.0,
            ..m
        }
        .validate()
        .is_err());
    }
}
