//! The vehicle description: public settings structs deserialised from TOML.
//!
//! Positions are in body axes relative to the centre of gravity: `x` forward
//! along the thrust line, `z` down; metres. Every field has a default (the
//! reference vehicle's value) and unknown fields are refused, so a misspelt
//! name is an error rather than a silently ignored line.
use crate::DynamicsError;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use tailsit_aero::metamodel::MetamodelSettings;
use tailsit_aero::motor::Motor;
use tailsit_aero::wing::{HldConfig, HldParams};

/// The most propellers (and fins) a vehicle may have: the loader's limit and the size
/// of the force build-up's per-propeller arrays (one constant, so they cannot disagree).
pub const MAX_PROPELLERS: usize = 16;

/// Fields a vehicle file must give (geometry and mass); everything else has a default.
pub const REQUIRED_FIELDS: [&str; 13] = [
    "mass.mass_kg",
    "mass.pitch_inertia_kg_m2",
    "wing.span_m",
    "wing.chord_m",
    "wing.x_m",
    "wing.airfoil",
    "tail.span_m",
    "tail.chord_m",
    "tail.x_m",
    "tail.airfoil",
    "propulsion.blade",
    "propulsion.mounts",
    "fuselage.frontal_area_m2",
];

/// Whole-vehicle description (a vehicle file).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct VehicleSpec {
    /// Display name.
    pub name: String,
    /// Mass and inertia.
    pub mass: MassSpec,
    /// Atmosphere and gravity.
    pub environment: Environment,
    /// Main wing.
    pub wing: WingSpec,
    /// Horizontal tail and elevator.
    pub tail: TailSpec,
    /// Vertical fins.
    pub fins: FinSpec,
    /// Fuselage.
    pub fuselage: FuselageSpec,
    /// Landing gear and other parasitic drag.
    pub gear: GearSpec,
    /// Propellers and motors.
    pub propulsion: PropulsionSpec,
    /// Flight limits (Table 2 of the paper).
    pub limits: Limits,
}

/// Mass properties.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MassSpec {
    /// Mass m, kg (default 2.0).
    pub mass_kg: f64,
    /// Pitch moment of inertia J_Y, kg m^2 (default 0.059).
    pub pitch_inertia_kg_m2: f64,
    /// Virtual (added) mass m_v in the W equation, kg. Negative means "estimate":
    /// the apparent mass of a flat plate moving normal to itself, rho pi c^2 b / 4,
    /// summed over wing and tail (default -1 = estimate).
    pub virtual_mass_kg: f64,
}

impl Default for MassSpec {
    fn default() -> Self {
        MassSpec {
            mass_kg: 2.0,
            pitch_inertia_kg_m2: 0.059,
            virtual_mass_kg: -1.0,
        }
    }
}

/// Air and gravity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Environment {
    /// Air density, kg/m^3 (default 1.225, ISA sea level).
    pub rho_kg_m3: f64,
    /// Gravity, m/s^2 (default 9.80665).
    pub g_m_s2: f64,
}

impl Default for Environment {
    fn default() -> Self {
        Environment {
            rho_kg_m3: 1.225,
            g_m_s2: 9.80665,
        }
    }
}

/// Main wing (rectangular planform).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WingSpec {
    /// Span b, m.
    pub span_m: f64,
    /// Chord c, m.
    pub chord_m: f64,
    /// Incidence to the thrust line, deg.
    pub incidence_deg: f64,
    /// Quarter-chord position x, m (forward of the CG positive).
    pub x_m: f64,
    /// Quarter-chord position z, m (below the CG positive).
    pub z_m: f64,
    /// Section table, relative to the vehicle file.
    pub airfoil: PathBuf,
    /// Span efficiency e for induced drag (default 0.9).
    pub span_efficiency: f64,
    /// Deployed high-lift devices: "none", "flaps", "slats" or "flaps+slats".
    pub hld: HldConfig,
    /// Geometry and stall angles of the high-lift devices.
    pub hld_params: HldParams,
}

