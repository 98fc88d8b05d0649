//! A final-point KKT check of the paper's fastest transitions, independent of the
//! SQP's own measure and multipliers: at the reported optimum the active set is read
//! off the constraints and bounds, the multipliers are the least-squares solution of
//! `grad f = J_eq' lambda + J_act' mu + z` (SVD), and the check asserts that they make
//! the Lagrangian stationary to the solver's tolerance, that every active inequality's
//! multiplier has the sign of a `g >= 0` constraint, and every active bound's the sign
//! of its side; the same check rejects each case's initial guess. 24 nodes keep the
//! dense SVD small (the structure is the same at 80).
use nalgebra::{DMatrix, DVector};
use tailsit_aero::HldConfig;
use tailsit_dynamics::Vehicle;
use tailsit_transition::nlp::Nlp;
use tailsit_transition::problem::TransitionNlp;
use tailsit_transition::{solve_transition, Direction, SqpSettings, TransitionSettings, Weights};

struct Kkt {
    stationarity: f64,
    worst_sign: f64,
    active_ineq: usize,
    active_bounds: usize,
    violation: f64,
}

fn independent_kkt(nlp: &TransitionNlp, x: &[f64], active_tol: f64) -> Kkt {
    let (n, me, mi) = (nlp.n(), nlp.m_eq(), nlp.m_ineq());
    let mut grad = vec![0.0; n];
    nlp.gradient(x, &mut grad);
    let (mut eq, mut ineq) = (vec![0.0; me], vec![0.0; mi]);
    nlp.constraints(x, &mut eq, &mut ineq);
    let violation = eq
        .iter()
        .map(|c| c.abs())
        .chain(ineq.iter().map(|g| (-g).max(0.0)))
        .fold(0.0, f64::max);
    let structure = nlp.jacobian_structure();
    let mut vals = vec![0.0; structure.len()];
    nlp.jacobian_values(x, &mut vals);
    let (lo, hi) = nlp.bounds();
    // active rows: every equality, inequalities at zero, bounds reached
    let act_ineq: Vec<usize> = (0..mi).filter(|&i| ineq[i] <= active_tol).collect();
    let act_lo: Vec<usize> = (0..n)
        .filter(|&k| lo[k].is_finite() && x[k] - lo[k] <= active_tol * lo[k].abs().max(1.0))
        .collect();
    let act_hi: Vec<usize> = (0..n)
        .filter(|&k| hi[k].is_finite() && hi[k] - x[k] <= active_tol * hi[k].abs().max(1.0))
        .collect();
    let cols = me + act_ineq.len() + act_lo.len() + act_hi.len();
    let mut a = DMatrix::<f64>::zeros(n, cols);
    let ineq_col: std::collections::HashMap<usize, usize> = act_ineq
        .iter()
        .enumerate()
        .map(|(c, &r)| (me + r, me + c))
        .collect();
    for (&(r, k), v) in structure.iter().zip(&vals) {
        if r < me {
            a[(k, r)] += v;
        } else if let Some(&c) = ineq_col.get(&r) {
            a[(k, c)] += v;
        }
    }
    let b0 = me + act_ineq.len();
    for (c, &k) in act_lo.iter().enumerate() {
        a[(k, b0 + c)] = 1.0;
    }
    for (c, &k) in act_hi.iter().enumerate() {
        a[(k, b0 + act_lo.len() + c)] = 1.0;
    }
    // grad f = A y: L = f - lambda' c - mu' g - z' x, mu >= 0, z >= 0 at a lower bound,
    // z <= 0 at an upper one
    let g = DVector::from_vec(grad.clone());
    let svd = a.clone().svd(true, true);
    let y = svd.solve(&g, 1e-12).expect("SVD solve");
    let r = &g - &a * &y;
    let scale = grad.iter().map(|v| v.abs()).fold(1.0, f64::max);
    let mut worst_sign: f64 = 0.0;
    let ymax = y.amax().max(1.0);
    for c in me..b0 + act_lo.len() {
        worst_sign = worst_sign.max(-y[c] / ymax); // mu, z_lower >= 0
    }
    for c in b0 + act_lo.len()..cols {
        worst_sign = worst_sign.max(y[c] / ymax); // z_upper <= 0
    }
    Kkt {
        stationarity: r.amax() / scale,
        worst_sign,
        active_ineq: act_ineq.len(),
        active_bounds: act_lo.len() + act_hi.len(),
        violation,
    }
}

fn check(hld: HldConfig, direction: Direction, weights: Weights) {
    let v = Vehicle::reference(hld).unwrap();
    let settings = TransitionSettings {
        direction,
        weights,
        nodes: 24,
        ..Default::default()
    };
    let sqp = SqpSettings::default();
    let r = solve_transition(&v, settings, sqp, &mut |_| {}).unwrap();
    assert!(r.status.success(), "{:?}", r.status);
    let nlp = TransitionNlp::new(&v, settings).unwrap();
    // the check tells: the initial guess (feasible or not) is far from stationary
    let k0 = independent_kkt(&nlp, &nlp.initial_guess(), 10.0 * sqp.tol);
    assert!(
        k0.stationarity > 1e3 * sqp.tol || k0.violation > 1e3 * sqp.tol_constraint,
        "the check passes the initial guess: {:e} {:e}",
        k0.stationarity,
        k0.violation
    );
    // a bound or inequality counts as active within 10 x the solver's tolerance: an SQP
    // stopped at tol leaves an active bound up to (complementarity / multiplier) from
    // it (the clean fastest inbound at 24 nodes: a bound 5e-6 away with a multiplier
    // of the right sign; with 1e-6 it was left out and stationarity read 3.8e-6)
    let k = independent_kkt(&nlp, &r.x, 10.0 * sqp.tol);
    println!(
        "{hld} {direction:?} {weights:?}, 24 nodes: solver kkt {:.1e}; independent: stationarity {:.1e}, worst multiplier sign {:.1e}, violation {:.1e}, {} active inequalities, {} active bounds",
        r.kkt, k.stationarity, k.worst_sign, k.violation, k.active_ineq, k.active_bounds
    );
    assert!(
        k.violation <= sqp.tol_constraint,
        "violation {:e}",
        k.violation
    );
    assert!(
        k.stationarity <= sqp.tol,
        "stationarity {:e}",
        k.stationarity
    );
    assert!(
        k.worst_sign <= sqp.tol,
        "a multiplier of the wrong sign: {:e}",
        k.worst_sign
    );
}

#[test]
fn outbound_fastest_is_a_kkt_point_by_an_independent_check() {
    check(HldConfig::None, Direction::Outbound, Weights::FASTEST);
}

#[test]
fn inbound_fastest_is_a_kkt_point_by_an_independent_check() {
    check(HldConfig::None, Direction::Inbound, Weights::FASTEST);
}

/// The flat inbounds of Fig. 6 (with flaps alone there is none: its start violates
/// the pitch limit of Table 2).
#[test]
fn flat_inbounds_are_kkt_points_by_an_independent_check() {
    for hld in [HldConfig::None, HldConfig::Slats, HldConfig::FlapsSlats] {
        check(hld, Direction::Inbound, Weights::FLAT);
    }
}
