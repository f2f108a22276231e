//! The diagnosis against the independent testbed tunnel (`diagnose::testbed`): each hidden
//! effect alone, a pair, and clean campaigns, several seeds.

use hialpha_train::diagnose::testbed::{campaign, Hidden};
use hialpha_train::diagnose::{diagnose, Diagnosis, Options};
use hialpha_train::diagnose::structure::Effect;

const DEG: f64 = std::f64::consts::PI / 180.0;

fn run(names: &[&str], seed: u64) -> (Hidden, Diagnosis) {
    let h = Hidden::draw(names, seed);
    let c = campaign(&h, seed);
    let d = diagnose(&c, &Options::default()).expect("diagnosis");
    (h, d)
}

fn summary(d: &Diagnosis) -> String {
    let mut s = format!("baseline {:.4} qsrefit {:.4} noise {:.4} final {:.4} unexplained {} time {:.2}s\n", d.baseline_scored.rmse_validation, d.qs_refit.rmse_validation, d.noise_rms_validation, d.final_scored.rmse_validation, d.unexplained, d.run_time_s);
    for f in &d.findings {
        s.push_str(&format!("  {:?} se {:?} gain {:.3}\n", f.effect, f.se, 1.0 - f.rmse_after / f.rmse_before));
    }
    for (i, r) in d.rounds.iter().enumerate() {
        for c in r {
            s.push_str(&format!("   r{i} {} {:.4} {:.3} {}/{} {}\n", c.effect, c.rmse_validation, c.step_gain, c.runs_improved, c.runs_worsened, c.significant));
        }
    }
    s
}

#[test]
fn explore() {
    for names in [vec![], vec!["separation_lag"], vec!["time_delay"], vec!["static_hysteresis"], vec!["measurement_dynamics"], vec!["control_effect"], vec!["condition_effect"]] {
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
        println!("{} {} k={:?} n={} noise={:.4} base={:.4} final={:.4} val={}", s.id, s.kind.as_str(), s.motion.k, s.len(), s.noise_sd, b.rmse, f.rmse, d.val.contains(&i));
    }
}

#[test]
#[ignore]
fn debug_resid() {
    use hialpha_train::diagnose::prep::harmonic_fit;
    let (_h, d) = run(&["measurement_dynamics"], 1);
    for (i, s) in d.series.iter().enumerate() {
        if !s.id.starts_with("large-v25") { continue; }
        let f = s.motion.frequency_hz.unwrap();
        let r: Vec<f64> = s.y.iter().zip(&d.predictions[i].1).map(|(a, b)| a - b).collect();
        let mut line = format!("{} ", s.id);
        for h in 1..=5 {
            let (_, a, b) = harmonic_fit(&s.t_s, &r, f * h as f64);
            line += &format!("h{h}={:.4} ", a.hypot(b));
        }
        // first 10% vs rest
        let n = r.len();
        let e1 = (r[..n / 10].iter().map(|x| x * x).sum::<f64>() / (n / 10) as f64).sqrt();
        let e2 = (r[n / 10..].iter().map(|x| x * x).sum::<f64>() / (n - n / 10) as f64).sqrt();
        line += &format!("first10%={e1:.4} rest={e2:.4}");
        println!("{line}");
    }
    println!("{:?}", d.final_scored.structure.effects);
}

#[test]
#[ignore]
fn debug_start() {
    let (_h, d) = run(&["measurement_dynamics"], 1);
    for (i, s) in d.series.iter().enumerate() {
        if s.id != "large-v25-f0.4-A" { continue; }
        println!("warm {:?}", s.warm.as_ref().map(|w| (w.1, w.0.t_s[0], w.0.t_s[w.1 - 1], w.0.t_s[w.1])));
        for j in (0..120).step_by(6) {
            println!("{:.3} a={:.2} y={:.4} p={:.4} base={:.4}", s.t_s[j], s.alpha_rad[j].to_degrees(), s.y[j], d.predictions[i].1[j], d.predictions[i].0[j]);
        }
    }
}

#[test]
#[ignore]
fn debug_seam() {
    let (_h, d) = run(&["measurement_dynamics"], 1);
    let st = &d.final_scored.structure;
    for s in d.series.iter() {
        if s.id != "large-v25-f0.4-A" { continue; }
        let (e, m) = s.warm.as_ref().unwrap();
        let des = st.design(e);
        let th = &d.final_scored.theta;
        for j in (m - 5)..(m + 5) {
            println!("{j} t={:.4} a={:.3} adot={:.3} fixed={:.4} pred={:.4}", e.t_s[j], e.alpha_rad[j].to_degrees(), e.alpha_dot_rad_s[j], des.fixed[j], des.predict(j, th));
        }
        for j in (0..300).step_by(30) {
            println!("{j} t={:.4} a={:.3} fixed={:.4} pred={:.4}", e.t_s[j], e.alpha_rad[j].to_degrees(), des.fixed[j], des.predict(j, th));
        }
    }
}
