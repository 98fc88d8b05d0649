//! Blade-element / momentum propeller with Glauert's hypothesis (Section III.B).
//!
//! The inflow has an axial component `U_p` (along the shaft, positive when the
//! propeller advances into the air) and an in-plane component `W_p` (the tail-sitter
//! sees both, from hover to edgewise flow). The induced velocity `v0` is uniform
//! over the disk and axial; the rotational slipstream is ignored.
//!
//! * Momentum (Glauert): `T = 2 rho A v0 sqrt((U_p + v0)^2 + W_p^2)`.
//! * Blade element at radius `r` and azimuth `psi`: tangential speed
//!   `u_t = omega r + W_p sin psi`, axial speed `u_a = U_p + v0`, inflow angle
//!   `phi = atan2(u_a, u_t)`, angle of attack `beta - phi`; lift and drag from the
//!   section table. Thrust, torque and the in-plane (H) force are averaged over four
//!   azimuths (one when `W_p = 0`, where all four coincide) and integrated over
//!   twelve radial stations by the midpoint rule.
//! * `v0` solves `T_BE(v0) = T_mom(v0)` by a bracketed Illinois (regula falsi)
//!   iteration. **Root choice**: in descent (`U_p < 0`) momentum thrust vanishes at
//!   both `v0 = 0` and `v0 = -U_p`; the root taken is the largest one,
//!   `v0 > -U_p`, the normal working state continuous with hover. For negative
//!   thrust (windmilling) `v0 < 0` is sought down to `-U_p / 2`, where Glauert's
//!   formula stops being monotone (turbulent-wake state); beyond it `v0` is held
//!   there, so every input gives a finite answer.
//!
//! The H force is along the in-plane relative wind: it opposes the in-plane
//! motion of the propeller (`H` has the sign of `W_p`).
//!
//! **Inflow models** ([`Inflow`]): the above is the paper's uniform inflow. The
//! alternative [`Inflow::AnnularPrandtl`] balances blade element and momentum per
//! annulus (`dT = 4 pi r dr rho F v sqrt((U_p + v)^2 + W_p^2)`, one `v` per station,
//! the same root choice), with Prandtl's tip- and hub-loss factor `F`: the usual
//! means of bringing a BEMT to measured static thrust (the uniform model has no tip
//! loss and over-predicts it).
use crate::airfoil::{SectionCoeffs, SectionData};
use crate::real::Real;
use crate::table::Table;
use crate::AeroError;
use num_dual::Dual64;
use std::f64::consts::PI;
use std::path::Path;
use std::sync::Arc;

const N_RADIAL: usize = 12;
const N_AZIMUTH: usize = 4;

/// Dynamic viscosity of air, Pa s (ISA sea level), for the stations' Reynolds numbers
/// ([`Propeller::with_reynolds_sections`]).
pub const AIR_VISCOSITY_PA_S: f64 = 1.789e-5;

/// Propeller forces at one operating point.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PropellerOutput<T = f64> {
    /// Thrust along the shaft, N.
    pub thrust_n: T,
    /// Shaft (drag) torque, N m.
    pub torque_nm: T,
    /// In-plane force along the in-plane relative wind (sign of `W_p`), N.
    pub inplane_force_n: T,
    /// Uniform induced velocity at the disk, m/s.
    pub induced_velocity_m_s: T,
}

/// How the BEMT finds the induced velocity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Inflow {
    /// The paper's model: one induced velocity over the whole disk, from Glauert's
    /// momentum balance of the whole thrust (no tip loss).
    #[default]
    Uniform,
    /// Blade-element momentum theory per annulus (one induced velocity per radial
    /// station, from the momentum balance of the annulus with Glauert's total velocity
    /// `sqrt((U_p + v)^2 + W_p^2)`), with Prandtl's tip- and hub-loss factor
    /// `F = (2/pi) acos(exp(-B (R - r) / (2 r sin(phi))))` (and the same with the hub
    /// radius) on the momentum side.
    AnnularPrandtl,
}

