//! Benchmark: how the diagnosis's cost grows with the data. Campaigns of 30, 60, 120 and 250
//! runs (the testbed tunnel, separation lag hidden, runs of seeds 5, 6, 7, ... pooled, as in
//! `diagnose_speed`, whose 60-run campaign is the second row) and the 60 runs with twice the
//! samples per run. Each is diagnosed without the black-box ceiling (the structure search
//! alone) and then with it (the default); printed per campaign: runs, samples, structures
//! fitted and scored, wall and CPU seconds, ns per sample per structure fitted, and the load
//! average. Run: `cargo bench -p hialpha-train --bench diagnose_scaling [-- --repeat N]
//! [--max-runs N]` (best of N, default 1; only the campaigns of at most N runs), or
//! `bench/diagnose-scaling.sh` with the same options.

use hialpha_train::campaign::Campaign;
use hialpha_train::diagnose::testbed::{campaign_sampled, Hidden};
use hialpha_train::diagnose::{diagnose, Diagnosis, Options};

/// `n` runs of the testbed at `density` times the samples per run, pooled from seeds 5, 6, ...
fn pooled(n: usize, density: usize) -> Campaign {
    let h = Hidden::draw(&["separation_lag"], 5);
    let mut c = campaign_sampled(&h, 5, density);
    let mut k = 1;
    while c.runs.len() < n {
        for mut r in campaign_sampled(&h, 5 + k, density).runs {
            r.id = format!("{}-{}", r.id, k + 1);
            c.runs.push(r);
        }
        k += 1;
    }
    c.runs.truncate(n);
    c
}

/// CPU seconds of this process, every thread, user and system.
fn cpu_s() -> f64 {
    // SAFETY: getrusage only writes the struct it is given.
    let mut ru: libc::rusage = unsafe { std::mem::zeroed() };
    // SAFETY: as above; RUSAGE_SELF is always valid.
    let rc = unsafe { libc::getrusage(libc::RUSAGE_SELF, &mut ru) };
    if rc != 0 {
        return f64::NAN;
    }
    let tv = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    tv(ru.ru_utime) + tv(ru.ru_stime)
}

fn load() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|_| "?".into())
}

/// Best wall and CPU seconds of `repeat` diagnoses, with the last diagnosis.
fn timed(c: &Campaign, opts: &Options, repeat: usize) -> (f64, f64, Diagnosis) {
    let (mut wall, mut cpu) = (f64::INFINITY, f64::INFINITY);
    let mut last = None;
    for _ in 0..repeat {
        let (t0, c0) = (std::time::Instant::now(), cpu_s());
        let d = diagnose(c, opts).expect("diagnosis");
        wall = wall.min(t0.elapsed().as_secs_f64());
        cpu = cpu.min(cpu_s() - c0);
        last = Some(d);
    }
    (wall, cpu, last.expect("repeat >= 1"))
}

fn findings(d: &Diagnosis) -> String {
    d.findings
        .iter()
        .map(|f| f.effect.name())
        .collect::<Vec<_>>()
        .join("+")
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let repeat = args
        .iter()
        .position(|a| a == "--repeat")
        .and_then(|i| args.get(i + 1))
        .map_or(1, |v| v.parse().expect("--repeat N"))
        .max(1);
    let max_runs: usize = args
        .iter()
        .position(|a| a == "--max-runs")
        .and_then(|i| args.get(i + 1))
        .map_or(usize::MAX, |v| v.parse().expect("--max-runs N"));
    println!(
        "diagnose scaling: threads {}, best of {repeat}; wall and CPU in s, ns per sample per structure fitted; \
         search: without the ceiling, full: the default diagnosis",
        rayon::current_num_threads()
    );
    println!(
        "{:>5} {:>7} {:>7} {:>6} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7} {:>16}  findings",
        "runs",
        "samples",
        "fitted",
        "scored",
        "wall",
        "cpu",
        "ns wall",
        "ns cpu",
        "full w",
        "full c",
        "load (1 5 15)"
    );
    let search = Options {
        ceiling: false,
        ..Options::default()
    };
    for (n, density) in [(30, 1), (60, 1), (120, 1), (250, 1), (60, 2)] {
        if n > max_runs {
            continue;
        }
        let c = pooled(n, density);
        let samples: usize = c.runs.iter().map(|r| r.data.len()).sum();
        let before = load();
        let (wall, cpu, d) = timed(&c, &search, repeat);
        let (full_wall, full_cpu, full) = timed(&c, &Options::default(), repeat);
        // The ceiling fits no structure: both diagnoses fit the same ones.
        assert_eq!(d.structures_fitted, full.structures_fitted);
        assert_eq!(findings(&d), findings(&full));
        let per = |s: f64| s * 1e9 / (samples as f64 * d.structures_fitted as f64);
        println!(
            "{:>5} {:>7} {:>7} {:>6} {:>7.2} {:>7.2} {:>7.3} {:>7.3} {:>7.2} {:>7.2} {:>16}  {}{}",
            c.runs.len(),
            samples,
            d.structures_fitted,
            d.structures_scored,
            wall,
            cpu,
            per(wall),
            per(cpu),
            full_wall,
            full_cpu,
            before,
            findings(&d),
            if density > 1 {
                format!(" (samples per run x{density})")
            } else {
                String::new()
            }
        );
    }
    println!("load average at the end: {}", load());
}
