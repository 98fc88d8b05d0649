//! Validation of the BEMT propeller against the UIUC measurements of three APC Slow
//! Flyer propellers (Brandt & Selig 2011) in `../shared/reference/uiuc_apcsf_*/`:
//! the 10x7, 10x4.7 and 11x4.7 (two pitches at one diameter, two diameters at one
//! pitch). Static CT and CP against RPM, and CT, CP against advance ratio J at fixed
//! RPM, for three models: the paper's uniform induced velocity, the annular momentum
//! balance with Prandtl's tip and hub loss, and that with the sections looked up at
//! each station's own Reynolds number (NeuralFoil tables at Ncrit 6,
//! `data/airfoils/naca4412_re*_n6.csv`; rule in data/airfoils/README.md).
//!
//! The UIUC `beta` is about 2.1 deg below APC's own pitch angle at 0.75 R (SOURCES.md):
//! the blade-element model uses a chord-line-referenced NACA 4412 polar, so the test
//! adds that 2.1 deg reference-line offset to every station of every propeller (the
//! same correction for all; nothing is fitted per case).
mod common;
use common::*;
use std::path::Path;
use std::sync::Arc;
use tailsit::aero::propeller::Inflow;
use tailsit::aero::{Propeller, SectionData};

const RHO: f64 = 1.225;

/// The three propellers: folder, file stem, diameter (m).
const PROPS: [(&str, &str, f64); 3] = [
    ("uiuc_apcsf_10x7", "apcsf_10x7", 0.254),
    ("uiuc_apcsf_10x4.7", "apcsf_10x4.7", 0.254),
    ("uiuc_apcsf_11x4.7", "apcsf_11x4.7", 0.2794),
];