/// Which section tables the blade elements read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Sections {
    /// The paper's model: the blade file's one `# airfoil:` table at every station.
    #[default]
    Single,
    /// The blade file's `# reynolds_airfoils:` tables, looked up at each station's own
    /// Reynolds number ([`Propeller::with_reynolds_sections`]).
    Reynolds,
}

/// A propeller: blade stations, section data, air density.
#[derive(Debug, Clone)]
pub struct Propeller {
    /// Name (file metadata).
    pub name: String,
    /// Diameter, m.
    pub diameter_m: f64,
    /// Blade count.
    pub blades: usize,
    r: [f64; N_RADIAL],
    c_dr: [f64; N_RADIAL],
    beta: [f64; N_RADIAL],
    /// Annulus width of each station, m.
    dr: f64,
    /// Hub radius (the first station's inner edge), m.
    r_hub: f64,
    section: Arc<SectionData>,
    /// Section tables at several Reynolds numbers (ascending), looked up at each
    /// station's own Reynolds number ([`Propeller::with_reynolds_sections`]); empty:
    /// `section` everywhere.
    sections_by_re: Vec<Arc<SectionData>>,
    /// `ln` of their Reynolds numbers.
    ln_re: Vec<f64>,
    /// The blade file's `# reynolds_airfoils:` tables (not in use until
    /// [`Propeller::with_sections`] selects [`Sections::Reynolds`]).
    reynolds_airfoils: Vec<Arc<SectionData>>,
    /// Chord of each station, m.
    chord: [f64; N_RADIAL],
    /// The blade table's `beta_offset_deg`, rad (part of every `beta`; left out of
    /// [`Propeller::pitch_m`]).
    beta_offset: f64,
    /// The induced-velocity model (default: the paper's uniform inflow).
    pub inflow: Inflow,
}

impl Propeller {
    /// Builds a propeller from blade stations (r/R, c/R, beta in deg, increasing r/R).
    /// `beta_offset_deg` is added to every beta (to refer a table's pitch to the
    /// section polar's chord line).
    pub fn from_stations(
        name: &str,
        diameter_m: f64,
        blades: usize,
        r_over_r: &[f64],
        c_over_r: &[f64],
        beta_deg: &[f64],
        beta_offset_deg: f64,
        section: Arc<SectionData>,
    ) -> Result<Self, AeroError> {
        if !(diameter_m.is_finite() && diameter_m > 0.0) {
            return Err(AeroError::param(
                "diameter_m",
                diameter_m,
                "must be positive",
            ));
        }
        if blades == 0 {
            return Err(AeroError::param("blades", 0.0, "need at least one blade"));
        }
        let n = r_over_r.len();
        if n < 2 || c_over_r.len() != n || beta_deg.len() != n {
            return Err(AeroError::param(
                "stations",
                n as f64,
                "need >= 2 stations of equal length",
            ));
        }
        let radius = 0.5 * diameter_m;
        let (x0, x1) = (r_over_r[0], r_over_r[n - 1]);
        let dx = (x1 - x0) / N_RADIAL as f64;
        let mut r = [0.0; N_RADIAL];
        let mut c_dr = [0.0; N_RADIAL];
        let mut beta = [0.0; N_RADIAL];
        let mut chord = [0.0; N_RADIAL];
        for i in 0..N_RADIAL {
            let x = x0 + (i as f64 + 0.5) * dx;
            r[i] = x * radius;
            chord[i] = lerp(r_over_r, c_over_r, x) * radius;
            c_dr[i] = chord[i] * dx * radius;
            beta[i] = (lerp(r_over_r, beta_deg, x) + beta_offset_deg).to_radians();
        }
        Ok(Propeller {
            name: name.into(),
            diameter_m,
            blades,
            r,
            c_dr,
            beta,
            dr: radius * dx,
            r_hub: radius * x0,
            section,
            sections_by_re: Vec::new(),
            ln_re: Vec::new(),
            reynolds_airfoils: Vec::new(),
            chord,
            beta_offset: beta_offset_deg.to_radians(),
            inflow: Inflow::Uniform,
        })
    }