impl Default for WingSpec {
    fn default() -> Self {
        WingSpec {
            span_m: 1.0,
            chord_m: 0.25,
            incidence_deg: 0.0,
            x_m: 0.09,
            z_m: 0.0,
            airfoil: PathBuf::from("../airfoils/naca4412_re200k.csv"),
            span_efficiency: 0.9,
            hld: HldConfig::None,
            hld_params: HldParams::default(),
        }
    }
}

/// Horizontal tail with elevator (rectangular planform).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TailSpec {
    /// Span, m.
    pub span_m: f64,
    /// Chord, m.
    pub chord_m: f64,
    /// Incidence, deg.
    pub incidence_deg: f64,
    /// Quarter-chord position x, m (negative: aft of the CG).
    pub x_m: f64,
    /// Quarter-chord position z, m.
    pub z_m: f64,
    /// Section table, relative to the vehicle file.
    pub airfoil: PathBuf,
    /// Span efficiency (default 0.9).
    pub span_efficiency: f64,
    /// Elevator chord ratio c_e/c.
    pub elevator_chord_ratio: f64,
    /// Elevator deflection limits (trailing edge down positive), deg.
    pub elevator_limits_deg: [f64; 2],
}

impl Default for TailSpec {
    fn default() -> Self {
        TailSpec {
            span_m: 0.7,
            chord_m: 0.11,
            incidence_deg: 0.0,
            x_m: -0.41,
            z_m: 0.0,
            airfoil: PathBuf::from("../airfoils/naca0012_re150k.csv"),
            span_efficiency: 0.9,
            elevator_chord_ratio: 0.4,
            elevator_limits_deg: [-30.0, 30.0],
        }
    }
}

/// Vertical fins, one behind each propeller (in its slipstream).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FinSpec {
    /// Number of fins.
    pub count: usize,
    /// Area of one fin, m^2.
    pub area_m2: f64,
    /// Quarter-chord position x, m.
    pub x_m: f64,
    /// Zero-lift drag coefficient of a fin (default 0.012, NACA 0012 at Re 1.5e5).
    pub cd0: f64,
}

impl Default for FinSpec {
    fn default() -> Self {
        FinSpec {
            count: 2,
            area_m2: 0.02,
            x_m: -0.41,
            cd0: 0.012,
        }
    }
}

/// Fuselage.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FuselageSpec {
    /// Frontal area, m^2.
    pub frontal_area_m2: f64,
    /// Volume V_fus for the slender-body moment (10), m^3.
    pub volume_m3: f64,
    /// Drag coefficient at 0 and +-180 deg (default 0.1).
    pub cd_axial: f64,
    /// Drag coefficient at +-90 deg (default 1.0).
    pub cd_normal: f64,
}

impl Default for FuselageSpec {
    fn default() -> Self {
        FuselageSpec {
            frontal_area_m2: 0.008,
            volume_m3: 0.0024,
            cd_axial: 0.1,
            cd_normal: 1.0,
        }
    }
}

/// Gear and other drag acting through the CG, independent of alpha: the paper's
/// `C_Dg` on the wing area (Section III.G, "other components such as a landing gear",
/// 0.01), given directly or built up from components.
///
/// With `components` the coefficient is
/// `C_Dg = (1 + leakage_protuberance) * sum(count * cd * area_m2) / S_w`
/// ([`GearSpec::cd_on_wing_area`]); a file gives either `cd_on_wing_area` or
/// `components`, not both. With neither, the paper's 0.01.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct GearSpec {
    /// Drag coefficient on the wing area, given directly (the paper's 0.01 when
    /// neither this nor `components` is given).
    #[serde(rename = "cd_on_wing_area", skip_serializing_if = "Option::is_none")]
    pub cd_on_wing_area_given: Option<f64>,
    /// Components whose drag is built up into the coefficient.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub components: Vec<DragComponent>,
    /// Leakage and protuberance drag as a fraction of the components' sum (0 by default).
    pub leakage_protuberance: f64,
}

/// The paper's `C_Dg` (Section III.G).
pub const PAPER_GEAR_CD_ON_WING_AREA: f64 = 0.01;

