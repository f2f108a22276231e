//! Fixed lookup tables over borrowed (typically `const`/`static`) arrays, linear interpolation.
//!
//! Outside the abscissa the table is evaluated at the nearest end (clamped) and the lookup
//! says so, so that a caller can raise [`crate::status::Flags::TABLE_CLAMPED`].
//! Construction validates the arrays once; evaluation never panics (no indexing that can
//! fail: every access is checked, and a malformed table cannot be constructed).

use crate::real::Real;

/// Why a table could not be built.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum TableError {
    /// Fewer than two abscissa points.
    TooShort,
    /// Ordinate (or grid) length does not match the abscissa length(s).
    LengthMismatch,
    /// The abscissa is not strictly increasing, or holds a non-finite value.
    NotIncreasing,
    /// An ordinate is NaN or infinite.
    NonFinite,
}

/// The result of a lookup: the value, and whether the argument was clamped to the table's range.
#[derive(Clone, Copy, PartialEq, Debug)]
pub struct Lookup<F> {
    /// Interpolated value.
    pub value: F,
    /// d(value)/d(argument) of the interpolant at the argument (0 outside the range).
    pub slope: F,
    /// True when the argument lay outside the abscissa range.
    pub clamped: bool,
}

/// `y(x)`, piecewise linear through `(x[i], y[i])`, `x` strictly increasing.
#[derive(Clone, Copy, Debug)]
pub struct Table1<'a, F> {
    x: &'a [F],
    y: &'a [F],
}

fn check_axis<F: Real>(x: &[F]) -> Result<(), TableError> {
    if x.len() < 2 {
        return Err(TableError::TooShort);
    }
    for w in x.windows(2) {
        if !(w[0].is_finite() && w[1].is_finite() && w[1] > w[0]) {
            return Err(TableError::NotIncreasing);
        }
    }
    Ok(())
}

/// Locate `t` on axis `x`: the interval index `i` (so that `x[i] <= t <= x[i+1]` inside),
/// the interpolation fraction in [0, 1], and whether `t` was clamped. A NaN `t` clamps to the
/// lower end. `x` must be a validated axis (length >= 2).
#[inline]
fn locate<F: Real>(x: &[F], t: F) -> (usize, F, bool) {
    let n = x.len();
    let (first, last) = match (x.first(), x.last()) {
        (Some(a), Some(b)) => (*a, *b),
        _ => return (0, F::ZERO, true),
    };
    // A NaN argument fails every comparison and lands here, at the lower end, flagged.
    if t.partial_cmp(&first) != Some(core::cmp::Ordering::Greater) {
        return (0, F::ZERO, t != first);
    }
    if t >= last {
        return (n.saturating_sub(2), F::ONE, t > last);
    }
    // Binary search for the interval; `lo` and `hi` stay inside 0..n.
    let (mut lo, mut hi) = (0usize, n - 1);
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        match x.get(mid) {
            Some(&xm) if xm <= t => lo = mid,
            _ => hi = mid,
        }
    }
    let (x0, x1) = match (x.get(lo), x.get(lo + 1)) {
        (Some(a), Some(b)) => (*a, *b),
        _ => return (0, F::ZERO, true),
    };
    (lo, (t - x0) / (x1 - x0), false)
}

impl<'a, F: Real> Table1<'a, F> {
    /// A table through the points `(x[i], y[i])`; validates lengths, order and finiteness.
    pub fn new(x: &'a [F], y: &'a [F]) -> Result<Self, TableError> {
        check_axis(x)?;
        if y.len() != x.len() {
            return Err(TableError::LengthMismatch);
        }
        if y.iter().any(|v| !v.is_finite()) {
            return Err(TableError::NonFinite);
        }
        Ok(Table1 { x, y })
    }

    /// The abscissa.
    pub fn x(&self) -> &'a [F] {
        self.x
    }
    /// The ordinates.
    pub fn y(&self) -> &'a [F] {
        self.y
    }

    /// Linear interpolation at `t`, clamped to the end values outside the abscissa.
    #[inline]
    pub fn eval(&self, t: F) -> Lookup<F> {
        let (i, s, clamped) = locate(self.x, t);
        let (x0, x1, y0, y1) = match (
            self.x.get(i),
            self.x.get(i + 1),
            self.y.get(i),
            self.y.get(i + 1),
        ) {
            (Some(a), Some(b), Some(c), Some(d)) => (*a, *b, *c, *d),
            _ => {
                return Lookup {
                    value: F::ZERO,
                    slope: F::ZERO,
                    clamped: true,
                };
            }
        };
        let slope = if clamped {
            F::ZERO
        } else {
            (y1 - y0) / (x1 - x0)
        };
        Lookup {
            value: y0 + (y1 - y0) * s,
            slope,
            clamped,
        }
    }
}