    /// The same propeller with its sections looked up at each station's own Reynolds
    /// number `Re = rho W c / mu` (W the section's relative speed, c its chord,
    /// [`AIR_VISCOSITY_PA_S`]) in `tables` (two or more, each with its `reynolds`),
    /// interpolated linearly in `ln Re` between the two nearest and held at the ends.
    /// Without it the single table of the blade file is used at every station (the
    /// paper's model).
    pub fn with_reynolds_sections(
        mut self,
        mut tables: Vec<Arc<SectionData>>,
    ) -> Result<Self, AeroError> {
        if tables.len() < 2 {
            return Err(AeroError::param(
                "reynolds sections",
                tables.len() as f64,
                "need two or more tables",
            ));
        }
        tables.sort_by(|a, b| a.reynolds.total_cmp(&b.reynolds));
        for w in tables.windows(2) {
            if !(w[0].reynolds > 0.0 && w[1].reynolds > w[0].reynolds) {
                return Err(AeroError::param(
                    "reynolds sections",
                    w[1].reynolds,
                    "need distinct positive Reynolds numbers",
                ));
            }
        }
        self.ln_re = tables.iter().map(|t| t.reynolds.ln()).collect();
        self.sections_by_re = tables;
        Ok(self)
    }

    /// The same propeller with the section model `sections`: [`Sections::Single`], the
    /// blade file's `# airfoil:` table everywhere, or [`Sections::Reynolds`], its
    /// `# reynolds_airfoils:` tables at each station's Reynolds number (an error naming
    /// the header when the blade file gives none).
    pub fn with_sections(self, sections: Sections) -> Result<Self, AeroError> {
        match sections {
            Sections::Single => {
                let mut p = self;
                p.sections_by_re.clear();
                p.ln_re.clear();
                Ok(p)
            }
            Sections::Reynolds if self.reynolds_airfoils.is_empty() => Err(AeroError::param(
                "reynolds_airfoils",
                0.0,
                "the blade file gives no '# reynolds_airfoils: FILE, FILE, ...' tables \
                 (needed by sections = \"reynolds\")",
            )),
            Sections::Reynolds => {
                let t = self.reynolds_airfoils.clone();
                self.with_reynolds_sections(t)
            }
        }
    }

    /// The section model in use.
    pub fn sections(&self) -> Sections {
        if self.sections_by_re.is_empty() {
            Sections::Single
        } else {
            Sections::Reynolds
        }
    }

    /// Section coefficients of station `i` at angle of attack `alpha` and relative
    /// speed `w`.
    #[inline]
    fn section_coeffs<T: Real>(&self, i: usize, rho: f64, alpha: T, w: T) -> SectionCoeffs<T> {
        if self.sections_by_re.is_empty() {
            return self.section.coeffs(alpha);
        }
        let x = (w * (rho * self.chord[i] / AIR_VISCOSITY_PA_S)).ln();
        let n = self.ln_re.len();
        let xv = x.val();
        if xv <= self.ln_re[0] {
            return self.sections_by_re[0].coeffs(alpha);
        }
        if xv >= self.ln_re[n - 1] {
            return self.sections_by_re[n - 1].coeffs(alpha);
        }
        let k = self.ln_re.partition_point(|v| *v <= xv).clamp(1, n - 1) - 1;
        let t = (x - self.ln_re[k]) / (self.ln_re[k + 1] - self.ln_re[k]);
        let (a, b) = (
            self.sections_by_re[k].coeffs(alpha),
            self.sections_by_re[k + 1].coeffs(alpha),
        );
        let one = T::cst(1.0);
        SectionCoeffs {
            cl: a.cl * (one - t) + b.cl * t,
            cd: a.cd * (one - t) + b.cd * t,
            cm: a.cm * (one - t) + b.cm * t,
        }
    }

    /// The blade's geometric pitch at 0.75 R, m: `2 pi r tan(beta)` of the blade
    /// table (without its `beta_offset_deg`), as propellers are named (an 11x7 has
    /// 0.1778 m).
    pub fn pitch_m(&self) -> f64 {
        // (interpolated in the stations' pitch, which the pitch scaling scales exactly)
        let pitch: Vec<f64> = (self.r.iter().zip(&self.beta))
            .map(|(r, b)| 2.0 * PI * r * (b - self.beta_offset).tan())
            .collect();
        lerp(&self.r, &pitch, 0.75 * self.radius_m())
    }

