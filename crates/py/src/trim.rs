//! Trim points, grids, envelopes and the trim residual.
use crate::prelude::*;

/// Validates the grid settings and solves the grid with the GIL released.
pub(crate) fn solve_grid(
    py: Python<'_>,
    vehicle: &Vehicle,
    v_range: (f64, f64),
    v_step: f64,
    gamma_range: (f64, f64),
    gamma_step: f64,
    threads: usize,
) -> PyResult<tailsit_trim::TrimGrid> {
    let s = tailsit_trim::GridSettings {
        airspeed_m_s: [v_range.0, v_range.1],
        airspeed_step_m_s: v_step,
        gamma_deg: [gamma_range.0, gamma_range.1],
        gamma_step_deg: gamma_step,
        threads,
        ..Default::default()
    };
    s.validate().map_err(py_err)?;
    let veh = vehicle.inner.clone();
    interruptible(py, |cancel| {
        let ctl = tailsit_trim::RunControl {
            progress: &|_| {},
            cancel: Some(cancel),
        };
        tailsit_trim::TrimGrid::solve_with_control(&*veh, &s, ctl)
    })?
    .map_err(py_err)
}

/// Columns of a trim grid as a dict of equal-length arrays (the CLI's CSV columns).
pub(crate) fn grid_columns<'py>(
    py: Python<'py>,
    g: &tailsit_trim::TrimGrid,
) -> PyResult<Bound<'py, PyDict>> {
    use tailsit_io::output::Field;
    let names = tailsit_io::output::trim_columns();
    // one pass over the points into per-column vectors (no table of rows in between)
    let n = g.points.len();
    let mut nums: Vec<Vec<f64>> = (0..names.len()).map(|_| Vec::with_capacity(n)).collect();
    let mut texts: Vec<Vec<String>> = vec![Vec::new(); names.len()];
    for p in &g.points {
        for (j, f) in tailsit_io::output::trim_fields(p).into_iter().enumerate() {
            match f {
                Field::Num(v) => nums[j].push(v.unwrap_or(f64::NAN)),
                Field::Text(t) => texts[j].push(t),
            }
        }
    }
    let d = PyDict::new(py);
    for (j, name) in names.iter().enumerate() {
        if texts[j].len() == n && n > 0 {
            d.set_item(name, std::mem::take(&mut texts[j]))?;
        } else {
            d.set_item(name, std::mem::take(&mut nums[j]).into_pyarray(py))?;
        }
    }
    Ok(d)
}

/// Trims the vehicle at one airspeed (m/s) and flight-path angle (deg); returns a
/// dict with the same fields as one row of `trim_grid`.
#[pyfunction]
#[pyo3(signature = (vehicle, airspeed_m_s, gamma_deg = 0.0))]
pub(crate) fn trim_point<'py>(
    py: Python<'py>,
    vehicle: &Vehicle,
    airspeed_m_s: f64,
    gamma_deg: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let (v, g) = (
        finite("airspeed_m_s", airspeed_m_s)?,
        finite("gamma_deg", gamma_deg)?,
    );
    tailsit_trim::validate_point(v, g).map_err(py_err)?;
    let veh = vehicle.inner.clone();
    let trim = py.detach(|| {
        tailsit_trim::trim_from_hover(
            &*veh,
            v,
            g.to_radians(),
            &tailsit_trim::TrimSettings::default(),
        )
    });
    let one = tailsit_trim::TrimGrid {
        settings: tailsit_trim::GridSettings {
            airspeed_m_s: [v, v],
            gamma_deg: [g, g],
            ..Default::default()
        },
        points: vec![tailsit_trim::grid::GridPoint {
            margins: tailsit_trim::Margins::at(&*veh, &trim),
            trim,
        }],
    };
    let d = grid_columns(py, &one)?;
    let out = PyDict::new(py);
    for (k, val) in d.iter() {
        let item = val.get_item(0)?;
        out.set_item(k, item)?;
    }
    Ok(out)
}

/// The trim envelope grid over airspeed (m/s) and flight-path angle (deg), solved in
/// parallel (threads = 0: all cores; at most 1 024). Returns a dict of equal-length arrays, one per
/// column of the CLI's CSV (units in the names), so `pandas.DataFrame(result)` works.
#[pyfunction]
#[pyo3(signature = (vehicle, v_range = (0.0, 20.0), v_step = 0.25, gamma_range = (-90.0, 90.0), gamma_step = 1.0, threads = 0))]
pub(crate) fn trim_grid<'py>(
    py: Python<'py>,
    vehicle: &Vehicle,
    v_range: (f64, f64),
    v_step: f64,
    gamma_range: (f64, f64),
    gamma_step: f64,
    threads: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let grid = solve_grid(
        py,
        vehicle,
        v_range,
        v_step,
        gamma_range,
        gamma_step,
        threads,
    )?;
    grid_columns(py, &grid)
}

/// The scaled trim residual (4,) at unknowns z = (alpha rad (theta in hover), omega
/// rad/s, elevator rad, throttle V) for an airspeed (m/s) and flight-path angle (deg):
/// what the built-in trim solver drives below 1e-9, for use with other root finders.
#[pyfunction]
pub(crate) fn trim_residual<'py>(
    py: Python<'py>,
    vehicle: &Vehicle,
    airspeed_m_s: f64,
    gamma_deg: f64,
    z: Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let z = vec1(&z, "z")?;
    if z.len() != 4 {
        return Err(input_err(format!("z must have 4 values, got {}", z.len())));
    }
    let r = tailsit_trim::solver::trim_residual(
        &*vehicle.inner,
        finite("airspeed_m_s", airspeed_m_s)?,
        finite("gamma_deg", gamma_deg)?.to_radians(),
        &[z[0], z[1], z[2], z[3]],
    );
    Ok(r.to_vec().into_pyarray(py))
}

/// Envelope lines of a trim grid: per airspeed the lowest and highest feasible gamma
/// (deg) and the largest descent rate (m/s), and the constraint lines as segments.
#[pyfunction]
#[pyo3(signature = (vehicle, v_range = (0.0, 20.0), v_step = 0.25, gamma_range = (-90.0, 90.0), gamma_step = 1.0))]
pub(crate) fn trim_envelope<'py>(
    py: Python<'py>,
    vehicle: &Vehicle,
    v_range: (f64, f64),
    v_step: f64,
    gamma_range: (f64, f64),
    gamma_step: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let grid = solve_grid(py, vehicle, v_range, v_step, gamma_range, gamma_step, 0)?;
    let env = grid.envelope();
    let d = PyDict::new(py);
    set_col(&d, "airspeed_m_s", env.iter().map(|r| r.airspeed_m_s))?;
    set_col(&d, "gamma_min_deg", env.iter().map(|r| r.gamma_min_deg))?;
    set_col(&d, "gamma_max_deg", env.iter().map(|r| r.gamma_max_deg))?;
    set_col(
        &d,
        "max_descent_rate_m_s",
        env.iter().map(|r| r.max_descent_rate_m_s),
    )?;
    d.set_item(
        "level_feasible",
        env.iter().map(|r| r.level_feasible).collect::<Vec<_>>(),
    )?;
    for k in tailsit_trim::ConstraintKind::ALL
        .iter()
        .filter(|k| k.bounds_feasibility())
    {
        let segs = grid.constraint_line(*k);
        let flat: Vec<Vec<f64>> = segs
            .iter()
            .map(|s| vec![s[0].0, s[0].1, s[1].0, s[1].1])
            .collect();
        d.set_item(format!("line_{}", k.name()), flat)?;
    }
    Ok(d)
}
