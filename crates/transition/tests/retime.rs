//! The re-timed local search of the multi-start (`solve::RETIME_ROUNDS`): the re-timed
//! warm starts (`TransitionNlp::retimed_guess`, `solve::RetimeMove`) and that the
//! search runs beside the default solve's own solves, which stay as they are.
use tailsit_aero::HldConfig;
use tailsit_dynamics::Vehicle;
use tailsit_transition::solve::{RetimeMove, RETIME_MOVES};
use tailsit_transition::{
    Direction, Sqp, SqpSettings, SqpStatus, TransitionNlp, TransitionSettings, Weights,
};

/// The clean flat inbound on `nodes` intervals and its optimum from the 5 s guess.
fn solved(nodes: usize) -> (TransitionNlp, Vec<f64>) {
    let v = Vehicle::reference(HldConfig::None).unwrap();
    let nlp = TransitionNlp::new(
        &v,
        TransitionSettings {
            direction: Direction::Inbound,
            weights: Weights::FLAT,
            nodes,
            ..Default::default()
        },
    )
    .unwrap();
    let r = Sqp::new(&nlp, SqpSettings::default()).solve(&mut |_| {});
    assert_eq!(r.status, SqpStatus::Optimal, "{:?}", r.status);
    (nlp, r.x)
}

#[test]
fn a_retiming_by_the_identity_gives_the_solution_back() {
    // at an optimum the nodes are a trajectory of the shooting intervals (continuity to
    // the SQP's 1e-6), so the solution read off at its own node times is itself
    let (nlp, z) = solved(12);
    let g = nlp.retimed_guess(&z, nlp.t_f(&z), |t| t).unwrap();
    assert_eq!(g.len(), z.len());
    for (k, (a, b)) in g.iter().zip(&z).enumerate() {
        assert!((a - b).abs() <= 1e-5, "variable {k}: {a} against {b}");
    }
}

#[test]
fn each_move_holds_the_trims_where_it_should_and_sets_its_final_time() {
    let (nlp, z) = solved(12);
    let n = 12;
    let tf = nlp.t_f(&z);
    let h = tf / n as f64;
    let (start, last) = (nlp.node(&z, 0), nlp.node(&z, n));
    let close = |a: &[f64; 9], b: &[f64; 9]| {
        a.iter()
            .zip(b)
            .all(|(x, y)| (x - y).abs() <= 1e-9 * y.abs().max(1.0))
    };
    for (m, k) in RETIME_MOVES {
        let g = m.guess(&nlp, &z, k).unwrap();
        let d = k as f64 * h;
        let tf_new = match m {
            RetimeMove::Prepend | RetimeMove::Append => tf + d,
            RetimeMove::DropStart | RetimeMove::DropEnd => tf - d,
        };
        assert!((nlp.t_f(&g) - tf_new).abs() <= 1e-12 * tf, "{m:?} {k}");
        // node 0 is always the start trim, the last node the final trim but where the
        // first intervals are dropped (the solution's own time `t_f - d` ... `t_f`)
        assert!(close(&nlp.node(&g, 0), &start), "{m:?} {k}");
        let hn = tf_new / n as f64;
        for j in 0..=n {
            let t = j as f64 * hn;
            let y = nlp.node(&g, j);
            match m {
                // before `d` the start trim is held
                RetimeMove::Prepend if t < d => assert!(close(&y, &start), "{m:?} {k} node {j}"),
                // after the old final time the final trim is held
                RetimeMove::Append if t >= tf => assert!(close(&y, &last), "{m:?} {k} node {j}"),
                RetimeMove::DropEnd if j == n => assert!(close(&y, &last), "{m:?} {k} node {j}"),
                _ => {}
            }
        }
        if m != RetimeMove::DropStart {
            assert!(close(&nlp.node(&g, n), &last), "{m:?} {k}: the final trim");
        }
        // a warm start the SQP accepts
        assert!(nlp.clone().with_initial_guess(g).is_ok());
    }
    // a move longer than the transition is refused rather than given a negative time
    assert!(RetimeMove::DropEnd.guess(&nlp, &z, n).is_none());
}

#[test]
fn a_retiming_refuses_a_wrong_size_or_a_final_time_that_is_not_positive() {
    let v = Vehicle::reference(HldConfig::None).unwrap();
    let nlp = TransitionNlp::new(
        &v,
        TransitionSettings {
            nodes: 6,
            ..Default::default()
        },
    )
    .unwrap();
    let z = tailsit_transition::nlp::Nlp::initial_guess(&nlp);
    assert!(nlp.retimed_guess(&z, 1.0, |t| t).is_ok());
    assert!(nlp.retimed_guess(&z[1..], 1.0, |t| t).is_err());
    let mut bad = z.clone();
    bad[3] = f64::NAN;
    assert!(nlp.retimed_guess(&bad, 1.0, |t| t).is_err());
    for tf in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(nlp.retimed_guess(&z, tf, |t| t).is_err(), "{tf}");
    }
}

