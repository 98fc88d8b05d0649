//! The SQP's quadratic subproblem, solved by Clarabel with its structure built once.
//!
//! In the step `d`: `min 1/2 d'Bd + grad'd` subject to `J_e d = -c` (zero cone),
//! `-J_i d <= g` and the box `lo - x <= d <= hi - x` (nonnegative cone). The
//! matrices' sparsity patterns are fixed at construction; each QP builds Clarabel's
//! solver on its own values (presolve off), so that Clarabel's equilibration follows
//! the Hessian and the Jacobian as they change. An elastic
//! variant (slacks on every constraint row, penalised linearly) is built on first
//! need, for iterations at which the QP is inconsistent.
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

/// Outcome of a QP solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum QpStatus {
    /// Solved (or almost).
    Solved,
    /// Primal infeasible: the linearised constraints are inconsistent.
    Infeasible,
    /// Anything else Clarabel reported (iteration limit, numerical error, ...).
    Failed,
    /// Clarabel reached its iteration limit or stalled with a nearly solved QP.
    Inaccurate,
}

/// A QP solution.
#[derive(Debug, Clone)]
pub struct QpSolution {
    /// Status.
    pub status: QpStatus,
    /// Step.
    pub d: Vec<f64>,
    /// Equality multipliers.
    pub lambda: Vec<f64>,
    /// Inequality multipliers (>= 0).
    pub mu: Vec<f64>,
    /// Lower- and upper-bound multipliers (>= 0).
    pub mu_lo: Vec<f64>,
    /// Upper-bound multipliers.
    pub mu_hi: Vec<f64>,
    /// Clarabel iterations.
    pub iterations: u32,
}

/// Builds CSC matrices with a fixed pattern from (row, col) lists.
#[derive(Debug, Clone)]
pub(crate) struct Pattern {
    pub m: usize,
    pub n: usize,
    colptr: Vec<usize>,
    rowval: Vec<usize>,
    /// for each input entry, its position in nzval (duplicates accumulate)
    pos: Vec<usize>,
}

impl Pattern {
    pub fn new(m: usize, n: usize, entries: &[(usize, usize)]) -> Self {
        let mut idx: Vec<usize> = (0..entries.len()).collect();
        idx.sort_by_key(|&k| (entries[k].1, entries[k].0));
        let mut colptr = vec![0usize; n + 1];
        let mut rowval = Vec::with_capacity(entries.len());
        let mut pos = vec![0usize; entries.len()];
        let mut last: Option<(usize, usize)> = None;
        for &k in &idx {
            let (r, c) = entries[k];
            if last != Some((r, c)) {
                rowval.push(r);
                colptr[c + 1] += 1;
                last = Some((r, c));
            }
            pos[k] = rowval.len() - 1;
        }
        for c in 0..n {
            colptr[c + 1] += colptr[c];
        }
        Pattern {
            m,
            n,
            colptr,
            rowval,
            pos,
        }
    }
    pub fn matrix(&self, values: &[f64]) -> CscMatrix<f64> {
        let mut nz = vec![0.0; self.rowval.len()];
        for (k, &p) in self.pos.iter().enumerate() {
            nz[p] += values[k];
        }
        CscMatrix::new(self.m, self.n, self.colptr.clone(), self.rowval.clone(), nz)
    }
}

