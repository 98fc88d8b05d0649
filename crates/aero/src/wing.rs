//! Finite-wing coefficient curves (Section III.D, Step 1) and high-lift devices
//! (Section III.E, Table 1).
//!
//! From a section table, a finite wing of aspect ratio `AR` gets
//!
//! * lift `C_L(a) = k c_l(phi(a)) + dC_L(a)`, with `k = a_3D / a_2D` from
//!   Helmbold's equation `a_3D = a_2D AR / (sqrt(AR^2 + (a_2D/pi)^2) + a_2D/pi)`,
//! * drag `C_D(a) = c_d(phi(a)) + dC_D + C_L^2 cos^2(a) / (pi e AR)`: induced drag,
//!   faded out towards 90 deg where the lifting-line result no longer applies,
//! * moment `C_m(a) = c_m(phi(a)) + dC_m(a)` about the quarter chord.
//!
//! High-lift devices act through `phi` (slats) and the increments `dC` (flaps):
//!
//! * plain trailing-edge flap of chord ratio `c_f/c` at `delta_f`: thin-airfoil
//!   effectiveness `tau = 1 - (theta_f - sin theta_f)/pi`, `cos theta_f = 2 c_f/c - 1`,
//!   times an empirical plain-flap efficiency `eta` (DATCOM, about 0.75 at 20 deg):
//!   `dC_L = a_3D tau eta delta_f cos^2(a)`, `dC_m = -eta delta_f sin theta_f (1 - cos theta_f)/2`,
//!   and a profile-drag increment `dC_D = 0.9 (c_f/c)^1.38 sin^2 delta_f`.
//!   As in the paper these small-angle estimates are used at every angle (the
//!   `cos^2` keeps the flap lift from acting on a plate at 90 deg).
//! * leading-edge slat of extended chord `c'/c` at `delta_s`: coefficients scale
//!   with `c'/c` (they stay referred to the clean chord) and the section's stall
//!   is delayed by `d_stall` (= the Table 1 difference, +10 deg): `phi` is a
//!   smooth, monotone map equal to `a` below `a1 = 5 deg`, equal to `a - d_stall`
//!   from `a2 = a1 + 2 d_stall` to 30 deg, and back to `a` by 60 deg; a lift ramp
//!   with the same smooth steps raises the section's maximum lift by
//!   `dc_lmax = 0.4 c'/c` (Raymer, Table 12.2) in all, and the fixed slat adds profile
//!   drag (`slat_cd_increment`).
//!
//! Stall angles for the constraints are data of the configuration (Table 1).
use crate::airfoil::{SectionCoeffs, SectionData};
use crate::real::{lift, taylor_seed, Real};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::fmt;
use std::str::FromStr;
use std::sync::Arc;

/// High-lift-device configuration of the main wing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum HldConfig {
    /// Clean wing.
    #[default]
    #[serde(alias = "clean")]
    None,
    /// Plain trailing-edge flaps deployed.
    Flaps,
    /// Leading-edge slats deployed.
    Slats,
    /// Flaps and slats.
    #[serde(rename = "flaps+slats")]
    FlapsSlats,
}

impl HldConfig {
    /// The four configurations of the paper, in its order.
    pub const ALL: [HldConfig; 4] = [
        HldConfig::None,
        HldConfig::Flaps,
        HldConfig::Slats,
        HldConfig::FlapsSlats,
    ];

    /// Whether flaps are deployed.
    pub fn flaps(self) -> bool {
        matches!(self, HldConfig::Flaps | HldConfig::FlapsSlats)
    }
    /// Whether slats are deployed.
    pub fn slats(self) -> bool {
        matches!(self, HldConfig::Slats | HldConfig::FlapsSlats)
    }
    /// The name used on the command line and in files.
    pub fn name(self) -> &'static str {
        match self {
            HldConfig::None => "none",
            HldConfig::Flaps => "flaps",
            HldConfig::Slats => "slats",
            HldConfig::FlapsSlats => "flaps+slats",
        }
    }
}

impl fmt::Display for HldConfig {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for HldConfig {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "none" | "clean" => Ok(HldConfig::None),
            "flaps" => Ok(HldConfig::Flaps),
            "slats" => Ok(HldConfig::Slats),
            "flaps+slats" | "slats+flaps" | "both" => Ok(HldConfig::FlapsSlats),
            other => Err(format!(
                "unknown high-lift configuration '{other}' (expected none, flaps, slats or flaps+slats)"
            )),
        }
    }
}

