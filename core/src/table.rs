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
///
/// An evenly spaced abscissa (every point within 1e-6 of a step of the uniform grid through
/// its ends) is detected at construction and located by one multiplication instead of a binary
/// search; the result is the same interval either way.
#[derive(Clone, Copy, Debug)]
pub struct Table1<'a, F> {
    x: &'a [F],
    y: &'a [F],
    /// `(n - 1) / (x_last - x_first)` for an evenly spaced abscissa, 0 otherwise.
    inv_step: F,
    /// `(n - 1) / (x_last - x_first)` for any abscissa: where an uneven one starts its search.
    guess_scale: F,
}

/// Where an argument lies on a table's abscissa: interval `index` (`x[index] <= t <=
/// x[index + 1]` inside the range), the fraction in [0, 1] along it, and whether `t` was clamped.
/// Tables that share one abscissa ([`Table1::same_axis`]) can share one position.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Position<F> {
    /// Interval index.
    pub index: usize,
    /// Fraction along the interval, in [0, 1].
    pub fraction: F,
    /// True when the argument lay outside the abscissa range.
    pub clamped: bool,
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

/// What every `locate` returns at or beyond an end of the axis `x`, for a NaN `t` (it fails
/// every comparison and lands at the lower end, flagged) and for an empty axis; `Ok` with the
/// first node when `t` lies strictly inside.
#[inline(always)]
fn inside<F: Real>(x: &[F], t: F) -> Result<F, (usize, F, bool)> {
    let (first, last) = match (x.first(), x.last()) {
        (Some(a), Some(b)) => (*a, *b),
        _ => return Err((0, F::ZERO, true)),
    };
    if t.partial_cmp(&first) != Some(core::cmp::Ordering::Greater) {
        return Err((0, F::ZERO, t != first));
    }
    if t >= last {
        return Err((x.len().saturating_sub(2), F::ONE, t > last));
    }
    Ok(first)
}

