//! Controllability and the linear-quadratic regulator.
//!
//! # Controllability
//! In scaled states and inputs (`A~ = D^-1 A D / rho`, `B~ = D^-1 B D_u / rho`, with
//! `D`, `D_u` the unit perturbations of [`crate::linearize::STATE_SCALES`] and
//! [`crate::linearize::INPUT_SCALES`] and `rho = |A~|_2` a time scale), the
//! controllability matrix `C = [B~, A~ B~, ..., A~^(n-1) B~]` has a rank and a
//! smallest singular value relative to its largest; the per-mode PBH measure is in
//! [`crate::Mode::controllability`].
//!
//! # LQR
//! The gain `K = R^-1 B^T P` minimises `int (x^T Q x + u^T R u) dt` for
//! `x' = A x + B u`, with `P` the stabilising solution of the algebraic Riccati
//! equation `A^T P + P A - P B R^-1 B^T P + Q = 0`. It is found from the matrix sign
//! function of the Hamiltonian `H = [[A, -G], [-Q, -A^T]]`, `G = B R^-1 B^T`
//! (Newton iteration `Z <- (Z/c + c Z^-1)/2` with determinant scaling `c`;
//! Roberts 1971, Byers 1987): the stable invariant subspace `[I; P]` is the null
//! space of `sign(H) + I`. Two Newton-Kleinman steps (Lyapunov equations solved
//! exactly by the Kronecker form) refine it to round-off. Tested against closed-form
//! solutions (scalar, double integrator) and against python-control's `lqr`.
use crate::linearize::{LinearModel, INPUT_SCALES};
use crate::LinearError;
use nalgebra::{Complex, DMatrix};
use serde::{Deserialize, Serialize};

/// Controllability of a linear model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Controllability {
    /// Numerical rank of the scaled controllability matrix (singular values above
    /// 1e-10 of the largest).
    pub rank: usize,
    /// Number of states.
    pub states: usize,
    /// Smallest singular value of the scaled controllability matrix over its largest.
    pub relative_smallest_singular_value: f64,
}

impl Controllability {
    /// Whether the pair (A, B) is controllable (full numerical rank).
    pub fn controllable(&self) -> bool {
        self.rank == self.states
    }
}

/// Rank and smallest relative singular value of the scaled controllability matrix.
pub fn controllability(m: &LinearModel) -> Controllability {
    let (a, b) = m.scaled();
    let n = m.n();
    let k = b.ncols();
    let rho = a.clone().svd(false, false).singular_values.max().max(1e-12);
    let (a, b) = (a / rho, b / rho);
    let mut c = DMatrix::zeros(n, n * k);
    let mut blk = b.clone();
    for p in 0..n {
        c.view_mut((0, p * k), (n, k)).copy_from(&blk);
        blk = &a * blk;
    }
    let sv = c.svd(false, false).singular_values;
    let smax = sv.max();
    let smin = sv.min();
    let rank = sv.iter().filter(|v| **v > 1e-10 * smax).count();
    Controllability {
        rank,
        states: n,
        relative_smallest_singular_value: if smax > 0.0 { smin / smax } else { 0.0 },
    }
}

/// LQR weights by Bryson's rule: `Q = diag(1/x_max^2)`, `R = diag(1/u_max^2)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LqrWeights {
    /// Largest acceptable deviation of each state, in the model's state order and units
    /// (default: 1 m/s, 1 m/s, 0.1 rad, 0.5 rad/s, 1 m, 100 rad/s).
    pub state_max: Vec<f64>,
    /// Largest acceptable input, elevator (rad) and throttle (V) (default 0.2 rad, 1 V).
    pub input_max: Vec<f64>,
}

impl LqrWeights {
    /// The default weights for a model's states.
    pub fn default_for(m: &LinearModel) -> Self {
        let by_name = |s: &str| match s {
            "u_m_s" | "w_m_s" => 1.0,
            "theta_rad" => 0.1,
            "q_rad_s" => 0.5,
            "h_m" => 1.0,
            "omega_rad_s" => 100.0,
            _ => 1.0,
        };
        LqrWeights {
            state_max: m.states.iter().map(|s| by_name(s)).collect(),
            input_max: vec![0.2, 1.0],
        }
    }
    /// Checks sizes and values against a model.
    pub fn validate(&self, m: &LinearModel) -> Result<(), LinearError> {
        if self.state_max.len() != m.n() || self.input_max.len() != m.b.ncols() {
            return Err(LinearError::Input(format!(
                "LQR weights: {} state and {} input deviations given, the model has {} states and {} inputs",
                self.state_max.len(),
                self.input_max.len(),
                m.n(),
                m.b.ncols()
            )));
        }
        for (what, v) in self
            .state_max
            .iter()
            .map(|v| ("state", v))
            .chain(self.input_max.iter().map(|v| ("input", v)))
        {
            if !(v.is_finite() && *v > 0.0) {
                return Err(LinearError::Input(format!(
                    "LQR weights: every {what} deviation must be finite and > 0, got {v}"
                )));
            }
        }
        Ok(())
    }
}

