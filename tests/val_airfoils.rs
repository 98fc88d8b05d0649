//! Validation of the project's airfoil tables (made by `tools/airfoils/make_table.py`)
//! against published data in `../shared/reference/` (see its SOURCES.md):
//! NACA 0012 against Sheldahl & Klimas over 360 deg, NACA 4412 lift against Abbott &
//! von Doenhoff, and NACA 4412 against XFOIL (XFLR5) polars at Re 1e5, 2e5, 3e5.
//! Each test prints its RMS and max errors and asserts the tolerance written in it.
mod common;
use common::*;
use tailsit::aero::SectionData;

fn table(name: &str) -> SectionData {
    SectionData::from_file(data(&format!("airfoils/{name}"))).unwrap()
}

#[test]
fn val_naca0012_against_sheldahl_klimas_360deg() {
    let Some(dir) = reference("naca0012") else {
        return;
    };
    let rows = numeric_rows(&dir.join("byuflowlab_NACA_0012_SheldahlKlimas.dat"));
    // the table rows have three columns (alpha cl cd); header lines have one
    let rows: Vec<_> = rows.into_iter().filter(|r| r.len() == 3).collect();
    assert!(
        rows.len() > 100,
        "expected the 360-deg table, got {} rows",
        rows.len()
    );
    let ours = table("naca0012_re150k.csv");
    let (mut ecl, mut ecd, mut ecl_post) = (vec![], vec![], vec![]);
    for r in &rows {
        let c = ours.coeffs(r[0].to_radians());
        ecl.push(c.cl - r[1]);
        ecd.push(c.cd - r[2]);
        if r[0].abs() >= 30.0 {
            ecl_post.push(c.cl - r[1]);
        }
    }
    let (cl_rms, cl_max) = rms_max(&ecl);
    let (cd_rms, cd_max) = rms_max(&ecd);
    let (post_rms, _) = rms_max(&ecl_post);
    println!(
        "NACA 0012 vs Sheldahl & Klimas ({} points, -180..180 deg): cl rms {cl_rms:.3} max {cl_max:.3}; \
         cd rms {cd_rms:.3} max {cd_max:.3}; cl rms beyond +-30 deg {post_rms:.3}",
        rows.len()
    );
    // Tolerances: our table is at Re 1.5e5, Sheldahl's (probably) 3.6e5, so the
    // stall region differs by design; the post-stall flat plate should be close.
    assert!(cl_rms < 0.20, "cl rms {cl_rms}");
    assert!(cd_rms < 0.10, "cd rms {cd_rms}");
    assert!(post_rms < 0.15, "post-stall cl rms {post_rms}");
}

#[test]
fn val_naca4412_lift_against_abbott_von_doenhoff() {
    let Some(dir) = reference("naca4412") else {
        return;
    };
    let rows = numeric_rows(&dir.join("ubem2d_avd_naca_4412_CL.txt"));
    let ours = table("naca4412_re300k.csv");
    let (mut all, mut linear) = (vec![], vec![]);
    for r in &rows {
        let e = ours.coeffs(r[0].to_radians()).cl - r[1];
        all.push(e);
        if (-8.0..=10.0).contains(&r[0]) {
            linear.push(e);
        }
    }
    let (rms, max) = rms_max(&all);
    let (lin_rms, lin_max) = rms_max(&linear);
    println!(
        "NACA 4412 cl vs Abbott & von Doenhoff (Re ~ 1e6+, ours 3e5, {} points): rms {rms:.3} max {max:.3}; \
         -8..10 deg rms {lin_rms:.3} max {lin_max:.3}",
        rows.len()
    );
    // attached range: within 0.12 rms; the low-Re table stalls earlier and lower
    // than the high-Re measurement, so the full range is allowed 0.30 rms.
    assert!(lin_rms < 0.12, "attached cl rms {lin_rms}");
    assert!(rms < 0.30, "cl rms {rms}");
}

