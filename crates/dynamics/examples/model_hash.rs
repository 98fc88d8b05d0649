//! A hash of every bit the model computes at 2 000 seeded states per configuration and
//! model set (values and diagnostics, four-direction duals, the Jacobians, the
//! second-order duals over their `NDIR2` directions, as numbers with unsigned zeros):
//! for rules that ask a change of the force build-up to leave every bit as it was.
//!
//! `cargo run --release -p tailsit-dynamics --example model_hash` (env: `POINTS`;
//! `SKIP=jacobians`: without the Jacobians, for changes that may flip signs of zeros
//! there, which `examples/jac_dump.rs` compares as numbers)
use std::hash::{Hash, Hasher};
use tailsit_dynamics::*;

mod common;
use common::seeded4;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let n = common::points()?;
    let mut all = std::collections::hash_map::DefaultHasher::new();
    for (set, v) in common::vehicles()? {
        let cfg = v.hld();
        let mut h = std::collections::hash_map::DefaultHasher::new();
        for st in common::seeded_states(n) {
            let (x, c, seed4) = (st.x, st.c, st.seed4);
            let (xd, d) = v.derivative(&State(x.into()), &Control(c.into()));
            format!("{xd:?}{d:?}").hash(&mut h);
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
            let c2: [Dual2; 2] = std::array::from_fn(|i| Dual2::from_re(c[i]).derivative(7 + i));
            // the second-order duals as numbers, the sign of a zero not counted (a
            // change may leave an entry that is zero as -0 where it was +0)
            let (f2, d2) = v.derivative_dual2(&x2, &c2);
            f2.iter().for_each(|z| hash_dual2(z, &mut h));
            let each = |z: &Dual2| {
                let mut hz = std::collections::hash_map::DefaultHasher::new();
                hash_dual2(z, &mut hz);
                hz.finish()
            };
            format!("{:?}", d2.map(each)).hash(&mut h);
            v.state_derivative_dual2(&x2, &c2)
                .iter()
                .for_each(|z| hash_dual2(z, &mut h));
        }
        let f = h.finish();
        f.hash(&mut all);
        println!("{set:9} {:12} {f:016x}", cfg.name());
    }
    println!("all {:016x}", all.finish());
    Ok(())
}

/// A second-order dual's value, gradient and Hessian into `h`, bit for bit but for the
/// sign of zeros (an absent derivative part counted as zeros).
fn hash_dual2(z: &Dual2, h: &mut impl Hasher) {
    let (g, hs) = tailsit_aero::real::gradient_hessian(z);
    let bits = |v: f64| if v == 0.0 { 0u64 } else { v.to_bits() };
    bits(z.re).hash(h);
    g.iter().chain(hs.iter()).for_each(|v| bits(*v).hash(h));
}
