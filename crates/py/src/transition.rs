//! Optimal transitions and the transition NLP for other solvers.
use crate::prelude::*;
use tailsit_transition::nlp::Nlp;

/// Two arrays (equalities, inequalities).
pub(crate) type ArrayPair<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

pub(crate) fn parse_transition(
    direction: &str,
    weights: &Bound<'_, PyAny>,
    speed_m_s: f64,
    nodes: usize,
    t_f_guess_s: f64,
) -> PyResult<tailsit_transition::TransitionSettings> {
    let dir: tailsit_transition::Direction = direction.parse().map_err(input_err)?;
    let w: tailsit_transition::Weights = if let Ok(s) = weights.extract::<String>() {
        s.parse().map_err(input_err)?
    } else {
        let v: Vec<f64> = weights
            .extract()
            .map_err(|_| input_err("weights: 'fastest', 'flat' or four numbers"))?;
        v.iter()
            .map(|x| x.to_string())
            .collect::<Vec<_>>()
            .join(",")
            .parse()
            .map_err(input_err)?
    };
    Ok(tailsit_transition::TransitionSettings {
        direction: dir,
        weights: w,
        speed_m_s: finite("speed_m_s", speed_m_s)?,
        nodes,
        t_f_guess_s: finite("t_f_guess_s", t_f_guess_s)?,
        ..Default::default()
    })
}