/// Clarabel's settings for every QP: its default tolerances (1e-8 on the gap and the
/// residuals) and iterative refinement.
///
/// Rule for two cheaper variants (issue 15: "looser QP tolerances far from the
/// solution"), written before either was run on the paper cases (seen before, the
/// clean fastest outbound from one start at 80 nodes: Clarabel's iterative
/// refinement, its residual products and solves, is about a third of its time; with
/// refinement tolerances 1e-10 instead of 1e-13 / 1e-12 each QP took 33 against 43 ms
/// but the solve 25 SQP iterations against 22): (1) gap and feasibility tolerances
/// `clamp(1e-2 max(KKT, violation), 1e-8, 1e-5)` at the current iterate; (2) (1) with
/// the refinement's tolerances at 1e-10. One replaces the defaults if, over the five
/// paper cases each solved by the default multi-start at 80 nodes, (a) no reported
/// objective is higher than today's by more than 1e-4 relative, (b) at 24 nodes the
/// number of cases where IPOPT's best from the same starts is lower
/// (`tests/python/test_global_quality.py`) does not grow (one today), and (c) the
/// summed wall time at 80 nodes (two cores, alternated) is at most 0.85 times
/// today's; of two that pass, the faster.
///
/// Measured (session 18, a local build; two cores): **neither adopted**. At 24 nodes
/// (1) reports 1.46258, 2.46046, 44.21208, 53.90936, 6.01663 (IPOPT lower on one
/// case, as today), (2) the same but flaps+slats 8.22637 against IPOPT's 6.841, so
/// (2) fails (b). At 80 nodes (1) reports the same optima (the fastest inbound lower,
/// 2.43468 against 2.43516) in 592 against 507 SQP iterations on that case; summed
/// wall of two alternated rounds 54.2, 47.4 s today against 50.4, 59.3 s: 1.08 x,
/// (c) fails (the solver threads' summed time 230 against 233 s).
///
/// Rule for Clarabel's supernodal LDL factorisation (issue 15: "a structure-exploiting
/// linear solve of the banded KKT system is welcome where Clarabel allows it"; Clarabel's
/// `faer-sparse` feature, `direct_solve_method = "faer"` with `max_threads = 1` so that
/// each solve stays on one core), written before it was run on any QP of the project:
/// it replaces QDLDL (today's, Clarabel's default) if, over the five paper cases each
/// solved by the default multi-start at 80 nodes, (a) no reported objective is higher
/// than today's by more than 1e-4 relative, (b) at 24 nodes the number of cases where
/// IPOPT's best from the same starts is lower (`tests/python/test_global_quality.py`)
/// does not grow, and (c) the summed wall time at 80 nodes (two cores, two alternated
/// rounds) is at most 0.85 times today's; and (d) the fresh-clone CI stays within 25
/// minutes with the larger build.
///
/// Measured (session 19, a local build, two cores, `examples/transition.rs`, two
/// alternated rounds): **not adopted**. Summed wall of the five cases 43.8 / 42.5 s
/// (QDLDL) against 46.6 / 46.7 s (faer): 1.08 x, (c) fails; the QP time per SQP
/// iteration falls by only ~9 % (outbound clean fastest 21.9 -> 19.9 ms: on this
/// ~3 800-row banded KKT system the factorisation's supernodes are small), while the
/// changed round-off moves the SQP's path (fastest inbound 507 -> 617 iterations, J
/// 2.43516 -> 2.43474; flaps+slats flat 10.64991 -> 10.65326, 3.1e-4 relative
/// higher, so (a) fails too). The build (faer and its dependencies) took 2 min 40 s
/// from scratch on the two cores.
///
/// `refine`: Clarabel's iterative refinement of each KKT solve (its default, on);
/// [`crate::sqp::SqpSettings::qp_refinement_below_kkt`] says when the SQP turns it off.
fn settings(refine: bool) -> DefaultSettings<f64> {
    DefaultSettingsBuilder::default()
        .verbose(false)
        .presolve_enable(false)
        .input_sparse_dropzeros(false)
        .max_iter(100)
        .iterative_refinement_enable(refine)
        .build()
        .expect("valid Clarabel settings")
}

/// The QP subproblem of one NLP, reused across SQP iterations.
pub struct QpSubproblem {
    n: usize,
    me: usize,
    mi: usize,
    p_pattern: Pattern,
    a_pattern: Pattern,
    jac_rows: Vec<usize>,
    lo_idx: Vec<usize>,
    hi_idx: Vec<usize>,
    solver: Option<DefaultSolver<f64>>,
    /// the predicted active set's corrections per QP (0: every QP solved in full)
    active_set_tries: usize,
    /// per constraint row after the equalities: whether it was active in the last QP
    /// solved (`z > s` in Clarabel's solution, or the equality QP's verified set)
    active: Option<Vec<bool>>,
    /// QPs solved by a predicted active set, and QPs where one was tried
    pub active_set_counts: (usize, usize),
    elastic: Option<(Pattern, Pattern)>,
    cones: Vec<SupportedConeT<f64>>,
    /// Clarabel's iterative refinement on (the default) or off
    refine: bool,
    /// accumulated Clarabel time, s
    pub time_s: f64,
}

impl std::fmt::Debug for QpSubproblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "QpSubproblem(n {}, m_eq {}, m_ineq {})",
            self.n, self.me, self.mi
        )
    }
}

