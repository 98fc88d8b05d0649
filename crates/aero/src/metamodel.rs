//! The propeller metamodel: Gaussian RBF networks over (omega, U_p, W_p)
//! trained on the direct BEMT (Section III.B.2).
//!
//! Inputs are scaled to the unit cube: `omega / omega_max`,
//! `(U_p - U_min)/(U_max - U_min)` and `(W_p / W_max)^2` (thrust, torque and `v0` are
//! even in `W_p`, so the square keeps them smooth through `W_p = 0`). The
//! outputs are thrust, torque, induced velocity and `H / W_p` (the in-plane force
//! is odd in `W_p`); `H` is rebuilt as `W_p (H/W_p)`. The model's domain is the
//! training box cut at the axial inflow ratio `U_p / (omega R) <= 0.3`
//! (`inflow_ratio_max`): beyond the box the network is evaluated at the nearest box
//! point, beyond the cut where it stands, and in both cases
//! [`PropellerMetamodel::in_range`] says so, so that callers flag the point as out of the
//! model's range.
//!
//! **Training** (the paper's method: orthogonal least squares on a Latin hypercube).
//! One set of 120 Gaussian centres serves the four outputs, fitted beside a quadratic
//! polynomial in the unit-cube inputs (`tail_degree`; the centres are chosen for what the
//! polynomial leaves), spread 0.3, singular values below 1e-9 of the largest dropped in
//! the weight solve; 900 samples over the box and 900 more on the operating slab
//! `|W_p| <= 6 m/s` (`slab_samples`), those beyond the inflow-ratio cut dropped. These
//! were chosen by the rules in `tests/metamodel_operating_points.rs` (each written before
//! the figures it judges): with the reference's measured 11x4.7 the largest thrust error
//! at the vehicle's feasible trims is 0.466 % of the largest thrust (1.398 % before the
//! slab and the cut, the eighth rule), 0.484 % on a grid the choice did not see, and
//! 0.763 % at the nodes of the five paper transitions (issue 16's target 1 %), at the same
//! number of Gaussians. The trims reach inflow ratios up to 0.185, the paper transitions
//! 0.23 (their braking descent); beyond 0.3 lies the deep windmill of the box's low-speed
//! corner, which no trim or transition reaches and which took the fit's effort.
use crate::propeller::{Propeller, PropellerOutput};
use crate::rbf::{latin_hypercube, RbfNetwork, RbfSettings};
use crate::real::Real;
use crate::AeroError;
use serde::{Deserialize, Serialize};

/// Training box and network settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MetamodelSettings {
    /// Shaft speed range, rad/s (default 250..1000).
    pub omega_rad_s: [f64; 2],
    /// Axial inflow range, m/s (default -5..24).
    pub u_p_m_s: [f64; 2],
    /// Largest in-plane inflow magnitude, m/s (default 22).
    pub w_p_max_m_s: f64,
    /// Latin-hypercube training points (default 900).
    pub samples: usize,
    /// Seed of the Latin hypercube (default 20140601).
    pub seed: u64,
    /// Gaussian spread in unit-cube units (default 0.3).
    pub spread: f64,
    /// Largest number of centres (default 120).
    pub max_centres: usize,
    /// Air density used for training, kg/m^3 (default 1.225).
    pub rho_kg_m3: f64,
    /// Relative singular-value cutoff of the weight solve (default 1e-9; a cutoff keeps
    /// the weights small, so that round-off does not make the model noisy).
    pub rcond: f64,
    /// Degree of the polynomial fitted beside the Gaussians in the unit-cube inputs
    /// (0: a constant, 1: linear, 2: quadratic; default 2).
    pub tail_degree: usize,
    /// Training samples added on the operating slab `|W_p| <= slab_w_p_max_m_s` (a Latin
    /// hypercube of `seed + 1` over the whole shaft-speed and axial-inflow ranges),
    /// beside the `samples` of the whole box (default 900).
    pub slab_samples: usize,
    /// The slab's largest in-plane inflow, m/s (default 6).
    pub slab_w_p_max_m_s: f64,
    /// Where set, the training domain and the model's range are the box cut at this
    /// axial inflow ratio `U_p / (omega R)` (samples beyond it dropped; `in_range` false
    /// beyond it; default 0.3; a value above the box's largest ratio, `U_max / (omega_min
    /// R)`, keeps the whole box).
    pub inflow_ratio_max: Option<f64>,
}

impl Default for MetamodelSettings {
    fn default() -> Self {
        MetamodelSettings {
            omega_rad_s: [250.0, 1000.0],
            u_p_m_s: [-5.0, 24.0],
            w_p_max_m_s: 22.0,
            samples: 900,
            seed: 20140601,
            spread: 0.3,
            max_centres: 120,
            rho_kg_m3: 1.225,
            rcond: 1e-9,
            tail_degree: 2,
            slab_samples: 900,
            slab_w_p_max_m_s: 6.0,
            inflow_ratio_max: Some(0.3),
        }
    }
}

