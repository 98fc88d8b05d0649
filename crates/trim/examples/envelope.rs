//! Prints the trim envelope summary of the reference vehicle for each configuration.
//! `cargo run --release -p tailsit-trim --example envelope [none|flaps|slats|flaps+slats]`
use tailsit_aero::HldConfig;
use tailsit_dynamics::Vehicle;
use tailsit_trim::grid::{GridSettings, TrimGrid};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let cfgs: Vec<HldConfig> = match std::env::args().nth(1) {
        Some(s) => vec![s.parse()?],
        None => HldConfig::ALL.to_vec(),
    };
    let base = Vehicle::reference(HldConfig::None)?;
    for cfg in cfgs {
        let v = base.clone().with_hld(cfg);
        let t = std::time::Instant::now();
        let g = TrimGrid::solve(&v, &GridSettings::default())?;
        let conv = g.points.iter().filter(|p| p.trim.converged()).count();
        println!(
            "== {cfg}: {:.2} s, {conv}/{} converged",
            t.elapsed().as_secs_f64(),
            g.points.len()
        );
        stats(&g);
        for r in g.envelope().iter().step_by(8) {
            let i = (r.airspeed_m_s / 0.25).round() as usize;
            let p0 = g.at(i, 90);
            println!(
                "V {:5.2}: gamma {:6.1}..{:6.1}, max descent {:5.2} m/s, limit {:?}, level {} | level: theta {:6.1} thr {:5.2} de {:6.1} a_im {:6.1} a_t {:6.1} T {:5.2} {}",
                r.airspeed_m_s, r.gamma_min_deg, r.gamma_max_deg, r.max_descent_rate_m_s, r.limiting_low.map(|k| k.name()), r.level_feasible,
                p0.trim.state.theta_rad().to_degrees(), p0.trim.control.throttle_v(), p0.trim.control.elevator_rad().to_degrees(),
                p0.trim.diag.alpha_wing_immersed_rad.to_degrees(), p0.trim.diag.alpha_tail_rad.to_degrees(), p0.trim.diag.thrust_n, p0.trim.status.name()
            );
        }
    }
    Ok(())
}

#[allow(dead_code)]
fn stats(g: &TrimGrid) {
    use std::collections::BTreeMap;
    let mut m: BTreeMap<&str, (usize, usize)> = BTreeMap::new();
    for p in &g.points {
        let e = m.entry(p.trim.status.name()).or_default();
        e.0 += 1;
        e.1 += p.trim.evaluations;
    }
    for (k, (n, ev)) in m {
        println!(
            "  {k}: {n} points, mean {:.0} evaluations",
            ev as f64 / n as f64
        );
    }
    // where do failures sit?
    let s = g.settings;
    for i in (0..s.n_airspeed()).step_by(8) {
        let row: String = (0..s.n_gamma())
            .step_by(4)
            .map(|j| match g.at(i, j).trim.status.name() {
                "converged" => {
                    if g.at(i, j).feasible() {
                        '#'
                    } else {
                        '.'
                    }
                }
                "out_of_range" => 'o',
                "iteration_limit" => 'i',
                "singular_jacobian" => 's',
                "not_searched" => ' ',
                _ => 'd',
            })
            .collect();
        println!("  V {:5.2} {row}", s.airspeed(i));
    }
}