/// An LQR design.
#[derive(Debug, Clone, PartialEq)]
pub struct Lqr {
    /// The gain, `u = -K x` (inputs x states).
    pub k: DMatrix<f64>,
    /// The Riccati solution (states x states, symmetric positive semi-definite).
    pub p: DMatrix<f64>,
    /// Eigenvalues of `A - B K`.
    pub closed_loop_eigenvalues: Vec<Complex<f64>>,
    /// `|A^T P + P A - P G P + Q|_F / max(|Q|_F, |A^T P|_F)`.
    pub relative_residual: f64,
}

fn check_square_sym(name: &str, m: &DMatrix<f64>, n: usize) -> Result<(), LinearError> {
    if m.nrows() != n || m.ncols() != n {
        return Err(LinearError::Input(format!(
            "{name} is {}x{}, expected {n}x{n}",
            m.nrows(),
            m.ncols()
        )));
    }
    if !m.iter().all(|v| v.is_finite()) {
        return Err(LinearError::Input(format!("{name} is not finite")));
    }
    let asym = (m - m.transpose()).norm();
    if asym > 1e-12 * m.norm().max(1e-300) {
        return Err(LinearError::Input(format!("{name} is not symmetric")));
    }
    Ok(())
}

/// Solves `A^T X + X A = -C` exactly (Kronecker form; n <= 20).
fn lyapunov(a: &DMatrix<f64>, c: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let n = a.nrows();
    let at = a.transpose();
    let eye = DMatrix::<f64>::identity(n, n);
    let big = eye.kronecker(&at) + at.kronecker(&eye);
    let rhs = DMatrix::from_column_slice(n * n, 1, (-c).as_slice());
    let x = big.lu().solve(&rhs)?;
    let x = DMatrix::from_column_slice(n, n, x.as_slice());
    Some((&x + x.transpose()) * 0.5)
}

fn stable(m: &DMatrix<f64>) -> Option<Vec<Complex<f64>>> {
    let s = nalgebra::linalg::Schur::try_new(m.clone(), f64::EPSILON, 100_000)?;
    Some(s.complex_eigenvalues().iter().copied().collect())
}

