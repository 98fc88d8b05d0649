//! Closed-loop flights in wind, and hover/descent wind limits.
use crate::linear::to_py;
use crate::prelude::*;
use tailsit_fly::{ControllerKind, Feedforward, FlightPlan, Manoeuvre, WindSettings};

/// A closed-loop transition (or hover) in wind, as `tailsit fly` flies it. Returns a
/// dict of arrays (time_s, the states, controls, reference, wind, ground velocity) with
/// `success`, `failures` and the measures; with `runs=N` a Monte Carlo over turbulence
/// seeds and gust timings instead, returned as its summary (percentiles and every run).
/// Ctrl-C raises KeyboardInterrupt.
#[pyfunction]
#[pyo3(signature = (vehicle, direction = "outbound", controller = "lqr", feedforward = "trim", speed_m_s = 16.0, headwind_m_s = 0.0, up_m_s = 0.0, turbulence = None, seed = 1, gust_up_m_s = 0.0, gust_start_s = 2.0, duration_s = None, runs = None))]
pub(crate) fn fly<'py>(
    py: Python<'py>,
    vehicle: &Vehicle,
    direction: &str,
    controller: &str,
    feedforward: &str,
    speed_m_s: f64,
    headwind_m_s: f64,
    up_m_s: f64,
    turbulence: Option<&str>,
    seed: u64,
    gust_up_m_s: f64,
    gust_start_s: f64,
    duration_s: Option<f64>,
    runs: Option<usize>,
) -> PyResult<Bound<'py, PyAny>> {
    let plan = FlightPlan {
        manoeuvre: direction.parse::<Manoeuvre>().map_err(input_err)?,
        controller: controller.parse::<ControllerKind>().map_err(input_err)?,
        feedforward: feedforward.parse::<Feedforward>().map_err(input_err)?,
        speed_m_s,
        duration_s,
        wind: WindSettings {
            headwind_m_s,
            up_m_s,
            turbulence: turbulence
                .map(|t| t.parse().map_err(input_err))
                .transpose()?,
            seed,
            gust_up_m_s,
            gust_start_s,
            ..Default::default()
        },
        ..Default::default()
    };
    plan.validate().map_err(py_err)?;
    let veh = vehicle.inner.clone();
    if let Some(n) = runs {
        let mc = interruptible(py, |cancel| {
            tailsit_fly::monte_carlo_plan(&veh, &plan, n, &|_| {}, Some(cancel))
        })?
        .map_err(py_err)?;
        return to_py(py, &mc);
    }
    let (_, _, r) = interruptible(py, |cancel| {
        tailsit_fly::fly_plan(&veh, &plan, Some(cancel))
    })?
    .map_err(py_err)?;
    let d = PyDict::new(py);
    let col = |f: &dyn Fn(&tailsit_fly::FlySample) -> f64| -> Vec<f64> {
        r.samples.iter().map(f).collect()
    };
    d.set_item("time_s", col(&|s| s.time_s).into_pyarray(py))?;
    for (i, name) in State::NAMES.iter().enumerate() {
        d.set_item(*name, col(&|s| s.state.0[i]).into_pyarray(py))?;
        d.set_item(
            format!("{}_ref", name),
            col(&|s| s.reference.0[i]).into_pyarray(py),
        )?;
    }
    d.set_item(
        "elevator_rad",
        col(&|s| s.control.elevator_rad()).into_pyarray(py),
    )?;
    d.set_item(
        "throttle_v",
        col(&|s| s.control.throttle_v()).into_pyarray(py),
    )?;
    d.set_item(
        "airspeed_m_s",
        col(&|s| s.state.airspeed_m_s()).into_pyarray(py),
    )?;
    d.set_item("wind_x_m_s", col(&|s| s.wind_m_s[0]).into_pyarray(py))?;
    d.set_item("wind_up_m_s", col(&|s| s.wind_m_s[1]).into_pyarray(py))?;
    d.set_item(
        "ground_vx_m_s",
        col(&|s| s.ground_velocity_m_s[0]).into_pyarray(py),
    )?;
    d.set_item(
        "ground_vup_m_s",
        col(&|s| s.ground_velocity_m_s[1]).into_pyarray(py),
    )?;
    d.set_item(
        "alpha_wing_immersed_deg",
        col(&|s| s.diag.alpha_wing_immersed_rad.to_degrees()).into_pyarray(py),
    )?;
    d.set_item("success", r.verdict.success)?;
    d.set_item("failures", r.verdict.failures.clone())?;
    d.set_item("min_altitude_m", r.min_altitude_m)?;
    d.set_item("peak_alpha_wing_deg", r.peak_alpha_wing_deg)?;
    d.set_item("settle_time_s", r.settle_time_s)?;
    Ok(d.into_any())
}

/// The largest steady headwind for hover and vertical descent over a point, per
/// descent rate (m/s): a list of dicts (largest_wind_m_s, limited_by, infeasible
/// bands, every point).
#[pyfunction]
#[pyo3(signature = (vehicle, descent_rates_m_s = vec![0.0, 1.0, 2.0], max_wind_m_s = 20.0, step_m_s = 0.5))]
pub(crate) fn wind_limits<'py>(
    py: Python<'py>,
    vehicle: &Vehicle,
    descent_rates_m_s: Vec<f64>,
    max_wind_m_s: f64,
    step_m_s: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let m = finite("max_wind_m_s", max_wind_m_s)?;
    let s = finite("step_m_s", step_m_s)?;
    if !(0.0..=30.0).contains(&m) || !(s >= 0.05) || m / s > 10_000.0 {
        return Err(input_err(format!(
            "max_wind_m_s {m} must be in 0..30 and step_m_s {s} >= 0.05"
        )));
    }
    for d in &descent_rates_m_s {
        finite("descent_rates_m_s", *d)?;
        if !(0.0..=10.0).contains(d) {
            return Err(input_err(format!("descent rate {d} m/s must be in 0..10")));
        }
    }
    let veh = vehicle.inner.clone();
    let l = py.detach(|| {
        tailsit_trim::wind_limits(
            &*veh,
            &descent_rates_m_s,
            m,
            s,
            &tailsit_trim::TrimSettings::default(),
        )
    });
    to_py(py, &l)
}
