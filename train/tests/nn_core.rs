//! Trained networks converted into the core's structs evaluate to the same bits as the
//! trainer's own predictions (the emitted model.rs reproduces the tool).

use hialpha_core::nn::narx::NarxState;
use hialpha_core::nn::network::N_FEATURES;
use hialpha_train::nn::rng::SplitMix64;
use hialpha_train::nn::synthetic::bench_set;
use hialpha_train::nn::{train_mlp, train_narx, LmConfig, NarxConfig, NarxSpec, Sequence};

#[test]
fn core_mlp_reproduces_the_trained_network_bit_for_bit() {
    let data = bench_set(1500, 0.02, 4);
    let net = train_mlp(
        &data,
        &LmConfig {
            hidden: 5,
            max_epochs: 30,
            ..LmConfig::default()
        },
    )
    .unwrap();
    let core = net.to_core_mlp::<3, 5>().unwrap();
    assert!(net.to_core_mlp::<3, 6>().is_err());
    assert!(net.to_core_mlp::<2, 5>().is_err());
    let mut rng = SplitMix64::new(1);
    for _ in 0..2000 {
        // Inside and well outside the training box.
        let x = [
            rng.uniform(-0.6, 1.4),
            rng.uniform(-0.8, 0.8),
            rng.uniform(-0.8, 0.8),
        ];
        let (y, _) = core.forward(&x);
        assert_eq!(y[0].to_bits(), net.predict(&x).to_bits(), "at {x:?}");
    }
}

#[test]
fn core_narx_stepped_at_its_period_reproduces_the_closed_loop_simulation() {
    let spec = NarxSpec {
        n_features: 2,
        input_taps: 2,
        output_taps: 2,
        sample_period_s: 0.01,
    };
    let mut rng = SplitMix64::new(3);
    let runs: Vec<Sequence> = (0..3)
        .map(|r| {
            let n = 300;
            let mut inputs = Vec::new();
            let mut outputs = Vec::new();
            let mut y = 0.0;
            for k in 0..n {
                let t = k as f64 * 0.01;
                let u = [0.3 * (2.0 * t + r as f64).sin(), 0.1 * (5.0 * t).cos()];
                y = 0.8 * y + 0.2 * (u[0] + u[1] * u[0]);
                inputs.extend_from_slice(&u);
                outputs.push(y + 0.002 * rng.normal());
            }
            Sequence {
                name: format!("r{r}"),
                inputs,
                outputs,
                group: 0,
            }
        })
        .collect();
    let net = train_narx(
        &runs,
        &["osc".to_string()],
        &NarxConfig {
            spec,
            lm: LmConfig {
                hidden: 4,
                max_epochs: 20,
                ..LmConfig::default()
            },
            closed_loop_epochs: 5,
        },
    )
    .unwrap();
    let core = net.to_core_narx::<6, 4>().unwrap();
    let run = &runs[1];
    let sim = net.simulate(&run.inputs, &run.outputs).unwrap();
    // Core state after the warm-up: the measured history, newest first.
    let w = spec.warmup();
    let feat = |k: usize| {
        let mut f = [0.0; N_FEATURES];
        f[..2].copy_from_slice(&run.inputs[2 * k..2 * k + 2]);
        f
    };
    let mut st = NarxState::default();
    for j in 0..spec.input_taps.min(w) {
        st.u_hist[j] = feat(w - 1 - j);
    }
    for j in 0..spec.output_taps {
        st.y_hist[j] = run.outputs[w - 1 - j];
    }
    st.u_last = feat(w - 1);
    let mut worst: f64 = 0.0;
    for (k, &want) in sim.iter().enumerate().skip(w) {
        let (y, _) = core.advance(&mut st, &feat(k), spec.sample_period_s);
        worst = worst.max((y - want).abs());
    }
    // The core interpolates the features inside a step (u_last + (u - u_last) * 1), which
    // may differ from u by one rounding; the loop then carries that forward.
    assert!(worst <= 1e-12, "core vs trainer closed loop: {worst}");
}
