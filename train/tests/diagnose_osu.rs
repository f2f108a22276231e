//! The diagnosis on measured data: the OSU S809 pitch-oscillation campaign (Ramsay, Hoffmann
//! and Gregorek 1995), read where it lies (../shared/data/osu-s809, or $HIALPHA_SHARED_DIR).

use hialpha_train::campaign::{read_campaign, Campaign, ConditionValue};
use hialpha_train::diagnose::{diagnose, Options};
use std::path::PathBuf;

fn osu() -> Campaign {
    let shared = std::env::var_os("HIALPHA_SHARED_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared"));
    let dir = shared.join("data/osu-s809");
    read_campaign(&dir).unwrap_or_else(|e| panic!("reading {}: {e}", dir.display()))
}

fn cl() -> Options {
    Options {
        coefficient: Some("cl".into()),
        ..Options::default()
    }
}

#[test]
fn explore_osu() {
    let mut c = osu();
    let all = c.clone();
    c.runs.retain(|r| {
        let clean =
            matches!(r.conditions.get("surface"), Some(ConditionValue::Text(s)) if s == "clean");
        let re = match r.conditions.get("reynolds") {
            Some(ConditionValue::Number(v)) => *v,
            _ => 0.0,
        };
        clean && (0.9e6..1.1e6).contains(&re)
    });
    println!("clean Re 1e6: {} runs", c.runs.len());
    for (name, camp) in [("clean", &c), ("all", &all)] {
        let d = diagnose(camp, &cl()).expect("diagnosis");
        println!("== {name}: baseline {:.4} qsrefit {:.4} noise {:.4} final {:.4} unexplained {} time {:.2}s val {:?}", d.baseline_scored.rmse_validation, d.qs_refit.rmse_validation, d.noise_rms_validation, d.final_scored.rmse_validation, d.unexplained, d.run_time_s, d.val.iter().map(|&i| d.series[i].id.clone()).collect::<Vec<_>>());
        for f in &d.findings {
            println!(
                "  {:?} se {:?} gain {:.3}",
                f.effect,
                f.se,
                1.0 - f.rmse_after / f.rmse_before
            );
        }
        for (i, r) in d.rounds.iter().enumerate() {
            for c in r {
                println!(
                    "   r{i} {} {:.4} {:.3} {}/{} {}",
                    c.effect,
                    c.rmse_validation,
                    c.step_gain,
                    c.runs_improved,
                    c.runs_worsened,
                    c.significant
                );
            }
        }
    }
}
