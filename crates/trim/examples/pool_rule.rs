//! The rule at `TrimGrid::solve_all` (issue 14): the four default grids on two threads,
//! the serial loop of `TrimGrid::solve` against `TrimGrid::solve_all`, alternated in one
//! process; prints each round and the medians.
//!
//! `cargo run --release -p tailsit-trim --example pool_rule` (env `ROUNDS`, default 10)
use std::time::Instant;
use tailsit_aero::HldConfig;
use tailsit_dynamics::{Dynamics, Vehicle};
use tailsit_trim::grid::{GridSettings, RunControl, TrimGrid};

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let rounds: usize = std::env::var("ROUNDS").map_or(Ok(10), |r| r.parse())?;
    let vs: Vec<Vehicle> = HldConfig::ALL
        .iter()
        .map(|c| Vehicle::reference(*c))
        .collect::<Result<_, _>>()?;
    let dyns: Vec<&dyn Dynamics> = vs.iter().map(|v| v as &dyn Dynamics).collect();
    let s = GridSettings {
        threads: 2,
        ..Default::default()
    };
    let (mut serial, mut pooled) = (vec![], vec![]);
    for r in 0..rounds {
        // alternate which goes first
        for k in 0..2 {
            let t = Instant::now();
            let n: usize = if (r + k) % 2 == 0 {
                vs.iter()
                    .map(|v| TrimGrid::solve(v, &s).map(|g| g.points.len()))
                    .sum::<Result<usize, _>>()?
            } else {
                TrimGrid::solve_all(&dyns, &s, RunControl::default())?
                    .iter()
                    .map(|g| g.points.len())
                    .sum()
            };
            let dt = t.elapsed().as_secs_f64() * 1e3;
            assert_eq!(n, 4 * s.n_airspeed() * s.n_gamma());
            if (r + k) % 2 == 0 {
                serial.push(dt);
            } else {
                pooled.push(dt);
            }
        }
        println!(
            "round {r}: serial {:.1} ms, one pool {:.1} ms",
            serial[r], pooled[r]
        );
    }
    let (lo_s, hi_s) = (
        serial.iter().cloned().fold(f64::INFINITY, f64::min),
        serial.iter().cloned().fold(0.0, f64::max),
    );
    let (lo_p, hi_p) = (
        pooled.iter().cloned().fold(f64::INFINITY, f64::min),
        pooled.iter().cloned().fold(0.0, f64::max),
    );
    let (ms, mp) = (median(&mut serial), median(&mut pooled));
    println!(
        "median serial {ms:.1} ms ({lo_s:.1}..{hi_s:.1}), one pool {mp:.1} ms ({lo_p:.1}..{hi_p:.1}): {:+.2} %",
        100.0 * (mp / ms - 1.0)
    );
    Ok(())
}
