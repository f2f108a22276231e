//! The lab's own generator: SplitMix64 with Box-Muller normals (neither the project's nor the
//! other labs' generators).

/// SplitMix64 (Steele, Lea and Flood), normals by Box-Muller (both of each pair used).
#[derive(Debug, Clone)]
pub struct Rng {
    state: u64,
    spare: Option<f64>,
}

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng {
            state: seed ^ 0x4C41_4234_5F54_554E,
            spare: None,
        }
    }

    /// A generator for one sub-stream (an effect's redraw, a run's noise): the seed mixed with
    /// the stream's labels, so that streams do not overlap.
    pub fn stream(seed: u64, labels: &[u64]) -> Self {
        let mut r = Rng::new(seed);
        for &l in labels {
            r.state ^= l.wrapping_mul(0xD6E8_FEB8_6659_FD93);
            r.next_u64();
        }
        r
    }

    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    pub fn normal(&mut self) -> f64 {
        if let Some(v) = self.spare.take() {
            return v;
        }
        // 1 - unit() lies in (0, 1]: the log is finite.
        let r = (-2.0 * (1.0 - self.unit()).ln()).sqrt();
        let phi = 2.0 * std::f64::consts::PI * self.unit();
        self.spare = Some(r * phi.sin());
        r * phi.cos()
    }
}
