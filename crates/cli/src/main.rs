//! `tailsit`: flight analysis of propeller-driven tail-sitter UAVs.
//!
//! Exit status: 0 on success, 2 for bad input (arguments, files), 1 when a solver
//! or simulation fails, 130 when interrupted. One module per subcommand; each parses
//! its arguments, calls the library and formats the result.
use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// `println!` that never panics: when stdout is a closed pipe (`tailsit trim | head`)
/// the run stops quietly with status 141, as a program killed by SIGPIPE would.
macro_rules! say {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        if writeln!(std::io::stdout(), $($t)*).is_err() {
            std::process::exit(141);
        }
    }};
}

mod common;
mod fly;
mod linear;
mod reproduce;
mod simulate;
mod study;
mod transition;
mod trim;
mod vehicle;

use fly::{run_fly, FlyArgs};
use linear::{run_design, run_linearize, run_stability, DesignArgs, LinearizeArgs, StabilityArgs};
use reproduce::{run_reproduce, ReproduceArgs};
use simulate::{run_sim, SimArgs};
use study::{run_study_cmd, StudyArgs};
use transition::{run_transition, TransitionArgs};
use trim::{run_trim, TrimArgs};
use vehicle::{run_vehicle, VehicleCmd};

#[derive(Parser, Debug)]
#[command(name = "tailsit", version, about = "Flight analysis of propeller-driven tail-sitter VTOL UAVs", long_about = None)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand, Debug)]
enum Cmd {
    /// Trimmed flight over airspeed and flight-path angle (Fig. 2 and 3 of the paper).
    Trim(TrimArgs),
    /// Simulate from a trim or a state with held or scheduled controls.
    Simulate(SimArgs),
    /// Optimal outbound or inbound transition (Section V of the paper), by SQP.
    Transition(TransitionArgs),
    /// The state-space model at one trim point: A, B, the modes, controllability, an LQR gain.
    Linearize(LinearizeArgs),
    /// The least stable mode over the trim envelope, and the modes along level flight.
    Stability(StabilityArgs),
    /// The design summary of a vehicle: geometry, margins, thrust, speeds, glide, modes.
    Design(DesignArgs),
    /// A closed-loop transition or hover in wind and turbulence (LQR or baseline), or a Monte Carlo of them.
    Fly(FlyArgs),
    /// A design study: vary vehicle parameters, analyse every variant (parallel, resumable), write Parquet or CSV.
    Study(StudyArgs),
    /// The paper's whole analysis: figures, data and a findings table in DIR/report.md.
    Reproduce(ReproduceArgs),
    /// Show a vehicle file resolved, or start a new design from the reference vehicle.
    #[command(subcommand)]
    Vehicle(VehicleCmd),
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            if !e.use_stderr() {
                let _ = e.print(); // --help, --version
                return ExitCode::SUCCESS;
            }
            // one clear line: clap's message (with the arguments it names on the lines
            // below its first, as for a missing argument), without its usage block
            let msg = e.to_string();
            let parts: Vec<&str> = msg
                .lines()
                .take_while(|l| !l.trim_start().starts_with("Usage:"))
                .map(str::trim)
                .filter(|l| !l.is_empty() && !l.starts_with("For more information"))
                .collect();
            let line = if parts.is_empty() {
                "invalid arguments".to_string()
            } else {
                parts.join(" ")
            };
            eprintln!(
                "tailsit: {} (see 'tailsit --help')",
                line.trim_start_matches("error: ")
            );
            return ExitCode::from(2);
        }
    };
    let r = match cli.cmd {
        Cmd::Trim(a) => run_trim(a),
        Cmd::Simulate(a) => run_sim(a),
        Cmd::Transition(a) => run_transition(a),
        Cmd::Linearize(a) => run_linearize(a),
        Cmd::Stability(a) => run_stability(a),
        Cmd::Design(a) => run_design(a),
        Cmd::Fly(a) => run_fly(a),
        Cmd::Study(a) => run_study_cmd(a),
        Cmd::Reproduce(a) => run_reproduce(a),
        Cmd::Vehicle(c) => run_vehicle(c),
    };
    match r {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("tailsit: error: {:#}", f.err);
            ExitCode::from(f.code)
        }
    }
}