    /// The same blade at another diameter and/or pitch (a design study's propeller
    /// dimensions). Diameter: the blade scaled geometrically (c/R and the blade angles
    /// kept, so the pitch grows with the diameter, pitch/diameter kept). Pitch: applied
    /// after the diameter, it scales the geometric pitch `2 pi r tan(beta)` of every
    /// station by one factor, so that the pitch at 0.75 R is `pitch_m` (the pitch
    /// distribution's shape kept). The section table and blade count are unchanged.
    pub fn resized(
        mut self,
        diameter_m: Option<f64>,
        pitch_m: Option<f64>,
    ) -> Result<Self, AeroError> {
        if let Some(d) = diameter_m {
            if !(d.is_finite() && d > 0.0 && d < 5.0) {
                return Err(AeroError::param(
                    "diameter_m",
                    d,
                    "must be a propeller diameter in metres (0..5)",
                ));
            }
            let s = d / self.diameter_m;
            for i in 0..N_RADIAL {
                self.r[i] *= s;
                self.c_dr[i] *= s * s;
                self.chord[i] *= s;
            }
            self.dr *= s;
            self.r_hub *= s;
            self.diameter_m = d;
        }
        if let Some(p) = pitch_m {
            if !(p.is_finite() && p > 0.0 && p < 5.0 * self.diameter_m) {
                return Err(AeroError::param(
                    "pitch_m",
                    p,
                    "must be positive and below five diameters (m)",
                ));
            }
            let k = p / self.pitch_m();
            for b in &mut self.beta {
                let table = *b - self.beta_offset;
                *b = (table.tan() * k).atan() + self.beta_offset;
            }
        }
        Ok(self)
    }

    /// Loads a blade file (`r_over_R,c_over_R,beta_deg` with `# diameter_m:`,
    /// `# blades:`, `# airfoil:` (relative to the file) and optional `# beta_offset_deg:`
    /// and `# reynolds_airfoils:`, a comma-separated list of tables of the same section
    /// at several Reynolds numbers, each giving its `# reynolds:`, for
    /// [`Sections::Reynolds`]).
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, AeroError> {
        let path = path.as_ref();
        let t = Table::read(path, &["r_over_R", "c_over_R", "beta_deg"])?;
        t.require_increasing("r_over_R")?;
        for (line, row) in &t.rows {
            if !(row[0] > 0.0 && row[0] <= 1.0) {
                return Err(t.error(*line, "r_over_R", format!("{} is outside (0, 1]", row[0])));
            }
            if row[1] <= 0.0 {
                return Err(t.error(
                    *line,
                    "c_over_R",
                    format!("chord {} must be positive", row[1]),
                ));
            }
        }
        let d = t.meta_f64("diameter_m")?;
        let b = t.meta_f64("blades")?;
        if !(d > 0.0 && d < 5.0) {
            return Err(t.error(
                0,
                "diameter_m",
                format!("{d} m is not a propeller diameter (expected metres, 0..5)"),
            ));
        }
        if !((1.0..=8.0).contains(&b) && b.fract() == 0.0) {
            return Err(t.error(0, "blades", format!("{b} is not a blade count 1..8")));
        }
        let off = t
            .meta
            .get("beta_offset_deg")
            .map(|_| t.meta_f64("beta_offset_deg"))
            .transpose()?
            .unwrap_or(0.0);
        let foil = t
            .meta
            .get("airfoil")
            .ok_or_else(|| t.error(0, "airfoil", "missing '# airfoil: FILE'".into()))?;
        let foil_path = path.parent().unwrap_or(Path::new(".")).join(foil);
        let section = Arc::new(SectionData::from_file(&foil_path)?);
        let mut reynolds_airfoils = Vec::new();
        if let Some(list) = t.meta.get("reynolds_airfoils") {
            for f in list.split(',').map(str::trim).filter(|f| !f.is_empty()) {
                let table =
                    SectionData::from_file(path.parent().unwrap_or(Path::new(".")).join(f))?;
                if !(table.reynolds.is_finite() && table.reynolds > 0.0) {
                    return Err(t.error(
                        0,
                        "reynolds_airfoils",
                        format!("{f} gives no positive '# reynolds:'"),
                    ));
                }
                reynolds_airfoils.push(Arc::new(table));
            }
            if reynolds_airfoils.len() < 2 {
                return Err(t.error(
                    0,
                    "reynolds_airfoils",
                    format!("{} table(s): need two or more", reynolds_airfoils.len()),
                ));
            }
            let mut re: Vec<f64> = reynolds_airfoils.iter().map(|a| a.reynolds).collect();
            re.sort_by(f64::total_cmp);
            if re.windows(2).any(|w| w[1] <= w[0]) {
                return Err(t.error(
                    0,
                    "reynolds_airfoils",
                    "two tables at the same Reynolds number".into(),
                ));
            }
        }
        let col = |k: usize| t.rows.iter().map(|r| r.1[k]).collect::<Vec<_>>();
        let name = t
            .meta
            .get("name")
            .cloned()
            .unwrap_or_else(|| path.display().to_string());
        Self::from_stations(
            &name,
            d,
            b as usize,
            &col(0),
            &col(1),
            &col(2),
            off,
            section,
        )
        .map(|mut p| {
            p.reynolds_airfoils = reynolds_airfoils;
            p
        })
    }

