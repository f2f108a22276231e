//! Per-experiment regularization (one noise precision beta_i per experiment group) against the
//! conventional one (one beta) when the groups' noise levels differ strongly: a virtual campaign
//! (separation lag, cm) whose large-amplitude training runs get extra noise sigma_extra
//! (a noisy balance on those runs), while the validation runs (large amplitude, other points)
//! keep the tunnel's own noise. Scored by the excess RMSE over the validation runs' own noise.

use hialpha_train::compare::compare;
use hialpha_train::generate::rng::Rng;
use hialpha_train::generate::{generate, EffectSpec};
use hialpha_train::identify::networks::group_of;

#[test]
fn per_experiment_regularization_with_unequal_noise() {
    let e: EffectSpec = "separation_lag:tau1=6,tau2=3".parse().unwrap();
    let g = generate(12, &[e], &["cm".into()], None).unwrap();
    let mut c = g.campaign.clone();
    let runs: Vec<usize> = (0..c.runs.len()).collect();
    let lao: Vec<usize> = runs
        .iter()
        .copied()
        .filter(|&i| group_of(&c, i) == 3)
        .collect();
    let val: Vec<usize> = lao.iter().copied().step_by(3).collect();
    assert!(val.len() >= 3);
    let sigma = g.truth_json["noise"]["coefficients"]["cm"]["large_amplitude"]
        .as_f64()
        .unwrap();
    let sigma_extra = 8.0 * sigma;
    let mut rng = Rng::fork(99, "extra noise");
    for &i in &lao {
        if val.contains(&i) {
            continue;
        }
        for v in c.runs[i]
            .data
            .coefficients
            .get_mut("cm")
            .unwrap()
            .iter_mut()
        {
            *v += sigma_extra * rng.normal();
        }
    }
    let r = compare(&c, &runs, &val, "cm", 1, 8).unwrap();
    let conv = r.regularization[0].rmse_validation;
    let per = r.regularization[1].rmse_validation;
    let excess = |e: f64| (e * e - sigma * sigma).max(0.0).sqrt();
    eprintln!(
        "unequal noise (large-amplitude training runs + {sigma_extra}): rnn conventional {conv:.5} (excess {:.5}), per-experiment {per:.5} (excess {:.5}); validation noise {sigma}",
        excess(conv),
        excess(per)
    );
    assert!(conv.is_finite() && per.is_finite());
    assert!(
        excess(per) < 0.8 * excess(conv),
        "per-experiment regularization does not help: {per} vs {conv}"
    );
}
