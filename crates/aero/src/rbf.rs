//! Gaussian radial-basis-function networks (Section III.B.2).
//!
//! A network maps a point `x` of the unit cube to
//! `y(x) = b + sum_j w_j exp(-(|x - c_j| * 0.8326 / spread)^2)`, so that a basis
//! function falls to one half at a distance `spread` from its centre (MATLAB's
//! `newrb` convention). Training follows `newrb`: training points from a Latin
//! hypercube (seeded, so training is deterministic), centres chosen among them one
//! at a time by orthogonal least squares (forward selection by the error-reduction
//! ratio, Chen, Cowan & Grant 1991), then the output weights and bias by linear
//! least squares on the chosen centres. Several outputs share the centres (the
//! selection maximises the summed normalised error reduction), so one evaluation
//! costs one exponential per centre for all outputs.
use crate::real::Real;
use crate::AeroError;
use nalgebra::{DMatrix, DVector};

/// A small deterministic generator (SplitMix64) for Latin-hypercube sampling.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// Seeds the generator.
    pub fn new(seed: u64) -> Self {
        SplitMix64(seed)
    }
    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// `n` Latin-hypercube points in the unit cube of dimension `D`.
pub fn latin_hypercube<const D: usize>(n: usize, seed: u64) -> Vec<[f64; D]> {
    let mut rng = SplitMix64::new(seed);
    let mut pts = vec![[0.0; D]; n];
    for d in 0..D {
        let mut perm: Vec<usize> = (0..n).collect();
        for i in (1..n).rev() {
            let j = (rng.next_u64() % (i as u64 + 1)) as usize;
            perm.swap(i, j);
        }
        for i in 0..n {
            pts[i][d] = (perm[i] as f64 + rng.next_f64()) / n as f64;
        }
    }
    pts
}

/// A trained Gaussian RBF network with `D` inputs and `K` outputs.
#[derive(Debug, Clone)]
pub struct RbfNetwork<const D: usize, const K: usize> {
    centres: Vec<[f64; D]>,
    weights: Vec<[f64; K]>,
    bias: [f64; K],
    b2: f64,
}

/// Training settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RbfSettings {
    /// Distance at which a basis function is 0.5, in unit-cube units (default 0.5).
    pub spread: f64,
    /// Largest number of centres (default 120).
    pub max_centres: usize,
    /// Stop when the unexplained fraction of the (normalised) output energy falls below this (default 1e-7).
    pub goal: f64,
    /// Singular values below `rcond * sigma_max` are dropped in the weight solve (default 1e-9).
    pub rcond: f64,
}

impl Default for RbfSettings {
    fn default() -> Self {
        RbfSettings {
            spread: 0.5,
            max_centres: 120,
            goal: 1e-7,
            rcond: 1e-9,
        }
    }
}

