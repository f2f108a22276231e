//! Small dense linear algebra for the diagnosis: normal equations accumulated row by row
//! (rows are mostly sparse: hat-function bases touch two nodes), a Cholesky solve with a
//! diagonal safeguard, and a symmetric inverse for standard errors.
//!
//! Kept here rather than pulling a matrix crate into the tool: the systems are at most a few
//! dozen unknowns, and owning the code keeps results bit-identical across machines.

/// Normal equations `A^T W A theta = A^T W b` of a weighted linear least-squares problem.
#[derive(Debug, Clone)]
pub struct Normal {
    /// Number of unknowns.
    pub p: usize,
    /// `A^T W A`, row-major `p x p` (both triangles kept).
    pub ata: Vec<f64>,
    /// `A^T W b`.
    pub atb: Vec<f64>,
    /// `b^T W b`, for the residual sum of squares without a second pass.
    pub btb: f64,
    /// Sum of weights (number of weighted samples).
    pub wsum: f64,
}

impl Normal {
    /// Empty equations in `p` unknowns.
    pub fn new(p: usize) -> Self {
        Normal {
            p,
            ata: vec![0.0; p * p],
            atb: vec![0.0; p],
            btb: 0.0,
            wsum: 0.0,
        }
    }

    /// Adds one row `a` (length p) with target `b` and weight `w`; zero entries are skipped.
    pub fn add_row(&mut self, a: &[f64], b: f64, w: f64, nz: &mut Vec<usize>) {
        nz.clear();
        nz.extend(
            a.iter()
                .enumerate()
                .filter(|(_, v)| **v != 0.0)
                .map(|(i, _)| i),
        );
        let (Some(&lo), Some(&hi)) = (nz.first(), nz.last()) else {
            self.btb += w * b * b;
            self.wsum += w;
            return;
        };
        // A filtered design makes rows dense: then the contiguous span lo..=hi (which the
        // compiler vectorizes) is cheaper than the gathered indices. The zeros it adds leave
        // every sum unchanged, so both paths give the same equations.
        let dense = 2 * nz.len() > hi - lo + 1;
        for &i in nz.iter() {
            let wai = w * a[i];
            self.atb[i] += wai * b;
            let row = i * self.p;
            if dense {
                let out = &mut self.ata[row + lo..=row + hi];
                for (o, aj) in out.iter_mut().zip(&a[lo..=hi]) {
                    *o += wai * aj;
                }
            } else {
                for &j in nz.iter() {
                    self.ata[row + j] += wai * a[j];
                }
            }
        }
        self.btb += w * b * b;
        self.wsum += w;
    }

    /// Adds one sparse row: entries `v` at columns `ix` (repeated columns add up).
    pub fn add_sparse(&mut self, ix: &[u32], v: &[f64], b: f64, w: f64) {
        for (a, &i) in ix.iter().enumerate() {
            let wai = w * v[a];
            if wai == 0.0 {
                continue;
            }
            let i = i as usize;
            self.atb[i] += wai * b;
            let row = i * self.p;
            for (c, &j) in ix.iter().enumerate() {
                self.ata[row + j as usize] += wai * v[c];
            }
        }
        self.btb += w * b * b;
        self.wsum += w;
    }

    /// Adds another set of equations (same `p`), for parallel accumulation.
    pub fn merge(mut self, other: &Normal) -> Self {
        for (a, b) in self.ata.iter_mut().zip(&other.ata) {
            *a += b;
        }
        for (a, b) in self.atb.iter_mut().zip(&other.atb) {
            *a += b;
        }
        self.btb += other.btb;
        self.wsum += other.wsum;
        self
    }

    /// Adds `mu * (D theta)^T (D theta)`, where `D` takes second differences over the
    /// consecutive unknowns `start..start+len` (a smoothness penalty on one table).
    pub fn add_smoothness(&mut self, start: usize, len: usize, mu: f64) {
        if len < 3 || mu <= 0.0 {
            return;
        }
        for k in 0..len - 2 {
            let idx = [start + k, start + k + 1, start + k + 2];
            let d = [1.0, -2.0, 1.0];
            for a in 0..3 {
                for b in 0..3 {
                    self.ata[idx[a] * self.p + idx[b]] += mu * d[a] * d[b];
                }
            }
        }
    }

