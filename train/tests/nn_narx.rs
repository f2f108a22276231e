//! NARX network identifies a nonlinear first-order lag from noisy runs, validated closed
//! loop on a held-out run.

use hialpha_train::nn::rng::SplitMix64;
use hialpha_train::nn::{train_narx, LmConfig, NarxConfig, NarxSpec, Regularization, Sequence};

const T_S: f64 = 0.01;
const TAU_S: f64 = 0.06;

fn gain(u: f64) -> f64 {
    (2.0 * u).tanh() + 0.3 * u
}

/// Exact discretisation of tau dy/dt + y = gain(u) with u held over a sample:
/// y(k) = a y(k-1) + (1 - a) gain(u(k)), a = exp(-T/tau). Returns (noise-free, measured).
fn run(seed: u64, n: usize, noise: f64) -> (Sequence, Vec<f64>) {
    let mut rng = SplitMix64::new(seed);
    let a = (-T_S / TAU_S).exp();
    let comps: Vec<(f64, f64, f64)> = (0..3)
        .map(|_| {
            (
                rng.uniform(0.2, 0.5),
                rng.uniform(0.5, 4.0),
                rng.uniform(0.0, std::f64::consts::TAU),
            )
        })
        .collect();
    let mut inputs = Vec::with_capacity(n);
    let mut clean = Vec::with_capacity(n);
    let mut y = 0.0;
    for k in 0..n {
        let t = k as f64 * T_S;
        let u: f64 = comps
            .iter()
            .map(|(amp, f, ph)| amp * (2.0 * std::f64::consts::PI * f * t + ph).sin())
            .sum();
        y = if k == 0 {
            gain(u)
        } else {
            a * y + (1.0 - a) * gain(u)
        };
        inputs.push(u);
        clean.push(y);
    }
    let outputs = clean.iter().map(|c| c + noise * rng.normal()).collect();
    (
        Sequence {
            name: format!("run{seed}"),
            inputs,
            outputs,
            group: 0,
        },
        clean,
    )
}

#[test]
fn closed_loop_training_identifies_a_first_order_lag() {
    let noise = 0.01;
    let train: Vec<Sequence> = (1..=4).map(|s| run(s, 500, noise).0).collect();
    let (valid, valid_clean) = run(77, 800, noise);
    let spec = NarxSpec {
        n_features: 1,
        input_taps: 1,
        output_taps: 1,
        sample_period_s: T_S,
    };
    let lm = LmConfig {
        hidden: 6,
        seed: 2,
        max_epochs: 100,
        regularization: Regularization::Conventional,
        ..LmConfig::default()
    };
    let names = vec!["oscillation".to_string()];
    let open = train_narx(
        &train,
        &names,
        &NarxConfig {
            spec,
            lm: lm.clone(),
            closed_loop_epochs: 0,
        },
    )
    .unwrap();
    let closed = train_narx(
        &train,
        &names,
        &NarxConfig {
            spec,
            lm,
            closed_loop_epochs: 60,
        },
    )
    .unwrap();
    let cl = closed.closed_loop.as_ref().unwrap();
    // Closed-loop simulation of the held-out run against the noise-free response.
    let rmse_vs_clean = |net: &hialpha_train::nn::TrainedNarx| {
        let y = net.simulate(&valid.inputs, &valid_clean[..1]).unwrap();
        let s: f64 = y
            .iter()
            .zip(&valid_clean)
            .skip(1)
            .map(|(a, b)| (a - b).powi(2))
            .sum();
        (s / (y.len() - 1) as f64).sqrt()
    };
    let (e_open, e_closed) = (rmse_vs_clean(&open), rmse_vs_clean(&closed));
    let v_closed = closed
        .rmse_closed_loop(std::slice::from_ref(&valid))
        .unwrap();
    eprintln!(
        "held-out closed-loop rmse vs clean: open-loop-trained {e_open:.5}, closed-loop-trained \
         {e_closed:.5}; vs measured {v_closed:.5}; closed-loop noise estimate {:.5}, epochs {}, stop {:?}",
        cl.groups[0].noise_std,
        cl.epochs.len(),
        cl.stop_reason
    );
    // The simulated response follows the true lag well below the noise level...
    assert!(
        e_closed < 0.5 * noise,
        "closed-loop error vs truth {e_closed}"
    );
    // ... the measured validation residual is at the noise floor ...
    assert!(v_closed < 1.15 * noise, "validation rmse {v_closed}");
    // ... the closed-loop phase estimates the measurement noise ...
    assert!((cl.groups[0].noise_std / noise - 1.0).abs() < 0.2);
    // ... and does not lose against the open-loop-only network.
    assert!(
        e_closed <= e_open * 1.05,
        "closed {e_closed} vs open {e_open}"
    );
}
