//! Propeller slipstream behind the disk (Section III.B.1).
//!
//! The induced velocity at a distance `s` behind the disk is `v = k_s v0` with
//! `k_s = 1 + s / sqrt(s^2 + R^2)` (1 at the disk, 2 far downstream), and the
//! stream-tube diameter follows from continuity,
//! `d_s = D sqrt((U_p + v0) / (U_p + k_s v0))`. The area ratio is kept within
//! 0.25..4 so that descent through the vortex-ring region (where momentum theory
//! does not hold) gives a bounded tube rather than a singular one.
//!
//! **Carried by the crossflow** (an option, [`SlipstreamPath::Skewed`]): the tube is
//! carried across by the crossflow as it travels aft ([`crossflow_offset_m`], the
//! skewed wake of momentum theory at incidence) and a surface crosses only the chord
//! of the tube's circle at its height ([`immersed_span_fraction`]); the paper's
//! tube goes straight aft along the shaft ([`SlipstreamPath::Straight`], the default).

use crate::real::Real;

/// The path of the slipstream behind the disk.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SlipstreamPath {
    /// The paper's: straight aft along the shaft, at every incidence.
    #[default]
    Straight,
    /// Carried by the crossflow (skewed wake): at high incidence the stream leaves the
    /// surfaces behind the disk.
    Skewed,
}

/// Vertical offset (body z, m, down positive) of the slipstream's centre line at a
/// distance `s_m` behind a disk of radius `radius_m`, relative to the disk centre: the
/// stream is carried across by the crossflow `w_m_s` (body W at the mid-path) as it
/// travels aft at `u_p + k_s v0` (`k_s` at the mid-path), the skewed wake of momentum
/// theory at incidence (wake skew `tan chi = W / (U + v)`, Coleman, Feingold and
/// Stempin, NACA WR L-29, 1945): `dz = -s W / (U + k v0)`; at positive angle of attack
/// (`W > 0`, air from below) the stream rises. The aft speed is kept positive smoothly
/// (`0.5 (a + sqrt(a^2 + 1))` m/s) so that hover and reverse flow give a large, finite
/// offset (the stream no longer reaches the surface).
#[inline]
pub fn crossflow_offset_m<T: Real>(radius_m: f64, s_m: f64, u_p_m_s: T, w_m_s: T, v0_m_s: T) -> T {
    let s = s_m.max(0.0);
    let half = 0.5 * s;
    let k_mid = 1.0 + half / (half * half + radius_m * radius_m).sqrt();
    let a = u_p_m_s + v0_m_s * k_mid;
    let aft = (a + (a * a + 1.0).sqrt()) * 0.5;
    -(w_m_s * s).div_r(aft)
}

/// Fraction of a stream tube's diameter that a flat surface crosses when the tube's
/// centre is `offset_m` above or below it: the chord of the circle at that height,
/// `sqrt(x)` with `x = 1 - (2 offset/d)^2`, rounded off at the edge so that it falls to
/// zero with zero slope: `x^2 / (x + c)^1.5`, normalised to 1 at the centre, `c = 0.03`
/// (within 0.013 of the exact chord at half the radius; the rounding acts over the
/// outer ~1.5 % of the radius). The slope is continuous where the surface leaves the
/// tube (the earlier `sqrt(x + e^2) - e` had a jump of the slope there, a kink the SQP's
/// Newton steps see as the tail leaves the stream).
#[inline]
pub fn immersed_span_fraction<T: Real>(offset_m: T, diameter_m: T) -> T {
    if !(diameter_m.val() > 0.0) {
        return T::cst(0.0);
    }
    const C: f64 = 0.03;
    let r = (offset_m * 2.0).div_r(diameter_m);
    let x = (-(r * r) + 1.0).max_r(T::cst(0.0));
    let norm = (1.0f64 + C).powf(1.5);
    ((x * x).div_r((x + C) * (x + C).sqrt()) * norm).clamp_r(0.0, 1.0)
}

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

    #[test]
    fn crossflow_carries_the_stream_and_the_surface_leaves_it() {
        let (r, s) = (0.14, 0.7);
        // no crossflow: centred, fully immersed
        assert_eq!(crossflow_offset_m(r, s, 10.0f64, 0.0, 5.0), 0.0);
        assert!((immersed_span_fraction(0.0f64, 0.28) - 1.0).abs() < 1e-12);
        // positive alpha lifts the stream; the offset grows with the crossflow
        let up = |w: f64| crossflow_offset_m(r, s, 8.0, w, 6.0f64);
        assert!(up(1.0) < 0.0 && up(3.0) < up(1.0));
        // an exact circle chord away from the edge, zero beyond it, monotone
        let f: f64 = immersed_span_fraction(0.07, 0.28);
        assert!((f - (1.0f64 - 0.25).sqrt()).abs() < 0.013, "{f}");
        assert_eq!(immersed_span_fraction(0.2f64, 0.28), 0.0);
        let mut prev = 2.0;
        for i in 0..=100 {
            let v: f64 = immersed_span_fraction(i as f64 * 0.002, 0.28);
            assert!(v <= prev + 1e-12);
            prev = v;
        }
        // the slope is continuous where the surface leaves the tube: it falls to zero
        // from inside (a dual number's slope at the edge)
        use crate::real::{gradient, DualSVec64};
        let slope = |off: f64| {
            let v =
                immersed_span_fraction(DualSVec64::<1>::from_re(off).derivative(0), 0.28.into());
            gradient(&v)[0]
        };
        assert!(slope(0.1399).abs() < 10.0, "{}", slope(0.1399));
        assert!(slope(0.13999999).abs() < 1e-3, "{}", slope(0.13999999));
        assert_eq!(slope(0.1401), 0.0);
        // high incidence at low speed: the tail (0.7 m behind) is out of the stream
        let off: f64 = crossflow_offset_m(r, s, 2.0, 6.0, 5.0);
        assert!(immersed_span_fraction(off, 0.25) < 0.05, "{off}");
    }
}