/// `z(x, y)`, bilinear on a rectangular grid; `z` is row-major: `z[i * ny + j] = z(x[i], y[j])`.
#[derive(Clone, Copy, Debug)]
pub struct Table2<'a, F> {
    x: &'a [F],
    y: &'a [F],
    z: &'a [F],
}

impl<'a, F: Real> Table2<'a, F> {
    /// A grid table; validates both axes, the grid size and finiteness.
    pub fn new(x: &'a [F], y: &'a [F], z: &'a [F]) -> Result<Self, TableError> {
        check_axis(x)?;
        check_axis(y)?;
        if z.len() != x.len() * y.len() {
            return Err(TableError::LengthMismatch);
        }
        if z.iter().any(|v| !v.is_finite()) {
            return Err(TableError::NonFinite);
        }
        Ok(Table2 { x, y, z })
    }

    /// Bilinear interpolation at `(u, v)`; each argument clamped to its axis. `slope` is dz/du.
    #[inline]
    pub fn eval(&self, u: F, v: F) -> Lookup<F> {
        let ny = self.y.len();
        let (i, s, cu) = locate(self.x, u);
        let (j, t, cv) = locate(self.y, v);
        let z = |a: usize, b: usize| self.z.get(a * ny + b).copied().unwrap_or(F::ZERO);
        let (z00, z01, z10, z11) = (z(i, j), z(i, j + 1), z(i + 1, j), z(i + 1, j + 1));
        let lo = z00 + (z01 - z00) * t;
        let hi = z10 + (z11 - z10) * t;
        let dx = match (self.x.get(i), self.x.get(i + 1)) {
            (Some(a), Some(b)) => *b - *a,
            _ => F::ONE,
        };
        let slope = if cu { F::ZERO } else { (hi - lo) / dx };
        Lookup {
            value: lo + (hi - lo) * s,
            slope,
            clamped: cu || cv,
        }
    }
}

/// Compile-time constructors for the concrete float types, so that generated model sources
/// (`model.rs`, [`crate::default_model`]) can hold whole models in `static`s.
///
/// `new_const` performs exactly the checks of `new`. `from_const` is meant for `const`/`static`
/// initializers only: there an invalid table is a compile error (a panic during constant
/// evaluation); called at run time with an invalid table it would panic, so run-time code
/// uses `new`.
macro_rules! const_constructors {
    ($t:ty) => {
        const fn check_axis_const(x: &[$t]) -> Result<(), TableError> {
            if x.len() < 2 {
                return Err(TableError::TooShort);
            }
            let mut i = 1;
            while i < x.len() {
                if !(x[i - 1].is_finite() && x[i].is_finite() && x[i] > x[i - 1]) {
                    return Err(TableError::NotIncreasing);
                }
                i += 1;
            }
            Ok(())
        }

        const fn check_finite_const(v: &[$t]) -> Result<(), TableError> {
            let mut i = 0;
            while i < v.len() {
                if !v[i].is_finite() {
                    return Err(TableError::NonFinite);
                }
                i += 1;
            }
            Ok(())
        }

        impl<'a> Table1<'a, $t> {
            /// `const` form of [`Table1::new`] (same checks, same errors).
            pub const fn new_const(x: &'a [$t], y: &'a [$t]) -> Result<Self, TableError> {
                if let Err(e) = check_axis_const(x) {
                    return Err(e);
                }
                if y.len() != x.len() {
                    return Err(TableError::LengthMismatch);
                }
                if let Err(e) = check_finite_const(y) {
                    return Err(e);
                }
                Ok(Table1 { x, y })
            }
            /// For `const`/`static` initializers: an invalid table fails the build.
            pub const fn from_const(x: &'a [$t], y: &'a [$t]) -> Self {
                match Self::new_const(x, y) {
                    Ok(t) => t,
                    Err(_) => panic!("invalid Table1 in a constant initializer"),
                }
            }
        }

        impl<'a> Table2<'a, $t> {
            /// `const` form of [`Table2::new`] (same checks, same errors).
            pub const fn new_const(
                x: &'a [$t],
                y: &'a [$t],
                z: &'a [$t],
            ) -> Result<Self, TableError> {
                if let Err(e) = check_axis_const(x) {
                    return Err(e);
                }
                if let Err(e) = check_axis_const(y) {
                    return Err(e);
                }
                if z.len() != x.len() * y.len() {
                    return Err(TableError::LengthMismatch);
                }
                if let Err(e) = check_finite_const(z) {
                    return Err(e);
                }
                Ok(Table2 { x, y, z })
            }
            /// For `const`/`static` initializers: an invalid table fails the build.
            pub const fn from_const(x: &'a [$t], y: &'a [$t], z: &'a [$t]) -> Self {
                match Self::new_const(x, y, z) {
                    Ok(t) => t,
                    Err(_) => panic!("invalid Table2 in a constant initializer"),
                }
            }
        }
    };
}

