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
use crate::airfoil::SectionData;
use crate::real::Real;
use crate::table::Table;
use crate::AeroError;
use num_dual::Dual64;
use std::f64::consts::PI;
use std::path::Path;
use std::sync::Arc;

const N_RADIAL: usize = 12;
const N_AZIMUTH: usize = 4;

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
    section: Arc<SectionData>,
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
        for i in 0..N_RADIAL {
            let x = x0 + (i as f64 + 0.5) * dx;
            r[i] = x * radius;
            c_dr[i] = lerp(r_over_r, c_over_r, x) * radius * dx * radius;
            beta[i] = (lerp(r_over_r, beta_deg, x) + beta_offset_deg).to_radians();
        }
        Ok(Propeller {
            name: name.into(),
            diameter_m,
            blades,
            r,
            c_dr,
            beta,
            section,
        })
    }

    /// Loads a blade file (`r_over_R,c_over_R,beta_deg` with `# diameter_m:`,
    /// `# blades:`, `# airfoil:` (relative to the file) and optional `# beta_offset_deg:`).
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
    }

    /// Bytes that identify everything the propeller's forces depend on (diameter,
    /// blade count, stations and the section table), e.g. as a cache key.
    pub fn fingerprint(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(4096);
        out.extend_from_slice(&self.diameter_m.to_le_bytes());
        out.extend_from_slice(&(self.blades as u64).to_le_bytes());
        for v in self.r.iter().chain(&self.c_dr).chain(&self.beta) {
            out.extend_from_slice(&v.to_le_bytes());
        }
        self.section.fingerprint_into(&mut out);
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

    /// Blade-element thrust, torque and H force for a given induced velocity.
    #[inline]
    pub fn blade_element<T: Real>(&self, rho: f64, omega: T, u_p: T, w_p: T, v0: T) -> (T, T, T) {
        // four azimuths 0, 90, 180, 270 deg: sin psi = 0, 1, 0, -1; the two with
        // sin psi = 0 are identical, so three distinct ones with weights 2, 1, 1
        const SIN_PSI: [f64; 3] = [0.0, 1.0, -1.0];
        const WEIGHT: [f64; 3] = [2.0, 1.0, 1.0];
        // (with derivatives, always the three: at W_p = 0 they carry d/dW_p)
        let n_psi = if w_p.val() == 0.0 && T::NDERIV == 0 {
            1
        } else {
            3
        };
        let u_a = u_p + v0;
        let zero = T::cst(0.0);
        let (mut t, mut q, mut h) = (zero, zero, zero);
        for j in 0..n_psi {
            let sp = SIN_PSI[j];
            let (mut tj, mut qj, mut hj) = (zero, zero, zero);
            for i in 0..N_RADIAL {
                let u_t = omega * self.r[i] + w_p * sp;
                let w2 = u_t * u_t + u_a * u_a;
                if w2.val() < 1e-12 {
                    continue;
                }
                let w = w2.sqrt();
                let phi = u_a.atan2_r(u_t);
                let s = self.section.coeffs(-phi + self.beta[i]);
                let qc = w2 * (0.5 * rho) * self.c_dr[i];
                let (cphi, sphi) = (u_t.div_r(w), u_a.div_r(w));
                let dt = qc * (s.cl * cphi - s.cd * sphi);
                let dft = qc * (s.cl * sphi + s.cd * cphi);
                tj += dt;
                qj += dft * self.r[i];
                hj += dft * sp;
            }
            let wj = if n_psi == 1 { 1.0 } else { WEIGHT[j] };
            t += tj * wj;
            q += qj * wj;
            h += hj * wj;
        }
        let k = self.blades as f64 / if n_psi == 1 { 1.0 } else { N_AZIMUTH as f64 };
        (t * k, q * k, h * k)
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

    /// The induced velocity at one operating point (real values): the root of
    /// `T_BE(v0) = T_mom(v0)` chosen as the module documentation says.
    fn induced_root(&self, rho: f64, om: f64, u: f64, w: f64) -> (f64, Root) {
        let f =
            |v: f64| self.blade_element(rho, om, u, w, v).0 - self.momentum_thrust(rho, u, w, v);
        let v_b = (-u).max(0.0);
        let f_b = f(v_b);
        let scale = (om * self.radius_m()).max(u.abs()).max(w.abs()).max(1.0);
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
            (illinois(&f, v_b, f_b, hi, f_hi), Root::Solved)
        } else {
            // windmilling: root in [-u/2, 0]
            let lo = -0.5 * u.max(0.0);
            let f_lo = f(lo);
            if f_lo < 0.0 {
                (lo, Root::Held)
            } else {
                (illinois(&f, lo, f_lo, v_b, f_b), Root::Solved)
            }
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