/// Parameters of the high-lift devices (paper Section III.E and Table 1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HldParams {
    /// Flap chord ratio c_f/c (default 0.30).
    pub flap_chord_ratio: f64,
    /// Flap deflection, deg (default 20).
    pub flap_deflection_deg: f64,
    /// Empirical plain-flap efficiency (default 0.75, DATCOM at 20 deg).
    pub flap_efficiency: f64,
    /// Slat extended-chord ratio c'/c (default 1.1).
    pub slat_chord_ratio: f64,
    /// Slat deflection, deg (default 20; documents the device, its effect is `slat_stall_delay_deg`).
    pub slat_deflection_deg: f64,
    /// Stall delay of the slat, deg (default 10 = 25 - 15 of Table 1).
    pub slat_stall_delay_deg: f64,
    /// Increment of the section's maximum lift by the slat, referred to the clean chord
    /// (default 0.44 = 0.4 c'/c, Raymer, Aircraft Design, Table 12.2 for slats).
    pub slat_clmax_increment: f64,
    /// Profile-drag increment of the deployed (fixed) slat (default 0.006: an estimate,
    /// about half the clean section's minimum drag at Re 2e5, of the order measured for
    /// fixed slots on a Clark Y by Weick and Wenzinger, NACA Report 427; to be checked
    /// against a measured slatted-section polar).
    pub slat_cd_increment: f64,
    /// Stall angles (lower, upper), deg, clean wing (default -15, +15).
    pub stall_clean_deg: [f64; 2],
    /// Stall angles with flaps, deg (default -20, +14).
    pub stall_flaps_deg: [f64; 2],
    /// Stall angles with slats, deg (default -15, +25).
    pub stall_slats_deg: [f64; 2],
    /// Stall angles with flaps and slats, deg (default -20, +24).
    pub stall_flaps_slats_deg: [f64; 2],
}

impl Default for HldParams {
    fn default() -> Self {
        HldParams {
            flap_chord_ratio: 0.30,
            flap_deflection_deg: 20.0,
            flap_efficiency: 0.75,
            slat_chord_ratio: 1.1,
            slat_deflection_deg: 20.0,
            slat_stall_delay_deg: 10.0,
            slat_clmax_increment: 0.44,
            slat_cd_increment: 0.006,
            stall_clean_deg: [-15.0, 15.0],
            stall_flaps_deg: [-20.0, 14.0],
            stall_slats_deg: [-15.0, 25.0],
            stall_flaps_slats_deg: [-20.0, 24.0],
        }
    }
}

impl HldParams {
    /// Stall angles (lower, upper) in rad for a configuration (Table 1).
    pub fn stall_rad(&self, cfg: HldConfig) -> (f64, f64) {
        let s = match cfg {
            HldConfig::None => self.stall_clean_deg,
            HldConfig::Flaps => self.stall_flaps_deg,
            HldConfig::Slats => self.stall_slats_deg,
            HldConfig::FlapsSlats => self.stall_flaps_slats_deg,
        };
        (s[0].to_radians(), s[1].to_radians())
    }

    /// Checks ranges; returns the offending field and value.
    pub fn validate(&self) -> Result<(), (String, f64, String)> {
        let chk = |name: &str, v: f64, lo: f64, hi: f64| {
            if v.is_finite() && v >= lo && v <= hi {
                Ok(())
            } else {
                Err((name.to_string(), v, format!("must be within {lo}..{hi}")))
            }
        };
        chk("flap_chord_ratio", self.flap_chord_ratio, 0.0, 0.6)?;
        chk("flap_deflection_deg", self.flap_deflection_deg, -45.0, 45.0)?;
        chk("flap_efficiency", self.flap_efficiency, 0.0, 1.0)?;
        chk("slat_chord_ratio", self.slat_chord_ratio, 1.0, 1.5)?;
        chk("slat_deflection_deg", self.slat_deflection_deg, 0.0, 45.0)?;
        chk("slat_stall_delay_deg", self.slat_stall_delay_deg, 0.0, 15.0)?;
        chk("slat_clmax_increment", self.slat_clmax_increment, 0.0, 2.0)?;
        chk("slat_cd_increment", self.slat_cd_increment, 0.0, 0.1)?;
        for (n, s) in [
            ("stall_clean_deg", self.stall_clean_deg),
            ("stall_flaps_deg", self.stall_flaps_deg),
            ("stall_slats_deg", self.stall_slats_deg),
            ("stall_flaps_slats_deg", self.stall_flaps_slats_deg),
        ] {
            if !(s[0] < 0.0 && s[1] > 0.0 && s[1] < 60.0 && s[0] > -60.0) {
                return Err((
                    n.to_string(),
                    s[0],
                    "need lower < 0 < upper, within +-60 deg".into(),
                ));
            }
        }
        Ok(())
    }
}

