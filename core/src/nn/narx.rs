//! Recurrent NARX network: a [`Mlp`] fed with tapped delay lines of the feature vector and of
//! its own past outputs, run at a fixed sample period `T = sample_period_s`:
//!
//! `y(k) = mlp([u(k), u(k-1), .., u(k-input_taps+1), y(k-1), .., y(k-output_taps)])`,
//!
//! where `u(k)` is the first `n_features` of the feature vector ([`super::network`]) at time
//! `kT`, taps laid out tap by tap (all features of `u(k)`, then of `u(k-1)`, ...), then the
//! fed-back outputs newest first; so `IN = n_features * input_taps + output_taps`.
//!
//! ## Steps of arbitrary length
//! A model step of `dt` seconds advances the network through every sample instant `kT` that
//! falls in the step, with the features at those instants interpolated linearly between the
//! step's two ends; the output between instants is the last network output (held). With
//! `dt = T` this is one network evaluation per step. A step spanning more than
//! [`NARX_MAX_PERIODS_PER_STEP`] periods simulates only the last that many (earlier ones are
//! skipped), which bounds the cost of a step. An instant less than
//! [`NARX_INSTANT_TOLERANCE`] periods after the step's end is taken at the end, so that steps
//! one period long up to rounding keep the instants on the grid in f32 and f64 alike.
//!
//! ## Steady state
//! [`Narx::settle`] fills the input taps with the constant features and runs the network closed
//! loop (starting from `output_offset`) until the output changes by less than 8 machine
//! epsilons (relative to 1 + |y|) or 1000 periods have passed.

use super::mlp::Mlp;
use super::network::{Features, RecurrentNet, N_FEATURES};
use crate::real::Real;
use crate::serial::Codec;

/// Most input taps a NARX may use.
pub const NARX_MAX_INPUT_TAPS: usize = 4;
/// Most fed-back output taps a NARX may use.
pub const NARX_MAX_OUTPUT_TAPS: usize = 4;
/// Sample instants up to this fraction of a period past a step's end are taken at the end.
pub const NARX_INSTANT_TOLERANCE: f64 = 1e-6;
/// Most network periods simulated in one model step.
pub const NARX_MAX_PERIODS_PER_STEP: usize = 10_000;

/// NARX parameters: the network and the shape of its delay lines.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Narx<F, const IN: usize, const H: usize> {
    /// The network; its input count is `n_features * input_taps + output_taps`.
    pub mlp: Mlp<F, IN, H, 1>,
    /// How many leading entries of the feature vector are inputs (<= N_FEATURES).
    pub n_features: usize,
    /// Taps of the features, including the current sample (1..=NARX_MAX_INPUT_TAPS).
    pub input_taps: usize,
    /// Taps of the fed-back output (0..=NARX_MAX_OUTPUT_TAPS).
    pub output_taps: usize,
    /// Sample period T (s), > 0.
    pub sample_period_s: F,
}

/// Delay lines and timing of a NARX (fixed size, `Copy`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NarxState<F> {
    /// Features at the last sample instants, newest first.
    pub u_hist: [Features<F>; NARX_MAX_INPUT_TAPS],
    /// Outputs at the last sample instants, newest first (`y_hist[0]` is the current output).
    pub y_hist: [F; NARX_MAX_OUTPUT_TAPS],
    /// Features at the end of the last model step.
    pub u_last: Features<F>,
    /// Time since the last sample instant (s), in [0, T).
    pub elapsed_s: F,
}

impl<F: Real> NarxState<F> {
    pub(crate) const REALS: usize =
        N_FEATURES * NARX_MAX_INPUT_TAPS + NARX_MAX_OUTPUT_TAPS + N_FEATURES + 1;

    pub(crate) fn codec<C: Codec<F>>(&mut self, c: &mut C) {
        for v in self.u_hist.iter_mut().flat_map(|r| r.iter_mut()) {
            c.real(v);
        }
        for v in self.y_hist.iter_mut().chain(self.u_last.iter_mut()) {
            c.real(v);
        }
        c.real(&mut self.elapsed_s);
    }
}