    /// The same propeller with another induced-velocity model.
    pub fn with_inflow(mut self, inflow: Inflow) -> Self {
        self.inflow = inflow;
        self
    }

    /// Bytes that identify everything the propeller's forces depend on (diameter,
    /// blade count, stations, the section table and the inflow model), e.g. as a cache
    /// key.
    pub fn fingerprint(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(4096);
        if self.inflow != Inflow::Uniform {
            // (the uniform model's fingerprint is unchanged, so its caches stay valid)
            out.extend_from_slice(b"inflow:annular-prandtl;");
        }
        out.extend_from_slice(&self.diameter_m.to_le_bytes());
        out.extend_from_slice(&(self.blades as u64).to_le_bytes());
        for v in self.r.iter().chain(&self.c_dr).chain(&self.beta) {
            out.extend_from_slice(&v.to_le_bytes());
        }
        self.section.fingerprint_into(&mut out);
        if !self.sections_by_re.is_empty() {
            out.extend_from_slice(b"sections-by-reynolds;");
            for t in &self.sections_by_re {
                out.extend_from_slice(&t.reynolds.to_le_bytes());
                t.fingerprint_into(&mut out);
            }
        }
        out
    }

    /// Radius, m.
    pub fn radius_m(&self) -> f64 {
        0.5 * self.diameter_m
    }

    /// Disk area, m^2.
    pub fn disk_area_m2(&self) -> f64 {
        PI * self.radius_m().powi(2)
    }

    /// Blade-element thrust, torque and H force for a given induced velocity (the sum
    /// of the per-station forces over the stations, all at the same `v0`).
    #[inline]
    pub fn blade_element<T: Real>(&self, rho: f64, omega: T, u_p: T, w_p: T, v0: T) -> (T, T, T) {
        let zero = T::cst(0.0);
        let (mut t, mut q, mut h) = (zero, zero, zero);
        for i in 0..N_RADIAL {
            let (ti, qi, hi) = self.station(i, rho, omega, u_p, w_p, v0);
            t += ti;
            q += qi;
            h += hi;
        }
        (t, q, h)
    }

