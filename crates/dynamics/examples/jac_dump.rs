//! Every entry of the exact Jacobians (`Dynamics::jacobians`: A, B and the gradients of
//! 24 diagnostics) at the seeded states of `examples/model_hash.rs`, one line per state,
//! into the file `OUT`: for rules that compare two builds' Jacobians as numbers (a
//! change of the dual type may flip signs of zeros, which the hash sees).
//!
//! `OUT=path cargo run --release -p tailsit-dynamics --example jac_dump`
use tailsit_aero::HldConfig;
use tailsit_dynamics::*;

/// A seeded uniform number in `[lo, hi)` (64-bit LCG, the top 53 bits).
fn uniform(s: &mut u64, lo: f64, hi: f64) -> f64 {
    *s = s
        .wrapping_mul(6_364_136_223_846_793_005)
        .wrapping_add(1_442_695_040_888_963_407);
    lo + (hi - lo) * ((*s >> 11) as f64 / (1u64 << 53) as f64)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    use std::io::Write;
    let mut out = std::io::BufWriter::new(std::fs::File::create(std::env::var("OUT")?)?);
    for set in ["paper", "validated"] {
        for cfg in HldConfig::ALL {
            let v = Vehicle::reference(cfg)?.with_models(set.parse()?)?;
            let mut s = 12_345u64;
            for k in 0..2000 {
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
                let _seed4: Vec<[f64; 4]> = (0..9)
                    .map(|_| std::array::from_fn(|_| uniform(&mut s, -1.0, 1.0)))
                    .collect();
                let j = v.jacobians(&State(x.into()), &Control(c.into()));
                let mut vals: Vec<f64> = j.a.as_slice().to_vec();
                vals.extend_from_slice(j.b.as_slice());
                let d = &j.diagnostics_gradient;
                for g in [
                    d.airspeed_m_s,
                    d.alpha_rad,
                    d.alpha_tail_rad,
                    d.thrust_n,
                    d.prop_torque_nm,
                    d.motor_current_a,
                    d.q_immersed_pa,
                    d.x_force_n,
                    d.z_force_n,
                    d.pitch_moment_nm,
                    d.electrical_power_w,
                    d.tail_immersed_fraction,
                    d.immersed_fraction,
                    d.downwash_rad,
                    d.induced_velocity_m_s,
                    d.slipstream_speed_m_s,
                    d.alpha_wing_immersed_rad,
                    d.alpha_wing_free_rad,
                    d.q_free_pa,
                    d.motor_torque_nm,
                    d.inplane_force_n,
                    d.roll_torque_reaction_nm,
                    d.alpha_tail_free_rad,
                    d.alpha_tail_geometric_rad,
                ] {
                    vals.extend_from_slice(g.as_slice());
                }
                writeln!(out, "{set} {} {k} {:?}", cfg.name(), vals)?;
            }
        }
    }
    Ok(())
}