impl QpSubproblem {
    /// `hess` lists the upper-triangle (row <= col) entries of B; `jac` the
    /// constraint Jacobian entries (rows: equalities then inequalities); `lo_idx` and
    /// `hi_idx` the variables with a finite lower / upper bound (only those get box rows).
    pub fn new(
        n: usize,
        me: usize,
        mi: usize,
        hess: &[(usize, usize)],
        jac: &[(usize, usize)],
        lo_idx: Vec<usize>,
        hi_idx: Vec<usize>,
    ) -> Self {
        let p_pattern = Pattern::new(n, n, hess);
        // A = [J_e; -J_i; -I_lo; I_hi]
        let mut a: Vec<(usize, usize)> = jac.to_vec();
        let nb = lo_idx.len() + hi_idx.len();
        for (k, &i) in lo_idx.iter().enumerate() {
            a.push((me + mi + k, i));
        }
        for (k, &i) in hi_idx.iter().enumerate() {
            a.push((me + mi + lo_idx.len() + k, i));
        }
        let a_pattern = Pattern::new(me + mi + nb, n, &a);
        let cones = vec![
            SupportedConeT::ZeroConeT(me),
            SupportedConeT::NonnegativeConeT(mi + nb),
        ];
        QpSubproblem {
            n,
            me,
            mi,
            p_pattern,
            a_pattern,
            jac_rows: jac.iter().map(|e| e.0).collect(),
            lo_idx,
            hi_idx,
            solver: None,
            active_set_tries: 0,
            active: None,
            active_set_counts: (0, 0),
            elastic: None,
            cones,
            refine: true,
            time_s: 0.0,
        }
    }

    /// Values of the constraint rows' Jacobian part: inequality rows enter as -J_i.
    fn signed_jacobian(&self, jac_vals: &[f64]) -> Vec<f64> {
        jac_vals
            .iter()
            .zip(&self.jac_rows)
            .map(|(&v, &r)| if r >= self.me { -v } else { v })
            .collect()
    }