/// A trained propeller metamodel.
#[derive(Debug, Clone)]
pub struct PropellerMetamodel {
    pub(crate) net: RbfNetwork<3, 4>,
    pub(crate) settings: MetamodelSettings,
    pub(crate) scale: [f64; 4],
    /// When set, the network tabulated on a grid and interpolated (see
    /// [`PropellerMetamodel::tabulated`]); `eval` uses it instead of the network.
    pub(crate) table: Option<std::sync::Arc<TricubicTable>>,
    /// The range's cut as `U_p <= cut * omega` (`inflow_ratio_max` times the radius;
    /// infinite without a cut, and for the tabulated BEMT, which holds over the box).
    pub(crate) cut_m: f64,
}

/// The metamodel's network tabulated on a uniform grid over the unit cube (one node
/// beyond each face, where the Gaussian sum continues smoothly) and interpolated by
/// tensor-product Catmull-Rom cubics: C1, exact on cubics, and written in the model's
/// scalar so that its derivatives are those of the interpolant exactly.
#[derive(Debug, Clone, PartialEq)]
pub struct TricubicTable {
    /// Intervals per unit-cube axis.
    pub intervals: [usize; 3],
    /// Node values (scaled outputs), x fastest, with the extra node at each end.
    values: Vec<[f64; 4]>,
}

/// Catmull-Rom weights at fractional position t in [0, 1).
#[inline]
fn catmull_rom<T: Real>(t: T) -> [T; 4] {
    let t2 = t * t;
    let t3 = t2 * t;
    [
        (t2 * 2.0 - t3 - t) * 0.5,
        (t3 * 3.0 - t2 * 5.0 + 2.0) * 0.5,
        (t2 * 4.0 - t3 * 3.0 + t) * 0.5,
        (t3 - t2) * 0.5,
    ]
}

impl TricubicTable {
    fn build(net: &RbfNetwork<3, 4>, intervals: [usize; 3]) -> Self {
        Self::from_fn(intervals, |x| net.eval::<f64>(x))
    }

    /// The table of `f` at the nodes (unit-cube coordinates, one node beyond each face),
    /// evaluated in parallel (each node on its own: the same table on any thread count).
    fn from_fn(intervals: [usize; 3], f: impl Fn(&[f64; 3]) -> [f64; 4] + Sync) -> Self {
        use rayon::prelude::*;
        let n = intervals.map(|k| k + 3);
        let values = (0..n[0] * n[1] * n[2])
            .into_par_iter()
            .map(|idx| {
                let (i, j, k) = (idx % n[0], (idx / n[0]) % n[1], idx / (n[0] * n[1]));
                f(&[
                    (i as f64 - 1.0) / intervals[0] as f64,
                    (j as f64 - 1.0) / intervals[1] as f64,
                    (k as f64 - 1.0) / intervals[2] as f64,
                ])
            })
            .collect();
        TricubicTable { intervals, values }
    }

    /// Interpolates at a unit-cube point (clamped to the cube).
    #[inline]
    pub fn eval<T: Real>(&self, x: &[T; 3]) -> [T; 4] {
        let n = self.intervals.map(|k| k + 3);
        let mut w = [[T::cst(0.0); 4]; 3];
        let mut base = [0usize; 3];
        for d in 0..3 {
            let m = self.intervals[d];
            let u = x[d].clamp_r(0.0, 1.0) * m as f64;
            let cell = (u.val().floor().max(0.0) as usize).min(m - 1);
            w[d] = catmull_rom(u - cell as f64);
            base[d] = cell; // node cell-1 has index cell (one extra node before 0)
        }
        let mut out = [T::cst(0.0); 4];
        for c in 0..4 {
            for b in 0..4 {
                let wbc = w[1][b] * w[2][c];
                let row = ((base[2] + c) * n[1] + base[1] + b) * n[0] + base[0];
                for a in 0..4 {
                    let v = &self.values[row + a];
                    let wt = w[0][a] * wbc;
                    for o in 0..4 {
                        out[o] += wt * v[o];
                    }
                }
            }
        }
        out
    }
}

/// Refuses table intervals outside 2..200 per axis.
fn check_intervals(intervals: [usize; 3]) -> Result<(), AeroError> {
    match intervals.iter().find(|k| !(2..=200).contains(*k)) {
        Some(&k) => Err(AeroError::param(
            "table intervals",
            k as f64,
            "need 2..200 per axis",
        )),
        None => Ok(()),
    }
}

