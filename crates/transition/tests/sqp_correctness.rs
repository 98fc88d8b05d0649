//! Defects of the SQP's optimality test, each with the problem that showed it.
use tailsit_transition::nlp::Nlp;
use tailsit_transition::{Sqp, SqpSettings, SqpStatus};

/// `min -x` with `x <= 1000`: the optimum is the bound. With element Lagrangians the
/// SQP's Hessian of this linear problem is the small positive floor, so every QP step
/// runs to the trust region's edge with a multiplier that equals the gradient.
struct Ray;

impl Nlp for Ray {
    fn n(&self) -> usize {
        1
    }
    fn m_eq(&self) -> usize {
        0
    }
    fn m_ineq(&self) -> usize {
        0
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![f64::NEG_INFINITY], vec![1000.0])
    }
    fn initial_guess(&self) -> Vec<f64> {
        vec![0.0]
    }
    fn objective(&self, x: &[f64]) -> f64 {
        -x[0]
    }
    fn gradient(&self, _: &[f64], g: &mut [f64]) {
        g[0] = -1.0;
    }
    fn constraints(&self, _: &[f64], _: &mut [f64], _: &mut [f64]) {}
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        vec![]
    }
    fn jacobian_values(&self, _: &[f64], _: &mut [f64]) {}
    fn element_lagrangian(&self, x: &[f64], _: usize, _: &[f64], _: &[f64]) -> Option<f64> {
        Some(-x[0])
    }
}

#[test]
fn a_trust_region_multiplier_does_not_make_a_point_optimal() {
    // the defect: the trust-region row's multiplier became the bound multiplier and
    // cancelled the gradient, so the solve reported `optimal` at x = 0.01
    let r = Sqp::new(
        &Ray,
        SqpSettings {
            trust_radius: 0.01,
            ..Default::default()
        },
    )
    .solve(&mut |_| {});
    assert_eq!(r.status, SqpStatus::Optimal, "{:?} at {:?}", r.status, r.x);
    assert!(
        (r.x[0] - 1000.0).abs() < 1e-9,
        "stopped at {} (not the bound)",
        r.x[0]
    );
}

/// The flat flaps+slats inbound from the 3.5 s start on the earlier reconstruction (the
/// reference with its CG 0.030 m further aft, the paper's gear drag `C_Dg` = 0.01 and
/// the synthetic 11x7 propeller, before the design rules of data/vehicles/README.md
/// placed the CG and the drag and before the measured propeller): at its fifth
/// iteration the QP is inconsistent, and the elastic QP with a penalty above the grown
/// multipliers (2.4e10) was reported dual infeasible by Clarabel, which ended the solve
/// as `qp_failure` (objective 73.2). The elastic QP is now retried at the penalty's
/// floor. (On the current reference that start needs no elastic QP.) Since the tables'
/// Lindenburg post-stall region the same vehicle and start take a longer elastic path
/// (134 elastic QPs in 168 iterations) and end in a line-search failure at objective
/// 16.74: the start is a hard one, and the test asserts what it is for, that no elastic
/// QP ends the solve (before the fix it ended at the fifth iteration); its convergence was
/// measured on the flat-plate tables (`optimal`). Measured in session 26 on this vehicle:
/// 4 elastic QPs, the 300-iteration limit at objective 23.06.
#[test]
fn an_elastic_qp_with_a_huge_penalty_does_not_end_the_solve() {
    use tailsit_aero::HldConfig;
    use tailsit_dynamics::spec::GearSpec;
    use tailsit_dynamics::Vehicle;
    use tailsit_transition::{Direction, TransitionSettings, Weights};
    let reference = Vehicle::reference(HldConfig::FlapsSlats).unwrap();
    let mut spec = reference.spec.clone();
    spec.move_cg_forward(-0.030);
    spec.gear = GearSpec::coefficient(0.01);
    spec.propulsion.blade = "../propellers/ts11x7.csv".into();
    let v = Vehicle::build(spec, &reference.source).unwrap();
    let s = TransitionSettings {
        direction: Direction::Inbound,
        weights: Weights::FLAT,
        t_f_guess_s: 3.5,
        ..Default::default()
    };
    let mut elastic = 0;
    let r = tailsit_transition::solve_transition_from(
        &v,
        s,
        SqpSettings::default(),
        &[1.0],
        &mut |i| elastic += usize::from(i.elastic),
        None,
    )
    .unwrap();
    println!(
        "{}: objective {:.6} in {} iterations ({elastic} elastic)",
        r.status.name(),
        r.objective,
        r.iterations
    );
    assert!(elastic >= 1, "the elastic QP was needed");
    assert!(
        !matches!(r.status, SqpStatus::QpFailure(_)),
        "an elastic QP ended the solve: {}",
        r.status
    );
    assert!(
        r.iterations > 5,
        "the solve stopped where the elastic QP used to end it: {} iterations",
        r.iterations
    );
}

