//! The seed's comparison on measured data: OSU S809, Cl, clean leading edge, Re about 1.0e6,
//! trained on the 0.6 and 1.2 Hz runs, scored on the 1.8 Hz runs. Reference figures:
//! quasi-steady (static polar only) 0.32, a quick two-parameter Goman-Khrabrov fit 0.14, cycle
//! scatter about 0.08.

use hialpha_train::campaign::read_campaign;
use hialpha_train::compare::{compare, compare_json};
use hialpha_train::identify::select::select;
use std::path::PathBuf;

fn osu() -> PathBuf {
    std::env::var_os("HIALPHA_SHARED_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared"))
        .join("data/osu-s809")
}

#[test]
fn osu_s809_cl_clean_re1e6_models_rank_as_measured() {
    let c = read_campaign(&osu()).unwrap();
    let runs = select(
        &c,
        &["surface=clean".into(), "reynolds=0.9e6..1.1e6".into()],
    )
    .unwrap();
    assert_eq!(runs.len(), 19);
    let val: Vec<usize> = runs
        .iter()
        .copied()
        .filter(|&i| c.runs[i].frequency_hz.is_some_and(|f| f > 1.5))
        .collect();
    assert_eq!(val.len(), 6);
    let r = compare(&c, &runs, &val, "cl", 1, 10).unwrap();
    let get = |n: &str| {
        r.models
            .iter()
            .find(|m| m.name == n)
            .unwrap()
            .rmse_validation
    };
    let (qs, ss, ff, rnn) = (
        get("quasi_steady"),
        get("state_space"),
        get("ff"),
        get("rnn"),
    );
    eprintln!("OSU S809 Cl validation RMSE: qs {qs:.4} ss {ss:.4} ff {ff:.4} rnn {rnn:.4}");
    // the static polar alone: the reference figure 0.32
    assert!((0.27..0.37).contains(&qs), "quasi-steady {qs}");
    // the lag model clearly beats it and reaches the quick GK fit's figure, not below the scatter
    assert!(ss < 0.5 * qs, "state-space {ss} vs quasi-steady {qs}");
    assert!(ss < 0.15 && ss > 0.07, "state-space {ss}");
    assert!(ff < 0.6 * qs, "ff {ff}");
    assert!(rnn.is_finite());
    let j = compare_json(&r);
    assert_eq!(j["format"], "compare/1");
    assert_eq!(j["validation_runs"].as_array().unwrap().len(), 6);
    assert_eq!(j["models"].as_array().unwrap().len(), 4);
    assert_eq!(j["regularization"][1]["name"], "per_experiment");
    // the identified lag: stall near 18 deg, a lag of several convective times
    let p = r.lag.unwrap();
    assert!(
        (14.0..22.0).contains(&p.alpha_star_deg),
        "{}",
        p.alpha_star_deg
    );
    assert!(p.tau1 > 2.0, "{}", p.tau1);
}
