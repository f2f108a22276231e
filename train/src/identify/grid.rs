//! The alpha grid of the tables and piecewise-linear fits on it. A table on the grid is what
//! the core's `Table1` interpolates, so a fitted table and its use in the core agree exactly.

#![allow(clippy::needless_range_loop)] // index arithmetic over matrices reads better as loops

/// Grid spacing (deg) of identified tables.
pub const GRID_STEP_DEG: f64 = 2.0;

/// Degrees to radians.
pub const D2R: f64 = std::f64::consts::PI / 180.0;

/// An increasing alpha grid (rad), nodes `k * step` for integer k: the grid covers the data
/// range rounded outwards to whole steps.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Nodes (rad).
    pub nodes: Vec<f64>,
}

impl Grid {
    /// The grid covering [lo_deg, hi_deg].
    pub fn covering(lo_deg: f64, hi_deg: f64) -> Self {
        let k0 = (lo_deg / GRID_STEP_DEG).floor() as i64;
        let mut k1 = (hi_deg / GRID_STEP_DEG).ceil() as i64;
        if k1 <= k0 {
            k1 = k0 + 1;
        }
        Grid {
            nodes: (k0..=k1)
                .map(|k| (k as f64 * GRID_STEP_DEG) * D2R)
                .collect(),
        }
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// True when empty (never, for a grid made by `covering`).
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The interval index i and weight w of `a` (rad): value = (1-w) y[i] + w y[i+1]; clamped
    /// to the ends like the core's table (w in [0, 1]).
    #[inline]
    pub fn locate(&self, a: f64) -> (usize, f64) {
        let n = self.nodes.len();
        if a <= self.nodes[0] {
            return (0, 0.0);
        }
        if a >= self.nodes[n - 1] {
            return (n - 2, 1.0);
        }
        // uniform grid: direct index, then a guard against rounding at the nodes
        let step = self.nodes[1] - self.nodes[0];
        let mut i = (((a - self.nodes[0]) / step) as usize).min(n - 2);
        if a < self.nodes[i] && i > 0 {
            i -= 1;
        } else if i + 2 < n && a >= self.nodes[i + 1] {
            i += 1;
        }
        let w = (a - self.nodes[i]) / (self.nodes[i + 1] - self.nodes[i]);
        (i, w)
    }

    /// Linear interpolation of table `y` at `a` (rad), clamped at the ends.
    #[inline]
    pub fn eval(&self, y: &[f64], a: f64) -> f64 {
        let (i, w) = self.locate(a);
        (1.0 - w) * y[i] + w * y[i + 1]
    }

    /// Slope of the interpolant of `y` at `a` (0 outside the grid).
    #[inline]
    pub fn slope(&self, y: &[f64], a: f64) -> f64 {
        let n = self.nodes.len();
        if a < self.nodes[0] || a > self.nodes[n - 1] {
            return 0.0;
        }
        let (i, _) = self.locate(a);
        (y[i + 1] - y[i]) / (self.nodes[i + 1] - self.nodes[i])
    }
}

/// Adds `mu * sum (y[i-1] - 2 y[i] + y[i+1])^2` (second differences of a table whose nodes
/// start at parameter `off`) to the normal matrix `a` (P x P, row-major).
pub fn add_smoothing(a: &mut [f64], p: usize, off: usize, n: usize, mu: f64) {
    for i in 1..n.saturating_sub(1) {
        let idx = [off + i - 1, off + i, off + i + 1];
        let c = [1.0, -2.0, 1.0];
        for (r, &ir) in idx.iter().enumerate() {
            for (s, &is) in idx.iter().enumerate() {
                a[ir * p + is] += mu * c[r] * c[s];
            }
        }
    }
}

/// Least-squares piecewise-linear fit of points (a_rad, y) on the grid, with second-difference
/// smoothing `mu` (relative to the number of points) so that nodes without data are filled by
/// linear continuation. Returns the node values.
pub fn fit_table(grid: &Grid, pts: &[(f64, f64)], mu: f64) -> Vec<f64> {
    let n = grid.len();
    let mut a = vec![0.0; n * n];
    let mut b = vec![0.0; n];
    for &(x, y) in pts {
        let (i, w) = grid.locate(x);
        let (u, v) = (1.0 - w, w);
        a[i * n + i] += u * u;
        a[i * n + i + 1] += u * v;
        a[(i + 1) * n + i] += u * v;
        a[(i + 1) * n + i + 1] += v * v;
        b[i] += u * y;
        b[i + 1] += v * y;
    }
    add_smoothing(&mut a, n, 0, n, mu.max(1e-9));
    super::linalg::solve_spd(&a, &b, n).unwrap_or_else(|| vec![0.0; n])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fit_reproduces_a_piecewise_linear_function() {
        let g = Grid::covering(-4.0, 20.0);
        let truth: Vec<f64> = g
            .nodes
            .iter()
            .map(|a| 0.1 + 2.0 * a - 3.0 * (a - 0.1).max(0.0))
            .collect();
        let pts: Vec<(f64, f64)> = (0..200)
            .map(|i| {
                let a = (-4.0 + 24.0 * i as f64 / 199.0) * D2R;
                (a, g.eval(&truth, a))
            })
            .collect();
        let y = fit_table(&g, &pts, 1e-10);
        for (u, v) in y.iter().zip(&truth) {
            assert!((u - v).abs() < 1e-6, "{u} {v}");
        }
        assert_eq!(g.locate(-1.0), (0, 0.0));
        assert_eq!(g.locate(10.0).1, 1.0);
    }
}
