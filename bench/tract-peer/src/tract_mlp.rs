//! The MLP as a tract graph, built op by op from the same weights hialpha evaluates:
//! `y = (W2 tanh(W1 ((x - x_offset) * x_scale) + b1) + b2) * y_scale + y_offset`,
//! one row vector `x` of shape [1, IN] per evaluation. tract declutters and optimizes the graph
//! (`into_optimized`) before it is run, as an application using tract would.

use tract_core::internal::*;
use tract_core::ops::einsum::EinSum;
use tract_core::ops::math;

use crate::weights::Weights;

/// A runnable tract plan of the network and a state to run it in.
pub struct TractMlp {
    state: TypedSimpleState,
    inputs: usize,
}

fn row(v: &[f32]) -> TractResult<Tensor> {
    Tensor::from_shape(&[1, v.len()], v)
}

impl TractMlp {
    /// Builds and optimizes the graph.
    pub fn new(w: &Weights) -> TractResult<Self> {
        let (n_in, n_hidden, n_out) = (w.x_offset.len(), w.b1.len(), w.b2.len());
        let mut m = TypedModel::default();
        let x = m.add_source("x", f32::fact([1, n_in]))?;
        let x_off = m.add_const("x_offset", row(&w.x_offset)?)?;
        let x_scale = m.add_const("x_scale", row(&w.x_scale)?)?;
        // W1 is stored [hidden][in]; the einsum takes it as [in, hidden] ("k n").
        let mut w1t = vec![0f32; n_in * n_hidden];
        for h in 0..n_hidden {
            for i in 0..n_in {
                w1t[i * n_hidden + h] = w.w1[h * n_in + i];
            }
        }
        let w1 = m.add_const("w1", Tensor::from_shape(&[n_in, n_hidden], &w1t)?)?;
        let b1 = m.add_const("b1", row(&w.b1)?)?;
        let mut w2t = vec![0f32; n_hidden * n_out];
        for o in 0..n_out {
            for h in 0..n_hidden {
                w2t[h * n_out + o] = w.w2[o * n_hidden + h];
            }
        }
        let w2 = m.add_const("w2", Tensor::from_shape(&[n_hidden, n_out], &w2t)?)?;
        let b2 = m.add_const("b2", row(&w.b2)?)?;
        let y_scale = m.add_const("y_scale", row(&w.y_scale)?)?;
        let y_off = m.add_const("y_offset", row(&w.y_offset)?)?;

        let centred = m.wire_node("centre", math::sub(), &[x, x_off])?[0];
        let scaled = m.wire_node("scale", math::mul(), &[centred, x_scale])?[0];
        let mm = || {
            EinSum::new(
                "mk,kn->mn".parse().expect("valid einsum"),
                f32::datum_type(),
            )
        };
        let z1 = m.wire_node("mm1", mm(), &[scaled, w1])?[0];
        let z1 = m.wire_node("bias1", math::add(), &[z1, b1])?[0];
        let a1 = m.wire_node("tanh", math::tanh(), &[z1])?[0];
        let z2 = m.wire_node("mm2", mm(), &[a1, w2])?[0];
        let z2 = m.wire_node("bias2", math::add(), &[z2, b2])?[0];
        let y = m.wire_node("out_scale", math::mul(), &[z2, y_scale])?[0];
        let y = m.wire_node("out_offset", math::add(), &[y, y_off])?[0];
        m.select_output_outlets(&[y])?;
        let plan = m.into_optimized()?.into_runnable()?;
        Ok(TractMlp {
            state: plan.spawn()?,
            inputs: n_in,
        })
    }

    /// One evaluation: the first output for input `x` (a fresh input tensor each call, as a
    /// simulation step would hand one over).
    #[inline(never)]
    pub fn eval(&mut self, x: &[f32]) -> TractResult<f32> {
        let input = Tensor::from_shape(&[1, self.inputs], x)?;
        let out = self.state.run(tvec!(input.into_tvalue()))?;
        let view = out[0].to_plain_array_view::<f32>()?;
        view.iter().next().copied().context("empty tract output")
    }
}
