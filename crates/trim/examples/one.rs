//! Solves and prints one trim point: `cargo run -p tailsit-trim --example one -- V GAMMA_DEG [CFG]`.
//! `REPEAT=n`: the point solved n times with the default settings and nothing printed
//! but its evaluations (for instruction counts: `valgrind --tool=callgrind`, the
//! difference of two n).
use tailsit_dynamics::Vehicle;
use tailsit_trim::solver::{default_guess, solve_trim, TrimSettings};
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a: Vec<String> = std::env::args().collect();
    let v: f64 = a.get(1).map(|s| s.parse()).transpose()?.unwrap_or(16.0);
    let g: f64 = a.get(2).map(|s| s.parse()).transpose()?.unwrap_or(0.0);
    let cfg = a.get(3).map(|s| s.parse()).transpose()?.unwrap_or_default();
    let veh = Vehicle::reference(cfg)?;
    let guess = default_guess(&veh, v);
    if let Ok(n) = std::env::var("REPEAT") {
        let n: usize = n.parse()?;
        let mut evals = 0;
        for _ in 0..n {
            let guess = default_guess(&veh, v);
            evals +=
                solve_trim(&veh, v, g.to_radians(), guess, &TrimSettings::default()).evaluations;
        }
        println!("{n} solves, {evals} evaluations");
        return Ok(());
    }
    for it in [1usize, 2, 3, 5, 8, 12, 20, 40, 60] {
        let p = solve_trim(
            &veh,
            v,
            g.to_radians(),
            guess,
            &TrimSettings {
                max_iter: it,
                ..Default::default()
            },
        );
        println!(
            "{it:3}: {:?} res {:.2e} alpha {:.2} omega {:.1} de {:.2} thr {:.3} T {:.2} range {}",
            p.status,
            p.residual,
            p.state.alpha_rad().to_degrees(),
            p.state.omega_rad_s(),
            p.control.elevator_rad().to_degrees(),
            p.control.throttle_v(),
            p.diag.thrust_n,
            p.diag.in_model_range
        );
        if p.converged() {
            break;
        }
    }
    Ok(())
}
