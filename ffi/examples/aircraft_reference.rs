//! The Rust core's own flights for the C comparison test (`tests/c/compare_aircraft.c`): flies
//! hialpha-core's `Aircraft` directly (not through the C ABI) through trims, an initial
//! condition, control inputs, store releases and refused steps, and prints every input and
//! every output as IEEE-754 bit patterns (16 hex digits), so that the C side replays exactly
//! the same inputs and can demand the same bits.
//!
//! Line format (`hex` = an f64's bits; `u32` in hex):
//!   `A <mode>`                                         new aircraft (0 quasi-steady, 1 unsteady)
//!   `L <airspeed> <altitude> <heading_deg> <stores> <status>`   trim level
//!   `N <airspeed> <altitude> <turn_rate_deg_s> <stores> <status>`  trim turn
//!   `I <12 hex: V alpha beta p q r phi theta psi north east alt> <stores> <4 hex controls> <status>`
//!   `C <elevator_deg> <aileron_deg> <rudder_deg> <throttle>`   set the held controls
//!   `X <mask> <status>`                                release stores
//!   `S <dt_s> <status>`                                one step
//!   `O <24 hex> <flags>`                               the outputs after the line before
//!   `O none`                                           no flight state yet
//! `status` is `ok` or the name of the error (the C test maps it to a status code). Degrees are
//! converted with `to_radians` / `to_degrees`, as the C API and `hialpha simulate` do.
//!
//! Usage: `cargo run -p hialpha-ffi --example aircraft_reference > aircraft_reference.txt`

use hialpha_core::aircraft::data::generic_fighter;
use hialpha_core::aircraft::{
    AeroMode, Aircraft, AircraftState, Controls, InitialCondition, MAX_STEP_S,
};
use hialpha_core::{Flags, StepError};
use std::fmt::Write as _;

fn hex(x: f64) -> String {
    format!("{:016x}", x.to_bits())
}

/// One flight: the aircraft, its state once started, the held controls, last step's flags.
struct Flight {
    ac: Aircraft<f64>,
    state: Option<AircraftState<f64>>,
    controls: Controls<f64>,
    flags: Flags,
    out: String,
}

impl Flight {
    fn new(mode: AeroMode, out: String) -> Flight {
        let mut f = Flight {
            ac: Aircraft::new(generic_fighter(), mode).expect("built-in data set"),
            state: None,
            controls: Controls::default(),
            flags: Flags::NONE,
            out,
        };
        let code = match mode {
            AeroMode::QuasiSteady => 0,
            AeroMode::Unsteady => 1,
        };
        writeln!(f.out, "A {code}").unwrap();
        f
    }

    /// The output line: what the C API's get_output reports.
    fn output(&mut self) {
        let Some(s) = &self.state else {
            // Not started: the C API answers HIALPHA_ERR_NOT_RESET.
            writeln!(self.out, "O none").unwrap();
            return;
        };
        let mut o = self.ac.outputs(s, &self.controls);
        o.flags |= self.flags;
        let c = self.ac.limit_controls(&self.controls);
        let d = f64::to_degrees;
        let v = [
            o.time_s,
            o.airspeed_m_s,
            d(o.alpha_rad),
            d(o.beta_rad),
            d(o.p_rad_s),
            d(o.q_rad_s),
            d(o.r_rad_s),
            d(o.phi_rad),
            d(o.theta_rad),
            d(o.psi_rad),
            o.north_m,
            o.east_m,
            o.altitude_m,
            o.nz,
            d(c.elevator_rad),
            d(c.aileron_rad),
            d(c.rudder_rad),
            c.throttle,
            o.thrust_n,
            o.spool,
            o.fuel_flow_kg_s,
            o.mach,
            o.mass_kg,
            o.wing_separation,
        ];
        let text: Vec<String> = v.iter().map(|x| hex(*x)).collect();
        writeln!(self.out, "O {} {:x}", text.join(" "), o.flags.0).unwrap();
    }

    fn trim_level(&mut self, v: f64, alt: f64, heading_deg: f64, stores: u32) {
        let r = self.ac.trim_level(v, alt, heading_deg.to_radians(), stores);
        let status = match &r {
            Ok(t) => {
                self.state = Some(t.state);
                self.controls = t.controls;
                self.flags = Flags::NONE;
                "ok"
            }
            Err(_) => "TrimFailed",
        };
        writeln!(
            self.out,
            "L {} {} {} {stores:x} {status}",
            hex(v),
            hex(alt),
            hex(heading_deg)
        )
        .unwrap();
        self.output();
    }

    fn trim_turn(&mut self, v: f64, alt: f64, rate_deg_s: f64, stores: u32) {
        let r = self.ac.trim_turn(v, alt, rate_deg_s.to_radians(), stores);
        let status = match &r {
            Ok(t) => {
                self.state = Some(t.state);
                self.controls = t.controls;
                self.flags = Flags::NONE;
                "ok"
            }
            Err(_) => "TrimFailed",
        };
        writeln!(
            self.out,
            "N {} {} {} {stores:x} {status}",
            hex(v),
            hex(alt),
            hex(rate_deg_s)
        )
        .unwrap();
        self.output();
    }

