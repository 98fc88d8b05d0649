//! Applies the reference vehicle's CG rule (data/vehicles/README.md, "Design rules for
//! the parasite drag and the CG") to a vehicle file: the most aft CG, on a 5 mm grid, at
//! which the clean level-flight static margin is at least 5 % c from 1.2 V_s to 20 m/s.
//! `cargo run --release -p tailsit-linear --example cg_rule -- [FILE]`
use tailsit_dynamics::Vehicle;
use tailsit_linear::{most_aft_cg, MarginRule};

fn main() {
    let file = std::env::args().nth(1);
    let v = match file.as_deref() {
        Some(f) => Vehicle::from_file(f),
        None => Vehicle::reference(Default::default()),
    };
    let v = match v {
        Ok(v) => v.with_hld(Default::default()),
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    };
    let rule = MarginRule::default();
    match most_aft_cg(&v, &rule, 0.005, 0.15) {
        Ok((shift, c)) => {
            println!(
                "most aft CG meeting the rule: {:+.3} m forward of the file's (free-wing stall speed {:.2} m/s, smallest margin {:.1} % c)",
                shift,
                c.free_wing_stall_speed_m_s,
                100.0 * c.min_static_margin
            );
            for m in &c.margins {
                println!(
                    "  {:5.2} m/s  {:6.1} % c",
                    m.airspeed_m_s,
                    100.0 * m.static_margin
                );
            }
            println!(
                "new x positions: wing {:.3} m, tail {:.3} m, fins {:.3} m, mounts {:?}",
                v.spec.wing.x_m - shift,
                v.spec.tail.x_m - shift,
                v.spec.fins.x_m - shift,
                v.spec
                    .propulsion
                    .mounts
                    .iter()
                    .map(|m| m.x_m - shift)
                    .collect::<Vec<_>>()
            );
        }
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}
