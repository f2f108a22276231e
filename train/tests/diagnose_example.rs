//! The bundled example campaign (made by `hialpha generate`, separation lag hidden; its truth
//! is in examples/campaign/truth.json).

use hialpha_train::campaign::read_campaign;
use hialpha_train::diagnose::search::{fit_separation_lag, Data};
use hialpha_train::diagnose::{diagnose, Options};
use std::path::PathBuf;

#[test]
#[ignore]
fn debug_example() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../examples/campaign");
    let c = read_campaign(&dir).unwrap();
    let d = diagnose(&c, &Options::default()).unwrap();
    let data = Data {
        series: &d.series,
        train: d.train.clone(),
        val: d.val.clone(),
    };
    let base = &d.baseline_scored.structure;
    println!(
        "qs refit train {:.6} val {:.5}",
        d.qs_refit.train_mse.sqrt(),
        d.qs_refit.rmse_validation
    );
    let (st, se) = fit_separation_lag(&data, base).unwrap();
    let sc = data.score(&st).unwrap();
    println!(
        "lag {:?} se {:?} train {:.6} val {:.5}",
        st.effects,
        se,
        sc.train_mse.sqrt(),
        sc.rmse_validation
    );
    use hialpha_train::diagnose::structure::Effect;
    let mut t = base.clone();
    t.effects.push(Effect::SeparationLag {
        tau1: 3.675,
        tau2: 4.938,
        alpha_star_rad: 30.98f64.to_radians(),
        width_rad: 3.283f64.to_radians(),
    });
    let sc = data.score(&t).unwrap();
    println!(
        "truth train {:.6} val {:.5} per-run {:?}",
        sc.train_mse.sqrt(),
        sc.rmse_validation,
        sc.val_mse.iter().map(|v| v.sqrt()).collect::<Vec<_>>()
    );
    println!(
        "qs per-run {:?}",
        d.qs_refit
            .val_mse
            .iter()
            .map(|v| v.sqrt())
            .collect::<Vec<_>>()
    );
    println!(
        "noise per val run {:?}",
        d.val
            .iter()
            .map(|&i| d.series[i].noise_sd)
            .collect::<Vec<_>>()
    );
}