impl<const D: usize, const K: usize> RbfNetwork<D, K> {
    /// Trains on points `x` (unit cube) and targets `y`.
    pub fn train(x: &[[f64; D]], y: &[[f64; K]], s: &RbfSettings) -> Result<Self, AeroError> {
        let n = x.len();
        if n == 0 || y.len() != n {
            return Err(AeroError::Numerical {
                what: "RBF training".into(),
                message: "empty or mismatched training set".into(),
            });
        }
        if !(s.spread > 0.0) {
            return Err(AeroError::param("spread", s.spread, "must be positive"));
        }
        let b2 = (0.832_554_611_157_697_8 / s.spread).powi(2);
        let basis = |a: &[f64; D], c: &[f64; D]| {
            let d2: f64 = (0..D).map(|k| (a[k] - c[k]).powi(2)).sum();
            (-d2 * b2).exp()
        };
        // centred targets (the bias carries the mean), normalised per output
        let mean: [f64; K] =
            std::array::from_fn(|k| y.iter().map(|v| v[k]).sum::<f64>() / n as f64);
        let yc: Vec<[f64; K]> = y
            .iter()
            .map(|v| std::array::from_fn(|k| v[k] - mean[k]))
            .collect();
        let energy: [f64; K] =
            std::array::from_fn(|k| yc.iter().map(|v| v[k] * v[k]).sum::<f64>().max(1e-300));
        // candidate columns, orthogonalised in place (modified Gram-Schmidt)
        let mut cols: Vec<Vec<f64>> = (0..n)
            .map(|j| (0..n).map(|i| basis(&x[i], &x[j])).collect())
            .collect();
        // remove the bias direction (constant column) from every candidate
        for c in cols.iter_mut() {
            let m = c.iter().sum::<f64>() / n as f64;
            c.iter_mut().for_each(|v| *v -= m);
        }
        let mut chosen: Vec<usize> = Vec::new();
        let mut used = vec![false; n];
        let mut unexplained = 1.0;
        let max_c = s.max_centres.min(n);
        while chosen.len() < max_c && unexplained > s.goal {
            let mut best = (usize::MAX, 0.0);
            for j in 0..n {
                if used[j] {
                    continue;
                }
                let ww: f64 = cols[j].iter().map(|v| v * v).sum();
                if ww < 1e-10 {
                    continue;
                }
                let mut err = 0.0;
                for k in 0..K {
                    let wy: f64 = cols[j].iter().zip(&yc).map(|(a, b)| a * b[k]).sum();
                    err += wy * wy / (ww * energy[k]);
                }
                if err > best.1 {
                    best = (j, err);
                }
            }
            let (j, err) = best;
            if j == usize::MAX {
                break;
            }
            used[j] = true;
            chosen.push(j);
            unexplained -= err / K as f64;
            let pj = cols[j].clone();
            let pp: f64 = pj.iter().map(|v| v * v).sum();
            for (l, c) in cols.iter_mut().enumerate() {
                if used[l] {
                    continue;
                }
                let a: f64 = c.iter().zip(&pj).map(|(u, v)| u * v).sum::<f64>() / pp;
                c.iter_mut().zip(&pj).for_each(|(u, v)| *u -= a * v);
            }
        }
        // least squares on the chosen centres plus bias
        let m = chosen.len();
        let mut a = DMatrix::<f64>::zeros(n, m + 1);
        for i in 0..n {
            for (jj, &j) in chosen.iter().enumerate() {
                a[(i, jj)] = basis(&x[i], &x[j]);
            }
            a[(i, m)] = 1.0;
        }
        let svd = a.svd(true, true);
        // truncate small singular values: wide Gaussians make the basis ill-conditioned,
        // and an untruncated solve gives huge, cancelling weights whose round-off shows
        // as noise in the model (and in finite-difference derivatives)
        let smax = svd.singular_values.max();
        let cutoff = s.rcond * smax;
        let mut weights = vec![[0.0; K]; m];
        let mut bias = [0.0; K];
        for k in 0..K {
            let rhs = DVector::from_iterator(n, y.iter().map(|v| v[k]));
            let sol = svd.solve(&rhs, cutoff).map_err(|e| AeroError::Numerical {
                what: "RBF weights".into(),
                message: e.to_string(),
            })?;
            for jj in 0..m {
                weights[jj][k] = sol[jj];
            }
            bias[k] = sol[m];
        }
        Ok(RbfNetwork {
            centres: chosen.iter().map(|&j| x[j]).collect(),
            weights,
            bias,
            b2,
        })
    }

    /// Evaluates all outputs at `x`.
    #[inline]
    pub fn eval<T: Real>(&self, x: &[T; D]) -> [T; K] {
        let x0: [f64; D] = std::array::from_fn(|k| x[k].val());
        if T::NDERIV == 0 {
            return self.eval_f64(&x0).map(T::cst);
        }
        // the exact gradient (and Hessian) of the Gaussian sum in f64, composed with
        // the inputs' derivative parts by the chain rule: y(x0 + dx) = y + g dx
        // + dx' H dx / 2, exact to the second order (dx has no real part)
        let (y, g, h) = self.eval_derivatives(&x0, T::NDERIV >= 2);
        let dx: [T; D] = std::array::from_fn(|k| x[k] - x0[k]);
        std::array::from_fn(|j| {
            let mut out = T::cst(y[j]);
            for k in 0..D {
                let mut t = T::cst(g[j][k]);
                if T::NDERIV >= 2 {
                    t += dx[k] * (0.5 * h[j][k][k]);
                    for l in (k + 1)..D {
                        t += dx[l] * h[j][k][l];
                    }
                }
                out += dx[k] * t;
            }
            out
        })
    }

    #[inline]
    fn eval_f64(&self, x: &[f64; D]) -> [f64; K] {
        let mut out = self.bias;
        for (c, w) in self.centres.iter().zip(&self.weights) {
            let mut d2 = 0.0;
            for k in 0..D {
                let d = x[k] - c[k];
                d2 += d * d;
            }
            let phi = (-d2 * self.b2).exp();
            for k in 0..K {
                out[k] += w[k] * phi;
            }
        }
        out
    }