/// The LQR gain for `x' = A x + B u` with weights `Q` (n x n, symmetric positive
/// semi-definite) and `R` (m x m, symmetric positive definite). Fails when the pair is
/// not stabilisable or `(A, Q)` not detectable (the Hamiltonian then has eigenvalues on
/// the imaginary axis), with the reason.
pub fn lqr(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<Lqr, LinearError> {
    let n = a.nrows();
    if a.ncols() != n || b.nrows() != n || n == 0 {
        return Err(LinearError::Input(format!(
            "A is {}x{} and B {}x{}: A must be square and B have as many rows",
            a.nrows(),
            a.ncols(),
            b.nrows(),
            b.ncols()
        )));
    }
    if !(a.iter().all(|v| v.is_finite()) && b.iter().all(|v| v.is_finite())) {
        return Err(LinearError::Input("A or B is not finite".into()));
    }
    let m = b.ncols();
    check_square_sym("Q", q, n)?;
    check_square_sym("R", r, m)?;
    if q.clone().symmetric_eigen().eigenvalues.min() < -1e-12 * q.norm() {
        return Err(LinearError::Input("Q is not positive semi-definite".into()));
    }
    if !(r.clone().symmetric_eigen().eigenvalues.min() > 0.0) {
        return Err(LinearError::Input("R is not positive definite".into()));
    }
    let rinv = r
        .clone()
        .try_inverse()
        .ok_or_else(|| LinearError::Input("R is singular".into()))?;
    let g = b * &rinv * b.transpose();
    // the Hamiltonian and its sign
    let mut z = DMatrix::zeros(2 * n, 2 * n);
    z.view_mut((0, 0), (n, n)).copy_from(a);
    z.view_mut((0, n), (n, n)).copy_from(&(-&g));
    z.view_mut((n, 0), (n, n)).copy_from(&(-q));
    z.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));
    let mut converged = false;
    for _ in 0..100 {
        let lu = z.clone().lu();
        let det = lu.determinant().abs();
        let Some(zi) = lu.try_inverse() else {
            return Err(LinearError::Riccati(
                "the Hamiltonian is singular: (A, B) not stabilisable or (A, Q) not detectable"
                    .into(),
            ));
        };
        let c = if det.is_finite() && det > 0.0 {
            det.powf(1.0 / (2 * n) as f64)
        } else {
            1.0
        };
        let next = (&z / c + zi * c) * 0.5;
        let d = (&next - &z).norm();
        z = next;
        if !z.iter().all(|v| v.is_finite()) {
            break;
        }
        if d <= 1e-12 * z.norm() {
            converged = true;
            break;
        }
    }
    if !converged {
        return Err(LinearError::Riccati(
            "the sign iteration of the Hamiltonian did not converge: eigenvalues on or near the imaginary axis ((A, B) not stabilisable or (A, Q) not detectable)".into(),
        ));
    }
    let w11 = z.view((0, 0), (n, n)).clone_owned();
    let w12 = z.view((0, n), (n, n)).clone_owned();
    let w21 = z.view((n, 0), (n, n)).clone_owned();
    let w22 = z.view((n, n), (n, n)).clone_owned();
    let eye = DMatrix::<f64>::identity(n, n);
    let mut lhs = DMatrix::zeros(2 * n, n);
    lhs.view_mut((0, 0), (n, n)).copy_from(&w12);
    lhs.view_mut((n, 0), (n, n)).copy_from(&(w22 + &eye));
    let mut rhs = DMatrix::zeros(2 * n, n);
    rhs.view_mut((0, 0), (n, n)).copy_from(&(-(w11 + &eye)));
    rhs.view_mut((n, 0), (n, n)).copy_from(&(-w21));
    let mut p = lhs
        .svd(true, true)
        .solve(&rhs, 1e-14)
        .map_err(|e| LinearError::Riccati(e.to_string()))?;
    p = (&p + p.transpose()) * 0.5;
    let residual = |p: &DMatrix<f64>| {
        let at_p = a.transpose() * p;
        let res = &at_p + at_p.transpose() - p * &g * p + q;
        res.norm() / q.norm().max(at_p.norm()).max(1e-300)
    };
    // Newton-Kleinman refinement from the sign-function solution (quadratic: a few
    // steps; two were not enough for a badly scaled plant, the clean climb at 20 m/s
    // and 40 deg, whose sign-function start had a residual of 1e-7)
    for _ in 0..8 {
        if residual(&p) <= 1e-13 {
            break;
        }
        let k = &rinv * b.transpose() * &p;
        let ak = a - b * &k;
        let c = q + k.transpose() * r * &k;
        match lyapunov(&ak, &c) {
            Some(next) if residual(&next) <= residual(&p) => p = next,
            _ => break,
        }
    }
    let k = &rinv * b.transpose() * &p;
    let cl = stable(&(a - b * &k))
        .ok_or_else(|| LinearError::Riccati("closed-loop eigenvalues did not converge".into()))?;
    let rel = residual(&p);
    if !(rel <= 1e-8) {
        return Err(LinearError::Riccati(format!(
            "the Riccati residual is {rel:.1e} (relative): no accurate solution"
        )));
    }
    if let Some(l) = cl.iter().find(|l| !(l.re < 0.0)) {
        return Err(LinearError::Riccati(format!(
            "the solution does not stabilise A - B K (eigenvalue {} {:+}i)",
            l.re, l.im
        )));
    }
    Ok(Lqr {
        k,
        p,
        closed_loop_eigenvalues: cl,
        relative_residual: rel,
    })
}