/// One component of the parasite-drag build-up ([`GearSpec`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DragComponent {
    /// What it is (reported by `tailsit vehicle show` and `tailsit design`).
    pub name: String,
    /// How many (default 1).
    #[serde(default = "one")]
    pub count: u32,
    /// The reference area of one, m^2, on which `cd` is based.
    pub area_m2: f64,
    /// Drag coefficient on `area_m2`.
    pub cd: f64,
}

fn one() -> u32 {
    1
}

impl DragComponent {
    /// Drag area `count * cd * area`, m^2.
    pub fn drag_area_m2(&self) -> f64 {
        self.count as f64 * self.cd * self.area_m2
    }
}

impl GearSpec {
    /// The paper's form: one coefficient, no components.
    pub fn coefficient(cd_on_wing_area: f64) -> Self {
        GearSpec {
            cd_on_wing_area_given: Some(cd_on_wing_area),
            ..Default::default()
        }
    }

    /// The drag coefficient on the wing area `wing_area_m2`: given, built up from the
    /// components, or the paper's 0.01.
    pub fn cd_on_wing_area(&self, wing_area_m2: f64) -> f64 {
        match self.cd_on_wing_area_given {
            Some(cd) => cd,
            None if self.components.is_empty() => PAPER_GEAR_CD_ON_WING_AREA,
            None => {
                (1.0 + self.leakage_protuberance)
                    * self
                        .components
                        .iter()
                        .map(DragComponent::drag_area_m2)
                        .sum::<f64>()
                    / wing_area_m2
            }
        }
    }
}

/// How propeller forces are computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum PropellerModelKind {
    /// The RBF metamodel (default, as in the paper).
    #[default]
    Metamodel,
    /// Direct blade-element / momentum theory.
    Bemt,
    /// The RBF metamodel tabulated on a 32 x 32 x 32 grid of its unit cube and
    /// interpolated by tricubic Catmull-Rom splines (`PropellerMetamodel::tabulated`):
    /// within 1.5e-4 of each output's largest value over the box (2e-5 in thrust) and
    /// several times cheaper (`crates/aero/tests/metamodel_table.rs` prints both); for
    /// long simulations and Monte Carlo runs.
    Table,
    /// The direct BEMT tabulated on the same grid and interpolated the same way
    /// (`PropellerMetamodel::tabulated_bemt`): as cheap as `table`, closer to the BEMT
    /// than the RBF network at the trims (`tests/metamodel_operating_points.rs`), and
    /// about 0.5 s to build at each load on two cores (one BEMT solve per node, in
    /// parallel; not cached). Named `bemt_table` in files, as on the command line (the
    /// files' earlier `bemttable` is read too).
    #[serde(alias = "bemttable")]
    BemtTable,
}

impl PropellerModelKind {
    /// Name as written in vehicle files and on command lines.
    pub fn name(self) -> &'static str {
        match self {
            PropellerModelKind::Metamodel => "metamodel",
            PropellerModelKind::Bemt => "bemt",
            PropellerModelKind::Table => "table",
            PropellerModelKind::BemtTable => "bemt_table",
        }
    }
}

impl std::str::FromStr for PropellerModelKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "metamodel" => Ok(PropellerModelKind::Metamodel),
            "bemt" => Ok(PropellerModelKind::Bemt),
            "table" => Ok(PropellerModelKind::Table),
            "bemt_table" => Ok(PropellerModelKind::BemtTable),
            _ => Err(format!(
                "unknown propeller model '{s}' (metamodel, bemt, table or bemt_table)"
            )),
        }
    }
}

