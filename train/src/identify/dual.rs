//! Forward-mode automatic differentiation: a dual number `Dual<N>` carrying a value and its
//! gradient with respect to `N` parameters, implementing the core's [`Real`] trait. Running a
//! core model generic over `Real` with `Dual<N>` parameters yields the model's output and the
//! exact derivatives of that output with respect to the parameters (the Jacobian rows of an
//! output-error fit), through every step of the core's own discretisation (table lookups,
//! exponential updates, the matrix exponential of the ONERA stall part).
//!
//! Rules (`u' = du/dtheta`): `(a b)' = a' b + a b'`, `(a / b)' = (a' b - a b') / b^2`,
//! `f(u)' = f'(u) u'`. The value part of every operation is computed exactly as the `f64`
//! operation (`libm` functions on the value), so a dual run's values are bit-identical to the
//! plain `f64` run. Comparisons look at the value only (branches follow the `f64` path); `abs`
//! at 0 and `floor` take the derivative 0 (both branches agree almost everywhere).

use core::cmp::Ordering;
use core::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};
use hialpha_core::real::Real;

/// A value and its derivatives with respect to `N` parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dual<const N: usize> {
    /// The value.
    pub v: f64,
    /// d value / d theta_i.
    pub d: [f64; N],
}

impl<const N: usize> Default for Dual<N> {
    fn default() -> Self {
        Dual::constant(0.0)
    }
}

impl<const N: usize> Dual<N> {
    /// A constant (zero gradient).
    #[inline]
    pub const fn constant(v: f64) -> Self {
        Dual { v, d: [0.0; N] }
    }

    /// The parameter `i` with value `v` (gradient e_i).
    #[inline]
    pub fn variable(v: f64, i: usize) -> Self {
        let mut d = [0.0; N];
        if let Some(x) = d.get_mut(i) {
            *x = 1.0;
        }
        Dual { v, d }
    }

    /// `f(self)` with `f(v) = fv` and `f'(v) = slope`.
    #[inline]
    fn chain(self, fv: f64, slope: f64) -> Self {
        let mut d = self.d;
        for x in d.iter_mut() {
            *x *= slope;
        }
        Dual { v: fv, d }
    }
}

impl<const N: usize> PartialOrd for Dual<N> {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        self.v.partial_cmp(&other.v)
    }
}

impl<const N: usize> Add for Dual<N> {
    type Output = Self;
    #[inline]
    fn add(mut self, o: Self) -> Self {
        self.v += o.v;
        for (a, b) in self.d.iter_mut().zip(o.d.iter()) {
            *a += b;
        }
        self
    }
}

impl<const N: usize> Sub for Dual<N> {
    type Output = Self;
    #[inline]
    fn sub(mut self, o: Self) -> Self {
        self.v -= o.v;
        for (a, b) in self.d.iter_mut().zip(o.d.iter()) {
            *a -= b;
        }
        self
    }
}

impl<const N: usize> Mul for Dual<N> {
    type Output = Self;
    #[inline]
    fn mul(self, o: Self) -> Self {
        let mut d = [0.0; N];
        for ((r, a), b) in d.iter_mut().zip(self.d.iter()).zip(o.d.iter()) {
            *r = a * o.v + self.v * b;
        }
        Dual { v: self.v * o.v, d }
    }
}

impl<const N: usize> Div for Dual<N> {
    type Output = Self;
    #[inline]
    fn div(self, o: Self) -> Self {
        let v = self.v / o.v;
        let mut d = [0.0; N];
        for ((r, a), b) in d.iter_mut().zip(self.d.iter()).zip(o.d.iter()) {
            *r = (a - v * b) / o.v;
        }
        Dual { v, d }
    }
}

impl<const N: usize> Neg for Dual<N> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        self.chain(-self.v, -1.0)
    }
}

macro_rules! assign_op {
    ($tr:ident, $f:ident, $op:tt) => {
        impl<const N: usize> $tr for Dual<N> {
            #[inline]
            fn $f(&mut self, o: Self) {
                *self = *self $op o;
            }
        }
    };
}
assign_op!(AddAssign, add_assign, +);
assign_op!(SubAssign, sub_assign, -);
assign_op!(MulAssign, mul_assign, *);
assign_op!(DivAssign, div_assign, /);

