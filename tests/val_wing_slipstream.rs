//! Validation of the wing-in-slipstream strip model (issue 16): the PROWIM wing with
//! two propellers (Veldhuis 2005) against its pressure-tap loading with propellers on
//! and off (`data/validation/prowim_veldhuis2005/`, sources in data/validation/README.md).
//!
//! The model (crates/dynamics/src/forces.rs) splits the wing into the parts immersed in
//! each slipstream (width `d_s` of the stream tube at the quarter chord) and the free
//! rest; an immersed part sees `(U + k_s v0, W)`, a free part the free stream. The
//! vehicle file `prowim.toml` describes the PROWIM model (wing, two Beaver propellers at
//! 2y/b = 0.469, 0.26 m ahead of the quarter chord; every other part negligible). The
//! propellers run at the experiment's thrust setting: the shaft speed is the one that
//! gives C_T = T / (rho n^2 D^4) = 0.121 (J 0.85, V 50 m/s: T = 28.6 N each) at 0 deg,
//! held at 4 and 10 deg (the experiment holds J).
//!
//! **What is compared, and the rule, fixed before the model was run on these data.**
//! The slipstream's mean lift increment: the measured one is the mean, over the tap
//! stations inside the propeller's span (|2y/b - 0.469| <= R / (b/2) = 0.184), of the
//! section normal-force coefficient with propellers on minus that with them off (the
//! props-off loading interpolated to the station); the model's is the immersed part's
//! normal-force coefficient (on the free-stream dynamic pressure) minus the free part's.
//! Both at 4 and 10 deg (at 0 deg the symmetric section gives the model no increment;
//! the measured one there is the swirl's, which the model does not have, and is
//! printed). The strip model **reproduces** the increment when
//! `|model - measured| <= 0.25 |measured| + 0.01` at both angles: 0.01 is the
//! resolution of the digitised figure (the props-off loading at 0 deg scatters +-0.005
//! about zero), 25 % an engineering model's band. Printed beside it: the props-off wing
//! lift against the balance (the finite-wing lift curve at Re 8e5).
//!
//! **Measured (first run; pinned below): not reproduced.** Mean increment in the
//! slipstream, model against measured: paper set 0.060 / 0.0185 at 4 deg (+222 %),
//! 0.138 / 0.079 at 10 deg (+76 %); validated set (skewed tube, annular inflow) 0.078
//! (+321 %) and 0.180 (+129 %). The measured reason: the strip model gives the immersed
//! part the stream tube's full dynamic pressure (q_s/q = 1.41 at the wing) and a 2-D
//! lift at the reduced slipstream angle; the taps show the loading inside the slipstream
//! rising by 6 % (4 deg) and 10 % (10 deg) of the free part's, against the ~19 % of the
//! axial velocity increment at the wing (k_s v0 / V, momentum theory at this thrust).
//! Checked, and not the cause: a Prandtl lifting line over the whole span with the
//! slipstream's speed and angle in the immersed strips (200 stations, a one-off script,
//! not in the model) lowers the 2-D strip increment by only 23 % (0.078 -> 0.060 at
//! 4 deg, 0.192 -> 0.148 at 10 deg), about the model's own value; and Patterson &
//! German's finite-slipstream-height factor (J. Aircraft 2016) is 0.98 here (r/c 0.47).
//! What the strip and lifting-line models share, and the measurement contradicts, is the
//! immersed part seeing the full momentum-theory velocity increment; the swirl (inboard
//! up: +0.05..0.17 on the up-going side, -0.04..+0.05 on the down-going side at
//! 10 deg) is averaged out by the mean, as a swirl-free model must.
//! Props off, the wing curves over-predict the balance lift (rms 0.080, max 0.157 at
//! 9.5 deg: slope 0.079 against 0.064 per deg). Helmbold's thin-wing slope for this
//! aspect ratio is 0.076 per deg (`2 pi AR / (2 + sqrt(AR^2 + 4))`, AR 5.33): the
//! model is within 4 % of lifting-line theory, the measurement 16 % below it (the
//! nacelles, which stay on with the propellers off, are a candidate).
//!
//! **The two published measures disagree, and the model lies between them** (printed as
//! context, added after the first run; the verdict stays the taps'): the balance's lift
//! increment (props on minus off; it carries the propellers' thrust and normal force and
//! the nacelles) is 0.054 at 4 deg and 0.134 at 10 deg, against the model's whole-vehicle
//! increment 0.034 and 0.081 (paper set; validated 0.040, 0.092): by the balance the
//! model under-predicts by ~40 %. Of the model's 0.034 at 4 deg, 0.021 is the wing's
//! (0.060 x 0.356 immersed) and 0.013 the propellers' own forces, so the balance implies
//! a wing-and-nacelle increment of ~0.04 where the taps give the wing 0.0066
//! (0.0185 x 0.355). Which is right cannot be settled from these digitised data (the
//! taps' normalisation, the nacelle's lift and the taps' spanwise sampling are the
//! candidates); the strip model is therefore neither confirmed nor refuted beyond "within
//! a factor of about 3 of the wing's increment".
mod common;
use common::*;
use tailsit::aero::Real;
use tailsit::dynamics::spec::ModelSet;
use tailsit::dynamics::Vehicle;

