//! Prints the clean stall band (airspeeds where level flight is infeasible) of a vehicle file.
//! `cargo run --release -p tailsit-trim --example band -- FILE`
use tailsit_dynamics::Vehicle;
use tailsit_trim::grid::{GridSettings, TrimGrid};
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let f = std::env::args().nth(1).ok_or("usage: band FILE")?;
    let v = Vehicle::from_file(&f)?;
    let s = GridSettings {
        gamma_deg: [-20.0, 20.0],
        ..Default::default()
    };
    let g = TrimGrid::solve(&v, &s)?;
    let bad: Vec<f64> = g
        .envelope()
        .iter()
        .filter(|r| !r.level_feasible)
        .map(|r| r.airspeed_m_s)
        .collect();
    println!(
        "{f}: level infeasible at {} airspeeds, {:?}..{:?} m/s",
        bad.len(),
        bad.first(),
        bad.last()
    );
    Ok(())
}
