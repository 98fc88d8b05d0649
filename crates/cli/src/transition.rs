//! `tailsit transition`: an optimal outbound or inbound transition by SQP.
use crate::common::{finite, input, load_vehicle, solver, Failure, VehicleArgs};
use anyhow::Context;
use clap::Args;
use indicatif::ProgressBar;
use std::path::PathBuf;
use tailsit_io::atomic::write_atomic;
use tailsit_io::mcap_log::McapLog;
use tailsit_io::output;

#[derive(Args, Debug)]
#[command(allow_negative_numbers = true)]
pub(crate) struct TransitionArgs {
    #[command(flatten)]
    pub(crate) vehicle: VehicleArgs,
    /// outbound (hover to forward flight) or inbound (forward flight to hover).
    #[arg(long, default_value = "outbound")]
    pub(crate) direction: tailsit_transition::Direction,
    /// Weights of (11): fastest = (1,0,1e-3,1e-7), flat = (0.1,1,0.1,1e-5), or W1,W2,W3,W4.
    #[arg(long, default_value = "fastest")]
    pub(crate) weights: tailsit_transition::Weights,
    /// Forward-flight speed, m/s.
    #[arg(long, default_value_t = 16.0)]
    pub(crate) speed: f64,
    /// Shooting intervals.
    #[arg(long, default_value_t = 80)]
    pub(crate) nodes: usize,
    /// Initial guess of the final time, s.
    #[arg(long, default_value_t = 5.0)]
    pub(crate) t_f_guess: f64,
    /// How the SQP makes the Hessian's negative curvature positive: mirror (the
    /// default), adaptive (the mirrored curvature scaled down along accepted full steps:
    /// 0.73 x the time on the paper's five cases, but it may end in another local
    /// optimum), clip or shared.
    #[arg(long, default_value = "mirror")]
    pub(crate) hessian: tailsit_transition::sqp::Convexify,
    /// Iterations of the SQP's feasibility-restoration phase after a failed line search
    /// (0: none, the default). It rescues single solves that the filter blocks; in the
    /// default multi-start it changes which solve reports (measured on the paper's slats
    /// flat inbound: 1.76698 with 50 against the default's 1.72418).
    #[arg(long, default_value_t = 0)]
    pub(crate) restoration: usize,
    /// Consecutive elastic SQP iterations after which a solve whose constraint
    /// violation has not fallen by 10 % over them ends as `stalled` (0: never; default
    /// 20, which cuts solves that go nowhere and leaves every paper case's optimum).
    #[arg(long, default_value_t = tailsit_transition::SqpSettings::default().stall_iterations)]
    pub(crate) stall: usize,
    /// Corrections of a predicted active set per QP in every solve (0, the default:
    /// none, but each coarse start is also solved with them, 6 tries): each QP first
    /// solved as an equality QP on the previous QP's active rows (Clarabel, one
    /// factorisation) and kept where it verifies. With K > 0 the starts are solved
    /// once, all with K: faster (measured with 1: the ten paper and validated cases
    /// 0.80 x the wall of the starts without copies), but other optima (the paper's
    /// slats flat inbound 1.87259 against the default's 1.72418).
    #[arg(long = "active-set", default_value_t = 0)]
    pub(crate) active_set: usize,
    /// Rounds of the multi-start's re-timed local search on its coarse mesh (0: none):
    /// the best coarse optimum re-timed (start trim prepended, final trim appended,
    /// first or last intervals dropped, by 1 and 2 intervals) and solved again while
    /// that lowers it; its best refined beside the default's own solves; then the best
    /// solve on the solve's mesh re-timed by one interval each way and solved again
    /// (one round; 0 turns both off).
    #[arg(long = "retime-rounds", default_value_t = tailsit_transition::SqpSettings::default().retime_rounds)]
    pub(crate) retime_rounds: usize,
    /// Clarabel's iterative refinement only in the QPs of iterates whose KKT measure
    /// is at or below this (default: 1e-4 on the multi-start's fine mesh and in a single
    /// solve, every QP in the coarse starts: 0.80 x the wall of the paper's five cases
    /// at the same optima, 0.73 x from one start; `inf`: in every QP).
    #[arg(long = "qp-refinement-below-kkt")]
    pub(crate) qp_refinement_below_kkt: Option<f64>,
    /// The QPs of iterates whose KKT measure is at or below this first tried on the
    /// last QP's active set (6 corrections, or `--active-set`'s), in every solve
    /// (default: 1e-1 in a single solve without `--active-set`, never in a
    /// multi-start: the five paper cases from one start at the same optima in 0.84 x
    /// the instructions; 0: never). Given, the multi-start's coarse starts take it too,
    /// so their paths, and the reported optimum, may move.
    #[arg(long = "qp-active-set-below-kkt")]
    pub(crate) qp_active_set_below_kkt: Option<f64>,
    /// Print one line per SQP iteration.
    #[arg(long)]
    pub(crate) verbose: bool,
    /// Write the time histories as CSV.
    #[arg(long)]
    pub(crate) csv: Option<PathBuf>,
    /// Write the trajectory as MCAP (Foxglove).
    #[arg(long)]
    pub(crate) mcap: Option<PathBuf>,
    /// Draw the trajectory figure (SVG).
    #[arg(long)]
    pub(crate) plot: Option<PathBuf>,
}