impl<const N: usize> Real for Dual<N> {
    const ZERO: Self = Dual::constant(0.0);
    const ONE: Self = Dual::constant(1.0);
    const TWO: Self = Dual::constant(2.0);
    const HALF: Self = Dual::constant(0.5);
    const PI: Self = Dual::constant(core::f64::consts::PI);
    const EPSILON: Self = Dual::constant(f64::EPSILON);
    const MAX: Self = Dual::constant(f64::MAX);
    const BYTES: usize = 8;

    /// The value only (a dual is never serialized by the trainer).
    fn write_le(self, out: &mut [u8]) -> bool {
        self.v.write_le(out)
    }
    fn read_le(bytes: &[u8]) -> Option<Self> {
        f64::read_le(bytes).map(Dual::constant)
    }
    #[inline]
    fn from_f64(x: f64) -> Self {
        Dual::constant(x)
    }
    #[inline]
    fn to_f64(self) -> f64 {
        self.v
    }
    fn exp(self) -> Self {
        let e = libm::exp(self.v);
        self.chain(e, e)
    }
    fn exp_m1(self) -> Self {
        self.chain(libm::expm1(self.v), libm::exp(self.v))
    }
    fn ln(self) -> Self {
        self.chain(libm::log(self.v), 1.0 / self.v)
    }
    fn sqrt(self) -> Self {
        let s = libm::sqrt(self.v);
        self.chain(s, 0.5 / s)
    }
    fn sin(self) -> Self {
        self.chain(libm::sin(self.v), libm::cos(self.v))
    }
    fn cos(self) -> Self {
        self.chain(libm::cos(self.v), -libm::sin(self.v))
    }
    fn atan2(self, x: Self) -> Self {
        // d atan2(y, x) = (x dy - y dx) / (x^2 + y^2)
        let (y, xv) = (self.v, x.v);
        let r2 = y * y + xv * xv;
        let mut d = [0.0; N];
        for ((o, dy), dx) in d.iter_mut().zip(self.d.iter()).zip(x.d.iter()) {
            *o = (xv * dy - y * dx) / r2;
        }
        Dual {
            v: libm::atan2(y, xv),
            d,
        }
    }
    fn asin(self) -> Self {
        self.chain(libm::asin(self.v), 1.0 / libm::sqrt(1.0 - self.v * self.v))
    }
    fn tanh(self) -> Self {
        let t = libm::tanh(self.v);
        self.chain(t, 1.0 - t * t)
    }
    fn powf(self, y: Self) -> Self {
        // d x^y = y x^(y-1) dx + x^y ln x dy
        let p = libm::pow(self.v, y.v);
        let dx = y.v * libm::pow(self.v, y.v - 1.0);
        let dy = if self.v > 0.0 {
            p * libm::log(self.v)
        } else {
            0.0
        };
        let mut d = [0.0; N];
        for ((o, a), b) in d.iter_mut().zip(self.d.iter()).zip(y.d.iter()) {
            *o = dx * a + dy * b;
        }
        Dual { v: p, d }
    }
    fn floor(self) -> Self {
        Dual::constant(libm::floor(self.v))
    }
    fn abs(self) -> Self {
        if self.v < 0.0 {
            -self
        } else {
            self
        }
    }
    fn is_finite(self) -> bool {
        self.v.is_finite() && self.d.iter().all(|x| x.is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Derivatives against central differences of the same expression in f64.
    #[test]
    fn gradients_match_central_differences() {
        fn f<F: Real>(x: F, y: F) -> F {
            let a = (x * y).exp_m1() / (F::ONE + y * y).sqrt();
            a + (x / y).sin() * x.cos() - y.atan2(x)
                + (x * x + F::HALF).ln() * y.tanh()
                + x.powf(y)
                + (-x).abs()
        }
        let (x0, y0) = (0.7, 1.3);
        let d = f(Dual::<2>::variable(x0, 0), Dual::<2>::variable(y0, 1));
        assert_eq!(d.v, f(x0, y0));
        let h = 1e-6;
        let gx = (f(x0 + h, y0) - f(x0 - h, y0)) / (2.0 * h);
        let gy = (f(x0, y0 + h) - f(x0, y0 - h)) / (2.0 * h);
        assert!((d.d[0] - gx).abs() < 1e-7, "{} {gx}", d.d[0]);
        assert!((d.d[1] - gy).abs() < 1e-7, "{} {gy}", d.d[1]);
    }
}