const V_M_S: f64 = 50.0;
const J: f64 = 0.85;
const CT: f64 = 0.121;
const D_EXP_M: f64 = 0.236;
const RHO: f64 = 1.225;
/// Propeller centre and radius in 2y/b.
const Y_PROP: f64 = 0.469;
const R_OVER_SEMISPAN: f64 = 0.118 / 0.64;

fn dir() -> std::path::PathBuf {
    data("validation/prowim_veldhuis2005")
}

/// `(alpha_deg, 2y/b, cn)` rows of one loading file at one angle, in span order.
fn loading(file: &str, alpha_deg: f64) -> Vec<(f64, f64)> {
    numeric_rows(&dir().join(file))
        .into_iter()
        .filter(|r| r.len() == 3 && r[0] == alpha_deg)
        .map(|r| (r[1], r[2]))
        .collect()
}

/// Linear interpolation in `pts` (increasing x), held at the ends.
fn interp(pts: &[(f64, f64)], x: f64) -> f64 {
    if x <= pts[0].0 {
        return pts[0].1;
    }
    for k in 1..pts.len() {
        if x <= pts[k].0 {
            let t = (x - pts[k - 1].0) / (pts[k].0 - pts[k - 1].0);
            return pts[k - 1].1 + t * (pts[k].1 - pts[k - 1].1);
        }
    }
    pts[pts.len() - 1].1
}

/// The measured mean increment inside the propeller's span at `alpha_deg`.
fn measured_increment(alpha_deg: f64) -> f64 {
    let off = loading("cn_props_off.txt", alpha_deg);
    let on = loading("cn_props_on.txt", alpha_deg);
    let inside: Vec<f64> = on
        .iter()
        .filter(|(y, _)| (y - Y_PROP).abs() <= R_OVER_SEMISPAN)
        .map(|&(y, cn)| cn - interp(&off, y))
        .collect();
    assert!(inside.len() >= 6, "{} stations inside", inside.len());
    inside.iter().sum::<f64>() / inside.len() as f64
}

/// Section normal-force coefficient of the wing curves at `alpha`.
fn cn(v: &Vehicle, alpha: f64) -> f64 {
    let c = v.wing_curves().coeffs(alpha);
    c.cl * alpha.cos() + c.cd * alpha.sin()
}

/// The model at `alpha_deg` and shaft speed `omega`: (immersed-minus-free normal-force
/// increment, thrust per propeller N, immersed fraction of the wing, free-part cn).
fn model(v: &Vehicle, alpha_deg: f64, omega: f64) -> (f64, f64, f64, f64) {
    let a = alpha_deg.to_radians();
    let x = [V_M_S * a.cos(), V_M_S * a.sin(), 0.0, 0.0, 0.0, 0.0, omega];
    let d = v.forces_generic(&x, &[0.0, 10.0]);
    let q_ratio = d.q_immersed_pa.val() / d.q_free_pa.val();
    let free = cn(v, d.alpha_wing_free_rad);
    let immersed = cn(v, d.alpha_wing_immersed_rad) * q_ratio;
    (immersed - free, d.thrust_n, d.immersed_fraction, free)
}

