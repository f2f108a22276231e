//! A small owned lookup curve `y(x)` (fixed capacity, piecewise linear, clamped at the ends).
//!
//! The aircraft data set owns its engine curves by value so that the whole data set is one
//! `Copy` struct without lifetimes (easy to hand to an FMU or C handle). Curves are short
//! (a handful of points), so a linear scan is as fast as a binary search.

#![allow(clippy::neg_cmp_op_on_partial_ord)] // NaN-catching comparisons on purpose

use crate::real::Real;

/// `y(x)` through `len` points of fixed-capacity arrays; `x` strictly increasing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Curve<F, const N: usize> {
    /// Abscissa (only the first `len` entries are used).
    pub x: [F; N],
    /// Ordinates.
    pub y: [F; N],
    /// Number of points used (2..=N).
    pub len: usize,
}

impl<F: Real, const N: usize> Curve<F, N> {
    /// A curve from `f64` points (at most N; extra points are ignored and make `is_valid` false).
    pub fn from_f64(x: &[f64], y: &[f64]) -> Self {
        let mut c = Curve {
            x: [F::ZERO; N],
            y: [F::ZERO; N],
            len: x.len().min(y.len()),
        };
        if x.len() != y.len() || x.len() > N {
            c.len = 0;
        }
        for (i, (a, b)) in x.iter().zip(y.iter()).take(N).enumerate() {
            c.x[i] = F::from_f64(*a);
            c.y[i] = F::from_f64(*b);
        }
        c
    }

    /// True when 2 <= len <= N, x strictly increasing and everything finite.
    pub fn is_valid(&self) -> bool {
        if self.len < 2 || self.len > N {
            return false;
        }
        let xs = &self.x[..self.len];
        let ys = &self.y[..self.len];
        xs.windows(2)
            .all(|w| w[0].is_finite() && w[1].is_finite() && w[1] > w[0])
            && ys.iter().all(|v| v.is_finite())
    }

    /// Linear interpolation, clamped to the end values; never panics (an invalid curve or a
    /// NaN argument gives the first ordinate).
    #[inline]
    pub fn eval(&self, t: F) -> F {
        let n = self.len.min(N);
        if n == 0 {
            return F::ZERO;
        }
        if !(t > self.x[0]) || n == 1 {
            return self.y[0];
        }
        for i in 1..n {
            if t <= self.x[i] {
                let (x0, x1) = (self.x[i - 1], self.x[i]);
                let (y0, y1) = (self.y[i - 1], self.y[i]);
                return y0 + (y1 - y0) * ((t - x0) / (x1 - x0));
            }
        }
        self.y[n - 1]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_and_clamps() {
        let c: Curve<f64, 4> = Curve::from_f64(&[0.0, 1.0, 2.0], &[0.0, 10.0, 0.0]);
        assert!(c.is_valid());
        assert_eq!(c.eval(0.5), 5.0);
        assert_eq!(c.eval(1.5), 5.0);
        assert_eq!(c.eval(-3.0), 0.0);
        assert_eq!(c.eval(9.0), 0.0);
        assert_eq!(c.eval(f64::NAN), 0.0);
        let bad: Curve<f64, 2> = Curve::from_f64(&[0.0, 1.0, 2.0], &[0.0, 1.0, 2.0]);
        assert!(!bad.is_valid());
        let bad: Curve<f64, 3> = Curve::from_f64(&[0.0, 0.0], &[0.0, 1.0]);
        assert!(!bad.is_valid());
    }
}