    /// Solves the QP at one iterate (values in the structures given to [`QpSubproblem::new`]).
    #[allow(clippy::too_many_arguments)]
    pub fn solve(
        &mut self,
        hess_vals: &[f64],
        grad: &[f64],
        jac_vals: &[f64],
        c_eq: &[f64],
        g_ineq: &[f64],
        d_lo: &[f64],
        d_hi: &[f64],
    ) -> QpSolution {
        let t0 = std::time::Instant::now();
        let p = self.p_pattern.matrix(hess_vals);
        let mut av = self.signed_jacobian(jac_vals);
        av.extend(std::iter::repeat_n(-1.0, self.lo_idx.len()));
        av.extend(std::iter::repeat_n(1.0, self.hi_idx.len()));
        let a = self.a_pattern.matrix(&av);
        let mut b = Vec::with_capacity(self.me + self.mi + self.lo_idx.len() + self.hi_idx.len());
        b.extend(c_eq.iter().map(|v| -v));
        b.extend_from_slice(g_ineq);
        b.extend(self.lo_idx.iter().map(|&i| -d_lo[i]));
        b.extend(self.hi_idx.iter().map(|&i| d_hi[i]));
        let q = grad.to_vec();
        if let Some(mut act) = self.active.take() {
            self.active_set_counts.1 += 1;
            for _ in 0..self.active_set_tries {
                match self.solve_on_active_set(&p, &q, &a, &b, &act) {
                    Ok(sol) => {
                        self.active_set_counts.0 += 1;
                        self.active = Some(act);
                        self.time_s += t0.elapsed().as_secs_f64();
                        return sol;
                    }
                    Err(Some(next)) => act = next,
                    Err(None) => break,
                }
            }
        }
        // a solver built on this QP's own values, so equilibrated on them: updating the
        // values of a solver keeps the first QP's equilibration, and on the flat inbound
        // transitions the QPs then hit Clarabel's iteration limit or came back almost
        // solved (measured: with slats, 2 QPs in 3 inaccurate; rebuilt, all solved in
        // 23..25 interior-point iterations on average, at the same time per QP)
        self.solver = DefaultSolver::new(&p, &q, &a, &b, &self.cones, settings(self.refine)).ok();
        let out = match self.solver.as_mut() {
            None => QpSolution {
                status: QpStatus::Failed,
                d: vec![0.0; self.n],
                lambda: vec![0.0; self.me],
                mu: vec![0.0; self.mi],
                mu_lo: vec![0.0; self.n],
                mu_hi: vec![0.0; self.n],
                iterations: 0,
            },
            Some(s) => {
                s.solve();
                let sol = &s.solution;
                let status = match sol.status {
                    SolverStatus::Solved | SolverStatus::AlmostSolved => QpStatus::Solved,
                    SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                        QpStatus::Infeasible
                    }
                    SolverStatus::MaxIterations | SolverStatus::InsufficientProgress
                        if sol.x.iter().all(|v| v.is_finite()) =>
                    {
                        QpStatus::Inaccurate
                    }
                    _ => QpStatus::Failed,
                };
                let z = &sol.z;
                let (me, mi) = (self.me, self.mi);
                let (mu_lo, mu_hi) =
                    bound_multipliers(me + mi, self.n, &self.lo_idx, &self.hi_idx, z);
                // the prediction for the next QP, kept only where one will be tried
                self.active = (self.active_set_tries > 0 && status == QpStatus::Solved)
                    .then(|| (me..z.len()).map(|r| z[r] > sol.s[r]).collect());
                QpSolution {
                    status,
                    d: sol.x.clone(),
                    lambda: z[..me].to_vec(),
                    mu: z[me..me + mi].to_vec(),
                    mu_lo,
                    mu_hi,
                    iterations: sol.iterations,
                }
            }
        };
        self.time_s += t0.elapsed().as_secs_f64();
        out
    }

    /// The QP on a predicted active set (see [`TrustRegionQp::with_active_set_tries`]):
    /// the equality rows and the predicted active rows as equalities (Clarabel's zero
    /// cone), every other row dropped. Its solution is returned if it satisfies every
    /// dropped row and every active row's multiplier is non-negative (each to 1e-9,
    /// relative to the row's bound and to the largest multiplier): it is then a KKT
    /// point of the convex QP, so its solution. Otherwise the set corrected by the
    /// primal-dual active-set rule (rows with a negative multiplier leave, violated
    /// rows enter) is returned, or `None` where Clarabel did not solve the equality QP.
    fn solve_on_active_set(
        &self,
        p: &CscMatrix<f64>,
        q: &[f64],
        a: &CscMatrix<f64>,
        b: &[f64],
        act: &[bool],
    ) -> Result<QpSolution, Option<Vec<bool>>> {
        let me = self.me;
        let keep = |r: usize| r < me || act[r - me];
        let mut new_row = vec![usize::MAX; a.m];
        let mut m = 0;
        for (r, slot) in new_row.iter_mut().enumerate() {
            if keep(r) {
                *slot = m;
                m += 1;
            }
        }
        let mut colptr = Vec::with_capacity(a.n + 1);
        colptr.push(0);
        let (mut rowval, mut nzval) = (Vec::new(), Vec::new());
        for c in 0..a.n {
            for k in a.colptr[c]..a.colptr[c + 1] {
                if new_row[a.rowval[k]] != usize::MAX {
                    rowval.push(new_row[a.rowval[k]]);
                    nzval.push(a.nzval[k]);
                }
            }
            colptr.push(rowval.len());
        }
        let ae = CscMatrix::new(m, a.n, colptr, rowval, nzval);
        let be: Vec<f64> = (0..a.m).filter(|&r| keep(r)).map(|r| b[r]).collect();
        let cones = [SupportedConeT::ZeroConeT(m)];
        let Ok(mut solver) = DefaultSolver::new(p, q, &ae, &be, &cones, settings(self.refine))
        else {
            return Err(None);
        };
        solver.solve();
        let sol = &solver.solution;
        if sol.status != SolverStatus::Solved || !sol.x.iter().all(|v| v.is_finite()) {
            return Err(None);
        }
        let mut ad = vec![0.0; a.m];
        for (c, &dc) in sol.x.iter().enumerate() {
            for k in a.colptr[c]..a.colptr[c + 1] {
                ad[a.rowval[k]] += a.nzval[k] * dc;
            }
        }
        let z_max = sol.z.iter().fold(1.0f64, |t, v| t.max(v.abs()));
        let mut z = vec![0.0; a.m];
        let mut next = act.to_vec();
        let mut changed = false;
        for r in 0..a.m {
            if keep(r) {
                z[r] = sol.z[new_row[r]];
                if r >= me && z[r] < -1e-9 * z_max {
                    next[r - me] = false;
                    changed = true;
                }
            } else if b[r] - ad[r] < -1e-9 * b[r].abs().max(1.0) {
                next[r - me] = true;
                changed = true;
            }
        }
        if changed {
            return Err(Some(next));
        }
        // the active rows' multipliers, verified non-negative to round-off, made so
        for v in &mut z[me..] {
            *v = v.max(0.0);
        }
        let (mu_lo, mu_hi) =
            bound_multipliers(me + self.mi, self.n, &self.lo_idx, &self.hi_idx, &z);
        Ok(QpSolution {
            status: QpStatus::Solved,
            d: sol.x.clone(),
            lambda: z[..me].to_vec(),
            mu: z[me..me + self.mi].to_vec(),
            mu_lo,
            mu_hi,
            iterations: sol.iterations,
        })
    }

    /// The elastic QP: slacks `p, q >= 0` on the equalities (`J_e d + c = p - q`) and
    /// `t >= 0` on the inequalities (`g + J_i d + t >= 0`), cost `nu * sum(p + q + t)`.
    /// Returns the step part and the elastic multipliers.
    #[allow(clippy::too_many_arguments)]
    pub fn solve_elastic(
        &mut self,
        hess: &[(usize, usize)],
        hess_vals: &[f64],
        grad: &[f64],
        jac: &[(usize, usize)],
        jac_vals: &[f64],
        c_eq: &[f64],
        g_ineq: &[f64],
        d_lo: &[f64],
        d_hi: &[f64],
        nu: f64,
    ) -> QpSolution {
        let t0 = std::time::Instant::now();
        let (n, me, mi) = (self.n, self.me, self.mi);
        let ne = n + 2 * me + mi; // d, p, q, t
        if self.elastic.is_none() {
            let mut hp = hess.to_vec();
            for k in n..ne {
                hp.push((k, k)); // tiny regularisation keeps P's pattern fixed
            }
            let mut a: Vec<(usize, usize)> = jac.to_vec();
            for i in 0..me {
                a.push((i, n + i));
                a.push((i, n + me + i));
            }
            for i in 0..mi {
                a.push((me + i, n + 2 * me + i));
            }
            for i in 0..n {
                a.push((me + mi + i, i));
                a.push((me + mi + n + i, i));
            }
            for k in 0..(2 * me + mi) {
                a.push((me + mi + 2 * n + k, n + k));
            }
            let pp = Pattern::new(ne, ne, &hp);
            let ap = Pattern::new(me + mi + 2 * n + 2 * me + mi, ne, &a);
            self.elastic = Some((pp, ap));
        }
        let (pp, ap) = self.elastic.as_ref().expect("built above");
        let mut hv = hess_vals.to_vec();
        hv.extend(std::iter::repeat_n(1e-8, ne - n));
        // values in the order the pattern was given: J, equality slacks (p, q), inequality
        // slacks, box rows (lower, upper per variable), slack sign rows
        let mut av: Vec<f64> = jac
            .iter()
            .zip(jac_vals)
            .map(|(&(r, _), &v)| if r >= me { -v } else { v })
            .collect();
        for _ in 0..me {
            av.push(-1.0);
            av.push(1.0);
        }
        av.extend(std::iter::repeat_n(-1.0, mi));
        for _ in 0..n {
            av.push(-1.0);
            av.push(1.0);
        }
        av.extend(std::iter::repeat_n(-1.0, 2 * me + mi));
        let pm = pp.matrix(&hv);
        let am = ap.matrix(&av);
        let mut b = Vec::new();
        b.extend(c_eq.iter().map(|v| -v));
        b.extend_from_slice(g_ineq);
        for i in 0..n {
            b.push(-d_lo[i]);
        }
        for i in 0..n {
            b.push(d_hi[i]);
        }
        b.extend(std::iter::repeat_n(0.0, 2 * me + mi));
        let mut q = grad.to_vec();
        q.extend(std::iter::repeat_n(nu, 2 * me + mi));
        // a solver of its own each time, equilibrated on this QP's data (the elastic QP
        // is rare, and a solver built once on placeholder values and updated keeps the
        // placeholder's equilibration: measured, it reported the bounded elastic QP
        // dual infeasible after one iteration)
        let cones = vec![
            SupportedConeT::ZeroConeT(me),
            SupportedConeT::NonnegativeConeT(mi + 2 * n + 2 * me + mi),
        ];
        let mut s = match DefaultSolver::new(&pm, &q, &am, &b, &cones, settings(self.refine)) {
            Ok(s) => s,
            Err(_) => {
                self.time_s += t0.elapsed().as_secs_f64();
                return QpSolution {
                    status: QpStatus::Failed,
                    d: vec![0.0; n],
                    lambda: vec![0.0; me],
                    mu: vec![0.0; mi],
                    mu_lo: vec![0.0; n],
                    mu_hi: vec![0.0; n],
                    iterations: 0,
                };
            }
        };
        s.solve();
        let status = match s.solution.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => QpStatus::Solved,
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                QpStatus::Infeasible
            }
            SolverStatus::MaxIterations | SolverStatus::InsufficientProgress
                if s.solution.x.iter().all(|v| v.is_finite()) =>
            {
                QpStatus::Inaccurate
            }
            _ => QpStatus::Failed,
        };
        let sol = &s.solution;
        let z = &sol.z;
        let out = QpSolution {
            status,
            d: sol.x[..n].to_vec(),
            lambda: z[..me].to_vec(),
            mu: z[me..me + mi].to_vec(),
            mu_lo: vec![0.0; n],
            mu_hi: vec![0.0; n],
            iterations: sol.iterations,
        };
        self.time_s += t0.elapsed().as_secs_f64();
        out
    }
}