/// The model's whole lift coefficient (wing and propellers, on the wing area and the
/// free-stream dynamic pressure) at `alpha_deg` and shaft speed `omega`: what the
/// balance measures (it carries the propellers' own forces).
fn model_total_cl(v: &Vehicle, alpha_deg: f64, omega: f64) -> f64 {
    let a = alpha_deg.to_radians();
    let x = [V_M_S * a.cos(), V_M_S * a.sin(), 0.0, 0.0, 0.0, 0.0, omega];
    let d = v.forces_generic(&x, &[0.0, 10.0]);
    let lift = d.x_force_n * a.sin() - d.z_force_n * a.cos();
    lift / (d.q_free_pa * v.wing_area_m2())
}

/// The shaft speed that gives the experiment's thrust setting at 0 deg (bisection).
fn omega_for_thrust(v: &Vehicle) -> f64 {
    let n = V_M_S / (J * D_EXP_M);
    let target = CT * RHO * n * n * D_EXP_M.powi(4);
    let (mut lo, mut hi) = (500.0, 5000.0);
    assert!(model(v, 0.0, lo).1 < target && model(v, 0.0, hi).1 > target);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if model(v, 0.0, mid).1 < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn val_prowim_wing_lift_increment_in_the_slipstream() {
    let base = Vehicle::from_file(dir().join("prowim.toml")).unwrap();
    // props off: the finite wing against the balance
    let balance = numeric_rows(&dir().join("cl_props_off_balance.txt"));
    let e: Vec<f64> = balance
        .iter()
        .map(|r| base.wing_curves().coeffs(r[0].to_radians()).cl - r[1])
        .collect();
    let (rms, max) = rms_max(&e);
    println!(
        "PROWIM props off, wing CL against the balance (0..9.5 deg, {} points): rms {rms:.4}, max {max:.4}",
        e.len()
    );
    println!(
        "measured slipstream increment (props on - off, mean inside the propeller's span) at 0 deg: {:.4} (swirl; the model has none)",
        measured_increment(0.0)
    );
    let mut verdicts = Vec::new();
    for set in ModelSet::ALL {
        let v = base.clone().with_models(set).unwrap();
        let omega = omega_for_thrust(&v);
        for alpha in [4.0, 10.0] {
            let (inc, thrust, frac, free) = model(&v, alpha, omega);
            let meas = measured_increment(alpha);
            let ok = (inc - meas).abs() <= 0.25 * meas.abs() + 0.01;
            println!(
                "PROWIM {} set, alpha {alpha:4.1} deg (omega {omega:.0} rad/s, thrust {thrust:.2} N, immersed fraction {frac:.3}): increment model {inc:.4} against measured {meas:.4} ({:+.0} %), free-part cn {free:.4}: {}",
                set.name(),
                100.0 * (inc / meas - 1.0),
                if ok { "reproduced" } else { "NOT reproduced" }
            );
            verdicts.push((set.name(), alpha, ok, inc / meas));
            // context, not the verdict: the balance's lift increment (props on - off),
            // which carries the propellers' thrust and normal force and the nacelles,
            // against the model's whole-vehicle increment
            // (the props-off balance ends at 9.47 deg: extended along its last segment)
            let bal = |f: &str| {
                let rows: Vec<(f64, f64)> = numeric_rows(&dir().join(f))
                    .into_iter()
                    .map(|r| (r[0], r[1]))
                    .collect();
                let (a, b) = (rows[rows.len() - 2], rows[rows.len() - 1]);
                if alpha > b.0 {
                    b.1 + (alpha - b.0) * (b.1 - a.1) / (b.0 - a.0)
                } else {
                    interp(&rows, alpha)
                }
            };
            let model_total =
                model_total_cl(&v, alpha, omega) - v.wing_curves().coeffs(alpha.to_radians()).cl;
            println!(
                "    balance context: CL increment model (wing + propellers) {model_total:.4} against measured {:.4}",
                bal("cl_props_on_balance.txt") - bal("cl_props_off_balance.txt")
            );
        }
    }
    // the verdicts pinned as they came out (first run, the rule above unchanged):
    // NOT reproduced with either set at either angle; model/measured 3.22 and 1.76
    // (paper set), 4.21 and 2.29 (validated set) at 4 and 10 deg (the reason in the
    // module docs). A change of the model that moves a verdict, or a ratio out of
    // 1.5..5, fails here and must be re-judged.
    for (set, alpha, ok, ratio) in verdicts {
        assert!(
            !ok,
            "{set} set at {alpha} deg now reproduces the increment: re-judge"
        );
        assert!(
            (1.5..5.0).contains(&ratio),
            "{set} set at {alpha} deg: model/measured {ratio:.2} moved"
        );
    }
}
