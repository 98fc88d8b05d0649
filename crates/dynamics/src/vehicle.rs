//! The built vehicle: a vehicle file with its tables loaded and its metamodel trained
//! (or read from the cache), ready to evaluate.
use crate::model::ModelSwitches;
use crate::spec::{PropellerModelKind, VehicleSpec};
use crate::DynamicsError;
use std::f64::consts::{FRAC_PI_2, PI};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use tailsit_aero::metamodel::PropellerMetamodel;
use tailsit_aero::motor::MotorOutput;
use tailsit_aero::propeller::{Propeller, PropellerOutput};
use tailsit_aero::wing::{ControlSurface, HldConfig, WingCurves};
use tailsit_aero::{MetamodelCache, Real, SectionData};

/// A loaded, ready-to-evaluate vehicle.
#[derive(Debug, Clone)]
pub struct Vehicle {
    /// Which parts of the model are active.
    pub switches: ModelSwitches,
    /// The description it was built from.
    pub spec: VehicleSpec,
    /// The file it came from (or `<built-in>`).
    pub source: PathBuf,
    pub(crate) hld: HldConfig,
    pub(crate) wing: WingCurves,
    pub(crate) tail: WingCurves,
    pub(crate) tail_section: Arc<SectionData>,
    pub(crate) wing_section: Arc<SectionData>,
    pub(crate) propeller: Arc<Propeller>,
    pub(crate) metamodel: Option<Arc<PropellerMetamodel>>,
    pub(crate) wing_area_m2: f64,
    pub(crate) tail_area_m2: f64,
    /// `C_Dg S_w` of the gear and other components, m^2.
    pub(crate) gear_drag_area_m2: f64,
    pub(crate) virtual_mass_kg: f64,
    pub(crate) fus_cd0: f64,
    pub(crate) fus_cd90: f64,
    /// The elevator's deflection-independent constants (of `spec.tail`'s chord ratio).
    pub(crate) elevator: ControlSurface,
}

/// The reference vehicle file: built into the library (`<built-in>/vehicles/reference.toml`,
/// see [`tailsit_aero::bundle`]), so it loads with no checkout in reach.
pub fn reference_vehicle_path() -> PathBuf {
    tailsit_aero::bundle::path("vehicles/reference.toml")
}

impl Vehicle {
    /// Loads a vehicle file and builds the model (trains the metamodel if selected).
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, DynamicsError> {
        let path = path.as_ref();
        let spec = VehicleSpec::from_file(path)?;
        Self::build(spec, path)
    }

    /// The reference vehicle (`data/vehicles/reference.toml`) with a configuration.
    pub fn reference(hld: HldConfig) -> Result<Self, DynamicsError> {
        Ok(Self::from_file(reference_vehicle_path())?.with_hld(hld))
    }

