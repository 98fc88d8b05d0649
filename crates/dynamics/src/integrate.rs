//! Explicit Runge-Kutta integration behind a small Butcher-table abstraction.
use nalgebra::SVector;
use tailsit_aero::Real;

/// An explicit Runge-Kutta method given by its Butcher table.
pub trait ButcherTable {
    /// Order of accuracy.
    const ORDER: usize;
    /// Number of stages.
    const STAGES: usize;
    /// Lower-triangular coefficients a_ij (row i uses the first i entries).
    fn a(i: usize, j: usize) -> f64;
    /// Weights b_i.
    fn b(i: usize) -> f64;
    /// Nodes c_i.
    fn c(i: usize) -> f64;
}

/// The classical fourth-order Runge-Kutta method.
#[derive(Debug, Clone, Copy, Default)]
pub struct Rk4;

impl ButcherTable for Rk4 {
    const ORDER: usize = 4;
    const STAGES: usize = 4;
    fn a(i: usize, j: usize) -> f64 {
        match (i, j) {
            (1, 0) | (2, 1) => 0.5,
            (3, 2) => 1.0,
            _ => 0.0,
        }
    }
    fn b(i: usize) -> f64 {
        [1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0][i]
    }
    fn c(i: usize) -> f64 {
        [0.0, 0.5, 0.5, 1.0][i]
    }
}

/// Forward Euler (first order), for comparisons and tests.
#[derive(Debug, Clone, Copy, Default)]
pub struct Euler;

impl ButcherTable for Euler {
    const ORDER: usize = 1;
    const STAGES: usize = 1;
    fn a(_: usize, _: usize) -> f64 {
        0.0
    }
    fn b(_: usize) -> f64 {
        1.0
    }
    fn c(_: usize) -> f64 {
        0.0
    }
}

/// Integration method (public enum for settings).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Classical RK4 (default).
    #[default]
    Rk4,
    /// Forward Euler.
    Euler,
}

/// One step of an explicit Runge-Kutta method for `y' = f(t, y)`.
pub fn step<B: ButcherTable, const N: usize>(
    f: &mut impl FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
    t: f64,
    y: &SVector<f64, N>,
    h: f64,
) -> SVector<f64, N> {
    let mut g = |t: f64, v: &[f64; N]| -> [f64; N] { f(t, &SVector::from(*v)).into() };
    SVector::from(step_generic::<B, f64, N>(&mut g, t, &(*y).into(), h))
}

/// [`step`] in any scalar of the model (dual numbers propagate the sensitivities
/// through every stage: the exact derivative of the discrete step).
pub fn step_generic<B: ButcherTable, T: Real, const N: usize>(
    f: &mut impl FnMut(T, &[T; N]) -> [T; N],
    t: T,
    y: &[T; N],
    h: T,
) -> [T; N] {
    step_generic_from::<B, T, N>(f, t, y, h, None)
}

/// [`step_generic`] with the first stage's derivative `f(t, y)` given when the caller
/// has evaluated it already (a closed loop that needs the diagnostics at every step):
/// every method here has `c_0 = 0`, so the result is bit for bit that of
/// [`step_generic`] with one evaluation fewer.
pub fn step_generic_from<B: ButcherTable, T: Real, const N: usize>(
    f: &mut impl FnMut(T, &[T; N]) -> [T; N],
    t: T,
    y: &[T; N],
    h: T,
    first_stage: Option<[T; N]>,
) -> [T; N] {
    debug_assert!(B::c(0) == 0.0);
    let mut k: [[T; N]; 8] = [[T::cst(0.0); N]; 8];
    for i in 0..B::STAGES {
        if i == 0 {
            if let Some(k0) = first_stage {
                k[0] = k0;
                continue;
            }
        }
        let mut yi = *y;
        for j in 0..i {
            let a = B::a(i, j);
            if a != 0.0 {
                let ha = h * a;
                for n in 0..N {
                    yi[n] += k[j][n] * ha;
                }
            }
        }
        k[i] = f(t + h * B::c(i), &yi);
    }
    let mut out = *y;
    for i in 0..B::STAGES {
        let hb = h * B::b(i);
        for n in 0..N {
            out[n] += k[i][n] * hb;
        }
    }
    out
}