/// Locate `t` on axis `x`: the interval index `i` (so that `x[i] <= t <= x[i+1]` inside),
/// the interpolation fraction in [0, 1], and whether `t` was clamped. A NaN `t` clamps to the
/// lower end. `x` must be a validated axis (length >= 2).
#[inline]
fn locate<F: Real>(x: &[F], t: F) -> (usize, F, bool) {
    let n = x.len();
    if let Err(end) = inside(x, t) {
        return end;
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

/// `(n - 1) / span` when `x` is evenly spaced to within 1e-6 of a step, else 0.
fn uniform_inv_step<F: Real>(x: &[F]) -> F {
    let (Some(&first), Some(&last)) = (x.first(), x.last()) else {
        return F::ZERO;
    };
    let steps = F::from_f64(x.len().saturating_sub(1) as f64);
    let h = (last - first) / steps;
    let tol = F::from_f64(1e-6) * h;
    let even = x
        .iter()
        .enumerate()
        .all(|(i, &xi)| (xi - (first + h * F::from_f64(i as f64))).abs() <= tol);
    if even && h > F::ZERO {
        steps / (last - first)
    } else {
        F::ZERO
    }
}

/// `(n - 1) / (x_last - x_first)`, 0 when that is not finite.
fn guess_scale<F: Real>(x: &[F]) -> F {
    let (Some(&first), Some(&last)) = (x.first(), x.last()) else {
        return F::ZERO;
    };
    let scale = F::from_f64(x.len().saturating_sub(1) as f64) / (last - first);
    if scale.is_finite() {
        scale
    } else {
        F::ZERO
    }
}

/// [`locate`] for an uneven axis: the interval the axis would have if it were even, moved by
/// one toward `t`, taken when it holds `t`, else the binary search. Either way it is the one
/// interval with `x[i] <= t < x[i + 1]`, and the fraction is the same division as `locate`'s:
/// the same result, without the search on an axis that is nearly even (an even axis rounded
/// to f32, for one).
#[inline]
fn locate_near<F: Real>(x: &[F], t: F, scale: F) -> (usize, F, bool) {
    let n = x.len();
    let first = match inside(x, t) {
        Ok(first) => first,
        Err(end) => return end,
    };
    // Inside: the guess is >= 0 and saturates (to 0 for NaN), so the min keeps it in 0..n-1.
    let mut i = ((((t - first) * scale).to_f64() as isize) as usize).min(n - 2);
    match (x.get(i), x.get(i + 1)) {
        (Some(&a), _) if t < a && i > 0 => i -= 1,
        (_, Some(&b)) if t >= b && i + 2 < n => i += 1,
        _ => {}
    }
    match (x.get(i), x.get(i + 1)) {
        (Some(&x0), Some(&x1)) if x0 <= t && t < x1 => (i, (t - x0) / (x1 - x0), false),
        _ => locate(x, t),
    }
}

/// [`locate`] for an evenly spaced axis: the interval from one multiplication, then moved by
/// at most a step or two to absorb rounding (so it is the interval `locate` finds).
#[inline]
fn locate_uniform<F: Real>(x: &[F], t: F, inv_step: F) -> (usize, F, bool) {
    let n = x.len();
    let first = match inside(x, t) {
        Ok(first) => first,
        Err(end) => return end,
    };
    // t is strictly inside: the guess is in 0..n-1 after the min. The product is >= 0 and
    // below n, so going through isize (one instruction on x86-64, where f64 -> u64 takes
    // several) gives the index `as usize` would.
    let mut i = ((((t - first) * inv_step).to_f64() as isize) as usize).min(n - 2);
    for _ in 0..2 {
        match x.get(i) {
            Some(&xi) if xi > t && i > 0 => i -= 1,
            _ => break,
        }
    }
    for _ in 0..2 {
        match x.get(i + 1) {
            Some(&xn) if xn <= t && i + 2 < n => i += 1,
            _ => break,
        }
    }
    let x0 = match x.get(i) {
        Some(a) => *a,
        None => return (0, F::ZERO, true),
    };
    // A multiplication by the inverse step instead of a division (the fraction may differ
    // from the division's in the last bit); kept within [0, 1].
    (i, ((t - x0) * inv_step).clamp_to(F::ZERO, F::ONE), false)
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
        Ok(Table1 {
            x,
            y,
            inv_step: uniform_inv_step(x),
            guess_scale: guess_scale(x),
        })
    }

    /// True when `other` has the same abscissa slice (same memory), so a [`Position`] found
    /// on one is valid on the other.
    #[inline]
    pub fn same_axis(&self, other: &Table1<'_, F>) -> bool {
        core::ptr::eq(self.x, other.x)
    }

    /// Locates `t` on the abscissa (clamped outside; a NaN `t` clamps to the lower end).
    #[inline]
    pub fn position(&self, t: F) -> Position<F> {
        let (index, fraction, clamped) = if self.inv_step > F::ZERO {
            locate_uniform(self.x, t, self.inv_step)
        } else {
            locate_near(self.x, t, self.guess_scale)
        };
        Position {
            index,
            fraction,
            clamped,
        }
    }

    /// The lookup at a position found on this table's abscissa (or one with
    /// [`Table1::same_axis`]). An index outside the table gives 0, flagged clamped.
    #[inline]
    pub fn at(&self, p: &Position<F>) -> Lookup<F> {
        let (i, s, clamped) = (p.index, p.fraction, p.clamped);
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
        } else if self.inv_step > F::ZERO {
            (y1 - y0) * self.inv_step
        } else {
            (y1 - y0) / (x1 - x0)
        };
        Lookup {
            value: y0 + (y1 - y0) * s,
            slope,
            clamped,
        }
    }

    /// `(value, clamped)` of [`Table1::at`] without the slope: only the two ordinates are read
    /// (`x` and `y` have one length, so the index check on `y` is the one on `x`), for the
    /// steps that need the value alone. Same bits as `at(p).value`.
    #[inline]
    pub fn value_at(&self, p: &Position<F>) -> (F, bool) {
        match (self.y.get(p.index), self.y.get(p.index + 1)) {
            (Some(&y0), Some(&y1)) => (y0 + (y1 - y0) * p.fraction, p.clamped),
            _ => (F::ZERO, true),
        }
    }

    /// [`Table1::value_at`] at `p` if it was found on this table's abscissa, else at a fresh
    /// position of `t` (as [`Table1::eval_at`]).
    #[inline]
    pub fn value_at_or(&self, other_axis: &Table1<'_, F>, p: &Position<F>, t: F) -> (F, bool) {
        if self.same_axis(other_axis) {
            self.value_at(p)
        } else {
            self.value_at(&self.position(t))
        }
    }

    /// `(value, clamped)` of [`Table1::eval`] at `t`, without the slope.
    #[inline]
    pub fn value(&self, t: F) -> (F, bool) {
        self.value_at(&self.position(t))
    }

    /// The lookup at `p` if it was found on this table's abscissa, else a fresh lookup at `t`.
    #[inline]
    pub fn eval_at(&self, other_axis: &Table1<'_, F>, p: &Position<F>, t: F) -> Lookup<F> {
        if self.same_axis(other_axis) {
            self.at(p)
        } else {
            self.eval(t)
        }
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
        self.at(&self.position(t))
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

        /// `const` twin of `uniform_inv_step` (same arithmetic, same result).
        const fn uniform_inv_step_const(x: &[$t]) -> $t {
            let n = x.len();
            let first = x[0];
            let last = x[n - 1];
            let steps = (n - 1) as $t;
            let h = (last - first) / steps;
            let tol = 1e-6 * h;
            let mut i = 0;
            while i < n {
                let d = x[i] - (first + h * (i as $t));
                if d > tol || d < -tol {
                    return 0.0;
                }
                i += 1;
            }
            if h > 0.0 {
                steps / (last - first)
            } else {
                0.0
            }
        }

        /// `const` twin of `guess_scale` (same arithmetic, same result).
        const fn guess_scale_const(x: &[$t]) -> $t {
            let scale = (x.len() - 1) as f64 as $t / (x[x.len() - 1] - x[0]);
            if scale.is_finite() {
                scale
            } else {
                0.0
            }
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
                Ok(Table1 {
                    x,
                    y,
                    inv_step: uniform_inv_step_const(x),
                    guess_scale: guess_scale_const(x),
                })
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
    fn uniform_axis_finds_the_same_interval_as_the_search() {
        let x: std::vec::Vec<f64> = (0..41)
            .map(|i| (-10.0 + 2.5 * i as f64).to_radians())
            .collect();
        let y: std::vec::Vec<f64> = x.iter().map(|v| libm::sin(3.0 * v)).collect();
        let t = Table1::new(&x, &y).unwrap();
        assert!(t.inv_step > 0.0);
        assert_eq!(
            Table1::<f64>::new_const(&x, &y).unwrap().inv_step,
            t.inv_step
        );
        for k in -300..2000 {
            let a = k as f64 * 0.0009;
            let fast = t.position(a);
            let (i, s, c) = locate(&x, a);
            assert_eq!((fast.index, fast.clamped), (i, c), "at {a}");
            assert!((fast.fraction - s).abs() < 1e-14, "at {a}");
        }
        // Exactly on the nodes too.
        for &a in &x {
            let (i, s, c) = locate(&x, a);
            let p = t.position(a);
            assert_eq!((p.index, p.clamped), (i, c), "node {a}");
            assert!((p.fraction - s).abs() < 1e-14, "node {a}");
        }
        let uneven = [0.0, 1.0, 3.0];
        assert_eq!(Table1::new(&uneven, &[0.0; 3]).unwrap().inv_step, 0.0);
    }

    fn near_matches_search<F: Real>(x: &[F]) {
        let y = std::vec![F::ZERO; x.len()];
        let t = Table1::new(x, &y).unwrap();
        assert_eq!(t.inv_step, F::ZERO, "uneven axis expected");
        let (first, last) = (x[0].to_f64(), x[x.len() - 1].to_f64());
        let span = last - first;
        let mut args: std::vec::Vec<F> = (-50..=1050)
            .map(|k| F::from_f64(first + span * k as f64 / 1000.0))
            .collect();
        args.extend_from_slice(x);
        args.extend([F::from_f64(f64::NAN), F::from_f64(1e30), F::from_f64(-1e30)]);
        for &a in &args {
            let (i, s, c) = locate(x, a);
            let p = t.position(a);
            assert_eq!((p.index, p.clamped), (i, c), "at {a:?}");
            assert_eq!(
                p.fraction.to_f64().to_bits(),
                s.to_f64().to_bits(),
                "at {a:?}"
            );
        }
    }

    #[test]
    fn an_uneven_axis_finds_the_searched_interval_and_fraction_bit_for_bit() {
        // An even grid in degrees rounded to f32 radians: uneven to the detection, nearly even.
        let deg: std::vec::Vec<f32> = (0..32)
            .map(|i| (-10.0 + 3.0 * i as f64).to_radians() as f32)
            .collect();
        assert_eq!(
            Table1::<f32>::new_const(&deg, &[0.0; 32])
                .unwrap()
                .guess_scale,
            Table1::new(&deg, &[0.0; 32]).unwrap().guess_scale
        );
        near_matches_search(&deg);
        // Truly uneven: clustered, geometric, two points, and a span near the f64 limit.
        near_matches_search(&[0.0, 0.01, 0.02, 0.5, 0.51, 3.0, 10.0]);
        let geometric: std::vec::Vec<f64> = (0..20).map(|i| libm::pow(1.7, i as f64)).collect();
        near_matches_search(&geometric);
        near_matches_search(&[-1e308, -1.0, 1e308]);
        near_matches_search(&[1.0, 1.0 + 2.0 * f64::EPSILON, 1.0 + 8.0 * f64::EPSILON]);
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
