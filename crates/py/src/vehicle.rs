//! `tailsit.Vehicle`: a loaded vehicle and its model evaluations.
use crate::prelude::*;

/// Two stacks of matrices (A and B of `jacobian`).
type ArrayPair3<'py> = (Bound<'py, PyArray3<f64>>, Bound<'py, PyArray3<f64>>);
/// A matrix as nested rows.
type Rows2 = Vec<Vec<f64>>;

/// A tail-sitter vehicle: a loaded vehicle file with a high-lift configuration.
#[pyclass(module = "tailsit", frozen)]
pub(crate) struct Vehicle {
    pub(crate) inner: Arc<tailsit_dynamics::Vehicle>,
}

#[pymethods]
impl Vehicle {
    /// The reference vehicle (data/vehicles/reference.toml) with a configuration:
    /// "none", "flaps", "slats" or "flaps+slats".
    #[staticmethod]
    #[pyo3(signature = (hld = "none"))]
    fn reference(py: Python<'_>, hld: &str) -> PyResult<Self> {
        let h = parse_hld(hld)?;
        let v = py
            .detach(|| tailsit_dynamics::Vehicle::reference(h))
            .map_err(py_err)?;
        Ok(Vehicle { inner: Arc::new(v) })
    }

    /// Loads a vehicle file (TOML); `hld` overrides the file's configuration.
    #[staticmethod]
    #[pyo3(signature = (path, hld = None))]
    fn load(py: Python<'_>, path: PathBuf, hld: Option<&str>) -> PyResult<Self> {
        let h = hld.map(parse_hld).transpose()?;
        let v = py
            .detach(|| tailsit_dynamics::Vehicle::from_file(&path))
            .map_err(py_err)?;
        Ok(Vehicle {
            inner: Arc::new(match h {
                Some(h) => v.with_hld(h),
                None => v,
            }),
        })
    }

    /// The same vehicle with another configuration.
    fn with_hld(&self, hld: &str) -> PyResult<Self> {
        Ok(Vehicle {
            inner: Arc::new((*self.inner).clone().with_hld(parse_hld(hld)?)),
        })
    }

    /// The same vehicle with the direct BEMT ("bemt"), the metamodel ("metamodel"),
    /// the tabulated metamodel ("table", several times cheaper, for long simulations) or the
    /// tabulated BEMT ("bemt_table": as cheap, closer to the BEMT; 0.5 s to build).
    fn with_propeller_model(&self, py: Python<'_>, model: &str) -> PyResult<Self> {
        let k: PropellerModelKind = model.parse().map_err(input_err)?;
        let v = (*self.inner).clone();
        let v = py.detach(|| v.with_propeller_model(k)).map_err(py_err)?;
        Ok(Vehicle { inner: Arc::new(v) })
    }

    /// The same vehicle with a model set: "paper" (uniform inflow, one blade-section
    /// table, straight slipstream, the RBF network) or "validated" (Prandtl tip and hub
    /// loss, blade sections at their own Reynolds number, slipstream carried by the
    /// crossflow, the RBF network); a direct-BEMT vehicle keeps the direct BEMT.
    fn with_models(&self, py: Python<'_>, models: &str) -> PyResult<Self> {
        let m: tailsit_dynamics::spec::ModelSet = models.parse().map_err(input_err)?;
        let v = (*self.inner).clone();
        let v = py.detach(|| v.with_models(m)).map_err(py_err)?;
        Ok(Vehicle { inner: Arc::new(v) })
    }

