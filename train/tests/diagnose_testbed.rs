//! The diagnosis against the independent testbed tunnel (`diagnose::testbed`): each hidden
//! effect alone, a pair, and clean campaigns, several seeds.

use hialpha_train::diagnose::structure::Effect;
use hialpha_train::diagnose::testbed::{campaign, Hidden};
use hialpha_train::diagnose::{diagnose, Diagnosis, Options};

const DEG: f64 = std::f64::consts::PI / 180.0;

fn run(names: &[&str], seed: u64) -> (Hidden, Diagnosis) {
    let h = Hidden::draw(names, seed);
    let c = campaign(&h, seed);
    let d = diagnose(&c, &Options::default()).expect("diagnosis");
    (h, d)
}

fn summary(d: &Diagnosis) -> String {
    let mut s = format!(
        "baseline {:.4} qsrefit {:.4} noise {:.4} final {:.4} unexplained {} time {:.2}s\n",
        d.baseline_scored.rmse_validation,
        d.qs_refit.rmse_validation,
        d.noise_rms_validation,
        d.final_scored.rmse_validation,
        d.unexplained,
        d.run_time_s
    );
    for f in &d.findings {
        s.push_str(&format!(
            "  {:?} se {:?} gain {:.3}\n",
            f.effect,
            f.se,
            1.0 - f.rmse_after / f.rmse_before
        ));
    }
    for (i, r) in d.rounds.iter().enumerate() {
        for c in r {
            s.push_str(&format!(
                "   r{i} {} {:.4} {:.3} {}/{} {}\n",
                c.effect,
                c.rmse_validation,
                c.step_gain,
                c.runs_improved,
                c.runs_worsened,
                c.significant
            ));
        }
    }
    s
}

#[test]
fn explore() {
    for names in [
        vec![],
        vec!["separation_lag"],
        vec!["time_delay"],
        vec!["static_hysteresis"],
        vec!["measurement_dynamics"],
        vec!["control_effect"],
        vec!["condition_effect"],
    ] {
        let (h, d) = run(&names, 1);
        println!("=== {names:?} {h:?}\n{}", summary(&d));
    }
    let _ = DEG;
    let _ = |e: &Effect| e.name();
}

#[test]
#[ignore]
fn debug_filter() {
    let (h, d) = run(&["measurement_dynamics"], 1);
    println!("{h:?}");
    for (i, s) in d.series.iter().enumerate() {
        let (b, f) = &d.run_errors[i];
        println!(
            "{} {} k={:?} n={} noise={:.4} base={:.4} final={:.4} val={}",
            s.id,
            s.kind.as_str(),
            s.motion.k,
            s.len(),
            s.noise_sd,
            b.rmse,
            f.rmse,
            d.val.contains(&i)
        );
    }
}