/// Solves an optimal transition with the built-in SQP. `direction`: "outbound" or
/// "inbound"; `weights`: "fastest", "flat" or (w1, w2, w3, w4); `t_f_guess_s` and
/// `start_factors` (default `START_FACTORS`): the starts' final-time guesses,
/// `t_f_guess_s` times each factor (`[1.0]`: one start). Several starts are solved on
/// 24 intervals; with more `nodes`, the best of them is refined on the solve's mesh
/// beside the first start (`COARSE_NODES`), those two with the objective's element
/// Hessians (a generalised Gauss-Newton Hessian; `FINE_HESSIAN` in the Rust docs).
/// Returns time histories (arrays, SI),
/// status, iterations, timings and "starts" (each solve's name, status, objective,
/// t_f_s and iterations: the coarse starts, their re-timed solves, then the solves on
/// the solve's mesh; the result is the best of the solves on the solve's mesh).
/// `hessian`: how the SQP makes the Hessian's negative curvature positive, "mirror"
/// (the default), "adaptive" (faster on the paper's cases, possibly another local
/// optimum), "clip" or "shared". `restoration_iterations`: the SQP's feasibility-
/// restoration phase after a failed line search, at most this many iterations (0, the
/// default: none). `stall_iterations`: consecutive elastic SQP iterations after which
/// a solve whose violation has not fallen by 10 % over them ends as "stalled" (0:
/// never). `active_set_tries`: each QP of every solve first solved on the previous
/// QP's active set, corrected at most this many times (0, the default: none, but each
/// start of a multi-start is also solved with COARSE_ACTIVE_SET_TRIES; with k > 0 the
/// starts are solved once, all with k: faster, but other optima). `retime_rounds`
/// (default `RETIME_ROUNDS`): rounds of the multi-start's re-timed local search on its
/// coarse mesh (the best coarse optimum re-timed by `RETIME_MOVES` and solved again
/// while that lowers it; then one round of the one-interval moves on the solve's own
/// mesh, `FINE_RETIME_ROUNDS`; 0: none). `qp_refinement_below_kkt`: Clarabel's
/// iterative refinement only in the QPs of iterates whose KKT measure is at or below
/// this (None, the default: `FINE_QP_REFINEMENT_BELOW_KKT`, 1e-4, on a multi-start's
/// fine mesh and in a single solve, every QP in the coarse starts; `float("inf")`: in
/// every QP). `qp_active_set_below_kkt`: the QPs of iterates whose KKT measure is at or
/// below this first tried on the last QP's active set (`active_set_tries` corrections,
/// or 6), in every solve (None, the default: `SINGLE_QP_ACTIVE_SET_BELOW_KKT`, 1e-1, in
/// a single solve where `active_set_tries` is 0, never in a multi-start; 0.0: never).
/// Raises SolverError
/// only on bad problems; a
/// non-converged SQP is reported in "status" with the best iterate.
#[pyfunction]
#[pyo3(signature = (vehicle, direction = "outbound", weights = None, speed_m_s = 16.0, nodes = 80, t_f_guess_s = 5.0, start_factors = None, hessian = "mirror", restoration_iterations = 0, stall_iterations = 20, active_set_tries = 0, retime_rounds = None, qp_refinement_below_kkt = None, qp_active_set_below_kkt = None))]
pub(crate) fn transition<'py>(
    py: Python<'py>,
    vehicle: &Vehicle,
    direction: &str,
    weights: Option<Bound<'py, PyAny>>,
    speed_m_s: f64,
    nodes: usize,
    t_f_guess_s: f64,
    start_factors: Option<Vec<f64>>,
    hessian: &str,
    restoration_iterations: usize,
    stall_iterations: usize,
    active_set_tries: usize,
    retime_rounds: Option<usize>,
    qp_refinement_below_kkt: Option<f64>,
    qp_active_set_below_kkt: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let convexify: tailsit_transition::sqp::Convexify =
        hessian.parse().map_err(crate::errors::input_err)?;
    let w = weights.unwrap_or_else(|| pyo3::types::PyString::new(py, "fastest").into_any());
    let s = parse_transition(direction, &w, speed_m_s, nodes, t_f_guess_s)?;
    let factors =
        start_factors.unwrap_or_else(|| tailsit_transition::solve::START_FACTORS.to_vec());
    let veh = vehicle.inner.clone();
    let r = interruptible(py, |cancel| {
        tailsit_transition::solve_transition_from(
            &*veh,
            s,
            tailsit_transition::SqpSettings {
                convexify,
                restoration_max_iter: restoration_iterations,
                stall_iterations,
                active_set_tries,
                retime_rounds: retime_rounds.unwrap_or(tailsit_transition::solve::RETIME_ROUNDS),
                qp_refinement_below_kkt,
                qp_active_set_below_kkt,
                ..Default::default()
            },
            &factors,
            &mut |_| {},
            Some(cancel),
        )
    })?
    .map_err(py_err)?;
    let d = PyDict::new(py);
    d.set_item("status", r.status.name())?;
    d.set_item("status_detail", r.status.to_string())?;
    d.set_item("iterations", r.iterations)?;
    d.set_item("t_f_s", r.t_f_s)?;
    d.set_item("objective", r.objective)?;
    d.set_item("violation", r.violation)?;
    d.set_item("kkt", r.kkt)?;
    d.set_item("solve_time_s", r.time_s)?;
    d.set_item("qp_time_s", r.qp_time_s)?;
    d.set_item("qp_solves", r.qp_solves)?;
    d.set_item("qp_active_set_solves", r.qp_active_set_solves)?;
    d.set_item("eval_time_s", r.eval_time_s)?;
    d.set_item("x", r.x.clone().into_pyarray(py))?;
    let starts = pyo3::types::PyList::empty(py);
    for st in &r.starts {
        let e = PyDict::new(py);
        e.set_item("name", &st.name)?;
        e.set_item("status", st.status.name())?;
        e.set_item("objective", st.objective)?;
        e.set_item("t_f_s", st.t_f_s)?;
        e.set_item("iterations", st.iterations)?;
        starts.append(e)?;
    }
    d.set_item("starts", starts)?;
    let col = |f: &dyn Fn(&tailsit_transition::solve::Node) -> f64| {
        r.nodes.iter().map(f).collect::<Vec<f64>>()
    };
    d.set_item("time_s", col(&|n| n.time_s).into_pyarray(py))?;
    for (i, name) in State::NAMES.iter().enumerate() {
        d.set_item(*name, col(&|n| n.state.0[i]).into_pyarray(py))?;
    }
    d.set_item(
        "elevator_rad",
        col(&|n| n.control.elevator_rad()).into_pyarray(py),
    )?;
    d.set_item(
        "throttle_v",
        col(&|n| n.control.throttle_v()).into_pyarray(py),
    )?;
    d.set_item(
        "alpha_wing_immersed_rad",
        col(&|n| n.diag.alpha_wing_immersed_rad).into_pyarray(py),
    )?;
    d.set_item(
        "alpha_tail_rad",
        col(&|n| n.diag.alpha_tail_rad).into_pyarray(py),
    )?;
    d.set_item(
        "climb_rate_m_s",
        col(&|n| n.state.climb_rate_m_s()).into_pyarray(py),
    )?;
    Ok(d)
}

