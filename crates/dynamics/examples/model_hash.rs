//! A hash of every bit the model computes at 2 000 seeded states per configuration and
//! model set (values and diagnostics, four-direction duals, the Jacobians, the
//! second-order duals over the twelve directions): for rules that ask a change of the
//! force build-up to leave every bit as it was.
//!
//! `cargo run --release -p tailsit-dynamics --example model_hash` (env: `POINTS`;
//! `SKIP=jacobians`: without the Jacobians, for changes that may flip signs of zeros
//! there, which `examples/jac_dump.rs` compares as numbers)
use std::hash::{Hash, Hasher};
use tailsit_aero::HldConfig;
use tailsit_dynamics::*;

/// A seeded uniform number in `[lo, hi)` (64-bit LCG, the top 53 bits).
fn uniform(s: &mut u64, lo: f64, hi: f64) -> f64 {
    *s = s
        .wrapping_mul(6_364_136_223_846_793_005)
        .wrapping_add(1_442_695_040_888_963_407);
    lo + (hi - lo) * ((*s >> 11) as f64 / (1u64 << 53) as f64)
}

/// A four-direction dual number with real part `val` and derivatives `g`, built by
/// arithmetic alone (the same bits as setting the parts), so that this example runs
/// with any four-direction scalar.
fn seeded4(val: f64, g: [f64; 4]) -> Dual4 {
    let mut z = Dual4::from_re(val);
    for (k, gk) in g.iter().enumerate() {
        z += Dual4::from_re(0.0).derivative(k) * *gk;
    }
    z
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let n: usize = std::env::var("POINTS").map_or(Ok(2000), |v| v.parse())?;
    let mut all = std::collections::hash_map::DefaultHasher::new();
    for set in ["paper", "validated"] {
        for cfg in HldConfig::ALL {
            let v = Vehicle::reference(cfg)?.with_models(set.parse()?)?;
            let mut h = std::collections::hash_map::DefaultHasher::new();
            let mut s = 12_345u64;
            for k in 0..n {
                let hover = k % 10 == 0;
                let (u, w) = if hover {
                    (0.0, 0.0)
                } else {
                    (uniform(&mut s, -5.0, 25.0), uniform(&mut s, -15.0, 15.0))
                };
                let x = [
                    u,
                    w,
                    uniform(&mut s, -3.2, 3.2),
                    if k % 3 == 0 {
                        0.0
                    } else {
                        uniform(&mut s, -3.0, 3.0)
                    },
                    uniform(&mut s, 0.0, 10.0),
                    uniform(&mut s, 0.0, 10.0),
                    uniform(&mut s, 100.0, 1100.0),
                ];
                let c = [uniform(&mut s, -0.6, 0.6), uniform(&mut s, 3.0, 10.0)];
                let (xd, d) = v.derivative(&State(x.into()), &Control(c.into()));
                format!("{xd:?}{d:?}").hash(&mut h);
                let seed4: Vec<[f64; 4]> = (0..9)
                    .map(|_| std::array::from_fn(|_| uniform(&mut s, -1.0, 1.0)))
                    .collect();
                let x4: [Dual4; 7] = std::array::from_fn(|i| seeded4(x[i], seed4[i]));
                let c4: [Dual4; 2] = std::array::from_fn(|i| seeded4(c[i], seed4[7 + i]));
                // the four-direction duals as numbers (real part and gradient), not
                // as their type prints itself
                let (f4, d4) = v.derivative_dual4(&x4, &c4);
                let parts = |z: &Dual4| (z.re, tailsit_aero::real::gradient(z));
                format!("{:?}{:?}", f4.map(|z| parts(&z)), d4.map(parts)).hash(&mut h);
                if std::env::var("SKIP").as_deref() != Ok("jacobians") {
                    format!("{:?}", v.jacobians(&State(x.into()), &Control(c.into()))).hash(&mut h);
                }
                let x2: [Dual2; 7] = std::array::from_fn(|i| Dual2::from_re(x[i]).derivative(i));
                let c2: [Dual2; 2] =
                    std::array::from_fn(|i| Dual2::from_re(c[i]).derivative(7 + i));
                format!("{:?}", v.derivative_dual2(&x2, &c2)).hash(&mut h);
                format!("{:?}", v.state_derivative_dual2(&x2, &c2)).hash(&mut h);
            }
            let f = h.finish();
            f.hash(&mut all);
            println!("{set:9} {:12} {f:016x}", cfg.name());
        }
    }
    println!("all {:016x}", all.finish());
    Ok(())
}