/// The rates' damping (`SqpSettings::damping`, the default solve's last fallback) is a
/// proximal term on the steps: it changes the SQP's path, not the optimum it converges
/// to. On a small transition both solves end optimal at the same point; the damped
/// variables are the control rates only.
#[test]
fn damping_the_rates_moves_the_path_but_not_the_optimum() {
    use tailsit_aero::HldConfig;
    use tailsit_dynamics::Vehicle;
    use tailsit_transition::{TransitionNlp, TransitionSettings};
    let v = Vehicle::reference(HldConfig::None).unwrap();
    let nlp = TransitionNlp::new(
        &v,
        TransitionSettings {
            nodes: 10,
            ..Default::default()
        },
    )
    .unwrap();
    // the rates: the two last of each interval's eleven variables (y_k, r_k)
    let damped = nlp.damped_variables();
    assert_eq!(damped.len(), 2 * 10);
    assert!(damped.iter().all(|&i| i % 11 >= 9 && i < 11 * 10));
    let plain = Sqp::new(&nlp, SqpSettings::default()).solve(&mut |_| {});
    let with = Sqp::new(
        &nlp,
        SqpSettings {
            damping: 0.01,
            ..Default::default()
        },
    )
    .solve(&mut |_| {});
    assert_eq!(plain.status, SqpStatus::Optimal, "{:?}", plain.status);
    assert_eq!(with.status, SqpStatus::Optimal, "{:?}", with.status);
    assert_ne!(plain.iterations, 0);
    // a different path (the damped QPs take other steps) ...
    assert!(plain.x != with.x || plain.iterations != with.iterations);
    // ... to the same optimum
    let rel = (plain.objective - with.objective).abs() / plain.objective.abs();
    assert!(rel < 1e-6, "{} against {}", plain.objective, with.objective);
    let dx = plain
        .x
        .iter()
        .zip(&with.x)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(dx < 1e-3, "largest difference of a scaled variable {dx}");
}

/// Settings a solve cannot use are refused with the field named, before any work
/// (here a NaN damping, which would otherwise be silently no damping, and a zero trust
/// radius); the defaults pass.
#[test]
fn unusable_sqp_settings_are_refused_with_the_field_named() {
    use tailsit_aero::HldConfig;
    use tailsit_dynamics::Vehicle;
    use tailsit_transition::problem::TransitionError;
    use tailsit_transition::{solve_transition, TransitionSettings};
    assert_eq!(SqpSettings::default().validate(), Ok(()));
    let v = Vehicle::reference(HldConfig::None).unwrap();
    for (bad, field) in [
        (
            SqpSettings {
                damping: f64::NAN,
                ..Default::default()
            },
            "damping",
        ),
        (
            SqpSettings {
                trust_radius: 0.0,
                ..Default::default()
            },
            "trust_radius",
        ),
        (
            SqpSettings {
                max_iter: 0,
                ..Default::default()
            },
            "max_iter",
        ),
    ] {
        match solve_transition(&v, TransitionSettings::default(), bad, &mut |_| {}) {
            Err(TransitionError::Settings(m)) => assert!(m.contains(field), "{m}"),
            other => panic!("{field}: expected a settings error, got {other:?}"),
        }
    }
}

/// The feasibility-restoration phase (`SqpSettings::restoration_max_iter`): the start
/// that showed the need. The slats flat inbound on 24 intervals from a 7 s guess (one
/// of the default multi-start's coarse starts) ends in a line-search failure without
/// the phase (the filter rejects every point along the step and the one elastic step);
/// with it the solve leaves the blocked region by restoration iterations and ends
/// optimal.
#[test]
fn the_restoration_phase_carries_a_blocked_solve_to_an_optimum() {
    use tailsit_aero::HldConfig;
    use tailsit_dynamics::Vehicle;
    use tailsit_transition::{Direction, TransitionNlp, TransitionSettings, Weights};
    let v = Vehicle::reference(HldConfig::Slats).unwrap();
    let nlp = TransitionNlp::new(
        &v,
        TransitionSettings {
            direction: Direction::Inbound,
            weights: Weights::FLAT,
            nodes: 24,
            t_f_guess_s: 7.0,
            ..Default::default()
        },
    )
    .unwrap();
    let solve = |restoration_max_iter| {
        let mut elastic = 0;
        let r = Sqp::new(
            &nlp,
            SqpSettings {
                restoration_max_iter,
                ..Default::default()
            },
        )
        .solve(&mut |i| elastic += usize::from(i.elastic));
        println!(
            "restoration {restoration_max_iter}: {} in {} iterations ({elastic} elastic), J {:.6}, violation {:.1e}, KKT {:.1e}",
            r.status.name(),
            r.iterations,
            r.objective,
            r.violation,
            r.kkt
        );
        (r, elastic)
    };
    let (without, _) = solve(0);
    assert_eq!(
        without.status,
        SqpStatus::LineSearchFailure,
        "the case no longer needs the phase"
    );
    let (with, elastic) = solve(50);
    assert_eq!(with.status, SqpStatus::Optimal, "{:?}", with.status);
    assert!(with.violation <= 1e-6 && with.kkt <= 1e-6);
    assert!(elastic >= 1, "no restoration iteration was taken");
    // the failed solve stopped far from feasibility; the optimum is feasible
    assert!(without.violation > 1e-3, "{}", without.violation);
}

