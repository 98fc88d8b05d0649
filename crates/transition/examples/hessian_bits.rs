//! Prints a hash of the bits of every element Hessian of the five paper cases at 80
//! nodes (at each NLP's initial guess and at a perturbed point, with seeded random
//! multipliers), one line per case, and with `DUMP=file` writes every entry's bits:
//! a change meant to give the same numbers is checked by comparing the output of the
//! old and new builds. The sign of a zero is not counted (`-0.0` is hashed as `0.0`).
//!
//! `cargo run --release -p tailsit-transition --example hessian_bits [-- DUMP_FILE]`
use std::hash::{Hash, Hasher};
use std::io::Write;
use tailsit_aero::HldConfig;
use tailsit_dynamics::Vehicle;
use tailsit_transition::*;

/// A small deterministic generator (SplitMix64) in [-1, 1).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut dump = std::env::args()
        .nth(1)
        .map(std::fs::File::create)
        .transpose()?
        .map(std::io::BufWriter::new);
    let cases = [
        (Direction::Outbound, HldConfig::None, Weights::FASTEST),
        (Direction::Inbound, HldConfig::None, Weights::FASTEST),
        (Direction::Inbound, HldConfig::None, Weights::FLAT),
        (Direction::Inbound, HldConfig::Slats, Weights::FLAT),
        (Direction::Inbound, HldConfig::FlapsSlats, Weights::FLAT),
    ];
    for (c, &(direction, hld, weights)) in cases.iter().enumerate() {
        let v = Vehicle::reference(hld)?;
        let s = TransitionSettings {
            direction,
            weights,
            nodes: 80,
            ..Default::default()
        };
        let nlp = TransitionNlp::new(&v, s)?;
        let mut rng = Rng(c as u64 + 1);
        let guess = nlp.initial_guess();
        let perturbed: Vec<f64> = guess
            .iter()
            .map(|x| x * (1.0 + 0.05 * rng.next()))
            .collect();
        let mut h = std::collections::hash_map::DefaultHasher::new();
        let mut entries = 0usize;
        for z in [&guess, &perturbed] {
            let lambda: Vec<f64> = (0..nlp.m_eq()).map(|_| rng.next()).collect();
            let mu: Vec<f64> = (0..nlp.m_ineq()).map(|_| rng.next().abs()).collect();
            for e in 0..nlp.elements().len() {
                let m = nlp
                    .element_hessian(z, e, &lambda, &mu)
                    .ok_or("no exact element Hessian")?;
                for (k, x) in m.iter().enumerate() {
                    let bits = if *x == 0.0 { 0u64 } else { x.to_bits() };
                    bits.hash(&mut h);
                    entries += 1;
                    if let Some(f) = dump.as_mut() {
                        writeln!(f, "{c} {e} {k} {bits:016x}")?;
                    }
                }
            }
        }
        println!(
            "{direction:?} {hld:?} {weights:?}: {entries} entries, hash {:016x}",
            h.finish()
        );
    }
    Ok(())
}
