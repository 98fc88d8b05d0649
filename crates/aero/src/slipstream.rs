//! Propeller slipstream behind the disk (Section III.B.1).
//!
//! The induced velocity at a distance `s` behind the disk is `v = k_s v0` with
//! `k_s = 1 + s / sqrt(s^2 + R^2)` (1 at the disk, 2 far downstream), and the
//! stream-tube diameter follows from continuity,
//! `d_s = D sqrt((U_p + v0) / (U_p + k_s v0))`. The area ratio is kept within
//! 0.25..4 so that descent through the vortex-ring region (where momentum theory
//! does not hold) gives a bounded tube rather than a singular one.

use crate::real::Real;

/// Slipstream state at one station behind a propeller.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SlipstreamStation<T = f64> {
    /// Growth factor k_s (geometry only).
    pub k_s: f64,
    /// Induced (axial) velocity increment k_s v0, m/s.
    pub induced_m_s: T,
    /// Stream-tube diameter d_s, m.
    pub diameter_m: T,
}

/// Slipstream at `s_m` behind a disk of radius `radius_m`, for axial inflow `u_p_m_s`
/// and induced velocity `v0_m_s` at the disk.
#[inline]
pub fn slipstream<T: Real>(radius_m: f64, s_m: f64, u_p_m_s: T, v0_m_s: T) -> SlipstreamStation<T> {
    let s = s_m.max(0.0);
    let k_s = 1.0 + s / (s * s + radius_m * radius_m).sqrt();
    let num = u_p_m_s + v0_m_s;
    let den = u_p_m_s + v0_m_s * k_s;
    let ratio = if den.val().abs() > 1e-9 {
        num.div_r(den).clamp_r(0.25, 4.0)
    } else {
        T::cst(1.0)
    };
    SlipstreamStation {
        k_s,
        induced_m_s: v0_m_s * k_s,
        diameter_m: ratio.sqrt() * (2.0 * radius_m),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_and_continuity() {
        let r = 0.14;
        let at_disk = slipstream(r, 0.0, 0.0f64, 8.0);
        assert_eq!(at_disk.k_s, 1.0);
        assert!((at_disk.diameter_m - 0.28).abs() < 1e-12);
        let far = slipstream(r, 1e4, 0.0f64, 8.0);
        assert!((far.k_s - 2.0).abs() < 1e-6);
        // static: far wake contracts to D / sqrt(2)
        assert!((far.diameter_m - 0.28 / 2f64.sqrt()).abs() < 1e-5);
        // fast forward flight: hardly any contraction
        assert!(slipstream(r, 0.3, 30.0f64, 1.0).diameter_m > 0.27);
    }
}
