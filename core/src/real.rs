//! The float type every model is generic over.
//!
//! All transcendental functions go through the pure-Rust `libm` crate, never through `std`,
//! so that a host build and a Cortex-M4F build of the same model produce the same bits
//! (IEEE-754 `+ - * / sqrt` are exact-rounded on both; `libm` is the same code on both).

use core::fmt::Debug;
use core::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

/// A floating-point scalar: implemented for `f32` (flight computers) and `f64` (hosts).
pub trait Real:
    Copy
    + Debug
    + Default
    + PartialEq
    + PartialOrd
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + DivAssign
    + Send
    + Sync
    + 'static
{
    /// 0
    const ZERO: Self;
    /// 1
    const ONE: Self;
    /// 2
    const TWO: Self;
    /// 0.5
    const HALF: Self;
    /// pi
    const PI: Self;
    /// Machine epsilon of the type.
    const EPSILON: Self;
    /// Largest finite value.
    const MAX: Self;
    /// Size of the IEEE-754 encoding in bytes (4 or 8).
    const BYTES: usize;

    /// Writes the little-endian IEEE-754 encoding (bit-exact, NaN payloads included) into
    /// `out[..BYTES]`; returns false (writing nothing) when `out` is shorter.
    fn write_le(self, out: &mut [u8]) -> bool;
    /// Reads a value written by [`Real::write_le`] from `bytes[..BYTES]`; `None` when too short.
    fn read_le(bytes: &[u8]) -> Option<Self>;

    /// Conversion from `f64`, rounding to nearest (exact for `f64`).
    fn from_f64(x: f64) -> Self;
    /// Conversion to `f64` (exact for both types).
    fn to_f64(self) -> f64;
    /// e^x
    fn exp(self) -> Self;
    /// e^x - 1, accurate near 0
    fn exp_m1(self) -> Self;
    /// natural logarithm
    fn ln(self) -> Self;
    /// square root
    fn sqrt(self) -> Self;
    /// sine (radians)
    fn sin(self) -> Self;
    /// cosine (radians)
    fn cos(self) -> Self;
    /// four-quadrant arctangent of self/x (radians)
    fn atan2(self, x: Self) -> Self;
    /// arcsine (radians)
    fn asin(self) -> Self;
    /// hyperbolic tangent
    fn tanh(self) -> Self;
    /// self^y
    fn powf(self, y: Self) -> Self;
    /// largest integer not greater than self
    fn floor(self) -> Self;
    /// |self|
    fn abs(self) -> Self;
    /// true unless NaN or infinite
    fn is_finite(self) -> bool;

    /// The larger of two values; NaN-free inputs assumed (a NaN `other` returns `self`).
    #[inline]
    fn max(self, other: Self) -> Self {
        if other > self {
            other
        } else {
            self
        }
    }
    /// The smaller of two values; a NaN `other` returns `self`.
    #[inline]
    fn min(self, other: Self) -> Self {
        if other < self {
            other
        } else {
            self
        }
    }
    /// `self` limited to `[lo, hi]` (never panics, unlike `f64::clamp`).
    #[inline]
    fn clamp_to(self, lo: Self, hi: Self) -> Self {
        self.max(lo).min(hi)
    }
    /// Degrees to radians.
    #[inline]
    fn to_radians(self) -> Self {
        self * (Self::PI / Self::from_f64(180.0))
    }
    /// Radians to degrees.
    #[inline]
    fn to_degrees(self) -> Self {
        self * (Self::from_f64(180.0) / Self::PI)
    }
}

macro_rules! impl_real {
    ($t:ty, $exp:ident, $expm1:ident, $ln:ident, $sqrt:ident, $sin:ident, $cos:ident,
     $atan2:ident, $asin:ident, $tanh:ident, $pow:ident, $floor:ident, $fabs:ident, $pi:expr) => {
        impl Real for $t {
            const ZERO: Self = 0.0;
            const ONE: Self = 1.0;
            const TWO: Self = 2.0;
            const HALF: Self = 0.5;
            const PI: Self = $pi;
            const EPSILON: Self = <$t>::EPSILON;
            const MAX: Self = <$t>::MAX;
            const BYTES: usize = core::mem::size_of::<$t>();
            #[inline]
            fn write_le(self, out: &mut [u8]) -> bool {
                match out.get_mut(..Self::BYTES) {
                    Some(dst) => {
                        dst.copy_from_slice(&self.to_le_bytes());
                        true
                    }
                    None => false,
                }
            }
            #[inline]
            fn read_le(bytes: &[u8]) -> Option<Self> {
                let src = bytes.get(..Self::BYTES)?;
                let arr: [u8; core::mem::size_of::<$t>()] = src.try_into().ok()?;
                Some(<$t>::from_le_bytes(arr))
            }
            #[inline]
            fn from_f64(x: f64) -> Self {
                x as $t
            }
            #[inline]
            fn to_f64(self) -> f64 {
                self as f64
            }
            #[inline]
            fn exp(self) -> Self {
                libm::$exp(self)
            }
            #[inline]
            fn exp_m1(self) -> Self {
                libm::$expm1(self)
            }
            #[inline]
            fn ln(self) -> Self {
                libm::$ln(self)
            }
            #[inline]
            fn sqrt(self) -> Self {
                libm::$sqrt(self)
            }
            #[inline]
            fn sin(self) -> Self {
                libm::$sin(self)
            }
            #[inline]
            fn cos(self) -> Self {
                libm::$cos(self)
            }
            #[inline]
            fn atan2(self, x: Self) -> Self {
                libm::$atan2(self, x)
            }
            #[inline]
            fn asin(self) -> Self {
                libm::$asin(self)
            }
            #[inline]
            fn tanh(self) -> Self {
                libm::$tanh(self)
            }
            #[inline]
            fn powf(self, y: Self) -> Self {
                libm::$pow(self, y)
            }
            #[inline]
            fn floor(self) -> Self {
                libm::$floor(self)
            }
            #[inline]
            fn abs(self) -> Self {
                libm::$fabs(self)
            }
            #[inline]
            fn is_finite(self) -> bool {
                <$t>::is_finite(self)
            }
        }
    };
}

impl_real!(
    f32,
    expf,
    expm1f,
    logf,
    sqrtf,
    sinf,
    cosf,
    atan2f,
    asinf,
    tanhf,
    powf,
    floorf,
    fabsf,
    core::f32::consts::PI
);
impl_real!(
    f64,
    exp,
    expm1,
    log,
    sqrt,
    sin,
    cos,
    atan2,
    asin,
    tanh,
    pow,
    floor,
    fabs,
    core::f64::consts::PI
);

#[cfg(test)]
mod tests {
    use super::Real;

    #[test]
    fn libm_matches_known_values() {
        assert_eq!(<f64 as Real>::exp(0.0), 1.0);
        assert!((<f64 as Real>::tanh(0.5) - 0.46211715726000974).abs() < 1e-16);
        assert!((<f32 as Real>::sin(1.0) - 0.841_470_96).abs() < 1e-7);
        assert_eq!(<f64 as Real>::max(1.0, f64::NAN), 1.0);
        assert_eq!(<f64 as Real>::clamp_to(5.0, -1.0, 1.0), 1.0);
        assert!((<f64 as Real>::to_degrees(core::f64::consts::PI) - 180.0).abs() < 1e-12);
    }
}
