//! Robustness of every loader: arbitrary bytes and mutated valid files never panic,
//! and every refusal is an error that names the file.
use proptest::prelude::*;
use std::path::Path;
use tailsit::aero::table::Table;
use tailsit::aero::SectionData;
use tailsit::dynamics::sim::ControlSchedule;
use tailsit::dynamics::VehicleSpec;

mod common;

fn valid_vehicle() -> String {
    std::fs::read_to_string(common::data("vehicles/reference.toml")).unwrap()
}
fn valid_airfoil() -> String {
    std::fs::read_to_string(common::data("airfoils/naca0012_re150k.csv")).unwrap()
}

fn mutate(text: &str, pos: usize, len: usize, with: &str) -> String {
    let b = text.as_bytes();
    let p = pos % b.len().max(1);
    let e = (p + len).min(b.len());
    let mut out = b[..p].to_vec();
    out.extend_from_slice(with.as_bytes());
    out.extend_from_slice(&b[e..]);
    String::from_utf8_lossy(&out).to_string()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn vehicle_loader_never_panics_on_arbitrary_text(s in ".{0,400}") {
        if let Err(e) = VehicleSpec::from_toml_str(&s, Path::new("fuzz.toml")) {
            prop_assert!(e.to_string().contains("fuzz.toml"), "{e}");
        }
    }

    #[test]
    fn vehicle_loader_never_panics_on_mutated_files(pos in 0usize..20000, len in 0usize..40, with in "[-0-9a-z.=\\[\\]\" \\n#+]{0,12}") {
        let t = mutate(&valid_vehicle(), pos, len, &with);
        if let Err(e) = VehicleSpec::from_toml_str(&t, Path::new("mutated.toml")) {
            prop_assert!(e.to_string().contains("mutated.toml"), "{e}");
        }
    }

    #[test]
    fn table_loader_never_panics(pos in 0usize..20000, len in 0usize..30, with in "[-0-9a-z.,eE \\n#:]{0,10}") {
        let t = mutate(&valid_airfoil(), pos, len, &with);
        match Table::parse(&t, Path::new("mutated.csv"), &["alpha_deg", "cl", "cd", "cm"]) {
            Ok(tab) => {
                if let Err(e) = SectionData::from_table(&tab) {
                    prop_assert!(e.to_string().contains("mutated.csv"), "{e}");
                }
            }
            Err(e) => prop_assert!(e.to_string().contains("mutated.csv"), "{e}"),
        }
    }

    #[test]
    fn schedule_loader_never_panics(s in "[-0-9.,eE \\nNa]{0,200}") {
        let dir = std::env::temp_dir().join(format!("tailsit_fuzz_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("sched.csv");
        std::fs::write(&f, format!("time_s,elevator_deg,throttle_v\n{s}")).unwrap();
        if let Err(e) = ControlSchedule::from_csv(&f) {
            let m = e.to_string();
            prop_assert!(m.contains("sched.csv") || m.contains("control schedule"), "{m}");
        }
    }
}
