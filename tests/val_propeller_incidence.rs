//! Validation of the BEMT at incidence (issue 16): the isolated Beaver propeller (TU
//! Delft, 4 blades, D = 0.237 m) against Sinnige et al. (2019), thrust coefficient
//! against the angle between shaft and free stream at J = 0.9, V = 40 m/s
//! (`data/validation/beaver_sinnige2019/`, sources in data/validation/README.md).
//!
//! The paper's transitions run the propellers through 0..90 deg of inflow angle; the
//! UIUC data validate axial inflow only. This measurement covers 0..20 deg.
//!
//! What is compared: the rise of thrust with incidence, `CT(alpha) / CT(0)`. The
//! Beaver's own blade sections are not in the project, so the blade is modelled with
//! the project's NACA 4412 tables (the same stand-in as for the APC propellers); the
//! absolute CT(0) then carries the section error and is printed, not asserted.
//!
//! **Rule, fixed before the model was run on these data**: the RMS over the 21 measured
//! incidences of `CT_model(alpha)/CT_model(alpha_0) - CT_meas(alpha)/CT_meas(alpha_0)`
//! (`alpha_0` = -0.2 deg, the first measured point) is at most 0.03 for the validated
//! model set (annular momentum with Prandtl's tip and hub loss, sections at their own
//! Reynolds number). Why 0.03: the data's own scatter about a smooth cubic in alpha is
//! 1.0 % of CT(0) RMS (2.4 % at worst); the tolerance is three times it. The paper's
//! model (uniform inflow, one table) is printed beside it.
mod common;
use common::*;
use std::f64::consts::PI;
use tailsit::aero::propeller::Inflow;
use tailsit::aero::Propeller;

const RHO: f64 = 1.225;
const RADIUS_M: f64 = 0.1185;
const BLADES: usize = 4;
const J: f64 = 0.9;
const V_M_S: f64 = 40.0;

/// The Beaver blade: the chord stations with the pitch angle interpolated onto them
/// (the two published distributions are on slightly different r/R grids).
fn beaver(inflow: Inflow, sections: PropellerSections) -> Propeller {
    let dir = data("validation/beaver_sinnige2019");
    let chord = numeric_rows(&dir.join("chord.txt"));
    let twist = numeric_rows(&dir.join("twist.txt"));
    let r: Vec<f64> = chord.iter().map(|c| c[0]).collect();
    let c: Vec<f64> = chord.iter().map(|c| c[1]).collect();
    let (tr, tb): (Vec<f64>, Vec<f64>) = twist.iter().map(|t| (t[0], t[1])).unzip();
    let beta: Vec<f64> = r.iter().map(|&x| interp(&tr, &tb, x)).collect();
    naca4412_propeller("beaver", 2.0 * RADIUS_M, BLADES, &r, &c, &beta, 0.0, inflow, sections)
}

/// Linear interpolation in increasing `xs`, held at the ends.
fn interp(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    if x <= xs[0] {
        return ys[0];
    }
    for k in 1..xs.len() {
        if x <= xs[k] {
            let t = (x - xs[k - 1]) / (xs[k] - xs[k - 1]);
            return ys[k - 1] + t * (ys[k] - ys[k - 1]);
        }
    }
    ys[ys.len() - 1]
}

/// Thrust and normal-force coefficients (`/ (rho n^2 D^4)`) at incidence `alpha_deg`.
fn coeffs_at(p: &Propeller, alpha_deg: f64) -> (f64, f64) {
    let d = p.diameter_m;
    let n = V_M_S / (J * d);
    let a = alpha_deg.to_radians();
    let o = p.solve(RHO, 2.0 * PI * n, V_M_S * a.cos(), V_M_S * a.sin());
    let k = RHO * n * n * d.powi(4);
    (o.thrust_n / k, o.inplane_force_n / k)
}

#[test]
fn val_beaver_propeller_thrust_against_incidence() {
    let meas = numeric_rows(&data("validation/beaver_sinnige2019/ct_incidence_j0.9.txt"));
    assert_eq!(meas.len(), 21, "the 21 measured incidences");
    let (a0, ct0_meas) = (meas[0][0], meas[0][1]);
    let mut rms_by = Vec::new();
    for (label, inflow, sections) in [
        ("paper (uniform, one table)", Inflow::Uniform, PropellerSections::Single),
        (
            "validated (tip loss, Re sections)",
            Inflow::AnnularPrandtl,
            PropellerSections::ByReynolds,
        ),
    ] {
        let p = beaver(inflow, sections);
        let (ct0, _) = coeffs_at(&p, a0);
        let mut err = Vec::new();
        for r in &meas {
            let (ct, cn) = coeffs_at(&p, r[0]);
            err.push(ct / ct0 - r[1] / ct0_meas);
            if (r[0] - 9.81).abs() < 1e-9 || (r[0] - 19.8).abs() < 1e-9 {
                println!(
                    "  {label}: alpha {:5.2} deg: CT {ct:.4} (measured {:.4}), ratio {:.3} (measured {:.3}); normal force coefficient {cn:.4} (no measurement)",
                    r[0],
                    r[1],
                    ct / ct0,
                    r[1] / ct0_meas
                );
            }
        }
        let (rms, max) = rms_max(&err);
        println!(
            "Beaver at J 0.9, {label}: CT(0) {ct0:.4} against {ct0_meas:.4} ({:+.1} %); CT(alpha)/CT(0) over 0..20 deg: rms error {rms:.4}, max {max:.4}",
            100.0 * (ct0 / ct0_meas - 1.0)
        );
        rms_by.push(rms);
    }
    // the rule in the module docs, on the validated set
    assert!(
        rms_by[1] <= 0.03,
        "validated set: CT(alpha)/CT(0) rms error {} > 0.03",
        rms_by[1]
    );
}
