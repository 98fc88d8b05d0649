//! Shared helpers of the cross-crate tests.
#![allow(dead_code)]
use std::path::{Path, PathBuf};

/// The project root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A file of the project's `data/` folder.
pub fn data(p: &str) -> PathBuf {
    root().join("data").join(p)
}

/// The reference-data folder `../shared/reference/`.
///
/// Validation tests call this first. In CI (`CI=true`) a missing folder is a
/// failure; elsewhere the test is skipped with a message.
pub fn reference(sub: &str) -> Option<PathBuf> {
    let dir = root().join("../shared/reference").join(sub);
    if dir.is_dir() {
        return Some(dir);
    }
    if std::env::var("CI")
        .map(|v| v == "true" || v == "1")
        .unwrap_or(false)
    {
        panic!(
            "reference data {} is missing, and CI=true requires it",
            dir.display()
        );
    }
    eprintln!(
        "SKIPPED: reference data {} not found (validation test skipped outside CI)",
        dir.display()
    );
    None
}

/// Whitespace-separated numeric rows of a text file (non-numeric lines skipped).
pub fn numeric_rows(path: &Path) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .filter_map(|l| {
            let v: Result<Vec<f64>, _> = l.split_whitespace().map(str::parse::<f64>).collect();
            v.ok().filter(|v| !v.is_empty())
        })
        .collect()
}

/// RMS and max of absolute errors.
pub fn rms_max(errors: &[f64]) -> (f64, f64) {
    let n = errors.len().max(1) as f64;
    let rms = (errors.iter().map(|e| e * e).sum::<f64>() / n).sqrt();
    let max = errors.iter().fold(0.0f64, |m, e| m.max(e.abs()));
    (rms, max)
}

/// The blade-section models the propeller validations compare: the vehicle's single
/// NACA 4412 table at Re 1e5 (Ncrit 9), or the tables at each station's own Reynolds
/// number (Ncrit 6; rule in data/airfoils/README.md, "Propeller sections at their own
/// Reynolds number").
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PropellerSections {
    Single,
    ByReynolds,
}

/// The Reynolds numbers of the `naca4412_re*_n6.csv` tables, in thousands.
pub const NACA4412_RE_TABLES_K: [u32; 7] = [20, 30, 45, 65, 100, 140, 200];

/// A propeller of the given stations (r/R, c/R, beta in deg) with NACA 4412 sections,
/// the induced-velocity model `inflow` and the section model `sections`.
#[allow(clippy::too_many_arguments)]
pub fn naca4412_propeller(
    name: &str,
    diameter_m: f64,
    blades: usize,
    r_over_r: &[f64],
    c_over_r: &[f64],
    beta_deg: &[f64],
    beta_offset_deg: f64,
    inflow: tailsit::aero::propeller::Inflow,
    sections: PropellerSections,
) -> tailsit::aero::Propeller {
    use std::sync::Arc;
    use tailsit::aero::SectionData;
    let table = |f: &str| Arc::new(SectionData::from_file(data(&format!("airfoils/{f}"))).unwrap());
    let p = tailsit::aero::Propeller::from_stations(
        name,
        diameter_m,
        blades,
        r_over_r,
        c_over_r,
        beta_deg,
        beta_offset_deg,
        table("naca4412_re100k.csv"),
    )
    .unwrap()
    .with_inflow(inflow);
    match sections {
        PropellerSections::Single => p,
        PropellerSections::ByReynolds => p
            .with_reynolds_sections(
                NACA4412_RE_TABLES_K
                    .iter()
                    .map(|k| table(&format!("naca4412_re{k}k_n6.csv")))
                    .collect(),
            )
            .unwrap(),
    }
}