    /// Solves for theta (ridge `eps * mean diagonal` added so that unknowns the data does not
    /// reach stay at zero instead of making the system singular).
    pub fn solve(&self, eps: f64) -> Option<Vec<f64>> {
        let p = self.p;
        if p == 0 {
            return Some(Vec::new());
        }
        let mean_diag = (0..p).map(|i| self.ata[i * p + i]).sum::<f64>() / p as f64;
        let ridge = eps * mean_diag.max(1e-300);
        let mut m = self.ata.clone();
        for i in 0..p {
            m[i * p + i] += ridge;
        }
        let l = cholesky(&m, p)?;
        Some(cholesky_solve(&l, p, &self.atb))
    }

    /// Weighted residual sum of squares at `theta`: b'b - 2 theta'A'b + theta'A'A theta.
    #[allow(clippy::needless_range_loop)] // parallel arrays indexed together
    pub fn rss(&self, theta: &[f64]) -> f64 {
        let p = self.p;
        let mut quad = 0.0;
        for i in 0..p {
            let mut s = 0.0;
            for j in 0..p {
                s += self.ata[i * p + j] * theta[j];
            }
            quad += theta[i] * s;
        }
        let lin: f64 = theta.iter().zip(&self.atb).map(|(t, b)| t * b).sum();
        (self.btb - 2.0 * lin + quad).max(0.0)
    }
}

/// Lower-triangular Cholesky factor of a symmetric positive definite `p x p` matrix.
pub fn cholesky(m: &[f64], p: usize) -> Option<Vec<f64>> {
    let mut l = vec![0.0; p * p];
    for i in 0..p {
        for j in 0..=i {
            let mut s = m[i * p + j];
            for k in 0..j {
                s -= l[i * p + k] * l[j * p + k];
            }
            if i == j {
                if s <= 0.0 || !s.is_finite() {
                    return None;
                }
                l[i * p + i] = s.sqrt();
            } else {
                l[i * p + j] = s / l[j * p + j];
            }
        }
    }
    Some(l)
}

/// Solves `L L^T x = b` for a Cholesky factor `L`.
pub fn cholesky_solve(l: &[f64], p: usize, b: &[f64]) -> Vec<f64> {
    let mut y = b.to_vec();
    for i in 0..p {
        let mut s = y[i];
        for k in 0..i {
            s -= l[i * p + k] * y[k];
        }
        y[i] = s / l[i * p + i];
    }
    for i in (0..p).rev() {
        let mut s = y[i];
        for k in i + 1..p {
            s -= l[k * p + i] * y[k];
        }
        y[i] = s / l[i * p + i];
    }
    y
}

/// Inverse of a symmetric positive definite matrix (for covariance matrices).
pub fn spd_inverse(m: &[f64], p: usize) -> Option<Vec<f64>> {
    let l = cholesky(m, p)?;
    let mut inv = vec![0.0; p * p];
    for c in 0..p {
        let mut e = vec![0.0; p];
        e[c] = 1.0;
        let x = cholesky_solve(&l, p, &e);
        for r in 0..p {
            inv[r * p + c] = x[r];
        }
    }
    Some(inv)
}

/// Golden-section minimisation of `f` over `[a, b]` after a coarse scan of `n_scan` points
/// (the scan guards against the local minima that 1-D profiles of simulated responses have).
/// Returns (argmin, min).
pub fn scan_golden<F: FnMut(f64) -> f64>(
    mut f: F,
    a: f64,
    b: f64,
    n_scan: usize,
    iters: usize,
) -> (f64, f64) {
    let n = n_scan.max(3);
    let mut best = (a, f64::INFINITY);
    let mut best_i = 0;
    let xs: Vec<f64> = (0..n)
        .map(|i| a + (b - a) * i as f64 / (n - 1) as f64)
        .collect();
    for (i, &x) in xs.iter().enumerate() {
        let v = f(x);
        if v < best.1 {
            best = (x, v);
            best_i = i;
        }
    }
    let mut lo = xs[best_i.saturating_sub(1)];
    let mut hi = xs[(best_i + 1).min(n - 1)];
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let mut x1 = hi - g * (hi - lo);
    let mut x2 = lo + g * (hi - lo);
    let mut f1 = f(x1);
    let mut f2 = f(x2);
    for _ in 0..iters {
        if f1 < f2 {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - g * (hi - lo);
            f1 = f(x1);
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + g * (hi - lo);
            f2 = f(x2);
        }
    }
    for (x, v) in [(x1, f1), (x2, f2)] {
        if v < best.1 {
            best = (x, v);
        }
    }
    best
}
