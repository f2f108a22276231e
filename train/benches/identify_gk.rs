//! Goman-Khrabrov (state-space) identification of a 60-run campaign (goal: <= 1 s):
//! the virtual tunnel's matrix with every dynamic point flown twice, separation lag, cm, cl
//! and cd fitted jointly (the quasi-steady fit that provides the static tables included).
//! Run: `cargo bench -p hialpha-train --bench identify_gk`.

use criterion::{criterion_group, criterion_main, Criterion};
use hialpha_train::generate::{generate_repeated, EffectSpec};
use hialpha_train::identify::{identify, Which};

fn bench(c: &mut Criterion) {
    let e: EffectSpec = "separation_lag".parse().unwrap();
    let coefs: Vec<String> = vec!["cm".into(), "cl".into(), "cd".into()];
    let g = generate_repeated(1, &[e], &coefs, None, 2).unwrap();
    let camp = &g.campaign;
    let runs: Vec<usize> = (0..camp.runs.len()).collect();
    let samples: usize = camp.runs.iter().map(|r| r.data.len()).sum();
    eprintln!(
        "campaign: {} runs, {samples} samples, {} coefficients",
        camp.runs.len(),
        coefs.len()
    );
    let which = Which {
        quasi_steady: true,
        state_space: true,
        ..Which::NONE
    };
    let mut group = c.benchmark_group("identify");
    group.sample_size(10);
    group.bench_function("state_space_60_runs_cm_cl_cd", |b| {
        b.iter(|| identify(camp, &runs, &coefs, which).unwrap())
    });
    let cm = vec!["cm".to_string()];
    group.bench_function("state_space_60_runs_cm", |b| {
        b.iter(|| identify(camp, &runs, &cm, which).unwrap())
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
