//! Dense symmetric positive-definite linear algebra for the Levenberg-Marquardt step.
//!
//! Matrices are square, row-major `Vec<f64>` of size n*n (n is the number of network
//! weights, ~50..300). Only the upper triangle of the accumulated matrices is filled by the
//! accumulation kernels; [`mirror_upper`] copies it to the lower triangle. The Cholesky
//! factorisation is the textbook column-by-column (Cholesky-Banachiewicz) form, with a fixed
//! summation order so that results are reproducible bit for bit.

/// Copy the upper triangle of the n x n row-major matrix `a` onto its lower triangle.
pub fn mirror_upper(a: &mut [f64], n: usize) {
    for i in 0..n {
        for j in 0..i {
            a[i * n + j] = a[j * n + i];
        }
    }
}

/// Lower-triangular Cholesky factor L (row-major, upper part zero) of the symmetric matrix
/// `a` (both triangles must be filled): a = L L^T. `None` when `a` is not numerically
/// positive definite (a pivot <= 0 or non-finite).
pub fn cholesky(a: &[f64], n: usize) -> Option<Vec<f64>> {
    let mut l = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..=i {
            let mut s = a[i * n + j];
            let (li, lj) = (&l[i * n..i * n + j], &l[j * n..j * n + j]);
            for k in 0..j {
                s -= li[k] * lj[k];
            }
            if i == j {
                if s.is_nan() || s <= 0.0 || !s.is_finite() {
                    return None;
                }
                l[i * n + i] = s.sqrt();
            } else {
                l[i * n + j] = s / l[j * n + j];
            }
        }
    }
    Some(l)
}

/// Solve L L^T x = b in place (forward then back substitution).
pub fn cholesky_solve(l: &[f64], n: usize, b: &mut [f64]) {
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i * n + k] * b[k];
        }
        b[i] = s / l[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= l[k * n + i] * b[k];
        }
        b[i] = s / l[i * n + i];
    }
}

/// The inverse of the matrix whose Cholesky factor is `l` (A^-1 = L^-T L^-1), full and
/// symmetric. Costs about n^3 flops, negligible against accumulating J^T J over many samples.
pub fn cholesky_inverse(l: &[f64], n: usize) -> Vec<f64> {
    // Invert L (lower triangular) column by column: Linv.
    let mut linv = vec![0.0; n * n];
    for j in 0..n {
        linv[j * n + j] = 1.0 / l[j * n + j];
        for i in j + 1..n {
            let mut s = 0.0;
            for k in j..i {
                s -= l[i * n + k] * linv[k * n + j];
            }
            linv[i * n + j] = s / l[i * n + i];
        }
    }
    // A^-1[i][j] = sum_k Linv[k][i] Linv[k][j], k >= max(i, j).
    let mut inv = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..=i {
            let mut s = 0.0;
            for k in i..n {
                s += linv[k * n + i] * linv[k * n + j];
            }
            inv[i * n + j] = s;
            inv[j * n + i] = s;
        }
    }
    inv
}

/// tr(A B) for symmetric n x n matrices A, B: sum_ij A_ij B_ij.
pub fn trace_of_product_sym(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spd(n: usize) -> Vec<f64> {
        // M^T M + n I for a fixed M: symmetric positive definite.
        let m: Vec<f64> = (0..n * n)
            .map(|k| ((k * 7919 % 101) as f64 / 50.0) - 1.0)
            .collect();
        let mut a = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                let mut s = 0.0;
                for k in 0..n {
                    s += m[k * n + i] * m[k * n + j];
                }
                a[i * n + j] = s + if i == j { n as f64 } else { 0.0 };
            }
        }
        a
    }

    #[test]
    fn solve_and_inverse_agree_with_the_matrix() {
        let n = 9;
        let a = spd(n);
        let l = cholesky(&a, n).expect("spd");
        let x_true: Vec<f64> = (0..n).map(|i| i as f64 - 3.5).collect();
        let mut b: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| a[i * n + j] * x_true[j]).sum())
            .collect();
        cholesky_solve(&l, n, &mut b);
        for i in 0..n {
            assert!(
                (b[i] - x_true[i]).abs() < 1e-12,
                "{i}: {} vs {}",
                b[i],
                x_true[i]
            );
        }
        let inv = cholesky_inverse(&l, n);
        for i in 0..n {
            for j in 0..n {
                let s: f64 = (0..n).map(|k| a[i * n + k] * inv[k * n + j]).sum();
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((s - want).abs() < 1e-12, "({i},{j}) = {s}");
            }
        }
        // tr(A A^-1) = n.
        assert!((trace_of_product_sym(&a, &inv) - n as f64).abs() < 1e-10);
    }

    #[test]
    fn indefinite_matrix_is_rejected() {
        let a = vec![1.0, 2.0, 2.0, 1.0];
        assert!(cholesky(&a, 2).is_none());
        let mut u = vec![1.0, 2.0, 0.0, 3.0];
        mirror_upper(&mut u, 2);
        assert_eq!(u, vec![1.0, 2.0, 2.0, 3.0]);
    }
}