/// The smooth step `3 t^2 - 2 t^3` on [0, 1] (0 below, 1 above).
#[inline]
fn smoothstep<T: Real>(t: T) -> T {
    if t.val() <= 0.0 {
        T::cst(0.0)
    } else if t.val() >= 1.0 {
        T::cst(1.0)
    } else {
        t * t * (-(t * 2.0) + 3.0)
    }
}

/// Finite-wing coefficient curves over the full circle for one configuration.
#[derive(Debug, Clone)]
pub struct WingCurves {
    section: Arc<SectionData>,
    /// Aspect ratio.
    pub aspect_ratio: f64,
    /// Span efficiency e (Oswald).
    pub span_efficiency: f64,
    /// Helmbold lift ratio k = a_3D / a_2D.
    pub lift_ratio: f64,
    /// Finite-wing lift-curve slope (per rad).
    pub lift_slope_per_rad: f64,
    flap_dcl: f64,
    flap_dcd: f64,
    flap_dcm: f64,
    slat_chord: f64,
    slat_delay_rad: f64,
    /// Height of the slat's lift ramp (section, clean-chord reference).
    slat_ramp: f64,
    slat_cd: f64,
}

impl WingCurves {
    /// Curves for a wing of aspect ratio `ar` with a configuration.
    pub fn new(
        section: Arc<SectionData>,
        ar: f64,
        e: f64,
        cfg: HldConfig,
        hld: &HldParams,
    ) -> Self {
        let a2 = section.lift_slope_per_rad();
        let a3 = helmbold(a2, ar);
        let (mut flap_dcl, mut flap_dcd, mut flap_dcm) = (0.0, 0.0, 0.0);
        if cfg.flaps() {
            let (tau, thf) = flap_tau(hld.flap_chord_ratio);
            let d = hld.flap_deflection_deg.to_radians();
            flap_dcl = a3 * tau * hld.flap_efficiency * d;
            flap_dcd = 0.9 * hld.flap_chord_ratio.powf(1.38) * d.sin().powi(2);
            // thin-airfoil flap moment -(delta/2) sin(theta_f)(1 - cos(theta_f))
            flap_dcm = -hld.flap_efficiency * d * thf.sin() * (1.0 - thf.cos()) / 2.0;
        }
        let (slat_chord, slat_delay_rad) = if cfg.slats() {
            (hld.slat_chord_ratio, hld.slat_stall_delay_deg.to_radians())
        } else {
            (1.0, 0.0)
        };
        // the ramp makes the slatted section's maximum lift exceed the clean one by
        // exactly `slat_clmax_increment` (the c'/c scaling already adds (c'/c - 1) c_lmax)
        let (slat_ramp, slat_cd) = if cfg.slats() {
            let clmax = (0..=120)
                .map(|i| section.coeffs((i as f64 * 0.25).to_radians()).cl)
                .fold(f64::NEG_INFINITY, f64::max);
            (
                hld.slat_clmax_increment - (slat_chord - 1.0) * clmax,
                hld.slat_cd_increment,
            )
        } else {
            (0.0, 0.0)
        };
        WingCurves {
            section,
            aspect_ratio: ar,
            span_efficiency: e,
            lift_ratio: a3 / a2,
            lift_slope_per_rad: a3,
            flap_dcl,
            flap_dcd,
            flap_dcm,
            slat_chord,
            slat_delay_rad,
            slat_ramp,
            slat_cd,
        }
    }

    /// The slat's lift ramp: 0 below 5 deg, 1 from the delayed stall on to 30 deg, back
    /// to 0 by 60 deg (the same smooth steps as the angle map).
    #[inline]
    fn ramp<T: Real>(&self, a: T) -> T {
        let [a1, a2, a3, a4] = self.slat_knots();
        smoothstep((a - a1) / (a2 - a1)) - smoothstep((a - a3) / (a4 - a3))
    }

    /// The knots of the slat's angle map and lift ramp, rad.
    #[inline]
    fn slat_knots(&self) -> [f64; 4] {
        let a1 = 5f64.to_radians();
        let a2 = a1 + 2.0 * self.slat_delay_rad;
        let a3 = 30f64.to_radians().max(a2);
        [a1, a2, a3, a3 + 30f64.to_radians()]
    }

    /// The slat's angle map phi(a): `a` below 5 deg, `a - d_stall` from the delayed
    /// stall to 30 deg, back to `a` by 60 deg.
    #[inline]
    fn phi<T: Real>(&self, a: T) -> T {
        if self.slat_delay_rad == 0.0 {
            return a;
        }
        a - self.ramp(a) * self.slat_delay_rad
    }

