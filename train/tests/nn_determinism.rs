//! Training is deterministic: same data + seed => same bits, whatever the thread count.

use hialpha_train::nn::synthetic::bench_set;
use hialpha_train::nn::{train_mlp, LmConfig, Regularization, TrainedMlp};

fn train_in_pool(threads: usize) -> TrainedMlp {
    let data = bench_set(3000, 0.03, 21);
    let cfg = LmConfig {
        hidden: 6,
        seed: 8,
        max_epochs: 25,
        chunk_size: 256,
        regularization: Regularization::PerGroup,
        ..LmConfig::default()
    };
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(|| train_mlp(&data, &cfg).unwrap())
}

fn bits(net: &TrainedMlp) -> Vec<u64> {
    let mut v: Vec<u64> = net.weights.to_theta().iter().map(|x| x.to_bits()).collect();
    for e in &net.report.epochs {
        v.push(e.alpha.to_bits());
        v.push(e.gamma.to_bits());
        v.extend(e.betas.iter().map(|b| b.to_bits()));
        v.extend(e.e_d.iter().map(|b| b.to_bits()));
    }
    v
}

#[test]
fn same_bits_for_repeated_runs_and_any_thread_count() {
    let a = train_in_pool(2);
    let b = train_in_pool(2);
    let c = train_in_pool(1);
    let d = train_in_pool(3);
    assert!(a.report.epochs.len() > 3);
    assert_eq!(bits(&a), bits(&b), "two runs differ");
    assert_eq!(bits(&a), bits(&c), "1 vs 2 threads differ");
    assert_eq!(bits(&a), bits(&d), "3 vs 2 threads differ");
    // A different seed gives a different network (the seed is used).
    let data = bench_set(3000, 0.03, 21);
    let other = train_mlp(
        &data,
        &LmConfig {
            hidden: 6,
            seed: 9,
            max_epochs: 2,
            ..LmConfig::default()
        },
    )
    .unwrap();
    assert_ne!(other.weights.to_theta(), a.weights.to_theta());
}
