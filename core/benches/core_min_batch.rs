//! ns per step of the core models as the MINIMUM over many short batches:
//! `cargo bench -p hialpha-core --bench core_min_batch`. On a machine shared with other jobs
//! criterion's mean includes the time the benchmark was descheduled; a batch of 2000 steps
//! (tens of microseconds) usually runs undisturbed, so the minimum over 400 batches estimates
//! the unloaded cost. Prints one line per model: name, ns per step.
//!
//! Two more modes, for `bench/core-instructions.sh` (which prints callgrind instructions per
//! step beside these ns): `core_min_batch separation_lag` times only the separation-lag
//! coefficient, and `core_min_batch callgrind f64|f32` runs a fixed number of its steps, untimed,
//! for callgrind to count.

mod common;

use common::*;
use hialpha_core::aero::{AeroModel, ModelKind};
use hialpha_core::default_model::{aero_set_f32, aero_set_f64, CL_NARX_F32, CL_NARX_F64};
use hialpha_core::flow::FlowSample;
use hialpha_core::model::{CoefficientModel, CoefficientState};
use hialpha_core::nn::activation::tanh_approx;
use hialpha_core::nn::narx::NarxState;
use hialpha_core::Real;
use std::hint::black_box;
use std::time::Instant;

const BATCH: usize = 2000;
const BATCHES: usize = 400;

fn min_ns(mut f: impl FnMut(usize)) -> f64 {
    let mut best = f64::INFINITY;
    let mut k = 0usize;
    for _ in 0..BATCHES {
        let t0 = Instant::now();
        for _ in 0..BATCH {
            k = (k + 1) % N;
            f(k);
        }
        best = best.min(t0.elapsed().as_nanos() as f64 / BATCH as f64);
    }
    best
}

fn coefficient<F: Real>(
    label: &str,
    set: &'static hialpha_core::aero::AeroModelSet<'static, F>,
    kind: ModelKind,
) {
    let m = cl_model(set, kind);
    let s = samples::<F>();
    let (cm, dt) = (F::from_f64(C_M), F::from_f64(DT_S));
    let mut st = m.initial_state(&s[0], cm).unwrap();
    let ns = min_ns(|k| {
        black_box(m.step(&mut st, black_box(&s[k]), cm, dt).unwrap());
    });
    println!("{label:<44} {ns:8.1}");
}

fn aero<F: Real>(
    label: &str,
    set: &'static hialpha_core::aero::AeroModelSet<'static, F>,
    kind: ModelKind,
) {
    let inputs = inputs::<F>();
    let mut m = AeroModel::new(set, kind).unwrap();
    m.reset(&inputs[0]).unwrap();
    let dt = F::from_f64(DT_S);
    let ns = min_ns(|k| {
        black_box(m.step(black_box(&inputs[k]), dt).unwrap());
    });
    println!("{label:<44} {ns:8.1}");
}

/// Steps per callgrind run: ten passes over the samples.
const CALLGRIND_STEPS: usize = 10 * N;

/// `steps` steps of a coefficient model over the samples, cycled.
fn run_steps<F: Real>(
    m: &CoefficientModel<'static, F>,
    st: &mut CoefficientState<F>,
    s: &[FlowSample<F>],
    steps: usize,
) {
    let (cm, dt) = (F::from_f64(C_M), F::from_f64(DT_S));
    for k in 0..steps {
        black_box(m.step(st, black_box(&s[k % N]), cm, dt).unwrap());
    }
}

// One symbol per float type, not inlined, so that callgrind counts the steps alone
// (`--toggle-collect=*callgrind_lag_steps_f64*`): setup stays outside.
#[inline(never)]
fn callgrind_lag_steps_f64(
    m: &CoefficientModel<'static, f64>,
    st: &mut CoefficientState<f64>,
    s: &[FlowSample<f64>],
) {
    run_steps(m, st, s, CALLGRIND_STEPS);
}

#[inline(never)]
fn callgrind_lag_steps_f32(
    m: &CoefficientModel<'static, f32>,
    st: &mut CoefficientState<f32>,
    s: &[FlowSample<f32>],
) {
    run_steps(m, st, s, CALLGRIND_STEPS);
}

