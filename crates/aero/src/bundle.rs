//! The data files of the built-in reference vehicle, compiled into the library so
//! that an installed `tailsit` binary or wheel works with no checkout in reach.
//!
//! The files keep the layout of the repository's `data/` folder under the virtual
//! root [`ROOT`] (`<built-in>`): `<built-in>/vehicles/reference.toml` refers to
//! `../airfoils/naca4412_re200k.csv`, which resolves to
//! `<built-in>/airfoils/naca4412_re200k.csv`. [`crate::table::read_text`], the one
//! reader of every input file, serves paths under that root from here, so every
//! loader (vehicle, airfoil, blade) reads built-in and user files the same way.
use std::path::{Component, Path, PathBuf};

/// The virtual folder that holds the built-in files.
pub const ROOT: &str = "<built-in>";

/// The built-in files: (path relative to [`ROOT`], contents).
pub const FILES: &[(&str, &str)] = &[
    (
        "vehicles/reference.toml",
        include_str!("../../../data/vehicles/reference.toml"),
    ),
    (
        "vehicles/variant_larger_wing_slat.toml",
        include_str!("../../../data/vehicles/variant_larger_wing_slat.toml"),
    ),
    (
        "vehicles/variant_apcsf11x4.7_tiploss.toml",
        include_str!("../../../data/vehicles/variant_apcsf11x4.7_tiploss.toml"),
    ),
    (
        "airfoils/naca0012_re150k.csv",
        include_str!("../../../data/airfoils/naca0012_re150k.csv"),
    ),
    (
        "airfoils/naca4412_re100k.csv",
        include_str!("../../../data/airfoils/naca4412_re100k.csv"),
    ),
    (
        "airfoils/naca4412_re200k.csv",
        include_str!("../../../data/airfoils/naca4412_re200k.csv"),
    ),
    (
        "airfoils/naca4412_re300k.csv",
        include_str!("../../../data/airfoils/naca4412_re300k.csv"),
    ),
    (
        "airfoils/naca4412_re20k_n6.csv",
        include_str!("../../../data/airfoils/naca4412_re20k_n6.csv"),
    ),
    (
        "airfoils/naca4412_re30k_n6.csv",
        include_str!("../../../data/airfoils/naca4412_re30k_n6.csv"),
    ),
    (
        "airfoils/naca4412_re45k_n6.csv",
        include_str!("../../../data/airfoils/naca4412_re45k_n6.csv"),
    ),
    (
        "airfoils/naca4412_re65k_n6.csv",
        include_str!("../../../data/airfoils/naca4412_re65k_n6.csv"),
    ),
    (
        "airfoils/naca4412_re100k_n6.csv",
        include_str!("../../../data/airfoils/naca4412_re100k_n6.csv"),
    ),
    (
        "airfoils/naca4412_re140k_n6.csv",
        include_str!("../../../data/airfoils/naca4412_re140k_n6.csv"),
    ),
    (
        "airfoils/naca4412_re200k_n6.csv",
        include_str!("../../../data/airfoils/naca4412_re200k_n6.csv"),
    ),
    (
        "propellers/ts11x7.csv",
        include_str!("../../../data/propellers/ts11x7.csv"),
    ),
    (
        "propellers/apcsf_11x4.7.csv",
        include_str!("../../../data/propellers/apcsf_11x4.7.csv"),
    ),
];

/// The built-in path of a file, e.g. `path("vehicles/reference.toml")`.
pub fn path(relative: &str) -> PathBuf {
    Path::new(ROOT).join(relative)
}

/// Lexical path normalisation: removes `.` and folds `..` into the preceding component
/// (no file system access; the built-in files have no links).
pub fn normalise(p: &Path) -> PathBuf {
    let mut out: Vec<Component<'_>> = Vec::new();
    for c in p.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => match out.last() {
                Some(Component::Normal(_)) => {
                    out.pop();
                }
                _ => out.push(c),
            },
            _ => out.push(c),
        }
    }
    out.iter().collect()
}

/// Whether `p` names a file under the built-in root (it need not exist).
pub fn is_builtin(p: &Path) -> bool {
    matches!(p.components().next(), Some(Component::Normal(s)) if s == ROOT)
}

/// Looks up a built-in file; `None` when `p` is not under [`ROOT`]. A path under the
/// root that names no built-in file is an error (`NotFound`).
pub fn lookup(p: &Path) -> Option<std::io::Result<&'static str>> {
    if !is_builtin(p) {
        return None;
    }
    let n = normalise(p);
    let rel = n.strip_prefix(ROOT).unwrap_or(&n);
    Some(
        FILES
            .iter()
            .find(|(name, _)| Path::new(name) == rel)
            .map(|(_, text)| *text)
            .ok_or_else(|| {
                std::io::Error::new(
                    std::io::ErrorKind::NotFound,
                    format!(
                        "no such built-in file (built-in files: {})",
                        FILES.iter().map(|f| f.0).collect::<Vec<_>>().join(", ")
                    ),
                )
            }),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_references_resolve_inside_the_bundle() {
        let v = path("vehicles/reference.toml");
        let foil = v.parent().unwrap().join("../airfoils/naca4412_re200k.csv");
        let text = lookup(&foil).unwrap().unwrap();
        assert!(text.starts_with("# tailsit airfoil table"));
        let blade = path("propellers/ts11x7.csv");
        let foil = blade
            .parent()
            .unwrap()
            .join("../airfoils/naca4412_re100k.csv");
        assert!(lookup(&foil).unwrap().is_ok());
    }

    #[test]
    fn unknown_builtin_is_not_found_and_disk_paths_are_not_builtin() {
        let e = lookup(&path("airfoils/nope.csv")).unwrap().unwrap_err();
        assert_eq!(e.kind(), std::io::ErrorKind::NotFound);
        assert!(e.to_string().contains("reference.toml"));
        assert!(lookup(Path::new("data/vehicles/reference.toml")).is_none());
        assert!(lookup(Path::new("/tmp/<built-in>/x")).is_none());
    }
}
