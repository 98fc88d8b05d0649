//! The four-direction evaluation (state derivative and sixteen diagnostics, real parts
//! and gradients as Rust prints them: every bit, the sign of a zero included) at the
//! seeded states of `examples/model_hash.rs`, one line per state, into the file `OUT`:
//! for rules that compare two four-direction scalars or builds line by line.
//!
//! `OUT=path cargo run --release -p tailsit-dynamics --example dual4_dump` (env: `POINTS`)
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
    use std::io::Write;
    let n: usize = std::env::var("POINTS").map_or(Ok(2000), |v| v.parse())?;
    let mut out = std::io::BufWriter::new(std::fs::File::create(std::env::var("OUT")?)?);
    for set in ["paper", "validated"] {
        for cfg in HldConfig::ALL {
            let v = Vehicle::reference(cfg)?.with_models(set.parse()?)?;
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
                let seed4: Vec<[f64; 4]> = (0..9)
                    .map(|_| std::array::from_fn(|_| uniform(&mut s, -1.0, 1.0)))
                    .collect();
                let x4: [Dual4; 7] = std::array::from_fn(|i| seeded4(x[i], seed4[i]));
                let c4: [Dual4; 2] = std::array::from_fn(|i| seeded4(c[i], seed4[7 + i]));
                let (f, d) = v.derivative_dual4(&x4, &c4);
                let mut line = String::new();
                let mut put = |z: &Dual4| {
                    let g = tailsit_aero::real::gradient(z);
                    line.push_str(&format!("{:e} {:?} ", z.re, g.as_slice()));
                };
                for z in &f {
                    put(z);
                }
                let dd = d;
                for z in [
                    dd.airspeed_m_s,
                    dd.alpha_rad,
                    dd.alpha_tail_rad,
                    dd.thrust_n,
                    dd.prop_torque_nm,
                    dd.motor_current_a,
                    dd.q_immersed_pa,
                    dd.x_force_n,
                    dd.z_force_n,
                    dd.pitch_moment_nm,
                    dd.electrical_power_w,
                    dd.tail_immersed_fraction,
                    dd.immersed_fraction,
                    dd.downwash_rad,
                    dd.induced_velocity_m_s,
                    dd.slipstream_speed_m_s,
                ] {
                    put(&z);
                }
                writeln!(out, "{set} {} {k} {line}", cfg.name())?;
            }
        }
    }
    Ok(())
}
