//! Pure time delay: `y(t) = u(t - delay_s)`, with `u` taken as linear in time between the
//! samples it was given (so steps of any, varying, size work).
//!
//! History lives in a fixed-capacity ring of [`DELAY_CAPACITY`] samples, each stored with the
//! time since the sample before it (no absolute time, so f32 keeps its resolution however long
//! a run lasts). A new sample is committed to the ring only once it is at least
//! `spacing = delay_s / (DELAY_CAPACITY - 2)` after the last committed one; until then it is
//! kept as the newest point and replaced by the next. So the ring always spans more than
//! `delay_s` (capacity - 1 gaps of at least `spacing`), and:
//! - with steps of at least `spacing` every sample is kept and the delay is exact for input
//!   linear between samples: for a constant step `dt` that is every delay of up to
//!   `DELAY_CAPACITY - 2` = 46 steps (0.046 s at 1 kHz, 0.0575 s at 800 Hz), so a jump in the
//!   input (a static-hysteresis switch, a kink) comes out as the same jump `delay_s` later,
//!   not smeared;
//! - with shorter steps the history is decimated to knots at least `spacing` apart (error of
//!   order `spacing^2 u''/8`).
//!
//! (At exactly 46 steps the sample is kept when `delay_s / 46` does not round above `dt`; a
//! delay a hair longer than 46 steps is decimated to every other sample or so.)
//!
//! The initial (steady) state is a constant history. If a lookup nevertheless reaches past the
//! oldest sample (only possible for a state restored from a model with a shorter delay), the
//! oldest value is used and [`crate::status::Flags::DELAY_HISTORY_SHORT`] is raised.

use crate::real::Real;
use crate::serial::Codec;

/// Number of committed samples the ring holds: with a constant step, delays of up to
/// `DELAY_CAPACITY - 2` = 46 steps keep every sample (see the module doc); a 0.05 s delay is
/// exact up to 920 Hz, beyond that it is decimated.
pub const DELAY_CAPACITY: usize = 48;

/// Delay parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DelayParams<F> {
    /// The delay (s), finite and >= 0 (0 passes the input through).
    pub delay_s: F,
}

/// History of the delayed signal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DelayState<F> {
    /// Committed values; `values[head]` is the newest committed one.
    values: [F; DELAY_CAPACITY],
    /// `gaps[i]`: time from the sample before `i` to sample `i` (s).
    gaps: [F; DELAY_CAPACITY],
    /// Index of the newest committed sample.
    head: u32,
    /// The newest (not yet committed) value.
    latest: F,
    /// Time from the newest committed sample to `latest` (s).
    latest_age_s: F,
}

impl<F: Copy + Default> Default for DelayState<F> {
    fn default() -> Self {
        DelayState {
            values: [F::default(); DELAY_CAPACITY],
            gaps: [F::default(); DELAY_CAPACITY],
            head: 0,
            latest: F::default(),
            latest_age_s: F::default(),
        }
    }
}

impl<F: Real> DelayState<F> {
    pub(crate) const REALS: usize = 2 * DELAY_CAPACITY + 2;
    pub(crate) const WORDS: usize = 1;

    pub(crate) fn codec<C: Codec<F>>(&mut self, c: &mut C) {
        for v in self.values.iter_mut().chain(self.gaps.iter_mut()) {
            c.real(v);
        }
        c.word(&mut self.head);
        c.real(&mut self.latest);
        c.real(&mut self.latest_age_s);
    }

    /// True when the ring index is in range and the times are not negative.
    pub(crate) fn is_valid(&self) -> bool {
        (self.head as usize) < DELAY_CAPACITY
            && self.latest_age_s >= F::ZERO
            && self.gaps.iter().all(|g| *g >= F::ZERO)
    }
}

impl<F: Real> DelayParams<F> {
    /// True when the delay is finite and >= 0.
    pub fn is_valid(&self) -> bool {
        self.delay_s.is_finite() && self.delay_s >= F::ZERO
    }

    fn spacing(&self) -> F {
        self.delay_s / F::from_f64((DELAY_CAPACITY - 2) as f64)
    }

    /// A constant history at value `u`.
    pub fn initial(&self, u: F) -> DelayState<F> {
        DelayState {
            values: [u; DELAY_CAPACITY],
            gaps: [self.spacing(); DELAY_CAPACITY],
            head: 0,
            latest: u,
            latest_age_s: F::ZERO,
        }
    }

    /// Appends sample `u` taken `dt_s` after the previous one and returns `(u(t - delay),
    /// history_short)`.
    pub fn step(&self, st: &mut DelayState<F>, u: F, dt_s: F) -> (F, bool) {
        let age = st.latest_age_s + dt_s;
        if age >= self.spacing() {
            let next = (st.head as usize + 1) % DELAY_CAPACITY;
            if let (Some(v), Some(g)) = (st.values.get_mut(next), st.gaps.get_mut(next)) {
                *v = u;
                *g = age;
            }
            st.head = next as u32;
            st.latest_age_s = F::ZERO;
        } else {
            st.latest_age_s = age;
        }
        st.latest = u;
        self.lookup(st)
    }

