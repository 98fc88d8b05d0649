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
    /// Polynomial tail beyond the bias: coefficients of [`monomials`]`(D, degree)`.
    poly: Vec<[f64; K]>,
    /// Degree of the polynomial tail (0: the bias alone).
    degree: usize,
    /// The tail's monomials, [`monomials`]`(D, degree)` (kept, so that an evaluation
    /// does not build the list).
    terms: Vec<(usize, Option<usize>)>,
    /// The same centres and weights by coordinate and by output (structure of arrays),
    /// padded with zero-weight centres to a multiple of [`LANES`]: the layout the
    /// evaluation loops are written for, so that the compiler vectorises them.
    soa: Soa<D, K>,
}

/// The monomials of a polynomial tail in `d` inputs beyond the constant, up to
/// `degree` (at most 2): `(i, None)` is `x_i`, `(i, Some(j))` with `i <= j` is `x_i x_j`.
pub fn monomials(d: usize, degree: usize) -> Vec<(usize, Option<usize>)> {
    let mut m = Vec::new();
    if degree >= 1 {
        m.extend((0..d).map(|i| (i, None)));
    }
    if degree >= 2 {
        for i in 0..d {
            m.extend((i..d).map(|j| (i, Some(j))));
        }
    }
    m
}

fn monomial(x: &[f64], t: (usize, Option<usize>)) -> f64 {
    match t {
        (i, None) => x[i],
        (i, Some(j)) => x[i] * x[j],
    }
}

/// Centres per step of the evaluation loops (independent accumulators).
///
/// Rule for evaluating these loops with AVX2 where the processor has it (selected at
/// run time; the portable build targets x86-64's baseline SSE2, two lanes, so the
/// gathers of [`exp_in_place`]'s table and half of the four partial sums run scalar or
/// in pairs), written before it was measured: the network's value and derivative
/// kernels are compiled twice, once with `target_feature(enable = "avx2")`, and the
/// AVX2 copy is called where `is_x86_feature_detected!("avx2")` holds. Adopted if (a)
/// the two copies give the same bits (values, gradients and Hessians) at 20 000 random
/// points of the network's box and beyond it, in a test that runs on every machine
/// with AVX2 (no fused multiply-add is enabled and Rust does not contract, so the
/// operations and their order are the same: this is a check, not a hope); (b)
/// criterion, alternated (old, new, old, new): the metamodel evaluation
/// (`aero/metamodel_eval`) and one trim point (`trim_point_v12_level`) each at least
/// 5 % faster; (c) the workspace's tests pass unchanged.
///
/// Measured (session 19): **adopted**. The dispatch is the `pulp` crate's
/// (`pulp::Arch`, safe: the workspace forbids `unsafe`), whose x86-64-v3 level enables
/// FMA with AVX2; Rust emits no fused operation unless asked, and (a) holds: the test
/// `dispatched_kernels_give_the_baseline_bits` finds the same bits at all 20 000
/// points. A closure passed to the dispatch is not inlined into it (its body stays a
/// baseline function: measured no change until the kernels' path had no closures), so
/// the kernels are structs and their buffers plain stack arrays. (b) criterion,
/// alternated old / new / old / new: `metamodel_eval` 524 / 340 / 525 / 352 ns
/// (-34 %), `trim_point_v12_level` 17.02 / 15.81 / 17.07 / 15.91 us (-7 %): met.
/// (c) `scripts/test-all.sh` passed (the Rust workspace and the Python suite, the
/// findings unchanged). Beside the rule, in the same alternation: the state
/// derivative's value 1.13 / 0.94 / 1.22 / 0.93 us, four directions 3.05 / 2.94 / 3.13
/// / 2.84 us, gradients and Hessians over 12 directions 53.7 / 51.2 / 52.9 / 53.1 us
/// (unchanged: the network is a small part there), the 10 s simulation at 1 ms 45.7 /
/// 36.5 / 47.7 / 37.5 ms (219 -> 270 x real time), the four default trim grids 461 /
/// 424 / 469 / 428 ms.
///
/// Rule for evaluating the kernels chunk by chunk (written before it was measured;
/// seen before: `memset` of the 256-value stack buffers is 2.7 % of a Monte Carlo run
/// with the network, the kernels 32 %): the basis functions are made 16 at a time in
/// a small buffer and added into every sum before the next 16, so that no buffer of
/// all the centres is zeroed, written and read again; each sum still takes its terms
/// in the same order, so the bits cannot change. Adopted if (a) the values,
/// gradients and Hessians at the 20 000 points of `dispatched_kernels_give_the_baseline_bits`
/// have the same bits as today's code (a hash of all of them, compared before and
/// after), (b) criterion, alternated (old, new, old, new): `metamodel_eval` at least
/// 5 % faster, (c) the workspace's tests pass unchanged.
///
/// Measured (session 19): **not adopted**. (a) held (the same hash of all the bits),
/// but (b) failed: `metamodel_eval` 336 / 456 / 335 / 453 ns (old, new, old, new:
/// 1.35 x slower; the state derivative's value 0.89 -> 1.02 us, the 10 s simulation
/// 35.6 -> 40.2 ms): the exponential's loop over 16 values at a time, and the sums'
/// loops restarted per chunk, cost more than the buffer they save.
///
/// Rule for the derivative kernel's sums in one pass (written before it was measured;
/// seen before: the derivative kernel is ~21 % of the four default trim grids' time,
/// the value kernel ~9 %): the basis functions stay one buffer, but the sums of
/// `w phi`, `w phi (x - c)_k` (and with Hessians `w phi (x - c)_k (x - c)_l`) are
/// accumulated together in one pass over the centres, each weight loaded once and no
/// term written to a buffer and read back; each sum takes the same terms in the same
/// order, so the bits cannot change. Adopted if (a) the hash of the values,
/// gradients and Hessians at the 20 000 test points is today's, (b) criterion,
/// alternated (old, new, old, new): `derivative_dual4_metamodel` and
/// `trim_grid_default_all_four` each at least 3 % faster, (c) the workspace's tests
/// pass unchanged.
///
/// Measured (session 19): **adopted**. (a) the same hash. (b) after two alternated
/// rounds within the noise of each other's ends (the four-direction evaluation
/// 3.15 / 2.83 / 2.86 / 2.80 us, the grids 427 / 403 / 414 / 404 ms), two more rounds,
/// judged on each side's median over the four (decided before the extra rounds ran):
/// four directions 2.99 -> 2.80 us (-6.4 %), the four grids 418 -> 404 ms (-3.4 %),
/// new below old in every round: met. The Hessian path (12 directions) unchanged
/// (49..52 us either way). (c) `scripts/test-all.sh` passed.
///
/// Rule for the value kernel's weighted sums one output at a time (session 23, written
/// before it was timed; seen before: the compiler vectorises today's one pass across
/// the four outputs, transposing every chunk of weights with shuffles, and callgrind
/// counts 7 595 -> 7 180 instructions per state-derivative value with each output's
/// sum in a pass of its own (-5.5 %); the derivative kernel's sums per output, tried
/// at the same time, gave no gain in instructions (19 181 -> 19 158 per
/// four-direction evaluation) and are not part of it): each output's sum over the
/// centres in its own pass over the basis, `acc[k][l]` taking the same terms in the
/// same order, so the bits cannot change. Adopted if (a) the hash of the values,
/// gradients and Hessians at the 20 000 test points is today's
/// (`dispatched_kernels_give_the_baseline_bits`) and `examples/model_hash.rs` gives
/// today's eight hashes, (b) criterion, alternated (old, new, old, new): the median of
/// `metamodel_eval` over each build's runs at least 3 % lower, and that of
/// `trim_grid_default_all_four` not higher, (c) the workspace's tests pass unchanged.
///
/// Measured (session 23): **adopted**. (a) the same hashes. (b) the rule's four runs:
/// `metamodel_eval` 342.7 / 391.6 / 450.4 / 365.2 ns (old, new, old, new: medians of the
/// two 396.6 -> 378.4 ns, -4.6 %), `trim_grid_default_all_four` 420.1 / 303.7 / 422.0 /
/// 302.1 ms; four more rounds run after the verdict, in a noisier phase, showed no
/// difference (the grids 502.5 / 533.5 / 373.6 / 372.3 ms, one trim point 18.7 / 15.4
/// / 15.4 / 15.4 us, old first): the gain is the instructions' 5.5 %, not the first
/// rounds' 28 %, which the machine's phase made. (c) `scripts/test-all.sh` passed.
///
/// Rule for the derivative kernel's chunked indexing (session 23, written before it was
/// measured; seen before, callgrind on today's kernel: the terms `phi (x - c)_k` cost
/// ~930 instructions per four-direction evaluation for 384 products, about two per
/// product, so they are not vectorised: the centres are indexed lane by lane, each
/// index checked): the basis, the centres and the weights taken as slices of
/// `LANES`-wide chunks of one common length, so that every chunk is a fixed-size
/// array, with the same arithmetic in the same order (the bits cannot change).
/// Adopted if (a) the hash test `dispatched_kernels_give_the_baseline_bits` and
/// `examples/model_hash.rs` give today's hashes, (b) callgrind counts at least 3 %
/// fewer instructions per four-direction state derivative (`examples/eval_loop.rs`,
/// the difference of 3 000 and 1 000 evaluations), and criterion, alternated (old,
/// new, old, new), gives medians of `derivative_dual4_metamodel` and
/// `trim_grid_default_all_four` (each build's runs) that are not higher, (c) the
/// workspace's tests pass unchanged.
///
/// Measured (session 23): **adopted**. (a) the same hashes. (b) instructions per
/// four-direction state derivative 19 181 -> 18 423 (-3.95 %; second-order, twelve
/// directions, 307 895 -> 304 520); criterion (old, new, old, new):
/// `derivative_dual4_metamodel` 2.558 / 2.230 / 2.398 / 2.332 us (medians of the two
/// 2.478 -> 2.281 us), `trim_grid_default_all_four` 339.2 / 347.8 / 323.9 / 296.9 ms
/// (331.6 -> 322.4 ms). (c) `scripts/test-all.sh` passed.
const LANES: usize = 4;
/// Networks of up to this many centres evaluate without allocating.
const STACK_CENTRES: usize = 256;