    /// Builds the model from a validated description; relative table paths are
    /// resolved against the directory of `path`.
    pub fn build(spec: VehicleSpec, path: &Path) -> Result<Self, DynamicsError> {
        spec.validate(path)?;
        let dir = path.parent().unwrap_or(Path::new("."));
        let referenced = |field: &str| {
            let path = path.to_path_buf();
            let field = field.to_string();
            move |cause| DynamicsError::Referenced {
                path,
                field,
                cause: Box::new(cause),
            }
        };
        let wing_section = Arc::new(
            SectionData::from_file(dir.join(&spec.wing.airfoil))
                .map_err(referenced("wing.airfoil"))?,
        );
        let tail_section = Arc::new(
            SectionData::from_file(dir.join(&spec.tail.airfoil))
                .map_err(referenced("tail.airfoil"))?,
        );
        let propeller = Arc::new(
            Propeller::from_file(dir.join(&spec.propulsion.blade))
                .map_err(referenced("propulsion.blade"))?
                .resized(spec.propulsion.diameter_m, spec.propulsion.pitch_m)
                .map_err(referenced("propulsion.diameter_m / pitch_m"))?
                .with_inflow(spec.propulsion.inflow)
                .with_sections(spec.propulsion.sections)
                .map_err(referenced("propulsion.sections"))?,
        );
        let metamodel = surrogate(spec.propulsion.model, &propeller, || {
            Ok(MetamodelCache::from_env()
                .train(&propeller, &spec.propulsion.metamodel)?
                .0)
        })?;
        let w = &spec.wing;
        let t = &spec.tail;
        let wing_area_m2 = w.span_m * w.chord_m;
        let tail_area_m2 = t.span_m * t.chord_m;
        let rho = spec.environment.rho_kg_m3;
        let virtual_mass_kg = if spec.mass.virtual_mass_kg >= 0.0 {
            spec.mass.virtual_mass_kg
        } else {
            rho * PI / 4.0 * (w.chord_m.powi(2) * w.span_m + t.chord_m.powi(2) * t.span_m)
        };
        let wing = WingCurves::new(
            wing_section.clone(),
            w.span_m / w.chord_m,
            w.span_efficiency,
            w.hld,
            &w.hld_params,
        );
        let tail = WingCurves::new(
            tail_section.clone(),
            t.span_m / t.chord_m,
            t.span_efficiency,
            HldConfig::None,
            &Default::default(),
        );
        let gear_drag_area_m2 = spec.gear.cd_on_wing_area(wing_area_m2) * wing_area_m2;
        let fus_cd0 = tail_section.coeffs(0.0).cd;
        let fus_cd90 = tail_section.coeffs(FRAC_PI_2).cd;
        let elevator = ControlSurface::new(t.elevator_chord_ratio);
        Ok(Vehicle {
            switches: ModelSwitches::default(),
            hld: w.hld,
            spec,
            source: path.to_path_buf(),
            wing,
            tail,
            tail_section,
            wing_section,
            propeller,
            metamodel,
            wing_area_m2,
            tail_area_m2,
            gear_drag_area_m2,
            virtual_mass_kg,
            fus_cd0,
            fus_cd90,
            elevator,
        })
    }

    /// The same vehicle with another high-lift configuration (cheap: tables are shared).
    pub fn with_hld(mut self, hld: HldConfig) -> Self {
        let w = &self.spec.wing;
        self.wing = WingCurves::new(
            self.wing_section.clone(),
            w.span_m / w.chord_m,
            w.span_efficiency,
            hld,
            &w.hld_params,
        );
        self.spec.wing.hld = hld;
        self.hld = hld;
        self
    }

    /// The same vehicle with another propeller model (trains the metamodel if needed).
    pub fn with_propeller_model(mut self, kind: PropellerModelKind) -> Result<Self, DynamicsError> {
        self.spec.propulsion.model = kind;
        let network = |v: &Self| -> Result<PropellerMetamodel, DynamicsError> {
            Ok(match &v.metamodel {
                Some(m) if !m.is_tabulated() => (**m).clone(),
                _ => {
                    MetamodelCache::from_env()
                        .train(&v.propeller, &v.spec.propulsion.metamodel)?
                        .0
                }
            })
        };
        self.metamodel = surrogate(kind, &self.propeller, || network(&self))?;
        Ok(self)
    }

    /// The same vehicle with a model set's choices ([`crate::spec::ModelSet`]): rebuilt
    /// from its description (the metamodel retrains on the set's BEMT, from the cache
    /// when it has been trained before), keeping its configuration and switches.
    pub fn with_models(self, set: crate::spec::ModelSet) -> Result<Self, DynamicsError> {
        let mut spec = self.spec.clone();
        set.apply(&mut spec.propulsion);
        if spec == self.spec {
            return Ok(self);
        }
        let mut v = Vehicle::build(spec, &self.source)?.with_hld(self.hld);
        v.switches = self.switches;
        Ok(v)
    }

    /// The model set the vehicle's description makes up, if it makes up one.
    pub fn models(&self) -> Option<crate::spec::ModelSet> {
        crate::spec::ModelSet::of(&self.spec.propulsion)
    }

