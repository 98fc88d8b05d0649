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

/// A deterministic pseudo-random number in [-1, 1).
fn lcg(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6_364_136_223_846_793_005)
        .wrapping_add(1_442_695_040_888_963_407);
    ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
}

#[test]
fn qps_on_a_predicted_active_set_equal_the_interior_point_solutions() {
    // a convex QP in 12 variables: B = M'M + I dense, 3 equality and 8 inequality rows
    // dense, variables 0..6 bounded at +-0.4, the others free; a sequence of gradients
    // drifting so that the active set changes now and then, and a jump that changes it
    // at once. Each step and its multipliers against a fresh interior-point solve.
    let (n, me, mi) = (12, 3, 8);
    let mut seed = 7u64;
    let m: Vec<f64> = (0..n * n).map(|_| lcg(&mut seed)).collect();
    let mut hess = Vec::new();
    let mut hv = Vec::new();
    for c in 0..n {
        for r in 0..=c {
            let v: f64 = (0..n).map(|k| m[k * n + r] * m[k * n + c]).sum();
            hess.push((r, c));
            hv.push(v + if r == c { 1.0 } else { 0.0 });
        }
    }
    let jac: Vec<(usize, usize)> = (0..me + mi)
        .flat_map(|r| (0..n).map(move |c| (r, c)))
        .collect();
    let jv: Vec<f64> = jac.iter().map(|_| lcg(&mut seed)).collect();
    let ceq: Vec<f64> = (0..me).map(|_| 0.1 * lcg(&mut seed)).collect();
    let cin: Vec<f64> = (0..mi).map(|_| 0.05 + 0.1 * lcg(&mut seed).abs()).collect();
    let lo: Vec<f64> = (0..n)
        .map(|i| if i < 6 { -0.4 } else { f64::NEG_INFINITY })
        .collect();
    let hi: Vec<f64> = lo.iter().map(|v| -v).collect();
    let radius = 1.0;
    let d_lo: Vec<f64> = lo.iter().map(|v| v.max(-radius)).collect();
    let d_hi: Vec<f64> = hi.iter().map(|v| v.min(radius)).collect();
    let g0: Vec<f64> = (0..n).map(|_| 2.0 * lcg(&mut seed)).collect();
    let drift: Vec<f64> = (0..n).map(|_| lcg(&mut seed)).collect();
    let mut predicted =
        TrustRegionQp::new(n, me, mi, &hess, &jac, &lo, &hi).with_active_set_tries(6);
    let mut actives = Vec::new();
    for step in 0..40 {
        let scale = if step == 30 { -3.0 } else { 0.05 * step as f64 };
        let g: Vec<f64> = g0.iter().zip(&drift).map(|(a, b)| a + scale * b).collect();
        let a = predicted.solve(&hv, &g, &jv, &ceq, &cin, &d_lo, &d_hi);
        let mut fresh = TrustRegionQp::new(n, me, mi, &hess, &jac, &lo, &hi);
        let b = fresh.solve(&hv, &g, &jv, &ceq, &cin, &d_lo, &d_hi);
        assert_eq!(a.status, QpStatus::Solved, "step {step}");
        assert_eq!(b.status, QpStatus::Solved, "step {step}");
        // to the interior point's own accuracy: its steps to ~1e-8, its multipliers of
        // inactive rows z = gap / s (~1e-6 where s ~ 1e-2 at its 1e-8 gap tolerance)
        let close = |x: &[f64], y: &[f64], tol: f64, what: &str| {
            let scale = y.iter().fold(1.0f64, |t, v| t.max(v.abs()));
            for (u, v) in x.iter().zip(y) {
                assert!(
                    (u - v).abs() <= tol * scale,
                    "step {step}, {what}: {x:?} against {y:?}"
                );
            }
        };
        close(&a.d, &b.d, 1e-6, "step");
        close(&a.lambda, &b.lambda, 1e-5, "equality multipliers");
        close(&a.mu, &b.mu, 1e-5, "inequality multipliers");
        close(&a.mu_lo, &b.mu_lo, 1e-5, "lower-bound multipliers");
        close(&a.mu_hi, &b.mu_hi, 1e-5, "upper-bound multipliers");
        let active: Vec<bool> =
            a.mu.iter()
                .chain(&a.mu_lo)
                .chain(&a.mu_hi)
                .map(|&z| z > 1e-6)
                .collect();
        actives.push(active);
    }
    let changes = actives.windows(2).filter(|w| w[0] != w[1]).count();
    let (verified, tried) = predicted.active_set_counts();
    assert!(changes >= 3, "the active set changed only {changes} times");
    assert!(
        tried >= 39,
        "every QP after the first tried its prediction: {tried}"
    );
    assert!(verified >= 30, "{verified} of {tried} on the predicted set");
    // with no tries every QP is an interior-point solve
    let mut plain = TrustRegionQp::new(n, me, mi, &hess, &jac, &lo, &hi);
    for _ in 0..2 {
        plain.solve(&hv, &g0, &jv, &ceq, &cin, &d_lo, &d_hi);
    }
    assert_eq!(plain.active_set_counts(), (0, 0));
}
