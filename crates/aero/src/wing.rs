//! Finite-wing coefficient curves (Section III.D, Step 1) and high-lift devices
//! (Section III.E, Table 1).
//!
//! From a section table, a finite wing of aspect ratio `AR` and span efficiency `e`
//! gets, by an effective-angle (lifting-line type) model on the section curve with
//! its devices `c_dev`:
//!
//! * lift `C_L(a) = c_l,dev(a - k C_L cos^2(a))`, `k = 1/(pi e AR)`, solved at every
//!   table knot: the induced angle lowers the slope (to `2 pi/(1 + 2 pi k)` for a thin
//!   section) and moves the stall to a larger angle, but keeps the section's maximum
//!   lift (before this model, the whole curve was scaled by Helmbold's `a_3D/a_2D`,
//!   which cut `C_Lmax` by the same factor),
//! * drag `C_D(a) = c_d,dev(a_eff) + C_L^2 cos^2(a) / (pi e AR)`: induced drag,
//!   faded out towards 90 deg where the lifting-line result no longer applies,
//! * moment `C_m(a) = c_m,dev(a_eff)` about the quarter chord.
//!
//! A plain control surface (the tail's elevator) adds a lift, drag and moment
//! increment ([`control_increment`]) to the finite surface's curves; it does not act
//! through the angle of attack, so the surface's angle (the one the paper's Table 2
//! limits for the tail) stays the geometric one.
//!
//! High-lift devices act through `phi` (slats) and the increments `dC` (flaps):
//!
//! * plain trailing-edge flap of chord ratio `c_f/c` at `delta_f`: thin-airfoil
//!   effectiveness `tau = 1 - (theta_f - sin theta_f)/pi`, `cos theta_f = 2 c_f/c - 1`,
//!   times an empirical plain-flap efficiency `eta` (DATCOM, about 0.75 at 20 deg):
//!   section `dc_l = 2 pi tau eta delta_f cos^2(a)`, `dC_m = -eta delta_f sin theta_f (1 - cos theta_f)/2`,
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
use crate::real::Real;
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

/// The smooth step `3 t^2 - 2 t^3` on [0, 1] (0 below, 1 above): C1, with zero slope
/// at both ends.
#[inline]
pub fn smoothstep<T: Real>(t: T) -> T {
    if t.val() <= 0.0 {
        T::cst(0.0)
    } else if t.val() >= 1.0 {
        T::cst(1.0)
    } else {
        t * t * (-(t * 2.0) + 3.0)
    }
}

/// The high-lift devices of one configuration acting on the section (coefficients
/// referred to the clean chord).
#[derive(Debug, Clone, Copy)]
struct Devices {
    flap_dcl: f64,
    flap_dcd: f64,
    flap_dcm: f64,
    slat_chord: f64,
    slat_delay_rad: f64,
    /// Height of the slat's lift ramp (section, clean-chord reference).
    slat_ramp: f64,
    slat_cd: f64,
}