    /// `u(t - delay)` from the history, and whether it reached past the oldest sample.
    fn lookup(&self, st: &DelayState<F>) -> (F, bool) {
        let d = self.delay_s;
        // Segment from the latest point back to the newest committed sample.
        let mut newer_v = st.latest;
        let mut newer_age = F::ZERO;
        let mut idx = st.head as usize;
        let mut gap = st.latest_age_s;
        for _ in 0..DELAY_CAPACITY {
            let older_age = newer_age + gap;
            let older_v = st.values.get(idx).copied().unwrap_or(newer_v);
            if older_age >= d {
                if gap > F::ZERO {
                    let w = (d - newer_age) / gap; // 0 at the newer end, 1 at the older
                    return (newer_v + (older_v - newer_v) * w, false);
                }
                return (newer_v, false);
            }
            newer_v = older_v;
            newer_age = older_age;
            gap = st.gaps.get(idx).copied().unwrap_or(F::ZERO);
            idx = (idx + DELAY_CAPACITY - 1) % DELAY_CAPACITY;
        }
        // Past the oldest committed sample.
        (newer_v, true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn delays_a_piecewise_linear_signal_exactly() {
        let p = DelayParams { delay_s: 0.05 };
        let u = |t: f64| {
            if t < 0.0 {
                0.3
            } else {
                0.3 + 2.0 * t - 5.0 * t * t
            }
        };
        let mut st = p.initial(u(0.0));
        // Steps longer than the spacing (0.05/46): every sample kept; the delayed signal is the
        // linear interpolant of the samples, which we rebuild independently.
        let mut times = std::vec![0.0];
        let mut t = 0.0;
        for i in 0..200 {
            let dt = [0.004, 0.0051, 0.0067][i % 3];
            t += dt;
            times.push(t);
            let (y, short) = p.step(&mut st, u(t), dt);
            assert!(!short);
            let target = t - 0.05;
            let expect = if target <= 0.0 {
                0.3
            } else {
                let k = times.iter().rposition(|&s| s <= target).unwrap();
                let (t0, t1) = (times[k], times[k + 1]);
                u(t0) + (u(t1) - u(t0)) * (target - t0) / (t1 - t0)
            };
            assert!((y - expect).abs() < 1e-13, "t {t}: {y} vs {expect}");
        }
    }

    #[test]
    fn a_step_delayed_by_up_to_capacity_minus_2_steps_stays_a_step() {
        // A unit step (a discontinuity, as from a static-hysteresis switch upstream) at sample
        // JUMP, constant dt = 2^-10 s (~1 kHz, so the times and delays below are exact in f64).
        // Delayed by n steps it must come out on the sample grid as the same step n samples
        // later: no decimation for delays up to DELAY_CAPACITY - 2 steps. For a fractional
        // delay, the one sample whose t - delay straddles the jump is the linear blend of the
        // two samples either side (the input is linear between samples) and every other
        // sample is exact.
        const JUMP: usize = 100;
        let dt = 1.0 / 1024.0;
        let u = |k: usize| if k >= JUMP { 1.0 } else { 0.0 };
        let max_steps = (DELAY_CAPACITY - 2) as f64;
        for steps in [40.0, 40.25, 40.5, 45.75, max_steps] {
            let p = DelayParams {
                delay_s: steps * dt,
            };
            let whole = libm::floor(steps) as usize;
            let frac = steps - whole as f64;
            let mut st = p.initial(u(0));
            for k in 1..=JUMP + 100 {
                let (y, short) = p.step(&mut st, u(k), dt);
                assert!(!short);
                // t - delay = (k - steps) dt: sample k - whole itself for a whole delay, else
                // between samples k - whole - 1 and k - whole, which differ only across the
                // jump (before the first sample the history is the constant initial value).
                let expect = if frac != 0.0 && k == JUMP + whole {
                    1.0 - frac // 0 at sample JUMP - 1, 1 at sample JUMP
                } else {
                    u(k.saturating_sub(whole))
                };
                assert_eq!(y, expect, "delay {steps} steps, sample {k}");
            }
        }
    }

    #[test]
    fn short_steps_are_decimated_but_stay_close() {
        let p = DelayParams { delay_s: 0.1 };
        let u = |t: f64| libm::sin(20.0 * t);
        let mut st = p.initial(0.0);
        let dt = 1e-4; // 21.7 samples per spacing
        let mut worst: f64 = 0.0;
        for i in 1..=5000 {
            let t = i as f64 * dt;
            let (y, short) = p.step(&mut st, u(t), dt);
            assert!(!short);
            if t > 0.1 {
                worst = worst.max((y - u(t - 0.1)).abs());
            }
        }
        // spacing 2.17 ms (knots up to 2.28 ms apart), u'' <= 400: interpolation error
        // <= 400 * 2.28e-3^2 / 8 ~ 2.6e-4.
        assert!(worst < 2.6e-4, "{worst}");
    }

    #[test]
    fn zero_delay_passes_through_and_short_history_is_flagged() {
        let p = DelayParams { delay_s: 0.0 };
        let mut st = p.initial(1.0);
        assert_eq!(p.step(&mut st, 2.5, 0.01), (2.5, false));
        // A state of a 0.01 s delay asked for 1 s: oldest value, flagged.
        let short = DelayParams { delay_s: 0.01 };
        let mut st = short.initial(1.0);
        short.step(&mut st, 2.0, 0.001);
        let long = DelayParams { delay_s: 1.0 };
        let (v, flagged) = long.lookup(&st);
        assert!(flagged && v == 1.0);
    }
}