pub(crate) fn run_transition(a: TransitionArgs) -> Result<(), Failure> {
    use tailsit_transition::*;
    let vehicle = load_vehicle(&a.vehicle)?;
    let settings = TransitionSettings {
        direction: a.direction,
        speed_m_s: finite("speed", a.speed)?,
        weights: a.weights,
        nodes: a.nodes,
        t_f_guess_s: finite("t-f-guess", a.t_f_guess)?,
        ..Default::default()
    };
    let bar = if a.verbose {
        ProgressBar::hidden()
    } else {
        ProgressBar::new_spinner()
    };
    bar.set_message("SQP");
    let verbose = a.verbose;
    let cancel = tailsit_cli::interrupt::install();
    let mut observe = |i: &sqp::IterationInfo| {
        if verbose {
            say!(
                "iter {:4}  J {:.6}  violation {:.2e} ({})  kkt {:.2e}  step {:.3}{}",
                i.iteration,
                i.objective,
                i.violation,
                i.most_violated,
                i.kkt,
                i.step,
                if i.elastic { "  (elastic)" } else { "" }
            );
        } else {
            bar.set_message(format!("SQP iteration {} (kkt {:.1e})", i.iteration, i.kkt));
            bar.tick();
        }
    };
    let r = solve_transition_with_cancel(
        &vehicle,
        settings,
        SqpSettings {
            convexify: a.hessian,
            restoration_max_iter: a.restoration,
            stall_iterations: a.stall,
            active_set_tries: a.active_set,
            retime_rounds: a.retime_rounds,
            qp_refinement_below_kkt: a.qp_refinement_below_kkt,
            qp_active_set_below_kkt: a.qp_active_set_below_kkt,
            ..Default::default()
        },
        &mut observe,
        Some(cancel),
    )
    .map_err(input)?;
    bar.finish_and_clear();
    if r.status == SqpStatus::Interrupted {
        return Err(Failure {
            code: 130,
            err: anyhow::anyhow!(
                "interrupted after {} SQP iterations: no file written",
                r.iterations
            ),
        });
    }
    let replay = solve::replay_end_difference(&vehicle, &r, 10).map_err(solver)?;
    say!(
        "tailsit transition: {:?} {} with {} (weights {:?}, {} nodes)",
        settings.direction,
        vehicle.spec.name,
        vehicle.hld(),
        settings.weights.0,
        settings.nodes
    );
    say!(
        "status: {} after {} SQP iterations, KKT {:.1e}, violation {:.1e}",
        r.status.name(),
        r.iterations,
        r.kkt,
        r.violation
    );
    if !r.starts.is_empty() {
        say!(
            "the best of {} solves (SQP iterations are summed over them):",
            r.starts.len()
        );
        let width = r.starts.iter().map(|s| s.name.len()).max().unwrap_or(0);
        for st in &r.starts {
            say!(
                "  {:<width$} {:<20} objective {:>10.5}  t_f {:6.3} s  {:4} iterations",
                st.name,
                st.status.name(),
                st.objective,
                st.t_f_s,
                st.iterations
            );
        }
    }
    say!("t_f {:.3} s, objective {:.5}, largest altitude change {:.3} m, smallest rate of climb {:.3} m/s, mean throttle {:.2} V", r.t_f_s, r.objective, r.max_altitude_change_m(), r.min_climb_rate_m_s(), r.mean_throttle_v());
    let worst = r.margins(&vehicle).worst;
    say!(
        "worst margins: immersed-wing stall {:.3} deg, tail stall {:.3} deg",
        worst.wing_stall_deg,
        worst.tail_stall_deg
    );
    say!("solve time {:.3} s (Clarabel {:.3} s, model and derivatives {:.3} s); open-loop replay at 10x finer steps: end-state difference {:.3e}", r.time_s, r.qp_time_s, r.eval_time_s, replay);
    say!(
        "QPs: {}, of which on a predicted active set: {}",
        r.qp_solves,
        r.qp_active_set_solves
    );
    if let Some(p) = &a.csv {
        write_atomic(p, |w| output::write_transition_csv(w, &vehicle, &r))
            .with_context(|| format!("writing {}", p.display()))
            .map_err(input)?;
        say!("wrote {}", p.display());
    }
    if let Some(p) = &a.mcap {
        let mut m = McapLog::create(p).map_err(input)?;
        for n in &r.nodes {
            m.log(&output::node_sample(&vehicle, n)).map_err(input)?;
        }
        m.finish().map_err(input)?;
        say!("wrote {}", p.display());
    }
    if let Some(p) = &a.plot {
        let svg = tailsit_io::plot::transition_svg(
            &r,
            &format!(
                "{:?} transition ({}, weights {:?})",
                settings.direction,
                vehicle.hld(),
                settings.weights.0
            ),
        )
        .map_err(input)?;
        write_atomic(p, |w| std::io::Write::write_all(w, svg.as_bytes())).map_err(input)?;
        say!("wrote {}", p.display());
    }
    if !r.status.success() {
        return Err(solver(anyhow::anyhow!(
            "the SQP did not converge: {} (best iterate written)",
            r.status
        )));
    }
    Ok(())
}
