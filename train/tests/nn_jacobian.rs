//! Analytic Jacobians against central finite differences.

use hialpha_train::nn::mlp::analytic_jacobian_row;
use hialpha_train::nn::narx::closed_loop_jacobian;
use hialpha_train::nn::{
    MlpWeights, NarxSpec, OutputScaling, Scaling, Sequence, TrainedNarx, TrainingReport,
};

fn net(n_in: usize, h: usize, seed: u64) -> MlpWeights {
    let is = (0..n_in)
        .map(|i| Scaling {
            offset: 0.1 * i as f64,
            scale: 1.5 + 0.2 * i as f64,
        })
        .collect();
    let mut w = MlpWeights::nguyen_widrow(
        n_in,
        h,
        is,
        OutputScaling {
            offset: 0.3,
            gain: 0.8,
        },
        seed,
    );
    // Make the fed-back tap weights small enough for a stable loop.
    for hh in 0..h {
        w.w1[hh * n_in + n_in - 1] *= 0.3;
    }
    w
}

fn perturbed(w: &MlpWeights, k: usize, d: f64) -> MlpWeights {
    let mut th = w.to_theta();
    th[k] += d;
    let mut out = w.clone();
    out.set_theta(&th);
    out
}

#[test]
fn mlp_jacobian_matches_finite_differences() {
    let w = net(3, 7, 12);
    let x = [0.4, -0.2, 0.9];
    let j = analytic_jacobian_row(&w, &x);
    assert_eq!(j.len(), w.n_params());
    let h = 1e-6;
    for (k, &jk) in j.iter().enumerate() {
        let fd = (perturbed(&w, k, h).predict(&x) - perturbed(&w, k, -h).predict(&x)) / (2.0 * h);
        assert!(
            (fd - jk).abs() < 1e-8 * (1.0 + jk.abs()),
            "param {k}: {fd} vs {jk}"
        );
    }
}

fn empty_report() -> TrainingReport {
    serde_json::from_value(serde_json::json!({
        "n_params": 0, "regularization": "Conventional", "stop_reason": "MaxEpochs",
        "epochs": [], "alpha": 0.0, "gamma": 0.0, "groups": [], "rmse": 0.0
    }))
    .unwrap()
}

#[test]
fn closed_loop_rtrl_jacobian_matches_finite_differences_of_the_simulation() {
    let spec = NarxSpec {
        n_features: 2,
        input_taps: 2,
        output_taps: 2,
        sample_period_s: 0.01,
    };
    let weights = net(spec.n_regressors(), 5, 3);
    let n = 40;
    let inputs: Vec<f64> = (0..n)
        .flat_map(|k| [(k as f64 * 0.3).sin(), (k as f64 * 0.17).cos() * 0.5])
        .collect();
    let outputs: Vec<f64> = (0..n).map(|k| 0.1 * (k as f64 * 0.2).sin()).collect();
    let seq = Sequence {
        name: "fd".into(),
        inputs,
        outputs,
        group: 0,
    };
    let narx = TrainedNarx {
        spec,
        weights,
        open_loop: empty_report(),
        closed_loop: None,
    };
    let jac = closed_loop_jacobian(&narx, &seq);
    let np = narx.weights.n_params();
    let h = 1e-6;
    let mut checked = 0;
    for p in 0..np {
        let mut a = narx.clone();
        a.weights = perturbed(&narx.weights, p, h);
        let mut b = narx.clone();
        b.weights = perturbed(&narx.weights, p, -h);
        let ya = a.simulate(&seq.inputs, &seq.outputs).unwrap();
        let yb = b.simulate(&seq.inputs, &seq.outputs).unwrap();
        for k in 0..n {
            let fd = (ya[k] - yb[k]) / (2.0 * h);
            let an = jac[k * np + p];
            assert!(
                (fd - an).abs() < 1e-7 * (1.0 + an.abs()),
                "k {k} p {p}: {fd} vs {an}"
            );
            checked += (an != 0.0) as usize;
        }
    }
    // The recursion really propagates: late samples depend on every parameter.
    assert!(checked > (n - spec.warmup() - 1) * np / 2);
}
