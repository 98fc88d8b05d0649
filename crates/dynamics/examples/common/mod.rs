//! The seeded states the model-comparison examples share (`model_hash.rs`,
//! `dual4_dump.rs`, `jac_dump.rs`): the same 2 000 states per configuration and model
//! set, drawn in the same order, so that their outputs line up.
use tailsit_dynamics::Dual4;

/// A seeded uniform number in `[lo, hi)` (64-bit LCG, the top 53 bits).
fn uniform(s: &mut u64, lo: f64, hi: f64) -> f64 {
    *s = s
        .wrapping_mul(6_364_136_223_846_793_005)
        .wrapping_add(1_442_695_040_888_963_407);
    lo + (hi - lo) * ((*s >> 11) as f64 / (1u64 << 53) as f64)
}

/// One seeded state: its index, states, controls and the four-direction seeds of the
/// nine inputs.
#[allow(dead_code)] // each example reads the fields it needs
pub struct Seeded {
    pub k: usize,
    pub x: [f64; 7],
    pub c: [f64; 2],
    pub seed4: [[f64; 4]; 9],
}

/// The `n` seeded states of one configuration (every tenth a hover, every third with
/// no pitch rate), the same for every configuration and model set.
pub fn seeded_states(n: usize) -> impl Iterator<Item = Seeded> {
    let mut s = 12_345u64;
    (0..n).map(move |k| {
        let hover = k % 10 == 0;
        let (u, w) = if hover {
            (0.0, 0.0)
        } else {
            (uniform(&mut s, -5.0, 25.0), uniform(&mut s, -15.0, 15.0))
        };
        let theta = uniform(&mut s, -3.2, 3.2);
        let q = if k % 3 == 0 {
            0.0
        } else {
            uniform(&mut s, -3.0, 3.0)
        };
        let (xp, h) = (uniform(&mut s, 0.0, 10.0), uniform(&mut s, 0.0, 10.0));
        let x = [u, w, theta, q, xp, h, uniform(&mut s, 100.0, 1100.0)];
        let c = [uniform(&mut s, -0.6, 0.6), uniform(&mut s, 3.0, 10.0)];
        let seed4 = std::array::from_fn(|_| std::array::from_fn(|_| uniform(&mut s, -1.0, 1.0)));
        Seeded { k, x, c, seed4 }
    })
}

/// The trim's seeding pattern on a seed of [`seeded_states`]: every state with
/// derivatives in the first two directions only (the trim's alpha or theta and omega),
/// the elevator (control 0) in the first three.
#[allow(dead_code)] // not every example that shares this module seeds duals
pub fn trim_pattern(seed4: &mut [[f64; 4]; 9]) {
    for i in 0..7 {
        seed4[i][2] = 0.0;
        seed4[i][3] = 0.0;
    }
    seed4[7][3] = 0.0;
}

/// A four-direction dual number with real part `val` and derivatives `g`, built by
/// arithmetic alone (the same bits as setting the parts), so that the examples run
/// with any four-direction scalar.
#[allow(dead_code)] // not every example that shares this module seeds duals
pub fn seeded4(val: f64, g: [f64; 4]) -> Dual4 {
    let mut z = Dual4::from_re(val);
    for (k, gk) in g.iter().enumerate() {
        z += Dual4::from_re(0.0).derivative(k) * *gk;
    }
    z
}

/// The eight reference vehicles in the examples' order: both model sets, each in the
/// four configurations (with the set's name).
pub fn vehicles(
) -> Result<Vec<(&'static str, tailsit_dynamics::Vehicle)>, Box<dyn std::error::Error>> {
    let mut out = Vec::new();
    for set in ["paper", "validated"] {
        for cfg in tailsit_aero::HldConfig::ALL {
            out.push((
                set,
                tailsit_dynamics::Vehicle::reference(cfg)?.with_models(set.parse()?)?,
            ));
        }
    }
    Ok(out)
}

/// The number of states per vehicle (`POINTS`, default 2 000).
pub fn points() -> Result<usize, std::num::ParseIntError> {
    std::env::var("POINTS").map_or(Ok(2000), |v| v.parse())
}