    /// The model set of the vehicle's description ("paper", "validated"), None when its
    /// fields make up neither.
    #[getter]
    fn models(&self) -> Option<&'static str> {
        self.inner.models().map(|m| m.name())
    }

    /// High-lift configuration name.
    #[getter]
    fn hld(&self) -> &'static str {
        self.inner.hld().name()
    }
    /// Display name.
    #[getter]
    fn name(&self) -> String {
        self.inner.spec.name.clone()
    }
    /// Mass, kg.
    #[getter]
    fn mass_kg(&self) -> f64 {
        self.inner.spec.mass.mass_kg
    }
    /// The vehicle description as TOML text (parameters with units in their names).
    fn spec_toml(&self) -> PyResult<String> {
        self.inner.spec.to_toml_string().map_err(py_err)
    }
    /// The description as TOML with its table paths resolved (what `tailsit vehicle
    /// show` prints).
    fn resolved_toml(&self) -> PyResult<String> {
        tailsit_io::vehicle_files::resolved_toml(&self.inner.spec, &self.inner.source)
            .map_err(py_err)
    }
    /// The file the vehicle came from (`<built-in>/...` for the reference vehicle).
    #[getter]
    fn source(&self) -> String {
        self.inner.source.display().to_string()
    }
    /// A copy with the description replaced by `toml` (validated; tables re-read).
    fn with_spec_toml(&self, py: Python<'_>, toml: &str) -> PyResult<Self> {
        let src = self.inner.source.clone();
        let spec = tailsit_dynamics::VehicleSpec::from_toml_str(toml, &src).map_err(py_err)?;
        let v = py
            .detach(|| tailsit_dynamics::Vehicle::build(spec, &src))
            .map_err(py_err)?;
        Ok(Vehicle { inner: Arc::new(v) })
    }

    /// Forces, moments and diagnostics for states (n, 7) and controls (n, 2):
    /// state columns U, W (m/s), theta (rad), Q (rad/s), X, H (m), omega (rad/s);
    /// control columns elevator (rad), throttle (V). Returns a dict of (n,) arrays (SI).
    fn forces<'py>(
        &self,
        py: Python<'py>,
        states: Bound<'py, PyAny>,
        controls: Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (xs, us) = rows(&states, &controls)?;
        let v = self.inner.clone();
        let d: Vec<tailsit_dynamics::Diagnostics> =
            py.detach(|| xs.iter().zip(&us).map(|(x, u)| v.forces(x, u)).collect());
        diag_dict(py, &d)
    }

    /// State derivatives (n, 7) for states (n, 7) and controls (n, 2), equations (1)-(7).
    fn derivative<'py>(
        &self,
        py: Python<'py>,
        states: Bound<'py, PyAny>,
        controls: Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let (xs, us) = rows(&states, &controls)?;
        let v = self.inner.clone();
        let out: Vec<Vec<f64>> = py.detach(|| {
            xs.iter()
                .zip(&us)
                .map(|(x, u)| v.derivative(x, u).0.to_vector().iter().copied().collect())
                .collect()
        });
        numpy::PyArray2::from_vec2(py, &out).map_err(input_err)
    }

    /// The design summary (the fields of `tailsit design --json`): geometry, static
    /// margin along level flight, static thrust, hover throttle, level-flight speed
    /// range and gaps, free-wing stall speed, best glide, hover and cruise modes.
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::linear::summary(py, &self.inner)
    }

    /// Exact Jacobians of the state derivative for states (n, 7) and controls (n, 2):
    /// returns `(A, B)` with `A[k] = d xdot/dx` (n, 7, 7) and `B[k] = d xdot/du`
    /// (n, 7, 2), from the model in dual numbers (no finite differences). Rows and
    /// columns are ordered as in `derivative`.
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        states: Bound<'py, PyAny>,
        controls: Bound<'py, PyAny>,
    ) -> PyResult<ArrayPair3<'py>> {
        let (xs, us) = rows(&states, &controls)?;
        let v = self.inner.clone();
        let (a, b): (Vec<Rows2>, Vec<Rows2>) = py.detach(|| {
            xs.iter()
                .zip(&us)
                .map(|(x, u)| {
                    let j = v.jacobians(x, u);
                    (
                        (0..7)
                            .map(|i| (0..7).map(|k| j.a[(i, k)]).collect())
                            .collect(),
                        (0..7)
                            .map(|i| (0..2).map(|k| j.b[(i, k)]).collect())
                            .collect(),
                    )
                })
                .unzip()
        });
        let empty = |cols: usize| numpy::ndarray::Array3::<f64>::zeros((0, 7, cols));
        let a = if a.is_empty() {
            PyArray3::from_owned_array(py, empty(7))
        } else {
            PyArray3::from_vec3(py, &a).map_err(input_err)?
        };
        let b = if b.is_empty() {
            PyArray3::from_owned_array(py, empty(2))
        } else {
            PyArray3::from_vec3(py, &b).map_err(input_err)?
        };
        Ok((a, b))
    }

    /// Propeller thrust (N), torque (N m), in-plane force (N) and induced velocity (m/s)
    /// of one propeller at shaft speeds omega (rad/s) and inflow U_p, W_p (m/s), with
    /// the vehicle's model ("metamodel" or "bemt" for the direct BEMT), and
    /// `in_model_range`: whether the model describes the point (inside the metamodel's
    /// training box, where its outputs are not clamped to the box's faces; for the
    /// direct BEMT a turning propeller, omega > 0).
    #[pyo3(signature = (omega_rad_s, u_p_m_s, w_p_m_s, model = "metamodel"))]
    fn propeller<'py>(
        &self,
        py: Python<'py>,
        omega_rad_s: Bound<'py, PyAny>,
        u_p_m_s: Bound<'py, PyAny>,
        w_p_m_s: Bound<'py, PyAny>,
        model: &str,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (om, up, wp) = (
            vec1(&omega_rad_s, "omega_rad_s")?,
            vec1(&u_p_m_s, "u_p_m_s")?,
            vec1(&w_p_m_s, "w_p_m_s")?,
        );
        if om.len() != up.len() || om.len() != wp.len() {
            return Err(input_err(
                "omega_rad_s, u_p_m_s and w_p_m_s must have the same length",
            ));
        }
        let v = self.inner.clone();
        let direct = match model {
            "bemt" => true,
            "metamodel" => false,
            o => {
                return Err(input_err(format!(
                    "model '{o}': expected 'bemt' or 'metamodel'"
                )))
            }
        };
        let rho = v.spec.environment.rho_kg_m3;
        let out: Vec<(tailsit_aero::PropellerOutput, bool)> = py.detach(|| {
            (0..om.len())
                .map(|i| match (direct, v.metamodel()) {
                    (false, Some(m)) => {
                        (m.eval(om[i], up[i], wp[i]), m.in_range(om[i], up[i], wp[i]))
                    }
                    _ => (
                        v.propeller().solve(rho, om[i], up[i], wp[i]),
                        tailsit_dynamics::Vehicle::bemt_in_range(om[i]),
                    ),
                })
                .collect()
        });
        let (out, ok): (Vec<_>, Vec<bool>) = out.into_iter().unzip();
        let d = PyDict::new(py);
        set_col(&d, "thrust_n", out.iter().map(|o| o.thrust_n))?;
        set_col(&d, "torque_nm", out.iter().map(|o| o.torque_nm))?;
        set_col(&d, "inplane_force_n", out.iter().map(|o| o.inplane_force_n))?;
        set_col(
            &d,
            "induced_velocity_m_s",
            out.iter().map(|o| o.induced_velocity_m_s),
        )?;
        d.set_item("in_model_range", ok.into_pyarray(py))?;
        Ok(d)
    }

    /// Motor torque (N m), current (A) and electrical power (W) at voltages (V) and
    /// shaft speeds (rad/s), equation (8).
    fn motor<'py>(
        &self,
        py: Python<'py>,
        voltage_v: Bound<'py, PyAny>,
        omega_rad_s: Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (vv, om) = (
            vec1(&voltage_v, "voltage_v")?,
            vec1(&omega_rad_s, "omega_rad_s")?,
        );
        if vv.len() != om.len() {
            return Err(input_err(
                "voltage_v and omega_rad_s must have the same length",
            ));
        }
        let m = self.inner.spec.propulsion.motor;
        let out: Vec<_> = vv.iter().zip(&om).map(|(a, b)| m.eval(*a, *b)).collect();
        let d = PyDict::new(py);
        set_col(&d, "torque_nm", out.iter().map(|o| o.torque_nm))?;
        set_col(&d, "current_a", out.iter().map(|o| o.current_a))?;
        set_col(&d, "power_w", out.iter().map(|o| o.power_w))?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!(
            "Vehicle('{}', hld='{}')",
            self.inner.spec.name,
            self.inner.hld()
        )
    }
}