impl Devices {
    /// The devices of configuration `cfg` on `section`.
    fn new(section: &SectionData, cfg: HldConfig, hld: &HldParams) -> Self {
        let (mut flap_dcl, mut flap_dcd, mut flap_dcm) = (0.0, 0.0, 0.0);
        if cfg.flaps() {
            let (tau, thf) = flap_tau(hld.flap_chord_ratio);
            let d = hld.flap_deflection_deg.to_radians();
            flap_dcl = 2.0 * PI * tau * hld.flap_efficiency * d;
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
        Devices {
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

    /// The section with its devices at angle `a` (rad, within -pi..pi).
    fn section<T: Real>(&self, section: &SectionData, a: T) -> SectionCoeffs<T> {
        let s = section.coeffs(self.phi(a));
        let ca = a.cos();
        let c2 = ca * ca;
        let ramp = if self.slat_delay_rad == 0.0 {
            T::cst(0.0)
        } else {
            self.ramp(a)
        };
        SectionCoeffs {
            cl: s.cl * self.slat_chord + ramp * self.slat_ramp + c2 * self.flap_dcl,
            cd: s.cd * self.slat_chord + self.slat_cd + self.flap_dcd,
            cm: s.cm * self.slat_chord * self.slat_chord + self.flap_dcm,
        }
    }
}

/// Finite-wing coefficient curves over the full circle for one configuration.
#[derive(Debug, Clone)]
pub struct WingCurves {
    /// The finite wing's coefficients, tabulated on the section table's knots.
    table: SectionData,
    /// Aspect ratio.
    pub aspect_ratio: f64,
    /// Span efficiency e (Oswald).
    pub span_efficiency: f64,
    /// Ratio of the finite wing's lift-curve slope to the section's at zero lift.
    pub lift_ratio: f64,
    /// Finite-wing lift-curve slope at zero lift (per rad).
    pub lift_slope_per_rad: f64,
    /// Lift-curve slope of a thin section on this wing, `2 pi / (1 + 2 pi k)` with
    /// `k` = [`induced_angle_factor`] (per rad): the slope the control-surface
    /// increments are scaled with.
    pub thin_lift_slope_per_rad: f64,
}

/// The induced-angle factor `k` of the effective-angle model, `alpha_i = k C_L`:
/// lifting-line `1/(pi e AR)`.
pub fn induced_angle_factor(ar: f64, e: f64) -> f64 {
    1.0 / (PI * e * ar)
}

/// Plain-flap efficiency against deflection, `1/sqrt(1 + (delta/22.7 deg)^2)`: a
/// smooth fit to DATCOM-type readings for plain flaps (about 0.9 at 10 deg, 0.75 at
/// 20 deg, 0.6 at 30 deg, 0.5 at 40 deg), even in `delta`.
pub fn plain_flap_efficiency<T: Real>(delta_rad: T) -> T {
    let x = delta_rad / 22.7f64.to_radians();
    (x * x + 1.0).sqrt().recip()
}

/// The deflection-independent constants of a plain control surface (the elevator) of
/// chord ratio `chord_ratio`: thin-airfoil effectiveness `tau`, the moment factor
/// `sin(theta_f)(1 - cos(theta_f))/2` and the profile-drag factor `0.9 (c_f/c)^1.38`.
/// Built once per surface (they cost an `acos`, a `powf` and three trigonometric calls,
/// which [`control_increment`] would otherwise repeat at every evaluation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControlSurface {
    /// Chord ratio `c_f/c`.
    pub chord_ratio: f64,
    tau: f64,
    moment_factor: f64,
    drag_factor: f64,
}

impl ControlSurface {
    /// The constants of a control surface of chord ratio `chord_ratio`.
    pub fn new(chord_ratio: f64) -> Self {
        let (tau, thf) = flap_tau(chord_ratio);
        ControlSurface {
            chord_ratio,
            tau,
            moment_factor: thf.sin() * (1.0 - thf.cos()) / 2.0,
            drag_factor: 0.9 * chord_ratio.powf(1.38),
        }
    }

    /// The increments at deflection `delta_rad` and angle of attack with cosine
    /// `cos_alpha`, on a surface of thin-section slope `a_thin` (see
    /// [`control_increment`]).
    #[inline]
    fn increment<T: Real>(&self, a_thin: f64, delta_rad: T, cos_alpha: T) -> SectionCoeffs<T> {
        let eta = plain_flap_efficiency(delta_rad);
        let sd = delta_rad.sin();
        SectionCoeffs {
            cl: eta * delta_rad * cos_alpha * cos_alpha * (a_thin * self.tau),
            cd: sd * sd * self.drag_factor,
            cm: -(eta * delta_rad) * self.moment_factor,
        }
    }
}

/// Lift, drag and moment increments of a plain control surface (the elevator) of
/// chord ratio `chord_ratio` deflected by `delta_rad` on a surface whose thin-section
/// slope is `a_thin` (per rad), at angle of attack `alpha_rad`: thin-airfoil
/// effectiveness `tau` and moment `dC_m = -eta delta sin(theta_f)(1 - cos(theta_f))/2`
/// with the deflection-dependent efficiency [`plain_flap_efficiency`], the lift faded
/// with `cos^2(alpha)` like the flaps', and the plain-flap profile drag
/// `0.9 (c_f/c)^1.38 sin^2(delta)`.
pub fn control_increment<T: Real>(
    a_thin: f64,
    chord_ratio: f64,
    delta_rad: T,
    alpha_rad: T,
) -> SectionCoeffs<T> {
    ControlSurface::new(chord_ratio).increment(a_thin, delta_rad, alpha_rad.cos())
}

impl WingCurves {
    /// Curves for a wing of aspect ratio `ar` with a configuration.
    ///
    /// Effective-angle (lifting-line) model: at every knot of the section table
    /// (0.25 deg) the finite wing's lift solves `C_L = c_l,dev(alpha - k C_L cos^2(alpha))`
    /// with `k` = [`induced_angle_factor`] (the induced angle fades out towards 90 deg,
    /// where lifting-line theory no longer applies), by Newton's method continued
    /// outwards from zero angle of attack. `c_l,dev` is the section with its devices:
    /// the slat's angle map, chord scaling and lift ramp, and the flap's section
    /// increment `2 pi tau eta delta_f cos^2(alpha)`. So the finite wing loses slope
    /// through the induced angle and keeps the section's maximum lift, reached at a
    /// larger angle. Drag is the section drag at the effective angle plus the devices'
    /// and the induced drag `C_L^2 cos^2(alpha)/(pi e AR)`; the moment is the section's
    /// at the effective angle plus the flap increment.
    pub fn new(
        section: Arc<SectionData>,
        ar: f64,
        e: f64,
        cfg: HldConfig,
        hld: &HldParams,
    ) -> Self {
        let k = induced_angle_factor(ar, e);
        let devices = Devices::new(&section, cfg, hld);
        let dev = |a: f64| -> (f64, f64) {
            let c = devices.section(&section, num_dual::Dual64::from_re(a).derivative());
            (c.cl.re, c.cl.eps)
        };
        let h = 0.25f64.to_radians();
        let n = (2.0 * PI / h).round() as usize; // knots -pi..pi, the last = the first
        let i0 = n / 2; // alpha = 0
        let solve = |a: f64, guess: f64| -> f64 {
            let w = k * a.cos().powi(2);
            let mut c = guess;
            for _ in 0..60 {
                let (f, df) = dev(a - w * c);
                let g = c - f;
                let dg = 1.0 + w * df;
                let step = if dg > 0.05 { g / dg } else { g };
                c -= step.clamp(-0.2, 0.2);
                if step.abs() < 1e-13 {
                    break;
                }
            }
            c
        };
        // each quarter circle from its attached-flow end (0 or 180 deg) towards +-90 deg
        // (where the induced angle fades out and the quarters meet): the lifting-line
        // solution up to the largest lift magnitude of the quarter, then the induced
        // angle held at its value there (faded with cos^2): lifting-line theory does not
        // describe separated flow, and solving it through a steep post-stall drop
        // multiplied the section's drop rate by 1/(1 + k c_l') and folded it (a 0.3
        // jump in C_L within 0.25 deg on the NACA 4412 at AR 4, a hysteresis a
        // quasi-steady model cannot carry); held, the finite wing's post-stall slope is
        // the section's, and the curve is single valued and continuous
        let at = |i: usize| -PI + i as f64 * h;
        // `sign`: the sign of the lift towards +-90 deg (+ for 0..90 and -180..-90 deg)
        // per knot the lift and the lift whose induced angle applies (the same up to
        // the peak)
        let quarter = |idx: Vec<usize>, sign: f64, cl: &mut Vec<f64>, ci: &mut Vec<f64>| {
            let mut peak = f64::NEG_INFINITY; // the largest sign * C_L so far
            let mut held: Option<f64> = None; // the C_L whose induced angle is held
            let mut prev = dev(at(idx[0])).0;
            for &i in &idx {
                let a = at(i);
                let w = k * a.cos().powi(2);
                (cl[i], ci[i]) = match held {
                    Some(c0) => (dev(a - w * c0).0, c0),
                    None => {
                        let c = solve(a, prev);
                        if sign * c < peak && peak > 0.0 {
                            // past the quarter's largest lift
                            let c0 = sign * peak;
                            held = Some(c0);
                            (dev(a - w * c0).0, c0)
                        } else {
                            peak = peak.max(sign * c);
                            (c, c)
                        }
                    }
                };
                prev = cl[i];
            }
        };
        let q = n / 4;
        let mut cl = vec![0.0; n + 1];
        let mut ci = vec![0.0; n + 1];
        quarter((i0..=i0 + q).collect(), 1.0, &mut cl, &mut ci);
        quarter((i0 + q..=n).rev().collect(), -1.0, &mut cl, &mut ci);
        quarter((i0 - q..=i0).rev().collect(), -1.0, &mut cl, &mut ci);
        quarter((0..=i0 - q).collect(), 1.0, &mut cl, &mut ci);
        cl[n] = cl[0];
        ci[n] = ci[0];
        let alphas: Vec<f64> = (0..=n).map(|i| (-PI + i as f64 * h).min(PI)).collect();
        let mut cd = vec![0.0; n + 1];
        let mut cm = vec![0.0; n + 1];
        for i in 0..=n {
            let a = alphas[i];
            let c2 = a.cos().powi(2);
            // the induced angle k cos^2 C_ind, and the induced drag C_L times it
            let s = devices.section(&section, a - k * c2 * ci[i]);
            cd[i] = s.cd + cl[i] * k * c2 * ci[i];
            cm[i] = s.cm;
        }
        cd[n] = cd[0];
        cm[n] = cm[0];
        let table = SectionData::from_knots(
            format!("{} (finite wing, AR {ar:.2}, {cfg})", section.name),
            section.reynolds,
            &alphas,
            &[cl, cd, cm],
        );
        // slopes over +-1 deg about the section's zero-lift angle
        let a2 = section.lift_slope_per_rad();
        let a0 = section.zero_lift_angle_rad();
        let d = 1f64.to_radians();
        let a3 = (table.coeffs(a0 + d).cl - table.coeffs(a0 - d).cl) / (2.0 * d);
        WingCurves {
            table,
            aspect_ratio: ar,
            span_efficiency: e,
            lift_ratio: a3 / a2,
            lift_slope_per_rad: a3,
            thin_lift_slope_per_rad: 2.0 * PI / (1.0 + 2.0 * PI * k),
        }
    }

    /// Coefficients of the finite wing at angle of attack `alpha_rad` (wrapped to
    /// -pi..pi): the tabulated effective-angle solution (periodic Hermite, exact
    /// derivatives of the interpolant for dual numbers).
    #[inline]
    pub fn coeffs<T: Real>(&self, alpha_rad: T) -> SectionCoeffs<T> {
        self.table.coeffs(wrap_pi(alpha_rad))
    }

    /// Coefficients with a plain control surface (the elevator) of chord ratio
    /// `chord_ratio` deflected by `delta_rad`: [`Self::coeffs`] plus
    /// [`control_increment`] on this surface, with the induced drag of the added lift.
    #[inline]
    pub fn coeffs_with_control<T: Real>(
        &self,
        alpha_rad: T,
        chord_ratio: f64,
        delta_rad: T,
    ) -> SectionCoeffs<T> {
        self.coeffs_with_control_surface(alpha_rad, &ControlSurface::new(chord_ratio), delta_rad)
    }

    /// [`Self::coeffs_with_control`] with the control surface's constants built once.
    #[inline]
    pub fn coeffs_with_control_surface<T: Real>(
        &self,
        alpha_rad: T,
        control: &ControlSurface,
        delta_rad: T,
    ) -> SectionCoeffs<T> {
        let c = self.coeffs(alpha_rad);
        let ca = alpha_rad.cos();
        let inc = control.increment(self.thin_lift_slope_per_rad, delta_rad, ca);
        let cl = c.cl + inc.cl;
        SectionCoeffs {
            cl,
            cd: c.cd
                + inc.cd
                + (cl * cl - c.cl * c.cl) * ca * ca
                    / (PI * self.span_efficiency * self.aspect_ratio),
            cm: c.cm + inc.cm,
        }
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
        assert!(flaps.coeffs(a).cl > clean.coeffs(a).cl + 0.2);
        assert!(flaps.coeffs(a).cm < clean.coeffs(a).cm);
        assert!(flaps.coeffs(a).cd > clean.coeffs(a).cd);
        // below 5 deg the slat only scales the section by c'/c (the induced angle makes
        // the finite wing's gain a little smaller)
        let r = slats.coeffs(a).cl / clean.coeffs(a).cl;
        assert!(r > 1.05 && r < 1.1, "{r}");
        // phi is monotone
        let mut prev = f64::NEG_INFINITY;
        for i in -1800..1800 {
            let pd = Devices::new(&s, HldConfig::Slats, &hld)
                .phi(num_dual::Dual64::from_re((i as f64 * 0.1).to_radians()).derivative());
            let (p, dp) = (pd.re, pd.eps);
            assert!(p > prev && dp > 0.0);
            prev = p;
        }
        // between a2 = 25 deg and 30 deg the slatted section is the clean one 10 deg
        // earlier, scaled by c'/c, plus the full lift ramp
        let a = 27f64.to_radians();
        let dev = Devices::new(&s, HldConfig::Slats, &hld);
        let expect = 1.1 * s.coeffs(a - 10f64.to_radians()).cl + dev.slat_ramp;
        assert!((dev.section(&s, a).cl - expect).abs() < 1e-9);
        assert!(HldConfig::ALL
            .iter()
            .all(|c| c.name().parse::<HldConfig>().unwrap() == *c));
        assert!("foo".parse::<HldConfig>().is_err());
    }

    #[test]
    fn flap_moment_follows_thin_airfoil_theory() {
        // the defect: the increment was divided by 4, half of -(delta/2) sin(th)(1 - cos(th))
        // a section of constant moment: the effective angles of the two wings differ
        let s = stalling_section();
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
        // the finite wing keeps the section's maximum lift, so its increment too
        let d = max(&slats) - max(&clean);
        assert!((d - hld.slat_clmax_increment).abs() < 0.03, "dc_lmax {d}");
        let dcd = slats.coeffs(0.0).cd - clean.coeffs(0.0).cd;
        assert!(dcd >= hld.slat_cd_increment, "dcd {dcd}");
    }

    #[test]
    fn finite_wing_loses_slope_not_maximum_lift() {
        // the defect: the whole section curve was scaled by a3D/a2D, so C_Lmax fell too
        let s = stalling_section();
        let hld = HldParams::default();
        let grid = |f: &dyn Fn(f64) -> f64| {
            (0..450)
                .map(|i| f((i as f64 * 0.1).to_radians()))
                .fold(f64::NEG_INFINITY, f64::max)
        };
        let clmax_2d = grid(&|a| s.coeffs(a).cl);
        for ar in [4.0, 6.4] {
            let w = WingCurves::new(s.clone(), ar, 0.9, HldConfig::None, &hld);
            let k = induced_angle_factor(ar, 0.9);
            let expect = 2.0 * PI / (1.0 + 2.0 * PI * k);
            assert!(
                (w.lift_slope_per_rad - expect).abs() < 0.02 * expect,
                "AR {ar}: slope {} vs lifting line {expect}",
                w.lift_slope_per_rad
            );
            let clmax_3d = grid(&|a| w.coeffs(a).cl);
            assert!(
                (clmax_3d - clmax_2d).abs() < 0.02 * clmax_2d,
                "AR {ar}: C_Lmax {clmax_3d} vs section {clmax_2d}"
            );
            // the stall moves out by about the induced angle at C_Lmax
            let stall = |f: &dyn Fn(f64) -> f64| {
                (0..450)
                    .map(|i| (i as f64 * 0.1).to_radians())
                    .max_by(|x, y| f(*x).total_cmp(&f(*y)))
                    .unwrap()
            };
            let shift = stall(&|a| w.coeffs(a).cl) - stall(&|a| s.coeffs(a).cl);
            let induced = k * clmax_2d * 15f64.to_radians().cos().powi(2);
            assert!(
                (shift - induced).abs() < 1.5f64.to_radians(),
                "AR {ar}: stall shift {} deg vs induced {} deg",
                shift.to_degrees(),
                induced.to_degrees()
            );
            // and the curve is continuous (no jump at the stall)
            for i in -1799..1800 {
                let a = (i as f64 * 0.1).to_radians();
                let d = (w.coeffs(a + 0.1f64.to_radians()).cl - w.coeffs(a).cl).abs();
                assert!(d < 0.05, "AR {ar}: jump {d} at {} deg", i as f64 * 0.1);
            }
        }
    }

    #[test]
    fn a_steep_section_stall_gives_a_continuous_finite_wing_stall() {
        // a drop of 0.6 within 1 deg (-34 per rad): solved through, the lifting-line
        // equation folds (1 + k c_l' < 0) and the finite wing's lift jumped; with the
        // induced angle held past the peak the drop is no steeper than the section's
        let x: Vec<f64> = (0..=1440)
            .map(|i| -PI + i as f64 * 0.25f64.to_radians())
            .collect();
        let st = 15f64.to_radians();
        let cl: Vec<f64> = x
            .iter()
            .map(|&a| {
                let m = a.abs();
                let v = if m <= st {
                    2.0 * PI * m
                } else if m <= st + 1f64.to_radians() {
                    2.0 * PI * st - 0.6 * (m - st) / 1f64.to_radians()
                } else {
                    (2.0 * PI * st - 0.6).min(1.8 * m.sin() * m.cos() + 0.6)
                };
                v * a.signum()
            })
            .collect();
        let cd: Vec<f64> = x.iter().map(|a| 0.01 + 1.8 * a.sin().powi(2)).collect();
        let cm: Vec<f64> = x.iter().map(|_| 0.0).collect();
        let s = Arc::new(SectionData::from_knots(
            "steep".into(),
            1e5,
            &x,
            &[cl, cd, cm],
        ));
        let w = WingCurves::new(s.clone(), 4.0, 0.9, HldConfig::None, &HldParams::default());
        let step = 0.05f64.to_radians();
        let worst = |f: &dyn Fn(f64) -> f64| {
            (-3600..3600)
                .map(|i| {
                    let a = i as f64 * step;
                    (f(a + step) - f(a)).abs()
                })
                .fold(0.0f64, f64::max)
        };
        let section = worst(&|a| s.coeffs(a).cl);
        let wing = worst(&|a| w.coeffs(a).cl);
        assert!(
            wing <= 1.05 * section,
            "wing {wing} vs section {section} per 0.05 deg"
        );
        // and the maximum lift is the section's
        let max = |f: &dyn Fn(f64) -> f64| {
            (0..900)
                .map(|i| f(i as f64 * step))
                .fold(f64::MIN, f64::max)
        };
        let (m2, m3) = (max(&|a| s.coeffs(a).cl), max(&|a| w.coeffs(a).cl));
        assert!((m3 - m2).abs() < 0.01 * m2, "C_Lmax {m3} vs {m2}");
    }

    #[test]
    fn elevator_is_a_lift_increment_that_leaves_the_angle_of_attack() {
        let s = stalling_section();
        let hld = HldParams::default();
        let tail = WingCurves::new(s, 6.4, 0.9, HldConfig::None, &hld);
        let (tau, th) = flap_tau(0.4);
        let d = 20f64.to_radians();
        let inc = control_increment(2.0 * PI, 0.4, d, 0.0);
        // thin-airfoil effectiveness times the efficiency 0.75 at 20 deg
        assert!((inc.cl - 2.0 * PI * tau * 0.75 * d).abs() < 2e-3 * inc.cl);
        let m = -plain_flap_efficiency(d) * d * th.sin() * (1.0 - th.cos()) / 2.0;
        assert!((inc.cm - m).abs() < 1e-12);
        assert!(inc.cd > 0.0);
        // odd in the deflection (lift, moment), even in drag
        let neg = control_increment(2.0 * PI, 0.4, -d, 0.0);
        assert!((neg.cl + inc.cl).abs() < 1e-12 && (neg.cm + inc.cm).abs() < 1e-12);
        assert!((neg.cd - inc.cd).abs() < 1e-12);
        // on the surface: the stall angle does not move with the deflection (it did when
        // the elevator was an angle shift), the lift just rises by the increment
        let peak = |delta: f64| {
            (0..450)
                .map(|i| (i as f64 * 0.1).to_radians())
                .max_by(|x, y| {
                    let f = |a: f64| tail.coeffs_with_control(a, 0.4, delta).cl;
                    f(*x).total_cmp(&f(*y))
                })
                .unwrap()
        };
        assert!((peak(d) - peak(0.0)).abs() < 1.0f64.to_radians());
        let a = 5f64.to_radians();
        let c0 = tail.coeffs(a);
        let c = tail.coeffs_with_control(a, 0.4, d);
        let expect = control_increment(tail.thin_lift_slope_per_rad, 0.4, d, a).cl;
        assert!((c.cl - c0.cl - expect).abs() < 1e-12);
        // zero deflection changes nothing
        let z = tail.coeffs_with_control(a, 0.4, 0.0);
        assert!((z.cl - c0.cl).abs() + (z.cd - c0.cd).abs() + (z.cm - c0.cm).abs() < 1e-15);
    }

    #[test]
    fn flap_tau_values() {
        let (tau, _) = flap_tau(0.3);
        assert!((tau - 0.661).abs() < 2e-3, "{tau}");
        assert!((flap_tau(1.0).0 - 1.0).abs() < 1e-12);
        assert!(flap_tau(0.0).0.abs() < 1e-12);
    }
}
