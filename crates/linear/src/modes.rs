//! Eigenvalues, eigenvectors and named modes of a [`LinearModel`].
//!
//! `A` is balanced by the state scales first (`A~ = D^-1 A D`, `D = diag(scales)`, a
//! similarity, so the eigenvalues are unchanged), decomposed by a real Schur
//! decomposition, and every eigenvector is the null vector of `A~ - lambda I` (complex
//! SVD). The states that take part in a mode are measured by the modal participation
//! factors `p_ki = |v_ki w_ik|` (right eigenvector `v_i`, left eigenvector `w_i`, the
//! rows of `V^-1`; Perez-Arriaga, Verghese & Schweppe 1982): unlike the eigenvector's
//! components they do not depend on the states' units. Where the eigenvector matrix
//! is singular (a defective `A`) the components of the eigenvector in scaled states
//! ([`crate::linearize::STATE_SCALES`]) stand in for them.
//!
//! # Names
//! A mode is named only where the physics makes the name clear; otherwise it is an
//! oscillation, divergence or subsidence with its dominant states listed.
//! - The exactly zero eigenvalue of the altitude (the model does not depend on `H`):
//!   [`ModeKind::AltitudeNeutral`].
//! - A real mode whose largest participation is the shaft speed:
//!   [`ModeKind::MotorLag`].
//! - In hover-like flight ([`Regime::Hover`]: V < 1 m/s or an angle of attack of 60 deg
//!   or more, so that the thrust carries the weight): an oscillatory pair with pitch
//!   (theta or Q) among its dominant states is the hover pitch oscillation, an unstable
//!   real mode with pitch among its dominant states the hover pitch divergence, a
//!   stable real mode whose largest participation is `U` (the body x axis points up
//!   in hover, so `U` is the climb speed) the heave subsidence.
//! - In wing-borne flight ([`Regime::WingBorne`]: the free wing's angle of attack within
//!   its stall angles): of two or more oscillatory pairs the fastest is the short
//!   period if `W` or `Q` participate at least as much as `U`, the slowest the phugoid
//!   if `U` participates at least as much as `W`; a single pair is the phugoid when `U`
//!   dominates `W`, else the short period.
use crate::linearize::LinearModel;
use crate::LinearError;
use nalgebra::{Complex, DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// The kind of a mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ModeKind {
    /// Wing-borne short-period pitch oscillation (angle of attack and pitch rate).
    ShortPeriod,
    /// Wing-borne phugoid (speed and pitch attitude, slow).
    Phugoid,
    /// Hover pitch oscillation (attitude coupled with horizontal velocity).
    HoverPitchOscillation,
    /// Hover pitch divergence (real, unstable).
    HoverPitchDivergence,
    /// Hover heave subsidence (the climb speed's damping by the propellers).
    HoverHeave,
    /// Motor and propeller lag (shaft speed).
    MotorLag,
    /// The neutral altitude integrator (eigenvalue exactly zero).
    AltitudeNeutral,
    /// An oscillatory mode without a clearer name.
    Oscillation,
    /// An unstable real mode without a clearer name.
    Divergence,
    /// A stable real mode without a clearer name.
    Subsidence,
}

impl ModeKind {
    /// Name as written in files and printed.
    pub fn name(self) -> &'static str {
        match self {
            ModeKind::ShortPeriod => "short_period",
            ModeKind::Phugoid => "phugoid",
            ModeKind::HoverPitchOscillation => "hover_pitch_oscillation",
            ModeKind::HoverPitchDivergence => "hover_pitch_divergence",
            ModeKind::HoverHeave => "hover_heave",
            ModeKind::MotorLag => "motor_lag",
            ModeKind::AltitudeNeutral => "altitude_neutral",
            ModeKind::Oscillation => "oscillation",
            ModeKind::Divergence => "divergence",
            ModeKind::Subsidence => "subsidence",
        }
    }
}

/// The flight regime a trim point belongs to, for naming its modes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Regime {
    /// V < 1 m/s or angle of attack >= 60 deg: the thrust carries the weight.
    Hover,
    /// Between hover and wing-borne flight.
    Transitional,
    /// The free wing's angle of attack within its stall angles.
    WingBorne,
}

