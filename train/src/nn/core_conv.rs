//! Conversion of trained networks into the core's const-generic structs
//! (`hialpha_core::nn::mlp::Mlp`, `hialpha_core::nn::narx::Narx`). The fields map one to one
//! (the formula, summation order and tanh are the same), so a converted network gives the
//! same bits as [`super::MlpWeights::predict`].

use hialpha_core::nn::mlp::Mlp;
use hialpha_core::nn::narx::{Narx, NARX_MAX_INPUT_TAPS, NARX_MAX_OUTPUT_TAPS};

use super::mlp::MlpWeights;
use super::narx::TrainedNarx;
use super::{NnError, TrainedMlp};

impl MlpWeights {
    /// The core's `Mlp<f64, IN, H, 1>` with these weights; errors when the sizes differ.
    pub fn to_core_mlp<const IN: usize, const H: usize>(
        &self,
    ) -> Result<Mlp<f64, IN, H, 1>, NnError> {
        if self.n_inputs != IN || self.n_hidden != H {
            return Err(NnError::Dimension(format!(
                "network is {}-{}-1, requested Mlp<f64, {IN}, {H}, 1>",
                self.n_inputs, self.n_hidden
            )));
        }
        Ok(Mlp {
            input_offset: core::array::from_fn(|i| self.input_scaling[i].offset),
            input_scale: core::array::from_fn(|i| self.input_scaling[i].scale),
            w1: core::array::from_fn(|h| core::array::from_fn(|i| self.w1[h * IN + i])),
            b1: core::array::from_fn(|h| self.b1[h]),
            w2: [core::array::from_fn(|h| self.w2[h])],
            b2: [self.b2],
            output_scale: [self.output_scaling.gain],
            output_offset: [self.output_scaling.offset],
        })
    }
}

impl TrainedMlp {
    /// See [`MlpWeights::to_core_mlp`].
    pub fn to_core_mlp<const IN: usize, const H: usize>(
        &self,
    ) -> Result<Mlp<f64, IN, H, 1>, NnError> {
        self.weights.to_core_mlp::<IN, H>()
    }
}

impl TrainedNarx {
    /// The core's `Narx<f64, IN, H>` (IN = n_features input_taps + output_taps); errors when
    /// the sizes differ or the delay lines exceed the core's capacity.
    pub fn to_core_narx<const IN: usize, const H: usize>(
        &self,
    ) -> Result<Narx<f64, IN, H>, NnError> {
        let s = &self.spec;
        if s.input_taps > NARX_MAX_INPUT_TAPS || s.output_taps > NARX_MAX_OUTPUT_TAPS {
            return Err(NnError::Dimension(format!(
                "NARX taps {}/{} exceed the core's {NARX_MAX_INPUT_TAPS}/{NARX_MAX_OUTPUT_TAPS}",
                s.input_taps, s.output_taps
            )));
        }
        Ok(Narx {
            mlp: self.weights.to_core_mlp::<IN, H>()?,
            n_features: s.n_features,
            input_taps: s.input_taps,
            output_taps: s.output_taps,
            sample_period_s: s.sample_period_s,
        })
    }
}