/// A 24-interval inbound of the `validated` model set (the default multi-start's coarse
/// mesh) from the trim-family guess at `t_f_guess_s`.
fn validated_inbound(
    weights: tailsit_transition::Weights,
    t_f_guess_s: f64,
) -> tailsit_transition::TransitionNlp {
    use tailsit_aero::HldConfig;
    use tailsit_dynamics::Vehicle;
    use tailsit_transition::{Direction, TransitionNlp, TransitionSettings};
    let v = Vehicle::reference(HldConfig::None)
        .unwrap()
        .with_models(tailsit_dynamics::spec::ModelSet::Validated)
        .unwrap();
    TransitionNlp::new(
        &v,
        TransitionSettings {
            direction: Direction::Inbound,
            weights,
            nodes: 24,
            t_f_guess_s,
            ..Default::default()
        },
    )
    .unwrap()
}

/// `nlp` solved with the stall limit `stall_iterations` and at most `max_iter`
/// iterations: the result and each iteration's (elastic, violation).
fn solve_traced(
    nlp: &tailsit_transition::TransitionNlp,
    stall_iterations: usize,
    max_iter: usize,
) -> (tailsit_transition::sqp::SqpResult, Vec<(bool, f64)>) {
    let mut trace = vec![];
    let r = Sqp::new(
        nlp,
        SqpSettings {
            stall_iterations,
            max_iter,
            ..Default::default()
        },
    )
    .solve(&mut |i| trace.push((i.elastic, i.violation)));
    println!(
        "stall limit {stall_iterations}: {} in {} iterations, J {:.6}, violation {:.2e}, longest elastic run {}",
        r.status.name(),
        r.iterations,
        r.objective,
        r.violation,
        longest_elastic_run(&trace)
    );
    (r, trace)
}

fn longest_elastic_run(trace: &[(bool, f64)]) -> usize {
    trace
        .iter()
        .fold((0, 0), |(run, best), t| {
            let run = if t.0 { run + 1 } else { 0 };
            (run, best.max(run))
        })
        .1
}

/// The stall limit (`SqpSettings::stall_iterations`), on the start that showed the
/// need: the `validated` fastest inbound from a 10 s guess (the default multi-start's
/// longest coarse start) takes the elastic QP's step at nearly every iteration without
/// reducing the violation. With the limit it ends `stalled` after the limit's elastic
/// iterations with the violation fallen by less than `STALL_DECREASE` over them;
/// without it the solve runs on to the iteration limit no nearer feasibility.
#[test]
fn the_stall_limit_ends_an_elastic_solve_that_goes_nowhere() {
    use tailsit_transition::sqp::STALL_DECREASE;
    let nlp = validated_inbound(tailsit_transition::Weights::FASTEST, 10.0);
    let (with, trace) = solve_traced(&nlp, 20, 300);
    assert_eq!(with.status, SqpStatus::Stalled);
    assert!(with.iterations < 150, "{} iterations", with.iterations);
    assert_eq!(trace.len(), with.iterations);
    let n = trace.len();
    assert!(
        trace[n - 20..].iter().all(|t| t.0),
        "the last 20 not all elastic"
    );
    let before = trace[n - 21].1;
    assert!(
        with.violation >= (1.0 - STALL_DECREASE) * before && with.violation > 1e-2,
        "violation {} after 20 elastic iterations from {before}",
        with.violation
    );
    // without the limit, 150 more iterations do not bring it near feasibility
    let (without, _) = solve_traced(&nlp, 0, with.iterations + 150);
    assert_eq!(without.status, SqpStatus::IterationLimit);
    assert!(
        without.violation > 0.5 * with.violation,
        "{} against {}",
        without.violation,
        with.violation
    );
}

/// The stall limit does not cut an elastic run that makes progress: the `validated`
/// clean flat inbound from a 10 s guess takes the elastic step for more than 20
/// iterations in a row on its way to the optimum, reducing the violation, and reaches
/// the same optimum by the same path with the limit as without.
#[test]
fn the_stall_limit_leaves_a_progressing_elastic_run_alone() {
    let nlp = validated_inbound(tailsit_transition::Weights::FLAT, 10.0);
    let (without, trace) = solve_traced(&nlp, 0, 300);
    assert_eq!(without.status, SqpStatus::Optimal);
    assert!(
        longest_elastic_run(&trace) > 20,
        "the case no longer exercises the limit"
    );
    let (with, trace_with) = solve_traced(&nlp, 20, 300);
    assert_eq!(with.status, SqpStatus::Optimal);
    assert_eq!(with.iterations, without.iterations);
    assert_eq!(with.objective.to_bits(), without.objective.to_bits());
    assert_eq!(trace_with.len(), trace.len());
}
