//! Criterion benchmarks of LM with Bayesian regularization on the benchmark problem
//! (50 000 samples of `nn::synthetic::bench_set`, sigma = 0.02, 3-16-1 tanh network, 81
//! weights): five epochs (the per-epoch cost), and full training with the library defaults.
//! The side-by-side comparison with scipy is bench/scipy-peer/run.sh.

use criterion::{criterion_group, criterion_main, Criterion};
use hialpha_train::nn::synthetic::bench_set;
use hialpha_train::nn::{train_mlp, LmConfig, Regularization};

fn lm_br(c: &mut Criterion) {
    let data = bench_set(50_000, 0.02, 2026);
    let base = LmConfig {
        hidden: 16,
        regularization: Regularization::Conventional,
        ..LmConfig::default()
    };
    let mut g = c.benchmark_group("lm_br_50k_81w");
    g.sample_size(10);
    let five = LmConfig {
        max_epochs: 5,
        ..base.clone()
    };
    g.bench_function("5_epochs", |b| {
        b.iter(|| train_mlp(&data, &five).expect("training"))
    });
    g.bench_function("to_convergence", |b| {
        b.iter(|| train_mlp(&data, &base).expect("training"))
    });
    g.finish();
}

criterion_group!(benches, lm_br);
criterion_main!(benches);
