//! The nonlinear-program interface the SQP solver works on.
//!
//! `min f(x)` subject to `c(x) = 0`, `g(x) >= 0` and `lo <= x <= hi`. The
//! constraint Jacobian has a fixed sparsity structure (rows: equalities, then
//! inequalities). The Lagrangian may be split into elements for the partitioned
//! quasi-Newton Hessian (each element gets its own dense damped-BFGS matrix).

/// A smooth nonlinear program. `Sync`: the solver evaluates elements in parallel.
pub trait Nlp: Sync {
    /// Number of variables.
    fn n(&self) -> usize;
    /// Number of equality constraints.
    fn m_eq(&self) -> usize;
    /// Number of inequality constraints `g(x) >= 0`.
    fn m_ineq(&self) -> usize;
    /// Variable bounds (use +-infinity where unbounded).
    fn bounds(&self) -> (Vec<f64>, Vec<f64>);
    /// Initial guess.
    fn initial_guess(&self) -> Vec<f64>;
    /// Objective.
    fn objective(&self, x: &[f64]) -> f64;
    /// Objective gradient.
    fn gradient(&self, x: &[f64], grad: &mut [f64]);
    /// Constraints: `eq` (length m_eq) and `ineq` (length m_ineq).
    fn constraints(&self, x: &[f64], eq: &mut [f64], ineq: &mut [f64]);
    /// Jacobian structure as (row, column) pairs; rows `0..m_eq` are equalities,
    /// `m_eq..m_eq + m_ineq` inequalities.
    fn jacobian_structure(&self) -> Vec<(usize, usize)>;
    /// Jacobian values in the order of [`Nlp::jacobian_structure`].
    fn jacobian_values(&self, x: &[f64], values: &mut [f64]);
    /// Elements of a partially separable Lagrangian: `L = sum_e L_e`, where `L_e` is
    /// element `e`'s share of the objective plus its constraint rows, and depends only on
    /// the element's variables. Each element gets its own dense quasi-Newton matrix;
    /// elements may share variables (their matrices are summed). Returns
    /// `(variables, constraint rows)` per element. Default: one element with everything.
    fn elements(&self) -> Vec<(Vec<usize>, Vec<usize>)> {
        vec![(
            (0..self.n()).collect(),
            (0..self.m_eq() + self.m_ineq()).collect(),
        )]
    }
    /// Variables whose element-Hessian diagonal [`crate::SqpSettings::damping`] raises
    /// (e.g. control rates with nearly no curvature of their own). Default: none.
    fn damped_variables(&self) -> Vec<usize> {
        Vec::new()
    }
    /// Gradient of element `e`'s share of the objective, in the order of that element's
    /// variables. Default (one element): the whole gradient.
    fn element_objective_gradient(&self, x: &[f64], e: usize, grad: &mut [f64]) {
        let _ = e;
        self.gradient(x, grad);
    }
    /// Value of element `e`'s share of the Lagrangian,
    /// `f_e(x) + sum_{r in e} lambda_r c_r(x) - sum_{r in e} mu_r g_r(x)`, when the NLP can
    /// evaluate it cheaply (rows indexed globally: `lambda` by equality row, `mu` by
    /// inequality row). If it can (`Some`), the SQP uses finite-difference element
    /// Hessians, convexified, instead of quasi-Newton updates. Default: `None`.
    fn element_lagrangian(&self, x: &[f64], e: usize, lambda: &[f64], mu: &[f64]) -> Option<f64> {
        let _ = (x, e, lambda, mu);
        None
    }
    /// The exact Hessian of [`Nlp::element_lagrangian`] over element `e`'s variables
    /// (in the order of [`Nlp::elements`]), when the NLP can give it; the solver
    /// differentiates the element Lagrangian by finite differences otherwise.
    fn element_hessian(
        &self,
        x: &[f64],
        e: usize,
        lambda: &[f64],
        mu: &[f64],
    ) -> Option<nalgebra::DMatrix<f64>> {
        let _ = (x, e, lambda, mu);
        None
    }
    /// The exact Hessian of element `e`'s share of the objective alone over its
    /// variables (for [`crate::sqp::HessianKind::Objective`]). Default: the element
    /// Hessian with every multiplier zero.
    fn element_objective_hessian(&self, x: &[f64], e: usize) -> Option<nalgebra::DMatrix<f64>> {
        let (lambda, mu) = (vec![0.0; self.m_eq()], vec![0.0; self.m_ineq()]);
        self.element_hessian(x, e, &lambda, &mu)
    }
    /// Name of a constraint row, for messages.
    fn constraint_name(&self, row: usize) -> String {
        if row < self.m_eq() {
            format!("equality {row}")
        } else {
            format!("inequality {}", row - self.m_eq())
        }
    }
}

/// Dense forward-difference Jacobian in the given structure (a default for small
/// problems and tests).
pub fn fd_jacobian_values<P: Nlp + ?Sized>(
    p: &P,
    x: &[f64],
    structure: &[(usize, usize)],
    values: &mut [f64],
    central: bool,
) {
    let (me, mi) = (p.m_eq(), p.m_ineq());
    let mut e0 = vec![0.0; me];
    let mut i0 = vec![0.0; mi];
    p.constraints(x, &mut e0, &mut i0);
    let mut xp = x.to_vec();
    let mut ep = vec![0.0; me];
    let mut ip = vec![0.0; mi];
    let mut em = vec![0.0; me];
    let mut im = vec![0.0; mi];
    let mut cols: Vec<Vec<(usize, usize)>> = vec![Vec::new(); p.n()];
    for (k, &(r, c)) in structure.iter().enumerate() {
        cols[c].push((k, r));
    }
    for (j, entries) in cols.iter().enumerate() {
        if entries.is_empty() {
            continue;
        }
        let h = if central { 1e-6 } else { 1e-7 } * (1.0 + x[j].abs());
        xp[j] = x[j] + h;
        p.constraints(&xp, &mut ep, &mut ip);
        if central {
            xp[j] = x[j] - h;
            p.constraints(&xp, &mut em, &mut im);
        }
        xp[j] = x[j];
        for &(k, r) in entries {
            let (fp, f0, fm) = if r < me {
                (ep[r], e0[r], em[r])
            } else {
                (ip[r - me], i0[r - me], im[r - me])
            };
            values[k] = if central {
                (fp - fm) / (2.0 * h)
            } else {
                (fp - f0) / h
            };
        }
    }
}
