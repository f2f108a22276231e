//! Fixed-size multilayer perceptron with one hidden layer:
//!
//! `s_i = (x_i - input_offset_i) * input_scale_i`,
//! `h_j = tanh_approx(b1_j + sum_i w1[j][i] s_i)`,
//! `y_k = (b2_k + sum_j w2[k][j] h_j) * output_scale_k + output_offset_k`.
//!
//! The trainer chooses the input scaling so that the training data map into [-1, 1]; an input
//! whose scaled value lies outside that band is reported as extrapolated
//! ([`crate::status::Flags::NETWORK_EXTRAPOLATED`]), and scaled inputs are limited to
//! +-[`SCALED_INPUT_LIMIT`] so that no finite input can overflow a sum. All fields are public arrays so that
//! generated `model.rs` files can write a network as a `static` struct literal.

use super::activation::tanh_approx;
use super::network::{Features, FeedForwardNet, N_FEATURES};
use crate::real::Real;

/// Scaled inputs are limited to `[-SCALED_INPUT_LIMIT, SCALED_INPUT_LIMIT]` (the training range
/// is [-1, 1]): this keeps every sum finite for any finite input, in f32 too.
pub const SCALED_INPUT_LIMIT: f64 = 1e6;

/// An `IN`-`H`-`OUT` network with `tanh_approx` hidden units and linear outputs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mlp<F, const IN: usize, const H: usize, const OUT: usize> {
    /// Subtracted from each input before scaling.
    pub input_offset: [F; IN],
    /// Multiplies each offset input.
    pub input_scale: [F; IN],
    /// Hidden weights, `w1[j][i]` from scaled input i to hidden unit j.
    pub w1: [[F; IN]; H],
    /// Hidden biases.
    pub b1: [F; H],
    /// Output weights, `w2[k][j]` from hidden unit j to output k.
    pub w2: [[F; H]; OUT],
    /// Output biases (in scaled units).
    pub b2: [F; OUT],
    /// Multiplies each raw output.
    pub output_scale: [F; OUT],
    /// Added to each scaled output.
    pub output_offset: [F; OUT],
}

impl<F: Real, const IN: usize, const H: usize, const OUT: usize> Mlp<F, IN, H, OUT> {
    /// Evaluates the network; the bool is true when an input was outside its training range.
    #[inline]
    pub fn forward(&self, x: &[F; IN]) -> ([F; OUT], bool) {
        let mut s = [F::ZERO; IN];
        let mut extrapolated = false;
        let limit = F::from_f64(SCALED_INPUT_LIMIT);
        for (((si, &xi), &o), &k) in s
            .iter_mut()
            .zip(x.iter())
            .zip(self.input_offset.iter())
            .zip(self.input_scale.iter())
        {
            let v = (xi - o) * k;
            extrapolated |= v.abs() > F::ONE;
            // Limited far outside any training range, so that no sum below can overflow to
            // infinity (and then NaN) however large a finite input is.
            *si = v.min(limit).max(-limit);
        }
        let mut h = [F::ZERO; H];
        for ((hj, row), &b) in h.iter_mut().zip(self.w1.iter()).zip(self.b1.iter()) {
            let mut acc = b;
            for (&w, &si) in row.iter().zip(s.iter()) {
                acc += w * si;
            }
            *hj = acc;
        }
        for hj in h.iter_mut() {
            *hj = tanh_approx(*hj);
        }
        let mut y = [F::ZERO; OUT];
        for ((((yk, row), &b), &k), &o) in y
            .iter_mut()
            .zip(self.w2.iter())
            .zip(self.b2.iter())
            .zip(self.output_scale.iter())
            .zip(self.output_offset.iter())
        {
            let mut acc = b;
            for (&w, &hj) in row.iter().zip(h.iter()) {
                acc += w * hj;
            }
            *yk = acc * k + o;
        }
        (y, extrapolated)
    }
}

impl<F: Real, const IN: usize, const H: usize> FeedForwardNet<F> for Mlp<F, IN, H, 1> {
    #[inline]
    fn eval(&self, features: &Features<F>) -> (F, bool) {
        let mut x = [F::ZERO; IN];
        for (xi, &f) in x.iter_mut().zip(features.iter()) {
            *xi = f;
        }
        let ([y], e) = self.forward(&x);
        (y, e)
    }

    fn is_valid(&self) -> bool {
        IN <= N_FEATURES
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_a_hand_computation() {
        let m: Mlp<f64, 2, 2, 1> = Mlp {
            input_offset: [1.0, 0.0],
            input_scale: [0.5, 2.0],
            w1: [[1.0, -1.0], [0.5, 0.25]],
            b1: [0.1, -0.2],
            w2: [[2.0, -3.0]],
            b2: [0.5],
            output_scale: [10.0],
            output_offset: [-1.0],
        };
        let x = [2.0, 0.25];
        let s = [0.5, 0.5];
        let h0 = tanh_approx(0.1 + s[0] - s[1]);
        let h1 = tanh_approx(-0.2 + 0.5 * s[0] + 0.25 * s[1]);
        let expect = (0.5 + 2.0 * h0 - 3.0 * h1) * 10.0 - 1.0;
        let (y, e) = m.forward(&x);
        assert_eq!(y[0], expect);
        assert!(!e);
        assert!(m.forward(&[4.0, 0.0]).1, "scaled input 1.5 is extrapolated");
        let mut f = [0.0; N_FEATURES];
        f[0] = 2.0;
        f[1] = 0.25;
        f[2] = 99.0; // not an input of a 2-input network
        assert_eq!(m.eval(&f).0, expect);
        assert!(m.is_valid());
    }
}