    /// Blade-element thrust, torque and H force of station `i` for its induced
    /// velocity `v`, averaged over four azimuths 0, 90, 180, 270 deg (`sin psi` = 0, 1,
    /// 0, -1: the two with `sin psi = 0` are identical, so three distinct ones with
    /// weights 2, 1, 1; one when `W_p = 0` and no derivatives are carried, where all
    /// four coincide).
    #[inline]
    fn station<T: Real>(&self, i: usize, rho: f64, omega: T, u_p: T, w_p: T, v: T) -> (T, T, T) {
        const SIN_PSI: [f64; 3] = [0.0, 1.0, -1.0];
        const WEIGHT: [f64; 3] = [2.0, 1.0, 1.0];
        let n_psi = if w_p.val() == 0.0 && T::NDERIV == 0 {
            1
        } else {
            3
        };
        let u_a = u_p + v;
        let zero = T::cst(0.0);
        let (mut t, mut q, mut h) = (zero, zero, zero);
        for j in 0..n_psi {
            let sp = SIN_PSI[j];
            let u_t = omega * self.r[i] + w_p * sp;
            let w2 = u_t * u_t + u_a * u_a;
            if w2.val() < 1e-12 {
                continue;
            }
            let w = w2.sqrt();
            let phi = u_a.atan2_r(u_t);
            let s = self.section_coeffs(i, rho, -phi + self.beta[i], w);
            let qc = w2 * (0.5 * rho) * self.c_dr[i];
            let (cphi, sphi) = (u_t.div_r(w), u_a.div_r(w));
            let wj = if n_psi == 1 { 1.0 } else { WEIGHT[j] };
            t += qc * (s.cl * cphi - s.cd * sphi) * wj;
            let dft = qc * (s.cl * sphi + s.cd * cphi);
            q += dft * self.r[i] * wj;
            h += dft * sp * wj;
        }
        let k = self.blades as f64 / if n_psi == 1 { 1.0 } else { N_AZIMUTH as f64 };
        (t * k, q * k, h * k)
    }

    /// Momentum thrust of annulus `i` with Prandtl's tip and hub loss, for its induced
    /// velocity `v`: `4 pi r dr rho F v sqrt((U_p + v)^2 + W_p^2)`, with `F` from the
    /// inflow angle `atan2(U_p + v, omega r)`.
    #[inline]
    fn annulus_momentum<T: Real>(&self, i: usize, rho: f64, omega: T, u_p: T, w_p: T, v: T) -> T {
        let r = self.r[i];
        let radius = self.radius_m();
        let u_a = u_p + v;
        let ut = omega * r;
        let w2 = ut * ut + u_a * u_a;
        let f = if w2.val() < 1e-12 {
            T::cst(1.0)
        } else {
            // |sin phi| made smooth and kept above 1e-3, sqrt(sin^2 phi + 1e-6), so that F
            // stays defined and differentiable where the axial flow through the annulus
            // vanishes (descent near the vortex-ring state, where the root sits)
            let sphi = (u_a * u_a + w2 * 1e-6).sqrt().div_r(w2.sqrt());
            let b = self.blades as f64 / 2.0;
            let ft = ((sphi * r).recip() * (-(b * (radius - r)))).exp().acos() * (2.0 / PI);
            let fh = if self.r_hub > 0.0 {
                ((sphi * self.r_hub).recip() * (-(b * (r - self.r_hub))))
                    .exp()
                    .acos()
                    * (2.0 / PI)
            } else {
                T::cst(1.0)
            };
            ft * fh
        };
        v * f * (4.0 * PI * r * self.dr * rho) * (u_a * u_a + w_p * w_p).sqrt()
    }

    /// Momentum-theory thrust for an induced velocity (Glauert).
    #[inline]
    pub fn momentum_thrust<T: Real>(&self, rho: f64, u_p: T, w_p: T, v0: T) -> T {
        v0 * (2.0 * rho * self.disk_area_m2()) * ((u_p + v0).powi(2) + w_p * w_p).sqrt()
    }

