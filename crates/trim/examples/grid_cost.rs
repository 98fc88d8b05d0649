//! Where the four default grids spend their model evaluations: counts of value and
//! four-direction dual evaluations over all solves (kept and discarded), split by the
//! grid point's final status.
//!
//! `cargo run --release -p tailsit-trim --example grid_cost` (env: `THREADS`, `HLD`,
//! `MODELS=paper|validated`, `PROPELLER=metamodel|bemt|table|bemt_table`,
//! `PROBE_STRIDE`, `FILL_PASSES`, `CHORD`, `DUMP=path`: every point's status, unknowns
//! (to the bit), feasibility, airspeed, flight-path angle (deg), iterations and kept
//! evaluations into `path.<configuration>`)
use std::time::Instant;
use tailsit_aero::HldConfig;
use tailsit_dynamics::*;
use tailsit_trim::grid::{GridSettings, TrimGrid};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // MODELS=paper|validated: the model set (default: the vehicle file's)
    let base = match std::env::var("MODELS") {
        Ok(m) => Vehicle::reference(HldConfig::None)?.with_models(m.parse()?)?,
        Err(_) => Vehicle::reference(HldConfig::None)?,
    };
    // PROPELLER=metamodel|bemt|table|bemt_table: the propeller model (default: the set's)
    let base = match std::env::var("PROPELLER") {
        Ok(p) => base.with_propeller_model(p.parse()?)?,
        Err(_) => base,
    };
    let only = std::env::var("HLD").ok();
    for cfg in HldConfig::ALL {
        if only.as_deref().is_some_and(|h| h != cfg.name()) {
            continue;
        }
        let v = Counted::new(base.clone().with_hld(cfg));
        let mut s = GridSettings::default();
        if let Ok(c) = std::env::var("CHORD") {
            s.row_chord_residual = c.parse()?;
        }
        if let Ok(k) = std::env::var("PROBE_STRIDE") {
            s.probe_stride = k.parse()?;
        }
        if let Ok(k) = std::env::var("FILL_PASSES") {
            s.fill_passes = k.parse()?;
        }
        if let Ok(t) = std::env::var("THREADS") {
            s.threads = t.parse()?;
        }
        let t = Instant::now();
        let g = TrimGrid::solve(&v, &s)?;
        let wall = t.elapsed().as_secs_f64();
        let n = g.points.len();
        let conv = g.points.iter().filter(|p| p.trim.converged()).count();
        let kept_conv: usize = g
            .points
            .iter()
            .filter(|p| p.trim.converged())
            .map(|p| p.trim.evaluations)
            .sum();
        let kept_fail: usize = g
            .points
            .iter()
            .filter(|p| !p.trim.converged())
            .map(|p| p.trim.evaluations)
            .sum();
        if let Ok(path) = std::env::var("DUMP") {
            use std::io::Write;
            let mut f =
                std::io::BufWriter::new(std::fs::File::create(format!("{path}.{}", cfg.name()))?);
            for p in &g.points {
                let z = p.trim.guess().0;
                writeln!(
                    f,
                    "{} {:e} {:e} {:e} {:e} {} {} {} {} {}",
                    p.trim.status.name(),
                    z[0],
                    z[1],
                    z[2],
                    z[3],
                    p.feasible(),
                    p.trim.airspeed_m_s,
                    p.trim.gamma_rad.to_degrees().round(),
                    p.trim.iterations,
                    p.trim.evaluations,
                )?;
            }
        }
        // per status: points and the kept solves' evaluations
        let mut st = std::collections::BTreeMap::new();
        for p in &g.points {
            let e = st.entry(p.trim.status.name()).or_insert((0usize, 0usize));
            e.0 += 1;
            e.1 += p.trim.evaluations;
        }
        println!(
            "{:12} {n} points, converged {conv}; values {}, duals {}; kept evaluations: converged {kept_conv} ({:.2}/pt), failed {kept_fail}; {wall:.3} s; (points, kept evaluations) by status {st:?}",
            cfg.name(),
            v.values(),
            v.duals4(),
            kept_conv as f64 / conv as f64,
        );
    }
    Ok(())
}