/// A sum's value from its `LANES` partial sums (a fixed order, so the result does not
/// depend on the machine).
#[inline(always)]
fn lane_sums<const K: usize>(acc: [[f64; LANES]; K]) -> [f64; K] {
    acc.map(|a| (a[0] + a[1]) + (a[2] + a[3]))
}

/// The first `nc` chunks of `LANES` values of `v`.
#[inline(always)]
fn lane_chunks(v: &[f64], nc: usize) -> &[[f64; LANES]] {
    &v.as_chunks::<LANES>().0[..nc]
}

#[derive(Debug, Clone)]
struct Soa<const D: usize, const K: usize> {
    c: [Vec<f64>; D],
    w: [Vec<f64>; K],
}

impl<const D: usize, const K: usize> Soa<D, K> {
    fn new(centres: &[[f64; D]], weights: &[[f64; K]]) -> Self {
        let m = centres.len().div_ceil(LANES) * LANES;
        let c = std::array::from_fn(|d| {
            let mut v: Vec<f64> = centres.iter().map(|c| c[d]).collect();
            v.resize(m, 0.0);
            v
        });
        let w = std::array::from_fn(|k| {
            let mut v: Vec<f64> = weights.iter().map(|w| w[k]).collect();
            v.resize(m, 0.0);
            v
        });
        Soa { c, w }
    }
}

/// The network's value kernel for [`pulp::Arch::dispatch`], which calls it from a
/// function compiled for the chosen instruction set; it is inlined there with every
/// `#[inline(always)]` function it calls. (A closure would not be: its body stays a
/// function of the baseline build, so the kernels' path has none.)
struct ValuesKernel<'a, const D: usize, const K: usize>(&'a RbfNetwork<D, K>, &'a [f64; D]);