/// The bound multipliers per variable (lower, upper) from Clarabel's duals `z` of the
/// rows `[J_e; -J_i; -I_lo; I_hi]`, the box rows from `base` on (zero where a variable
/// has no row).
fn bound_multipliers(
    base: usize,
    n: usize,
    lo_idx: &[usize],
    hi_idx: &[usize],
    z: &[f64],
) -> (Vec<f64>, Vec<f64>) {
    let mut mu_lo = vec![0.0; n];
    let mut mu_hi = vec![0.0; n];
    for (k, &i) in lo_idx.iter().enumerate() {
        mu_lo[i] = z[base + k];
    }
    for (k, &i) in hi_idx.iter().enumerate() {
        mu_hi[i] = z[base + lo_idx.len() + k];
    }
    (mu_lo, mu_hi)
}

/// `(n, m_eq, m_ineq, Hessian pattern, Jacobian pattern)`.
type FullQpParts = (
    usize,
    usize,
    usize,
    Vec<(usize, usize)>,
    Vec<(usize, usize)>,
);

/// The SQP's QP with its box trust region, built so that the trust region costs rows
/// only where it binds.
///
/// Every variable's step is limited to the trust radius, but most of the transition's
/// variables (speeds, pitch rate, position, control rates) have no bounds of their own,
/// and a trust-region row for each doubles the QP's inequality rows (at 80 nodes 1 120
/// of 2 921) and, measured, more than doubles Clarabel's time per QP. So the QP is
/// first solved with box rows only for the variables with a finite bound (the
/// *reduced* QP, where those rows carry the trust region too); if its step stays
/// within the trust region in every other variable, it is the solution of the full QP
/// as well (the QP is convex, and the omitted rows are inactive there), and is
/// returned. Otherwise the full QP, with a box row for every variable, is solved.
/// An infeasible reduced QP means an infeasible full one (it has fewer constraints).
pub struct TrustRegionQp {
    reduced: QpSubproblem,
    full: Option<QpSubproblem>,
    /// what the full QP is built from, on first need
    parts: FullQpParts,
    /// variables without a finite lower / upper bound (no row in the reduced QP)
    free_lo: Vec<usize>,
    free_hi: Vec<usize>,
    /// how many QPs were solved, and how many of them needed the full QP
    pub counts: (usize, usize),
    active_set_tries: usize,
    /// Clarabel's iterative refinement, for both QPs (see [`TrustRegionQp::set_refinement`])
    refine: bool,
}

