//! Per-experiment regularization (one noise precision beta_i per experiment group) against the
//! conventional one (one beta) when the groups' noise levels differ strongly: a virtual campaign
//! (separation lag, cm) whose large-amplitude training runs get extra noise sigma_extra
//! (a noisy balance on those runs), while the validation runs (large amplitude, other points)
//! keep the tunnel's own noise. Scored by the excess RMSE over the validation runs' own noise.
//!
//! Measured with this tunnel (excess per-experiment / conventional): at sigma_extra = 8 sigma
//! 0.82, 0.73 and 1.16 for seeds 12, 13, 14 (the benefit is not reliable at that contrast); at
//! 12 sigma 0.61, 0.46 and 0.81. The test asks for the second: a benefit at every seed and on
//! average a fifth less excess error.

use hialpha_train::compare::compare;
use hialpha_train::generate::rng::Rng;
use hialpha_train::generate::{generate, EffectSpec};
use hialpha_train::identify::networks::group_of;

#[test]
fn per_experiment_regularization_with_unequal_noise() {
    let ratios: Vec<f64> = [12, 13, 14]
        .iter()
        .map(|&seed| excess_ratio(seed))
        .collect();
    let mean = ratios.iter().sum::<f64>() / ratios.len() as f64;
    assert!(
        ratios.iter().all(|r| *r < 1.0) && mean < 0.8,
        "per-experiment regularization does not help: excess ratios {ratios:?}"
    );
}

/// Excess validation RMSE of the per-experiment RNN over the conventional one's.
fn excess_ratio(seed: u64) -> f64 {
    let e: EffectSpec = "separation_lag:tau1=6,tau2=3".parse().unwrap();
    let g = generate(seed, &[e], &["cm".into()], None).unwrap();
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
    let sigma_extra = 12.0 * sigma;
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
        "seed {seed}, unequal noise (large-amplitude training runs + {sigma_extra}): rnn conventional {conv:.5} (excess {:.5}), per-experiment {per:.5} (excess {:.5}); validation noise {sigma}",
        excess(conv),
        excess(per)
    );
    assert!(conv.is_finite() && per.is_finite());
    excess(per) / excess(conv)
}