    /// Coefficients of the finite wing at angle of attack `alpha_rad` (wrapped to -pi..pi).
    /// With dual numbers, the curve is differentiated as a function of one variable and
    /// lifted ([`crate::real::lift`]), exact to the second order.
    #[inline]
    pub fn coeffs<T: Real>(&self, alpha_rad: T) -> SectionCoeffs<T> {
        if T::NDERIV == 0 {
            return self.coeffs_direct(alpha_rad);
        }
        let a0 = alpha_rad.val();
        let (c, t) = (self.coeffs_direct(a0), self.coeffs_direct(taylor_seed(a0)));
        let [cl, cd, cm] = lift(alpha_rad, [c.cl, c.cd, c.cm], [t.cl, t.cd, t.cm]);
        SectionCoeffs { cl, cd, cm }
    }

    #[inline]
    fn coeffs_direct<T: Real>(&self, alpha_rad: T) -> SectionCoeffs<T> {
        let a = wrap_pi(alpha_rad);
        let s = self.section.coeffs(self.phi(a));
        let ca = a.cos();
        let c2 = ca * ca;
        let ramp = if self.slat_delay_rad == 0.0 {
            T::cst(0.0)
        } else {
            self.ramp(a)
        };
        let cl =
            (s.cl * self.slat_chord + ramp * self.slat_ramp) * self.lift_ratio + c2 * self.flap_dcl;
        let cd = s.cd * self.slat_chord
            + self.slat_cd
            + self.flap_dcd
            + cl * cl * c2 / (PI * self.span_efficiency * self.aspect_ratio);
        let cm = s.cm * self.slat_chord * self.slat_chord + self.flap_dcm;
        SectionCoeffs { cl, cd, cm }
    }
}

/// Helmbold's finite-wing lift-curve slope.
pub fn helmbold(a2_per_rad: f64, ar: f64) -> f64 {
    let k = a2_per_rad / PI;
    a2_per_rad * ar / ((ar * ar + k * k).sqrt() + k)
}

/// Thin-airfoil flap effectiveness tau and the hinge angle theta_f.
pub fn flap_tau(chord_ratio: f64) -> (f64, f64) {
    let thf = (2.0 * chord_ratio - 1.0).clamp(-1.0, 1.0).acos();
    (1.0 - (thf - thf.sin()) / PI, thf)
}

