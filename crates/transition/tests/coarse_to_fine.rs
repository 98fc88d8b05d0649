//! The multi-start solve on a coarse mesh and its refinement (the rule at
//! `solve::START_FACTORS`): the resampled warm start, what a refined solve reports,
//! and that a solve no finer than the coarse mesh is the plain multi-start.
use tailsit_aero::HldConfig;
use tailsit_dynamics::Vehicle;
use tailsit_transition::nlp::Nlp;
use tailsit_transition::{
    problem::TransitionError, solve::COARSE_NODES, Direction, SqpSettings, TransitionNlp,
    TransitionSettings, Weights,
};

/// The default SQP settings without the multi-start's re-timed local search
/// (`solve::RETIME_ROUNDS`): these tests are about the coarse starts, the refinement and
/// its fallbacks; the search has its own tests (`tests/retime.rs`).
fn no_search() -> SqpSettings {
    SqpSettings {
        retime_rounds: 0,
        ..Default::default()
    }
}

fn nlp(direction: Direction, nodes: usize, t_f_guess_s: f64) -> TransitionNlp {
    let v = Vehicle::reference(HldConfig::None).unwrap();
    TransitionNlp::new(
        &v,
        TransitionSettings {
            direction,
            nodes,
            t_f_guess_s,
            ..Default::default()
        },
    )
    .unwrap()
}

#[test]
fn resampling_onto_the_same_mesh_gives_the_solution_back() {
    let a = nlp(Direction::Inbound, 12, 4.0);
    let b = nlp(Direction::Inbound, 12, 7.0);
    // any vector of the right size: the guess of another final time
    let z = a.initial_guess();
    let r = b.resampled_guess(&a, &z).unwrap();
    assert_eq!(r.len(), z.len());
    for (k, (x, y)) in r.iter().zip(&z).enumerate() {
        assert!(
            (x - y).abs() <= 1e-12 * y.abs().max(1.0),
            "variable {k}: {x} against {y}"
        );
    }
}

#[test]
fn a_resampled_guess_follows_the_coarse_trajectory_and_keeps_its_controls_and_final_time() {
    let coarse = nlp(Direction::Outbound, 6, 3.0);
    let fine = nlp(Direction::Outbound, 15, 9.0);
    let z = coarse.initial_guess();
    let w = fine.resampled_guess(&coarse, &z).unwrap();
    assert_eq!(w.len(), fine.initial_guess().len());
    assert!((fine.t_f(&w) - coarse.t_f(&z)).abs() < 1e-12);
    // the first node is the start trim
    assert_eq!(fine.node(&w, 0), fine.node(&fine.initial_guess(), 0));
    let tf = coarse.t_f(&z);
    let coarse_at = |t: f64| {
        // the coarse piecewise-linear node values at time t
        let s = t / tf * 6.0;
        let j = (s.floor() as usize).min(5);
        let (a, b) = (coarse.node(&z, j), coarse.node(&z, j + 1));
        let f = s - j as f64;
        std::array::from_fn::<f64, 9, _>(|i| a[i] + f * (b[i] - a[i]))
    };
    // the fine nodes at the coarse nodes' times (every 2.5 fine intervals: fine 5, 10, 15
    // are coarse 2, 4, 6) carry the coarse values themselves
    for (k, j) in [(5, 2), (10, 4), (15, 6)] {
        let (y, c) = (fine.node(&w, k), coarse.node(&z, j));
        for i in 0..9 {
            assert!(
                (y[i] - c[i]).abs() < 1e-12 * c[i].abs().max(1.0),
                "fine node {k} against coarse node {j}, value {i}"
            );
        }
    }
    let h = tf / 15.0;
    let hc = tf / 6.0;
    let (mut lin_apart, mut new_apart) = (0.0f64, 0.0f64);
    for k in 1..=15 {
        let (y, c) = (fine.node(&w, k), coarse_at(k as f64 * h));
        // the controls are the coarse piecewise-linear ones
        for i in 7..9 {
            assert!(
                (y[i] - c[i]).abs() < 1e-9 * c[i].abs().max(1.0),
                "node {k}, control {}",
                i - 7
            );
        }
        // the states are the coarse shooting trajectory's at the node's time: compared
        // with an independent, finer integration from the coarse node before it (64 short
        // intervals of RK4 sub-steps each), the guess lies within the RK4 error of its two
        // sub-steps, more than ten times closer than the coarse nodes' linear
        // interpolation (the guess's interval defects and the unstable hover bend the
        // trajectory between nodes)
        let s = k as f64 * h / hc;
        let j = (s.floor() as usize).min(5);
        let tau = (s - j as f64) * hc;
        let mut x = coarse.node(&z, j);
        for _ in 0..64 {
            x = coarse.shoot(&x, &coarse.rates(&z, j), tau / 64.0);
        }
        if k == 15 {
            x = coarse.node(&z, 6);
        }
        for i in 0..7 {
            new_apart = new_apart.max((y[i] - x[i]).abs() / x[i].abs().max(1.0));
            lin_apart = lin_apart.max((c[i] - x[i]).abs() / x[i].abs().max(1.0));
        }
        // the rates carry each interval's control change: the controls stay piecewise
        // linear through the nodes
        if k < 15 {
            let (r, y1) = (fine.rates(&w, k), fine.node(&w, k + 1));
            for j in 0..2 {
                let step = y[7 + j] + r[j] * h;
                assert!((step - y1[7 + j]).abs() < 1e-9, "interval {k}, control {j}");
            }
        }
    }
    println!("largest state difference from the finely integrated trajectory: guess {new_apart:.3e}, linear {lin_apart:.3e}");
    assert!(
        new_apart < 0.1 * lin_apart,
        "guess {new_apart:.2e} against linear {lin_apart:.2e}"
    );
}