/// A set of model choices that the findings can be judged with, so that a reader sees
/// which conclusions depend on them. Both sets carry every fix of the force build-up;
/// they differ in the three simplifications the paper makes, and in the propeller surrogate:
///
/// | | `paper` | `validated` |
/// |---|---|---|
/// | BEMT induced velocity (`propulsion.inflow`) | uniform over the disk, no tip loss | per annulus with Prandtl's tip and hub loss (closer to the UIUC measurements: `val_apc_slow_flyers_static_and_advance_ratio_sweeps`) |
/// | blade sections (`propulsion.sections`) | the blade file's one table (Re 1e5, Ncrit 9) at every station | NACA 4412 tables at each station's own Reynolds number, Ncrit 6 (UIUC static C_T: 10x7 6.7 -> 2.6 %, 10x4.7 15.0 -> 4.9 %, 11x4.7 15.5 -> 4.8 % rms with the annular inflow; rule in `data/airfoils/README.md`) |
/// | slipstream path (`propulsion.slipstream`) | straight aft along the shaft | carried by the crossflow (skewed wake), so the tail leaves it at incidence |
/// | propeller surrogate (`propulsion.model`, where the file has one) | the RBF network | the RBF network, by the rule below (with the reference's measured 11x4.7 both surrogates meet the target at the validated set's trims, the network 0.90 %; with the earlier synthetic 11x7 only the tabulated BEMT did, and the set took it) |
///
/// The airfoil tables' post-stall model is the same in both: Lindenburg's normal force,
/// chosen by the validation against Sheldahl & Klimas (`data/airfoils/README.md`). A
/// vehicle file selects a set field by field; `--models` sets the fields at once
/// ([`crate::Vehicle::with_models`]).
///
/// **Rule for the validated set's propeller surrogate** (issue 16; written before the
/// validated set's surrogate errors were measured): of the RBF network (`metamodel`,
/// the paper's) and the tabulated BEMT (`bemt_table`), the validated set takes the one
/// that meets issue 16's metamodel target against the validated set's own direct BEMT,
/// thrust error at most 1 % of the largest thrust over the propeller operating points
/// of the feasible trims of the validated set's 1 m/s x 5 deg grids of the four
/// configurations; if both meet it, the network (the paper's choice where it suffices);
/// if neither, the vehicle file's model stays. Measured (`tests/metamodel_operating_points.rs`,
/// 1 429 points): the network 1.74 % (rms 0.90 %), the tabulated BEMT 0.41 % (torque
/// 0.12 %): the validated set takes the tabulated BEMT. With the network's quadratic
/// polynomial tail (session 16; 1 447 points): the network 1.17 % (rms 0.34 %), the
/// tabulated BEMT 0.22 %: the same choice. With the reference's measured propeller (the
/// APC Slow Flyer 11x4.7, session 26; 1 291 points): the network 0.90 % (rms 0.27 %), the
/// tabulated BEMT 0.05 %: both meet it, so the validated set takes the network. With the
/// network's training samples on the operating slab and its domain cut at the inflow
/// ratio 0.3 (session 28; 1 288 points): the network 0.37 %: the same choice.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ModelSet {
    /// The paper's simplifications.
    Paper,
    /// The choices made by validation against measured data.
    Validated,
}

impl ModelSet {
    /// Both sets.
    pub const ALL: [ModelSet; 2] = [ModelSet::Paper, ModelSet::Validated];

    /// Name as written on command lines and in reports.
    pub fn name(self) -> &'static str {
        match self {
            ModelSet::Paper => "paper",
            ModelSet::Validated => "validated",
        }
    }

    /// Sets the set's fields of a propulsion description. A surrogate of the BEMT
    /// becomes the set's: the RBF network (`metamodel`) in both (the rule above); the
    /// direct BEMT stays.
    pub fn apply(self, p: &mut PropulsionSpec) {
        use tailsit_aero::propeller::Inflow;
        use tailsit_aero::propeller::Sections;
        use tailsit_aero::slipstream::SlipstreamPath;
        (p.inflow, p.sections, p.slipstream) = match self {
            ModelSet::Paper => (Inflow::Uniform, Sections::Single, SlipstreamPath::Straight),
            ModelSet::Validated => (
                Inflow::AnnularPrandtl,
                Sections::Reynolds,
                SlipstreamPath::Skewed,
            ),
        };
        if p.model != PropellerModelKind::Bemt {
            p.model = PropellerModelKind::Metamodel;
        }
    }

    /// The set a propulsion description's fields make up, if they make up one (the
    /// description is unchanged by [`ModelSet::apply`]).
    pub fn of(p: &PropulsionSpec) -> Option<ModelSet> {
        ModelSet::ALL.into_iter().find(|m| {
            let mut q = p.clone();
            m.apply(&mut q);
            (q.inflow, q.sections, q.slipstream, q.model)
                == (p.inflow, p.sections, p.slipstream, p.model)
        })
    }
}

