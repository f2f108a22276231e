//! Side-by-side speed benchmark support (harness = false): writes the benchmark data set and
//! the initial weights as CSV for the scipy peer (bench/scipy-peer/run.sh), trains the same
//! network from the same weights with hialpha's LM-BR, and prints one JSON line with the
//! timings and per-epoch history.
//!
//! Usage: cargo bench -p hialpha-train --bench lm_peer -- [--out DIR] [--n N] [--hidden H]
//!        [--noise SIGMA] [--seed S] [--init-seed S]
//! Environment: LM_MAX_EPOCHS caps the epochs; LM_CLASSIC_MU=1 uses the trainbr mu rule,
//! LM_DIAGONAL_DAMPING=1 the mu diag(H) damping (for comparing the library's options).
//!
//! Data: `hialpha_train::nn::synthetic::bench_set` (documented formula, SplitMix64 noise),
//! 50 000 samples, sigma = 0.02, a 3-16-1 network (81 weights), conventional (single-beta)
//! Bayesian regularization, library defaults otherwise.

use std::path::PathBuf;
use std::time::Instant;

use hialpha_train::emit::write_atomic;
use hialpha_train::nn::synthetic::{bench_function, bench_set};
use hialpha_train::nn::{train_mlp_observed, LmConfig, MlpWeights, Regularization};

/// Within 1 % of the realised noise variance counts as "at the noise floor".
const FLOOR_FACTOR: f64 = 1.01;

/// CPU time (user + system, all threads) of this process in seconds, from /proc/self/stat
/// (10 ms resolution); None where /proc is unavailable.
fn cpu_time_s() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the parenthesised command name; utime and stime are fields 14 and 15.
    let rest = &stat[stat.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks: f64 = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut out: Option<PathBuf> = None;
    let (mut n, mut hidden, mut noise, mut seed) = (50_000usize, 16usize, 0.02f64, 2026u64);
    // LM_MAX_EPOCHS caps the epochs (profiling); the default is the library's.
    let max_epochs: usize = std::env::var("LM_MAX_EPOCHS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(LmConfig::default().max_epochs);
    let mut init_seed: Option<u64> = None;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--out" => out = args.next().map(PathBuf::from),
            "--n" => n = args.next().ok_or("--n needs a value")?.parse()?,
            "--hidden" => hidden = args.next().ok_or("--hidden needs a value")?.parse()?,
            "--noise" => noise = args.next().ok_or("--noise needs a value")?.parse()?,
            "--seed" => seed = args.next().ok_or("--seed needs a value")?.parse()?,
            "--init-seed" => {
                init_seed = Some(args.next().ok_or("--init-seed needs a value")?.parse()?)
            }
            "--bench" => {} // cargo bench passes this
            other => return Err(format!("unknown argument {other}").into()),
        }
    }
    let data = bench_set(n, noise, seed);
    // The noise floor: the MSE of the true function on these samples (the realised noise
    // variance). "Reaching the noise floor" = training MSE <= FLOOR_FACTOR x this.
    let floor_mse = (0..data.len())
        .map(|s| (data.targets[s] - bench_function(data.input(s))).powi(2))
        .sum::<f64>()
        / data.len() as f64;
    let target_mse = FLOOR_FACTOR * floor_mse;
    let (is, os) = data.scalings();
    let init_seed = init_seed.unwrap_or(seed ^ 0x5EED);
    // The same initial weights train_mlp_observed draws from cfg.seed (written for the peer).
    let init = MlpWeights::nguyen_widrow(3, hidden, is, os, init_seed);
    if let Some(dir) = &out {
        std::fs::create_dir_all(dir)?;
        let mut csv = String::from("x0,x1,x2,y\n");
        for s in 0..data.len() {
            let x = data.input(s);
            csv.push_str(&format!(
                "{:e},{:e},{:e},{:e}\n",
                x[0], x[1], x[2], data.targets[s]
            ));
        }
        write_atomic(&dir.join("data.csv"), csv.as_bytes())?;
        // Network description for the peer: scalings and initial theta (layout of mlp.rs).
        let meta = serde_json::json!({
            "n_inputs": 3,
            "n_hidden": hidden,
            "noise_std": noise,
            "floor_mse": floor_mse,
            "target_mse": target_mse,
            "input_offset": init.input_scaling.iter().map(|s| s.offset).collect::<Vec<_>>(),
            "input_scale": init.input_scaling.iter().map(|s| s.scale).collect::<Vec<_>>(),
            "output_offset": init.output_scaling.offset,
            "output_gain": init.output_scaling.gain,
            "theta0": init.to_theta(),
        });
        write_atomic(&dir.join("network.json"), meta.to_string().as_bytes())?;
    }
    let cfg = LmConfig {
        hidden,
        seed: init_seed,
        max_epochs,
        gain_ratio_mu: std::env::var("LM_CLASSIC_MU").is_err(),
        diagonal_damping: std::env::var("LM_DIAGONAL_DAMPING").is_ok(),
        regularization: Regularization::Conventional,
        ..LmConfig::default()
    };
    let cpu0 = cpu_time_s();
    let t0 = Instant::now();
    let mut cpu_at_epoch = Vec::new();
    let net = train_mlp_observed(&data, &cfg, &mut |_| {
        cpu_at_epoch.push(cpu_time_s().zip(cpu0).map(|(b, a)| b - a))
    })?;
    if net.weights.to_theta().len() != init.to_theta().len() {
        return Err("initial weights differ from the training's".into());
    }
    let wall = t0.elapsed().as_secs_f64();
    let cpu = cpu_time_s().zip(cpu0).map(|(b, a)| b - a);
    let r = &net.report;
    let n_f = data.len() as f64;
    // MSE at the start of epoch k is that of the weights accepted in epoch k-1; its time is
    // taken as the end of epoch k (an upper bound: includes epoch k's step).
    let hit = r
        .epochs
        .iter()
        .position(|e| e.e_d.iter().sum::<f64>() / n_f <= target_mse);
    let time_to_target = hit
        .map(|k| r.epochs[k].elapsed_s)
        .or_else(|| (r.rmse * r.rmse <= target_mse).then_some(wall));
    let cpu_to_target = hit.and_then(|k| cpu_at_epoch[k]).or(cpu);
    let history: Vec<serde_json::Value> = r
        .epochs
        .iter()
        .map(|e| {
            serde_json::json!({"epoch": e.epoch, "t_s": e.elapsed_s,
                "mse": e.e_d.iter().sum::<f64>() / n_f, "gamma": e.gamma, "mu": e.mu})
        })
        .collect();
    let result = serde_json::json!({
        "n": n, "hidden": hidden, "noise_std": noise,
        "threads": rayon::current_num_threads(),
        "wall_s": wall, "cpu_s": cpu, "floor_mse": floor_mse, "target_mse": target_mse,
        "time_to_target_s": time_to_target, "cpu_to_target_s": cpu_to_target,
        "target_epoch": hit, "epochs": r.epochs.len(), "stop": format!("{:?}", r.stop_reason),
        "final_mse": r.rmse * r.rmse, "gamma": r.gamma, "alpha": r.alpha,
        "noise_std_estimate": r.groups[0].noise_std,
        "history": history,
    });
    println!("{result}");
    if let Some(dir) = &out {
        write_atomic(&dir.join("rust.json"), result.to_string().as_bytes())?;
    }
    Ok(())
}
