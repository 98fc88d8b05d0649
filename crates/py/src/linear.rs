//! Linear models, modes, the stability grid and the design summary.
use crate::prelude::*;
use numpy::Complex64;
use tailsit_linear::{LinearModel, LqrWeights};

/// A serde value as the Python object `json.loads` makes of it (NaN becomes None).
pub(crate) fn to_py<'py, T: serde::Serialize>(
    py: Python<'py>,
    v: &T,
) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(v).map_err(input_err)?;
    py.import("json")?.call_method1("loads", (text,))
}

fn matrix<'py>(py: Python<'py>, m: &nalgebra::DMatrix<f64>) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let rows: Vec<Vec<f64>> = (0..m.nrows())
        .map(|i| m.row(i).iter().copied().collect())
        .collect();
    PyArray2::from_vec2(py, &rows).map_err(input_err)
}

fn model_dict<'py>(py: Python<'py>, m: &LinearModel) -> PyResult<Bound<'py, PyDict>> {
    let modes = tailsit_linear::modes(m).map_err(py_err)?;
    let eig = tailsit_linear::eigenvalues(m).map_err(py_err)?;
    let d = PyDict::new(py);
    d.set_item("airspeed_m_s", m.airspeed_m_s)?;
    d.set_item("gamma_deg", m.gamma_rad.to_degrees())?;
    d.set_item("regime", tailsit_linear::Regime::of(m).name())?;
    d.set_item("states", m.states.clone())?;
    d.set_item("inputs", tailsit_linear::INPUT_NAMES.to_vec())?;
    d.set_item("a", matrix(py, &m.a)?)?;
    d.set_item("b", matrix(py, &m.b)?)?;
    d.set_item(
        "eigenvalues",
        eig.iter()
            .map(|z| Complex64::new(z.re, z.im))
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    d.set_item("modes", to_py(py, &modes)?)?;
    d.set_item(
        "controllability",
        to_py(py, &tailsit_linear::controllability(m))?,
    )?;
    d.set_item("trim_state", m.state.0.as_slice().to_vec().into_pyarray(py))?;
    d.set_item(
        "trim_control",
        m.control.0.as_slice().to_vec().into_pyarray(py),
    )?;
    let w = LqrWeights::default_for(m);
    match tailsit_linear::lqr_model(m, &w) {
        Ok(l) => {
            d.set_item("lqr_k", matrix(py, &l.k)?)?;
            d.set_item("lqr_weights", to_py(py, &w)?)?;
        }
        Err(e) => d.set_item("lqr_error", e.to_string())?,
    }
    Ok(d)
}

/// The linear model at the trim at `airspeed_m_s` (m/s) and `gamma_deg` (deg): a dict
/// with `a` (n, n) and `b` (n, 2) (states `states`, inputs `inputs`, SI units; X left
/// out), `eigenvalues` (complex), `modes` (list of dicts: kind, eigenvalue, natural
/// frequency, damping, times to double/halve, participation, dominant states,
/// eigenvector, PBH controllability), `controllability`, the trim state/control and
/// an LQR gain `lqr_k` (Bryson's-rule weights `lqr_weights`, `u = -K dx`). With
/// `reduced=True` the motor state is eliminated. Usable directly with python-control:
/// `control.ss(d["a"], d["b"], C, D)`.
#[pyfunction]
#[pyo3(signature = (vehicle, airspeed_m_s, gamma_deg = 0.0, reduced = false))]
pub(crate) fn linearize<'py>(
    py: Python<'py>,
    vehicle: &Vehicle,
    airspeed_m_s: f64,
    gamma_deg: f64,
    reduced: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let (v, g) = (
        finite("airspeed_m_s", airspeed_m_s)?,
        finite("gamma_deg", gamma_deg)?,
    );
    tailsit_trim::validate_point(v, g).map_err(py_err)?;
    let veh = vehicle.inner.clone();
    let m = py
        .detach(|| {
            tailsit_linear::linearize_at(
                &*veh,
                v,
                g.to_radians(),
                &tailsit_trim::TrimSettings::default(),
            )
        })
        .map_err(py_err)?;
    let m = if reduced {
        m.motor_residualised().map_err(py_err)?
    } else {
        m
    };
    model_dict(py, &m)
}

/// The least stable mode at every point of a trim grid (the grid of `trim_grid`): a
/// dict of equal-length arrays with the columns of `tailsit stability --csv`
/// (`max_real_1_s` NaN where a point is infeasible and not linearised).
#[pyfunction]
#[pyo3(signature = (vehicle, v_range = (0.0, 20.0), v_step = 0.25, gamma_range = (-90.0, 90.0), gamma_step = 1.0, threads = 0))]
pub(crate) fn stability_grid<'py>(
    py: Python<'py>,
    vehicle: &Vehicle,
    v_range: (f64, f64),
    v_step: f64,
    gamma_range: (f64, f64),
    gamma_step: f64,
    threads: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let grid = crate::trim::solve_grid(
        py,
        vehicle,
        v_range,
        v_step,
        gamma_range,
        gamma_step,
        threads,
    )?;
    let veh = vehicle.inner.clone();
    let map = py.detach(|| tailsit_linear::stability_map(&*veh, &grid));
    let p = &map.points;
    let d = PyDict::new(py);
    let col = |f: &dyn Fn(&tailsit_linear::StabilityPoint) -> f64| -> Vec<f64> {
        p.iter().map(f).collect()
    };
    d.set_item("airspeed_m_s", col(&|x| x.airspeed_m_s).into_pyarray(py))?;
    d.set_item("gamma_deg", col(&|x| x.gamma_deg).into_pyarray(py))?;
    d.set_item(
        "feasible",
        p.iter()
            .map(|x| x.feasible)
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    d.set_item("max_real_1_s", col(&|x| x.max_real_1_s).into_pyarray(py))?;
    d.set_item(
        "least_stable_imag_rad_s",
        col(&|x| x.least_stable_imag_rad_s).into_pyarray(py),
    )?;
    d.set_item(
        "least_stable_mode",
        p.iter()
            .map(|x| x.least_stable.map(|k| k.name()).unwrap_or(""))
            .collect::<Vec<_>>(),
    )?;
    d.set_item(
        "unstable_modes",
        p.iter()
            .map(|x| x.unstable_modes as i64)
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    d.set_item(
        "regime",
        p.iter()
            .map(|x| x.regime.map(|r| r.name()).unwrap_or(""))
            .collect::<Vec<_>>(),
    )?;
    Ok(d)
}

/// The design summary of a vehicle as a dict (the fields of `tailsit design --json`).
pub(crate) fn summary<'py>(
    py: Python<'py>,
    v: &Arc<tailsit_dynamics::Vehicle>,
) -> PyResult<Bound<'py, PyAny>> {
    let veh = v.clone();
    let d = py
        .detach(|| tailsit_linear::design_summary(&veh, &Default::default()))
        .map_err(py_err)?;
    to_py(py, &d)
}
