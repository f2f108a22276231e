//! Small dense least squares for the draw-validity rule: Cholesky solve, and the smallest
//! eigenvalue of a Schur complement (how well a tolerance-sized parameter error is seen once
//! nuisance parameters have moved to hide it).

/// Solves the symmetric positive definite `a x = b` (`a` m x m row-major, overwritten).
pub fn cholesky_solve(a: &mut [f64], b: &[f64], m: usize) -> Vec<f64> {
    for j in 0..m {
        let mut d = a[j * m + j];
        for k in 0..j {
            d -= a[j * m + k] * a[j * m + k];
        }
        assert!(d > 0.0, "lab4: normal equations not definite");
        let l = d.sqrt();
        a[j * m + j] = l;
        for i in j + 1..m {
            let mut v = a[i * m + j];
            for k in 0..j {
                v -= a[i * m + k] * a[j * m + k];
            }
            a[i * m + j] = v / l;
        }
    }
    let mut y = b.to_vec();
    for i in 0..m {
        for k in 0..i {
            y[i] -= a[i * m + k] * y[k];
        }
        y[i] /= a[i * m + i];
    }
    for i in (0..m).rev() {
        for k in i + 1..m {
            y[i] -= a[k * m + i] * y[k];
        }
        y[i] /= a[i * m + i];
    }
    y
}

/// Gram matrix `g` (row-major, n x n) of sensitivity columns, the first `t` of them for the
/// parameters with a tolerance, the rest nuisance: the smallest eigenvalue of the Schur
/// complement G_tt - G_tn G_nn^-1 G_nt (t <= 2).
pub fn min_eig_schur(g: &[f64], n: usize, t: usize) -> f64 {
    assert!((1..=2).contains(&t) && n >= t);
    let nn = n - t;
    let mut s = [[0.0; 2]; 2];
    for i in 0..t {
        for j in 0..t {
            s[i][j] = g[i * n + j];
        }
    }
    if nn > 0 {
        let mut gnn: Vec<f64> = (0..nn * nn)
            .map(|k| g[(t + k / nn) * n + t + k % nn])
            .collect();
        // ridge: a nuisance column of (nearly) zero sensitivity hides nothing
        let top = (0..nn).map(|k| gnn[k * nn + k]).fold(0.0, f64::max);
        for k in 0..nn {
            gnn[k * nn + k] += 1e-12 * top.max(1e-300);
        }
        for j in 0..t {
            let col: Vec<f64> = (0..nn).map(|k| g[(t + k) * n + j]).collect();
            let w = cholesky_solve(&mut gnn.clone(), &col, nn);
            for i in 0..t {
                s[i][j] -= (0..nn).map(|k| g[i * n + t + k] * w[k]).sum::<f64>();
            }
        }
    }
    if t == 1 {
        return s[0][0];
    }
    let (a, b, d) = (s[0][0], 0.5 * (s[0][1] + s[1][0]), s[1][1]);
    0.5 * (a + d) - (0.25 * (a - d) * (a - d) + b * b).sqrt()
}
