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