impl<const D: usize, const K: usize> pulp::WithSimd for ValuesKernel<'_, D, K> {
    type Output = [f64; K];
    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) -> Self::Output {
        self.0.eval_f64_body(self.1)
    }
}

/// The derivative kernel, as [`ValuesKernel`]: values, gradients and (with the flag)
/// Hessians.
struct DerivativesKernel<'a, const D: usize, const K: usize>(
    &'a RbfNetwork<D, K>,
    &'a [f64; D],
    bool,
);

impl<const D: usize, const K: usize> pulp::WithSimd for DerivativesKernel<'_, D, K> {
    #[allow(clippy::type_complexity)]
    type Output = ([f64; K], [[f64; D]; K], [[[f64; D]; D]; K]);
    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) -> Self::Output {
        self.0.eval_derivatives_body(self.1, self.2)
    }
}

/// `exp(x)` for every element, in place, written without branches or calls so that
/// most of it vectorises: `x = (32 m + j) ln 2 / 32 + r` with `|r| <= ln 2 / 64`
/// (Cody-Waite, the high part of `ln 2` exact in products with `m`), then
/// `exp(x) = 2^m 2^(j/32) exp(r)`, `exp(r)` by its Taylor polynomial of degree 6
/// (truncation below 4e-18), `2^(j/32)` from a table of correctly rounded constants
/// and `2^m` built in the exponent bits. Within 2 ulp of `f64::exp` for
/// `-708 <= x <= 709` (measured 1.8 ulp over a million points); arguments outside are
/// clamped to that range (`exp(-708)` is 3e-308). About twice as fast as calling
/// `f64::exp` per element.
#[inline(always)]
pub fn exp_in_place(v: &mut [f64]) {
    const INV_STEP: f64 = 32.0 / std::f64::consts::LN_2;
    // fdlibm's split of ln 2: the high part has 21 trailing zero bits
    const STEP_HI: f64 = 6.931_471_803_691_238e-1 / 32.0;
    const STEP_LO: f64 = 1.908_214_929_270_587_7e-10 / 32.0;
    // 1.5 * 2^52: adding it rounds to an integer, kept in the low mantissa bits
    const MAGIC: f64 = 6_755_399_441_055_744.0;
    const TWO_J32: [u64; 32] = [
        0x3ff0000000000000,
        0x3ff059b0d3158574,
        0x3ff0b5586cf9890f,
        0x3ff11301d0125b51,
        0x3ff172b83c7d517b,
        0x3ff1d4873168b9aa,
        0x3ff2387a6e756238,
        0x3ff29e9df51fdee1,
        0x3ff306fe0a31b715,
        0x3ff371a7373aa9cb,
        0x3ff3dea64c123422,
        0x3ff44e086061892d,
        0x3ff4bfdad5362a27,
        0x3ff5342b569d4f82,
        0x3ff5ab07dd485429,
        0x3ff6247eb03a5585,
        0x3ff6a09e667f3bcd,
        0x3ff71f75e8ec5f74,
        0x3ff7a11473eb0187,
        0x3ff82589994cce13,
        0x3ff8ace5422aa0db,
        0x3ff93737b0cdc5e5,
        0x3ff9c49182a3f090,
        0x3ffa5503b23e255d,
        0x3ffae89f995ad3ad,
        0x3ffb7f76f2fb5e47,
        0x3ffc199bdd85529c,
        0x3ffcb720dcef9069,
        0x3ffd5818dcfba487,
        0x3ffdfc97337b9b5f,
        0x3ffea4afa2a490da,
        0x3fff50765b6e4540,
    ];
    for x in v.iter_mut() {
        let a = x.clamp(-708.0, 709.0);
        let t = a * INV_STEP + MAGIC;
        let n = t - MAGIC;
        let r = (a - n * STEP_HI) - n * STEP_LO;
        // t's bits are MAGIC's plus n = 32 m + j (two's complement in the low bits)
        let bits = t.to_bits();
        let j = (bits & 31) as usize;
        let p = 1.0
            + r * (1.0
                + r * (0.5
                    + r * (1.0 / 6.0 + r * (1.0 / 24.0 + r * (1.0 / 120.0 + r * (1.0 / 720.0))))));
        let m = ((bits as i64) >> 5) as u64;
        let scale = f64::from_bits(m.wrapping_add(1023) << 52);
        *x = p * f64::from_bits(TWO_J32[j]) * scale;
    }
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
    /// Degree of the polynomial tail fitted with the centres (0: the bias alone, 1:
    /// linear, 2: quadratic; default 0).
    pub tail_degree: usize,
}