#[test]
fn the_search_runs_beside_the_default_solves_and_never_reports_worse() {
    // the clean flat inbound on 30 intervals: its coarse best on 24 (5.474411 in
    // session 32) is lowered by the search (4.243985), so the re-timed best is refined
    // on the 30 intervals as one more solve; every solve of the default without the
    // search is there, the same bit for bit
    let v = Vehicle::reference(HldConfig::None).unwrap();
    let s = TransitionSettings {
        direction: Direction::Inbound,
        weights: Weights::FLAT,
        nodes: 30,
        ..Default::default()
    };
    let solve = |rounds: usize| {
        tailsit_transition::solve_transition_from(
            &v,
            s,
            SqpSettings {
                retime_rounds: rounds,
                ..Default::default()
            },
            &tailsit_transition::solve::START_FACTORS,
            &mut |_| {},
            None,
        )
        .unwrap()
    };
    let (plain, searched) = (
        solve(0),
        solve(tailsit_transition::solve::RETIME_ROUNDS.max(1)),
    );
    assert!(!plain.starts.iter().any(|o| o.name.contains("re-timed")));
    for o in &plain.starts {
        assert!(
            searched.starts.iter().any(|p| p == o),
            "{o:?} is missing from the searched solve's outcomes"
        );
    }
    let n = tailsit_transition::solve::default_starts(
        &tailsit_transition::solve::START_FACTORS,
        &SqpSettings::default(),
    )
    .len();
    assert_eq!(searched.starts[..n], plain.starts[..n]);
    let coarse_best = plain.starts[..n]
        .iter()
        .filter(|o| o.status.success())
        .map(|o| o.objective)
        .fold(f64::INFINITY, f64::min);
    let retimed: Vec<_> = searched
        .starts
        .iter()
        .filter(|o| {
            // the coarse re-timed solves (not their refinement, nor the re-timed solves
            // on the 30 intervals)
            o.name.contains("re-timed: ")
                && !o.name.starts_with("refined")
                && !o.name.contains("re-timed at")
        })
        .collect();
    assert!(!retimed.is_empty());
    // a chain of moves is named as one list (`..., re-timed: a; b`)
    for o in &retimed {
        assert_eq!(o.name.matches("re-timed").count(), 1, "{}", o.name);
    }
    println!(
        "the last coarse re-timed solve: {}",
        retimed.last().unwrap().name
    );
    let retimed_best = retimed
        .iter()
        .filter(|o| o.status.success())
        .map(|o| o.objective)
        .fold(f64::INFINITY, f64::min);
    println!(
        "coarse best {coarse_best:.6}, re-timed best {retimed_best:.6}; at 30 nodes {:.6} without the search, {:.6} with it",
        plain.objective, searched.objective
    );
    assert!(
        retimed_best < coarse_best,
        "the search found nothing lower here"
    );
    // its best is refined as one more solve after the chain's (the last but the
    // re-timed ones on the solve's mesh, `solve::FINE_RETIME_ROUNDS`), and the result
    // is the best of all
    let fine: Vec<_> = searched
        .starts
        .iter()
        .filter(|o| o.name.starts_with("refined at 30 nodes from"))
        .collect();
    let on_fine_mesh = |o: &&tailsit_transition::StartOutcome| o.name.contains("re-timed at 30");
    let refined = fine.iter().rfind(|o| !on_fine_mesh(o)).unwrap();
    assert!(refined.name.contains(", re-timed: "), "{}", refined.name);
    assert!(searched.status.success());
    assert!(searched.objective <= plain.objective);
    let best = searched
        .starts
        .iter()
        .filter(|o| o.status.success() && o.name.contains("30 nodes"))
        .map(|o| o.objective)
        .fold(f64::INFINITY, f64::min);
    assert_eq!(searched.objective, best);
}

#[test]
fn the_search_on_the_solve_s_mesh_re_times_the_best_fine_solve() {
    // the search on the solve's own mesh (`solve::FINE_RETIME_ROUNDS` rounds of
    // `solve::FINE_RETIME_MOVES`): the paper's flaps+slats flat inbound on 40 intervals,
    // where it follows the best fine solve, each re-timed solve named after it, and the
    // result is the best of all
    let v = Vehicle::reference(HldConfig::FlapsSlats).unwrap();
    let s = TransitionSettings {
        direction: Direction::Inbound,
        weights: Weights::FLAT,
        nodes: 40,
        ..Default::default()
    };
    let r =
        tailsit_transition::solve_transition(&v, s, SqpSettings::default(), &mut |_| {}).unwrap();
    assert!(r.status.success(), "{:?}", r.status);
    let on_fine: Vec<_> = r
        .starts
        .iter()
        .enumerate()
        .filter(|(_, o)| o.name.contains("re-timed at 40 nodes: "))
        .collect();
    let moves = tailsit_transition::solve::FINE_RETIME_MOVES.len();
    let rounds = tailsit_transition::solve::FINE_RETIME_ROUNDS;
    assert!(
        on_fine.len() >= moves.min(rounds * moves) && on_fine.len() <= rounds * moves,
        "{} re-timed solves on the solve's mesh",
        on_fine.len()
    );
    if rounds == 0 {
        return;
    }
    // they come last, from the best of the fine solves before them
    let first = on_fine[0].0;
    assert_eq!(on_fine.last().unwrap().0, r.starts.len() - 1);
    assert_eq!(on_fine.len(), r.starts.len() - first);
    let before = r.starts[..first]
        .iter()
        .filter(|o| o.name.starts_with("refined at 40") || o.name.contains(", 40 nodes"))
        .filter(|o| o.status.success())
        .min_by(|a, b| a.objective.total_cmp(&b.objective))
        .unwrap();
    for (_, o) in &on_fine[..moves] {
        assert!(
            o.name
                .starts_with(&format!("{}, re-timed at 40 nodes: ", before.name)),
            "{} does not follow {}",
            o.name,
            before.name
        );
    }
    let best = r
        .starts
        .iter()
        .filter(|o| o.status.success() && (o.name.contains("40 nodes")))
        .map(|o| o.objective)
        .fold(f64::INFINITY, f64::min);
    assert_eq!(r.objective, best);
    assert!(r.objective <= before.objective);
    println!(
        "best fine solve {:.6}, after the search {:.6}",
        before.objective, r.objective
    );
}