/// The transition NLP the built-in SQP solves, for use with other solvers
/// (scipy.optimize.minimize(method="SLSQP"), IPOPT): `min f(x)` subject to
/// `c(x) = 0`, `g(x) >= 0`, `lo <= x <= hi`, in scaled variables.
#[pyclass(module = "tailsit")]
pub(crate) struct TransitionNlp {
    inner: tailsit_transition::TransitionNlp,
}

#[pymethods]
impl TransitionNlp {
    #[new]
    #[pyo3(signature = (vehicle, direction = "outbound", weights = None, speed_m_s = 16.0, nodes = 80, t_f_guess_s = 5.0))]
    fn new(
        py: Python<'_>,
        vehicle: &Vehicle,
        direction: &str,
        weights: Option<Bound<'_, PyAny>>,
        speed_m_s: f64,
        nodes: usize,
        t_f_guess_s: f64,
    ) -> PyResult<Self> {
        let w = weights.unwrap_or_else(|| pyo3::types::PyString::new(py, "fastest").into_any());
        let s = parse_transition(direction, &w, speed_m_s, nodes, t_f_guess_s)?;
        let veh = vehicle.inner.clone();
        let inner = py
            .detach(|| tailsit_transition::TransitionNlp::new(&*veh, s))
            .map_err(py_err)?;
        Ok(TransitionNlp { inner })
    }
    /// Number of variables.
    #[getter]
    fn n(&self) -> usize {
        self.inner.n()
    }
    /// Number of equality constraints.
    #[getter]
    fn m_eq(&self) -> usize {
        self.inner.m_eq()
    }
    /// Number of inequality constraints (g >= 0).
    #[getter]
    fn m_ineq(&self) -> usize {
        self.inner.m_ineq()
    }
    /// Initial guess (from the trim manifold).
    fn initial_guess<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.initial_guess().into_pyarray(py)
    }
    /// (lower, upper) variable bounds (+-inf where unbounded).
    fn bounds<'py>(
        &self,
        py: Python<'py>,
    ) -> (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>) {
        let (lo, hi) = self.inner.bounds();
        (lo.into_pyarray(py), hi.into_pyarray(py))
    }
    /// Objective (11).
    fn objective(&self, x: Bound<'_, PyAny>) -> PyResult<f64> {
        let x = self.check(&x)?;
        Ok(self.inner.objective(&x))
    }
    /// Objective gradient.
    fn gradient<'py>(
        &self,
        py: Python<'py>,
        x: Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let x = self.check(&x)?;
        let mut g = vec![0.0; x.len()];
        self.inner.gradient(&x, &mut g);
        Ok(g.into_pyarray(py))
    }
    /// Constraints: (equalities, inequalities >= 0).
    fn constraints<'py>(&self, py: Python<'py>, x: Bound<'py, PyAny>) -> PyResult<ArrayPair<'py>> {
        let x = self.check(&x)?;
        let mut e = vec![0.0; self.inner.m_eq()];
        let mut i = vec![0.0; self.inner.m_ineq()];
        let nlp = &self.inner;
        py.detach(|| nlp.constraints(&x, &mut e, &mut i));
        Ok((e.into_pyarray(py), i.into_pyarray(py)))
    }
    /// Sparse Jacobian structure: (rows, cols) arrays; rows 0..m_eq are equalities.
    fn jacobian_structure<'py>(
        &self,
        py: Python<'py>,
    ) -> (Bound<'py, PyArray1<i64>>, Bound<'py, PyArray1<i64>>) {
        let s = self.inner.jacobian_structure();
        (
            s.iter()
                .map(|e| e.0 as i64)
                .collect::<Vec<_>>()
                .into_pyarray(py),
            s.iter()
                .map(|e| e.1 as i64)
                .collect::<Vec<_>>()
                .into_pyarray(py),
        )
    }
    /// Jacobian values in the order of `jacobian_structure`.
    fn jacobian_values<'py>(
        &self,
        py: Python<'py>,
        x: Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let x = self.check(&x)?;
        let mut v = vec![0.0; self.inner.jacobian_structure().len()];
        let nlp = &self.inner;
        py.detach(|| nlp.jacobian_values(&x, &mut v));
        Ok(v.into_pyarray(py))
    }
    /// Sparsity of the Hessian of the Lagrangian, lower triangle (rows >= cols), as
    /// IPOPT's `hessianstructure` expects.
    fn hessian_structure<'py>(
        &self,
        py: Python<'py>,
    ) -> (Bound<'py, PyArray1<i64>>, Bound<'py, PyArray1<i64>>) {
        let s = self.inner.hessian_structure();
        let (r, c): (Vec<i64>, Vec<i64>) = s.iter().map(|e| (e.0 as i64, e.1 as i64)).unzip();
        (r.into_pyarray(py), c.into_pyarray(py))
    }
    /// Exact Hessian of `obj_factor f + sum_i lagrange_i g_i` (IPOPT's `hessian`), the
    /// constraints ordered as `constraints` returns them (equalities, then the
    /// inequalities g >= 0), in the order of `hessian_structure`.
    fn hessian_values<'py>(
        &self,
        py: Python<'py>,
        x: Bound<'py, PyAny>,
        lagrange: Bound<'py, PyAny>,
        obj_factor: f64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let x = self.check(&x)?;
        let m = self.inner.m_eq() + self.inner.m_ineq();
        let l = vec1(&lagrange, "lagrange")?;
        if l.len() != m {
            return Err(input_err(format!(
                "lagrange has {} values, the NLP has {m} constraints",
                l.len()
            )));
        }
        let sigma = finite("obj_factor", obj_factor)?;
        let mut v = vec![0.0; self.inner.hessian_structure().len()];
        let nlp = &self.inner;
        py.detach(|| nlp.hessian_values(&x, sigma, &l, &mut v));
        Ok(v.into_pyarray(py))
    }
    /// Final time (s) of a solution vector.
    fn t_f(&self, x: Bound<'_, PyAny>) -> PyResult<f64> {
        let x = self.check(&x)?;
        Ok(self.inner.t_f(&x))
    }
    /// The trajectory of a solution vector (e.g. another solver's), in SI units: a dict
    /// of arrays over the nodes, "time_s", the states (as `tailsit.transition` names
    /// them) and the controls.
    fn trajectory<'py>(
        &self,
        py: Python<'py>,
        x: Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let x = self.check(&x)?;
        let nlp = &self.inner;
        let n = nlp.settings.nodes;
        let tf = nlp.t_f(&x);
        let nodes: Vec<[f64; 9]> = (0..=n).map(|k| nlp.node(&x, k)).collect();
        let d = PyDict::new(py);
        let times: Vec<f64> = (0..=n).map(|k| tf * k as f64 / n as f64).collect();
        d.set_item("time_s", times.into_pyarray(py))?;
        let names = State::NAMES.iter().chain(Control::NAMES.iter());
        for (i, name) in names.enumerate() {
            let col: Vec<f64> = nodes.iter().map(|y| y[i]).collect();
            d.set_item(*name, col.into_pyarray(py))?;
        }
        Ok(d)
    }
}

impl TransitionNlp {
    fn check(&self, x: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
        let v = vec1(x, "x")?;
        if v.len() != self.inner.n() {
            return Err(input_err(format!(
                "x has {} values, the NLP has {} variables",
                v.len(),
                self.inner.n()
            )));
        }
        Ok(v)
    }
}
