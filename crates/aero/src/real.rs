//! The scalar type the model is written in, so that one source gives values and
//! exact derivatives.
//!
//! Every function of the model's evaluation path (section tables, wing and high-lift
//! curves, slipstream, metamodel, BEMT, motor, and in `tailsit-dynamics` the force
//! build-up and the equations of motion) is generic over [`Real`]: `f64` for values,
//! and the dual numbers of [`num_dual`] for derivatives, forward mode:
//! [`num_dual::DualSVec64`] carries a gradient (first derivatives),
//! [`num_dual::Dual2SVec64`] a gradient and a Hessian; the model's first-order duals
//! are [`crate::dense_dual`]'s (num-dual's arithmetic with the derivative part always
//! stored, measured faster there). Branches (table intervals,
//! clamps, the sign tests of the slipstream and of the BEMT root bracket) are decided
//! on the real part, so each evaluation differentiates the branch it takes: the
//! derivative is exact wherever the model is smooth, and one-sided at its few kinks.
//!
//! Why dual numbers and not hand-written derivatives: one source for the value and
//! every derivative order (no second implementation to keep in step), and a cost the
//! benchmarks measure (`crates/dynamics/benches`); the measured figures are in the
//! `tailsit-dynamics` crate documentation.
pub use num_dual::{Dual2SVec64, Dual2_64, DualNum, DualSVec64};

/// A scalar of the model: `f64`, or a dual number over `f64` (static size, `Copy`).
pub trait Real: DualNum<Primitive = f64> + Copy + Send + Sync {
    /// A constant (no derivative part).
    #[inline]
    fn cst(v: f64) -> Self {
        Self::from(v)
    }
    /// The real part (the value without derivatives).
    #[inline]
    fn val(&self) -> f64 {
        num_dual::DualStruct::re(self)
    }
    /// `max` decided on the real parts (the derivative of the larger operand).
    #[inline]
    fn max_r(self, other: Self) -> Self {
        if other.val() > self.val() {
            other
        } else {
            self
        }
    }
    /// `min` decided on the real parts.
    #[inline]
    fn min_r(self, other: Self) -> Self {
        if other.val() < self.val() {
            other
        } else {
            self
        }
    }
    /// Clamp to `[lo, hi]` decided on the real part (a clamped value is a constant).
    #[inline]
    fn clamp_r(self, lo: f64, hi: f64) -> Self {
        let v = self.val();
        if v < lo {
            Self::cst(lo)
        } else if v > hi {
            Self::cst(hi)
        } else {
            self
        }
    }
    /// `self / d` whose real part is the correctly rounded quotient (num-dual divides
    /// through the reciprocal), so that dual evaluations give the plain values bit for bit.
    #[inline]
    fn div_r(self, d: Self) -> Self {
        if Self::NDERIV == 0 {
            self / d
        } else {
            (self / d).with_val(self.val() / d.val())
        }
    }
    /// `hypot(self, y)`: the value of `f64::hypot`, the derivatives of
    /// `sqrt(x^2 + y^2)`.
    #[inline]
    fn hypot_r(self, y: Self) -> Self {
        let v = self.val().hypot(y.val());
        if Self::NDERIV == 0 {
            Self::cst(v)
        } else {
            (self * self + y * y).sqrt().with_val(v)
        }
    }
    /// `atan2(self, x)` with derivatives wherever `(x, self)` is not the origin
    /// (num-dual's `atan2` differentiates `atan(y / x)`, which fails at `x = 0`):
    /// `theta = theta0 + atan((x0 y - y0 x) / (x0 x + y0 y))`, the angle of `z conj(z0)`,
    /// exact to every order since the fraction's real part is zero.
    #[inline]
    fn atan2_r(self, x: Self) -> Self {
        let (y0, x0) = (self.val(), x.val());
        let th0 = y0.atan2(x0);
        if Self::NDERIV == 0 {
            return Self::cst(th0);
        }
        let n = self * x0 - x * y0;
        let d = x * x0 + self * y0;
        (n / d).atan().with_val(th0)
    }
    /// `self` with its real part replaced (derivative parts kept): used where a
    /// value is computed apart (a root found in `f64`) and its derivatives in `Self`.
    #[inline]
    fn with_val(self, v: f64) -> Self {
        self - self.val() + v
    }
}

impl<T: DualNum<Primitive = f64> + Copy + Send + Sync> Real for T {}

/// A scalar function `g` of one variable lifted to the caller's scalar by its Taylor
/// expansion at `x0 = x.val()`: `g(x0) + g'(x0) d + g''(x0) d^2 / 2` with `d = x - x0`
/// (no real part), exact to the second order. The caller gives `g(x0)` in `f64`
/// (`value`, so that the real part is bit for bit the plain one) and `g` evaluated
/// once in a one-direction second-order dual at `(x0, 1, 0)` (`taylor`): far cheaper
/// than carrying every direction of `x` through `g`'s inside (table lookups, blends).
#[inline]
pub fn lift<T: Real, const K: usize>(x: T, value: [f64; K], taylor: [Dual2_64; K]) -> [T; K] {
    let d = x - x.val();
    std::array::from_fn(|k| {
        let v = &taylor[k];
        let t = if T::NDERIV >= 2 {
            d * (0.5 * v.v2) + v.v1
        } else {
            T::cst(v.v1)
        };
        (d * t).with_val(value[k])
    })
}