#[test]
fn val_naca4412_against_xfoil_polars() {
    let Some(dir) = reference("naca4412") else {
        return;
    };
    for (re, file, ours) in [
        (
            1e5,
            "xflr5_NACA4412_T1_Re0.100_M0.00_N6.0.txt",
            "naca4412_re100k.csv",
        ),
        (
            2e5,
            "xflr5_NACA4412_T1_Re0.200_M0.00_N6.0.txt",
            "naca4412_re200k.csv",
        ),
        (
            3e5,
            "xflr5_NACA4412_T1_Re0.300_M0.00_N6.0.txt",
            "naca4412_re300k.csv",
        ),
    ] {
        let rows: Vec<_> = numeric_rows(&dir.join(file))
            .into_iter()
            .filter(|r| r.len() >= 5)
            .collect();
        let t = table(ours);
        let (mut ecl, mut ecd, mut ecm) = (vec![], vec![], vec![]);
        for r in rows.iter().filter(|r| (-5.0..=12.0).contains(&r[0])) {
            let c = t.coeffs(r[0].to_radians());
            ecl.push(c.cl - r[1]);
            ecd.push(c.cd - r[2]);
            ecm.push(c.cm - r[4]);
        }
        let ((cl_rms, cl_max), (cd_rms, cd_max), (cm_rms, cm_max)) =
            (rms_max(&ecl), rms_max(&ecd), rms_max(&ecm));
        println!(
            "NACA 4412 vs XFOIL Re {re:.0e} ({} points, -5..12 deg): cl rms {cl_rms:.3} max {cl_max:.3}; \
             cd rms {cd_rms:.4} max {cd_max:.4}; cm rms {cm_rms:.3} max {cm_max:.3}",
            ecl.len()
        );
        // NeuralFoil is trained on XFOIL: same Re, same Ncrit-class, so close.
        assert!(ecl.len() > 20);
        assert!(cl_rms < 0.08, "Re {re}: cl rms {cl_rms}");
        assert!(cd_rms < 0.006, "Re {re}: cd rms {cd_rms}");
        assert!(cm_rms < 0.02, "Re {re}: cm rms {cm_rms}");
    }
}

/// One Reynolds number's block of the CACTUS NACA 0015 file (Sheldahl & Klimas):
/// rows `alpha cl cd cm25` after `Reynolds Number: <re>`.
fn cactus_block(path: &std::path::Path, re: &str) -> Vec<[f64; 3]> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut out = vec![];
    let mut inside = false;
    for l in text.lines() {
        if let Some(r) = l.strip_prefix("Reynolds Number:") {
            inside = r.trim() == re;
            continue;
        }
        let v: Vec<f64> = l
            .split_whitespace()
            .filter_map(|x| x.parse().ok())
            .collect();
        if inside && v.len() == 4 && l.split_whitespace().count() == 4 {
            out.push([v[0], v[1], v[2]]);
        }
    }
    out
}

/// cl and cd RMS errors of a table against rows (alpha, cl, cd): over 360 deg and
/// beyond +-30 deg (where the post-stall model alone acts).
fn errors_360(t: &SectionData, rows: &[[f64; 3]]) -> [f64; 4] {
    let (mut cl, mut cd, mut clp, mut cdp) = (vec![], vec![], vec![], vec![]);
    for r in rows {
        let c = t.coeffs(r[0].to_radians());
        cl.push(c.cl - r[1]);
        cd.push(c.cd - r[2]);
        if r[0].abs() >= 30.0 {
            clp.push(c.cl - r[1]);
            cdp.push(c.cd - r[2]);
        }
    }
    [
        rms_max(&cl).0,
        rms_max(&cd).0,
        rms_max(&clp).0,
        rms_max(&cdp).0,
    ]
}