impl std::fmt::Debug for TrustRegionQp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "TrustRegionQp({:?}, {} free variables)",
            self.reduced,
            self.free_lo.len()
        )
    }
}

impl TrustRegionQp {
    /// `lo` and `hi` are the variables' own bounds (infinite where there is none).
    pub fn new(
        n: usize,
        me: usize,
        mi: usize,
        hess: &[(usize, usize)],
        jac: &[(usize, usize)],
        lo: &[f64],
        hi: &[f64],
    ) -> Self {
        let lo_idx: Vec<usize> = (0..n).filter(|&i| lo[i].is_finite()).collect();
        let hi_idx: Vec<usize> = (0..n).filter(|&i| hi[i].is_finite()).collect();
        let free_lo = (0..n).filter(|&i| !lo[i].is_finite()).collect();
        let free_hi = (0..n).filter(|&i| !hi[i].is_finite()).collect();
        TrustRegionQp {
            reduced: QpSubproblem::new(n, me, mi, hess, jac, lo_idx, hi_idx),
            full: None,
            parts: (n, me, mi, hess.to_vec(), jac.to_vec()),
            free_lo,
            free_hi,
            counts: (0, 0),
            active_set_tries: 0,
            refine: true,
        }
    }

    /// Clarabel's iterative refinement of its KKT solves on (the default) or off for
    /// every QP from now on: the reduced and the elastic QP at once, the full QP when
    /// it is next solved.
    pub fn set_refinement(&mut self, on: bool) {
        self.refine = on;
        self.reduced.refine = on;
    }

