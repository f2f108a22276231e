//! Cost of a 1 ms communication step through the FMI C entry point against the core's own
//! `AeroModel::step` (goal: at most 1.5x). The FMU function is called through its
//! `fmi2DoStepTYPE` function pointer, as an importer calls it after dlsym, and both sides step
//! the same state-space model with the same held input.
//!
//! Run: `cargo bench -p hialpha-fmu --bench do_step`. The ratio is printed at the end.
use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{criterion_group, Criterion};
use hialpha_core::aero::{AeroInput, AeroModel, ModelKind};
use hialpha_fmu::fmi2::*;
use hialpha_fmu::fmi2_types::*;
use hialpha_fmu::variables::vr;

const H: f64 = 1e-3;

fn input() -> AeroInput<f64> {
    AeroInput {
        alpha_rad: 25f64.to_radians(),
        q_rad_s: 0.0,
        airspeed_m_s: 30.0,
        canard_rad: 0.0,
    }
}

fn core_model() -> AeroModel<'static, f64> {
    let mut m = AeroModel::new(
        hialpha_core::default_model::aero_set_f64(),
        ModelKind::StateSpace,
    )
    .unwrap();
    m.reset(&AeroInput {
        alpha_rad: 20f64.to_radians(),
        ..input()
    })
    .unwrap();
    m
}

/// An FMU instance in Step Mode with alpha = 25 deg held (state-space model).
fn fmu_instance() -> fmi2Component {
    let cb = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
    let token = std::ffi::CString::new(hialpha_fmu::token::TOKEN).unwrap();
    // SAFETY: valid arguments per FMI 2.0; `cb` outlives the call (the FMU keeps no pointer to it).
    unsafe {
        let c = fmi2Instantiate(
            c"bench".as_ptr(),
            fmi2Type_fmi2CoSimulation,
            token.as_ptr(),
            std::ptr::null(),
            &cb,
            0,
            0,
        );
        assert!(!c.is_null());
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), 0);
        assert_eq!(fmi2EnterInitializationMode(c), 0);
        assert_eq!(
            fmi2SetReal(
                c,
                [vr::ALPHA_DEG, vr::AIRSPEED_M_S].as_ptr(),
                2,
                [20.0, 30.0].as_ptr()
            ),
            0
        );
        assert_eq!(fmi2ExitInitializationMode(c), 0);
        assert_eq!(
            fmi2SetReal(c, [vr::ALPHA_DEG].as_ptr(), 1, [25.0].as_ptr()),
            0
        );
        c
    }
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("one 1 ms step");
    g.measurement_time(Duration::from_secs(3)).sample_size(60);

    let mut m = core_model();
    let inp = input();
    g.bench_function("core AeroModel::step", |b| {
        b.iter(|| black_box(m.step(black_box(&inp), black_box(H))))
    });

    let do_step: fmi2DoStepTYPE = black_box(Some(fmi2DoStep));
    let do_step = do_step.unwrap();
    let inst = fmu_instance();
    let mut t = 0.0;
    g.bench_function("fmi2DoStep (C entry point)", |b| {
        b.iter(|| {
            // SAFETY: `inst` is a live instance in Step Mode; t is its time.
            let s = unsafe { do_step(inst, black_box(t), black_box(H), 1) };
            t += H;
            black_box(s)
        })
    });

    let set_real: fmi2SetRealTYPE = black_box(Some(fmi2SetReal));
    let get_real: fmi2GetRealTYPE = black_box(Some(fmi2GetReal));
    let (set_real, get_real) = (set_real.unwrap(), get_real.unwrap());
    let in_vr = [vr::ALPHA_DEG, vr::Q_DEG_S, vr::AIRSPEED_M_S, vr::CANARD_DEG];
    let out_vr = [vr::CL, vr::CD, vr::CM, vr::X_SEP];
    let in_v = [25.0, 0.0, 30.0, 0.0];
    let mut out = [0.0; 4];
    g.bench_function("fmi2SetReal(4) + fmi2DoStep + fmi2GetReal(4)", |b| {
        b.iter(|| {
            // SAFETY: as above; arrays of the announced length.
            unsafe {
                set_real(inst, in_vr.as_ptr(), 4, black_box(in_v.as_ptr()));
                do_step(inst, black_box(t), black_box(H), 1);
                get_real(inst, out_vr.as_ptr(), 4, out.as_mut_ptr());
            }
            t += H;
            black_box(out[0])
        })
    });
    g.finish();
    // SAFETY: `inst` is live and not used afterwards.
    unsafe { fmi2FreeInstance(inst) };
}

/// A direct side-by-side measurement for the ratio line (criterion prints the details).
fn ratio() {
    const N: usize = 2_000_000;
    let mut m = core_model();
    let inp = input();
    let inst = fmu_instance();
    let do_step = black_box(Some(fmi2DoStep as unsafe extern "C" fn(_, _, _, _) -> _)).unwrap();
    let mut best = (f64::MAX, f64::MAX);
    for _ in 0..5 {
        let t0 = Instant::now();
        for _ in 0..N {
            black_box(m.step(black_box(&inp), black_box(H)).ok());
        }
        let core_ns = t0.elapsed().as_secs_f64() * 1e9 / N as f64;
        let mut t = 0.0;
        // Bring the FMU's time in line for each round.
        let t1 = Instant::now();
        for _ in 0..N {
            // SAFETY: live instance in Step Mode.
            black_box(unsafe { do_step(inst, black_box(t), black_box(H), 1) });
            t += H;
        }
        let fmu_ns = t1.elapsed().as_secs_f64() * 1e9 / N as f64;
        best = (best.0.min(core_ns), best.1.min(fmu_ns));
        // Reset the FMU's clock for the next round.
        // SAFETY: live instance.
        unsafe {
            fmi2Reset(inst);
            fmi2SetupExperiment(inst, 0, 0.0, 0.0, 0, 0.0);
            fmi2EnterInitializationMode(inst);
            fmi2SetReal(
                inst,
                [vr::ALPHA_DEG, vr::AIRSPEED_M_S].as_ptr(),
                2,
                [20.0, 30.0].as_ptr(),
            );
            fmi2ExitInitializationMode(inst);
            fmi2SetReal(inst, [vr::ALPHA_DEG].as_ptr(), 1, [25.0].as_ptr());
        }
    }
    // SAFETY: live, not used afterwards.
    unsafe { fmi2FreeInstance(inst) };
    println!(
        "ratio (best of 5 x {N} steps): core {:.1} ns, fmi2DoStep {:.1} ns, fmi2DoStep / core = {:.2} (goal <= 1.5)",
        best.0,
        best.1,
        best.1 / best.0
    );
}

criterion_group!(benches, bench);

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
    ratio();
}
