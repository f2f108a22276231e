//! ns per step of every core model, f64 and f32 (criterion):
//! `cargo bench -p hialpha-core --bench core_models`. On a loaded machine see also
//! `--bench core_min_batch` (minimum over short batches).

mod common;

use common::*;
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use hialpha_core::aero::{AeroModel, AeroModelSet, ModelKind};
use hialpha_core::default_model::{aero_set_f32, aero_set_f64, CL_NARX_F32, CL_NARX_F64};
use hialpha_core::model::CoefficientModel;
use hialpha_core::nn::activation::tanh_approx;
use hialpha_core::nn::narx::{Narx, NarxState};
use hialpha_core::Real;

fn bench_coefficient<F: Real>(c: &mut Criterion, name: &str, m: CoefficientModel<'static, F>) {
    let s = samples::<F>();
    let (cm, dt) = (F::from_f64(C_M), F::from_f64(DT_S));
    let mut st = m.initial_state(&s[0], cm).unwrap();
    let mut k = 0usize;
    c.bench_function(name, |b| {
        b.iter(|| {
            k = (k + 1) % N;
            black_box(m.step(&mut st, black_box(&s[k]), cm, dt).unwrap())
        })
    });
}

fn bench_aero<F: Real>(
    c: &mut Criterion,
    name: &str,
    set: &'static AeroModelSet<'static, F>,
    kind: ModelKind,
) {
    let inputs = inputs::<F>();
    let mut m = AeroModel::new(set, kind).unwrap();
    m.reset(&inputs[0]).unwrap();
    let dt = F::from_f64(DT_S);
    let mut k = 0usize;
    c.bench_function(name, |b| {
        b.iter(|| {
            k = (k + 1) % N;
            black_box(m.step(black_box(&inputs[k]), dt).unwrap())
        })
    });
}

fn bench_mlp<F: Real>(c: &mut Criterion, name: &str) {
    let m = mlp_4_16_1::<F>();
    let xs = mlp_inputs::<F>();
    let mut k = 0usize;
    c.bench_function(name, |b| {
        b.iter(|| {
            k = (k + 1) % N;
            black_box(m.forward(black_box(&xs[k])))
        })
    });
}

fn bench_narx<F: Real>(c: &mut Criterion, name: &str, net: &Narx<F, 5, 16>) {
    let feats = features::<F>();
    let mut st = NarxState::default();
    net.settle(&mut st, &feats[0]);
    let dt = net.sample_period_s;
    let mut k = 0usize;
    c.bench_function(name, |b| {
        b.iter(|| {
            k = (k + 1) % N;
            black_box(net.advance(&mut st, black_box(&feats[k]), dt))
        })
    });
}

fn coefficient_models(c: &mut Criterion) {
    for (kind, label) in KINDS {
        bench_coefficient(
            c,
            &format!("coefficient/{label}/f64"),
            cl_model(aero_set_f64(), kind),
        );
        bench_coefficient(
            c,
            &format!("coefficient/{label}/f32"),
            cl_model(aero_set_f32(), kind),
        );
    }
}

fn networks(c: &mut Criterion) {
    bench_mlp::<f64>(c, "mlp_4_16_1/forward/f64");
    bench_mlp::<f32>(c, "mlp_4_16_1/forward/f32");
    bench_narx(c, "narx_5_16_1/advance_one_period/f64", &CL_NARX_F64);
    bench_narx(c, "narx_5_16_1/advance_one_period/f32", &CL_NARX_F32);
    let xs: Vec<f64> = (0..N).map(|i| -4.0 + 8.0 * i as f64 / N as f64).collect();
    let mut k = 0usize;
    c.bench_function("activation/tanh_approx/f64", |b| {
        b.iter(|| {
            k = (k + 1) % N;
            black_box(tanh_approx(black_box(xs[k])))
        })
    });
    c.bench_function("activation/libm_tanh/f64", |b| {
        b.iter(|| {
            k = (k + 1) % N;
            black_box(libm::tanh(black_box(xs[k])))
        })
    });
}

fn aero_models(c: &mut Criterion) {
    for kind in ModelKind::ALL {
        bench_aero(
            c,
            &format!("aero/{}/f64", kind.name()),
            aero_set_f64(),
            kind,
        );
        bench_aero(
            c,
            &format!("aero/{}/f32", kind.name()),
            aero_set_f32(),
            kind,
        );
    }
}

criterion_group!(benches, coefficient_models, networks, aero_models);
criterion_main!(benches);