impl Regime {
    /// The regime of a linear model's trim point.
    pub fn of(m: &LinearModel) -> Regime {
        let alpha = m.state.alpha_rad();
        let (lo, hi) = m.wing_stall_rad;
        if m.hover || m.airspeed_m_s < 1.0 || alpha >= 60f64.to_radians() {
            Regime::Hover
        } else if m.alpha_wing_free_rad >= lo && m.alpha_wing_free_rad <= hi {
            Regime::WingBorne
        } else {
            Regime::Transitional
        }
    }
    /// Name as written in files.
    pub fn name(self) -> &'static str {
        match self {
            Regime::Hover => "hover",
            Regime::Transitional => "transitional",
            Regime::WingBorne => "wing_borne",
        }
    }
}

/// One mode: a real eigenvalue, or a complex-conjugate pair (the one with positive
/// imaginary part is stored).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Mode {
    /// What it is.
    pub kind: ModeKind,
    /// Real part of the eigenvalue, 1/s.
    pub real_1_s: f64,
    /// Imaginary part (damped frequency), rad/s; 0 for a real mode.
    pub imag_rad_s: f64,
    /// Natural frequency |lambda|, rad/s.
    pub natural_frequency_rad_s: f64,
    /// Damping ratio -Re(lambda)/|lambda| (1 for a stable real mode, -1 for an unstable
    /// one, as python-control's `damp` reports them; NaN at lambda = 0).
    pub damping_ratio: f64,
    /// Period of an oscillatory mode, s (NaN for a real mode).
    pub period_s: f64,
    /// Time for the amplitude to double, s (NaN unless unstable).
    pub time_to_double_s: f64,
    /// Time for the amplitude to halve, s (NaN unless stable).
    pub time_to_half_s: f64,
    /// Participation factor of each state (model state order), the largest 1.
    pub participation: Vec<f64>,
    /// The states with participation >= 0.3, largest first.
    pub dominant_states: Vec<&'static str>,
    /// Eigenvector in SI units (real parts), normalised so that its largest scaled
    /// component is 1.
    pub eigenvector_re: Vec<f64>,
    /// Imaginary parts of the eigenvector.
    pub eigenvector_im: Vec<f64>,
    /// Popov-Belevitch-Hautus controllability of the mode:
    /// `sigma_min([lambda I - A~, B~]) / sigma_max([A~, B~])` in scaled states and inputs;
    /// 0 means the inputs cannot move this mode at all.
    pub controllability: f64,
}

impl Mode {
    /// The eigenvalue.
    pub fn eigenvalue(&self) -> Complex<f64> {
        Complex::new(self.real_1_s, self.imag_rad_s)
    }
    /// Whether the mode is a complex-conjugate pair.
    pub fn oscillatory(&self) -> bool {
        self.imag_rad_s > 0.0
    }
    /// Whether the mode grows (Re lambda > 0).
    pub fn unstable(&self) -> bool {
        self.real_1_s > 0.0
    }
    fn part(&self, states: &[&str], name: &str) -> f64 {
        states
            .iter()
            .position(|s| *s == name)
            .map(|i| self.participation[i])
            .unwrap_or(0.0)
    }
}

/// The eigen-decomposition in scaled states.
#[derive(Debug, Clone)]
pub(crate) struct Eigen {
    /// Eigenvalues (conjugate pairs both present).
    pub values: Vec<Complex<f64>>,
    /// Right eigenvectors in scaled states, largest component 1.
    pub vectors: Vec<DVector<Complex<f64>>>,
    /// Left eigenvectors (rows of the inverse of the right-eigenvector matrix), scaled
    /// states; `None` when that matrix is singular.
    pub left: Option<DMatrix<Complex<f64>>>,
    /// A~ and B~.
    pub a_scaled: DMatrix<f64>,
    pub b_scaled: DMatrix<f64>,
}

fn cplx(m: &DMatrix<f64>) -> DMatrix<Complex<f64>> {
    m.map(|v| Complex::new(v, 0.0))
}

/// Index of the smallest singular value and its value.
fn smallest(s: &DVector<f64>) -> (usize, f64) {
    s.iter()
        .copied()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap_or((0, f64::NAN))
}