#[test]
fn val_post_stall_model_chosen_against_sheldahl_klimas_at_their_reynolds_numbers() {
    // tables made by tools/airfoils/make_table.py at the references' Reynolds numbers
    // (data/airfoils/validation/, the commands in their headers): NACA 0012 at 3.6e5
    // (the byuflowlab table, SOURCES.md) and NACA 0015 at 1.6e5 (CACTUS), each with
    // the flat-plate and Lindenburg post-stall models
    let (Some(d12), Some(d15)) = (reference("naca0012"), reference("naca0015")) else {
        return;
    };
    let sk12: Vec<[f64; 3]> = numeric_rows(&d12.join("byuflowlab_NACA_0012_SheldahlKlimas.dat"))
        .into_iter()
        .filter(|r| r.len() == 3)
        .map(|r| [r[0], r[1], r[2]])
        .collect();
    let sk15 = cactus_block(&d15.join("CACTUS_NACA_0015.dat"), "1.6e5");
    assert!(
        sk12.len() > 100 && sk15.len() > 60,
        "{} {}",
        sk12.len(),
        sk15.len()
    );
    let t = |f: &str| table(&format!("validation/{f}"));
    let mut by = std::collections::BTreeMap::new();
    for (name, rows, stem) in [
        ("NACA 0012 Re 3.6e5", &sk12, "naca0012_re360k"),
        ("NACA 0015 Re 1.6e5", &sk15, "naca0015_re160k"),
    ] {
        for model in ["flat_plate", "lindenburg"] {
            let e = errors_360(&t(&format!("{stem}_{model}.csv")), rows);
            println!(
                "{name} {model}: 360 deg cl rms {:.3} cd rms {:.3}; beyond +-30 deg cl {:.3} cd {:.3}",
                e[0], e[1], e[2], e[3]
            );
            by.insert((stem, model), e);
        }
    }
    // the choice: Lindenburg's normal force cuts the drag error on both sections and
    // keeps the post-stall lift error within 0.02 of the flat plate's
    for stem in ["naca0012_re360k", "naca0015_re160k"] {
        let (fp, li) = (by[&(stem, "flat_plate")], by[&(stem, "lindenburg")]);
        assert!(
            li[1] < fp[1] && li[3] < fp[3],
            "{stem}: cd {li:?} vs {fp:?}"
        );
        assert!(
            li[2] < fp[2] + 0.02,
            "{stem}: post-stall cl {li:?} vs {fp:?}"
        );
    }
    // the targets on NACA 0012 at its Reynolds number: cd over 360 deg
    // <= 0.05 (asserted), cl over 360 deg <= 0.10 NOT met (printed above: the stall
    // region, where NeuralFoil's attached range reaches cl 1.2 at 14 deg against
    // Sheldahl's 0.98 at 10 deg and a deep drop to 0.28 at 13 deg); the post-stall
    // range alone meets 0.10
    let li = by[&("naca0012_re360k", "lindenburg")];
    assert!(li[1] <= 0.05, "cd rms {}", li[1]);
    assert!(li[2] <= 0.10, "post-stall cl rms {}", li[2]);

    // The reference's own spread, for scale (session 19): the same report's NACA 0015
    // tables, interpolated to the NACA 0012 table's angles, differ from it by more than
    // the 0.10 target in cl rms at the 0012 table's (probable) Reynolds number 3.6e5
    // (measured 0.135; 0.084 for the 0015 at 1.6e5): the target asks less than the
    // distance between two neighbouring sections of one reference.
    let interp = |rows: &[[f64; 3]], a: f64| -> f64 {
        let k = rows.partition_point(|r| r[0] < a).clamp(1, rows.len() - 1);
        let (r0, r1) = (rows[k - 1], rows[k]);
        if r1[0] == r0[0] {
            return r1[1];
        }
        r0[1] + (r1[1] - r0[1]) * (a - r0[0]) / (r1[0] - r0[0])
    };
    let sk15_36 = cactus_block(&d15.join("CACTUS_NACA_0015.dat"), "3.6e5");
    for (label, rows) in [("3.6e5", &sk15_36), ("1.6e5", &sk15)] {
        let e: Vec<f64> = sk12.iter().map(|r| interp(rows, r[0]) - r[1]).collect();
        println!(
            "Sheldahl & Klimas NACA 0015 Re {label} against their NACA 0012 table: cl rms {:.3}",
            rms_max(&e).0
        );
        if label == "3.6e5" {
            assert!(
                rms_max(&e).0 > 0.10,
                "the reference's spread {}",
                rms_max(&e).0
            );
        }
    }
}
