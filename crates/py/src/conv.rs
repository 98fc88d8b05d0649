//! Argument conversion: names, numbers and arrays in, result dicts out. Every array
//! argument goes through [`vec1`] or [`mat2`], so a bad dtype or shape raises
//! `InputError` naming the argument.
use crate::prelude::*;

pub(crate) fn parse_hld(s: &str) -> PyResult<HldConfig> {
    s.parse().map_err(input_err)
}

pub(crate) fn finite(name: &str, v: f64) -> PyResult<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(input_err(format!("{name} must be finite, got {v}")))
    }
}

/// Puts one column (a float64 array) into a result dict.
pub(crate) fn set_col(
    d: &Bound<'_, PyDict>,
    name: &str,
    values: impl Iterator<Item = f64>,
) -> PyResult<()> {
    d.set_item(name, values.collect::<Vec<f64>>().into_pyarray(d.py()))
}

/// What an array argument is, for error messages.
pub(crate) fn describe(a: &Bound<'_, PyAny>) -> String {
    let ty = a
        .get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".into());
    match a.getattr("dtype") {
        Ok(d) => format!("{ty} of dtype {d}"),
        Err(_) => ty,
    }
}

/// Complex input would be cast to float64 with its imaginary part dropped: refused.
pub(crate) fn refuse_complex(a: &Bound<'_, PyAny>, name: &str) -> PyResult<()> {
    let complex = a
        .py()
        .import("numpy")?
        .getattr("iscomplexobj")?
        .call1((a,))?
        .is_truthy()?;
    if complex {
        return Err(input_err(format!(
            "{name} must be real numbers, got complex values ({})",
            describe(a)
        )));
    }
    Ok(())
}

/// A 1-D array argument: anything numpy converts to float64 (arrays of any numeric
/// dtype, lists, tuples); anything else, and non-finite values, raise InputError.
pub(crate) fn vec1(a: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<f64>> {
    refuse_complex(a, name)?;
    let arr: PyArrayLike1<'_, f64, AllowTypeChange> = a.extract().map_err(|_| {
        input_err(format!(
            "{name} must be a 1-D array of numbers, got {}",
            describe(a)
        ))
    })?;
    let v = arr
        .as_slice()
        .map_err(|_| input_err(format!("{name} must be a contiguous float64 array")))?
        .to_vec();
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Err(input_err(format!("{name}[{i}] = {} is not finite", v[i])));
    }
    Ok(v)
}

/// A 2-D array argument of numbers (converted to float64), or InputError.
pub(crate) fn mat2<'py>(
    a: &Bound<'py, PyAny>,
    name: &str,
) -> PyResult<PyArrayLike2<'py, f64, AllowTypeChange>> {
    refuse_complex(a, name)?;
    let arr: PyArrayLike2<'py, f64, AllowTypeChange> = a.extract().map_err(|_| {
        input_err(format!(
            "{name} must be a 2-D array of numbers, got {}",
            describe(a)
        ))
    })?;
    Ok(arr)
}

pub(crate) fn rows(
    states: &Bound<'_, PyAny>,
    controls: &Bound<'_, PyAny>,
) -> PyResult<(Vec<State>, Vec<Control>)> {
    let (states, controls) = (mat2(states, "states")?, mat2(controls, "controls")?);
    let (s, c) = (states.shape(), controls.shape());
    if s[1] != 7 {
        return Err(input_err(format!(
            "states must have shape (n, 7), got {s:?}"
        )));
    }
    if c[1] != 2 || c[0] != s[0] {
        return Err(input_err(format!(
            "controls must have shape (n, 2) with n = {}, got {c:?}",
            s[0]
        )));
    }
    let sa = states.as_array();
    let ca = controls.as_array();
    let mut xs = Vec::with_capacity(s[0]);
    let mut us = Vec::with_capacity(s[0]);
    for i in 0..s[0] {
        let x = State::new(
            sa[[i, 0]],
            sa[[i, 1]],
            sa[[i, 2]],
            sa[[i, 3]],
            sa[[i, 4]],
            sa[[i, 5]],
            sa[[i, 6]],
        );
        let u = Control::new(ca[[i, 0]], ca[[i, 1]]);
        if !x.is_finite() || !u.is_finite() {
            return Err(input_err(format!(
                "row {i} of states or controls is not finite"
            )));
        }
        xs.push(x);
        us.push(u);
    }
    Ok((xs, us))
}

pub(crate) fn diag_dict<'py>(
    py: Python<'py>,
    d: &[tailsit_dynamics::Diagnostics],
) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    macro_rules! col {
        ($($f:ident),*) => {$(
            out.set_item(stringify!($f), d.iter().map(|x| x.$f as f64).collect::<Vec<f64>>().into_pyarray(py))?;
        )*};
    }
    col!(
        airspeed_m_s,
        alpha_rad,
        alpha_wing_free_rad,
        alpha_wing_immersed_rad,
        alpha_tail_rad,
        alpha_tail_geometric_rad,
        downwash_rad,
        thrust_n,
        prop_torque_nm,
        inplane_force_n,
        induced_velocity_m_s,
        slipstream_speed_m_s,
        motor_torque_nm,
        motor_current_a,
        electrical_power_w,
        q_free_pa,
        q_immersed_pa,
        immersed_fraction,
        tail_immersed_fraction,
        x_force_n,
        z_force_n,
        pitch_moment_nm
    );
    out.set_item(
        "in_model_range",
        d.iter()
            .map(|x| x.in_model_range as u8 as f64)
            .collect::<Vec<f64>>()
            .into_pyarray(py),
    )?;
    Ok(out)
}