pub(crate) fn eigen(m: &LinearModel) -> Result<Eigen, LinearError> {
    let n = m.n();
    let (a_scaled, b_scaled) = m.scaled();
    if !a_scaled.iter().all(|v| v.is_finite()) {
        return Err(LinearError::Eigen);
    }
    let schur = nalgebra::linalg::Schur::try_new(a_scaled.clone(), f64::EPSILON, 100_000)
        .ok_or(LinearError::Eigen)?;
    let norm = a_scaled.norm().max(1e-300);
    let mut values: Vec<Complex<f64>> = schur
        .complex_eigenvalues()
        .iter()
        .map(|l| {
            if l.im.abs() <= 1e-12 * norm {
                Complex::new(l.re, 0.0)
            } else {
                *l
            }
        })
        .collect();
    // slowest first, then by imaginary part (a pair stays together, + before -)
    values.sort_by(|x, y| x.norm().total_cmp(&y.norm()).then(y.im.total_cmp(&x.im)));
    let ac = cplx(&a_scaled);
    let mut vectors = Vec::with_capacity(n);
    for l in &values {
        let mut mm = ac.clone();
        for i in 0..n {
            mm[(i, i)] -= *l;
        }
        let svd = mm.svd(false, true);
        let vt = svd.v_t.ok_or(LinearError::Eigen)?;
        let (k, _) = smallest(&svd.singular_values);
        let mut v: DVector<Complex<f64>> = vt.row(k).adjoint();
        let big = v
            .iter()
            .copied()
            .max_by(|x, y| x.norm().total_cmp(&y.norm()))
            .unwrap_or(Complex::new(1.0, 0.0));
        if !(big.norm() > 0.0) {
            return Err(LinearError::Eigen);
        }
        v /= big;
        vectors.push(v);
    }
    let vmat = DMatrix::from_fn(n, n, |i, j| vectors[j][i]);
    let left = vmat
        .try_inverse()
        .filter(|w| w.iter().all(|c| c.re.is_finite() && c.im.is_finite()));
    Ok(Eigen {
        values,
        vectors,
        left,
        a_scaled,
        b_scaled,
    })
}

/// The eigenvalues of `A` (slowest first; conjugate pairs both present).
pub fn eigenvalues(m: &LinearModel) -> Result<Vec<Complex<f64>>, LinearError> {
    Ok(eigen(m)?.values)
}

/// The full eigen-decomposition `A = V diag(lambda) V^-1` in SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct EigenDecomposition {
    /// Eigenvalues, slowest first (conjugate pairs both present, + before -).
    pub values: Vec<Complex<f64>>,
    /// Right eigenvectors as columns, SI units.
    pub right: DMatrix<Complex<f64>>,
    /// `V^-1`: its rows are the left eigenvectors (`w_i^T A = lambda_i w_i^T`,
    /// `w_i^T v_j = delta_ij`); `None` when `A` is defective.
    pub left: Option<DMatrix<Complex<f64>>>,
}

/// The eigen-decomposition of `A` (see [`EigenDecomposition`]).
pub fn eigen_decomposition(m: &LinearModel) -> Result<EigenDecomposition, LinearError> {
    let e = eigen(m)?;
    let n = m.n();
    let right = DMatrix::from_fn(n, n, |i, j| e.vectors[j][i] * m.scales[i]);
    let left = right.clone().try_inverse();
    Ok(EigenDecomposition {
        values: e.values,
        right,
        left,
    })
}

/// The modes of a linear model, slowest first (see the module docs for the names).
pub fn modes(m: &LinearModel) -> Result<Vec<Mode>, LinearError> {
    let e = eigen(m)?;
    let n = m.n();
    let ab = {
        let mut ab = DMatrix::zeros(n, n + e.b_scaled.ncols());
        ab.view_mut((0, 0), (n, n)).copy_from(&e.a_scaled);
        ab.view_mut((0, n), (n, e.b_scaled.ncols()))
            .copy_from(&e.b_scaled);
        ab
    };
    let ab_norm = ab
        .clone()
        .svd(false, false)
        .singular_values
        .max()
        .max(1e-300);
    let abc = cplx(&ab);
    let a_norm = e.a_scaled.norm().max(1e-300);
    let mut out = Vec::new();
    for (idx, (l, v)) in e.values.iter().zip(&e.vectors).enumerate() {
        if l.im < 0.0 {
            continue;
        }
        let mut participation: Vec<f64> = match &e.left {
            Some(w) => (0..n).map(|k| (v[k] * w[(idx, k)]).norm()).collect(),
            None => v.iter().map(|c| c.norm()).collect(),
        };
        let pmax = participation.iter().copied().fold(0.0, f64::max);
        if pmax > 0.0 {
            participation.iter_mut().for_each(|p| *p /= pmax);
        }
        let mut order: Vec<usize> = (0..n).filter(|i| participation[*i] >= 0.3).collect();
        order.sort_by(|i, j| participation[*j].total_cmp(&participation[*i]));
        let mut pbh = -abc.clone();
        for i in 0..n {
            pbh[(i, i)] += *l;
        }
        let controllability = smallest(&pbh.svd(false, false).singular_values).1 / ab_norm;
        let wn = l.norm();
        let phys: Vec<Complex<f64>> = v.iter().zip(&m.scales).map(|(c, s)| c * *s).collect();
        let nan = f64::NAN;
        out.push(Mode {
            kind: ModeKind::Subsidence,
            real_1_s: l.re,
            imag_rad_s: l.im,
            natural_frequency_rad_s: wn,
            damping_ratio: if wn > 0.0 { -l.re / wn } else { nan },
            period_s: if l.im > 0.0 {
                std::f64::consts::TAU / l.im
            } else {
                nan
            },
            time_to_double_s: if l.re > 0.0 { 2f64.ln() / l.re } else { nan },
            time_to_half_s: if l.re < 0.0 { -(2f64.ln()) / l.re } else { nan },
            participation,
            dominant_states: order.iter().map(|i| m.states[*i]).collect(),
            eigenvector_re: phys.iter().map(|c| c.re).collect(),
            eigenvector_im: phys.iter().map(|c| c.im).collect(),
            controllability,
        });
    }
    name_modes(m, &mut out, a_norm);
    Ok(out)
}