/// [`step_with`] with the first stage's derivative `f(t, y)` given (see
/// [`step_generic_from`]): bit for bit the same step, one evaluation fewer.
pub fn step_with_first_stage<const N: usize>(
    method: Method,
    f: &mut impl FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
    t: f64,
    y: &SVector<f64, N>,
    h: f64,
    first_stage: &SVector<f64, N>,
) -> SVector<f64, N> {
    let mut g = |t: f64, v: &[f64; N]| -> [f64; N] { f(t, &SVector::from(*v)).into() };
    let (y, k0) = ((*y).into(), Some((*first_stage).into()));
    SVector::from(match method {
        Method::Rk4 => step_generic_from::<Rk4, f64, N>(&mut g, t, &y, h, k0),
        Method::Euler => step_generic_from::<Euler, f64, N>(&mut g, t, &y, h, k0),
    })
}

/// One step with a runtime-selected method.
pub fn step_with<const N: usize>(
    method: Method,
    f: &mut impl FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
    t: f64,
    y: &SVector<f64, N>,
    h: f64,
) -> SVector<f64, N> {
    match method {
        Method::Rk4 => step::<Rk4, N>(f, t, y, h),
        Method::Euler => step::<Euler, N>(f, t, y, h),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn error_at_1<B: ButcherTable>(h: f64) -> f64 {
        // y' = y cos t, y(0) = 1: y = exp(sin t)
        let mut f = |t: f64, y: &SVector<f64, 1>| SVector::<f64, 1>::new(y[0] * t.cos());
        let n = (1.0 / h).round() as usize;
        let mut y = SVector::<f64, 1>::new(1.0);
        for i in 0..n {
            y = step::<B, 1>(&mut f, i as f64 * h, &y, h);
        }
        (y[0] - 1f64.sin().exp()).abs()
    }

    #[test]
    fn a_given_first_stage_gives_the_same_step_with_one_evaluation_fewer() {
        let calls = std::cell::Cell::new(0usize);
        let mut f = |t: f64, y: &SVector<f64, 2>| {
            calls.set(calls.get() + 1);
            SVector::<f64, 2>::new(y[1] * t.cos(), -y[0].sin() + 0.3 * t)
        };
        let y = SVector::<f64, 2>::new(0.7, -1.3);
        let (t, h) = (0.37, 1e-2);
        for m in [Method::Rk4, Method::Euler] {
            let plain = step_with(m, &mut f, t, &y, h);
            let k0 = f(t, &y);
            let before = calls.get();
            let given = step_with_first_stage(m, &mut f, t, &y, h, &k0);
            let stages = if m == Method::Rk4 { 4 } else { 1 };
            assert_eq!(calls.get() - before, stages - 1, "{m:?}");
            assert_eq!(plain, given, "{m:?}: not bit for bit");
            // a different first stage does change the step (it is used)
            let other = step_with_first_stage(m, &mut f, t, &y, h, &(k0 * 2.0));
            assert_ne!(plain, other, "{m:?}");
        }
    }

    #[test]
    fn rk4_is_fourth_order() {
        let e1 = error_at_1::<Rk4>(0.05);
        let e2 = error_at_1::<Rk4>(0.025);
        let ratio = e1 / e2;
        println!(
            "RK4 error ratio on halving the step: {ratio:.2} (2^{} = 16)",
            Rk4::ORDER
        );
        assert!((ratio - 16.0).abs() < 1.5, "ratio {ratio}");
        let r1 = error_at_1::<Euler>(0.01) / error_at_1::<Euler>(0.005);
        assert!((r1 - 2.0).abs() < 0.2, "Euler ratio {r1}");
    }
}
