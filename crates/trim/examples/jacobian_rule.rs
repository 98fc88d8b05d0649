//! The four default grids with the exact Newton Jacobian and with Broyden's updates:
//! converged points, largest difference of a point converged by both, model
//! evaluations and wall time (the measurement behind `TrimJacobian`'s rule).
//!
//! `cargo run --release -p tailsit-trim --example jacobian_rule`
use std::time::Instant;
use tailsit_aero::HldConfig;
use tailsit_dynamics::Vehicle;
use tailsit_trim::grid::{GridSettings, TrimGrid};
use tailsit_trim::solver::TrimJacobian;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let base = Vehicle::reference(HldConfig::None)?;
    let scales = [1.0, 1000.0, 1.0, 10.0];
    for cfg in HldConfig::ALL {
        let v = base.clone().with_hld(cfg);
        let mut grids = vec![];
        for jac in [TrimJacobian::Exact, TrimJacobian::Broyden] {
            let mut s = GridSettings::default();
            s.trim.jacobian = jac;
            let t = Instant::now();
            let g = TrimGrid::solve(&v, &s)?;
            let wall = t.elapsed().as_secs_f64();
            let conv = g.points.iter().filter(|p| p.trim.converged()).count();
            let evals: usize = g.points.iter().map(|p| p.trim.evaluations).sum();
            println!(
                "{:12} {:?}: converged {conv}, feasible {}, evaluations of the kept solves {evals}, {wall:.3} s",
                cfg.name(),
                jac,
                g.points.iter().filter(|p| p.feasible()).count()
            );
            grids.push(g);
        }
        let (mut both, mut only_exact, mut only_broyden, mut worst, mut apart) =
            (0, 0, 0, 0.0f64, 0);
        for (a, b) in grids[0].points.iter().zip(&grids[1].points) {
            match (a.trim.converged(), b.trim.converged()) {
                (true, true) => {
                    both += 1;
                    let (ga, gb) = (a.trim.guess().0, b.trim.guess().0);
                    let d = (0..4)
                        .map(|k| (ga[k] - gb[k]).abs() / scales[k])
                        .fold(0.0f64, f64::max);
                    worst = worst.max(d);
                    apart += usize::from(d > 1e-6);
                }
                (true, false) => only_exact += 1,
                (false, true) => only_broyden += 1,
                _ => {}
            }
        }
        println!(
            "{:12} both {both}, exact only {only_exact}, Broyden only {only_broyden}, largest scaled difference {worst:.2e}, {apart} points apart by more than 1e-6",
            cfg.name()
        );
    }
    Ok(())
}
