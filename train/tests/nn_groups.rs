//! Per-experiment noise precisions (Ignatyev & Khrabrov's special regularization) against the
//! conventional single beta, on two groups with very different, known noise levels.

use hialpha_train::nn::rng::SplitMix64;
use hialpha_train::nn::{train_mlp, LmConfig, Regularization, TrainedMlp, TrainingSet};

fn truth(x: &[f64]) -> f64 {
    (3.0 * x[0]).sin() + 0.5 * x[0] * x[1] - 0.3 * x[1] * x[1]
}

/// Group 0 ("static"): few precise samples; group 1 ("large_amplitude"): many noisy ones;
/// both cover the same input box.
fn data(seed: u64, n0: usize, n1: usize, s0: f64, s1: f64) -> TrainingSet {
    let mut rng = SplitMix64::new(seed);
    let mut set = TrainingSet::new(2, vec!["static".into(), "large_amplitude".into()]);
    for (g, (n, s)) in [(n0, s0), (n1, s1)].into_iter().enumerate() {
        for _ in 0..n {
            let x = [rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)];
            set.push(&x, truth(&x) + s * rng.normal(), g).unwrap();
        }
    }
    set
}

fn rmse_truth(net: &TrainedMlp) -> f64 {
    let mut s = 0.0;
    let m = 25;
    for i in 0..=m {
        for j in 0..=m {
            let x = [
                -1.0 + 2.0 * i as f64 / m as f64,
                -1.0 + 2.0 * j as f64 / m as f64,
            ];
            let e = net.predict(&x) - truth(&x);
            s += e * e;
        }
    }
    (s / ((m + 1) * (m + 1)) as f64).sqrt()
}

#[test]
fn per_group_betas_recover_noise_levels_and_beat_a_single_beta() {
    let (s0, s1) = (0.01, 0.1);
    let train = data(5, 500, 2500, s0, s1);
    let held_out = data(99, 2000, 0, s0, s1);
    let base = LmConfig {
        hidden: 8,
        seed: 4,
        max_epochs: 300,
        ..LmConfig::default()
    };
    let per = train_mlp(
        &train,
        &LmConfig {
            regularization: Regularization::PerGroup,
            ..base.clone()
        },
    )
    .unwrap();
    let conv = train_mlp(
        &train,
        &LmConfig {
            regularization: Regularization::Conventional,
            ..base
        },
    )
    .unwrap();
    let g = &per.report.groups;
    eprintln!(
        "per-group: sigma {:.4} {:.4} gamma {:.2}+{:.2} alpha {:.3e} epochs {}",
        g[0].noise_std,
        g[1].noise_std,
        g[0].gamma,
        g[1].gamma,
        per.report.alpha,
        per.report.epochs.len()
    );
    eprintln!(
        "conventional: sigma {:.4} gamma {:.2} epochs {}",
        conv.report.groups[0].noise_std,
        conv.report.gamma,
        conv.report.epochs.len()
    );
    assert!(
        (g[0].noise_std / s0 - 1.0).abs() < 0.2,
        "static sigma {}",
        g[0].noise_std
    );
    assert!(
        (g[1].noise_std / s1 - 1.0).abs() < 0.2,
        "large sigma {}",
        g[1].noise_std
    );
    // gamma is fully apportioned.
    assert!((g[0].gamma + g[1].gamma - per.report.gamma).abs() < 1e-6 * per.report.gamma);
    // Conventional: one beta for both groups (same implied sigma), between the two levels.
    let cg = &conv.report.groups;
    assert_eq!(cg[0].beta, cg[1].beta);
    assert!(cg[0].noise_std > s0 && cg[0].noise_std < s1);

    let (tp, tc) = (rmse_truth(&per), rmse_truth(&conv));
    let (vp, vc) = (per.rmse(&held_out), conv.rmse(&held_out));
    eprintln!("rmse vs truth: per-group {tp:.5} conventional {tc:.5}");
    eprintln!("held-out precise data: per-group {vp:.5} conventional {vc:.5}");
    assert!(
        tp < 0.7 * tc,
        "per-group {tp} vs conventional {tc} against the truth"
    );
    assert!(vp < vc, "held-out: per-group {vp} vs conventional {vc}");
}
