//! One RK4 step of the whole aircraft (strip aerodynamics with Goman-Khrabrov separation lag
//! on every strip, fuselage, engine, quaternion rigid body), f64 and f32.
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use hialpha_core::aircraft::{data, AeroMode, Aircraft};

fn bench(c: &mut Criterion) {
    let ac = Aircraft::new(data::generic_fighter::<f64>(), AeroMode::Unsteady).unwrap();
    let t = ac.trim_level(140.0, 1000.0, 0.0, 0).unwrap();
    let mut s = t.state;
    let mut ctl = t.controls;
    ctl.elevator_rad -= 0.01;
    c.bench_function("aircraft_rk4_step_unsteady_f64", |b| {
        b.iter(|| {
            let _ = ac.step(black_box(&mut s), black_box(&ctl), black_box(0.005));
            // Stay near the trim point so every iteration does the same work.
            if s.time_s > 1.0 {
                s = t.state;
            }
        })
    });
    let ac32 = Aircraft::new(data::generic_fighter::<f32>(), AeroMode::Unsteady).unwrap();
    let t32 = ac32.trim_level(140.0, 1000.0, 0.0, 0).unwrap();
    let mut s32 = t32.state;
    c.bench_function("aircraft_rk4_step_unsteady_f32", |b| {
        b.iter(|| {
            let _ = ac32.step(
                black_box(&mut s32),
                black_box(&t32.controls),
                black_box(0.005),
            );
            if s32.time_s > 1.0 {
                s32 = t32.state;
            }
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
