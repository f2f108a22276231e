//! Every case class of the lab at fresh seeds, two diagnoses at a time, as a table.

use super::contract::{evaluate, Verdict};
use std::fmt::Write as _;
use std::sync::Mutex;

/// The case classes: each effect alone, the pairs with a separation lag, clean.
pub const CLASSES: [&[&str]; 11] = [
    &[],
    &["separation_lag"],
    &["time_delay"],
    &["measurement_dynamics"],
    &["control_effect"],
    &["condition_effect"],
    &["static_hysteresis"],
    &["separation_lag", "control_effect"],
    &["separation_lag", "measurement_dynamics"],
    &["separation_lag", "condition_effect"],
    &["separation_lag", "time_delay"],
];

fn label(names: &[String]) -> String {
    if names.is_empty() {
        "clean".into()
    } else {
        names.join("+")
    }
}

/// One table row: case, seed, named effects, parameters against truth, verdict.
fn row(names: &[&str], seed: u64, v: &Result<Verdict, String>) -> String {
    let case = label(&names.iter().map(|s| s.to_string()).collect::<Vec<_>>());
    let v = match v {
        Ok(v) => v,
        Err(e) => return format!("{case} | {seed} | - | - | no valid draw: {e}"),
    };
    let redrawn = if v.draw_log.is_empty() {
        ""
    } else {
        " (redrawn)"
    };
    format!(
        "{case} | {seed}{redrawn} | {} | {} | {}",
        label(&v.named),
        if v.details.is_empty() {
            "-".into()
        } else {
            v.details.join("; ")
        },
        if v.pass() {
            "pass".into()
        } else {
            format!("FAIL: {}", v.failures.join("; "))
        }
    )
}

/// Runs every class (or those whose label, as in the table, `only` lists) at seeds
/// first..first+count and returns the table.
pub fn run(first: u64, count: u64, only: &[String]) -> String {
    let jobs: Vec<(usize, u64)> = (0..CLASSES.len())
        .filter(|&c| {
            only.is_empty()
                || only.contains(&label(
                    &CLASSES[c].iter().map(|s| s.to_string()).collect::<Vec<_>>(),
                ))
        })
        .flat_map(|c| (first..first + count).map(move |s| (c, s)))
        .collect();
    let next = Mutex::new(0usize);
    let done: Mutex<Vec<(usize, Result<Verdict, String>)>> = Mutex::new(Vec::new());
    std::thread::scope(|sc| {
        for _ in 0..2 {
            sc.spawn(|| loop {
                let i = {
                    let mut n = next.lock().unwrap();
                    *n += 1;
                    *n - 1
                };
                let Some(&(c, seed)) = jobs.get(i) else { break };
                let v = evaluate(CLASSES[c], seed);
                // each row as it comes, so that a long sweep shows progress
                eprintln!("sweep row: {}", row(CLASSES[c], seed, &v));
                done.lock().unwrap().push((i, v));
            });
        }
    });
    let mut done = done.into_inner().unwrap();
    done.sort_by_key(|d| d.0);
    let mut t = String::new();
    let _ = writeln!(
        t,
        "case | seed | named | parameters vs truth (gain) | verdict"
    );
    let mut per_class = vec![(0usize, 0usize, 0usize); CLASSES.len()];
    for (i, v) in &done {
        let (c, seed) = jobs[*i];
        match v {
            Ok(v) if v.pass() => per_class[c].0 += 1,
            Ok(_) => per_class[c].1 += 1,
            Err(_) => per_class[c].2 += 1,
        }
        let _ = writeln!(t, "{}", row(CLASSES[c], seed, v));
    }
    let _ = writeln!(t, "\npass rate by case:");
    let (mut p, mut n) = (0, 0);
    for (c, (pass, fail, invalid)) in per_class.iter().enumerate() {
        let names: Vec<String> = CLASSES[c].iter().map(|s| s.to_string()).collect();
        let _ = writeln!(
            t,
            "  {}: {pass}/{} pass ({invalid} without a valid draw)",
            label(&names),
            pass + fail
        );
        p += pass;
        n += pass + fail;
    }
    let _ = writeln!(
        t,
        "overall: {p}/{n} ({:.0} %)",
        100.0 * p as f64 / n.max(1) as f64
    );
    t
}
