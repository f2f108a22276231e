//! The two networks the sequence runs, with documented deterministic weights (the shipped
//! default model set has no network yet): an MLP 4-16-1 and a NARX with 2 features x 2 taps +
//! 2 fed-back outputs, 6-8-1. Both are `static`, computed by the compiler from the generator
//! below, as a generated `model.rs` would hold them; the tract peer benchmark (bench/tract-peer)
//! evaluates the same [`MLP_4_16_1`].
//!
//! Weights: xorshift32 (Marsaglia 2003: `x ^= x << 13; x ^= x >> 17; x ^= x << 5`) from seed
//! [`SEED`]; each draw `u = (x >> 8) * 2^-23 - 1` is uniform on [-1, 1) and exact in f32. Hidden
//! weights are `u / sqrt(IN)`, hidden biases `0.1 u`, output weights `u / sqrt(H)`, output bias
//! `0.1 u` (Glorot-like ranges, so the hidden units neither saturate nor stay linear); the
//! draws fill w1 row by row, then b1, w2, b2. Input scaling maps the motion's feature ranges
//! (alpha -0.07..0.6 rad, reduced rates +-0.012) to about [-1, 1]; the output is scaled like a
//! lift coefficient (`y = 0.5 + 1.2 * raw`).

use hialpha_core::nn::mlp::Mlp;
use hialpha_core::nn::narx::Narx;

/// Seed of the weight generator.
pub const SEED: u32 = 0x2545_f491;

/// Sample period of the NARX (s): two sequence steps, so that steps between network sample
/// instants (output held) run too.
pub const NARX_PERIOD_S: f32 = 0.004;

const fn xorshift32(mut x: u32) -> u32 {
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    x
}

/// Draw `n` of the generator started at `seed`, mapped to [-1, 1).
const fn draw(seed: u32, n: u32) -> f32 {
    let mut x = seed;
    let mut i = 0;
    while i <= n {
        x = xorshift32(x);
        i += 1;
    }
    (x >> 8) as f32 * (1.0 / 8_388_608.0) - 1.0
}

/// Inverse square roots of the fan-ins used (exact or nearest f32).
const fn inv_sqrt(n: usize) -> f32 {
    match n {
        4 => 0.5,
        6 => 0.408_248_3,
        8 => 0.353_553_38,
        16 => 0.25,
        _ => 1.0 / n as f32,
    }
}

/// A network with generated weights and the given input scaling.
const fn generated<const IN: usize, const H: usize>(
    seed: u32,
    input_offset: [f32; IN],
    input_scale: [f32; IN],
) -> Mlp<f32, IN, H, 1> {
    let mut w1 = [[0.0; IN]; H];
    let mut b1 = [0.0; H];
    let mut w2 = [[0.0; H]; 1];
    let mut n = 0;
    let mut j = 0;
    while j < H {
        let mut i = 0;
        while i < IN {
            w1[j][i] = draw(seed, n) * inv_sqrt(IN);
            n += 1;
            i += 1;
        }
        j += 1;
    }
    j = 0;
    while j < H {
        b1[j] = 0.1 * draw(seed, n);
        n += 1;
        j += 1;
    }
    j = 0;
    while j < H {
        w2[0][j] = draw(seed, n) * inv_sqrt(H);
        n += 1;
        j += 1;
    }
    let b2 = [0.1 * draw(seed, n)];
    Mlp {
        input_offset,
        input_scale,
        w1,
        b1,
        w2,
        b2,
        output_scale: [1.2],
        output_offset: [0.5],
    }
}

/// Feed-forward network on [alpha_rad, alpha_dot_hat, q_hat, canard_rad].
pub static MLP_4_16_1: Mlp<f32, 4, 16, 1> =
    generated(SEED, [0.26, 0.0, 0.0, 0.0], [3.0, 80.0, 80.0, 20.0]);

/// NARX on [alpha_rad, alpha_dot_hat] at the current and the previous sample instant, and
/// its own last two outputs (scaled around the output offset).
pub static NARX_6_8: Narx<f32, 6, 8> = Narx {
    mlp: generated(
        xorshift32(SEED),
        [0.26, 0.0, 0.26, 0.0, 0.5, 0.5],
        [3.0, 80.0, 3.0, 80.0, 0.8, 0.8],
    ),
    n_features: 2,
    input_taps: 2,
    output_taps: 2,
    sample_period_s: NARX_PERIOD_S,
};
