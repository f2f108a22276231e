//! Cost of one model step through the C ABI (`hialpha_aero_step` + `hialpha_aero_get_output`,
//! called as a C caller would, through the exported symbols) against the core's own
//! `AeroModel::step`, for each available kind and both precisions. Goal: C ABI <= 1.2x core.
//! Run: `cargo bench -p hialpha-ffi --bench step`; the ratio is printed at the end.

use criterion::{black_box, criterion_group, BenchmarkId, Criterion};
use hialpha_core::aero::{AeroInput, AeroModel, ModelKind};
use hialpha_core::default_model;
use hialpha_ffi::*;
use std::time::{Duration, Instant};

const N: usize = 64;

/// A pitch oscillation, precomputed so the loop measures the model only.
fn inputs_deg() -> Vec<[f64; 4]> {
    (0..N)
        .map(|k| {
            let t = k as f64 / N as f64 * std::f64::consts::TAU;
            [20.0 + 15.0 * t.sin(), 30.0 * t.cos(), 25.0, 2.0 * t.sin()]
        })
        .collect()
}

fn core_f64(kind: ModelKind) -> impl FnMut() -> f64 {
    let mut m = AeroModel::new(default_model::aero_set_f64(), kind).unwrap();
    let inputs: Vec<AeroInput<f64>> = inputs_deg()
        .iter()
        .map(|d| AeroInput {
            alpha_rad: d[0].to_radians(),
            q_rad_s: d[1].to_radians(),
            airspeed_m_s: d[2],
            canard_rad: d[3].to_radians(),
        })
        .collect();
    m.reset(&inputs[0]).unwrap();
    let mut k = 0;
    move || {
        k = (k + 1) % N;
        let o = m.step(black_box(&inputs[k]), black_box(0.005)).unwrap();
        o.cl
    }
}

fn ffi_f64(kind: ModelKind) -> impl FnMut() -> f64 {
    let mut m: *mut HialphaAeroModel = std::ptr::null_mut();
    // SAFETY: valid out pointer; the model is leaked on purpose (bench lifetime).
    unsafe {
        assert_eq!(hialpha_aero_create(kind as i32, &mut m), HIALPHA_OK);
        assert_eq!(hialpha_aero_reset(m, 20.0, 0.0, 25.0, 0.0), HIALPHA_OK);
    }
    let inputs = inputs_deg();
    let mut k = 0;
    let mut out = HialphaAeroOutput::default();
    move || {
        k = (k + 1) % N;
        let d = &inputs[k];
        // SAFETY: m is a live handle; out is a valid output struct.
        unsafe {
            let s = hialpha_aero_step(black_box(m), black_box(0.005), d[0], d[1], d[2], d[3]);
            debug_assert_eq!(s, HIALPHA_OK);
            hialpha_aero_get_output(m, &mut out);
        }
        out.cl
    }
}

fn core_f32(kind: ModelKind) -> impl FnMut() -> f32 {
    let mut m = AeroModel::new(default_model::aero_set_f32(), kind).unwrap();
    let inputs: Vec<AeroInput<f32>> = inputs_deg()
        .iter()
        .map(|d| AeroInput {
            alpha_rad: (d[0] as f32).to_radians(),
            q_rad_s: (d[1] as f32).to_radians(),
            airspeed_m_s: d[2] as f32,
            canard_rad: (d[3] as f32).to_radians(),
        })
        .collect();
    m.reset(&inputs[0]).unwrap();
    let mut k = 0;
    move || {
        k = (k + 1) % N;
        m.step(black_box(&inputs[k]), black_box(0.005)).unwrap().cl
    }
}

fn ffi_f32(kind: ModelKind) -> impl FnMut() -> f32 {
    let mut m: *mut HialphaAeroModelF32 = std::ptr::null_mut();
    // SAFETY: as in ffi_f64.
    unsafe {
        assert_eq!(hialpha_aero_f32_create(kind as i32, &mut m), HIALPHA_OK);
        assert_eq!(hialpha_aero_f32_reset(m, 20.0, 0.0, 25.0, 0.0), HIALPHA_OK);
    }
    let inputs: Vec<[f32; 4]> = inputs_deg().iter().map(|d| d.map(|x| x as f32)).collect();
    let mut k = 0;
    let mut out = HialphaAeroOutputF32::default();
    move || {
        k = (k + 1) % N;
        let d = &inputs[k];
        // SAFETY: as in ffi_f64.
        unsafe {
            hialpha_aero_f32_step(black_box(m), black_box(0.005), d[0], d[1], d[2], d[3]);
            hialpha_aero_f32_get_output(m, &mut out);
        }
        out.cl
    }
}

fn available() -> Vec<ModelKind> {
    ModelKind::ALL
        .into_iter()
        .filter(|&k| AeroModel::new(default_model::aero_set_f64(), k).is_ok())
        .collect()
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("step");
    for kind in available() {
        let name = kind.name();
        let mut f = core_f64(kind);
        g.bench_function(BenchmarkId::new("core_f64", name), |b| b.iter(&mut f));
        let mut f = ffi_f64(kind);
        g.bench_function(BenchmarkId::new("c_abi_f64", name), |b| b.iter(&mut f));
        let mut f = core_f32(kind);
        g.bench_function(BenchmarkId::new("core_f32", name), |b| b.iter(&mut f));
        let mut f = ffi_f32(kind);
        g.bench_function(BenchmarkId::new("c_abi_f32", name), |b| b.iter(&mut f));
    }
    g.finish();
}

/// Interleaved timing of core vs C ABI (many alternating rounds, median per-step time), so the
/// printed ratio is robust to the load of a shared machine.
fn ratio<A: FnMut() -> R, B: FnMut() -> R, R>(mut core: A, mut abi: B) -> (f64, f64) {
    let per = |f: &mut dyn FnMut() -> R| {
        let t = Instant::now();
        for _ in 0..2000 {
            black_box(f());
        }
        t.elapsed().as_secs_f64() / 2000.0
    };
    let (mut a, mut b) = (Vec::new(), Vec::new());
    let until = Instant::now() + Duration::from_millis(1500);
    while Instant::now() < until {
        a.push(per(&mut core));
        b.push(per(&mut abi));
    }
    a.sort_by(f64::total_cmp);
    b.sort_by(f64::total_cmp);
    (a[a.len() / 2], b[b.len() / 2])
}

fn summary() {
    println!("\nC ABI step / core step (median of interleaved rounds; goal <= 1.2):");
    for kind in available() {
        let (c, f) = ratio(core_f64(kind), ffi_f64(kind));
        println!(
            "  {:<13} f64: core {:7.1} ns, C ABI {:7.1} ns, ratio {:.3}",
            kind.name(),
            c * 1e9,
            f * 1e9,
            f / c
        );
        let (c, f) = ratio(core_f32(kind), ffi_f32(kind));
        println!(
            "  {:<13} f32: core {:7.1} ns, C ABI {:7.1} ns, ratio {:.3}",
            kind.name(),
            c * 1e9,
            f * 1e9,
            f / c
        );
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(2));
    targets = bench
}

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
    summary();
}
