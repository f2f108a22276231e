//! Three-vector and 3x3 matrix arithmetic on plain arrays (no allocation, no std float calls).
//!
//! nalgebra is not used here because its norms call `std` on a host build; these few
//! operations are all the aircraft needs, written against [`Real`].

use crate::real::Real;

/// A column three-vector.
pub type Vec3<F> = [F; 3];
/// A 3x3 matrix, row-major: `m[row][col]`.
pub type Mat3<F> = [[F; 3]; 3];

/// a + b
#[inline]
pub fn add<F: Real>(a: Vec3<F>, b: Vec3<F>) -> Vec3<F> {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
/// a - b
#[inline]
pub fn sub<F: Real>(a: Vec3<F>, b: Vec3<F>) -> Vec3<F> {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
/// s a
#[inline]
pub fn scale<F: Real>(a: Vec3<F>, s: F) -> Vec3<F> {
    [a[0] * s, a[1] * s, a[2] * s]
}
/// a . b
#[inline]
pub fn dot<F: Real>(a: Vec3<F>, b: Vec3<F>) -> F {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
/// a x b
#[inline]
pub fn cross<F: Real>(a: Vec3<F>, b: Vec3<F>) -> Vec3<F> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
/// |a|
#[inline]
pub fn norm<F: Real>(a: Vec3<F>) -> F {
    dot(a, a).sqrt()
}
/// m a
#[inline]
pub fn mat_vec<F: Real>(m: &Mat3<F>, a: Vec3<F>) -> Vec3<F> {
    [dot(m[0], a), dot(m[1], a), dot(m[2], a)]
}
/// m^T a
#[inline]
pub fn mat_t_vec<F: Real>(m: &Mat3<F>, a: Vec3<F>) -> Vec3<F> {
    [
        m[0][0] * a[0] + m[1][0] * a[1] + m[2][0] * a[2],
        m[0][1] * a[0] + m[1][1] * a[1] + m[2][1] * a[2],
        m[0][2] * a[0] + m[1][2] * a[1] + m[2][2] * a[2],
    ]
}

/// Determinant of a 3x3 matrix.
pub fn det<F: Real>(m: &Mat3<F>) -> F {
    m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
}

/// Inverse by cofactors; `None` when the matrix is singular relative to its own scale
/// (|det| below 1e-12 of the product of its row norms) or not finite.
pub fn inverse<F: Real>(m: &Mat3<F>) -> Option<Mat3<F>> {
    let d = det(m);
    let scale_ref = norm(m[0]) * norm(m[1]) * norm(m[2]);
    if !(d.is_finite() && scale_ref.is_finite())
        || d.abs() <= F::from_f64(1e-12) * scale_ref
        || scale_ref <= F::ZERO
    {
        return None;
    }
    let inv_d = F::ONE / d;
    let c =
        |r0: usize, c0: usize, r1: usize, c1: usize| m[r0][c0] * m[r1][c1] - m[r0][c1] * m[r1][c0];
    Some([
        [
            c(1, 1, 2, 2) * inv_d,
            -c(0, 1, 2, 2) * inv_d,
            c(0, 1, 1, 2) * inv_d,
        ],
        [
            -c(1, 0, 2, 2) * inv_d,
            c(0, 0, 2, 2) * inv_d,
            -c(0, 0, 1, 2) * inv_d,
        ],
        [
            c(1, 0, 2, 1) * inv_d,
            -c(0, 0, 2, 1) * inv_d,
            c(0, 0, 1, 1) * inv_d,
        ],
    ])
}

/// Convert an `f64` vector to `F`.
#[inline]
pub fn from_f64<F: Real>(a: [f64; 3]) -> Vec3<F> {
    [F::from_f64(a[0]), F::from_f64(a[1]), F::from_f64(a[2])]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[allow(clippy::needless_range_loop)]
    fn inverse_times_matrix_is_identity() {
        let m = [[3.0, 0.1, -0.4], [0.1, 5.0, 0.2], [-0.4, 0.2, 7.0]];
        let inv = inverse(&m).unwrap();
        for i in 0..3 {
            for j in 0..3 {
                let mut s = 0.0;
                for k in 0..3 {
                    s += m[i][k] * inv[k][j];
                }
                let e = if i == j { 1.0 } else { 0.0 };
                assert!((s - e).abs() < 1e-14);
            }
        }
        assert!(inverse(&[[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [0.0, 0.0, 1.0]]).is_none());
        assert_eq!(cross([1.0, 0.0, 0.0], [0.0, 1.0, 0.0]), [0.0, 0.0, 1.0]);
    }
}