impl<F: Real, const IN: usize, const H: usize> Narx<F, IN, H> {
    /// One network period: shift in the features `u`, evaluate, shift in the output.
    #[inline]
    fn period(&self, st: &mut NarxState<F>, u: &Features<F>) -> (F, bool) {
        st.u_hist.rotate_right(1);
        if let Some(first) = st.u_hist.first_mut() {
            *first = *u;
        }
        let mut x = [F::ZERO; IN];
        {
            let mut slots = x.iter_mut();
            for tap in st.u_hist.iter().take(self.input_taps) {
                for &f in tap.iter().take(self.n_features) {
                    if let Some(s) = slots.next() {
                        *s = f;
                    }
                }
            }
            for &y in st.y_hist.iter().take(self.output_taps) {
                if let Some(s) = slots.next() {
                    *s = y;
                }
            }
        }
        let ([y], e) = self.mlp.forward(&x);
        st.y_hist.rotate_right(1);
        if let Some(first) = st.y_hist.first_mut() {
            *first = y;
        }
        (y, e)
    }

    /// The steady state at constant `features` (see the module documentation).
    pub fn settle(&self, st: &mut NarxState<F>, features: &Features<F>) -> (F, bool) {
        let y0 = self.mlp.output_offset[0];
        *st = NarxState {
            u_hist: [*features; NARX_MAX_INPUT_TAPS],
            y_hist: [y0; NARX_MAX_OUTPUT_TAPS],
            u_last: *features,
            elapsed_s: F::ZERO,
        };
        let tol = F::from_f64(8.0) * F::EPSILON;
        let mut extrapolated = false;
        let mut prev = y0;
        for _ in 0..1000 {
            let (y, e) = self.period(st, features);
            extrapolated |= e;
            let settled = (y - prev).abs() <= tol * (F::ONE + y.abs());
            prev = y;
            if settled {
                break;
            }
        }
        // The steady history is the settled output at every tap.
        st.y_hist = [prev; NARX_MAX_OUTPUT_TAPS];
        (prev, extrapolated)
    }

    /// Advances over `dt_s` to `features` (see the module documentation).
    pub fn advance(&self, st: &mut NarxState<F>, features: &Features<F>, dt_s: F) -> (F, bool) {
        let period = self.sample_period_s;
        let mut extrapolated = false;
        // Time from the step start to the first sample instant in the step.
        let mut t_first = (period - st.elapsed_s).max(F::ZERO);
        // An instant up to `tol` past the step's end belongs to this step (sampled at its end):
        // a step meant to be one period long but a few ulps short (time stamps differenced in
        // floating point) would otherwise move every later sample instant by almost a period,
        // differently in f32 and f64.
        let tol = period * F::from_f64(NARX_INSTANT_TOLERANCE);
        if t_first <= dt_s + tol {
            let extra = ((dt_s + tol - t_first) / period).floor();
            let max_extra = F::from_f64((NARX_MAX_PERIODS_PER_STEP - 1) as f64);
            let mut n_extra = extra;
            let within = extra <= max_extra;
            if !within {
                // Too many periods (or a NaN from an absurd ratio): only the last ones.
                t_first += (extra - max_extra).max(F::ZERO) * period;
                n_extra = max_extra;
            }
            let n = n_extra.to_f64() as usize + 1;
            let mut t_last = t_first;
            for j in 0..n {
                let t = t_first + F::from_f64(j as f64) * period;
                let w = (t / dt_s).clamp_to(F::ZERO, F::ONE);
                let mut u = st.u_last;
                for (ui, &fi) in u.iter_mut().zip(features.iter()) {
                    *ui += (fi - *ui) * w;
                }
                let (_, e) = self.period(st, &u);
                extrapolated |= e;
                t_last = t;
            }
            st.elapsed_s = (dt_s - t_last).clamp_to(F::ZERO, period);
        } else {
            st.elapsed_s += dt_s;
        }
        st.u_last = *features;
        (st.y_hist[0], extrapolated)
    }
}

