//! The MLP 4-16-1 of the embedded sequence (`hialpha_embedded_scenario::networks::MLP_4_16_1`,
//! documented deterministic weights: the shipped default model has no network yet) evaluated
//! by tract and by hialpha-core in the same process, on the same inputs (features of the
//! embedded sequence's motion), interleaved round by round so that both see the same machine.
//!
//! Prints, per engine, the median over rounds of ns per evaluation, then the ratio
//! tract / hialpha (f32, the precision tract runs). Exits with failure when the two engines
//! disagree on any input by more than 1e-4 (they must compute the same function: hialpha's
//! tanh is a rational approximation within a few f32 ulp, tract's its own).

mod timing;
mod tract_mlp;
mod weights;

use std::hint::black_box;
use std::process::ExitCode;

use hialpha_core::nn::mlp::Mlp;
use hialpha_embedded_scenario::motion;
use hialpha_embedded_scenario::networks::MLP_4_16_1;

const C_M: f32 = hialpha_core::default_model::REFERENCE_LENGTH_M_F32;
/// Distinct inputs cycled through (a power of two: the index is masked).
const N_INPUTS: usize = 256;

fn inputs() -> Vec<[f32; 4]> {
    (0..N_INPUTS as u32)
        .map(|k| {
            let s = motion::sample(k * 11);
            let (r, _) = s.reduced(C_M);
            [s.alpha_rad, r.alpha_dot_hat, r.q_hat, 0.01 * (k % 7) as f32]
        })
        .collect()
}

fn to_f64(m: &Mlp<f32, 4, 16, 1>) -> Mlp<f64, 4, 16, 1> {
    let c = |v: f32| f64::from(v);
    Mlp {
        input_offset: m.input_offset.map(c),
        input_scale: m.input_scale.map(c),
        w1: m.w1.map(|r| r.map(c)),
        b1: m.b1.map(c),
        w2: m.w2.map(|r| r.map(c)),
        b2: m.b2.map(c),
        output_scale: m.output_scale.map(c),
        output_offset: m.output_offset.map(c),
    }
}

fn main() -> ExitCode {
    let net = &MLP_4_16_1;
    let net64 = to_f64(net);
    let xs = inputs();
    let xs64: Vec<[f64; 4]> = xs.iter().map(|x| x.map(f64::from)).collect();
    let mut tract = match tract_mlp::TractMlp::new(&weights::Weights::from_mlp(net)) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("tract-peer: building the tract model: {e:#}");
            return ExitCode::FAILURE;
        }
    };

    // Same function on every input?
    let mut max_diff = 0f32;
    for x in &xs {
        let h = net.forward(x).0[0];
        match tract.eval(x) {
            Ok(t) => {
                let d = (t - h).abs();
                max_diff = if d.is_nan() || max_diff.is_nan() {
                    f32::NAN
                } else {
                    max_diff.max(d)
                };
            }
            Err(e) => {
                eprintln!("tract-peer: tract evaluation failed: {e:#}");
                return ExitCode::FAILURE;
            }
        }
    }
    println!(
        "peer tract-mlp-4-16-1 check max|tract - hialpha| = {max_diff:.3e} over {N_INPUTS} inputs"
    );
    // A NaN difference fails too.
    if max_diff.is_nan() || max_diff > 1e-4 {
        eprintln!("tract-peer: the engines disagree (max difference {max_diff})");
        return ExitCode::FAILURE;
    }

    let (mut k1, mut k2, mut k3) = (0usize, 0usize, 0usize);
    let mut tract_err = None;
    let results = timing::interleaved(&mut [
        ("hialpha-f32", &mut || {
            k1 = (k1 + 1) & (N_INPUTS - 1);
            black_box(net.forward(black_box(&xs[k1])).0[0]);
        }),
        ("hialpha-f64", &mut || {
            k2 = (k2 + 1) & (N_INPUTS - 1);
            black_box(net64.forward(black_box(&xs64[k2])).0[0]);
        }),
        ("tract-f32", &mut || {
            k3 = (k3 + 1) & (N_INPUTS - 1);
            match tract.eval(black_box(&xs[k3])) {
                Ok(y) => {
                    black_box(y);
                }
                Err(e) => tract_err = Some(e),
            }
        }),
    ]);
    if let Some(e) = tract_err {
        eprintln!("tract-peer: tract evaluation failed while timing: {e:#}");
        return ExitCode::FAILURE;
    }
    for r in &results {
        println!(
            "peer tract-mlp-4-16-1 engine={} ns_per_eval={:.1} (median of {} rounds, min {:.1}, max {:.1})",
            r.name, r.median_ns, r.rounds, r.min_ns, r.max_ns
        );
    }
    let ns = |name: &str| results.iter().find(|r| r.name == name).map(|r| r.median_ns);
    if let (Some(t), Some(h)) = (ns("tract-f32"), ns("hialpha-f32")) {
        println!(
            "ratio tract-mlp-4-16-1 tract/hialpha (f32) = {:.1}x (goal >= 20x)",
            t / h
        );
    }
    ExitCode::SUCCESS
}
