//! Validation of the BEMT at incidence (issue 16): the isolated Beaver propeller (TU
//! Delft, 4 blades, D = 0.237 m) against Sinnige et al. (2019), thrust coefficient
//! against the angle between shaft and free stream at J = 0.9, V = 40 m/s
//! (`data/validation/beaver_sinnige2019/`, sources in data/validation/README.md).
//!
//! The paper's transitions run the propellers through 0..90 deg of inflow angle; the
//! UIUC data validate axial inflow only. This measurement covers 0..20 deg.
//!
//! What is compared: the rise of thrust with incidence, `CT(alpha) / CT(0)`; the
//! absolute CT(0) is printed, not asserted. The blade sections are the Beaver's own:
//! NeuralFoil tables of its published section at r/R = 0.80 (made by
//! `tools/airfoils/make_table.py --coordinates`, Ncrit 6, at Re 45k..300k, commands in
//! the tables' headers), the one shape at every station (the published blade has
//! slightly different sections inboard).
//!
//! History: the first run of this rule used the project's NACA 4412 tables as a
//! stand-in section (as for the APC propellers). It failed: CT(0) 0.1150 against
//! 0.0541 (+113 %; NACA 4412's zero-lift angle is ~-4 deg, the Beaver section's
//! ~-1.5 deg), ratio rms error 0.059 (paper's model 0.055). The section was then
//! replaced by the Beaver's own (an input that was wrong, not a tuned one); the rule
//! below was not changed.
//!
//! Measured with the Beaver section (this test prints them): validated set, ratio rms
//! error 0.0275 (max 0.045; rule met), paper's model 0.0297; but the absolute thrust is
//! high at this J, CT(0) 0.0760 against 0.0541 (+40 %; paper's model +63 %), and so is
//! the rise of CT from 0 to 19.8 deg (0.0272 against 0.0190): near zero thrust (J 0.9)
//! CT moves ~0.018 per degree of blade angle, so +40 % is ~1.2 deg of pitch or of the
//! section's zero-lift angle. The in-plane (normal) force is printed; the data have
//! none, so it is not validated here.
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
use tailsit::aero::propeller::{Inflow, Sections};
use tailsit::aero::Propeller;

const RHO: f64 = 1.225;
const J: f64 = 0.9;
const V_M_S: f64 = 40.0;

/// The Beaver blade file (`beaver.csv`: the published chord and pitch distributions,
/// the section at r/R = 0.80, its tables at Re 45k..300k and the single one at 1.4e5,
/// the 0.75 R station's Reynolds number).
fn beaver(inflow: Inflow, sections: Sections) -> Propeller {
    Propeller::from_file(data("validation/beaver_sinnige2019/beaver.csv"))
        .unwrap()
        .with_inflow(inflow)
        .with_sections(sections)
        .unwrap()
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
        (
            "paper (uniform, one table)",
            Inflow::Uniform,
            Sections::Single,
        ),
        (
            "validated (tip loss, Re sections)",
            Inflow::AnnularPrandtl,
            Sections::Reynolds,
        ),
    ] {
        let p = beaver(inflow, sections);
        let (ct0, _) = coeffs_at(&p, a0);
        let mut err = Vec::new();
        let mut rise = (0.0, 0.0);
        for r in &meas {
            let (ct, cn) = coeffs_at(&p, r[0]);
            err.push(ct / ct0 - r[1] / ct0_meas);
            rise = (ct - ct0, r[1] - ct0_meas);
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
            "Beaver at J 0.9, {label}: CT(0) {ct0:.4} against {ct0_meas:.4} ({:+.1} %); CT(alpha)/CT(0) over 0..20 deg: rms error {rms:.4}, max {max:.4}; rise of CT to 19.8 deg {:.4} against {:.4}",
            100.0 * (ct0 / ct0_meas - 1.0),
            rise.0,
            rise.1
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