impl<F: Real, const IN: usize, const H: usize> RecurrentNet<F> for Narx<F, IN, H> {
    fn settle(&self, st: &mut NarxState<F>, features: &Features<F>) -> (F, bool) {
        Narx::settle(self, st, features)
    }

    fn advance(&self, st: &mut NarxState<F>, features: &Features<F>, dt_s: F) -> (F, bool) {
        Narx::advance(self, st, features, dt_s)
    }

    fn is_valid(&self) -> bool {
        self.n_features <= N_FEATURES
            && (1..=NARX_MAX_INPUT_TAPS).contains(&self.input_taps)
            && self.output_taps <= NARX_MAX_OUTPUT_TAPS
            && IN == self.n_features * self.input_taps + self.output_taps
            && self.sample_period_s.is_finite()
            && self.sample_period_s > F::ZERO
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::default_model::CL_NARX_F64 as NET;

    fn feats(t: f64) -> Features<f64> {
        // alpha linear in time, alpha_dot_hat constant: features linear in time.
        let mut f = [0.0; N_FEATURES];
        f[0] = 0.3 + 0.8 * t;
        f[1] = 0.8 * 0.273 / 60.0;
        f
    }

    #[test]
    fn one_period_per_step_is_the_plain_recursion() {
        assert!(NET.is_valid());
        let mut st = NarxState::default();
        let (y0, _) = NET.settle(&mut st, &feats(0.0));
        let t = NET.sample_period_s;
        let (mut u_prev, mut y_prev) = (feats(0.0), y0);
        for k in 1..50 {
            let u = feats(k as f64 * t);
            let (y, _) = NET.advance(&mut st, &u, t);
            let x = [u[0], u[1], u_prev[0], u_prev[1], y_prev];
            assert_eq!(y, NET.mlp.forward(&x).0[0], "k {k}");
            (u_prev, y_prev) = (u, y);
        }
    }

    #[test]
    fn arbitrary_steps_sample_at_the_same_instants() {
        let t = NET.sample_period_s;
        let mut fine = NarxState::default();
        let mut coarse = NarxState::default();
        NET.settle(&mut fine, &feats(0.0));
        NET.settle(&mut coarse, &feats(0.0));
        // 0.5 T steps versus 3.5 T steps over 7 T: same sample instants, same inputs there.
        let mut y_fine = 0.0;
        for i in 1..=14 {
            y_fine = NET
                .advance(&mut fine, &feats(i as f64 * 0.5 * t), 0.5 * t)
                .0;
        }
        let mut y_coarse = 0.0;
        for i in 1..=2 {
            y_coarse = NET
                .advance(&mut coarse, &feats(i as f64 * 3.5 * t), 3.5 * t)
                .0;
        }
        assert!((y_fine - y_coarse).abs() < 1e-12, "{y_fine} {y_coarse}");
        assert!(fine.elapsed_s.abs() < 1e-15 && coarse.elapsed_s.abs() < 1e-15);
        // Between instants the output is held.
        let held = NET.advance(&mut fine, &feats(7.4 * t), 0.4 * t).0;
        assert_eq!(held, y_fine);
    }

    #[test]
    fn steady_state_is_kept_and_huge_steps_are_bounded() {
        let mut st = NarxState::default();
        let mut f = feats(0.0);
        f[1] = 0.0;
        let (y, _) = NET.settle(&mut st, &f);
        let (y2, _) = NET.advance(&mut st, &f, 0.1);
        assert!((y2 - y).abs() < 1e-12, "{y} {y2}");
        let (y3, _) = NET.advance(&mut st, &f, 1e12);
        assert!(y3.is_finite());
        let mut bad = NET;
        bad.output_taps = 2;
        assert!(!bad.is_valid());
        bad = NET;
        bad.sample_period_s = 0.0;
        assert!(!bad.is_valid());
    }
}
