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
