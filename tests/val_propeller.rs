//! Validation of the BEMT propeller against the UIUC measurements of the APC
//! Slow Flyer 10x7 (Brandt & Selig 2011) in `../shared/reference/uiuc_apcsf_10x7/`:
//! static CT and CP against RPM, and CT, CP against advance ratio J at fixed RPM.
//!
//! The UIUC `beta` is about 2.1 deg below APC's own pitch angle at 0.75 R (SOURCES.md):
//! the blade-element model uses a chord-line-referenced NACA 4412 polar, so the test
//! adds that 2.1 deg reference-line offset to every station (the same correction for
//! every case; nothing is fitted per case).
mod common;
use common::*;
use std::sync::Arc;
use tailsit::aero::{Propeller, SectionData};

const RHO: f64 = 1.225;
const D: f64 = 0.254;

fn apc(dir: &std::path::Path) -> Propeller {
    let g = numeric_rows(&dir.join("apcsf_10x7_geom.txt"));
    let col = |k: usize| g.iter().map(|r| r[k]).collect::<Vec<_>>();
    let section = Arc::new(SectionData::from_file(data("airfoils/naca4412_re100k.csv")).unwrap());
    Propeller::from_stations("APC SF 10x7", D, 2, &col(0), &col(1), &col(2), 2.1, section).unwrap()
}

fn coeffs(p: &Propeller, rpm: f64, j: f64) -> (f64, f64) {
    let n = rpm / 60.0;
    let o = p.solve(RHO, 2.0 * std::f64::consts::PI * n, j * n * D, 0.0);
    let ct = o.thrust_n / (RHO * n * n * D.powi(4));
    let cp = o.torque_nm * 2.0 * std::f64::consts::PI * n / (RHO * n.powi(3) * D.powi(5));
    (ct, cp)
}

#[test]
fn val_apc_10x7_static_and_advance_ratio_sweeps() {
    let Some(dir) = reference("uiuc_apcsf_10x7") else {
        return;
    };
    let p = apc(&dir);
    // static
    let st = numeric_rows(&dir.join("apcsf_10x7_static_kt0827.txt"));
    let (mut ect, mut ecp, mut ct_ref) = (vec![], vec![], 0.0);
    for r in &st {
        let (ct, cp) = coeffs(&p, r[0], 0.0);
        ect.push((ct - r[1]) / r[1]);
        ecp.push((cp - r[2]) / r[2]);
        ct_ref += r[1] / st.len() as f64;
    }
    let (ct_rms, ct_max) = rms_max(&ect);
    let (cp_rms, cp_max) = rms_max(&ecp);
    println!(
        "APC 10x7 static ({} RPMs, mean CT {ct_ref:.4}): CT rel. error rms {:.1} % max {:.1} %; CP rel. rms {:.1} % max {:.1} %",
        st.len(), 100.0 * ct_rms, 100.0 * ct_max, 100.0 * cp_rms, 100.0 * cp_max
    );
    // sweeps
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| {
            p.file_name().unwrap().to_string_lossy().contains("_kt08")
                && !p.to_string_lossy().contains("static")
        })
        .collect();
    files.sort();
    let (mut act, mut acp) = (vec![], vec![]);
    for f in &files {
        let rpm: f64 = f
            .file_stem()
            .unwrap()
            .to_string_lossy()
            .rsplit('_')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        let rows = numeric_rows(f);
        let (mut e1, mut e2) = (vec![], vec![]);
        for r in &rows {
            let (ct, cp) = coeffs(&p, rpm, r[0]);
            e1.push(ct - r[1]);
            e2.push(cp - r[2]);
        }
        let ((a, b), (c, d)) = (rms_max(&e1), rms_max(&e2));
        println!("APC 10x7 {rpm} RPM, J {:.2}..{:.2}: CT rms {a:.4} max {b:.4}; CP rms {c:.4} max {d:.4}", rows[0][0], rows[rows.len() - 1][0]);
        act.extend(e1);
        acp.extend(e2);
    }
    let ((a, b), (c, d)) = (rms_max(&act), rms_max(&acp));
    println!(
        "APC 10x7 all sweeps ({} points): CT rms {a:.4} max {b:.4}; CP rms {c:.4} max {d:.4}",
        act.len()
    );
    // Tolerances for the paper's model (uniform induced velocity, no tip loss, one
    // Re-2e5-class polar for every station): it over-predicts static thrust (no tip
    // loss) and under-predicts thrust near zero thrust (J > 0.75, where the outer
    // sections work at negative incidence with a low-Re polar). Static CT and CP
    // within 20 % rms; sweeps within 0.02 rms in CT and CP (CT ~ 0.12, CP ~ 0.07 at low J).
    assert!(ct_rms < 0.20, "static CT rms {ct_rms}");
    assert!(cp_rms < 0.20, "static CP rms {cp_rms}");
    assert!(a < 0.02, "sweep CT rms {a}");
    assert!(c < 0.02, "sweep CP rms {c}");
}