impl std::fmt::Display for ModelSet {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for ModelSet {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "paper" => Ok(ModelSet::Paper),
            "validated" => Ok(ModelSet::Validated),
            _ => Err(format!("unknown model set '{s}' (paper or validated)")),
        }
    }
}

/// Intervals per axis of the tabulated metamodel ([`PropellerModelKind::Table`]):
/// omega, U_p and `(W_p / W_max)^2`. The third axis has 32 (16 until the network's
/// training samples on the operating slab `|W_p| <= 6 m/s`, which lies within
/// `(6/22)^2 = 0.074` of that axis: with 16 the table's state derivative at the 6 m/s
/// level trim differed from the network's by 0.0095 rad/s^2 in pitch, with 32 by 0.0003,
/// `crates/dynamics/tests/wind.rs`).
pub const PROPELLER_TABLE_INTERVALS: [usize; 3] = [32, 32, 32];

/// One propeller's mounting.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PropellerMount {
    /// Disk position x, m.
    pub x_m: f64,
    /// Lateral position y, m (right positive).
    pub y_m: f64,
    /// Disk position z, m.
    pub z_m: f64,
    /// Spin direction seen from behind: +1 clockwise, -1 counter-clockwise.
    pub spin: f64,
}

/// Propellers and motors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PropulsionSpec {
    /// Blade table, relative to the vehicle file.
    pub blade: PathBuf,
    /// Propeller diameter, m, overriding the blade table's (the blade scaled
    /// geometrically, pitch/diameter kept; default: the table's).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub diameter_m: Option<f64>,
    /// Geometric pitch at 0.75 R, m, overriding the blade's (every station's pitch
    /// scaled by one factor, applied after `diameter_m`; default: the table's).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pitch_m: Option<f64>,
    /// Propeller model (default metamodel).
    pub model: PropellerModelKind,
    /// The BEMT's induced-velocity model (default `uniform`, the paper's;
    /// `annular_prandtl`: per annulus with Prandtl's tip and hub loss).
    pub inflow: tailsit_aero::propeller::Inflow,
    /// The blade sections (default `single`, the paper's: the blade file's one
    /// `# airfoil:` table; `reynolds`: its `# reynolds_airfoils:` tables at each
    /// station's own Reynolds number).
    pub sections: tailsit_aero::propeller::Sections,
    /// The slipstream's path (default `straight`, the paper's; `skewed`: carried by the
    /// crossflow, so the wing and tail leave it at high incidence).
    pub slipstream: tailsit_aero::slipstream::SlipstreamPath,
    /// Mountings; all propellers share the blade, motor and throttle.
    pub mounts: Vec<PropellerMount>,
    /// Motor constants.
    pub motor: Motor,
    /// Metamodel training box and settings.
    pub metamodel: MetamodelSettings,
}

impl Default for PropulsionSpec {
    fn default() -> Self {
        PropulsionSpec {
            blade: PathBuf::from("../propellers/apcsf_11x4.7.csv"),
            diameter_m: None,
            pitch_m: None,
            model: PropellerModelKind::Metamodel,
            inflow: tailsit_aero::propeller::Inflow::Uniform,
            sections: tailsit_aero::propeller::Sections::Single,
            slipstream: tailsit_aero::slipstream::SlipstreamPath::Straight,
            mounts: vec![
                PropellerMount {
                    x_m: 0.30,
                    y_m: -0.20,
                    z_m: 0.0,
                    spin: 1.0,
                },
                PropellerMount {
                    x_m: 0.30,
                    y_m: 0.20,
                    z_m: 0.0,
                    spin: -1.0,
                },
            ],
            motor: Motor::default(),
            metamodel: MetamodelSettings::default(),
        }
    }
}

