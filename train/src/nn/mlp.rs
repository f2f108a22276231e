//! The trainable (run-time sized) one-hidden-layer perceptron and its analytic Jacobian.
//!
//! Network (one output; the core's `Mlp<F, IN, H, 1>` evaluates the same formula):
//! ```text
//! s_i = (x_i - in_offset_i) * in_scale_i                 scaled input, i = 0..IN
//! a_h = b1_h + sum_i w1[h][i] s_i                        hidden pre-activation, h = 0..H
//! t_h = tanh_approx(a_h)                                 (the core's activation)
//! z   = b2 + sum_h w2[h] t_h                             scaled output
//! y   = z * out_gain + out_offset                        output, physical units
//! ```
//! Parameter vector theta (length N = H (IN + 2) + 1), in this order:
//! `w1` row-major (H rows of IN), `b1` (H), `w2` (H), `b2` (1).
//!
//! Jacobian row dy/dtheta of one sample (backpropagation of the single output):
//! dy/db2 = out_gain, dy/dw2_h = out_gain t_h, d_h = out_gain w2_h (1 - t_h^2),
//! dy/db1_h = d_h, dy/dw1_hi = d_h s_i. (1 - t^2 is the derivative of the exact tanh;
//! `tanh_approx` is within 6e-11 of it, so the Jacobian is accurate far beyond what LM needs.) The input sensitivity used by the recurrent training
//! is dy/dx_i = sum_h d_h w1[h][i] in_scale_i.

use hialpha_core::nn::activation::tanh_approx;
use hialpha_core::real::Real;
use serde::{Deserialize, Serialize};

use super::rng::SplitMix64;

/// Affine scaling of one input or output column: scaled = (raw - offset) * scale.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Scaling {
    /// Subtracted from the raw value (the column's mid-range).
    pub offset: f64,
    /// Multiplies (raw - offset): 2 / (max - min), so the training range maps to [-1, 1].
    pub scale: f64,
}

impl Scaling {
    /// The mid-range scaling of a column to [-1, 1]; a constant column gets scale 1 (it then
    /// carries no information and is merely shifted to 0).
    pub fn from_range(min: f64, max: f64) -> Self {
        let span = max - min;
        let scale = if span > 0.0 && span.is_finite() {
            2.0 / span
        } else {
            1.0
        };
        Scaling {
            offset: 0.5 * (min + max),
            scale,
        }
    }
}

/// Output scaling: y = z * gain + offset (z is the network's linear output).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OutputScaling {
    /// Added last: the target's mid-range.
    pub offset: f64,
    /// Multiplies z: half the target's range, so z in [-1, 1] spans the training range.
    pub gain: f64,
}

impl OutputScaling {
    /// Mid-range scaling from the target range; a constant target gets gain 1.
    pub fn from_range(min: f64, max: f64) -> Self {
        let span = max - min;
        let gain = if span > 0.0 && span.is_finite() {
            0.5 * span
        } else {
            1.0
        };
        OutputScaling {
            offset: 0.5 * (min + max),
            gain,
        }
    }
}

/// A one-hidden-layer tanh network with one linear output and its scalings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MlpWeights {
    /// Number of inputs IN.
    pub n_inputs: usize,
    /// Number of hidden tanh units H.
    pub n_hidden: usize,
    /// Input-to-hidden weights, row-major H x IN.
    pub w1: Vec<f64>,
    /// Hidden biases (H).
    pub b1: Vec<f64>,
    /// Hidden-to-output weights (H).
    pub w2: Vec<f64>,
    /// Output bias.
    pub b2: f64,
    /// Input scalings (IN).
    pub input_scaling: Vec<Scaling>,
    /// Output scaling: y = z * gain + offset.
    pub output_scaling: OutputScaling,
}

/// Number of parameters of a network with `n_inputs` inputs and `n_hidden` hidden units.
pub fn n_params(n_inputs: usize, n_hidden: usize) -> usize {
    n_hidden * (n_inputs + 2) + 1
}

impl MlpWeights {
    /// Nguyen-Widrow initialisation (Nguyen & Widrow 1990) from a seed: each hidden row of
    /// w1 drawn uniform in [-1, 1] then rescaled to norm 0.7 H^(1/IN); b1 uniform in
    /// [-0.7 H^(1/IN), +0.7 H^(1/IN)]; w2 and b2 uniform in [-0.5, 0.5]. Deterministic.
    pub fn nguyen_widrow(
        n_inputs: usize,
        n_hidden: usize,
        input_scaling: Vec<Scaling>,
        output_scaling: OutputScaling,
        seed: u64,
    ) -> Self {
        let mut rng = SplitMix64::new(seed);
        let beta = 0.7 * Real::powf(n_hidden as f64, 1.0 / n_inputs.max(1) as f64);
        let mut w1 = vec![0.0; n_hidden * n_inputs];
        let mut b1 = vec![0.0; n_hidden];
        for h in 0..n_hidden {
            let row = &mut w1[h * n_inputs..(h + 1) * n_inputs];
            let mut norm2 = 0.0;
            for w in row.iter_mut() {
                *w = rng.uniform(-1.0, 1.0);
                norm2 += *w * *w;
            }
            let norm = norm2.sqrt();
            if norm > 0.0 {
                for w in row.iter_mut() {
                    *w *= beta / norm;
                }
            }
            b1[h] = rng.uniform(-beta, beta);
        }
        let w2 = (0..n_hidden).map(|_| rng.uniform(-0.5, 0.5)).collect();
        let b2 = rng.uniform(-0.5, 0.5);
        MlpWeights {
            n_inputs,
            n_hidden,
            w1,
            b1,
            w2,
            b2,
            input_scaling,
            output_scaling,
        }
    }

