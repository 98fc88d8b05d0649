//! The re-timed local search by hand (the exploration behind `solve::RETIME_ROUNDS`):
//! the best of the ten coarse starts at 24 nodes, re-timed by each of
//! `solve::RETIME_MOVES` and solved again, for up to `ROUNDS` (default 4) rounds,
//! every solve printed.
//!
//! `cargo run --release -p tailsit-transition --example retime_probe -- inbound slats flat`
//! (`OBJECTIVE=1`: the re-timed solves with [`solve::FINE_HESSIAN`]'s objective
//! Hessians; `NODES=n X0=file`: instead, from the solution in `file` on `n` intervals, as
//! `examples/transition.rs` writes it with `XOUT`)
use tailsit_dynamics::Vehicle;
use tailsit_transition::*;
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let a: Vec<String> = std::env::args().collect();
    let dir: Direction = a.get(1).map_or(Ok(Direction::Inbound), |s| s.parse())?;
    let hld = a.get(2).map_or(Ok(Default::default()), |s| s.parse())?;
    let w: Weights = a.get(3).map_or(Ok(Weights::FLAT), |s| s.parse())?;
    let rounds: usize = std::env::var("ROUNDS").map_or(Ok(4), |v| v.parse())?;
    let v = Vehicle::reference(hld)?;
    let nodes: usize = std::env::var("NODES").map_or(Ok(solve::COARSE_NODES), |v| v.parse())?;
    let base = TransitionSettings {
        direction: dir,
        weights: w,
        nodes,
        ..Default::default()
    };
    // `OBJECTIVE=1`: the re-timed solves with the objective's Hessians (the fine mesh's)
    let sq = SqpSettings {
        hessian: if std::env::var("OBJECTIVE").is_ok() {
            sqp::HessianKind::Objective
        } else {
            SqpSettings::default().hessian
        },
        ..SqpSettings::default()
    };
    let usable =
        |r: &sqp::SqpResult| matches!(r.status, SqpStatus::Optimal | SqpStatus::Acceptable);
    let mut best: Option<(f64, Vec<f64>)> = None;
    let given = std::env::var("X0").ok();
    if let Some(f) = &given {
        let z: Vec<f64> = std::fs::read_to_string(f)?
            .split_whitespace()
            .map(|t| t.parse())
            .collect::<Result<_, _>>()?;
        let nlp = TransitionNlp::new(&v, base)?;
        best = Some((nlp::Nlp::objective(&nlp, &z), z));
    }
    for tries in [0, solve::COARSE_ACTIVE_SET_TRIES] {
        if given.is_some() {
            break;
        }
        for f in solve::START_FACTORS {
            let st = TransitionSettings {
                t_f_guess_s: base.t_f_guess_s * f,
                ..base
            };
            let nlp = TransitionNlp::new(&v, st)?;
            let sqs = SqpSettings {
                active_set_tries: tries,
                ..sq
            };
            let r = Sqp::new(&nlp, sqs).solve(&mut |_| {});
            println!("start {f} tries {tries}: {:?} {:.6}", r.status, r.objective);
            if usable(&r) && best.as_ref().is_none_or(|b| r.objective < b.0) {
                best = Some((r.objective, r.x.clone()));
            }
        }
    }
    let (mut j0, mut z) = best.ok_or("no usable start")?;
    let nlp = TransitionNlp::new(&v, base)?;
    for round in 0..rounds {
        println!("round {round}: best {j0:.6}, t_f {:.4} s", nlp.t_f(&z));
        let mut next: Option<(f64, Vec<f64>)> = None;
        for (m, k) in solve::RETIME_MOVES {
            let Some(g) = m.guess(&nlp, &z, k) else {
                continue;
            };
            let p = nlp.clone().with_initial_guess(g)?;
            let r = Sqp::new(&p, sq).solve(&mut |_| {});
            println!(
                "  {} ({k}): {:?} {:.6} ({} iterations, {:.2} s)",
                m.name(),
                r.status,
                r.objective,
                r.iterations,
                r.time_s
            );
            if usable(&r)
                && r.objective < j0 * (1.0 - 1e-6)
                && next.as_ref().is_none_or(|b| r.objective < b.0)
            {
                next = Some((r.objective, r.x.clone()));
            }
        }
        match next {
            Some((j, x)) => (j0, z) = (j, x),
            None => break,
        }
    }
    println!("final {j0:.6}");
    Ok(())
}