/// Flight limits (Table 2), used as constraints by trim and the optimiser.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Limits {
    /// Throttle range, V (default 4..9.5).
    pub throttle_v: [f64; 2],
    /// Horizontal-tail angle-of-attack range, deg (default -15..15).
    pub tail_alpha_deg: [f64; 2],
    /// Pitch-angle range, deg (default -10..100).
    pub pitch_deg: [f64; 2],
    /// Smallest rate of climb in transitions, m/s (default 0).
    pub min_climb_rate_m_s: f64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            throttle_v: [4.0, 9.5],
            tail_alpha_deg: [-15.0, 15.0],
            pitch_deg: [-10.0, 100.0],
            min_climb_rate_m_s: 0.0,
        }
    }
}

impl Default for VehicleSpec {
    fn default() -> Self {
        VehicleSpec {
            name: "unnamed".into(),
            mass: MassSpec::default(),
            environment: Environment::default(),
            wing: WingSpec::default(),
            tail: TailSpec::default(),
            fins: FinSpec::default(),
            fuselage: FuselageSpec::default(),
            gear: GearSpec::default(),
            propulsion: PropulsionSpec::default(),
            limits: Limits::default(),
        }
    }
}

/// A parser message on one line, each part clipped to 120 characters (the TOML
/// parser quotes the offending line, which may be megabytes long).
fn one_line(msg: &str) -> String {
    msg.trim_end()
        .lines()
        .map(|l| {
            if l.chars().count() > 120 {
                let mut c: String = l.chars().take(117).collect();
                c.push_str("...");
                c
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join(" | ")
}

impl VehicleSpec {
    /// Parses a vehicle file's text; `path` names it in errors.
    pub fn from_toml_str(text: &str, path: &Path) -> Result<Self, DynamicsError> {
        let parse_err = |e: toml::de::Error| DynamicsError::Parse {
            path: path.to_path_buf(),
            message: one_line(&e.to_string()),
        };
        let spec: VehicleSpec = toml::from_str(text).map_err(parse_err)?;
        let value: toml::Table = toml::from_str(text).map_err(parse_err)?;
        for key in REQUIRED_FIELDS {
            let mut cur: Option<&toml::Value> = None;
            let mut table = Some(&value);
            for part in key.split('.') {
                cur = table.and_then(|t| t.get(part));
                table = cur.and_then(|v| v.as_table());
            }
            if cur.is_none() {
                return Err(DynamicsError::Invalid {
                    path: path.to_path_buf(),
                    field: key.to_string(),
                    value: "(missing)".into(),
                    message: "required field is missing".into(),
                });
            }
        }
        spec.validate(path)?;
        Ok(spec)
    }

    /// Moves the CG forward by `dx_m` (negative = aft): every component's x position
    /// (wing, tail, fins, propeller mounts), measured from the CG, decreases by it.
    pub fn move_cg_forward(&mut self, dx_m: f64) {
        self.wing.x_m -= dx_m;
        self.tail.x_m -= dx_m;
        self.fins.x_m -= dx_m;
        for m in &mut self.propulsion.mounts {
            m.x_m -= dx_m;
        }
    }

    /// The description as TOML text (every field, units in the names).
    pub fn to_toml_string(&self) -> Result<String, DynamicsError> {
        toml::to_string(self)
            .map_err(|e| DynamicsError::Input(format!("cannot write the vehicle as TOML: {e}")))
    }

    /// Reads and validates a vehicle file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, DynamicsError> {
        let path = path.as_ref();
        let text = tailsit_aero::table::read_text(path).map_err(|cause| DynamicsError::Io {
            path: path.to_path_buf(),
            cause,
        })?;
        Self::from_toml_str(&text, path)
    }

    /// Checks every numeric field; the error names the file, field and value.
    pub fn validate(&self, path: &Path) -> Result<(), DynamicsError> {
        let bad = |field: &str, value: f64, message: &str| DynamicsError::Invalid {
            path: path.to_path_buf(),
            field: field.into(),
            value: format!("{value}"),
            message: message.into(),
        };
        let pos = |field: &str, v: f64, max: f64, unit: &str| {
            if v.is_finite() && v > 0.0 && v <= max {
                Ok(())
            } else if v.is_finite() && v > max {
                Err(bad(
                    field,
                    v,
                    &format!(
                        "implausibly large for a small UAV (limit {max} {unit}); check the unit"
                    ),
                ))
            } else {
                Err(bad(field, v, &format!("must be positive ({unit})")))
            }
        };
        let fin = |field: &str, v: f64, lim: f64| {
            if v.is_finite() && v.abs() <= lim {
                Ok(())
            } else {
                Err(bad(field, v, &format!("must be finite and within +-{lim}")))
            }
        };
        pos("mass.mass_kg", self.mass.mass_kg, 100.0, "kg")?;
        pos(
            "mass.pitch_inertia_kg_m2",
            self.mass.pitch_inertia_kg_m2,
            100.0,
            "kg m^2",
        )?;
        fin("mass.virtual_mass_kg", self.mass.virtual_mass_kg, 100.0)?;
        pos(
            "environment.rho_kg_m3",
            self.environment.rho_kg_m3,
            2.0,
            "kg/m^3",
        )?;
        pos("environment.g_m_s2", self.environment.g_m_s2, 30.0, "m/s^2")?;
        pos("wing.span_m", self.wing.span_m, 20.0, "m")?;
        pos("wing.chord_m", self.wing.chord_m, 5.0, "m")?;
        fin("wing.incidence_deg", self.wing.incidence_deg, 20.0)?;
        fin("wing.x_m", self.wing.x_m, 10.0)?;
        fin("wing.z_m", self.wing.z_m, 10.0)?;
        pos("wing.span_efficiency", self.wing.span_efficiency, 1.0, "-")?;
        if let Err((f, v, m)) = self.wing.hld_params.validate() {
            return Err(bad(&format!("wing.hld_params.{f}"), v, &m));
        }
        pos("tail.span_m", self.tail.span_m, 20.0, "m")?;
        pos("tail.chord_m", self.tail.chord_m, 5.0, "m")?;
        fin("tail.incidence_deg", self.tail.incidence_deg, 20.0)?;
        fin("tail.x_m", self.tail.x_m, 10.0)?;
        fin("tail.z_m", self.tail.z_m, 10.0)?;
        pos("tail.span_efficiency", self.tail.span_efficiency, 1.0, "-")?;
        pos(
            "tail.elevator_chord_ratio",
            self.tail.elevator_chord_ratio,
            1.0,
            "-",
        )?;
        let el = self.tail.elevator_limits_deg;
        if !(el[0] < 0.0 && el[1] > 0.0 && el[0] >= -60.0 && el[1] <= 60.0) {
            return Err(bad(
                "tail.elevator_limits_deg",
                el[0],
                "need lower < 0 < upper within +-60 deg",
            ));
        }
        if self.fins.count > 0 {
            pos("fins.area_m2", self.fins.area_m2, 10.0, "m^2")?;
        }
        fin("fins.x_m", self.fins.x_m, 10.0)?;
        pos("fins.cd0", self.fins.cd0, 1.0, "-")?;
        pos(
            "fuselage.frontal_area_m2",
            self.fuselage.frontal_area_m2,
            10.0,
            "m^2",
        )?;
        fin("fuselage.volume_m3", self.fuselage.volume_m3, 10.0)?;
        pos("fuselage.cd_axial", self.fuselage.cd_axial, 5.0, "-")?;
        pos("fuselage.cd_normal", self.fuselage.cd_normal, 5.0, "-")?;
        let g = &self.gear;
        if let Some(cd) = g.cd_on_wing_area_given {
            fin("gear.cd_on_wing_area", cd, 1.0)?;
            if !g.components.is_empty() {
                return Err(bad(
                    "gear.cd_on_wing_area",
                    cd,
                    "give either cd_on_wing_area or components, not both",
                ));
            }
        }
        if !(g.leakage_protuberance.is_finite() && (0.0..=1.0).contains(&g.leakage_protuberance)) {
            return Err(bad(
                "gear.leakage_protuberance",
                g.leakage_protuberance,
                "need a fraction 0..1 of the components' drag",
            ));
        }
        for (k, c) in g.components.iter().enumerate() {
            let field = |f: &str| format!("gear.components[{k}] ({}).{f}", c.name);
            pos(&field("area_m2"), c.area_m2, 1.0, "m^2")?;
            pos(&field("cd"), c.cd, 5.0, "-")?;
            if c.count == 0 || c.count > 64 {
                return Err(bad(&field("count"), c.count as f64, "need 1..64"));
            }
        }
        if self.propulsion.mounts.is_empty() {
            return Err(bad("propulsion.mounts", 0.0, "need at least one propeller"));
        }
        if self.propulsion.mounts.len() > MAX_PROPELLERS {
            return Err(bad(
                "propulsion.mounts",
                self.propulsion.mounts.len() as f64,
                &format!("at most {MAX_PROPELLERS} propellers"),
            ));
        }
        if self.fins.count > MAX_PROPELLERS {
            return Err(bad(
                "fins.count",
                self.fins.count as f64,
                &format!("at most {MAX_PROPELLERS} fins"),
            ));
        }
        let mm = &self.propulsion.metamodel;
        if !(20..=20_000).contains(&mm.samples) {
            return Err(bad(
                "propulsion.metamodel.samples",
                mm.samples as f64,
                "need 20..20000 training samples",
            ));
        }
        if mm.max_centres == 0 || mm.max_centres > 1000 || mm.max_centres > mm.samples {
            return Err(bad(
                "propulsion.metamodel.max_centres",
                mm.max_centres as f64,
                "need 1..1000 centres and no more than the samples",
            ));
        }
        if mm.tail_degree > 2 {
            return Err(bad(
                "propulsion.metamodel.tail_degree",
                mm.tail_degree as f64,
                "need 0 (a constant), 1 (linear) or 2 (quadratic)",
            ));
        }
        if let Some(d) = self.propulsion.diameter_m {
            pos("propulsion.diameter_m", d, 5.0, "m")?;
        }
        if let Some(p) = self.propulsion.pitch_m {
            pos("propulsion.pitch_m", p, 5.0, "m")?;
        }
        for (i, m) in self.propulsion.mounts.iter().enumerate() {
            fin(&format!("propulsion.mounts[{i}].x_m"), m.x_m, 10.0)?;
            fin(&format!("propulsion.mounts[{i}].y_m"), m.y_m, 10.0)?;
            fin(&format!("propulsion.mounts[{i}].z_m"), m.z_m, 10.0)?;
            if m.spin != 1.0 && m.spin != -1.0 {
                return Err(bad(
                    &format!("propulsion.mounts[{i}].spin"),
                    m.spin,
                    "must be +1 or -1",
                ));
            }
            if m.x_m <= self.wing.x_m {
                return Err(bad(
                    &format!("propulsion.mounts[{i}].x_m"),
                    m.x_m,
                    "a tractor propeller must be ahead of the wing quarter chord",
                ));
            }
        }
        self.propulsion
            .motor
            .validate()
            .map_err(|e| bad("propulsion.motor", f64::NAN, &e.to_string()))?;
        let t = self.limits.throttle_v;
        if !(t[0] > 0.0 && t[1] > t[0] && t[1] < 100.0) {
            return Err(bad(
                "limits.throttle_v",
                t[0],
                "need 0 < lower < upper < 100 V",
            ));
        }
        let a = self.limits.tail_alpha_deg;
        if !(a[0] < 0.0 && a[1] > 0.0) {
            return Err(bad("limits.tail_alpha_deg", a[0], "need lower < 0 < upper"));
        }
        let p = self.limits.pitch_deg;
        if !(p[0] < p[1] && p[0] >= -180.0 && p[1] <= 180.0) {
            return Err(bad(
                "limits.pitch_deg",
                p[0],
                "need lower < upper within +-180",
            ));
        }
        fin(
            "limits.min_climb_rate_m_s",
            self.limits.min_climb_rate_m_s,
            100.0,
        )?;
        Ok(())
    }
}
