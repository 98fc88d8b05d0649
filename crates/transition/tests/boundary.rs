//! A transition whose start or end trim violates an angle-of-attack limit of Table 2
//! is refused before any SQP iteration, with the constraint and its margin named
//! (before, the SQP spent 457 iterations and 42 s on it and ended at its iteration
//! limit with the violation stuck at 0.12).
use tailsit_aero::HldConfig;
use tailsit_dynamics::{Dynamics, Vehicle};
use tailsit_transition::problem::TransitionError;
use tailsit_transition::{Direction, TransitionNlp, TransitionSettings};
use tailsit_trim::grid::trim_family;
use tailsit_trim::solver::TrimSettings;
use tailsit_trim::{ConstraintKind, Margins};

#[test]
fn an_infeasible_boundary_trim_is_refused_with_its_constraint() {
    let v = Vehicle::reference(HldConfig::Flaps).unwrap();
    // the flapped level trim at 16 m/s has its tail beyond the -15 deg limit
    // (the level trim the NLP starts from: the end of the level family)
    let p = *trim_family(&v, 16.0, 0.0, &TrimSettings::default())
        .last()
        .unwrap();
    assert!(p.converged());
    let tail = Margins::at(&v as &dyn Dynamics, &p).get(ConstraintKind::TailStall);
    assert!(tail < 0.0, "tail margin {tail}");
    for direction in [Direction::Inbound, Direction::Outbound] {
        let e = TransitionNlp::new(
            &v,
            TransitionSettings {
                direction,
                ..Default::default()
            },
        )
        .unwrap_err();
        match &e {
            TransitionError::InfeasibleBoundary {
                what,
                constraint,
                margin_deg,
            } => {
                assert_eq!(*constraint, "tail_stall");
                assert!(what.contains("16 m/s"), "{what}");
                assert!((margin_deg - tail).abs() < 1e-9, "{margin_deg} vs {tail}");
            }
            other => panic!("{other}"),
        }
        assert!(e.to_string().contains("tail_stall"), "{e}");
    }
    // at 15 m/s the same configuration starts
    let ok = TransitionNlp::new(
        &v,
        TransitionSettings {
            direction: Direction::Inbound,
            speed_m_s: 15.0,
            ..Default::default()
        },
    );
    assert!(ok.is_ok(), "{:?}", ok.err());
}

#[test]
fn bad_start_factors_are_refused_before_any_solve() {
    let v = Vehicle::reference(HldConfig::None).unwrap();
    let s = TransitionSettings {
        nodes: 8,
        ..Default::default()
    };
    for bad in [vec![], vec![0.0], vec![1.0, -0.5], vec![1.0, f64::NAN]] {
        let r = tailsit_transition::solve_transition_from(
            &v,
            s,
            tailsit_transition::SqpSettings::default(),
            &bad,
            &mut |_| panic!("no SQP iteration may run"),
            None,
        );
        assert!(
            matches!(&r, Err(TransitionError::Settings(m)) if m.contains("start factors")),
            "{bad:?}: {:?}",
            r.map(|r| r.status)
        );
    }
}
