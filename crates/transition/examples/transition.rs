//! Solves one transition and prints a summary:
//! `cargo run --release -p tailsit-transition --example transition -- outbound none fastest 40`
use tailsit_dynamics::Vehicle;
use tailsit_transition::*;
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a: Vec<String> = std::env::args().collect();
    let dir: Direction = a
        .get(1)
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or(Direction::Outbound);
    let hld = a.get(2).map(|s| s.parse()).transpose()?.unwrap_or_default();
    let w: Weights = a
        .get(3)
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or(Weights::FASTEST);
    let nodes: usize = a.get(4).map(|s| s.parse()).transpose()?.unwrap_or(40);
    // MODELS=paper|validated: the model set (default: the vehicle file's)
    let v = match std::env::var("MODELS") {
        Ok(m) => Vehicle::reference(hld)?.with_models(m.parse()?)?,
        Err(_) => Vehicle::reference(hld)?,
    };
    let tfg: f64 = a.get(5).map(|s| s.parse()).transpose()?.unwrap_or(5.0);
    let s = TransitionSettings {
        direction: dir,
        weights: w,
        nodes,
        t_f_guess_s: tfg,
        ..Default::default()
    };
    let sq = SqpSettings {
        // BFGS=1: partitioned BFGS only; GN=1: the objective's element Hessians
        hessian: if std::env::var("BFGS").is_ok() {
            sqp::HessianKind::Bfgs
        } else if std::env::var("GN").is_ok() {
            sqp::HessianKind::Objective
        } else {
            sqp::HessianKind::ExactElements
        },
        hessian_refresh: std::env::var("REFRESH")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(3),
        max_iter: std::env::var("MAXIT")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(300),
        max_time_s: 600.0,
        // TR=r: the initial trust radius
        trust_radius: std::env::var("TR")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(1.0),
        // DAMP=d: the control rates damped by d in every solve (`SqpSettings::damping`)
        damping: std::env::var("DAMP")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(0.0),
        // RESTORE=k: at most k feasibility-restoration iterations (`SqpSettings::restoration_max_iter`)
        restoration_max_iter: std::env::var("RESTORE")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(SqpSettings::default().restoration_max_iter),
        // STALL=k: `SqpSettings::stall_iterations`
        stall_iterations: std::env::var("STALL")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(SqpSettings::default().stall_iterations),
        // ACTIVE=k: `SqpSettings::active_set_tries`
        active_set_tries: std::env::var("ACTIVE")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(SqpSettings::default().active_set_tries),
        // QPREF=k: `SqpSettings::qp_refinement_below_kkt` Some(k)
        qp_refinement_below_kkt: std::env::var("QPREF")
            .ok()
            .and_then(|v| v.parse().ok())
            .or(SqpSettings::default().qp_refinement_below_kkt),
        // QPAS=k: `SqpSettings::qp_active_set_below_kkt` Some(k)
        qp_active_set_below_kkt: std::env::var("QPAS")
            .ok()
            .and_then(|v| v.parse().ok())
            .or(SqpSettings::default().qp_active_set_below_kkt),
        ..Default::default()
    };
    // STARTS=1: one start (default: solve::START_FACTORS, each on the solve's mesh;
    // COARSE and FINE below); STARTS=3: the three starts before them (1, 0.7, 1.6);
    // STARTS=4: those three and a clipped-Hessian start at factor 1 (STARTS=4s: a
    // shared-curvature start at 1.6); CLIP=1: every start clipped;
    // FACTOR=f: the one start's final-time factor; SHARED=1: every start with the
    // shared variables' curvature by the Schur complement
    let convexify = if std::env::var("CLIP").is_ok() {
        sqp::Convexify::Clip
    } else if std::env::var("SHARED").is_ok() {
        sqp::Convexify::Shared
    } else if std::env::var("ADAPTIVE").is_ok() {
        sqp::Convexify::Adaptive
    } else {
        sqp::Convexify::Mirror
    };
    // CLIP, SHARED, ADAPTIVE: every start's convexification (also the default solve's)
    let sq = SqpSettings { convexify, ..sq };
    let at = |t_f_factor: f64, convexify| Start {
        t_f_factor,
        convexify,
        active_set_tries: sq.active_set_tries,
    };
    let starts: Vec<Start> = match std::env::var("STARTS").as_deref() {
        Ok("1") => {
            let f = std::env::var("FACTOR").map_or(Ok(1.0), |v| v.parse())?;
            vec![at(f, convexify)]
        }
        Ok("3") => [1.0, 0.7, 1.6].iter().map(|&f| at(f, convexify)).collect(),
        Ok("4") => [1.0, 0.7, 1.6]
            .iter()
            .map(|&f| at(f, convexify))
            .chain([at(1.0, sqp::Convexify::Clip)])
            .collect(),
        // the three and a shared-curvature start at the long factor
        Ok("4s") => [1.0, 0.7, 1.6]
            .iter()
            .map(|&f| at(f, convexify))
            .chain([at(1.6, sqp::Convexify::Shared)])
            .collect(),
        // the five final-time factors of the coarse-to-fine rule at `solve::START_FACTORS`
        Ok("5") => [0.5, 0.7, 1.0, 1.4, 2.0]
            .iter()
            .map(|&f| at(f, convexify))
            .collect(),
        _ => solve::START_FACTORS
            .iter()
            .map(|&f| at(f, convexify))
            .collect(),
    };
    // X0=file: one solve from the scaled variables in `file` (whitespace-separated,
    // e.g. another solver's optimum from `tailsit.TransitionNlp`), with the settings above
    if let Ok(f) = std::env::var("X0") {
        let z: Vec<f64> = std::fs::read_to_string(&f)?
            .split_whitespace()
            .map(|t| t.parse())
            .collect::<Result<_, _>>()?;
        let nlp = TransitionNlp::new(&v, s)?.with_initial_guess(z)?;
        let r = Sqp::new(&nlp, sq).solve(&mut |i: &sqp::IterationInfo| {
            if std::env::var("V").is_ok() {
                println!(
                    "{:3} f {:.6} viol {:.2e} kkt {:.2e} step {:.3} {} {}",
                    i.iteration,
                    i.objective,
                    i.violation,
                    i.kkt,
                    i.step,
                    if i.elastic { "elastic" } else { "" },
                    i.most_violated
                )
            }
        });
        // the highest altitude above the start over the nodes (state 5 is h)
        let climb = (0..=nodes)
            .map(|k| nlp.node(&r.x, k)[5] - nlp.node(&r.x, 0)[5])
            .fold(f64::NEG_INFINITY, f64::max);
        println!(
            "from {f}: {:?} in {} iterations, J {:.5}, viol {:.1e}, kkt {:.1e}, t_f {:.3} s, max climb {climb:.3} m",
            r.status,
            r.iterations,
            r.objective,
            r.violation,
            r.kkt,
            nlp.t_f(&r.x)
        );
        return Ok(());
    }
    // REFINE_FROM=f: the start at factor f solved on solve::COARSE_NODES intervals, then
    // carried onto the solve's mesh (as the default solve's refinement) and solved there
    // with the fine mesh's Hessian (solve::FINE_HESSIAN; GN/BFGS/unset as above with
    // FINE_SAME=1), each iteration printed with its final time
    if let Ok(f) = std::env::var("REFINE_FROM") {
        let f: f64 = f.parse()?;
        // COARSE_SUB=k: the coarse mesh's RK4 sub-steps per interval
        let cs = TransitionSettings {
            nodes: solve::COARSE_NODES,
            t_f_guess_s: tfg * f,
            substeps: std::env::var("COARSE_SUB")
                .ok()
                .and_then(|v| v.parse().ok())
                .unwrap_or(s.substeps),
            ..s
        };
        let coarse = TransitionNlp::new(&v, cs)?;
        let rc = Sqp::new(&coarse, sq).solve(&mut |_| {});
        println!(
            "coarse from factor {f}: {:?} in {} iterations, J {:.5}, t_f {:.3} s",
            rc.status,
            rc.iterations,
            rc.objective,
            coarse.t_f(&rc.x)
        );
        let fs = TransitionSettings {
            nodes,
            substeps: s.substeps,
            ..cs
        };
        let fine = TransitionNlp::new(&v, fs)?;
        let warm = fine.resampled_guess(&coarse, &rc.x)?;
        let fine = fine.with_initial_guess(warm)?;
        let fsq = if std::env::var("FINE_SAME").is_ok() {
            sq
        } else {
            SqpSettings {
                hessian: solve::FINE_HESSIAN,
                ..sq
            }
        };
        // FINE_TR=r: the fine solve's initial trust radius
        let fsq = SqpSettings {
            trust_radius: std::env::var("FINE_TR")
                .ok()
                .and_then(|v| v.parse().ok())
                .unwrap_or(fsq.trust_radius),
            ..fsq
        };
        let z0 = fine.initial_guess().to_vec();
        let viol = |p: &TransitionNlp, z: &[f64]| {
            let (mut e, mut i) = (vec![0.0; p.m_eq()], vec![0.0; p.m_ineq()]);
            p.constraints(z, &mut e, &mut i);
            let k = (0..e.len()).max_by(|&a, &b| e[a].abs().total_cmp(&e[b].abs()));
            let ki = (0..i.len()).max_by(|&a, &b| (-i[a]).total_cmp(&-i[b]));
            let ineq = i.iter().fold(0.0f64, |m, v| m.max(-v));
            (
                k.map_or(0.0, |k| e[k].abs()),
                k.map(|k| p.constraint_name(k)),
                ineq,
                ki.map(|k| p.constraint_name(p.m_eq() + k)),
            )
        };
        println!(
            "coarse optimum: violation (largest equality, its row, largest inequality) {:?}",
            viol(&coarse, &rc.x)
        );
        println!(
            "resampled: J {:.5}, t_f {:.3} s, violation {:?} of {} equalities",
            fine.objective(&z0),
            fine.t_f(&z0),
            viol(&fine, &z0),
            fine.m_eq()
        );
        let r = Sqp::new(&fine, fsq).solve(&mut print_iteration);
        println!(
            "refined: {:?} in {} iterations, J {:.5}, t_f {:.3} s",
            r.status,
            r.iterations,
            r.objective,
            fine.t_f(&r.x)
        );
        return Ok(());
    }
    let t0 = std::time::Instant::now();
    // COARSE=n: the starts on n intervals, the best refined (default: the solve's own
    // mesh, except STARTS=5: 24, as in the coarse-to-fine rules at
    // `solve::START_FACTORS`); FINE=1: the factor-1 start on the solve's mesh beside the
    // refinement. Without STARTS, COARSE and FINE: the library's default solve
    let coarse: usize = match std::env::var("COARSE") {
        Ok(n) => n.parse()?,
        Err(_) if std::env::var("STARTS").as_deref() == Ok("5") => solve::COARSE_NODES,
        Err(_) => nodes,
    };
    let default = ["STARTS", "COARSE", "FINE"]
        .iter()
        .all(|k| std::env::var(k).is_err());
    let mut observe = |i: &sqp::IterationInfo| {
        if std::env::var("V").is_ok() {
            print_iteration(i)
        }
    };
    // FINE_EXACT=1: the default solve with the mirrored exact element Hessians on the
    // fine mesh too (the default before session 22; see `solve::FINE_HESSIAN`)
    let r = if default && std::env::var("FINE_EXACT").is_ok() {
        solve::solve_transition_coarse_to_fine(
            &v,
            s,
            sq,
            &starts,
            solve::COARSE_NODES,
            &starts[..1],
            sq.hessian,
            &mut observe,
            None,
        )?
    } else if default {
        solve::solve_transition_from(&v, s, sq, &solve::START_FACTORS, &mut observe, None)?
    } else {
        solve::solve_transition_coarse_to_fine(
            &v,
            s,
            sq,
            &starts,
            coarse,
            &if std::env::var("FINE").is_ok() {
                vec![at(1.0, convexify)]
            } else {
                vec![]
            },
            sq.hessian,
            &mut observe,
            None,
        )?
    };
    println!("wall {:.2} s", t0.elapsed().as_secs_f64());
    // XOUT=file: the result's scaled variables, whitespace-separated (for X0)
    if let Ok(f) = std::env::var("XOUT") {
        let txt: Vec<String> = r.x.iter().map(|v| format!("{v:e}")).collect();
        std::fs::write(f, txt.join("\n"))?;
    }
    for o in &r.starts {
        println!(
            "  start {}: {:?} J {:.6} ({} it)",
            o.name, o.status, o.objective, o.iterations
        );
    }
    println!("{:?} in {} iterations, {:.3} s (QP {:.3} s, evals {:.3} s of which Hessians {:.3} s); t_f {:.3} s, J {:.5}, viol {:.1e}, kkt {:.1e}", r.status, r.iterations, r.time_s, r.qp_time_s, r.eval_time_s, r.hessian_time_s, r.t_f_s, r.objective, r.violation, r.kkt);
    println!(
        "max dH {:.3} m, max climb {:.3} m, min climb rate {:.3} m/s, mean throttle {:.2} V",
        r.max_altitude_change_m(),
        r.max_climb_m(),
        r.min_climb_rate_m_s(),
        r.mean_throttle_v()
    );
    for n in r.nodes.iter().step_by((nodes / 10).max(1)) {
        println!("t {:6.3} V {:6.2} theta {:6.1} H {:6.2} X {:6.2} de {:6.1} thr {:5.2} a_im {:6.1} a_t {:6.1}", n.time_s, n.state.airspeed_m_s(), n.state.theta_rad().to_degrees(), n.state.h_m(), n.state.x_m(), n.control.elevator_rad().to_degrees(), n.control.throttle_v(), n.diag.alpha_wing_immersed_rad.to_degrees(), n.diag.alpha_tail_rad.to_degrees());
    }
    println!(
        "replay end difference: {:.2e}",
        solve::replay_end_difference(&v, &r, 10)?
    );
    Ok(())
}

/// One SQP iteration, a line.
fn print_iteration(i: &sqp::IterationInfo) {
    println!(
        "{:3} f {:.6} viol {:.2e} kkt {:.2e} step {:.3} {}",
        i.iteration,
        i.objective,
        i.violation,
        i.kkt,
        i.step,
        if i.elastic { "elastic" } else { "" }
    )
}