    /// High-lift configuration.
    pub fn hld(&self) -> HldConfig {
        self.hld
    }
    /// Main-wing stall angles (lower, upper) of the configuration, rad (Table 1).
    pub fn wing_stall_rad(&self) -> (f64, f64) {
        self.spec.wing.hld_params.stall_rad(self.hld)
    }
    /// Main-wing area, m^2.
    pub fn wing_area_m2(&self) -> f64 {
        self.wing_area_m2
    }
    /// Horizontal-tail area, m^2.
    pub fn tail_area_m2(&self) -> f64 {
        self.tail_area_m2
    }
    /// Virtual mass used in (2), kg.
    pub fn virtual_mass_kg(&self) -> f64 {
        self.virtual_mass_kg
    }
    /// The propeller.
    pub fn propeller(&self) -> &Propeller {
        &self.propeller
    }
    /// The metamodel, when selected.
    pub fn metamodel(&self) -> Option<&PropellerMetamodel> {
        self.metamodel.as_deref()
    }
    /// Main-wing curves of the current configuration.
    pub fn wing_curves(&self) -> &WingCurves {
        &self.wing
    }

    /// Propeller forces at one operating point with the selected model.
    #[inline]
    pub fn propeller_forces<T: Real>(
        &self,
        omega: T,
        u_p: T,
        w_p: T,
    ) -> (PropellerOutput<T>, bool) {
        if !self.switches.propulsion {
            let z = T::cst(0.0);
            let none = PropellerOutput {
                thrust_n: z,
                torque_nm: z,
                inplane_force_n: z,
                induced_velocity_m_s: z,
            };
            return (none, true);
        }
        let ok = self.propeller_in_range(omega.val(), u_p.val(), w_p.val());
        match &self.metamodel {
            Some(m) => (m.eval(omega, u_p, w_p), ok),
            None => (
                self.propeller
                    .solve(self.spec.environment.rho_kg_m3, omega, u_p, w_p),
                ok,
            ),
        }
    }

    /// Whether the selected propeller model describes this operating point: inside the
    /// metamodel's training box (its cut included), where it is not clamped to the
    /// box's faces; for the direct BEMT a turning propeller (`omega > 0`: a stopped or
    /// reversed one is not what the blade-element model describes; it gives zero
    /// there).
    pub fn propeller_in_range(&self, omega_rad_s: f64, u_p_m_s: f64, w_p_m_s: f64) -> bool {
        match &self.metamodel {
            Some(m) => m.in_range(omega_rad_s, u_p_m_s, w_p_m_s),
            None => Self::bemt_in_range(omega_rad_s),
        }
    }

    /// The direct BEMT's range: a turning propeller (`omega > 0`).
    pub fn bemt_in_range(omega_rad_s: f64) -> bool {
        omega_rad_s > 0.0
    }

    /// Motor output at a throttle voltage and shaft speed.
    pub fn motor<T: Real>(&self, throttle_v: T, omega: T) -> MotorOutput<T> {
        self.spec.propulsion.motor.eval(throttle_v, omega)
    }

    /// Fuselage drag coefficient on the frontal area.
    pub fn fuselage_cd<T: Real>(&self, alpha_rad: T) -> T {
        let a = tailsit_aero::wing::wrap_pi(alpha_rad).abs();
        let a = a.min_r(-a + PI); // mirror 90..180 onto 90..0
        let f = ((self.tail_section.coeffs(a).cd - self.fus_cd0) / (self.fus_cd90 - self.fus_cd0))
            .clamp_r(0.0, 1.0);
        let s = &self.spec.fuselage;
        f * (s.cd_normal - s.cd_axial) + s.cd_axial
    }
}

/// The propeller surrogate of a model kind (none for the direct BEMT), made from the RBF
/// network that `network` trains or reuses (the tabulated BEMT takes the network's box).
fn surrogate(
    kind: PropellerModelKind,
    propeller: &Propeller,
    network: impl FnOnce() -> Result<PropellerMetamodel, DynamicsError>,
) -> Result<Option<Arc<PropellerMetamodel>>, DynamicsError> {
    let intervals = crate::spec::PROPELLER_TABLE_INTERVALS;
    Ok(match kind {
        PropellerModelKind::Metamodel => Some(Arc::new(network()?)),
        PropellerModelKind::Table => Some(Arc::new(network()?.tabulated(intervals)?)),
        PropellerModelKind::BemtTable => {
            Some(Arc::new(network()?.tabulated_bemt(propeller, intervals)?))
        }
        PropellerModelKind::Bemt => None,
    })
}