/// `core_min_batch callgrind f64|f32`: only the separation-lag steps, for
/// `bench/core-instructions.sh` (instructions per step under callgrind).
fn callgrind_mode(float: &str) {
    println!("steps {CALLGRIND_STEPS}");
    match float {
        "f32" => {
            let m = cl_model(aero_set_f32(), ModelKind::StateSpace);
            let s = samples::<f32>();
            let mut st = m.initial_state(&s[0], C_M as f32).unwrap();
            callgrind_lag_steps_f32(&m, &mut st, &s);
            black_box(st);
        }
        _ => {
            let m = cl_model(aero_set_f64(), ModelKind::StateSpace);
            let s = samples::<f64>();
            let mut st = m.initial_state(&s[0], C_M).unwrap();
            callgrind_lag_steps_f64(&m, &mut st, &s);
            black_box(st);
        }
    }
}

fn main() {
    // `cargo bench` passes `--bench`; the two modes are named by their own words.
    let args: Vec<String> = std::env::args().skip(1).collect();
    if let Some(i) = args.iter().position(|a| a == "callgrind") {
        callgrind_mode(args.get(i + 1).map_or("f64", String::as_str));
        return;
    }
    println!("{:<44} {:>8}", "model (min over batches)", "ns/step");
    if args.iter().any(|a| a == "separation_lag") {
        let (kind, label) = (ModelKind::StateSpace, "separation_lag");
        coefficient(&format!("coefficient/{label}/f64"), aero_set_f64(), kind);
        coefficient(&format!("coefficient/{label}/f32"), aero_set_f32(), kind);
        return;
    }
    for (kind, label) in KINDS {
        coefficient(&format!("coefficient/{label}/f64"), aero_set_f64(), kind);
        coefficient(&format!("coefficient/{label}/f32"), aero_set_f32(), kind);
    }
    let m64 = mlp_4_16_1::<f64>();
    let x64 = mlp_inputs::<f64>();
    let ns = min_ns(|k| {
        black_box(m64.forward(black_box(&x64[k])));
    });
    println!("{:<44} {ns:8.1}", "mlp_4_16_1/forward/f64");
    let m32 = mlp_4_16_1::<f32>();
    let x32 = mlp_inputs::<f32>();
    let ns = min_ns(|k| {
        black_box(m32.forward(black_box(&x32[k])));
    });
    println!("{:<44} {ns:8.1}", "mlp_4_16_1/forward/f32");
    let f64s = features::<f64>();
    let mut st = NarxState::default();
    CL_NARX_F64.settle(&mut st, &f64s[0]);
    let ns = min_ns(|k| {
        black_box(CL_NARX_F64.advance(&mut st, black_box(&f64s[k]), CL_NARX_F64.sample_period_s));
    });
    println!("{:<44} {ns:8.1}", "narx_5_16_1/advance_one_period/f64");
    let f32s = features::<f32>();
    let mut st = NarxState::default();
    CL_NARX_F32.settle(&mut st, &f32s[0]);
    let ns = min_ns(|k| {
        black_box(CL_NARX_F32.advance(&mut st, black_box(&f32s[k]), CL_NARX_F32.sample_period_s));
    });
    println!("{:<44} {ns:8.1}", "narx_5_16_1/advance_one_period/f32");
    let xs: Vec<f64> = (0..N).map(|i| -4.0 + 8.0 * i as f64 / N as f64).collect();
    let ns = min_ns(|k| {
        black_box(tanh_approx(black_box(xs[k])));
    });
    println!("{:<44} {ns:8.1}", "activation/tanh_approx/f64");
    let ns = min_ns(|k| {
        black_box(libm::tanh(black_box(xs[k])));
    });
    println!("{:<44} {ns:8.1}", "activation/libm_tanh/f64");
    for kind in ModelKind::ALL {
        aero(&format!("aero/{}/f64", kind.name()), aero_set_f64(), kind);
        aero(&format!("aero/{}/f32", kind.name()), aero_set_f32(), kind);
    }
}