/// The range's cut `inflow_ratio_max * R` (infinite without one).
pub(crate) fn cut_m(prop: &Propeller, s: &MetamodelSettings) -> Result<f64, AeroError> {
    match s.inflow_ratio_max {
        None => Ok(f64::INFINITY),
        Some(l) if l > 0.0 && l.is_finite() => Ok(l * prop.radius_m()),
        Some(l) => Err(AeroError::param(
            "inflow_ratio_max",
            l,
            "must be positive and finite",
        )),
    }
}

impl PropellerMetamodel {
    /// Trains the metamodel on the direct BEMT of `prop` (deterministic for a seed).
    pub fn train(prop: &Propeller, s: &MetamodelSettings) -> Result<Self, AeroError> {
        if !(s.omega_rad_s[1] > s.omega_rad_s[0] && s.omega_rad_s[0] >= 0.0) {
            return Err(AeroError::param(
                "omega_rad_s",
                s.omega_rad_s[0],
                "need 0 <= min < max",
            ));
        }
        if !(s.u_p_m_s[1] > s.u_p_m_s[0]) {
            return Err(AeroError::param("u_p_m_s", s.u_p_m_s[0], "need min < max"));
        }
        if !(s.w_p_max_m_s > 0.0) {
            return Err(AeroError::param(
                "w_p_max_m_s",
                s.w_p_max_m_s,
                "must be positive",
            ));
        }
        if s.samples < 20 {
            return Err(AeroError::param(
                "samples",
                s.samples as f64,
                "need at least 20",
            ));
        }
        if s.slab_samples > 0 && !(s.slab_w_p_max_m_s > 0.0 && s.slab_w_p_max_m_s <= s.w_p_max_m_s)
        {
            return Err(AeroError::param(
                "slab_w_p_max_m_s",
                s.slab_w_p_max_m_s,
                "need 0 < slab_w_p_max_m_s <= w_p_max_m_s",
            ));
        }
        let mut x = latin_hypercube::<3>(s.samples, s.seed);
        if s.slab_samples > 0 {
            // the third unit coordinate is (W_p / W_max)^2
            let top = (s.slab_w_p_max_m_s / s.w_p_max_m_s).powi(2);
            x.extend(
                latin_hypercube::<3>(s.slab_samples, s.seed.wrapping_add(1))
                    .into_iter()
                    .map(|p| [p[0], p[1], p[2] * top]),
            );
        }
        let mut m = PropellerMetamodel {
            net: RbfNetwork::train(&[[0.0; 3]], &[[0.0; 4]], &RbfSettings::default())?,
            settings: *s,
            scale: [1.0; 4],
            table: None,
            cut_m: cut_m(prop, s)?,
        };
        if m.cut_m.is_finite() {
            x.retain(|p| {
                let (om, u, _) = m.unit_to_inputs(p);
                u <= m.cut_m * om
            });
            if x.len() < 20 {
                return Err(AeroError::param(
                    "inflow_ratio_max",
                    s.inflow_ratio_max.unwrap_or(f64::NAN),
                    "leaves fewer than 20 training samples in the box",
                ));
            }
        }
        // the samples' BEMT solves, on rayon's workers (each on its own: the same bits)
        let raw: Vec<[f64; 4]> = {
            use rayon::prelude::*;
            let m = &m;
            x.par_iter().map(|p| m.bemt_outputs(prop, p)).collect()
        };
        let scale: [f64; 4] =
            std::array::from_fn(|k| raw.iter().map(|v| v[k].abs()).fold(1e-12, f64::max));
        let y: Vec<[f64; 4]> = raw
            .iter()
            .map(|v| std::array::from_fn(|k| v[k] / scale[k]))
            .collect();
        let rs = RbfSettings {
            spread: s.spread,
            max_centres: s.max_centres,
            goal: 1e-9,
            rcond: s.rcond,
            tail_degree: s.tail_degree,
        };
        m.net = RbfNetwork::train(&x, &y, &rs)?;
        m.scale = scale;
        Ok(m)
    }

    /// The BEMT's outputs at a unit-cube point, as the network models them: thrust,
    /// torque, induced velocity and `H / W_p` (`W_p` at least 0.05 m/s), unscaled.
    fn bemt_outputs(&self, prop: &Propeller, p: &[f64; 3]) -> [f64; 4] {
        let (om, u, w) = self.unit_to_inputs(p);
        let w = w.max(0.05);
        let o = prop.solve(self.settings.rho_kg_m3, om, u, w);
        [
            o.thrust_n,
            o.torque_nm,
            o.induced_velocity_m_s,
            o.inplane_force_n / w,
        ]
    }

    fn unit_to_inputs(&self, p: &[f64; 3]) -> (f64, f64, f64) {
        let s = &self.settings;
        (
            s.omega_rad_s[0] + p[0] * (s.omega_rad_s[1] - s.omega_rad_s[0]),
            s.u_p_m_s[0] + p[1] * (s.u_p_m_s[1] - s.u_p_m_s[0]),
            s.w_p_max_m_s * p[2].sqrt(),
        )
    }

