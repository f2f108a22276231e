//! Times hialpha's whole-aircraft RK4 step (unsteady strip aerodynamics) over N steps and prints
//! microseconds per step on one line: `hialpha_us_per_step <value>`.
use hialpha_core::aircraft::{data, AeroMode, Aircraft};
use std::time::Instant;

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(200_000);
    let ac = Aircraft::new(data::generic_fighter::<f64>(), AeroMode::Unsteady).expect("data");
    let t = ac.trim_level(140.0, 1000.0, 0.0, 0).expect("trim");
    let mut s = t.state;
    let dt = 1.0 / 120.0; // JSBSim's default rate
    let start = Instant::now();
    for k in 0..n {
        if ac.step(&mut s, &t.controls, dt).is_err() || k % 12_000 == 11_999 {
            s = t.state;
        }
    }
    let us = start.elapsed().as_secs_f64() * 1e6 / n as f64;
    println!("hialpha_us_per_step {us:.4}");
    std::hint::black_box(s);
}