/// The section models compared: the vehicle's single NACA 4412 table at Re 1e5
/// (Ncrit 9), and the tables at each station's own Reynolds number (Ncrit 6; rule in
/// data/airfoils/README.md, "Propeller sections at their own Reynolds number").
/// `ByReynolds` names the section family of the tables `{family}_re*_n6.csv`: the
/// NACA 4412 of the validated set, and the two ends of the blend APC gives for its
/// slow-fly blades, the Eppler E63 and the Clark-Y (rule in data/airfoils/README.md,
/// "The blade's own section").
#[derive(Debug, Clone, Copy, PartialEq)]
enum Sections {
    Single,
    ByReynolds(&'static str),
}

/// The Reynolds numbers of the `naca4412_re*_n6.csv` tables, in thousands.
const RE_TABLES_K: [u32; 7] = [20, 30, 45, 65, 100, 140, 200];

fn apc(dir: &Path, stem: &str, d: f64, inflow: Inflow, sections: Sections) -> Propeller {
    let g = numeric_rows(&dir.join(format!("{stem}_geom.txt")));
    let col = |k: usize| g.iter().map(|r| r[k]).collect::<Vec<_>>();
    let section = Arc::new(SectionData::from_file(data("airfoils/naca4412_re100k.csv")).unwrap());
    let p = Propeller::from_stations(stem, d, 2, &col(0), &col(1), &col(2), 2.1, section)
        .unwrap()
        .with_inflow(inflow);
    match sections {
        Sections::Single => p,
        Sections::ByReynolds(family) => p
            .with_reynolds_sections(
                RE_TABLES_K
                    .iter()
                    .map(|k| {
                        Arc::new(
                            SectionData::from_file(data(&format!(
                                "airfoils/{family}_re{k}k_n6.csv"
                            )))
                            .unwrap(),
                        )
                    })
                    .collect(),
            )
            .unwrap(),
    }
}

fn coeffs(p: &Propeller, rpm: f64, j: f64) -> (f64, f64) {
    let d = p.diameter_m;
    let n = rpm / 60.0;
    let o = p.solve(RHO, 2.0 * std::f64::consts::PI * n, j * n * d, 0.0);
    let ct = o.thrust_n / (RHO * n * n * d.powi(4));
    let cp = o.torque_nm * 2.0 * std::f64::consts::PI * n / (RHO * n.powi(3) * d.powi(5));
    (ct, cp)
}

/// Relative RMS errors (static CT, static CP, sweep CT, sweep CP; sweep points with
/// measured CT >= 0.03) and the counts.
struct Errors {
    st_ct: f64,
    st_cp: f64,
    sw_ct: f64,
    sw_cp: f64,
    n_static: usize,
    n_sweep: usize,
}

fn errors(dir: &Path, stem: &str, p: &Propeller) -> Errors {
    let files: Vec<_> = {
        let mut f: Vec<_> = std::fs::read_dir(dir)
            .unwrap()
            .filter_map(|e| e.ok())
            .map(|e| e.path())
            .filter(|p| {
                let n = p.file_name().unwrap().to_string_lossy().to_string();
                n.starts_with(stem) && !n.contains("geom")
            })
            .collect();
        f.sort();
        f
    };
    let (mut sct, mut scp, mut wct, mut wcp) = (vec![], vec![], vec![], vec![]);
    for f in &files {
        let rows = numeric_rows(f);
        if f.to_string_lossy().contains("static") {
            for r in &rows {
                let (ct, cp) = coeffs(p, r[0], 0.0);
                sct.push((ct - r[1]) / r[1]);
                scp.push((cp - r[2]) / r[2]);
            }
        } else {
            let rpm: f64 = f
                .file_stem()
                .unwrap()
                .to_string_lossy()
                .rsplit('_')
                .next()
                .unwrap()
                .parse()
                .unwrap();
            for r in rows.iter().filter(|r| r[1] >= 0.03) {
                let (ct, cp) = coeffs(p, rpm, r[0]);
                wct.push((ct - r[1]) / r[1]);
                wcp.push((cp - r[2]) / r[2]);
            }
        }
    }
    let rms = |v: &[f64]| rms_max(v).0;
    Errors {
        st_ct: rms(&sct),
        st_cp: rms(&scp),
        sw_ct: rms(&wct),
        sw_cp: rms(&wcp),
        n_static: sct.len(),
        n_sweep: wct.len(),
    }
}

/// The models compared, in this order: the paper's, tip loss, the validated set's
/// (NACA 4412 by Reynolds number), and the two blade sections of APC's blend.
const MODELS: [(Inflow, Sections); 5] = [
    (Inflow::Uniform, Sections::Single),
    (Inflow::AnnularPrandtl, Sections::Single),
    (Inflow::AnnularPrandtl, Sections::ByReynolds("naca4412")),
    (Inflow::AnnularPrandtl, Sections::ByReynolds("e63")),
    (Inflow::AnnularPrandtl, Sections::ByReynolds("clarky")),
];

#[test]
fn val_apc_slow_flyers_static_and_advance_ratio_sweeps() {
    let mut all = Vec::new();
    for (folder, stem, d) in PROPS {
        let Some(dir) = reference(folder) else {
            return;
        };
        for (inflow, sections) in MODELS {
            let p = apc(&dir, stem, d, inflow, sections);
            let e = errors(&dir, stem, &p);
            println!(
                "{stem} {inflow:?} {sections:?}: static ({} points) CT rms {:.1} %, CP rms {:.1} %; sweeps ({} points with CT >= 0.03) CT rms {:.1} %, CP rms {:.1} %",
                e.n_static, 100.0 * e.st_ct, 100.0 * e.st_cp, e.n_sweep, 100.0 * e.sw_ct, 100.0 * e.sw_cp
            );
            all.push((stem, inflow, sections, e));
        }
    }
    // the targets on the 10x7 (QPROP on the same data: 3.9 / 3.6 % static,
    // 8.4 / 9.0 % on the sweeps), printed as met or not; asserted: the paper's model
    // stays within its measured envelope, and the tip-loss model is better than it on
    // static thrust for every propeller (no tip loss over-predicts static thrust)
    for (stem, inflow, sections, e) in &all {
        let met = e.st_ct <= 0.03 && e.st_cp <= 0.03 && e.sw_ct <= 0.06 && e.sw_cp <= 0.07;
        println!(
            "{stem} {inflow:?} {sections:?}: targets (static 3 % / 3 %, sweeps 6 % / 7 %) {}",
            if met { "met" } else { "NOT met" }
        );
    }
    // the largest of the twelve errors (three propellers, static and sweeps, CT and
    // CP) of each model, the adoption rule's figure
    let mut worst = [0.0f64; MODELS.len()];
    for (m, (inflow, sections)) in MODELS.iter().enumerate() {
        worst[m] = all
            .iter()
            .skip(m)
            .step_by(MODELS.len())
            .map(|(_, _, _, e)| e.st_ct.max(e.st_cp).max(e.sw_ct).max(e.sw_cp))
            .fold(0.0f64, f64::max);
        println!(
            "{inflow:?} {sections:?}: largest of the twelve relative RMS errors {:.1} %",
            100.0 * worst[m]
        );
    }
    // the blade's own sections (rule in data/airfoils/README.md, "The blade's own
    // section"), measured in session 29: E63 22.7 %, Clark-Y 18.5 %, against the NACA
    // 4412's 11.6 %: neither adopted. Pinned: the validated set's sections stay the best
    // of the three by the rule's figure
    assert!(
        worst[2] < worst[3] && worst[2] < worst[4],
        "the rule's verdict changed: largest errors {worst:?}"
    );
    for k in (0..all.len()).step_by(MODELS.len()) {
        let (stem, _, _, u) = &all[k];
        let (_, _, _, a) = &all[k + 1];
        let (_, _, _, re) = &all[k + 2];
        // the measured static CT rises with RPM (10x4.7: 0.106 at 2 377 RPM, 0.130 at
        // 6 528): sections at their own Reynolds number (20k..90k here) follow it, a
        // single table at 1e5 cannot (measured: 10x7 6.7 -> 2.6 %, 10x4.7 15.0 -> 4.9 %,
        // 11x4.7 15.5 -> 4.8 %)
        assert!(
            re.st_ct < a.st_ct,
            "{stem}: Reynolds-dependent sections do not improve static CT ({} vs {})",
            re.st_ct,
            a.st_ct
        );
        assert!(u.st_ct < 0.25 && u.st_cp < 0.25, "{stem} uniform static");
        assert!(
            a.st_ct < u.st_ct,
            "{stem}: tip loss does not improve static CT ({} vs {})",
            a.st_ct,
            u.st_ct
        );
    }
}

/// Where the validated BEMT's remaining error on the 10x7 comes from (printed, and the
/// two measured facts asserted): (1) static: the measured C_P rises by 18 % from
/// 2 283 to 5 987 RPM while C_T rises by 14 %; the model's static C_P stays within
/// 2 % over the same range (its induced power rises with C_T, its profile power falls
/// with the Reynolds number); (2) sweeps: the measured thrust vanishes at a higher
/// advance ratio than the model's, and the higher the RPM the more (J 0.84 at 3 999 RPM
/// and 0.87 at 6 014 RPM against the model's 0.80 and 0.83): an effective pitch that
/// grows with the load. Both are consistent with a blade that twists nose-up under load
/// (the Slow Flyers' thin, flexible blades; not measured here); a rigid-blade BEMT has
/// neither, so its sweep and static C_P errors on this propeller stay above the issue's
/// 6-7 % / 3 % whatever its sections.
#[test]
fn val_apc_10x7_error_trends_of_the_rigid_blade() {
    let Some(dir) = reference("uiuc_apcsf_10x7") else {
        return;
    };
    let p = apc(
        &dir,
        "apcsf_10x7",
        0.254,
        Inflow::AnnularPrandtl,
        Sections::ByReynolds("naca4412"),
    );
    let st = numeric_rows(&dir.join("apcsf_10x7_static_kt0827.txt"));
    let (lo, hi) = (&st[0], &st[st.len() - 1]);
    let (m_lo, m_hi) = (coeffs(&p, lo[0], 0.0), coeffs(&p, hi[0], 0.0));
    let meas_cp_rise = hi[2] / lo[2] - 1.0;
    let model_cp_rise = m_hi.1 / m_lo.1 - 1.0;
    println!(
        "static, {:.0} -> {:.0} RPM: measured CT {:+.1} %, CP {:+.1} %; model CT {:+.1} %, CP {:+.1} %",
        lo[0],
        hi[0],
        100.0 * (hi[1] / lo[1] - 1.0),
        100.0 * meas_cp_rise,
        100.0 * (m_hi.0 / m_lo.0 - 1.0),
        100.0 * model_cp_rise
    );
    assert!(
        meas_cp_rise > 0.10,
        "measured static CP rise {meas_cp_rise}"
    );
    assert!(
        model_cp_rise.abs() < 0.03,
        "model static CP change {model_cp_rise}"
    );
    // the advance ratio of zero thrust, measured (linear between the sweep's points
    // either side) and the model's (bisection), at the two RPMs whose sweeps reach it
    let zero_j = |f: &dyn Fn(f64) -> f64, a: f64, b: f64| {
        let (mut a, mut b) = (a, b);
        for _ in 0..60 {
            let m = 0.5 * (a + b);
            if f(m) > 0.0 {
                a = m
            } else {
                b = m
            }
        }
        0.5 * (a + b)
    };
    let mut shift = vec![];
    for (file, rpm) in [
        ("apcsf_10x7_kt0830_3999.txt", 3999.0),
        ("apcsf_10x7_kt0834_6014.txt", 6014.0),
    ] {
        let rows = numeric_rows(&dir.join(file));
        let k = rows
            .iter()
            .position(|r| r[1] <= 0.0)
            .expect("a sweep through zero thrust");
        let (r0, r1) = (&rows[k - 1], &rows[k]);
        let j_meas = r0[0] + (r1[0] - r0[0]) * r0[1] / (r0[1] - r1[1]);
        let j_model = zero_j(&|j| coeffs(&p, rpm, j).0, 0.3, 1.2);
        println!("zero thrust at {rpm:.0} RPM: measured J {j_meas:.3}, model J {j_model:.3}");
        assert!(
            j_meas > j_model + 0.015,
            "{rpm}: {j_meas} against {j_model}"
        );
        shift.push(j_meas - j_model);
    }
    // the gap grows with the RPM (the load)
    assert!(shift[1] > shift[0], "zero-thrust J gaps {shift:?}");
}