/// Wraps an angle to [-pi, pi) (derivatives unchanged).
#[inline]
pub fn wrap_pi<T: Real>(a: T) -> T {
    let v = a.val();
    if (-PI..PI).contains(&v) {
        a
    } else {
        a.with_val((v + PI).rem_euclid(2.0 * PI) - PI)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn section() -> Arc<SectionData> {
        // thin-airfoil-like: cl = 2 pi sin(a) cos(a)-ish, cd from flat plate
        let x: Vec<f64> = (0..=360)
            .map(|i| -PI + i as f64 * 1f64.to_radians())
            .collect();
        let cl: Vec<f64> = x.iter().map(|a| PI * (2.0 * a).sin()).collect();
        let cd: Vec<f64> = x.iter().map(|a| 0.01 + 1.8 * a.sin().powi(2)).collect();
        let cm: Vec<f64> = x.iter().map(|a| -0.1 * a.sin()).collect();
        Arc::new(SectionData::from_knots("t".into(), 1e5, &x, &[cl, cd, cm]))
    }

    #[test]
    fn helmbold_limits() {
        let a2 = 2.0 * PI;
        assert!((helmbold(a2, 1e6) - a2).abs() < 1e-4);
        assert!((helmbold(a2, 6.0) - 2.0 * PI * 6.0 / (40f64.sqrt() + 2.0)).abs() < 1e-12);
        // slender wing: pi AR / 2
        assert!((helmbold(a2, 0.01) - PI * 0.01 / 2.0).abs() < 1e-4);
    }

    #[test]
    fn flaps_add_lift_and_nose_down_moment_slats_delay_stall() {
        let s = section();
        let hld = HldParams::default();
        let clean = WingCurves::new(s.clone(), 4.0, 0.9, HldConfig::None, &hld);
        let flaps = WingCurves::new(s.clone(), 4.0, 0.9, HldConfig::Flaps, &hld);
        let slats = WingCurves::new(s.clone(), 4.0, 0.9, HldConfig::Slats, &hld);
        let a = 3f64.to_radians();
        assert!(flaps.coeffs(a).cl > clean.coeffs(a).cl + 0.3);
        assert!(flaps.coeffs(a).cm < clean.coeffs(a).cm);
        assert!(flaps.coeffs(a).cd > clean.coeffs(a).cd);
        // below 5 deg the slat only scales by c'/c
        assert!((slats.coeffs(a).cl / clean.coeffs(a).cl - 1.1).abs() < 1e-9);
        // phi is monotone
        let mut prev = f64::NEG_INFINITY;
        for i in -1800..1800 {
            let pd =
                slats.phi(num_dual::Dual64::from_re((i as f64 * 0.1).to_radians()).derivative());
            let (p, dp) = (pd.re, pd.eps);
            assert!(p > prev && dp > 0.0);
            prev = p;
        }
        // between a2 = 25 deg and 30 deg the slatted curve is the clean one 10 deg earlier,
        // scaled by c'/c, plus the full lift ramp
        let a = 27f64.to_radians();
        let expect =
            clean.lift_ratio * (1.1 * s.coeffs(a - 10f64.to_radians()).cl + slats.slat_ramp);
        assert!((slats.coeffs(a).cl - expect).abs() < 1e-9);
        assert!(HldConfig::ALL
            .iter()
            .all(|c| c.name().parse::<HldConfig>().unwrap() == *c));
        assert!("foo".parse::<HldConfig>().is_err());
    }

    #[test]
    fn flap_moment_follows_thin_airfoil_theory() {
        // the defect: the increment was divided by 4, half of -(delta/2) sin(th)(1 - cos(th))
        let s = section();
        let hld = HldParams::default();
        let clean = WingCurves::new(s.clone(), 4.0, 0.9, HldConfig::None, &hld);
        let flaps = WingCurves::new(s, 4.0, 0.9, HldConfig::Flaps, &hld);
        let (_, th) = flap_tau(hld.flap_chord_ratio);
        let d = hld.flap_deflection_deg.to_radians();
        let expect = -hld.flap_efficiency * d * th.sin() * (1.0 - th.cos()) / 2.0;
        let got = flaps.coeffs(0.1).cm - clean.coeffs(0.1).cm;
        assert!((got - expect).abs() < 1e-12, "{got} vs {expect}");
    }

    /// A section with a real stall: cl = 2 pi a up to 15 deg (Table 1), then falling.
    fn stalling_section() -> Arc<SectionData> {
        let x: Vec<f64> = (0..=360)
            .map(|i| -PI + i as f64 * 1f64.to_radians())
            .collect();
        let st = 15f64.to_radians();
        let cl: Vec<f64> = x
            .iter()
            .map(|&a| {
                if a.abs() <= st {
                    2.0 * PI * a
                } else {
                    let f = (-(a.abs() - st) / 0.3).exp();
                    (2.0 * PI * st * f + 0.9 * (2.0 * a.abs()).sin() * (1.0 - f)) * a.signum()
                }
            })
            .collect();
        let cd: Vec<f64> = x.iter().map(|a| 0.01 + 1.8 * a.sin().powi(2)).collect();
        let cm: Vec<f64> = x.iter().map(|_| -0.05).collect();
        Arc::new(SectionData::from_knots(
            "stall".into(),
            1e5,
            &x,
            &[cl, cd, cm],
        ))
    }

    #[test]
    fn slat_raises_maximum_lift_by_its_increment_and_adds_drag() {
        // the defect: the angle map and chord scaling alone added only (c'/c - 1) c_lmax,
        // and a fixed slat had no drag
        let s = stalling_section();
        let hld = HldParams::default();
        let clean = WingCurves::new(s.clone(), 4.0, 0.9, HldConfig::None, &hld);
        let slats = WingCurves::new(s, 4.0, 0.9, HldConfig::Slats, &hld);
        let max = |w: &WingCurves| {
            (0..500)
                .map(|i| w.coeffs((i as f64 * 0.1).to_radians()).cl)
                .fold(f64::NEG_INFINITY, f64::max)
        };
        // in finite-wing terms (this model scales the section curve by lift_ratio)
        let d = (max(&slats) - max(&clean)) / clean.lift_ratio;
        assert!((d - hld.slat_clmax_increment).abs() < 0.03, "dc_lmax {d}");
        let dcd = slats.coeffs(0.0).cd - clean.coeffs(0.0).cd;
        assert!(dcd >= hld.slat_cd_increment, "dcd {dcd}");
    }

    #[test]
    fn flap_tau_values() {
        let (tau, _) = flap_tau(0.3);
        assert!((tau - 0.661).abs() < 2e-3, "{tau}");
        assert!((flap_tau(1.0).0 - 1.0).abs() < 1e-12);
        assert!(flap_tau(0.0).0.abs() < 1e-12);
    }
}
