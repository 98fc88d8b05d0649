//! Times the metamodel's training and prints a hash of the trained network's outputs
//! at 4 096 points of its box, so that two builds can be checked for the same bits:
//! `cargo run --release -p tailsit-aero --example train_time [-- propeller.csv]`
//! (env `REPEAT`, default 3).
use std::hash::{Hash, Hasher};
use std::path::PathBuf;
use std::time::Instant;
use tailsit_aero::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let file = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../data/propellers/apcsf_11x4.7.csv")
        });
    let repeat: usize = std::env::var("REPEAT").map_or(Ok(3), |v| v.parse())?;
    let p = Propeller::from_file(&file)?;
    for _ in 0..repeat {
        let t0 = Instant::now();
        let m = PropellerMetamodel::train(&p, &MetamodelSettings::default())?;
        let dt = t0.elapsed().as_secs_f64();
        // the outputs at 4 096 points of the box, bit for bit
        let mut h = std::collections::hash_map::DefaultHasher::new();
        for i in 0..4096 {
            let f = |k: u32| (i as f64 * (0.618_033_988_75 + k as f64 * 0.1)) % 1.0;
            let o = m.eval(250.0 + 750.0 * f(0), -5.0 + 29.0 * f(1), 22.0 * f(2));
            for v in [
                o.thrust_n,
                o.torque_nm,
                o.inplane_force_n,
                o.induced_velocity_m_s,
            ] {
                v.to_bits().hash(&mut h);
            }
        }
        println!(
            "trained {} centres in {:.3} s, outputs hash {:016x}",
            m.n_centres(),
            dt,
            h.finish()
        );
    }
    Ok(())
}