    /// `ic`: V, alpha, beta, p, q, r, phi, theta, psi (deg, deg/s), north, east, altitude.
    fn reset(&mut self, ic: [f64; 12], stores: u32, c: [f64; 4]) {
        let r = f64::to_radians;
        let core_ic = InitialCondition {
            airspeed_m_s: ic[0],
            alpha_rad: r(ic[1]),
            beta_rad: r(ic[2]),
            rates_rad_s: [r(ic[3]), r(ic[4]), r(ic[5])],
            phi_rad: r(ic[6]),
            theta_rad: r(ic[7]),
            psi_rad: r(ic[8]),
            north_m: ic[9],
            east_m: ic[10],
            altitude_m: ic[11],
            stores_attached: stores,
        };
        let controls = deg_controls(c);
        let s = self
            .ac
            .initial_state(&core_ic, &controls)
            .expect("finite initial condition");
        self.state = Some(s);
        self.controls = controls;
        self.flags = Flags::NONE;
        let ict: Vec<String> = ic.iter().map(|x| hex(*x)).collect();
        let ct: Vec<String> = c.iter().map(|x| hex(*x)).collect();
        writeln!(
            self.out,
            "I {} {stores:x} {} ok",
            ict.join(" "),
            ct.join(" ")
        )
        .unwrap();
        self.output();
    }

    fn set_controls(&mut self, c: [f64; 4]) {
        self.controls = deg_controls(c);
        let ct: Vec<String> = c.iter().map(|x| hex(*x)).collect();
        writeln!(self.out, "C {}", ct.join(" ")).unwrap();
    }

    fn release(&mut self, mask: u32) {
        let s = self.state.as_mut().expect("flying");
        self.ac
            .release_stores(s, mask)
            .expect("stores of the data set");
        writeln!(self.out, "X {mask:x} ok").unwrap();
        self.output();
    }

    fn step(&mut self, dt: f64) {
        let s = self.state.as_mut().expect("flying");
        let status = match self.ac.step(s, &self.controls, dt) {
            Ok(f) => {
                self.flags = f;
                "ok".to_string()
            }
            Err(e @ (StepError::InvalidStepSize | StepError::NonFiniteInput)) => format!("{e:?}"),
            Err(e) => panic!("unexpected step error {e:?}"),
        };
        writeln!(self.out, "S {} {status}", hex(dt)).unwrap();
        self.output();
    }
}

fn deg_controls(c: [f64; 4]) -> Controls<f64> {
    Controls {
        elevator_rad: c[0].to_radians(),
        aileron_rad: c[1].to_radians(),
        rudder_rad: c[2].to_radians(),
        throttle: c[3],
    }
}

fn main() {
    let dt = 5e-3;
    let mut out = String::new();

    // 1. Unsteady strips, level trim with all four stores, then a Cobra-like pull with full
    // throttle, an asymmetric release of the two left stores, aileron and rudder, recovery.
    let mut f = Flight::new(AeroMode::Unsteady, out);
    f.trim_level(150.0, 3000.0, 30.0, 0b1111);
    let trim = f.controls;
    let (e0, t0) = (trim.elevator_rad.to_degrees(), trim.throttle);
    for k in 0..800 {
        let t = k as f64 * dt;
        if k == 100 {
            f.set_controls([-30.0, 0.0, 0.0, 1.0]);
        }
        if k == 300 {
            f.set_controls([e0, 4.0, -3.0, t0]);
        }
        if k == 500 {
            f.release(0b0011);
        }
        if k == 600 {
            f.set_controls([e0 + 2.0 * (t - 3.0), -2.0, 40.0, 0.2]); // rudder beyond its travel
        }
        f.step(dt);
    }
    // Refused steps leave everything as it was (the outputs repeat).
    f.step(0.0);
    f.step(-dt);
    f.step(MAX_STEP_S * 1.5);
    f.step(f64::NAN);
    f.step(MAX_STEP_S); // the largest accepted step
    out = f.out;

    // 2. Quasi-steady strips: a steady turn to the right, held for 1 s.
    let mut f = Flight::new(AeroMode::QuasiSteady, out);
    f.trim_level(20.0, 3000.0, 0.0, 0); // far too slow to fly level: no trim
    f.trim_turn(180.0, 2000.0, 8.0, 0);
    for _ in 0..200 {
        f.step(dt);
    }
    out = f.out;

    // 3. Unsteady strips from a given condition: nose high at low speed (tail slide entry)
    // with rates, idle power, then a push.
    let mut f = Flight::new(AeroMode::Unsteady, out);
    f.reset(
        [
            40.0, 60.0, 5.0, 10.0, -5.0, 3.0, 10.0, 75.0, 90.0, 100.0, -50.0, 4000.0,
        ],
        0b0100,
        [-5.0, 0.0, 0.0, 0.0],
    );
    for k in 0..400 {
        if k == 200 {
            f.set_controls([10.0, 0.0, 0.0, 0.5]);
        }
        f.step(dt);
    }
    out = f.out;
    print!("{out}");
}
