//! Airfoil section data over the full circle, with C1 periodic interpolation.
//!
//! A table gives `cl`, `cd`, `cm` (quarter chord) against angle of attack from
//! -180 to +180 deg. It is interpolated by a periodic monotone cubic Hermite
//! spline (Fritsch-Carlson PCHIP) through the table's own knots, which is C1 and
//! does not overshoot near stall. For speed that spline is resampled once, at load,
//! onto a uniform 0.25 deg grid with its exact values and slopes, and evaluated by
//! cubic Hermite interpolation there: O(1) per lookup and still C1.
use crate::real::{lift, taylor_seed, Real};
use crate::table::Table;
use crate::AeroError;
use num_dual::Dual64;
use std::f64::consts::PI;
use std::path::Path;

/// Section coefficients at one angle of attack.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SectionCoeffs<T = f64> {
    /// Lift coefficient.
    pub cl: T,
    /// Drag coefficient.
    pub cd: T,
    /// Pitching-moment coefficient about the quarter chord (nose up positive).
    pub cm: T,
}

/// Full-circle section data with C1 periodic interpolation.
#[derive(Debug, Clone)]
pub struct SectionData {
    /// Airfoil name (from the file's metadata).
    pub name: String,
    /// Reynolds number the table is for.
    pub reynolds: f64,
    h: f64,
    inv_h: f64,
    // Per uniform node: [cl, cd, cm] and their slopes d/dalpha (per rad).
    val: Vec<[f64; 3]>,
    der: Vec<[f64; 3]>,
}

const RESAMPLE_DEG: f64 = 0.25;

