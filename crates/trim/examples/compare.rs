//! Lowest feasible gamma and largest descent rate per airspeed for the four configurations.
use tailsit_aero::HldConfig;
use tailsit_dynamics::Vehicle;
use tailsit_trim::grid::{GridSettings, TrimGrid};
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let base = Vehicle::reference(HldConfig::None)?;
    let envs: Vec<_> = HldConfig::ALL
        .iter()
        .map(|c| {
            TrimGrid::solve(&base.clone().with_hld(*c), &GridSettings::default())
                .map(|g| g.envelope())
        })
        .collect::<Result<_, _>>()?;
    println!("   V | gmin none flaps slats f+s | descent none flaps slats f+s");
    for i in (0..81).step_by(2) {
        let r: Vec<_> = envs.iter().map(|e| e[i]).collect();
        println!(
            "{:5.2} | {:6.1} {:6.1} {:6.1} {:6.1} | {:5.2} {:5.2} {:5.2} {:5.2} | {:?}",
            r[0].airspeed_m_s,
            r[0].gamma_min_deg,
            r[1].gamma_min_deg,
            r[2].gamma_min_deg,
            r[3].gamma_min_deg,
            r[0].max_descent_rate_m_s,
            r[1].max_descent_rate_m_s,
            r[2].max_descent_rate_m_s,
            r[3].max_descent_rate_m_s,
            r.iter()
                .map(|x| x.limiting_low.map(|k| k.name()))
                .collect::<Vec<_>>()
        );
    }
    Ok(())
}
