//! LM with Bayesian regularization on data with known truth and noise.

use hialpha_train::nn::synthetic::{bench_function, bench_set};
use hialpha_train::nn::{train_mlp, LmConfig, Regularization, StopReason};

#[test]
fn recovers_a_smooth_function_to_the_noise_floor() {
    let sigma = 0.05;
    let data = bench_set(4000, sigma, 11);
    let cfg = LmConfig {
        hidden: 10,
        seed: 3,
        max_epochs: 300,
        regularization: Regularization::Conventional,
        ..LmConfig::default()
    };
    let t0 = std::time::Instant::now();
    let net = train_mlp(&data, &cfg).expect("training");
    let r = &net.report;
    eprintln!(
        "epochs {} stop {:?} rmse {:.5} gamma {:.2} alpha {:.3e} noise {:.5} in {:?}",
        r.epochs.len(),
        r.stop_reason,
        r.rmse,
        r.gamma,
        r.alpha,
        r.groups[0].noise_std,
        t0.elapsed()
    );
    assert_ne!(r.stop_reason, StopReason::MaxEpochs);
    // Training residual at the noise floor: sigma^2 (n - gamma)/n expected.
    assert!(
        r.rmse < sigma * 1.03 && r.rmse > sigma * 0.93,
        "rmse {}",
        r.rmse
    );
    // The implied noise level is the true one.
    let est = r.groups[0].noise_std;
    assert!((est / sigma - 1.0).abs() < 0.05, "noise estimate {est}");
    // Fewer effective parameters than weights, more than a trivial fit.
    assert!(
        r.gamma > 10.0 && r.gamma < r.n_params as f64,
        "gamma {}",
        r.gamma
    );
    // Against the noise-free truth on a fresh grid the error is far below the noise.
    let mut s = 0.0;
    let mut k = 0;
    for i in 0..=20 {
        for j in 0..=6 {
            for m in 0..=6 {
                let x = [
                    -0.2 + 1.2 * i as f64 / 20.0,
                    -0.5 + j as f64 / 6.0,
                    -0.5 + m as f64 / 6.0,
                ];
                let e = net.predict(&x) - bench_function(&x);
                s += e * e;
                k += 1;
            }
        }
    }
    let rmse_truth = (s / k as f64).sqrt();
    eprintln!("rmse against truth {rmse_truth:.5}");
    assert!(rmse_truth < 0.3 * sigma, "rmse vs truth {rmse_truth}");
}

#[test]
fn bad_input_is_rejected_with_the_sample_named() {
    use hialpha_train::nn::{NnError, TrainingSet};
    let mut set = TrainingSet::new(2, vec!["static".into()]);
    set.push(&[0.0, 1.0], 0.5, 0).unwrap();
    let e = set.push(&[0.0], 0.5, 0).unwrap_err();
    assert!(
        matches!(e, NnError::Dimension(_)) && e.to_string().contains("sample 1"),
        "{e}"
    );
    let e = set.push(&[0.0, f64::NAN], 0.5, 0).unwrap_err();
    assert!(e.to_string().contains("sample 1: input 1"), "{e}");
    let e = set.push(&[0.0, 1.0], 0.5, 3).unwrap_err();
    assert!(e.to_string().contains("group 3"), "{e}");
    // A set edited field by field is validated before training.
    set.targets[0] = f64::INFINITY;
    let e = train_mlp(&set, &LmConfig::default()).unwrap_err();
    assert!(e.to_string().contains("sample 0: target"), "{e}");
    let e = train_mlp(&TrainingSet::new(2, vec!["g".into()]), &LmConfig::default()).unwrap_err();
    assert!(matches!(e, NnError::EmptyData(_)));
    let mut ok = TrainingSet::new(1, vec!["g".into()]);
    ok.push(&[1.0], 1.0, 0).unwrap();
    let e = train_mlp(
        &ok,
        &LmConfig {
            mu_dec: 2.0,
            ..LmConfig::default()
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("mu_dec"), "{e}");
}