    /// Each QP first solved on a predicted active set, the last QP's, corrected at most
    /// `tries` times (0, the default: every QP by Clarabel's interior-point method on
    /// all its rows; see [`crate::sqp::SqpSettings::active_set_tries`]). The
    /// equality QPs are Clarabel's too (zero cones only, solved in one factorisation).
    pub fn with_active_set_tries(mut self, tries: usize) -> Self {
        self.active_set_tries = tries;
        self.reduced.active_set_tries = tries;
        self
    }

    /// [`TrustRegionQp::with_active_set_tries`] for every QP from now on (the full QP
    /// too, once built).
    pub fn set_active_set_tries(&mut self, tries: usize) {
        self.active_set_tries = tries;
        self.reduced.active_set_tries = tries;
        if let Some(f) = self.full.as_mut() {
            f.active_set_tries = tries;
        }
    }

    /// QPs solved on a predicted active set, and QPs where one was tried (both QPs).
    pub fn active_set_counts(&self) -> (usize, usize) {
        let f = self.full.as_ref().map_or((0, 0), |f| f.active_set_counts);
        let r = self.reduced.active_set_counts;
        (r.0 + f.0, r.1 + f.1)
    }

    /// Time in Clarabel, s (both QPs).
    pub fn time_s(&self) -> f64 {
        self.reduced.time_s + self.full.as_ref().map_or(0.0, |f| f.time_s)
    }

    /// Solves the QP with the box `d_lo <= d <= d_hi` on every variable (the bounds and
    /// the trust region): see the type's docs.
    #[allow(clippy::too_many_arguments)]
    pub fn solve(
        &mut self,
        hess_vals: &[f64],
        grad: &[f64],
        jac_vals: &[f64],
        c_eq: &[f64],
        g_ineq: &[f64],
        d_lo: &[f64],
        d_hi: &[f64],
    ) -> QpSolution {
        self.counts.0 += 1;
        let sol = self
            .reduced
            .solve(hess_vals, grad, jac_vals, c_eq, g_ineq, d_lo, d_hi);
        // a step within the box to the QP's own tolerance
        let slack = |w: f64| 1e-7 * w.abs().max(1.0);
        let inside = self
            .free_lo
            .iter()
            .all(|&i| sol.d[i] >= d_lo[i] - slack(d_lo[i]))
            && self
                .free_hi
                .iter()
                .all(|&i| sol.d[i] <= d_hi[i] + slack(d_hi[i]));
        match sol.status {
            QpStatus::Infeasible => return sol,
            QpStatus::Solved | QpStatus::Inaccurate if inside => return sol,
            _ => {}
        }
        self.counts.1 += 1;
        let full = self.full.get_or_insert_with(|| {
            let (n, me, mi, hess, jac) = &self.parts;
            let mut full = QpSubproblem::new(
                *n,
                *me,
                *mi,
                hess,
                jac,
                (0..*n).collect(),
                (0..*n).collect(),
            );
            full.active_set_tries = self.active_set_tries;
            full
        });
        full.refine = self.refine;
        full.solve(hess_vals, grad, jac_vals, c_eq, g_ineq, d_lo, d_hi)
    }

    /// The QP whose [`QpSubproblem::solve_elastic`] gives the elastic steps (the
    /// elastic QP has rows of its own for every variable's box).
    pub fn elastic(&mut self) -> &mut QpSubproblem {
        &mut self.reduced
    }
}
