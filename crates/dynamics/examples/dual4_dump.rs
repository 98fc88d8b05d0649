//! The four-direction evaluation (state derivative and sixteen diagnostics, real parts
//! and gradients as Rust prints them: every bit, the sign of a zero included) at the
//! seeded states of `examples/model_hash.rs`, one line per state, into the file `OUT`:
//! for rules that compare two four-direction scalars or builds line by line.
//!
//! `OUT=path cargo run --release -p tailsit-dynamics --example dual4_dump` (env: `POINTS`;
//! `SEED=trim`: the trim's pattern, every state seeded in the first two directions
//! only and the elevator in the first three, as `tailsit_trim` seeds alpha, omega,
//! elevator and throttle)
use tailsit_dynamics::*;

mod common;
use common::seeded4;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    use std::io::Write;
    let n = common::points()?;
    let trim = match std::env::var("SEED").as_deref() {
        Ok("trim") => true,
        Err(_) => false,
        Ok(o) => return Err(format!("SEED {o}: only `trim`").into()),
    };
    let mut out = std::io::BufWriter::new(std::fs::File::create(std::env::var("OUT")?)?);
    for (set, v) in common::vehicles()? {
        let cfg = v.hld();
        for st in common::seeded_states(n) {
            let (k, x, c, mut seed4) = (st.k, st.x, st.c, st.seed4);
            if trim {
                common::trim_pattern(&mut seed4);
            }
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
    Ok(())
}