    /// Number of parameters N.
    pub fn n_params(&self) -> usize {
        n_params(self.n_inputs, self.n_hidden)
    }

    /// The parameter vector theta (layout in the module doc).
    pub fn to_theta(&self) -> Vec<f64> {
        let mut t = Vec::with_capacity(self.n_params());
        t.extend_from_slice(&self.w1);
        t.extend_from_slice(&self.b1);
        t.extend_from_slice(&self.w2);
        t.push(self.b2);
        t
    }

    /// Overwrite the weights from a parameter vector (layout in the module doc).
    pub fn set_theta(&mut self, theta: &[f64]) {
        let (h, i) = (self.n_hidden, self.n_inputs);
        self.w1.copy_from_slice(&theta[..h * i]);
        self.b1.copy_from_slice(&theta[h * i..h * i + h]);
        self.w2.copy_from_slice(&theta[h * i + h..h * i + 2 * h]);
        self.b2 = theta[h * i + 2 * h];
    }

    /// Network output for one raw input vector `x` (length IN).
    pub fn predict(&self, x: &[f64]) -> f64 {
        let view = ThetaView::new(
            self.n_inputs,
            self.n_hidden,
            &self.w1,
            &self.b1,
            &self.w2,
            self.b2,
        );
        eval(&view, &self.input_scaling, self.output_scaling, x, None)
    }
}

/// Borrowed weights: either from an [`MlpWeights`] or from a flat theta.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ThetaView<'a> {
    pub n_in: usize,
    pub n_hidden: usize,
    pub w1: &'a [f64],
    pub b1: &'a [f64],
    pub w2: &'a [f64],
    pub b2: f64,
}

impl<'a> ThetaView<'a> {
    pub fn new(
        n_in: usize,
        n_hidden: usize,
        w1: &'a [f64],
        b1: &'a [f64],
        w2: &'a [f64],
        b2: f64,
    ) -> Self {
        ThetaView {
            n_in,
            n_hidden,
            w1,
            b1,
            w2,
            b2,
        }
    }

    pub fn from_theta(n_in: usize, n_hidden: usize, theta: &'a [f64]) -> Self {
        let (h, i) = (n_hidden, n_in);
        ThetaView {
            n_in,
            n_hidden,
            w1: &theta[..h * i],
            b1: &theta[h * i..h * i + h],
            w2: &theta[h * i + h..h * i + 2 * h],
            b2: theta[h * i + 2 * h],
        }
    }
}

/// The hidden-layer activation: the core's `tanh_approx` (a rational approximation within
/// 6e-11 of tanh; `hialpha_core::nn::activation`). Training and prediction use exactly the
/// function the core evaluates, so trained weights behave in the core as they did here.
#[inline(always)]
pub fn activation(x: f64) -> f64 {
    tanh_approx(x)
}

