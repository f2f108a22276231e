//! Benchmark: a 60-run campaign of about 60 000 samples (the testbed tunnel, separation lag
//! hidden, three seeds' runs pooled) diagnosed end to end, best of three, without and with the
//! black-box ceiling. Target: <= 20 s on
//! the project's 2-core machine. Run: `cargo bench -p hialpha-train --bench diagnose_speed`.

use hialpha_train::diagnose::testbed::{campaign, Hidden};
use hialpha_train::diagnose::{diagnose, Options};

fn main() {
    let h = Hidden::draw(&["separation_lag"], 5);
    let mut c = campaign(&h, 5);
    for (k, seed) in [6u64, 7].iter().enumerate() {
        let extra = campaign(&h, *seed);
        for mut r in extra.runs {
            r.id = format!("{}-{}", r.id, k + 2);
            c.runs.push(r);
        }
    }
    c.runs.truncate(60);
    let samples: usize = c.runs.iter().map(|r| r.data.len()).sum();
    // The black-box ceiling (a recurrent network trained on the same runs) is part of a default
    // diagnosis; timed apart, so that the structure search's own cost stays visible.
    for ceiling in [false, true] {
        let opts = Options {
            ceiling,
            ..Options::default()
        };
        let mut best = f64::INFINITY;
        let mut findings = String::new();
        let mut counts = (0, 0);
        for _ in 0..3 {
            let t0 = std::time::Instant::now();
            let d = diagnose(&c, &opts).expect("diagnosis");
            best = best.min(t0.elapsed().as_secs_f64());
            counts = (d.structures_fitted, d.structures_scored);
            findings = d
                .findings
                .iter()
                .map(|f| f.effect.name())
                .collect::<Vec<_>>()
                .join(", ");
        }
        println!(
            "diagnose (ceiling {}): {} runs, {samples} samples, best of 3: {best:.2} s (target <= 20 s; threads: {}); structures fitted {}, scored {}; findings: [{findings}]",
            if ceiling { "on" } else { "off" },
            c.runs.len(),
            rayon::current_num_threads(),
            counts.0,
            counts.1
        );
    }
}
