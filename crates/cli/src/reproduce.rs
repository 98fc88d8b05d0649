//! `tailsit reproduce`: the whole study (`tailsit_report::run`).
use crate::common::{input, solver, Failure};
use clap::Args;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub(crate) struct ReproduceArgs {
    /// Output folder (created if missing).
    #[arg(long)]
    pub(crate) out: PathBuf,
    /// Vehicle file (default: the reference vehicle).
    #[arg(long)]
    pub(crate) vehicle: Option<PathBuf>,
    /// Coarse grids and 40 nodes (quick look, tests).
    #[arg(long)]
    pub(crate) coarse: bool,
    /// Shooting intervals of the transitions.
    #[arg(long, default_value_t = 80)]
    pub(crate) nodes: usize,
    /// Model set to judge with, overriding the vehicle file's `propulsion.inflow`,
    /// `propulsion.sections`, `propulsion.slipstream` and its propeller surrogate:
    /// paper (uniform inflow, one section table, straight slipstream, the RBF network)
    /// or validated (Prandtl tip and hub loss, sections at their own Reynolds number,
    /// slipstream carried by the crossflow, the RBF network).
    #[arg(long, value_name = "SET")]
    pub(crate) models: Option<tailsit_report::ModelSet>,
    /// Judge the findings with this model set as well: a second verdict column in the
    /// report (runs the findings' grids and transitions again).
    #[arg(long, value_name = "SET")]
    pub(crate) compare_models: Option<tailsit_report::ModelSet>,
}

pub(crate) fn run_reproduce(a: ReproduceArgs) -> Result<(), Failure> {
    if let Some(v) = &a.vehicle {
        tailsit_dynamics::VehicleSpec::from_file(v).map_err(input)?;
    }
    let s = tailsit_report::ReproduceSettings {
        coarse: a.coarse,
        nodes: a.nodes,
        models: a.models,
        compare_models: a.compare_models,
    };
    let t0 = std::time::Instant::now();
    let cancel = tailsit_cli::interrupt::install();
    let r = tailsit_report::run_with_cancel(
        a.vehicle.as_deref(),
        &a.out,
        &s,
        &mut |line| eprintln!("{line}"),
        Some(cancel),
    )
    .map_err(|e| Failure {
        code: if matches!(e, tailsit_report::ReportError::Interrupted { .. }) {
            130
        } else {
            2
        },
        err: e.into(),
    })?;
    say!(
        "tailsit reproduce: {} stages in {:.1} s; report {}",
        r.stages.len(),
        t0.elapsed().as_secs_f64(),
        tailsit_report::describe(&a.out).display()
    );
    match &r.compared {
        None => {
            for f in &r.findings {
                say!("  {}. {:<95} {}", f.number, f.paper, f.verdict.text());
            }
        }
        Some((set, cf)) => {
            let main = r.models.map_or("file's", |m| m.name());
            say!(
                "  {:<98} {main:<18} {set}",
                "finding (verdict with the models:)"
            );
            for (f, g) in r.findings.iter().zip(cf) {
                say!(
                    "  {}. {:<95} {:<18} {}",
                    f.number,
                    f.paper,
                    f.verdict.text(),
                    g.verdict.text()
                );
            }
        }
    }
    if !r.ok() {
        let failed: Vec<_> = r
            .stages
            .iter()
            .filter(|s| s.error.is_some())
            .map(|s| s.name)
            .collect();
        return Err(solver(anyhow::anyhow!(
            "{} stage(s) failed: {} (see the report)",
            failed.len(),
            failed.join("; ")
        )));
    }
    Ok(())
}