/// The LQR design of a linear model with Bryson's-rule weights, solved in scaled
/// states and inputs (better conditioned) and returned in SI units.
pub fn lqr_model(m: &LinearModel, w: &LqrWeights) -> Result<Lqr, LinearError> {
    w.validate(m)?;
    let n = m.n();
    let k_in = m.b.ncols();
    let (a, b) = m.scaled();
    let s = &m.scales;
    // in scaled states x = D x~: Q~ = D Q D = diag((s_i / x_max_i)^2)
    let q = DMatrix::from_fn(n, n, |i, j| {
        if i == j {
            (s[i] / w.state_max[i]).powi(2)
        } else {
            0.0
        }
    });
    let r = DMatrix::from_fn(k_in, k_in, |i, j| {
        if i == j {
            (INPUT_SCALES[i] / w.input_max[i]).powi(2)
        } else {
            0.0
        }
    });
    let l = lqr(&a, &b, &q, &r)?;
    // u = D_u u~ = -D_u K~ D^-1 x; P = D^-1 P~ D^-1
    let k = DMatrix::from_fn(k_in, n, |i, j| INPUT_SCALES[i] * l.k[(i, j)] / s[j]);
    let p = DMatrix::from_fn(n, n, |i, j| l.p[(i, j)] / (s[i] * s[j]));
    Ok(Lqr {
        k,
        p,
        closed_loop_eigenvalues: l.closed_loop_eigenvalues,
        relative_residual: l.relative_residual,
    })
}