fn name_modes(m: &LinearModel, modes: &mut [Mode], a_norm: f64) {
    let st = &m.states;
    let regime = Regime::of(m);
    let largest = |md: &Mode| -> &str {
        let i = md
            .participation
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map(|x| x.0)
            .unwrap_or(0);
        st[i]
    };
    let pitchy = |md: &Mode| {
        md.dominant_states
            .iter()
            .any(|s| *s == "theta_rad" || *s == "q_rad_s")
    };
    // neutral altitude, motor lag and the generic names first
    for md in modes.iter_mut() {
        md.kind = if md.natural_frequency_rad_s <= 1e-10 * a_norm && largest(md) == "h_m" {
            // a structural zero (the model does not depend on H): round-off removed
            md.real_1_s = 0.0;
            md.imag_rad_s = 0.0;
            md.natural_frequency_rad_s = 0.0;
            md.damping_ratio = f64::NAN;
            md.time_to_double_s = f64::NAN;
            md.time_to_half_s = f64::NAN;
            ModeKind::AltitudeNeutral
        } else if !md.oscillatory() && largest(md) == "omega_rad_s" {
            ModeKind::MotorLag
        } else if md.oscillatory() {
            ModeKind::Oscillation
        } else if md.unstable() {
            ModeKind::Divergence
        } else {
            ModeKind::Subsidence
        };
    }
    match regime {
        Regime::Hover => {
            for md in modes.iter_mut() {
                md.kind = match md.kind {
                    ModeKind::Oscillation if pitchy(md) => ModeKind::HoverPitchOscillation,
                    ModeKind::Divergence if pitchy(md) => ModeKind::HoverPitchDivergence,
                    ModeKind::Subsidence if largest(md) == "u_m_s" => ModeKind::HoverHeave,
                    k => k,
                };
            }
        }
        Regime::WingBorne => {
            let mut pairs: Vec<usize> = (0..modes.len())
                .filter(|i| modes[*i].kind == ModeKind::Oscillation)
                .collect();
            pairs.sort_by(|i, j| {
                modes[*i]
                    .natural_frequency_rad_s
                    .total_cmp(&modes[*j].natural_frequency_rad_s)
            });
            let p = |md: &Mode, s: &str| md.part(st, s);
            match pairs.as_slice() {
                [] => {}
                [one] => {
                    let md = &mut modes[*one];
                    md.kind = if p(md, "u_m_s") > p(md, "w_m_s") {
                        ModeKind::Phugoid
                    } else {
                        ModeKind::ShortPeriod
                    };
                }
                [slow, .., fast] => {
                    let f = &mut modes[*fast];
                    if p(f, "w_m_s").max(p(f, "q_rad_s")) >= p(f, "u_m_s") {
                        f.kind = ModeKind::ShortPeriod;
                    }
                    let s = &mut modes[*slow];
                    if p(s, "u_m_s") >= p(s, "w_m_s") {
                        s.kind = ModeKind::Phugoid;
                    }
                }
            }
        }
        Regime::Transitional => {}
    }
}