/// Section coefficients cl, cd, cm of an airfoil table file at angles alpha_deg.
#[pyfunction]
pub(crate) fn airfoil_coefficients<'py>(
    py: Python<'py>,
    path: PathBuf,
    alpha_deg: Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    let s = SectionData::from_file(&path).map_err(py_err)?;
    let a = vec1(&alpha_deg, "alpha_deg")?;
    let c: Vec<_> = a.iter().map(|x| s.coeffs(x.to_radians())).collect();
    let d = PyDict::new(py);
    set_col(&d, "cl", c.iter().map(|x| x.cl))?;
    set_col(&d, "cd", c.iter().map(|x| x.cd))?;
    set_col(&d, "cm", c.iter().map(|x| x.cm))?;
    Ok(d)
}

/// Writes the reference vehicle and its tables into `dir` as editable files
/// (`dir/vehicle.toml`, `dir/airfoils/*.csv`, `dir/propellers/*.csv`; what `tailsit
/// vehicle new DIR` writes) and returns their paths. Existing files are never
/// overwritten (InputError, nothing written).
#[pyfunction]
pub(crate) fn write_reference_vehicle(dir: PathBuf) -> PyResult<Vec<PathBuf>> {
    tailsit_io::vehicle_files::write_reference_vehicle(&dir).map_err(py_err)
}
