//! The trust-region QP that omits the trust-region rows of unbounded variables gives
//! the same step as the QP with a box row for every variable, whether the trust region
//! binds there or not.
use tailsit_transition::qp::{QpStatus, QpSubproblem, TrustRegionQp};

/// `min 1/2 d' B d + g' d` over three variables, with `d0 + d1 + d2 = -c` and
/// `d2 >= -g2` (written `J_i d + g >= 0`); variable 0 bounded, 1 and 2 free.
fn solve_both(g: [f64; 3], radius: f64) -> (Vec<f64>, Vec<f64>, (usize, usize)) {
    let hess = [(0, 0), (1, 1), (2, 2), (0, 1)];
    let hv = [2.0, 1.0, 4.0, 0.5];
    let jac = [(0, 0), (0, 1), (0, 2), (1, 2)];
    let jv = [1.0, 1.0, 1.0, 1.0];
    let (lo, hi) = (
        [-1.0, f64::NEG_INFINITY, f64::NEG_INFINITY],
        [1.0, f64::INFINITY, f64::INFINITY],
    );
    let x = [0.0; 3];
    let d_lo: Vec<f64> = (0..3).map(|i| (lo[i] - x[i]).max(-radius)).collect();
    let d_hi: Vec<f64> = (0..3).map(|i| (hi[i] - x[i]).min(radius)).collect();
    let (ceq, cin) = ([-0.5], [3.0]);
    let mut tr = TrustRegionQp::new(3, 1, 1, &hess, &jac, &lo, &hi);
    let a = tr.solve(&hv, &g, &jv, &ceq, &cin, &d_lo, &d_hi);
    let mut full = QpSubproblem::new(3, 1, 1, &hess, &jac, vec![0, 1, 2], vec![0, 1, 2]);
    let b = full.solve(&hv, &g, &jv, &ceq, &cin, &d_lo, &d_hi);
    assert_eq!(a.status, QpStatus::Solved);
    assert_eq!(b.status, QpStatus::Solved);
    (a.d, b.d, tr.counts)
}

#[test]
fn reduced_and_full_trust_region_qps_agree() {
    // a wide trust region: it binds nowhere, the reduced QP alone answers
    let (a, b, counts) = solve_both([0.3, -0.2, 0.1], 10.0);
    assert_eq!(counts, (1, 0), "the reduced QP sufficed");
    // a strong pull on the free variable 1 with a small radius: the trust region binds
    // on a variable without a row in the reduced QP, so the full QP is solved
    let (c, d, counts2) = solve_both([0.3, -50.0, 0.1], 0.5);
    assert_eq!(counts2, (1, 1), "the full QP was needed");
    assert!((c[1] - 0.5).abs() < 1e-6, "step held at the radius: {c:?}");
    for (x, y) in a.iter().zip(&b).chain(c.iter().zip(&d)) {
        assert!(
            (x - y).abs() < 1e-6,
            "steps differ: {a:?} / {b:?}, {c:?} / {d:?}"
        );
    }
}