impl SectionData {
    /// Appends bytes that identify the interpolant (node spacing, values, slopes).
    pub(crate) fn fingerprint_into(&self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.h.to_le_bytes());
        for v in self.val.iter().chain(&self.der).flatten() {
            out.extend_from_slice(&v.to_le_bytes());
        }
    }

    /// Loads a table file (`alpha_deg,cl,cd,cm`, see `data/airfoils/README.md`).
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, AeroError> {
        let path = path.as_ref();
        let t = Table::read(path, &["alpha_deg", "cl", "cd", "cm"])?;
        Self::from_table(&t)
    }

    /// Builds section data from a parsed table.
    pub fn from_table(t: &Table) -> Result<Self, AeroError> {
        t.require_increasing("alpha_deg")?;
        let first = &t.rows[0];
        let last = &t.rows[t.rows.len() - 1];
        if (first.1[0] + 180.0).abs() > 1e-9 {
            return Err(t.error(
                first.0,
                "alpha_deg",
                format!("table must start at -180, starts at {}", first.1[0]),
            ));
        }
        if (last.1[0] - 180.0).abs() > 1e-9 {
            return Err(t.error(
                last.0,
                "alpha_deg",
                format!("table must end at +180, ends at {}", last.1[0]),
            ));
        }
        for (k, name) in [(1, "cl"), (2, "cd"), (3, "cm")] {
            if (first.1[k] - last.1[k]).abs() > 1e-6 {
                return Err(t.error(
                    last.0,
                    name,
                    format!(
                        "not periodic: {} at -180 but {} at +180",
                        first.1[k], last.1[k]
                    ),
                ));
            }
        }
        for (line, r) in &t.rows {
            if r[2] < 0.0 {
                return Err(t.error(*line, "cd", format!("negative drag {}", r[2])));
            }
            // section coefficients of any airfoil stay within a few units (flat plate
            // at 90 deg: cd ~ 2); larger values are a unit or column mistake
            for (k, name) in [(1, "cl"), (2, "cd"), (3, "cm")] {
                if r[k].abs() > 10.0 {
                    return Err(t.error(
                        *line,
                        name,
                        format!("{:.3e} is not a section coefficient (|value| <= 10)", r[k]),
                    ));
                }
            }
        }
        let x: Vec<f64> = t.rows.iter().map(|r| r.1[0].to_radians()).collect();
        let cols: [Vec<f64>; 3] = [1, 2, 3].map(|k| t.rows.iter().map(|r| r.1[k]).collect());
        let name = t
            .meta
            .get("airfoil")
            .cloned()
            .unwrap_or_else(|| "unnamed".into());
        let reynolds = t.meta_f64("reynolds").unwrap_or(f64::NAN);
        Ok(Self::from_knots(name, reynolds, &x, &cols))
    }

    /// Builds section data from knots `alpha_rad` (-pi..pi, increasing, periodic values).
    pub fn from_knots(
        name: String,
        reynolds: f64,
        alpha_rad: &[f64],
        cols: &[Vec<f64>; 3],
    ) -> Self {
        let slopes: [Vec<f64>; 3] = [0, 1, 2].map(|k| pchip_periodic_slopes(alpha_rad, &cols[k]));
        let h = RESAMPLE_DEG.to_radians();
        let n = (2.0 * PI / h).round() as usize;
        let mut val = Vec::with_capacity(n + 1);
        let mut der = Vec::with_capacity(n + 1);
        let mut seg = 0usize;
        for i in 0..=n {
            let a = -PI + i as f64 * h;
            let a = a.min(PI);
            while seg + 2 < alpha_rad.len() && a > alpha_rad[seg + 1] {
                seg += 1;
            }
            let mut v = [0.0; 3];
            let mut d = [0.0; 3];
            for k in 0..3 {
                let (f, df) = hermite(
                    alpha_rad[seg],
                    alpha_rad[seg + 1],
                    cols[k][seg],
                    cols[k][seg + 1],
                    slopes[k][seg],
                    slopes[k][seg + 1],
                    a,
                );
                v[k] = f;
                d[k] = df;
            }
            val.push(v);
            der.push(d);
        }
        // exact periodic closure
        val[n] = val[0];
        der[n] = der[0];
        SectionData {
            name,
            reynolds,
            h,
            inv_h: 1.0 / h,
            val,
            der,
        }
    }

    /// Coefficients at `alpha_rad` (any real angle; wrapped to -pi..pi).
    #[inline]
    pub fn coeffs<T: Real>(&self, alpha_rad: T) -> SectionCoeffs<T> {
        let v = if T::NDERIV == 0 {
            self.eval(alpha_rad)
        } else {
            // derivatives by the Taylor lift of the one-variable lookup
            let a0 = alpha_rad.val();
            lift(alpha_rad, self.eval(a0), self.eval(taylor_seed(a0)))
        };
        SectionCoeffs {
            cl: v[0],
            cd: v[1],
            cm: v[2],
        }
    }

    /// Coefficients and their slopes d/dalpha (per rad) at `alpha_rad`.
    pub fn coeffs_with_slope(&self, alpha_rad: f64) -> (SectionCoeffs, SectionCoeffs) {
        let c = self.coeffs(Dual64::from_re(alpha_rad).derivative());
        (
            SectionCoeffs {
                cl: c.cl.re,
                cd: c.cd.re,
                cm: c.cm.re,
            },
            SectionCoeffs {
                cl: c.cl.eps,
                cd: c.cd.eps,
                cm: c.cm.eps,
            },
        )
    }

    /// The resampled Hermite spline at `alpha_rad`, in the scalar of the caller (its
    /// derivatives are those of the cubic on the interval the real part falls in).
    #[inline]
    fn eval<T: Real>(&self, alpha_rad: T) -> [T; 3] {
        let two_pi = 2.0 * PI;
        let ar = alpha_rad.val() + PI;
        let a = if (0.0..two_pi).contains(&ar) {
            alpha_rad + PI
        } else if ar.is_finite() {
            (alpha_rad + PI).with_val(ar.rem_euclid(two_pi))
        } else {
            return [T::cst(f64::NAN); 3];
        };
        let n = self.val.len() - 1;
        let s = a * self.inv_h;
        let i = ((s.val().max(0.0)) as usize).min(n - 1);
        let t = s - i as f64;
        let h = self.h;
        let (t2, t3) = (t * t, t * t * t);
        let h00 = t3 * 2.0 - t2 * 3.0 + 1.0; // = 2 t^3 - 3 t^2 + 1
        let h10 = t3 - t2 * 2.0 + t;
        let h01 = t2 * 3.0 - t3 * 2.0;
        let h11 = t3 - t2;
        let (v0, v1, m0, m1) = (
            &self.val[i],
            &self.val[i + 1],
            &self.der[i],
            &self.der[i + 1],
        );
        std::array::from_fn(|k| h00 * v0[k] + h10 * h * m0[k] + h01 * v1[k] + h11 * h * m1[k])
    }

    /// Lift-curve slope (per rad) near zero lift, from a central difference of the
    /// spline over +-2 deg around the zero-lift angle.
    pub fn lift_slope_per_rad(&self) -> f64 {
        let a0 = self.zero_lift_angle_rad();
        let da = 2f64.to_radians();
        (self.coeffs(a0 + da).cl - self.coeffs(a0 - da).cl) / (2.0 * da)
    }

    /// Zero-lift angle (rad) in the attached range (-15..+10 deg), by bisection.
    pub fn zero_lift_angle_rad(&self) -> f64 {
        let (mut lo, mut hi) = ((-15f64).to_radians(), 10f64.to_radians());
        if self.coeffs(lo).cl > 0.0 || self.coeffs(hi).cl < 0.0 {
            return 0.0;
        }
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if self.coeffs(mid).cl > 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        0.5 * (lo + hi)
    }
}

/// Cubic Hermite value and derivative on [x0, x1].
fn hermite(x0: f64, x1: f64, f0: f64, f1: f64, m0: f64, m1: f64, x: f64) -> (f64, f64) {
    let h = x1 - x0;
    let t = ((x - x0) / h).clamp(0.0, 1.0);
    let (t2, t3) = (t * t, t * t * t);
    let f = (2.0 * t3 - 3.0 * t2 + 1.0) * f0
        + (t3 - 2.0 * t2 + t) * h * m0
        + (-2.0 * t3 + 3.0 * t2) * f1
        + (t3 - t2) * h * m1;
    let df = (6.0 * t2 - 6.0 * t) / h * f0
        + (3.0 * t2 - 4.0 * t + 1.0) * m0
        + (-6.0 * t2 + 6.0 * t) / h * f1
        + (3.0 * t2 - 2.0 * t) * m1;
    (f, df)
}

