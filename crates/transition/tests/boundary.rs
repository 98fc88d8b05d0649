//! A transition whose start or end trim violates a limit of Table 2 that the NLP
//! imposes (an angle-of-attack path constraint, or the pitch, elevator or throttle
//! bound) is refused before any SQP iteration, with the constraint and its margin
//! named (before, the SQP spent 457 iterations and 42 s on a tail-stalled start and
//! 3 x 60 s on a start at -16 deg pitch, each ending with the violation stuck at 0.11).
use tailsit_aero::HldConfig;
use tailsit_dynamics::{Dynamics, Vehicle};
use tailsit_transition::problem::TransitionError;
use tailsit_transition::{Direction, TransitionNlp, TransitionSettings};
use tailsit_trim::grid::trim_family;
use tailsit_trim::solver::TrimSettings;
use tailsit_trim::{ConstraintKind, Margins};

#[test]
fn an_infeasible_boundary_trim_is_refused_with_its_constraint() {
    // the flapped level trims: at speed the flapped wing flies at a negative angle of
    // attack, the pitch falls below Table 2's -10 deg and, faster still, the tail
    // reaches its limit; the NLP must refuse each such start with the first limit it
    // violates (in the NLP's order) and its margin, and accept the others
    let v = Vehicle::reference(HldConfig::Flaps).unwrap();
    let order = tailsit_transition::problem::BOUNDARY_LIMITS;
    // the limits the NLP imposes (path constraints and variable bounds) are all checked
    for k in [
        ConstraintKind::Pitch,
        ConstraintKind::Elevator,
        ConstraintKind::MinThrottle,
    ] {
        assert!(order.contains(&k), "{k:?}");
    }
    let mut seen = std::collections::BTreeSet::new();
    for speed in [10.0, 12.0, 14.0, 16.0, 18.0, 20.0] {
        // the level trim the NLP starts from: the end of the level family
        let p = *trim_family(&v, speed, 0.0, &TrimSettings::default())
            .last()
            .unwrap();
        if !p.converged() {
            continue;
        }
        let m = Margins::at(&v as &dyn Dynamics, &p);
        let expected = order.iter().find(|k| m.get(**k) < 0.0);
        for direction in [Direction::Inbound, Direction::Outbound] {
            let r = TransitionNlp::new(
                &v,
                TransitionSettings {
                    direction,
                    speed_m_s: speed,
                    ..Default::default()
                },
            );
            println!(
                "flaps, level at {speed} m/s, pitch {:.2} deg, tail {:.2} deg: {:?}",
                p.state.theta_rad().to_degrees(),
                p.diag.alpha_tail_rad.to_degrees(),
                r.as_ref().err().map(|e| e.to_string())
            );
            match (expected, r) {
                (None, Ok(_)) => {
                    seen.insert("accepted");
                }
                (Some(k), Err(e)) => {
                    match &e {
                        TransitionError::InfeasibleBoundary {
                            what,
                            constraint,
                            margin,
                            unit,
                        } => {
                            assert_eq!(*constraint, k.name());
                            assert_eq!(*unit, if k.unit() == "v" { "V" } else { "deg" });
                            assert!(what.contains(&format!("{speed} m/s")), "{what}");
                            assert!(
                                (margin - m.get(*k)).abs() < 1e-9,
                                "{margin} vs {}",
                                m.get(*k)
                            );
                        }
                        other => panic!("{other}"),
                    }
                    assert!(e.to_string().contains(k.name()), "{e}");
                    seen.insert(k.name());
                }
                (x, r) => panic!("{speed} m/s: expected {x:?}, got {:?}", r.err()),
            }
        }
    }
    // the pitch bound (a variable bound, not a path constraint) is among the refusals,
    // and some start is accepted
    assert!(
        seen.contains("pitch") && seen.contains("accepted"),
        "{seen:?}"
    );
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

#[test]
fn the_first_start_is_solved_at_its_own_factor() {
    // one start at factor 0.7 is the solve from 0.7 x the guess (the first factor was
    // once ignored: a single start always ran from the guess itself)
    let v = Vehicle::reference(HldConfig::None).unwrap();
    let at = |t_f_guess_s: f64, factor: f64| {
        let s = TransitionSettings {
            direction: Direction::Inbound,
            nodes: 12,
            t_f_guess_s,
            ..Default::default()
        };
        tailsit_transition::solve_transition_from(
            &v,
            s,
            tailsit_transition::SqpSettings::default(),
            &[factor],
            &mut |_| {},
            None,
        )
        .unwrap()
    };
    let (scaled, direct, unscaled) = (at(5.0, 0.7), at(3.5, 1.0), at(5.0, 1.0));
    assert_eq!(scaled.objective, direct.objective);
    assert_eq!(scaled.iterations, direct.iterations);
    assert_ne!(
        (scaled.iterations, scaled.objective),
        (unscaled.iterations, unscaled.objective),
        "the two guesses give the same solve: the test cannot tell them apart"
    );
}

/// The clean fastest transition at 24 nodes from the 5 s guess, one mirrored start and
/// one with `other`'s convexification, both reported.
fn mirrored_and(
    direction: Direction,
    other: tailsit_transition::sqp::Convexify,
) -> tailsit_transition::TransitionResult {
    use tailsit_transition::sqp::Convexify;
    let v = Vehicle::reference(HldConfig::None).unwrap();
    let s = TransitionSettings {
        direction,
        nodes: 24,
        ..Default::default()
    };
    let starts = [Convexify::Mirror, other].map(|convexify| tailsit_transition::Start {
        t_f_factor: 1.0,
        convexify,
        active_set_tries: 0,
    });
    // the two starts alone (no re-timed local search: the starts' own paths are tested)
    let r = tailsit_transition::solve_transition_starts(
        &v,
        s,
        tailsit_transition::SqpSettings {
            retime_rounds: 0,
            ..Default::default()
        },
        &starts,
        &mut |_| {},
        None,
    )
    .unwrap();
    assert_eq!(r.starts.len(), 2);
    assert!(r.starts.iter().all(|o| o.status.success()));
    r
}

#[test]
fn a_clipped_start_takes_its_own_path_and_is_reported_by_name() {
    // the clean fastest inbound at 24 nodes from the 5 s guess: the clipped start takes a
    // path of its own to another optimum (measured, issue 15: mirrored 2.449585, clipped
    // 2.504219 with the initial trust radius 1; with 10, clipped 2.449585 against
    // mirrored 2.496592, and 2.455251 against 2.467829 with the flat-plate post-stall
    // tables); both starts are reported and the best is returned
    let r = mirrored_and(Direction::Inbound, tailsit_transition::sqp::Convexify::Clip);
    assert!(
        r.starts[1].name.ends_with("clipped Hessian"),
        "{}",
        r.starts[1].name
    );
    let (mirror, clip) = (r.starts[0].objective, r.starts[1].objective);
    println!(
        "mirrored {mirror:.6} ({} it), clipped {clip:.6} ({} it)",
        r.starts[0].iterations, r.starts[1].iterations
    );
    assert!(
        (clip - mirror).abs() > 1e-4 * mirror,
        "clipped {clip} and mirrored {mirror}: the same optimum"
    );
    assert_eq!(r.objective, clip.min(mirror));
}

#[test]
fn an_adaptive_mirror_start_takes_its_own_path_to_the_same_outbound_optimum() {
    // the clean fastest outbound at 24 nodes from the 5 s guess: the adaptive scale of
    // the negative curvature changes the path (the iterations) but not the optimum
    let r = mirrored_and(
        Direction::Outbound,
        tailsit_transition::sqp::Convexify::Adaptive,
    );
    assert!(
        r.starts[1].name.ends_with("adaptive mirror"),
        "{}",
        r.starts[1].name
    );
    let (m, a) = (&r.starts[0], &r.starts[1]);
    println!(
        "mirrored {:.6} ({} it), adaptive {:.6} ({} it)",
        m.objective, m.iterations, a.objective, a.iterations
    );
    assert!((a.objective - m.objective).abs() <= 1e-6 * m.objective);
    assert_ne!(
        a.iterations, m.iterations,
        "the same path: the option does nothing"
    );
}