    /// Solves the BEMT at shaft speed `omega_rad_s` (>= 0), axial inflow `u_p_m_s`
    /// and in-plane inflow `w_p_m_s`, with air density `rho_kg_m3`.
    pub fn solve<T: Real>(
        &self,
        rho_kg_m3: f64,
        omega_rad_s: T,
        u_p_m_s: T,
        w_p_m_s: T,
    ) -> PropellerOutput<T> {
        let om = omega_rad_s.max_r(T::cst(0.0));
        if self.inflow == Inflow::AnnularPrandtl {
            return self.solve_annular(rho_kg_m3, om, u_p_m_s, w_p_m_s);
        }
        let (v0, root) = self.induced_root(rho_kg_m3, om.val(), u_p_m_s.val(), w_p_m_s.val());
        let v = match root {
            Root::Solved if T::NDERIV > 0 => {
                // implicit-function theorem: the root's derivatives are those of
                // R(v, p) = T_BE - T_mom = 0, dv/dp = -R_p / R_v; taken by chord-Newton
                // steps in the caller's scalar from the converged real root (the slope
                // R_v in f64), each step making one more derivative order exact
                let r = |v: T| {
                    self.blade_element(rho_kg_m3, om, u_p_m_s, w_p_m_s, v).0
                        - self.momentum_thrust(rho_kg_m3, u_p_m_s, w_p_m_s, v)
                };
                let d = Dual64::from_re(v0).derivative();
                let (omd, ud, wd) = (
                    Dual64::from(om.val()),
                    Dual64::from(u_p_m_s.val()),
                    Dual64::from(w_p_m_s.val()),
                );
                let r_v = (self.blade_element(rho_kg_m3, omd, ud, wd, d).0
                    - self.momentum_thrust(rho_kg_m3, ud, wd, d))
                .eps;
                let mut v = T::cst(v0);
                if r_v != 0.0 && r_v.is_finite() {
                    for _ in 0..T::NDERIV {
                        v = (v - r(v) / r_v).with_val(v0);
                    }
                }
                v
            }
            Root::Solved => T::cst(v0),
            // windmilling past the turbulent-wake limit: v0 is held at -U_p / 2
            Root::Held => (u_p_m_s.max_r(T::cst(0.0)) * -0.5).with_val(v0),
        };
        let (thrust, torque, h) = self.blade_element(rho_kg_m3, om, u_p_m_s, w_p_m_s, v);
        PropellerOutput {
            thrust_n: thrust,
            torque_nm: torque,
            inplane_force_n: h,
            induced_velocity_m_s: v,
        }
    }

    /// [`Inflow::AnnularPrandtl`]: one induced velocity per station, each the root of
    /// its annulus' balance (chosen like the uniform one), derivatives by the
    /// implicit-function theorem per station; the returned induced velocity (for the
    /// slipstream) is the area-weighted mean over the disk.
    fn solve_annular<T: Real>(&self, rho: f64, om: T, u: T, w: T) -> PropellerOutput<T> {
        let zero = T::cst(0.0);
        let (mut thrust, mut torque, mut h) = (zero, zero, zero);
        let (mut v_area, mut area) = (zero, 0.0);
        let (omr, ur, wr) = (om.val(), u.val(), w.val());
        for i in 0..N_RADIAL {
            let f = |v: f64| {
                self.station(i, rho, omr, ur, wr, v).0
                    - self.annulus_momentum(i, rho, omr, ur, wr, v)
            };
            let scale = (omr * self.r[i]).max(ur.abs()).max(wr.abs()).max(1.0);
            let (mut v0, root) = induced_root(&f, ur, scale);
            let (omd, ud, wd) = (Dual64::from(omr), Dual64::from(ur), Dual64::from(wr));
            let slope = |v: f64| {
                let d = Dual64::from_re(v).derivative();
                (self.station(i, rho, omd, ud, wd, d).0
                    - self.annulus_momentum(i, rho, omd, ud, wd, d))
                .eps
            };
            if root == Root::Solved {
                // two Newton steps polish the bracketed root to round-off (an annulus'
                // residual is small, and the bracket's tolerance showed as noise in
                // difference quotients of the forces)
                for _ in 0..2 {
                    let r_v = slope(v0);
                    let step = f(v0) / r_v;
                    if r_v != 0.0 && step.is_finite() && step.abs() < 0.1 * scale {
                        v0 -= step;
                    }
                }
            }
            let v = match root {
                Root::Solved if T::NDERIV > 0 => {
                    let r_v = slope(v0);
                    let mut v = T::cst(v0);
                    if r_v != 0.0 && r_v.is_finite() {
                        for _ in 0..T::NDERIV {
                            let res = self.station(i, rho, om, u, w, v).0
                                - self.annulus_momentum(i, rho, om, u, w, v);
                            v = (v - res / r_v).with_val(v0);
                        }
                    }
                    v
                }
                Root::Solved => T::cst(v0),
                Root::Held => (u.max_r(T::cst(0.0)) * -0.5).with_val(v0),
            };
            let (ti, qi, hi) = self.station(i, rho, om, u, w, v);
            thrust += ti;
            torque += qi;
            h += hi;
            let a = 2.0 * PI * self.r[i] * self.dr;
            v_area += v * a;
            area += a;
        }
        PropellerOutput {
            thrust_n: thrust,
            torque_nm: torque,
            inplane_force_n: h,
            induced_velocity_m_s: v_area / area,
        }
    }

