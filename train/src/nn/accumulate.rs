//! Accumulation of the Gauss-Newton normal equations without storing the Jacobian.
//!
//! For each residual e_s = y_s - target_s with Jacobian row j_s = dy_s/dtheta, a group g
//! accumulates A_g = sum_s j_s^T j_s (upper triangle only), b_g = sum_s j_s^T e_s,
//! E_Dg = sum_s e_s^2 and n_g. Rows are buffered eight at a time and added as one rank-8
//! update (A[i][j] += sum_{m<8} r_m,i r_m,j, summed as a balanced tree), which cuts the
//! load/store traffic on A eightfold compared to rank-1 updates; the inner loop over j is
//! contiguous and vectorises. The order of operations depends only on the order rows are pushed, so a
//! chunk's result is the same bits on every thread and machine (no FMA contraction: Rust
//! never fuses mul+add implicitly).

/// The per-group sums of one chunk of residuals.
#[derive(Debug, Clone)]
pub(crate) struct GroupAcc {
    /// Upper triangle of J^T J, row-major n x n (lower triangle left 0 until mirrored).
    pub jtj: Vec<f64>,
    /// J^T e.
    pub jte: Vec<f64>,
    /// Sum of squared residuals.
    pub sse: f64,
    /// Number of residuals.
    pub count: usize,
    buf: Vec<f64>,
    buf_e: [f64; ROWS],
    buffered: usize,
    n: usize,
}

impl GroupAcc {
    pub fn new(n: usize) -> Self {
        GroupAcc {
            jtj: vec![0.0; n * n],
            jte: vec![0.0; n],
            sse: 0.0,
            count: 0,
            buf: vec![0.0; ROWS * n],
            buf_e: [0.0; ROWS],
            buffered: 0,
            n,
        }
    }

    /// The slot to write the next Jacobian row into; then call [`GroupAcc::commit`].
    #[inline]
    pub fn next_row(&mut self) -> &mut [f64] {
        let n = self.n;
        let k = self.buffered;
        &mut self.buf[k * n..(k + 1) * n]
    }

    /// Accept the row last written by [`GroupAcc::next_row`] with residual `e`.
    #[inline]
    pub fn commit(&mut self, e: f64) {
        self.buf_e[self.buffered] = e;
        self.buffered += 1;
        self.sse += e * e;
        self.count += 1;
        if self.buffered == ROWS {
            self.flush();
        }
    }

    /// Add the buffered rows into A and b. Called automatically every `ROWS` rows and once at
    /// the end of a chunk.
    pub fn flush(&mut self) {
        let n = self.n;
        let k = self.buffered;
        if k == 0 {
            return;
        }
        let buf = &self.buf;
        let rows: [&[f64]; ROWS] = core::array::from_fn(|m| &buf[m * n..(m + 1) * n]);
        if k == ROWS {
            rank8(&mut self.jtj, n, &self.buf);
        } else {
            for r in rows.iter().take(k) {
                rank1(&mut self.jtj, n, r);
            }
        }
        for (r, &e) in rows.iter().zip(self.buf_e.iter()).take(k) {
            for (b, &x) in self.jte.iter_mut().zip(r.iter()) {
                *b += x * e;
            }
        }
        self.buffered = 0;
    }

    /// Add `other` (a later chunk) into `self`; both must be flushed.
    pub fn add(&mut self, other: &GroupAcc) {
        for (a, b) in self.jtj.iter_mut().zip(&other.jtj) {
            *a += *b;
        }
        for (a, b) in self.jte.iter_mut().zip(&other.jte) {
            *a += *b;
        }
        self.sse += other.sse;
        self.count += other.count;
    }
}

/// Rows buffered per update.
const ROWS: usize = 8;

/// Rank-8 update of the upper triangle from the 8 rows in `buf` (row-major, 8 x n). On
/// x86-64 with AVX the same loop is compiled for 256-bit vectors: only the vector width
/// changes, not the per-element operations (Rust never fuses or reassociates floating-point
/// operations), so the bits are identical.
#[inline]
fn rank8(a: &mut [f64], n: usize, buf: &[f64]) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: the CPU supports AVX (checked just above).
            unsafe { rank8_avx(a, n, buf) };
            return;
        }
    }
    rank8_body(a, n, buf);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn rank8_avx(a: &mut [f64], n: usize, buf: &[f64]) {
    rank8_body(a, n, buf);
}

#[inline(always)]
fn rank8_body(a: &mut [f64], n: usize, buf: &[f64]) {
    let r: [&[f64]; ROWS] = core::array::from_fn(|m| &buf[m * n..(m + 1) * n]);
    for i in 0..n {
        let p: [f64; ROWS] = core::array::from_fn(|m| r[m][i]);
        let row = &mut a[i * n + i..(i + 1) * n];
        let len = row.len();
        let q: [&[f64]; ROWS] = core::array::from_fn(|m| &r[m][i..i + len]);
        for j in 0..len {
            let s01 = p[0] * q[0][j] + p[1] * q[1][j];
            let s23 = p[2] * q[2][j] + p[3] * q[3][j];
            let s45 = p[4] * q[4][j] + p[5] * q[5][j];
            let s67 = p[6] * q[6][j] + p[7] * q[7][j];
            row[j] += (s01 + s23) + (s45 + s67);
        }
    }
}

#[inline]
fn rank1(a: &mut [f64], n: usize, r: &[f64]) {
    for i in 0..n {
        let p = r[i];
        let row = &mut a[i * n + i..(i + 1) * n];
        let q = &r[i..n];
        for j in 0..row.len() {
            row[j] += p * q[j];
        }
    }
}

/// Per-chunk accumulators, one per group.
#[derive(Debug, Clone)]
pub(crate) struct ChunkAcc {
    pub groups: Vec<GroupAcc>,
}

impl ChunkAcc {
    pub fn new(n_params: usize, n_groups: usize) -> Self {
        ChunkAcc {
            groups: (0..n_groups).map(|_| GroupAcc::new(n_params)).collect(),
        }
    }

    pub fn flush(&mut self) {
        for g in &mut self.groups {
            g.flush();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn buffered_updates_equal_the_plain_sums() {
        let n = 5;
        let rows: Vec<Vec<f64>> = (0..11)
            .map(|s| (0..n).map(|i| ((s * 3 + i * 5) % 7) as f64 - 3.0).collect())
            .collect();
        let es: Vec<f64> = (0..11).map(|s| s as f64 * 0.5 - 2.0).collect();
        let mut g = GroupAcc::new(n);
        for (r, &e) in rows.iter().zip(&es) {
            g.next_row().copy_from_slice(r);
            g.commit(e);
        }
        g.flush();
        for i in 0..n {
            for j in i..n {
                let want: f64 = rows.iter().map(|r| r[i] * r[j]).sum();
                assert_eq!(g.jtj[i * n + j], want);
            }
            let want: f64 = rows.iter().zip(&es).map(|(r, e)| r[i] * e).sum();
            assert_eq!(g.jte[i], want);
        }
        assert_eq!(g.count, 11);
        assert_eq!(g.sse, es.iter().map(|e| e * e).sum::<f64>());
    }
}