/// LQR with integral action (LQI): the model augmented with the integrals `z' = C x`
/// of chosen outputs (rows of `c`, one per integrated output; e.g. the altitude
/// deviation, or the airspeed deviation `(U0 dU + W0 dW)/V0`), designed with Bryson's
/// rule on the states and inputs (`w`) and on the integrals (`integral_max`, the largest
/// acceptable integral of each output), in the balanced scaling of [`lqr_model`]. The
/// gain `K = [K_x K_z]` (inputs x (states + integrals)) feeds back
/// `u = -K_x x - K_z z`. An integrated output the inputs cannot steer (an airspeed
/// integral in hover) makes the design fail as unstabilisable: leave it out there.
pub fn lqi_model(
    m: &LinearModel,
    w: &LqrWeights,
    c: &DMatrix<f64>,
    integral_max: &[f64],
) -> Result<Lqr, LinearError> {
    w.validate(m)?;
    let n = m.n();
    let k_in = m.b.ncols();
    let ni = c.nrows();
    if c.ncols() != n || integral_max.len() != ni {
        return Err(LinearError::Input(format!(
            "LQI: C is {}x{} with {} integral bounds, the model has {n} states",
            c.nrows(),
            c.ncols(),
            integral_max.len()
        )));
    }
    if integral_max.iter().any(|v| !(v.is_finite() && *v > 0.0)) {
        return Err(LinearError::Input(
            "LQI: every integral bound must be positive and finite".into(),
        ));
    }
    let (a, b) = m.scaled();
    let s = &m.scales;
    let na = n + ni;
    // scaled integrals z = Z z~: z~' = Z^-1 C D x~
    let aa = DMatrix::from_fn(na, na, |i, j| {
        if i < n && j < n {
            a[(i, j)]
        } else if i >= n && j < n {
            c[(i - n, j)] * s[j] / integral_max[i - n]
        } else {
            0.0
        }
    });
    let ba = DMatrix::from_fn(na, k_in, |i, j| if i < n { b[(i, j)] } else { 0.0 });
    let q = DMatrix::from_fn(na, na, |i, j| match (i == j, i < n) {
        (true, true) => (s[i] / w.state_max[i]).powi(2),
        (true, false) => 1.0,
        _ => 0.0,
    });
    let r = DMatrix::from_fn(k_in, k_in, |i, j| {
        if i == j {
            (INPUT_SCALES[i] / w.input_max[i]).powi(2)
        } else {
            0.0
        }
    });
    let l = lqr(&aa, &ba, &q, &r)?;
    let scale = |j: usize| if j < n { s[j] } else { integral_max[j - n] };
    let k = DMatrix::from_fn(k_in, na, |i, j| INPUT_SCALES[i] * l.k[(i, j)] / scale(j));
    let p = DMatrix::from_fn(na, na, |i, j| l.p[(i, j)] / (scale(i) * scale(j)));
    Ok(Lqr {
        k,
        p,
        closed_loop_eigenvalues: l.closed_loop_eigenvalues,
        relative_residual: l.relative_residual,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn m(r: usize, c: usize, v: &[f64]) -> DMatrix<f64> {
        DMatrix::from_row_slice(r, c, v)
    }

    /// x' = a x + b u: p = (a r + sqrt(a^2 r^2 + b^2 q r)) / b^2, k = b p / r.
    #[test]
    fn scalar_riccati_in_closed_form() {
        for (a, b, q, r) in [
            (1.0, 1.0, 1.0, 1.0),
            (-2.0, 0.5, 3.0, 0.2),
            (4.0, 2.0, 0.1, 7.0),
        ] {
            let l = lqr(
                &m(1, 1, &[a]),
                &m(1, 1, &[b]),
                &m(1, 1, &[q]),
                &m(1, 1, &[r]),
            )
            .unwrap();
            let p = (a * r + (a * a * r * r + b * b * q * r).sqrt()) / (b * b);
            assert_relative_eq!(l.p[(0, 0)], p, max_relative = 1e-12);
            assert_relative_eq!(l.k[(0, 0)], b * p / r, max_relative = 1e-12);
        }
    }

    /// The double integrator with Q = I, R = 1: P = [[sqrt 3, 1], [1, sqrt 3]], K = [1, sqrt 3].
    #[test]
    fn double_integrator_in_closed_form() {
        let l = lqr(
            &m(2, 2, &[0.0, 1.0, 0.0, 0.0]),
            &m(2, 1, &[0.0, 1.0]),
            &DMatrix::identity(2, 2),
            &m(1, 1, &[1.0]),
        )
        .unwrap();
        let s3 = 3f64.sqrt();
        for (got, want) in l.p.iter().zip([s3, 1.0, 1.0, s3]) {
            assert_relative_eq!(*got, want, max_relative = 1e-12);
        }
        assert_relative_eq!(l.k[(0, 0)], 1.0, max_relative = 1e-12);
        assert_relative_eq!(l.k[(0, 1)], s3, max_relative = 1e-12);
    }

    /// An unstable, non-normal 3-state plant: the Riccati residual vanishes, the closed
    /// loop is stable, and P is the cost-to-go (x0^T P x0 equals the integrated cost of
    /// the closed-loop response, by the Lyapunov equation of the closed loop).
    #[test]
    fn unstable_plant_solution_is_optimal() {
        let a = m(3, 3, &[0.5, 2.0, 0.0, 0.0, -1.0, 3.0, 1.0, 0.0, 0.2]);
        let b = m(3, 2, &[0.0, 1.0, 1.0, 0.0, 0.0, 0.5]);
        let q = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![2.0, 1.0, 0.5]));
        let r = m(2, 2, &[1.0, 0.2, 0.2, 2.0]);
        let l = lqr(&a, &b, &q, &r).unwrap();
        assert!(l.relative_residual < 1e-13, "{}", l.relative_residual);
        assert!(l.closed_loop_eigenvalues.iter().all(|z| z.re < 0.0));
        let acl = &a - &b * &l.k;
        let cost = lyapunov(&acl, &(&q + l.k.transpose() * &r * &l.k)).unwrap();
        assert_relative_eq!(cost, l.p, max_relative = 1e-10, epsilon = 1e-12);
        // any other stabilising gain costs more
        let k2 = &l.k * 1.1;
        let cost2 = lyapunov(&(&a - &b * &k2), &(&q + k2.transpose() * &r * &k2)).unwrap();
        assert!((cost2 - &l.p).symmetric_eigen().eigenvalues.min() > -1e-12);
    }

    /// An unstable mode the input cannot reach: no stabilising solution, an error.
    #[test]
    fn unstabilisable_pair_is_an_error() {
        let e = lqr(
            &m(2, 2, &[1.0, 0.0, 0.0, -1.0]),
            &m(2, 1, &[0.0, 1.0]),
            &DMatrix::identity(2, 2),
            &m(1, 1, &[1.0]),
        );
        assert!(matches!(e, Err(LinearError::Riccati(_))), "{e:?}");
        let bad_r = lqr(
            &m(1, 1, &[1.0]),
            &m(1, 1, &[1.0]),
            &m(1, 1, &[1.0]),
            &m(1, 1, &[-1.0]),
        );
        assert!(matches!(bad_r, Err(LinearError::Input(_))));
        let nan = lqr(
            &m(1, 1, &[f64::NAN]),
            &m(1, 1, &[1.0]),
            &m(1, 1, &[1.0]),
            &m(1, 1, &[1.0]),
        );
        assert!(matches!(nan, Err(LinearError::Input(_))));
    }
}