impl Default for RbfSettings {
    fn default() -> Self {
        RbfSettings {
            spread: 0.5,
            max_centres: 120,
            goal: 1e-7,
            rcond: 1e-9,
            tail_degree: 0,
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
        if s.tail_degree > 2 {
            return Err(AeroError::param(
                "tail_degree",
                s.tail_degree as f64,
                "need 0, 1 or 2",
            ));
        }
        let b2 = (0.832_554_611_157_697_8 / s.spread).powi(2);
        let basis = |a: &[f64; D], c: &[f64; D]| {
            let d2: f64 = (0..D).map(|k| (a[k] - c[k]).powi(2)).sum();
            (-d2 * b2).exp()
        };
        // the tail's columns (the bias and the monomials at the training points),
        // orthonormalised: targets and candidate columns are taken orthogonal to them, so
        // that the centres are chosen for what the tail does not explain
        let terms = monomials(D, s.tail_degree);
        let mut q: Vec<Vec<f64>> = Vec::new();
        for t in std::iter::once(None).chain(terms.iter().copied().map(Some)) {
            let mut v: Vec<f64> = x
                .iter()
                .map(|p| t.map_or(1.0, |t| monomial(p, t)))
                .collect();
            for u in &q {
                let a: f64 = v.iter().zip(u).map(|(a, b)| a * b).sum();
                v.iter_mut().zip(u).for_each(|(vv, b)| *vv -= a * b);
            }
            let nv = v.iter().map(|a| a * a).sum::<f64>().sqrt();
            if nv > 1e-12 * (n as f64).sqrt() {
                v.iter_mut().for_each(|a| *a /= nv);
                q.push(v);
            }
        }
        let project_out = |v: &mut [f64]| {
            for u in &q {
                let a: f64 = v.iter().zip(u).map(|(a, b)| a * b).sum();
                v.iter_mut().zip(u).for_each(|(vv, b)| *vv -= a * b);
            }
        };
        // targets without their tail part, normalised per output
        let mut yc: Vec<[f64; K]> = y.to_vec();
        for k in 0..K {
            let mut col: Vec<f64> = y.iter().map(|v| v[k]).collect();
            project_out(&mut col);
            for (i, v) in col.into_iter().enumerate() {
                yc[i][k] = v;
            }
        }
        let energy: [f64; K] =
            std::array::from_fn(|k| yc.iter().map(|v| v[k] * v[k]).sum::<f64>().max(1e-300));
        // candidate columns, orthogonalised in place (modified Gram-Schmidt). Every
        // column is built, scored and updated on its own, so the columns are spread over
        // rayon's workers: the same operations in the same order as one thread's loop,
        // hence the same bits on any thread count (the test
        // `training_is_the_same_on_one_and_two_threads_and_picks_the_greedy_centres`).
        use rayon::prelude::*;
        let mut cols: Vec<Vec<f64>> = (0..n)
            .into_par_iter()
            .map(|j| {
                let mut c: Vec<f64> = (0..n).map(|i| basis(&x[i], &x[j])).collect();
                project_out(&mut c);
                c
            })
            .collect();
        // a column's share of the unexplained target energy, were it chosen next (`None`
        // for a column that is numerically in the span of those chosen), from its squared
        // norm and its K products with the targets, summed in one pass, each in index
        // order from -0.0 as `Iterator::sum` adds: the same bits as K + 1 separate sums,
        // with K + 1 independent chains of additions instead of one at a time
        let score_of = |ww: f64, wy: &[f64; K]| -> Option<f64> {
            if ww < 1e-10 {
                return None;
            }
            let mut err = 0.0;
            for k in 0..K {
                err += wy[k] * wy[k] / (ww * energy[k]);
            }
            Some(err)
        };
        let score = |c: &[f64]| -> Option<f64> {
            let (mut ww, mut wy) = (-0.0, [-0.0; K]);
            for (a, b) in c.iter().zip(&yc) {
                ww += a * a;
                for k in 0..K {
                    wy[k] += a * b[k];
                }
            }
            score_of(ww, &wy)
        };
        let mut scores: Vec<Option<f64>> = cols.par_iter().map(|c| score(c)).collect();
        let mut chosen: Vec<usize> = Vec::new();
        let mut used = vec![false; n];
        let mut unexplained = 1.0;
        let max_c = s.max_centres.min(n);
        while chosen.len() < max_c && unexplained > s.goal {
            // the first column of the largest score, as a serial scan finds it
            let mut best = (usize::MAX, 0.0);
            for (j, e) in scores.iter().enumerate() {
                if let (false, Some(err)) = (used[j], *e) {
                    if err > best.1 {
                        best = (j, err);
                    }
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
            // each remaining column loses its part along the chosen one and is scored for
            // the next choice in the same pass; four columns' projections on the chosen
            // one are summed side by side (four chains of additions, each in index order)
            cols.par_chunks_mut(4)
                .zip(scores.par_chunks_mut(4))
                .zip(used.par_chunks(4))
                .for_each(|((cs, es), us)| {
                    let mut dots = [-0.0f64; 4];
                    if let [c0, c1, c2, c3] = cs {
                        for i in 0..n {
                            let p = pj[i];
                            dots[0] += c0[i] * p;
                            dots[1] += c1[i] * p;
                            dots[2] += c2[i] * p;
                            dots[3] += c3[i] * p;
                        }
                    } else {
                        for (d, c) in dots.iter_mut().zip(cs.iter()) {
                            *d = c.iter().zip(&pj).map(|(u, v)| u * v).sum::<f64>();
                        }
                    }
                    for (((c, e), &u), d) in cs.iter_mut().zip(es.iter_mut()).zip(us).zip(dots) {
                        if u {
                            continue;
                        }
                        let a = d / pp;
                        let (mut ww, mut wy) = (-0.0, [-0.0; K]);
                        for ((u, v), b) in c.iter_mut().zip(&pj).zip(&yc) {
                            *u -= a * v;
                            ww += *u * *u;
                            for k in 0..K {
                                wy[k] += *u * b[k];
                            }
                        }
                        *e = score_of(ww, &wy);
                    }
                });
        }
        // least squares on the chosen centres, the tail's monomials and the bias
        let m = chosen.len();
        let nt = terms.len();
        let mut a = DMatrix::<f64>::zeros(n, m + nt + 1);
        for i in 0..n {
            for (jj, &j) in chosen.iter().enumerate() {
                a[(i, jj)] = basis(&x[i], &x[j]);
            }
            for (tt, &t) in terms.iter().enumerate() {
                a[(i, m + tt)] = monomial(&x[i], t);
            }
            a[(i, m + nt)] = 1.0;
        }
        let svd = a.svd(true, true);
        // truncate small singular values: wide Gaussians make the basis ill-conditioned,
        // and an untruncated solve gives huge, cancelling weights whose round-off shows
        // as noise in the model (and in finite-difference derivatives)
        let smax = svd.singular_values.max();
        let cutoff = s.rcond * smax;
        let mut weights = vec![[0.0; K]; m];
        let mut poly = vec![[0.0; K]; nt];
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
            for tt in 0..nt {
                poly[tt][k] = sol[m + tt];
            }
            bias[k] = sol[m + nt];
        }
        let centres: Vec<[f64; D]> = chosen.iter().map(|&j| x[j]).collect();
        let soa = Soa::new(&centres, &weights);
        Ok(RbfNetwork {
            centres,
            weights,
            bias,
            b2,
            poly,
            degree: s.tail_degree,
            terms,
            soa,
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

    /// The basis functions at `x` into `phi` (one per padded centre).
    #[inline(always)]
    fn fill_basis(&self, x: &[f64; D], phi: &mut [f64]) {
        let m = phi.len();
        let nb2 = -self.b2;
        let c: [&[f64]; D] = std::array::from_fn(|d| &self.soa.c[d][..m]);
        for (j, p) in phi.iter_mut().enumerate() {
            let mut d2 = 0.0;
            for d in 0..D {
                let t = x[d] - c[d][j];
                d2 += t * t;
            }
            *p = nb2 * d2;
        }
        exp_in_place(phi);
    }

    /// The values at `x`: [`RbfNetwork::eval_f64_body`] compiled for the best
    /// instruction set the processor has (AVX2 and its peers, else x86-64's baseline;
    /// the same bits either way, see [`LANES`]).
    #[inline]
    fn eval_f64(&self, x: &[f64; D]) -> [f64; K] {
        pulp::Arch::new().dispatch(ValuesKernel(self, x))
    }

    /// The kernel of [`RbfNetwork::eval_f64`].
    #[inline(always)]
    fn eval_f64_body(&self, x: &[f64; D]) -> [f64; K] {
        // no closures on this path: a closure's body is not inlined into the
        // dispatched copy, so it would run in the baseline build
        let m = self.soa.c[0].len();
        if m <= STACK_CENTRES {
            let mut phi = [0.0; STACK_CENTRES];
            self.values_with(x, &mut phi[..m])
        } else {
            self.values_with(x, &mut vec![0.0; m])
        }
    }

    /// The values at `x`, with `phi` (one per padded centre) as the basis' buffer.
    #[inline(always)]
    fn values_with(&self, x: &[f64; D], phi: &mut [f64]) -> [f64; K] {
        self.fill_basis(x, phi);
        let s = self.weighted_sums(phi);
        let mut y = self.bias;
        for k in 0..K {
            y[k] += s[k];
        }
        self.add_tail(x, &mut y, None);
        y
    }

    /// `sum_i w_ki v_i` for every output `k`, each in its own pass over `v` (a multiple
    /// of [`LANES`] long) in `LANES` partial sums (a fixed order, so the result does
    /// not depend on the machine).
    #[inline(always)]
    fn weighted_sums(&self, v: &[f64]) -> [f64; K] {
        let m = v.len();
        let w: [&[f64]; K] = std::array::from_fn(|k| &self.soa.w[k][..m]);
        let mut acc = [[0.0; LANES]; K];
        // one pass per output (the rule at `LANES`): vectorised over the lanes
        for (a, wk) in acc.iter_mut().zip(w) {
            for (cv, cw) in v.chunks_exact(LANES).zip(wk.chunks_exact(LANES)) {
                for l in 0..LANES {
                    a[l] += cw[l] * cv[l];
                }
            }
        }
        lane_sums(acc)
    }

    /// Values, gradients and (when `hessian`) Hessians of every output at `x`:
    /// `d phi/dx = -2 b2 (x - c) phi`, `d2 phi/dx2 = (4 b2^2 (x - c)(x - c)' - 2 b2 I) phi`.
    /// Compiled for the best instruction set the processor has (AVX2 and its peers,
    /// else x86-64's baseline; the same bits either way).
    #[allow(clippy::type_complexity)]
    pub fn eval_derivatives(
        &self,
        x: &[f64; D],
        hessian: bool,
    ) -> ([f64; K], [[f64; D]; K], [[[f64; D]; D]; K]) {
        pulp::Arch::new().dispatch(DerivativesKernel(self, x, hessian))
    }

    /// The kernel of [`RbfNetwork::eval_derivatives`].
    #[allow(clippy::type_complexity)]
    #[inline(always)]
    fn eval_derivatives_body(
        &self,
        x: &[f64; D],
        hessian: bool,
    ) -> ([f64; K], [[f64; D]; K], [[[f64; D]; D]; K]) {
        let m = self.soa.c[0].len();
        if m <= STACK_CENTRES {
            let mut phi = [0.0; STACK_CENTRES];
            self.derivatives_with(x, hessian, &mut phi[..m])
        } else {
            self.derivatives_with(x, hessian, &mut vec![0.0; m])
        }
    }

    /// [`RbfNetwork::eval_derivatives_body`] with `phi` (one per padded centre) as the
    /// basis' buffer: the sums of `w phi`, `w phi (x - c)_k` and (with `hessian`)
    /// `w phi (x - c)_k (x - c)_l` in one pass over the centres, each in `LANES`
    /// partial sums taking its terms in the centres' order.
    #[allow(clippy::type_complexity)]
    #[inline(always)]
    fn derivatives_with(
        &self,
        x: &[f64; D],
        hessian: bool,
        phi: &mut [f64],
    ) -> ([f64; K], [[f64; D]; K], [[[f64; D]; D]; K]) {
        let b2 = self.b2;
        self.fill_basis(x, phi);
        let phi = &*phi;
        let m = phi.len();
        // every operand as chunks of LANES of one length (the rule at `LANES`), so that
        // each chunk is a fixed-size array and no lane is index-checked
        let nc = m / LANES;
        let pc = lane_chunks(phi, nc);
        let c: [&[[f64; LANES]]; D] = std::array::from_fn(|d| lane_chunks(&self.soa.c[d], nc));
        let w: [&[[f64; LANES]]; K] = std::array::from_fn(|k| lane_chunks(&self.soa.w[k], nc));
        let zero = [[0.0; LANES]; K];
        let (mut acc0, mut accg, mut acch) = (zero, [zero; D], [[zero; D]; D]);
        for (i, p) in pc.iter().enumerate() {
            // phi (x - c)_k of the chunk's centres
            let mut t = [[0.0; LANES]; D];
            for k in 0..D {
                let ck = &c[k][i];
                for l in 0..LANES {
                    t[k][l] = p[l] * (x[k] - ck[l]);
                }
            }
            for j in 0..K {
                let wj = &w[j][i];
                for l in 0..LANES {
                    acc0[j][l] += wj[l] * p[l];
                }
                for k in 0..D {
                    for l in 0..LANES {
                        accg[k][j][l] += wj[l] * t[k][l];
                    }
                }
            }
            if hessian {
                for k in 0..D {
                    for q in k..D {
                        let cq = &c[q][i];
                        let mut tt = [0.0; LANES];
                        for l in 0..LANES {
                            tt[l] = t[k][l] * (x[q] - cq[l]);
                        }
                        for j in 0..K {
                            let wj = &w[j][i];
                            for l in 0..LANES {
                                acch[k][q][j][l] += wj[l] * tt[l];
                            }
                        }
                    }
                }
            }
        }
        let s0 = lane_sums(acc0);
        let mut y = self.bias;
        let mut g = [[0.0; D]; K];
        let mut h = [[[0.0; D]; D]; K];
        for j in 0..K {
            y[j] += s0[j];
        }
        for k in 0..D {
            let sk = lane_sums(accg[k]);
            for j in 0..K {
                g[j][k] = -2.0 * b2 * sk[j];
            }
            if hessian {
                for l in k..D {
                    let skl = lane_sums(acch[k][l]);
                    for j in 0..K {
                        let mut v = 4.0 * b2 * b2 * skl[j];
                        if k == l {
                            v -= 2.0 * b2 * s0[j];
                        }
                        h[j][k][l] = v;
                        h[j][l][k] = v;
                    }
                }
            }
        }
        self.add_tail(x, &mut y, Some((&mut g, hessian.then_some(&mut h))));
        (y, g, h)
    }

    /// Adds the polynomial tail's value (and gradient and Hessian) at `x`.
    #[allow(clippy::type_complexity)]
    #[inline(always)]
    fn add_tail(
        &self,
        x: &[f64; D],
        y: &mut [f64; K],
        d: Option<(&mut [[f64; D]; K], Option<&mut [[[f64; D]; D]; K]>)>,
    ) {
        if self.poly.is_empty() {
            return;
        }
        let (mut g, mut h) = match d {
            Some((g, h)) => (Some(g), h),
            None => (None, None),
        };
        for (t, c) in self.terms.iter().zip(&self.poly) {
            let v = monomial(x, *t);
            for k in 0..K {
                y[k] += c[k] * v;
            }
            if let Some(g) = g.as_deref_mut() {
                for k in 0..K {
                    match *t {
                        (i, None) => g[k][i] += c[k],
                        (i, Some(j)) => {
                            g[k][i] += c[k] * x[j];
                            g[k][j] += c[k] * x[i];
                        }
                    }
                }
            }
            if let (Some(h), (i, Some(j))) = (h.as_deref_mut(), *t) {
                for k in 0..K {
                    h[k][i][j] += c[k];
                    if i != j {
                        h[k][j][i] += c[k];
                    } else {
                        h[k][i][i] += c[k];
                    }
                }
            }
        }
    }

    /// The network's parameters: centres, weights, bias and the Gaussian exponent
    /// factor `b2` (`phi = exp(-b2 |x - c|^2)`), e.g. to store a trained network; the
    /// polynomial tail is [`RbfNetwork::tail`].
    #[allow(clippy::type_complexity)]
    pub fn parts(&self) -> (&[[f64; D]], &[[f64; K]], [f64; K], f64) {
        (&self.centres, &self.weights, self.bias, self.b2)
    }

    /// The polynomial tail: its degree and the coefficients of [`monomials`]`(D, degree)`.
    pub fn tail(&self) -> (usize, &[[f64; K]]) {
        (self.degree, &self.poly)
    }

    /// Rebuilds a network from [`RbfNetwork::parts`] and [`RbfNetwork::tail`]; `None`
    /// when the parts do not fit (different counts, non-finite values, non-positive
    /// `b2`, a degree above 2 or a tail of another length).
    pub fn from_parts(
        centres: Vec<[f64; D]>,
        weights: Vec<[f64; K]>,
        bias: [f64; K],
        b2: f64,
        (degree, poly): (usize, Vec<[f64; K]>),
    ) -> Option<Self> {
        let finite = centres.iter().flatten().all(|v| v.is_finite())
            && weights.iter().flatten().all(|v| v.is_finite())
            && poly.iter().flatten().all(|v| v.is_finite())
            && bias.iter().all(|v| v.is_finite());
        let tail_fits = degree <= 2 && poly.len() == monomials(D, degree).len();
        (centres.len() == weights.len() && finite && tail_fits && b2.is_finite() && b2 > 0.0).then(
            || {
                let soa = Soa::new(&centres, &weights);
                RbfNetwork {
                    centres,
                    weights,
                    bias,
                    b2,
                    poly,
                    degree,
                    terms: monomials(D, degree),
                    soa,
                }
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
    fn vector_exp_is_within_two_ulp_of_libm() {
        let mut r = SplitMix64::new(5);
        let mut worst = 0.0f64;
        for range in [(-10.0, 0.0), (-708.0, 709.0), (-1e-3, 1e-3)] {
            let xs: Vec<f64> = (0..100_000)
                .map(|_| range.0 + (range.1 - range.0) * r.next_f64())
                .chain([0.0, -0.0, range.0, range.1])
                .collect();
            let mut v = xs.clone();
            exp_in_place(&mut v);
            for (x, e) in xs.iter().zip(&v) {
                let want = x.exp();
                let ulp = want * f64::EPSILON;
                worst = worst.max((e - want).abs() / ulp);
            }
        }
        assert!(worst <= 2.0, "worst error {worst} ulp");
        // clamped beyond the finite range, never NaN or infinite
        let mut v = vec![-1e6, -709.5, 1e6, f64::NEG_INFINITY];
        exp_in_place(&mut v);
        assert!(v[0] >= 0.0 && v[0] < 1e-307 && v[1] < 1e-307);
        assert!(v[2].is_finite() && v[2] > 1e307);
        assert!(v[3] >= 0.0 && v[3] < 1e-307);
        // a NaN stays NaN (never a number made from its bits)
        let mut v = vec![f64::NAN, 1.0];
        exp_in_place(&mut v);
        assert!(v[0].is_nan() && (v[1] - std::f64::consts::E).abs() < 1e-15);
    }

    /// `n` Latin-hypercube samples of the unit cube (`seed`) and four smooth targets:
    /// a training set of the metamodel's shape (three inputs, four outputs).
    fn metamodel_shaped(n: usize, seed: u64) -> (Vec<[f64; 3]>, Vec<[f64; 4]>) {
        let x = latin_hypercube::<3>(n, seed);
        let y = x
            .iter()
            .map(|p| {
                [
                    (3.0 * p[0]).sin() * p[1] + p[2],
                    p[2] * p[2] - p[0] * p[1],
                    (p[0] - p[2]).exp(),
                    (5.0 * p[1]).cos() * p[0],
                ]
            })
            .collect();
        (x, y)
    }

    /// The kernels compiled for the processor's best instruction set (AVX2 here) give
    /// the same bits as the baseline x86-64 build (the rule at [`LANES`], part (a)):
    /// values, gradients and Hessians of a network of 120 centres with a quadratic
    /// tail (the metamodel's shape: three inputs, four outputs), at 20 000 points
    /// inside the unit cube and beyond it.
    #[test]
    fn dispatched_kernels_give_the_baseline_bits() {
        let arch = pulp::Arch::new();
        println!("instruction set: {arch:?}");
        let (x, y) = metamodel_shaped(400, 3);
        let settings = RbfSettings {
            spread: 0.3,
            tail_degree: 2,
            ..RbfSettings::default()
        };
        let net = RbfNetwork::train(&x, &y, &settings).unwrap();
        assert!(net.n_centres() >= 100, "{} centres", net.n_centres());
        type Derivatives = ([f64; 4], [[f64; 3]; 4], [[[f64; 3]; 3]; 4]);
        let bits = |d: &Derivatives| {
            let mut v: Vec<u64> = d.0.iter().map(|v| v.to_bits()).collect();
            v.extend(d.1.iter().flatten().map(|v| v.to_bits()));
            v.extend(d.2.iter().flatten().flatten().map(|v| v.to_bits()));
            v
        };
        let mut r = SplitMix64::new(11);
        for i in 0..20_000 {
            // a quarter of the points up to half a box beyond the unit cube
            let reach = if i % 4 == 0 { 2.0 } else { 1.0 };
            let p: [f64; 3] = std::array::from_fn(|_| 0.5 + reach * (r.next_f64() - 0.5));
            // the public entry points dispatch; the bodies called here are the baseline
            let (fast, slow) = (net.eval_f64(&p), net.eval_f64_body(&p));
            assert_eq!(
                fast.map(f64::to_bits),
                slow.map(f64::to_bits),
                "values at {p:?}"
            );
            let hessian = i % 2 == 0;
            let fast = net.eval_derivatives(&p, hessian);
            let slow = net.eval_derivatives_body(&p, hessian);
            assert_eq!(bits(&fast), bits(&slow), "derivatives at {p:?}");
        }
    }

    #[test]
    fn derivatives_match_the_direct_sum_over_centres() {
        // the vectorised sums against the plain loop over centres (the definition)
        let x = latin_hypercube::<3>(80, 2);
        let y: Vec<[f64; 2]> = x
            .iter()
            .map(|p| [(2.0 * p[0]).sin() * p[1], p[2] * p[2] - p[0]])
            .collect();
        let net = RbfNetwork::train(&x, &y, &RbfSettings::default()).unwrap();
        let (centres, weights, bias, b2) = net.parts();
        assert_eq!(net.tail(), (0, &[][..]));
        for p in latin_hypercube::<3>(20, 9) {
            let (yv, g, h) = net.eval_derivatives(&p, true);
            let mut y0 = bias;
            let mut g0 = [[0.0; 3]; 2];
            let mut h0 = [[[0.0; 3]; 3]; 2];
            for (c, w) in centres.iter().zip(weights) {
                let d: [f64; 3] = std::array::from_fn(|k| p[k] - c[k]);
                let phi = (-b2 * d.iter().map(|v| v * v).sum::<f64>()).exp();
                for j in 0..2 {
                    y0[j] += w[j] * phi;
                    for k in 0..3 {
                        g0[j][k] -= 2.0 * b2 * d[k] * w[j] * phi;
                        for l in 0..3 {
                            let kd = if k == l { 2.0 * b2 } else { 0.0 };
                            h0[j][k][l] += (4.0 * b2 * b2 * d[k] * d[l] - kd) * w[j] * phi;
                        }
                    }
                }
            }
            let scale = net.max_weight().max(1.0);
            for j in 0..2 {
                assert!((yv[j] - y0[j]).abs() <= 1e-13 * scale);
                assert!((net.eval(&p)[j] - y0[j]).abs() <= 1e-13 * scale);
                for k in 0..3 {
                    assert!((g[j][k] - g0[j][k]).abs() <= 1e-12 * scale);
                    for l in 0..3 {
                        assert!((h[j][k][l] - h0[j][k][l]).abs() <= 1e-11 * scale);
                    }
                }
            }
        }
    }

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
    fn training_is_the_same_on_one_and_two_threads_and_picks_the_greedy_centres() {
        // 403 samples: four-column chunks with a remainder, and a quadratic tail
        let (x, y) = metamodel_shaped(403, 5);
        let s = RbfSettings {
            max_centres: 40,
            ..RbfSettings::default()
        };
        let on = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| RbfNetwork::train(&x, &y, &s).unwrap())
        };
        let (one, two) = (on(1), on(2));
        let bits = |n: &RbfNetwork<3, 4>| {
            let (c, w, b, b2) = n.parts();
            let mut v: Vec<u64> = c.iter().flatten().map(|v| v.to_bits()).collect();
            v.extend(w.iter().flatten().chain(b.iter()).map(|v| v.to_bits()));
            v.extend(n.tail().1.iter().flatten().map(|v| v.to_bits()));
            v.push(b2.to_bits());
            v
        };
        assert_eq!(bits(&one), bits(&two));
        assert_eq!(one.n_centres(), 40);
        // the definition, written plainly: forward selection by the largest share of
        // the targets' energy left unexplained, the columns orthogonalised to the tail
        // and to every centre chosen before (classical sums, one at a time)
        let b2 = one.parts().3;
        let terms = monomials(3, s.tail_degree);
        let n = x.len();
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(u, v)| u * v).sum::<f64>();
        let perp = |mut v: Vec<f64>, basis: &[Vec<f64>]| {
            for u in basis {
                let a = dot(&v, u) / dot(u, u);
                v.iter_mut().zip(u).for_each(|(vv, b)| *vv -= a * b);
            }
            v
        };
        // the tail's columns (bias and monomials), each made orthogonal to those before
        let mut q: Vec<Vec<f64>> = vec![];
        for t in std::iter::once(None).chain(terms.iter().copied().map(Some)) {
            let col = x
                .iter()
                .map(|p| t.map_or(1.0, |t| monomial(p, t)))
                .collect();
            let v = perp(col, &q);
            q.push(v);
        }
        let targets: Vec<Vec<f64>> = (0..4)
            .map(|k| perp(y.iter().map(|v| v[k]).collect(), &q))
            .collect();
        let column = |j: usize| -> Vec<f64> {
            x.iter()
                .map(|p| (-b2 * (0..3).map(|k| (p[k] - x[j][k]).powi(2)).sum::<f64>()).exp())
                .collect()
        };
        let mut picked: Vec<Vec<f64>> = vec![];
        let mut chosen: Vec<usize> = vec![];
        for _ in 0..40 {
            let mut best = (usize::MAX, 0.0);
            for j in (0..n).filter(|j| !chosen.contains(j)) {
                let c = perp(perp(column(j), &q), &picked);
                let ww = dot(&c, &c);
                let share: f64 = targets
                    .iter()
                    .map(|t| dot(&c, t).powi(2) / (ww * dot(t, t)))
                    .sum();
                if ww >= 1e-10 && share > best.1 {
                    best = (j, share);
                }
            }
            chosen.push(best.0);
            let c = perp(perp(column(best.0), &q), &picked);
            picked.push(c);
        }
        let centres: Vec<[f64; 3]> = chosen.iter().map(|&j| x[j]).collect();
        assert_eq!(one.parts().0, &centres[..]);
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
            tail_degree: 0,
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

    #[test]
    fn a_quadratic_tail_carries_a_quadratic_exactly() {
        // a quadratic in the inputs lies in the tail's span: the centres have nothing
        // left to explain, and the network reproduces it off the training points
        let x = latin_hypercube::<3>(120, 5);
        let f = |p: &[f64; 3]| [1.0 + 2.0 * p[0] - p[1] * p[2] + 0.5 * p[2] * p[2]];
        let y: Vec<[f64; 1]> = x.iter().map(f).collect();
        let s = RbfSettings {
            tail_degree: 2,
            ..Default::default()
        };
        let net = RbfNetwork::train(&x, &y, &s).unwrap();
        for p in latin_hypercube::<3>(50, 6) {
            assert!((net.eval(&p)[0] - f(&p)[0]).abs() < 1e-9, "{p:?}");
        }
        assert_eq!(net.tail().1.len(), 9);
        // without the tail the same data leave an error the tail removes
        let plain = RbfNetwork::train(
            &x,
            &y,
            &RbfSettings {
                max_centres: 3,
                ..s
            },
        );
        let plain0 = RbfNetwork::train(
            &x,
            &y,
            &RbfSettings {
                max_centres: 3,
                tail_degree: 0,
                ..s
            },
        );
        let e = |n: &RbfNetwork<3, 1>| {
            latin_hypercube::<3>(50, 6)
                .iter()
                .map(|p| (n.eval(p)[0] - f(p)[0]).abs())
                .fold(0.0, f64::max)
        };
        assert!(e(&plain.unwrap()) < 1e-9 && e(&plain0.unwrap()) > 1e-3);
        assert!(RbfNetwork::train(
            &x,
            &y,
            &RbfSettings {
                tail_degree: 3,
                ..s
            }
        )
        .is_err());
    }

    #[test]
    fn tail_derivatives_match_central_differences() {
        let x = latin_hypercube::<3>(200, 8);
        let y: Vec<[f64; 2]> = x
            .iter()
            .map(|p| {
                [
                    (2.0 * p[0]).sin() * p[1] + p[2],
                    (p[0] - p[2]).powi(2) * p[1],
                ]
            })
            .collect();
        for degree in [1, 2] {
            let s = RbfSettings {
                spread: 0.3,
                max_centres: 40,
                tail_degree: degree,
                ..Default::default()
            };
            let net = RbfNetwork::train(&x, &y, &s).unwrap();
            assert_eq!(net.tail().0, degree);
            let h = 1e-4;
            for p in latin_hypercube::<3>(10, 4) {
                let (v, g, hs) = net.eval_derivatives(&p, true);
                let scale = net.max_weight().max(1.0);
                for j in 0..2 {
                    assert!((v[j] - net.eval(&p)[j]).abs() <= 1e-13 * scale);
                }
                for k in 0..3 {
                    let at = |d: f64| {
                        let mut q = p;
                        q[k] += d;
                        net.eval_derivatives(&q, false)
                    };
                    let (vp, gp, _) = at(h);
                    let (vm, gm, _) = at(-h);
                    let (vp2, gp2, _) = at(2.0 * h);
                    let (vm2, gm2, _) = at(-2.0 * h);
                    for j in 0..2 {
                        // fourth-order central differences
                        let fd = (8.0 * (vp[j] - vm[j]) - (vp2[j] - vm2[j])) / (12.0 * h);
                        assert!((g[j][k] - fd).abs() <= 1e-8 * scale, "{degree} {j} {k}");
                        for l in 0..3 {
                            let fd2 = (8.0 * (gp[j][l] - gm[j][l]) - (gp2[j][l] - gm2[j][l]))
                                / (12.0 * h);
                            assert!(
                                (hs[j][l][k] - fd2).abs() <= 1e-7 * scale,
                                "{degree} {j} {k} {l}: {} vs {fd2}",
                                hs[j][l][k]
                            );
                        }
                    }
                }
            }
        }
    }
}
