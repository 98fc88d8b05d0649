//! What every subcommand shares: the vehicle arguments and loader, exit statuses.
use clap::Args;
use std::path::PathBuf;
use tailsit_aero::HldConfig;
use tailsit_dynamics::spec::PropellerModelKind;
use tailsit_dynamics::Vehicle;

#[derive(Args, Debug)]
pub(crate) struct VehicleArgs {
    /// Vehicle file (TOML); default: the reference vehicle data/vehicles/reference.toml.
    #[arg(long)]
    pub(crate) vehicle: Option<PathBuf>,
    /// High-lift devices: none, flaps, slats or flaps+slats (default: the file's).
    #[arg(long, value_parser = parse_hld)]
    pub(crate) hld: Option<HldConfig>,
    /// Use the direct BEMT instead of the RBF metamodel for the propellers.
    #[arg(long)]
    pub(crate) bemt: bool,
    /// Propeller model: metamodel (the paper's RBF network), bemt (direct), table
    /// (the metamodel tabulated: several times cheaper, for long simulations and Monte Carlo) or
    /// bemt_table (the direct BEMT tabulated: as cheap, within 0.03 % of the BEMT's
    /// thrust at the trims; 0.5 s to build).
    #[arg(long, conflicts_with = "bemt")]
    pub(crate) propeller: Option<PropellerModelKind>,
    /// Model set: paper (uniform inflow, one blade-section table, straight slipstream,
    /// the RBF network) or validated (Prandtl tip and hub loss, blade sections at their
    /// own Reynolds number, slipstream carried by the crossflow, the RBF network);
    /// default: the file's fields. `--propeller` overrides the set's surrogate.
    #[arg(long, value_name = "SET")]
    pub(crate) models: Option<tailsit_dynamics::spec::ModelSet>,
}

pub(crate) fn parse_hld(s: &str) -> Result<HldConfig, String> {
    s.parse()
}

/// An error with its exit status.
pub(crate) struct Failure {
    pub(crate) code: u8,
    pub(crate) err: anyhow::Error,
}

pub(crate) fn input<E: Into<anyhow::Error>>(e: E) -> Failure {
    Failure {
        code: 2,
        err: e.into(),
    }
}
pub(crate) fn solver<E: Into<anyhow::Error>>(e: E) -> Failure {
    Failure {
        code: 1,
        err: e.into(),
    }
}

/// The worker pool of a `--threads` option: a count above
/// [`tailsit_dynamics::parallel::MAX_THREADS`] is bad input (exit 2), a pool the system
/// refuses a failure (exit 1).
pub(crate) fn worker_pool(threads: usize) -> Result<rayon::ThreadPool, Failure> {
    use tailsit_dynamics::parallel::{pool, PoolError};
    pool(threads).map_err(|e| match e {
        PoolError::TooMany { .. } => input(e),
        _ => solver(e),
    })
}

pub(crate) fn load_vehicle(a: &VehicleArgs) -> Result<Vehicle, Failure> {
    let path = a
        .vehicle
        .clone()
        .unwrap_or_else(tailsit_dynamics::model::reference_vehicle_path);
    let mut v = Vehicle::from_file(&path).map_err(input)?;
    if let Some(h) = a.hld {
        v = v.with_hld(h);
    }
    if let Some(m) = a.models {
        v = v.with_models(m).map_err(input)?;
    }
    let kind = if a.bemt {
        Some(PropellerModelKind::Bemt)
    } else {
        a.propeller
    };
    if let Some(k) = kind.filter(|k| *k != v.spec.propulsion.model) {
        v = v.with_propeller_model(k).map_err(input)?;
    }
    Ok(v)
}

pub(crate) fn finite(name: &str, v: f64) -> Result<f64, Failure> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(input(anyhow::anyhow!(
            "--{name} must be a finite number, got {v}"
        )))
    }
}

/// The trim grid's arguments, shared by `tailsit trim` and `tailsit stability`.
#[derive(Args, Debug)]
pub(crate) struct GridArgs {
    /// Airspeed range of the grid, m/s.
    #[arg(long, num_args = 2, value_names = ["MIN", "MAX"], default_values_t = [0.0, 20.0])]
    pub(crate) v_range: Vec<f64>,
    /// Airspeed step, m/s.
    #[arg(long, default_value_t = 0.25)]
    pub(crate) v_step: f64,
    /// Flight-path-angle range, deg.
    #[arg(long, num_args = 2, value_names = ["MIN", "MAX"], default_values_t = [-90.0, 90.0], allow_hyphen_values = true)]
    pub(crate) gamma_range: Vec<f64>,
    /// Flight-path-angle step, deg.
    #[arg(long, default_value_t = 1.0)]
    pub(crate) gamma_step: f64,
    /// Worker threads (0 = all cores).
    #[arg(long, default_value_t = 0)]
    pub(crate) threads: usize,
}

impl GridArgs {
    /// The grid settings, validated.
    pub(crate) fn settings(&self) -> Result<tailsit_trim::GridSettings, Failure> {
        let s = tailsit_trim::GridSettings {
            airspeed_m_s: [self.v_range[0], self.v_range[1]],
            airspeed_step_m_s: self.v_step,
            gamma_deg: [self.gamma_range[0], self.gamma_range[1]],
            gamma_step_deg: self.gamma_step,
            threads: self.threads,
            ..Default::default()
        };
        s.validate().map_err(input)?;
        Ok(s)
    }
}
