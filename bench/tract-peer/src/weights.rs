//! The network both engines evaluate, as plain row-major arrays.

/// Weights and scaling of a one-hidden-layer network (tanh hidden layer, linear output):
/// `y = (W2 tanh(W1 ((x - x_offset) * x_scale) + b1) + b2) * y_scale + y_offset`.
#[derive(Clone, Debug)]
pub struct Weights {
    /// Subtracted from each input.
    pub x_offset: Vec<f32>,
    /// Multiplies each centred input.
    pub x_scale: Vec<f32>,
    /// Hidden-layer weights, `[hidden][in]` row-major.
    pub w1: Vec<f32>,
    /// Hidden-layer biases.
    pub b1: Vec<f32>,
    /// Output weights, `[out][hidden]` row-major.
    pub w2: Vec<f32>,
    /// Output biases.
    pub b2: Vec<f32>,
    /// Multiplies each raw output.
    pub y_scale: Vec<f32>,
    /// Added to each scaled output.
    pub y_offset: Vec<f32>,
}

impl Weights {
    /// The arrays of a core network (row-major, as the core stores them).
    pub fn from_mlp<const IN: usize, const H: usize, const OUT: usize>(
        m: &hialpha_core::nn::mlp::Mlp<f32, IN, H, OUT>,
    ) -> Self {
        Weights {
            x_offset: m.input_offset.to_vec(),
            x_scale: m.input_scale.to_vec(),
            w1: m.w1.iter().flatten().copied().collect(),
            b1: m.b1.to_vec(),
            w2: m.w2.iter().flatten().copied().collect(),
            b2: m.b2.to_vec(),
            y_scale: m.output_scale.to_vec(),
            y_offset: m.output_offset.to_vec(),
        }
    }
}
