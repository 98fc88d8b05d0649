//! Every entry of the exact Jacobians (`Dynamics::jacobians`: A, B and the gradients of
//! 24 diagnostics) at the seeded states of `examples/model_hash.rs`, one line per state,
//! into the file `OUT`: for rules that compare two builds' Jacobians as numbers (a
//! change of the dual type may flip signs of zeros, which the hash sees).
//!
//! `OUT=path cargo run --release -p tailsit-dynamics --example jac_dump`
use tailsit_dynamics::*;

mod common;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    use std::io::Write;
    let n = common::points()?;
    let mut out = std::io::BufWriter::new(std::fs::File::create(std::env::var("OUT")?)?);
    for (set, v) in common::vehicles()? {
        let cfg = v.hld();
        for st in common::seeded_states(n) {
            let (k, x, c) = (st.k, st.x, st.c);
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
    Ok(())
}