/// Fritsch-Carlson slopes for a periodic data set (x[0] and x[n-1] are the same
/// point one period apart).
fn pchip_periodic_slopes(x: &[f64], y: &[f64]) -> Vec<f64> {
    let n = x.len();
    let period = x[n - 1] - x[0];
    // secants of the n-1 intervals
    let del: Vec<f64> = (0..n - 1)
        .map(|i| (y[i + 1] - y[i]) / (x[i + 1] - x[i]))
        .collect();
    let hs: Vec<f64> = (0..n - 1).map(|i| x[i + 1] - x[i]).collect();
    let m = n - 1; // number of distinct points
    let mut d = vec![0.0; n];
    for i in 0..m {
        let (il, ir) = ((i + m - 1) % m, i % m);
        let (dl, dr) = (del[il], del[ir]);
        let (hl, hr) = (hs[il], hs[ir]);
        d[i] = if dl * dr <= 0.0 {
            0.0
        } else {
            let w1 = 2.0 * hr + hl;
            let w2 = hr + 2.0 * hl;
            (w1 + w2) / (w1 / dl + w2 / dr)
        };
    }
    d[n - 1] = d[0];
    let _ = period;
    d
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;

    fn sine_table() -> SectionData {
        let x: Vec<f64> = (0..=72)
            .map(|i| -PI + i as f64 * 5f64.to_radians())
            .collect();
        let cl: Vec<f64> = x.iter().map(|a| (2.0 * a).sin()).collect();
        let cd: Vec<f64> = x.iter().map(|a| 1.0 - a.cos()).collect();
        let cm: Vec<f64> = x.iter().map(|a| -0.1 * a.sin()).collect();
        SectionData::from_knots("sine".into(), 1e5, &x, &[cl, cd, cm])
    }

    #[test]
    fn interpolates_knots_and_is_periodic() {
        let s = sine_table();
        for deg in [-180.0f64, -45.0, 0.0, 35.0, 180.0] {
            let a = deg.to_radians();
            assert_abs_diff_eq!(s.coeffs(a).cl, (2.0 * a).sin(), epsilon = 2e-3);
        }
        let a = 0.3;
        assert_abs_diff_eq!(s.coeffs(a).cl, s.coeffs(a + 2.0 * PI).cl, epsilon = 1e-12);
        assert_abs_diff_eq!(
            s.coeffs(PI - 1e-12).cd,
            s.coeffs(-PI + 1e-12).cd,
            epsilon = 1e-9
        );
    }

    #[test]
    fn value_and_slope_are_continuous() {
        let s = sine_table();
        // walk across many uniform-node boundaries and across +-180
        let mut prev = s.coeffs_with_slope(-PI - 0.01);
        let step = 1e-4;
        let mut a = -PI - 0.01 + step;
        while a < PI + 0.01 {
            let cur = s.coeffs_with_slope(a);
            assert!(
                (cur.0.cl - prev.0.cl).abs() < 3.0 * step,
                "value jump at {a}"
            );
            assert!((cur.1.cl - prev.1.cl).abs() < 0.05, "slope jump at {a}");
            prev = cur;
            a += step;
        }
        // the analytic slope agrees with a central difference
        let (_, d) = s.coeffs_with_slope(0.4);
        let fd = (s.coeffs(0.4 + 1e-6).cl - s.coeffs(0.4 - 1e-6).cl) / 2e-6;
        assert_abs_diff_eq!(d.cl, fd, epsilon = 1e-5);
    }

    #[test]
    fn refuses_bad_tables() {
        let p = Path::new("bad.csv");
        let cols = ["alpha_deg", "cl", "cd", "cm"];
        let t = Table::parse("alpha_deg,cl,cd,cm\n-170,0,0.1,0\n180,0,0.1,0\n", p, &cols).unwrap();
        assert!(SectionData::from_table(&t)
            .unwrap_err()
            .to_string()
            .contains("start at -180"));
        let t = Table::parse(
            "alpha_deg,cl,cd,cm\n-180,0,0.1,0\n180,0.2,0.1,0\n",
            p,
            &cols,
        )
        .unwrap();
        assert!(SectionData::from_table(&t)
            .unwrap_err()
            .to_string()
            .contains("periodic"));
        let t = Table::parse(
            "alpha_deg,cl,cd,cm\n-180,0,0.1,0\n0,0,-0.1,0\n180,0,0.1,0\n",
            p,
            &cols,
        )
        .unwrap();
        assert!(SectionData::from_table(&t)
            .unwrap_err()
            .to_string()
            .contains("bad.csv:3"));
    }
}