#[test]
fn resampling_refuses_another_problem_or_a_wrong_size() {
    let a = nlp(Direction::Inbound, 8, 5.0);
    let b = nlp(Direction::Outbound, 16, 5.0);
    let z = a.initial_guess();
    assert!(matches!(
        b.resampled_guess(&a, &z),
        Err(TransitionError::Settings(_))
    ));
    let c = nlp(Direction::Inbound, 16, 5.0);
    assert!(
        matches!(c.resampled_guess(&a, &z[1..]), Err(TransitionError::Settings(m)) if m.contains("values"))
    );
    let mut bad = z.clone();
    bad[3] = f64::NAN;
    assert!(c.resampled_guess(&a, &bad).is_err());
    let v = Vehicle::reference(HldConfig::None).unwrap();
    let flat = TransitionNlp::new(
        &v,
        TransitionSettings {
            direction: Direction::Inbound,
            weights: Weights::FLAT,
            nodes: 16,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(flat.resampled_guess(&a, &z).is_err());
}

/// The starts at `factors` with the default (mirrored) convexification.
fn mirror_starts(factors: &[f64]) -> Vec<tailsit_transition::Start> {
    factors
        .iter()
        .map(|&t_f_factor| tailsit_transition::Start {
            t_f_factor,
            convexify: tailsit_transition::sqp::Convexify::Mirror,
            active_set_tries: 0,
        })
        .collect()
}

fn outbound_fastest(
    nodes: usize,
    factors: &[f64],
    coarse_nodes: usize,
) -> tailsit_transition::TransitionResult {
    let v = Vehicle::reference(HldConfig::None).unwrap();
    let s = TransitionSettings {
        nodes,
        ..Default::default()
    };
    let starts = mirror_starts(factors);
    tailsit_transition::solve_transition_coarse_to_fine(
        &v,
        s,
        no_search(),
        &starts,
        coarse_nodes,
        &[],
        SqpSettings::default().hessian,
        &mut |_| {},
        None,
    )
    .unwrap()
}

#[test]
fn a_finer_solve_refines_the_best_coarse_start_on_its_own_mesh() {
    let nodes = COARSE_NODES + 6;
    let r = outbound_fastest(nodes, &[0.7, 1.4], COARSE_NODES);
    assert!(r.status.success(), "{:?}", r.status);
    assert_eq!(r.nodes.len(), nodes + 1);
    // two coarse starts and the refinement
    assert_eq!(r.starts.len(), 3, "{:?}", r.starts);
    for o in &r.starts[..2] {
        assert!(
            o.name.ends_with(&format!("{COARSE_NODES} nodes")),
            "{}",
            o.name
        );
    }
    let last = &r.starts[2];
    assert!(
        last.name
            .starts_with(&format!("refined at {nodes} nodes from trim family")),
        "{}",
        last.name
    );
    assert_eq!(last.objective, r.objective);
    // the reported iterations are every solve's
    assert_eq!(
        r.iterations,
        r.starts.iter().map(|o| o.iterations).sum::<usize>()
    );
    // the refined optimum is a KKT point of the fine NLP; its final time is the coarse
    // optimum's to within the discretisation (the fastest outbound's t_f moves 0.9 % from
    // 80 to 160 nodes)
    assert!(
        r.kkt <= 1e-6 && r.violation <= 1e-6,
        "kkt {} violation {}",
        r.kkt,
        r.violation
    );
    let best = r.starts[..2]
        .iter()
        .min_by(|a, b| a.objective.total_cmp(&b.objective))
        .unwrap();
    assert!(
        (r.t_f_s - best.t_f_s).abs() < 0.1 * best.t_f_s,
        "{} against {}",
        r.t_f_s,
        best.t_f_s
    );
}

#[test]
fn at_or_below_the_coarse_mesh_the_starts_are_the_plain_multi_start() {
    // nothing is refined: the same result as the starts solved on the solve's own mesh
    let plain = {
        let v = Vehicle::reference(HldConfig::None).unwrap();
        let s = TransitionSettings {
            nodes: 12,
            ..Default::default()
        };
        tailsit_transition::solve_transition_from(
            &v,
            s,
            no_search(),
            &[0.7, 1.0, 1.4],
            &mut |_| {},
            None,
        )
        .unwrap()
    };
    // the default solve's starts (with the copies of `solve::COARSE_ACTIVE_SET_TRIES`)
    let starts = tailsit_transition::solve::default_starts(&[0.7, 1.0, 1.4], &no_search());
    for coarse in [12, 24] {
        let v = Vehicle::reference(HldConfig::None).unwrap();
        let s = TransitionSettings {
            nodes: 12,
            ..Default::default()
        };
        let r = tailsit_transition::solve_transition_coarse_to_fine(
            &v,
            s,
            no_search(),
            &starts,
            coarse,
            &starts[..1],
            tailsit_transition::solve::FINE_HESSIAN,
            &mut |_| {},
            None,
        )
        .unwrap();
        assert_eq!(r.starts, plain.starts);
        assert_eq!(r.x, plain.x);
    }
    assert_eq!(plain.starts.len(), starts.len());
    assert!(
        plain.starts.iter().all(|o| !o.name.contains("nodes")),
        "{:?}",
        plain.starts
    );
}

#[test]
fn the_fine_mesh_takes_its_own_hessian_and_the_default_takes_the_objectives() {
    use tailsit_transition::sqp::HessianKind;
    let v = Vehicle::reference(HldConfig::None).unwrap();
    let nodes = COARSE_NODES + 6;
    let s = TransitionSettings {
        nodes,
        ..Default::default()
    };
    let factors = [0.7, 1.4];
    // the default solve's starts (with the copies of `solve::COARSE_ACTIVE_SET_TRIES`)
    let starts = tailsit_transition::solve::default_starts(&factors, &no_search());
    let n = starts.len();
    let with = |fine_hessian| {
        tailsit_transition::solve_transition_coarse_to_fine(
            &v,
            s,
            no_search(),
            &starts,
            COARSE_NODES,
            &starts[..1],
            fine_hessian,
            &mut |_| {},
            None,
        )
        .unwrap()
    };
    let default =
        tailsit_transition::solve_transition_from(&v, s, no_search(), &factors, &mut |_| {}, None)
            .unwrap();
    let (objective, exact) = (
        with(tailsit_transition::solve::FINE_HESSIAN),
        with(HessianKind::ExactElements),
    );
    assert_eq!(
        tailsit_transition::solve::FINE_HESSIAN,
        HessianKind::Objective
    );
    // the default solve is the coarse-to-fine one with the objective's Hessians on the
    // fine mesh, bit for bit
    assert_eq!(default.x, objective.x);
    assert_eq!(default.starts, objective.starts);
    // the coarse starts are the same whatever the fine mesh's Hessian; the fine solves
    // (the refinement and the 0.7 start) reach the same optimum by either
    assert_eq!(objective.starts.len(), n + 2);
    assert_eq!(objective.starts[..n], exact.starts[..n]);
    for (a, b) in objective.starts[n..].iter().zip(&exact.starts[n..]) {
        assert!(a.status.success() && b.status.success(), "{a:?} {b:?}");
        assert!(
            (a.objective - b.objective).abs() <= 1e-6 * b.objective,
            "{}: {} against {}",
            a.name,
            a.objective,
            b.objective
        );
    }
    assert!(objective.kkt <= 1e-6 && objective.violation <= 1e-6);
    // the fine solves' paths differ (measured: 30 and 22 SQP iterations with the
    // objective's Hessians against 14 and 29), so the default's bits name its Hessian
    let its = |r: &tailsit_transition::TransitionResult| -> Vec<usize> {
        r.starts[2..].iter().map(|o| o.iterations).collect()
    };
    assert_ne!(its(&objective), its(&exact));
}

/// The default multi-start's coarse starts and fallback chain without a fine start
/// (`fine_starts` empty: the refinement alone on the solve's mesh, then the fallbacks
/// after the first, `solve::FINE_START_FIRST_FALLBACK`, which solves the fine starts).
fn chain_without_fine_starts(
    v: &Vehicle,
    s: TransitionSettings,
    sqp: SqpSettings,
) -> tailsit_transition::TransitionResult {
    tailsit_transition::solve_transition_coarse_to_fine(
        v,
        s,
        sqp,
        &mirror_starts(&tailsit_transition::solve::START_FACTORS),
        COARSE_NODES,
        &[],
        tailsit_transition::solve::FINE_HESSIAN,
        &mut |_| {},
        None,
    )
    .unwrap()
}

/// The flaps-and-slats fastest outbound on 30 nodes, 80 SQP iterations at most: the
/// case where the objective's Hessians find no usable point on the fine mesh.
fn flaps_slats_outbound_30() -> (Vehicle, TransitionSettings, SqpSettings) {
    let v = Vehicle::reference(HldConfig::FlapsSlats).unwrap();
    let s = TransitionSettings {
        nodes: 30,
        ..Default::default()
    };
    let sqp = SqpSettings {
        max_iter: 80,
        ..no_search()
    };
    (v, s, sqp)
}

#[test]
fn where_the_objectives_hessians_find_no_usable_point_the_fine_start_is_solved_exactly() {
    // the first fallback (`solve::FINE_START_FIRST_FALLBACK`, session 29). Measured: the
    // refinement with the objective's Hessians ends at a line-search failure (J 2.18136),
    // the 5 s start on the 30 nodes at the iteration limit, and that start solved with the
    // exact element Hessians is optimal (J 2.11124, 43 iterations), below the exact
    // refinement's acceptable 2.14223 (the next fallback, below)
    let (v, s, sqp) = flaps_slats_outbound_30();
    let r = tailsit_transition::solve_transition_from(
        &v,
        s,
        sqp,
        &tailsit_transition::solve::START_FACTORS,
        &mut |_| {},
        None,
    )
    .unwrap();
    let n =
        tailsit_transition::solve::default_starts(&tailsit_transition::solve::START_FACTORS, &sqp)
            .len();
    let fine = &r.starts[n..];
    assert_eq!(fine.len(), 3, "{fine:?}");
    assert!(fine[..2].iter().all(|o| !o.status.success()), "{fine:?}");
    assert_eq!(
        fine[2].name,
        "trim family, t_f 5 s, 30 nodes, exact element Hessian"
    );
    assert_eq!(fine[2].status, tailsit_transition::SqpStatus::Optimal);
    assert_eq!(r.objective, fine[2].objective);
    assert!(
        r.kkt <= 1e-6 && r.violation <= 1e-6,
        "{} {}",
        r.kkt,
        r.violation
    );
    // lower than where the chain without the fine start ends
    let without = chain_without_fine_starts(&v, s, sqp);
    assert!(
        r.objective < without.objective,
        "{} against {}",
        r.objective,
        without.objective
    );
}

#[test]
fn where_the_objectives_hessians_find_no_usable_point_the_refinement_is_solved_again_exactly() {
    // the same case with no fine start (measured before session 27: with the objective's
    // Hessians the refinement ended at a line-search failure; refined again with the
    // exact element Hessians it was optimal)
    let (v, s, sqp) = flaps_slats_outbound_30();
    let r = chain_without_fine_starts(&v, s, sqp);
    // Measured with the network trained on the operating slab and cut at the inflow
    // ratio 0.3 (session 28; in session 27 the exact refinement too ended at the
    // iteration limit and the next fallback, the best start's own guess, was optimal):
    // the refinement with the objective's Hessians ends at a line-search failure
    // (J 2.18136), and the refinement solved again with the exact element Hessians is
    // acceptable (J 2.14223 at its 80 iterations): the chain is tried in its order and
    // the result is its first usable end.
    let n = tailsit_transition::solve::START_FACTORS.len();
    let fine = &r.starts[n..];
    assert_eq!(fine.len(), 2, "{fine:?}");
    assert!(!fine[0].status.success(), "{fine:?}");
    assert!(
        fine[1].name.ends_with(", exact element Hessian")
            && fine[1].name.starts_with("refined at 30 nodes"),
        "{}",
        fine[1].name
    );
    assert!(fine[1].status.success(), "{:?}", fine[1].status);
    assert_eq!(r.objective, fine[1].objective);
    // acceptable: within the SQP's acceptable tolerances (measured KKT 3.6e-5,
    // violation 1.3e-5)
    let tol = SqpSettings::default().tol_acceptable;
    assert!(
        r.kkt <= tol && r.violation <= tol,
        "{} {}",
        r.kkt,
        r.violation
    );
}

/// The largest equality violation of `z` in `p` (scaled, as the SQP sees it).
fn largest_defect(p: &TransitionNlp, z: &[f64]) -> f64 {
    let (mut e, mut i) = (vec![0.0; p.m_eq()], vec![0.0; p.m_ineq()]);
    p.constraints(z, &mut e, &mut i);
    e.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

#[test]
fn a_resampled_coarse_solution_is_nearly_a_trajectory_of_the_fine_mesh() {
    // a coarse optimum carried onto a finer mesh: along its own shooting trajectory its
    // defects there are the coarse mesh's integration error, well below those of the
    // nodes' linear interpolation (the rule at `TransitionNlp::resampled_guess`: measured
    // 3.4..9.5 x lower on the five paper cases at 24 -> 80 nodes)
    let coarse = nlp(Direction::Outbound, 12, 5.0);
    let r = tailsit_transition::Sqp::new(&coarse, SqpSettings::default()).solve(&mut |_| {});
    assert!(r.status.success(), "{:?}", r.status);
    assert!(largest_defect(&coarse, &r.x) < 1e-6);
    let fine = nlp(Direction::Outbound, 40, 5.0);
    let w = fine.resampled_guess(&coarse, &r.x).unwrap();
    // the linear interpolation of the coarse nodes' states, with the same controls, rates
    // and final time (the variables are the node values over their scales, which
    // `node` of a vector of ones gives)
    let sy = fine.node(&vec![1.0; w.len()], 0);
    let mut lin = w.clone();
    for k in 1..40 {
        let s = k as f64 * 12.0 / 40.0;
        let j = s.floor() as usize;
        let (a, b) = (coarse.node(&r.x, j), coarse.node(&r.x, j + 1));
        for i in 0..7 {
            lin[k * 11 + i] = (a[i] + (s - j as f64) * (b[i] - a[i])) / sy[i];
        }
    }
    let (d_new, d_lin) = (largest_defect(&fine, &w), largest_defect(&fine, &lin));
    println!(
        "largest defect on 40 intervals: along the trajectory {d_new:.3e}, linear {d_lin:.3e}"
    );
    assert!(
        d_new < 0.3 * d_lin,
        "along the trajectory {d_new:.3e} against linear {d_lin:.3e}"
    );
}

#[test]
fn a_resampled_guess_stays_finite_where_the_coarse_trajectory_does_not() {
    // a coarse vector whose node 2 holds a huge pitch rate: integrating from it overflows,
    // and the nodes after it in that interval fall back to the linear interpolation
    let coarse = nlp(Direction::Outbound, 6, 3.0);
    let fine = nlp(Direction::Outbound, 15, 3.0);
    let mut z = coarse.initial_guess();
    let sy = coarse.node(&vec![1.0; z.len()], 0);
    z[2 * 11 + 3] = 1e300 / sy[3];
    let w = fine.resampled_guess(&coarse, &z).unwrap();
    assert!(w.iter().all(|v| v.is_finite()));
    assert!(fine.clone().with_initial_guess(w.clone()).is_ok());
    // fine node 6 lies 0.4 of the way through coarse interval 2
    let (a, b) = (coarse.node(&z, 2), coarse.node(&z, 3));
    let y = fine.node(&w, 6);
    for i in 0..7 {
        let lin = a[i] + 0.4 * (b[i] - a[i]);
        assert!(
            (y[i] - lin).abs() <= 1e-9 * lin.abs().max(1.0),
            "state {i}: {} against {lin}",
            y[i]
        );
    }
}

#[test]
fn where_every_fallback_fails_the_next_coarse_optimum_is_refined() {
    // the validated set's flaps-and-slats flat inbound at 80 nodes (measured in session
    // 28, the rule at the fallback in `solve_transition_from`): the refinement of the
    // best coarse optimum (3.5 s start, J 2.89672), the 5 s start on the fine mesh, the
    // exact refinement, the best start's own guess and its damped solves all end at a
    // line-search failure; the refinement of the next coarse optimum (the 5 s start's, of
    // the same objective) is optimal (J 1.91489, t_f 12.64 s). Since session 29 the
    // default solve ends earlier there (the 5 s start solved with the exact element
    // Hessians is optimal, J 1.89295: `solve::FINE_START_FIRST_FALLBACK`), so the chain
    // is run here without the fine start, which reaches the same last fallback. And
    // with Clarabel's iterative refinement in every QP, as measured then: since session
    // 36 the fine solves refine only from the KKT measure 1e-4 on
    // (`solve::FINE_QP_REFINEMENT_BELOW_KKT`), and on their other paths the refinement
    // of the 3.5 s coarse optimum ends usable, so the chain stops before this fallback
    let v = Vehicle::reference(HldConfig::FlapsSlats)
        .unwrap()
        .with_models(tailsit_dynamics::spec::ModelSet::Validated)
        .unwrap();
    let s = TransitionSettings {
        direction: Direction::Inbound,
        weights: Weights::FLAT,
        ..Default::default()
    };
    let always_refined = SqpSettings {
        qp_refinement_below_kkt: Some(f64::INFINITY),
        ..no_search()
    };
    let r = chain_without_fine_starts(&v, s, always_refined);
    let n = tailsit_transition::solve::START_FACTORS.len();
    let fine = &r.starts[n..];
    let last = fine.last().unwrap();
    assert!(
        fine[..fine.len() - 1].iter().all(|o| !o.status.success()),
        "{fine:?}"
    );
    assert_eq!(
        last.name,
        "refined at 80 nodes from trim family, t_f 5 s, 24 nodes"
    );
    assert!(last.status.success(), "{:?}", last.status);
    assert_eq!(r.objective, last.objective);
    assert!(
        r.kkt <= 1e-6 && r.violation <= 1e-6,
        "{} {}",
        r.kkt,
        r.violation
    );
}
