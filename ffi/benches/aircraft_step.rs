//! Cost of one aircraft step through the C ABI (`hialpha_aircraft_set_controls` +
//! `hialpha_aircraft_step`, called through the exported symbols as a C caller would) against
//! the core's own `Aircraft::step` with the same controls, unsteady strips, 5 ms steps, from
//! the level trim at 150 m/s, 3000 m with small control oscillations (rolled back to the trim
//! every 1000 steps in both, so the two fly the same states).
//! Run: `cargo bench -p hialpha-ffi --bench aircraft_step`; the ratio is printed at the end.

use criterion::{black_box, criterion_group, Criterion};
use hialpha_core::aircraft::data::generic_fighter;
use hialpha_core::aircraft::{AeroMode, Aircraft, Controls};
use hialpha_ffi::*;
use std::time::{Duration, Instant};

const N: usize = 1000;
const DT: f64 = 0.005;

/// Control deflections (deg) and throttle around the trim, precomputed.
fn controls_deg(trim_elevator_deg: f64, trim_throttle: f64) -> Vec<[f64; 4]> {
    (0..N)
        .map(|k| {
            let t = k as f64 * DT;
            [
                trim_elevator_deg - 2.0 * (3.0 * t).sin(),
                3.0 * (2.0 * t).sin(),
                1.5 * t.cos(),
                trim_throttle,
            ]
        })
        .collect()
}

fn core_step() -> impl FnMut() -> f64 {
    let ac = Aircraft::<f64>::new(generic_fighter(), AeroMode::Unsteady).unwrap();
    let trim = ac.trim_level(150.0, 3000.0, 0.0, 0).unwrap();
    let cs: Vec<Controls<f64>> = controls_deg(
        trim.controls.elevator_rad.to_degrees(),
        trim.controls.throttle,
    )
    .iter()
    .map(|d| Controls {
        elevator_rad: d[0].to_radians(),
        aileron_rad: d[1].to_radians(),
        rudder_rad: d[2].to_radians(),
        throttle: d[3],
    })
    .collect();
    let mut s = trim.state;
    let mut k = 0;
    move || {
        if k == N {
            k = 0;
            s = trim.state;
        }
        let f = ac.step(&mut s, black_box(&cs[k]), black_box(DT)).unwrap();
        k += 1;
        f.0 as f64
    }
}

fn ffi_step() -> impl FnMut() -> f64 {
    let mut ac: *mut HialphaAircraft = std::ptr::null_mut();
    let mut trim = HialphaAircraftControls::default();
    let mut snap = vec![0u8; HIALPHA_AIRCRAFT_SNAPSHOT_SIZE];
    // SAFETY: valid out pointers; the aircraft is leaked on purpose (bench lifetime).
    unsafe {
        assert_eq!(
            hialpha_aircraft_create(HIALPHA_AIRCRAFT_AERO_UNSTEADY, &mut ac),
            HIALPHA_OK
        );
        assert_eq!(
            hialpha_aircraft_trim_level(ac, 150.0, 3000.0, 0.0, 0),
            HIALPHA_OK
        );
        assert_eq!(hialpha_aircraft_get_controls(ac, &mut trim), HIALPHA_OK);
        assert_eq!(
            hialpha_aircraft_get_snapshot(ac, snap.as_mut_ptr(), snap.len()),
            HIALPHA_OK
        );
    }
    let cs = controls_deg(trim.elevator_deg, trim.throttle);
    let mut k = 0;
    move || {
        // SAFETY: ac is a live handle; snap holds a snapshot of it.
        unsafe {
            if k == N {
                k = 0;
                let s = hialpha_aircraft_set_snapshot(ac, snap.as_ptr(), snap.len());
                debug_assert_eq!(s, HIALPHA_OK);
            }
            let d = &cs[k];
            let s = hialpha_aircraft_set_controls(black_box(ac), d[0], d[1], d[2], d[3]);
            debug_assert_eq!(s, HIALPHA_OK);
            let s = hialpha_aircraft_step(black_box(ac), black_box(DT));
            debug_assert_eq!(s, HIALPHA_OK);
            k += 1;
            s as f64
        }
    }
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("aircraft_step");
    let mut core = core_step();
    g.bench_function("core", |b| b.iter(&mut core));
    let mut abi = ffi_step();
    g.bench_function("c_abi", |b| b.iter(&mut abi));
    g.finish();
}

/// Median per-step times of interleaved rounds of `N` steps (core, then C ABI), so that both
/// see the same machine load.
fn ratio(mut core: impl FnMut() -> f64, mut abi: impl FnMut() -> f64) -> (f64, f64) {
    let per = |f: &mut dyn FnMut() -> f64| {
        let t0 = Instant::now();
        let mut sink = 0.0;
        for _ in 0..N {
            sink += f();
        }
        black_box(sink);
        t0.elapsed().as_secs_f64() / N as f64
    };
    let (mut a, mut b) = (Vec::new(), Vec::new());
    let until = Instant::now() + Duration::from_secs(3);
    while Instant::now() < until {
        a.push(per(&mut core));
        b.push(per(&mut abi));
    }
    a.sort_by(f64::total_cmp);
    b.sort_by(f64::total_cmp);
    (a[a.len() / 2], b[b.len() / 2])
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(3));
    targets = bench
}

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
    let (c, f) = ratio(core_step(), ffi_step());
    println!(
        "\naircraft step, C ABI (set_controls + step) / core (median of interleaved rounds): core {:.2} us, C ABI {:.2} us, ratio {:.3}",
        c * 1e6,
        f * 1e6,
        f / c
    );
}