/// [`activation`] of every element, in place. With AVX available the same loop is compiled
/// for 256-bit vectors: only the vector width changes, not the per-element operations
/// (no fused multiply-add, no reassociation), so the bits are those of the scalar function.
pub fn activation_in_place(v: &mut [f64]) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: the CPU supports AVX (checked just above).
            unsafe { activation_avx(v) };
            return;
        }
    }
    for x in v.iter_mut() {
        *x = tanh_approx(*x);
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn activation_avx(v: &mut [f64]) {
    for x in v.iter_mut() {
        *x = tanh_approx(*x);
    }
}

/// Forward pass. When `hidden` is given it receives t_h (length H) for the Jacobian.
/// The summation order (bias first, then inputs in order; output bias first, then hidden
/// units in order) is the one the core uses.
#[inline]
pub(crate) fn eval(
    v: &ThetaView<'_>,
    input_scaling: &[Scaling],
    output_scaling: OutputScaling,
    x: &[f64],
    hidden: Option<&mut [f64]>,
) -> f64 {
    const STACK: usize = 64;
    let (n_in, n_h) = (v.n_in, v.n_hidden);
    if n_in > STACK || n_h > STACK {
        let mut s = vec![0.0; n_in];
        let mut t = vec![0.0; n_h];
        return eval_into(v, input_scaling, output_scaling, x, &mut s, &mut t, hidden);
    }
    let mut s = [0.0f64; STACK];
    let mut t = [0.0f64; STACK];
    eval_into(
        v,
        input_scaling,
        output_scaling,
        x,
        &mut s[..n_in],
        &mut t[..n_h],
        hidden,
    )
}

/// Reusable buffers of a forward pass (scaled inputs s, hidden activations t).
#[derive(Debug, Clone)]
pub(crate) struct Scratch {
    pub s: Vec<f64>,
    pub t: Vec<f64>,
}

impl Scratch {
    pub fn new(n_in: usize, n_hidden: usize) -> Self {
        Scratch {
            s: vec![0.0; n_in],
            t: vec![0.0; n_hidden],
        }
    }
}

/// Forward pass into `sc` (afterwards `sc.t` holds the hidden activations).
#[inline]
pub(crate) fn eval_scratch(
    v: &ThetaView<'_>,
    input_scaling: &[Scaling],
    output_scaling: OutputScaling,
    x: &[f64],
    sc: &mut Scratch,
) -> f64 {
    eval_into(
        v,
        input_scaling,
        output_scaling,
        x,
        &mut sc.s,
        &mut sc.t,
        None,
    )
}

#[inline(always)]
fn eval_into(
    v: &ThetaView<'_>,
    input_scaling: &[Scaling],
    output_scaling: OutputScaling,
    x: &[f64],
    s: &mut [f64],
    t: &mut [f64],
    hidden: Option<&mut [f64]>,
) -> f64 {
    let n_in = v.n_in;
    for i in 0..n_in {
        s[i] = (x[i] - input_scaling[i].offset) * input_scaling[i].scale;
    }
    for (h, th) in t.iter_mut().enumerate() {
        let row = &v.w1[h * n_in..(h + 1) * n_in];
        let mut a = v.b1[h];
        for i in 0..n_in {
            a += row[i] * s[i];
        }
        *th = a;
    }
    activation_in_place(t);
    let mut z = v.b2;
    for (w, th) in v.w2.iter().zip(t.iter()) {
        z += *w * *th;
    }
    if let Some(hb) = hidden {
        hb.copy_from_slice(t);
    }
    z * output_scaling.gain + output_scaling.offset
}

/// Jacobian row dy/dtheta for one sample, given the hidden activations `t` of the forward
/// pass. Writes N entries into `row` (layout in the module doc). When `dydx` is given it
/// receives dy/dx_i for the raw inputs (length IN).
#[inline]
pub(crate) fn jacobian_row(
    v: &ThetaView<'_>,
    input_scaling: &[Scaling],
    output_scaling: OutputScaling,
    x: &[f64],
    t: &[f64],
    row: &mut [f64],
    dydx: Option<&mut [f64]>,
) {
    let (n_in, n_h) = (v.n_in, v.n_hidden);
    let out_gain = output_scaling.gain;
    let (rw1, rest) = row.split_at_mut(n_h * n_in);
    let (rb1, rest) = rest.split_at_mut(n_h);
    let (rw2, rb2) = rest.split_at_mut(n_h);
    for h in 0..n_h {
        let d = out_gain * v.w2[h] * (1.0 - t[h] * t[h]);
        rb1[h] = d;
        rw2[h] = out_gain * t[h];
        let r = &mut rw1[h * n_in..(h + 1) * n_in];
        for i in 0..n_in {
            r[i] = d * ((x[i] - input_scaling[i].offset) * input_scaling[i].scale);
        }
    }
    rb2[0] = out_gain;
    if let Some(dx) = dydx {
        for (i, dxi) in dx.iter_mut().enumerate().take(n_in) {
            let mut s = 0.0;
            for (h, d) in rb1.iter().enumerate() {
                s += d * v.w1[h * n_in + i];
            }
            *dxi = s * input_scaling[i].scale;
        }
    }
}

/// Public diagnostic: the analytic Jacobian row dy/dtheta of `weights` at raw input `x`
/// (layout in the module doc), for checks against finite differences.
pub fn analytic_jacobian_row(weights: &MlpWeights, x: &[f64]) -> Vec<f64> {
    let v = ThetaView::new(
        weights.n_inputs,
        weights.n_hidden,
        &weights.w1,
        &weights.b1,
        &weights.w2,
        weights.b2,
    );
    let mut t = vec![0.0; weights.n_hidden];
    eval(
        &v,
        &weights.input_scaling,
        weights.output_scaling,
        x,
        Some(&mut t),
    );
    let mut row = vec![0.0; weights.n_params()];
    jacobian_row(
        &v,
        &weights.input_scaling,
        weights.output_scaling,
        x,
        &t,
        &mut row,
        None,
    );
    row
}