    /// The induced velocity at one operating point (real values): the root of
    /// `T_BE(v0) = T_mom(v0)` chosen as the module documentation says.
    fn induced_root(&self, rho: f64, om: f64, u: f64, w: f64) -> (f64, Root) {
        let f =
            |v: f64| self.blade_element(rho, om, u, w, v).0 - self.momentum_thrust(rho, u, w, v);
        let scale = (om * self.radius_m()).max(u.abs()).max(w.abs()).max(1.0);
        induced_root(&f, u, scale)
    }
}

/// The root of a blade-element minus momentum residual `f` at axial inflow `u`
/// (`scale` a typical speed), chosen as the module documentation says.
fn induced_root(f: &impl Fn(f64) -> f64, u: f64, scale: f64) -> (f64, Root) {
    let v_b = (-u).max(0.0);
    let f_b = f(v_b);
    if f_b == 0.0 {
        (v_b, Root::Solved)
    } else if f_b > 0.0 {
        // root above v_b: f decreases there; expand until it changes sign
        let mut hi = v_b + 0.05 * scale;
        let mut f_hi = f(hi);
        let mut n = 0;
        while f_hi > 0.0 && n < 40 {
            hi = v_b + 2.0 * (hi - v_b);
            f_hi = f(hi);
            n += 1;
        }
        (illinois(f, v_b, f_b, hi, f_hi), Root::Solved)
    } else {
        // windmilling: root in [-u/2, 0]
        let lo = -0.5 * u.max(0.0);
        let f_lo = f(lo);
        if f_lo < 0.0 {
            (lo, Root::Held)
        } else {
            (illinois(f, lo, f_lo, v_b, f_b), Root::Solved)
        }
    }
}

/// How the induced velocity was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Root {
    /// A root of the momentum/blade-element balance.
    Solved,
    /// Held at the turbulent-wake limit `-U_p / 2`.
    Held,
}

/// Illinois regula falsi on a bracket with f(a), f(b) of opposite signs.
fn illinois(f: &impl Fn(f64) -> f64, mut a: f64, mut fa: f64, mut b: f64, mut fb: f64) -> f64 {
    if fa * fb > 0.0 {
        return if fa.abs() < fb.abs() { a } else { b };
    }
    let mut side = 0i8;
    for _ in 0..100 {
        let c = (a * fb - b * fa) / (fb - fa);
        if (b - a).abs() < 1e-10 * (1.0 + c.abs()) {
            return c;
        }
        let fc = f(c);
        if fc == 0.0 {
            return c;
        }
        if fc * fb > 0.0 {
            b = c;
            fb = fc;
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            a = c;
            fa = fc;
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        }
        if (fc).abs() < 1e-12 {
            return c;
        }
    }
    (a * fb - b * fa) / (fb - fa)
}

/// Piecewise-linear interpolation in a sorted table (clamped).
fn lerp(x: &[f64], y: &[f64], at: f64) -> f64 {
    let n = x.len();
    if at <= x[0] {
        return y[0];
    }
    if at >= x[n - 1] {
        return y[n - 1];
    }
    let i = x.partition_point(|v| *v <= at) - 1;
    let t = (at - x[i]) / (x[i + 1] - x[i]);
    y[i] + t * (y[i + 1] - y[i])
}
