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
    let mut k: [[T; N]; 8] = [[T::cst(0.0); N]; 8];
    for i in 0..B::STAGES {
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