    /// Values, gradients and (when `hessian`) Hessians of every output at `x`:
    /// `d phi/dx = -2 b2 (x - c) phi`, `d2 phi/dx2 = (4 b2^2 (x - c)(x - c)' - 2 b2 I) phi`.
    #[allow(clippy::type_complexity)]
    pub fn eval_derivatives(
        &self,
        x: &[f64; D],
        hessian: bool,
    ) -> ([f64; K], [[f64; D]; K], [[[f64; D]; D]; K]) {
        let mut y = self.bias;
        let mut g = [[0.0; D]; K];
        let mut h = [[[0.0; D]; D]; K];
        let b2 = self.b2;
        for (c, w) in self.centres.iter().zip(&self.weights) {
            let mut d2 = 0.0;
            let mut d = [0.0; D];
            for k in 0..D {
                d[k] = x[k] - c[k];
                d2 += d[k] * d[k];
            }
            let phi = (-d2 * b2).exp();
            for j in 0..K {
                let wp = w[j] * phi;
                y[j] += wp;
                for k in 0..D {
                    g[j][k] -= 2.0 * b2 * d[k] * wp;
                    if hessian {
                        for l in k..D {
                            let mut v = 4.0 * b2 * b2 * d[k] * d[l] * wp;
                            if k == l {
                                v -= 2.0 * b2 * wp;
                            }
                            h[j][k][l] += v;
                        }
                    }
                }
            }
        }
        for j in 0..K {
            for k in 0..D {
                for l in 0..k {
                    h[j][k][l] = h[j][l][k];
                }
            }
        }
        (y, g, h)
    }

    /// The network's parameters: centres, weights, bias and the Gaussian exponent
    /// factor `b2` (`phi = exp(-b2 |x - c|^2)`), e.g. to store a trained network.
    #[allow(clippy::type_complexity)]
    pub fn parts(&self) -> (&[[f64; D]], &[[f64; K]], [f64; K], f64) {
        (&self.centres, &self.weights, self.bias, self.b2)
    }

    /// Rebuilds a network from [`RbfNetwork::parts`]; `None` when the parts do not fit
    /// (different counts, non-finite values, non-positive `b2`).
    pub fn from_parts(
        centres: Vec<[f64; D]>,
        weights: Vec<[f64; K]>,
        bias: [f64; K],
        b2: f64,
    ) -> Option<Self> {
        let finite = centres.iter().flatten().all(|v| v.is_finite())
            && weights.iter().flatten().all(|v| v.is_finite())
            && bias.iter().all(|v| v.is_finite());
        (centres.len() == weights.len() && finite && b2.is_finite() && b2 > 0.0).then_some(
            RbfNetwork {
                centres,
                weights,
                bias,
                b2,
            },
        )
    }

    /// Largest output weight magnitude (a conditioning indicator).
    pub fn max_weight(&self) -> f64 {
        self.weights
            .iter()
            .flat_map(|w| w.iter())
            .fold(0.0f64, |m, v| m.max(v.abs()))
    }

    /// Number of centres.
    pub fn n_centres(&self) -> usize {
        self.centres.len()
    }

    /// The centres (unit-cube coordinates).
    pub fn centres(&self) -> &[[f64; D]] {
        &self.centres
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lhs_is_latin() {
        let p = latin_hypercube::<3>(50, 7);
        for d in 0..3 {
            let mut bins: Vec<usize> = p.iter().map(|x| (x[d] * 50.0) as usize).collect();
            bins.sort();
            assert_eq!(bins, (0..50).collect::<Vec<_>>());
        }
        assert_eq!(latin_hypercube::<3>(10, 1), latin_hypercube::<3>(10, 1));
    }

    #[test]
    fn interpolates_its_centres_when_all_points_are_centres() {
        let x = latin_hypercube::<2>(30, 3);
        let y: Vec<[f64; 1]> = x
            .iter()
            .map(|p| [(3.0 * p[0]).sin() + p[1] * p[1]])
            .collect();
        let s = RbfSettings {
            spread: 0.3,
            max_centres: 30,
            goal: 0.0,
            rcond: 1e-12,
        };
        let net = RbfNetwork::train(&x, &y, &s).unwrap();
        // 29 centres and the bias span the 30 training values
        assert!(net.n_centres() >= 29);
        for (p, v) in x.iter().zip(&y) {
            assert!(
                (net.eval(p)[0] - v[0]).abs() < 1e-6,
                "{} vs {}",
                net.eval(p)[0],
                v[0]
            );
        }
    }

    #[test]
    fn approximates_a_smooth_function() {
        let x = latin_hypercube::<3>(300, 11);
        let f = |p: &[f64; 3]| {
            [
                p[0] * p[0] * (1.0 + 0.5 * p[1]) - 0.3 * p[2],
                (p[1] - 0.5).powi(2),
            ]
        };
        let y: Vec<[f64; 2]> = x.iter().map(f).collect();
        let net = RbfNetwork::train(
            &x,
            &y,
            &RbfSettings {
                spread: 0.5,
                ..Default::default()
            },
        )
        .unwrap();
        let test = latin_hypercube::<3>(200, 99);
        let worst = test
            .iter()
            .map(|p| (net.eval(p)[0] - f(p)[0]).abs())
            .fold(0.0, f64::max);
        assert!(worst < 0.01, "worst error {worst}");
    }
}