mod const_f64 {
    use super::{Table1, Table2, TableError};
    const_constructors!(f64);
}
mod const_f32 {
    use super::{Table1, Table2, TableError};
    const_constructors!(f32);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_and_clamps() {
        let x = [0.0, 1.0, 3.0];
        let y = [0.0, 2.0, 0.0];
        let t = Table1::new(&x, &y).unwrap();
        assert_eq!(t.eval(0.5).value, 1.0);
        assert_eq!(t.eval(2.0).value, 1.0);
        assert_eq!(t.eval(2.0).slope, -1.0);
        let c = t.eval(5.0);
        assert!(c.clamped && c.value == 0.0 && c.slope == 0.0);
        let c = t.eval(-1.0);
        assert!(c.clamped && c.value == 0.0);
        assert!(!t.eval(3.0).clamped && !t.eval(0.0).clamped);
        assert!(t.eval(f64::NAN).clamped);
    }

    #[test]
    fn rejects_bad_tables() {
        assert_eq!(
            Table1::new(&[0.0], &[1.0]).unwrap_err(),
            TableError::TooShort
        );
        assert_eq!(
            Table1::new(&[0.0, 0.0], &[1.0, 1.0]).unwrap_err(),
            TableError::NotIncreasing
        );
        assert_eq!(
            Table1::new(&[0.0, 1.0], &[1.0]).unwrap_err(),
            TableError::LengthMismatch
        );
        assert_eq!(
            Table1::new(&[0.0, 1.0], &[1.0, f64::NAN]).unwrap_err(),
            TableError::NonFinite
        );
    }

    #[test]
    fn bilinear_is_exact_on_planes() {
        let x = [0.0, 1.0, 2.0];
        let y = [-1.0, 1.0];
        let mut z = [0.0; 6];
        for i in 0..3 {
            for j in 0..2 {
                z[i * 2 + j] = 2.0 * x[i] + 3.0 * y[j] + 1.0;
            }
        }
        let t = Table2::new(&x, &y, &z).unwrap();
        let l = t.eval(1.5, 0.25);
        assert!((l.value - (3.0 + 0.75 + 1.0)).abs() < 1e-15);
        assert!((l.slope - 2.0).abs() < 1e-15);
        assert!(t.eval(3.0, 0.0).clamped);
    }

    #[test]
    fn const_constructors_check_like_new() {
        const X: [f64; 3] = [0.0, 1.0, 3.0];
        const Y: [f64; 3] = [0.0, 2.0, 0.0];
        static T: Table1<'static, f64> = Table1::<f64>::from_const(&X, &Y);
        assert_eq!(T.eval(0.5).value, 1.0);
        assert_eq!(
            Table1::<f64>::new_const(&[0.0, 0.0], &[1.0, 1.0]).unwrap_err(),
            TableError::NotIncreasing
        );
        assert_eq!(
            Table1::<f32>::new_const(&[0.0, 1.0], &[1.0, f32::INFINITY]).unwrap_err(),
            TableError::NonFinite
        );
        assert_eq!(
            Table2::<f32>::new_const(&[0.0, 1.0], &[0.0, 1.0], &[0.0; 3]).unwrap_err(),
            TableError::LengthMismatch
        );
    }
}