    /// Whether an operating point lies inside the training domain (the box, cut at
    /// `inflow_ratio_max` where that is set).
    pub fn in_range(&self, omega_rad_s: f64, u_p_m_s: f64, w_p_m_s: f64) -> bool {
        let s = &self.settings;
        (s.omega_rad_s[0]..=s.omega_rad_s[1]).contains(&omega_rad_s)
            && (s.u_p_m_s[0]..=s.u_p_m_s[1]).contains(&u_p_m_s)
            && w_p_m_s.abs() <= s.w_p_max_m_s
            && u_p_m_s <= self.cut_m * omega_rad_s
    }

    /// The training box and settings.
    pub fn settings(&self) -> &MetamodelSettings {
        &self.settings
    }

    /// Largest output weight of the network (scaled outputs).
    pub fn max_weight(&self) -> f64 {
        self.net.max_weight()
    }

    /// Number of RBF centres.
    pub fn n_centres(&self) -> usize {
        self.net.n_centres()
    }

    /// The same metamodel evaluated through a [`TricubicTable`] of its network with
    /// `intervals` per axis (omega, U_p, (W_p/W_max)^2): several times cheaper, and
    /// within the interpolation error of the network (measured in the tests).
    pub fn tabulated(&self, intervals: [usize; 3]) -> Result<Self, AeroError> {
        check_intervals(intervals)?;
        Ok(PropellerMetamodel {
            table: Some(std::sync::Arc::new(TricubicTable::build(
                &self.net, intervals,
            ))),
            ..self.clone()
        })
    }

    /// The direct BEMT of `prop` tabulated on the grid of [`Self::tabulated`] (this
    /// metamodel's box, input map and output scales; thrust, torque, induced velocity and
    /// `H / W_p` at every node, `W_p` at least 0.05 m/s as in training): as cheap to
    /// evaluate as the tabulated network, and closer to the BEMT than the network is
    /// (measured in `tests/metamodel_operating_points.rs`). Below the `(W_p/W_max)^2 = 0`
    /// face, where the BEMT has no meaning, the node is the quadratic extrapolation of
    /// the first three, so the first cell's cubic reproduces a quadratic there. Costs
    /// one BEMT solve per node (about 40 000 at 32 x 32 x 32 intervals).
    pub fn tabulated_bemt(
        &self,
        prop: &Propeller,
        intervals: [usize; 3],
    ) -> Result<Self, AeroError> {
        check_intervals(intervals)?;
        let bemt = |p: &[f64; 3]| -> [f64; 4] {
            let y = self.bemt_outputs(prop, p);
            std::array::from_fn(|k| y[k] / self.scale[k])
        };
        let h = 1.0 / intervals[2] as f64;
        let table = TricubicTable::from_fn(intervals, |x| {
            if x[2] >= 0.0 {
                bemt(x)
            } else {
                let at = |t: f64| bemt(&[x[0], x[1], t]);
                let (f0, f1, f2) = (at(0.0), at(h), at(2.0 * h));
                std::array::from_fn(|o| 3.0 * f0[o] - 3.0 * f1[o] + f2[o])
            }
        });
        Ok(PropellerMetamodel {
            table: Some(std::sync::Arc::new(table)),
            cut_m: f64::INFINITY,
            ..self.clone()
        })
    }

    /// Whether evaluations go through the table.
    pub fn is_tabulated(&self) -> bool {
        self.table.is_some()
    }

    /// Evaluates thrust, torque, induced velocity and H force.
    #[inline]
    pub fn eval<T: Real>(&self, omega_rad_s: T, u_p_m_s: T, w_p_m_s: T) -> PropellerOutput<T> {
        let s = &self.settings;
        let x = [
            ((omega_rad_s - s.omega_rad_s[0]) / (s.omega_rad_s[1] - s.omega_rad_s[0]))
                .clamp_r(0.0, 1.0),
            ((u_p_m_s - s.u_p_m_s[0]) / (s.u_p_m_s[1] - s.u_p_m_s[0])).clamp_r(0.0, 1.0),
            (w_p_m_s / s.w_p_max_m_s).powi(2).min_r(T::cst(1.0)),
        ];
        let y = match &self.table {
            Some(t) => t.eval(&x),
            None => self.net.eval(&x),
        };
        PropellerOutput {
            thrust_n: y[0] * self.scale[0],
            torque_nm: y[1] * self.scale[1],
            induced_velocity_m_s: y[2] * self.scale[2],
            inplane_force_n: y[3] * self.scale[3] * w_p_m_s,
        }
    }
}
