//! The Rust core's own answers for the C comparison test (`tests/c/compare_core.c`): runs
//! every model kind of hialpha-core's default set directly through `AeroModel` (not through
//! the C ABI), in f64 and in f32, over fixed input sequences, and prints inputs and outputs
//! as IEEE-754 bit patterns so that the C side can replay exactly the same inputs.
//!
//! Line format (hex = the float's bits, 16 digits for f64, 8 for f32; `-` = keep default):
//!   `P <bits 64|32> <kind> <tau1|-> <tau2|-> <reference_length_m|->`  new model + overrides
//!   `U <bits> <kind>`                              the default set lacks this kind
//!   `R <alpha_deg> <q_deg_s> <airspeed_m_s> <canard_deg> <status> <cl> <cd> <cm> <x_sep> <flags>`
//!   `S <dt_s> <alpha_deg> <q_deg_s> <airspeed_m_s> <canard_deg> <status> <cl> ... <flags>`
//! `status` is `ok` or the core's `StepError` variant name; after an error the outputs are the
//! model's current (unchanged) ones. Degrees are converted with `to_radians`.
//!
//! Usage: `cargo run -p hialpha-ffi --example core_reference > reference.txt`

use hialpha_core::aero::{AeroInput, AeroModel, AeroModelSet, AeroOutput, ModelKind};
use hialpha_core::{default_model, Real, StepError};
use std::f64::consts::PI;
use std::fmt::Write as _;

trait Prec: Real {
    const BITS: u32;
    fn set() -> &'static AeroModelSet<'static, Self>;
    fn rad(self) -> Self;
    fn hex(self) -> String;
}
impl Prec for f64 {
    const BITS: u32 = 64;
    fn set() -> &'static AeroModelSet<'static, f64> {
        default_model::aero_set_f64()
    }
    fn rad(self) -> f64 {
        self.to_radians()
    }
    fn hex(self) -> String {
        format!("{:016x}", self.to_bits())
    }
}
impl Prec for f32 {
    const BITS: u32 = 32;
    fn set() -> &'static AeroModelSet<'static, f32> {
        default_model::aero_set_f32()
    }
    fn rad(self) -> f32 {
        self.to_radians()
    }
    fn hex(self) -> String {
        format!("{:08x}", self.to_bits())
    }
}

/// Inputs in degrees, as the C API takes them.
#[derive(Clone, Copy)]
struct Deg {
    alpha: f64,
    q: f64,
    v: f64,
    canard: f64,
}

fn status(r: Result<(), StepError>) -> String {
    match r {
        Ok(()) => "ok".into(),
        Err(e) => format!("{e:?}"),
    }
}

fn outputs<F: Prec>(o: &AeroOutput<F>) -> String {
    format!(
        "{} {} {} {} {:x}",
        o.cl.hex(),
        o.cd.hex(),
        o.cm.hex(),
        o.x_sep.hex(),
        o.flags.0
    )
}

/// One scenario: optional overrides, a reset, then `steps` (dt, flow) pairs.
struct Scenario {
    tau1: Option<f64>,
    tau2: Option<f64>,
    c_m: Option<f64>,
    reset: Deg,
    steps: Vec<(f64, Deg)>,
}

fn run<F: Prec>(kind: ModelKind, sc: &Scenario, out: &mut String) {
    let opt = |v: Option<f64>| v.map_or("-".to_string(), |x| F::from_f64(x).hex());
    let Ok(mut m) = AeroModel::new(F::set(), kind) else {
        writeln!(out, "U {} {}", F::BITS, kind as u8).unwrap();
        return;
    };
    writeln!(
        out,
        "P {} {} {} {} {}",
        F::BITS,
        kind as u8,
        opt(sc.tau1),
        opt(sc.tau2),
        opt(sc.c_m)
    )
    .unwrap();
    if let Some(t) = sc.tau1 {
        m.set_tau1(F::from_f64(t)).unwrap();
    }
    if let Some(t) = sc.tau2 {
        m.set_tau2(F::from_f64(t)).unwrap();
    }
    if let Some(c) = sc.c_m {
        m.set_reference_length_m(F::from_f64(c)).unwrap();
    }
    let conv = |d: Deg| {
        let (a, q, v, c) = (
            F::from_f64(d.alpha),
            F::from_f64(d.q),
            F::from_f64(d.v),
            F::from_f64(d.canard),
        );
        let input = AeroInput {
            alpha_rad: a.rad(),
            q_rad_s: q.rad(),
            airspeed_m_s: v,
            canard_rad: c.rad(),
        };
        (
            format!("{} {} {} {}", a.hex(), q.hex(), v.hex(), c.hex()),
            input,
        )
    };
    let (text, input) = conv(sc.reset);
    let s = status(m.reset(&input).map(|_| ()));
    writeln!(out, "R {text} {s} {}", outputs(&m.output())).unwrap();
    for &(dt, d) in &sc.steps {
        let dt = F::from_f64(dt);
        let (text, input) = conv(d);
        let s = status(m.step(&input, dt).map(|_| ()));
        writeln!(out, "S {} {text} {s} {}", dt.hex(), outputs(&m.output())).unwrap();
    }
}

fn scenarios() -> Vec<Scenario> {
    // A: default parameters, an oscillation through stall with airspeed and canard changes,
    // and refused steps in the middle (NaN/inf inputs, bad step sizes).
    let mut a = Vec::new();
    for k in 1..=300 {
        let t = 0.005 * k as f64;
        let w = 2.0 * PI * 1.2;
        let mut d = Deg {
            alpha: 20.0 + 18.0 * (w * t).sin(),
            q: (18.0 * w * (w * t).cos()),
            v: 25.0 + 3.0 * (2.0 * PI * 0.7 * t).sin(),
            canard: 6.0 * (2.0 * PI * 0.9 * t).sin(),
        };
        let mut dt = 0.005;
        match k {
            60 => d.alpha = f64::NAN,
            61 => d.q = f64::INFINITY,
            62 => dt = 0.0,
            63 => dt = -1e-3,
            64 => d.v = f64::NAN,
            65 => d.canard = f64::NEG_INFINITY,
            66 => dt = f64::NAN,
            _ => {}
        }
        a.push((dt, d));
    }
    // B: overridden tau1, tau2 and reference length; a ramp down out of the tables' range
    // (alpha below -10 deg) and single samples at 95 deg and at 0.2 m/s (flagged results).
    let mut b = Vec::new();
    for k in 1..=200 {
        let mut d = Deg {
            alpha: 40.0 - 0.3 * k as f64,
            q: -30.0,
            v: 12.0,
            canard: -3.0,
        };
        if k == 120 {
            d.alpha = 95.0;
        }
        if k == 150 {
            d.v = 0.2;
        }
        b.push((0.01, d));
    }
    vec![
        Scenario {
            tau1: None,
            tau2: None,
            c_m: None,
            reset: Deg {
                alpha: 5.0,
                q: 0.0,
                v: 25.0,
                canard: 0.0,
            },
            steps: a,
        },
        Scenario {
            tau1: Some(2.0),
            tau2: Some(0.5),
            c_m: Some(0.4),
            reset: Deg {
                alpha: 40.0,
                q: 0.0,
                v: 12.0,
                canard: -3.0,
            },
            steps: b,
        },
    ]
}

fn main() {
    let mut out = String::new();
    for sc in scenarios() {
        for kind in ModelKind::ALL {
            run::<f64>(kind, &sc, &mut out);
            run::<f32>(kind, &sc, &mut out);
        }
    }
    print!("{out}");
}
