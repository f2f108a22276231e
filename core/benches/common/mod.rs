//! Inputs shared by the core benchmarks: 1024 samples of a large-amplitude oscillation through
//! stall (alpha = 30 +- 20 deg at 0.8 Hz, 30 m/s, 5 ms apart), so branches and table intervals
//! vary as in use, and the models under test.
#![allow(dead_code)]

use hialpha_core::aero::{AeroInput, AeroModelSet, ModelKind};
use hialpha_core::flow::FlowSample;
use hialpha_core::model::CoefficientModel;
use hialpha_core::nn::mlp::Mlp;
use hialpha_core::nn::network::N_FEATURES;
use hialpha_core::Real;

pub const N: usize = 1024;
/// The default NARX period, so a NARX step is one network period.
pub const DT_S: f64 = 0.005;
pub const C_M: f64 = 0.273;

pub fn samples<F: Real>() -> Vec<FlowSample<F>> {
    (0..N)
        .map(|k| {
            let t = k as f64 * DT_S;
            let w = 2.0 * core::f64::consts::PI * 0.8;
            let a = (30.0 + 20.0 * (w * t).sin()).to_radians();
            let ad = (20.0 * w * (w * t).cos()).to_radians();
            FlowSample::pitch(F::from_f64(a), F::from_f64(ad), F::from_f64(30.0))
        })
        .collect()
}

pub fn inputs<F: Real>() -> Vec<AeroInput<F>> {
    samples::<F>()
        .iter()
        .map(|x| AeroInput {
            alpha_rad: x.alpha_rad,
            q_rad_s: x.q_rad_s,
            airspeed_m_s: x.airspeed_m_s,
            canard_rad: F::ZERO,
        })
        .collect()
}

pub fn features<F: Real>() -> Vec<[F; N_FEATURES]> {
    samples::<F>()
        .iter()
        .map(|x| {
            let mut f = [F::ZERO; N_FEATURES];
            f[0] = x.alpha_rad;
            f[1] = x.alpha_dot_rad_s * F::from_f64(C_M / 60.0);
            f
        })
        .collect()
}

/// The cl model of `kind` in a set.
pub fn cl_model<F: Real>(
    set: &'static AeroModelSet<'static, F>,
    kind: ModelKind,
) -> CoefficientModel<'static, F> {
    set.get(kind)
        .and_then(|s| s.cl)
        .expect("default set has every kind")
}

/// The coefficient kinds benchmarked, with their labels.
pub const KINDS: [(ModelKind, &str); 5] = [
    (ModelKind::QuasiSteady, "quasi_steady"),
    (ModelKind::StateSpace, "separation_lag"),
    (ModelKind::Onera, "onera"),
    (ModelKind::FeedForward, "ff_3_16_1"),
    (ModelKind::Recurrent, "narx_5_16_1"),
];

/// A 4-16-1 network with fixed, smooth weights (the speed does not depend on their values).
pub fn mlp_4_16_1<F: Real>() -> Mlp<F, 4, 16, 1> {
    let f = F::from_f64;
    Mlp {
        input_offset: [f(0.5), f(0.0), f(0.0), f(0.0)],
        input_scale: [f(2.0), f(50.0), f(50.0), f(3.0)],
        w1: core::array::from_fn(|j| {
            core::array::from_fn(|i| f(((j * 4 + i) as f64 * 0.37).sin()))
        }),
        b1: core::array::from_fn(|j| f((j as f64 * 0.91).cos() * 0.5)),
        w2: [core::array::from_fn(|j| f((j as f64 * 1.3).sin() * 0.4))],
        b2: [f(0.1)],
        output_scale: [f(1.2)],
        output_offset: [f(0.3)],
    }
}

pub fn mlp_inputs<F: Real>() -> Vec<[F; 4]> {
    samples::<F>()
        .iter()
        .map(|s| {
            [
                s.alpha_rad,
                s.alpha_dot_rad_s * F::from_f64(0.0045),
                F::ZERO,
                F::ZERO,
            ]
        })
        .collect()
}