/// The seed of [`lift`]'s one-direction second-order dual at `x0`.
#[inline]
pub fn taylor_seed(x0: f64) -> Dual2_64 {
    Dual2_64::new(x0, 1.0, 0.0)
}

/// A first-order dual number over `N` directions whose gradient can be read.
pub trait Gradient<const N: usize> {
    /// The derivatives in the `N` directions.
    fn gradient_vector(&self) -> nalgebra::SVector<f64, N>;
}

impl<const N: usize> Gradient<N> for DualSVec64<N> {
    /// (num-dual stores derivatives in its own nalgebra version; they are copied out
    /// through slices, so the workspace's nalgebra stays independent of it.)
    #[inline]
    fn gradient_vector(&self) -> nalgebra::SVector<f64, N> {
        match &self.eps.0 {
            Some(m) => nalgebra::SVector::from_column_slice(m.as_slice()),
            None => nalgebra::SVector::zeros(),
        }
    }
}

macro_rules! dense_gradient {
    ($($t:ident: $n:literal),*) => {$(
        impl Gradient<$n> for crate::dense_dual::$t<f64> {
            #[inline]
            fn gradient_vector(&self) -> nalgebra::SVector<f64, $n> {
                nalgebra::SVector::from(self.gradient())
            }
        }
    )*};
}
dense_gradient!(DenseDual4: 4, DenseDual6: 6, DenseDual12: 12);

/// The gradient of a first-order dual number as a vector.
#[inline]
pub fn gradient<const N: usize, G: Gradient<N>>(x: &G) -> nalgebra::SVector<f64, N> {
    x.gradient_vector()
}

/// The gradient and the Hessian of a second-order dual number.
#[inline]
pub fn gradient_hessian<const N: usize>(
    x: &Dual2SVec64<N>,
) -> (nalgebra::SVector<f64, N>, nalgebra::SMatrix<f64, N, N>) {
    let g = match &x.v1.0 {
        Some(m) => nalgebra::SVector::from_column_slice(m.as_slice()),
        None => nalgebra::SVector::zeros(),
    };
    let h = match &x.v2.0 {
        Some(m) => nalgebra::SMatrix::from_column_slice(m.as_slice()),
        None => nalgebra::SMatrix::zeros(),
    };
    (g, h)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dual_parts_follow_the_branch_taken() {
        let x = DualSVec64::<2>::from_re(0.5).derivative(0);
        let y = DualSVec64::<2>::from_re(0.25).derivative(1);
        assert_eq!(x.max_r(y).val(), 0.5);
        assert_eq!(gradient(&x.max_r(y))[0], 1.0);
        assert_eq!(gradient(&x.min_r(y))[1], 1.0);
        let c = x.clamp_r(0.0, 0.4);
        assert_eq!(c.val(), 0.4);
        assert!(gradient(&c).iter().all(|v| *v == 0.0));
        let w = x.with_val(3.0);
        assert_eq!(w.val(), 3.0);
        assert_eq!(gradient(&w)[0], 1.0);
        assert_eq!(2.0f64.clamp_r(0.0, 1.0), 1.0);
        // atan2 on the axis x = 0, where atan(y / x) has no derivative
        let (yy, xx) = (
            DualSVec64::<2>::from_re(2.0).derivative(0),
            DualSVec64::<2>::from_re(0.0).derivative(1),
        );
        let t = yy.atan2_r(xx);
        assert_eq!(t.val(), std::f64::consts::FRAC_PI_2);
        let g = gradient(&t);
        // d/dy = x / r^2 = 0, d/dx = -y / r^2 = -0.5
        assert!(g[0].abs() < 1e-15 && (g[1] + 0.5).abs() < 1e-15, "{g}");
        // second order, off the axis: against the closed form
        let (y2, x2) = (
            Dual2SVec64::<2>::from_re(0.3).derivative(0),
            Dual2SVec64::<2>::from_re(-1.2).derivative(1),
        );
        let (g2, h2) = gradient_hessian(&y2.atan2_r(x2));
        let r2 = 0.3f64 * 0.3 + 1.2 * 1.2;
        assert!((g2[0] - (-1.2 / r2)).abs() < 1e-15 && (g2[1] - (-0.3 / r2)).abs() < 1e-15);
        // d2/dy2 = -2 x y / r^4
        assert!(
            (h2[(0, 0)] - (2.0 * 1.2 * 0.3 / (r2 * r2))).abs() < 1e-14,
            "{h2}"
        );
        let h = Dual2SVec64::<2>::from_re(2.0).derivative(0)
            * Dual2SVec64::<2>::from_re(3.0).derivative(1);
        let (g, hh) = gradient_hessian(&h);
        assert_eq!((g[0], g[1], hh[(0, 1)], hh[(0, 0)]), (3.0, 2.0, 1.0, 0.0));
    }
}
