//! Drives the aircraft C API with arbitrary call sequences: up to three live aircraft (heap or
//! caller storage), trims, resets, controls and steps with arbitrary float bits, store
//! releases with arbitrary masks, snapshots moved between aircraft, corrupted or made of
//! arbitrary bytes, dead handles. Checks on every call:
//! - no crash, no sanitizer report, no leak (every heap aircraft is destroyed at the end);
//! - the status is a defined code and never HIALPHA_ERR_INTERNAL (a caught panic);
//! - a refused call leaves the snapshot bytes (state, controls, flags) unchanged;
//! - a flight started by a trim or a reset with physical values, flown with physical controls
//!   and steps, has finite outputs;
//! - a snapshot accepted by `set_snapshot` is saved back byte for byte.
#![no_main]

use hialpha_ffi::*;
use libfuzzer_sys::arbitrary::{self, Arbitrary};
use libfuzzer_sys::fuzz_target;

#[derive(Arbitrary, Debug)]
enum Op {
    Create {
        mode: i8,
        heap: bool,
    },
    End {
        slot: u8,
    },
    TrimLevel {
        slot: u8,
        v: u8,
        alt: u8,
        heading: i8,
        stores: u8,
    },
    TrimTurn {
        slot: u8,
        v: u8,
        rate: i8,
        stores: u8,
    },
    RawTrim {
        slot: u8,
        x: [f64; 3],
        stores: u32,
        turn: bool,
    },
    Reset {
        slot: u8,
        ic: [i16; 12],
        stores: u8,
        c: [i8; 4],
    },
    RawReset {
        slot: u8,
        ic: [f64; 12],
        stores: u32,
        c: [f64; 4],
    },
    Controls {
        slot: u8,
        c: [i8; 4],
    },
    RawControls {
        slot: u8,
        c: [f64; 4],
    },
    Step {
        slot: u8,
        dt_ms: u8,
        n: u8,
    },
    RawStep {
        slot: u8,
        dt: f64,
    },
    Release {
        slot: u8,
        mask: u32,
    },
    MoveSnapshot {
        from: u8,
        to: u8,
        flip: Option<(u16, u8)>,
    },
    RawSnapshot {
        slot: u8,
        bytes: Vec<u8>,
    },
}

#[derive(Clone, Copy)]
struct Slot {
    ptr: *mut HialphaAircraft,
    heap: bool,
    dead: bool,
    /// Started by a trim or reset with physical values and flown physically since.
    physical: bool,
}

const STORAGE_WORDS: usize = HIALPHA_AIRCRAFT_STORAGE_MAX_SIZE / 8;

fn check_code(s: HialphaStatus) {
    assert!(
        (HIALPHA_OK..=HIALPHA_STATUS_MAX).contains(&s) && s != HIALPHA_ERR_INTERNAL,
        "status {s} is undefined or internal"
    );
}

unsafe fn snapshot(s: &Slot) -> Option<Vec<u8>> {
    let mut buf = vec![0u8; HIALPHA_AIRCRAFT_SNAPSHOT_SIZE];
    // SAFETY: s.ptr is a handle made here (possibly dead, its storage still owned).
    let st = unsafe { hialpha_aircraft_get_snapshot(s.ptr, buf.as_mut_ptr(), buf.len()) };
    check_code(st);
    (st == HIALPHA_OK).then_some(buf)
}

/// Run `call`; a refused call must leave the snapshot as it was.
unsafe fn guarded(s: &Slot, call: impl FnOnce() -> HialphaStatus) -> HialphaStatus {
    // SAFETY: forwarded.
    let before = if s.dead { None } else { unsafe { snapshot(s) } };
    let st = call();
    check_code(st);
    if s.dead {
        assert_eq!(st, HIALPHA_ERR_INVALID_HANDLE);
    } else if st != HIALPHA_OK {
        // SAFETY: forwarded.
        assert_eq!(
            unsafe { snapshot(s) },
            before,
            "refused call changed the flight"
        );
    }
    st
}

unsafe fn check_physical_output(s: &Slot) {
    if s.dead || !s.physical {
        return;
    }
    let mut o = HialphaAircraftOutput::default();
    // SAFETY: a live handle made here.
    let st = unsafe { hialpha_aircraft_get_output(s.ptr, &mut o) };
    check_code(st);
    if st == HIALPHA_OK {
        let f = [
            o.t_s,
            o.airspeed_m_s,
            o.alpha_deg,
            o.beta_deg,
            o.p_deg_s,
            o.q_deg_s,
            o.r_deg_s,
            o.phi_deg,
            o.theta_deg,
            o.psi_deg,
            o.north_m,
            o.east_m,
            o.altitude_m,
            o.nz,
            o.thrust_n,
            o.spool,
            o.mach,
            o.mass_kg,
            o.wing_separation,
        ];
        assert!(f.iter().all(|x| x.is_finite()), "non-finite output {o:?}");
    }
}

fn pick(slots: &[Slot], i: u8) -> Option<usize> {
    (!slots.is_empty()).then(|| i as usize % slots.len())
}

fn deg_controls(c: [i8; 4]) -> [f64; 4] {
    [
        f64::from(c[0]) * 0.5,
        f64::from(c[1]) * 0.5,
        f64::from(c[2]) * 0.5,
        f64::from(c[3]) / 100.0,
    ]
}

fuzz_target!(|ops: Vec<Op>| {
    let mut slots: Vec<Slot> = Vec::new();
    let mut storages: Vec<Box<[u64; STORAGE_WORDS]>> = Vec::new();
    for op in ops.into_iter().take(48) {
        // SAFETY: every pointer passed is NULL, a handle made here, or storage owned here.
        unsafe {
            match op {
                Op::Create { mode, heap } => {
                    if slots.len() >= 3 {
                        continue;
                    }
                    let mode = i32::from(mode % 3);
                    let mut p: *mut HialphaAircraft = std::ptr::null_mut();
                    let st = if heap {
                        hialpha_aircraft_create(mode, &mut p)
                    } else {
                        storages.push(Box::new([0u64; STORAGE_WORDS]));
                        let b = storages
                            .last_mut()
                            .map_or(std::ptr::null_mut(), |b| b.as_mut_ptr());
                        hialpha_aircraft_init(mode, b.cast(), STORAGE_WORDS * 8, &mut p)
                    };
                    check_code(st);
                    assert_eq!(st == HIALPHA_OK, mode == 0 || mode == 1);
                    assert_eq!(p.is_null(), st != HIALPHA_OK);
                    if !p.is_null() {
                        slots.push(Slot {
                            ptr: p,
                            heap,
                            dead: false,
                            physical: false,
                        });
                    }
                }
                Op::End { slot } => {
                    let Some(i) = pick(&slots, slot) else {
                        continue;
                    };
                    let s = slots[i];
                    if s.dead {
                        continue; // a dead heap handle's memory is gone
                    }
                    let st = if s.heap {
                        hialpha_aircraft_destroy(s.ptr)
                    } else {
                        hialpha_aircraft_deinit(s.ptr)
                    };
                    assert_eq!(st, HIALPHA_OK);
                    if s.heap {
                        slots.remove(i);
                    } else {
                        slots[i].dead = true;
                        assert_eq!(
                            hialpha_aircraft_step(s.ptr, 0.005),
                            HIALPHA_ERR_INVALID_HANDLE
                        );
                    }
                }
                Op::TrimLevel {
                    slot,
                    v,
                    alt,
                    heading,
                    stores,
                } => {
                    let Some(i) = pick(&slots, slot) else {
                        continue;
                    };
                    let s = slots[i];
                    let (v, alt) = (60.0 + 2.0 * f64::from(v), 20.0 * f64::from(alt));
                    let st = guarded(&s, || {
                        hialpha_aircraft_trim_level(
                            s.ptr,
                            v,
                            alt,
                            f64::from(heading) * 2.0,
                            u32::from(stores % 16),
                        )
                    });
                    if st == HIALPHA_OK {
                        slots[i].physical = true;
                    }
                }
                Op::TrimTurn {
                    slot,
                    v,
                    rate,
                    stores,
                } => {
                    let Some(i) = pick(&slots, slot) else {
                        continue;
                    };
                    let s = slots[i];
                    let v = 80.0 + 2.0 * f64::from(v);
                    let st = guarded(&s, || {
                        hialpha_aircraft_trim_turn(
                            s.ptr,
                            v,
                            3000.0,
                            f64::from(rate) * 0.25,
                            u32::from(stores % 16),
                        )
                    });
                    if st == HIALPHA_OK {
                        slots[i].physical = true;
                    }
                }
                Op::RawTrim {
                    slot,
                    x,
                    stores,
                    turn,
                } => {
                    let Some(i) = pick(&slots, slot) else {
                        continue;
                    };
                    let s = slots[i];
                    let st = guarded(&s, || {
                        if turn {
                            hialpha_aircraft_trim_turn(s.ptr, x[0], x[1], x[2], stores)
                        } else {
                            hialpha_aircraft_trim_level(s.ptr, x[0], x[1], x[2], stores)
                        }
                    });
                    if st == HIALPHA_OK {
                        slots[i].physical = false; // arbitrary magnitudes
                    }
                }
                Op::Reset {
                    slot,
                    ic,
                    stores,
                    c,
                } => {
                    let Some(i) = pick(&slots, slot) else {
                        continue;
                    };
                    let s = slots[i];
                    // Physical ranges: V 0..327 m/s, angles +-327 deg, rates +-327 deg/s,
                    // positions +-3.3 km, altitude 0..6.5 km.
                    let f = |k: usize| f64::from(ic[k]) / 100.0;
                    let init = HialphaAircraftInitialCondition {
                        airspeed_m_s: f(0).abs(),
                        alpha_deg: f(1),
                        beta_deg: f(2),
                        p_deg_s: f(3),
                        q_deg_s: f(4),
                        r_deg_s: f(5),
                        phi_deg: f(6),
                        theta_deg: f(7),
                        psi_deg: f(8),
                        north_m: f(9) * 10.0,
                        east_m: f(10) * 10.0,
                        altitude_m: f(11).abs() * 20.0,
                        stores_attached: u32::from(stores % 16),
                    };
                    let d = deg_controls(c);
                    let ctl = HialphaAircraftControls {
                        elevator_deg: d[0],
                        aileron_deg: d[1],
                        rudder_deg: d[2],
                        throttle: d[3],
                    };
                    let st = guarded(&s, || hialpha_aircraft_reset(s.ptr, &init, &ctl));
                    if st == HIALPHA_OK {
                        slots[i].physical = true;
                    }
                }
                Op::RawReset {
                    slot,
                    ic,
                    stores,
                    c,
                } => {
                    let Some(i) = pick(&slots, slot) else {
                        continue;
                    };
                    let s = slots[i];
                    let init = HialphaAircraftInitialCondition {
                        airspeed_m_s: ic[0],
                        alpha_deg: ic[1],
                        beta_deg: ic[2],
                        p_deg_s: ic[3],
                        q_deg_s: ic[4],
                        r_deg_s: ic[5],
                        phi_deg: ic[6],
                        theta_deg: ic[7],
                        psi_deg: ic[8],
                        north_m: ic[9],
                        east_m: ic[10],
                        altitude_m: ic[11],
                        stores_attached: stores,
                    };
                    let ctl = HialphaAircraftControls {
                        elevator_deg: c[0],
                        aileron_deg: c[1],
                        rudder_deg: c[2],
                        throttle: c[3],
                    };
                    let st = guarded(&s, || hialpha_aircraft_reset(s.ptr, &init, &ctl));
                    if st == HIALPHA_OK {
                        slots[i].physical = false;
                    }
                }
                Op::Controls { slot, c } => {
                    let Some(i) = pick(&slots, slot) else {
                        continue;
                    };
                    let s = slots[i];
                    let d = deg_controls(c);
                    guarded(&s, || {
                        hialpha_aircraft_set_controls(s.ptr, d[0], d[1], d[2], d[3])
                    });
                }
                Op::RawControls { slot, c } => {
                    let Some(i) = pick(&slots, slot) else {
                        continue;
                    };
                    let s = slots[i];
                    let st = guarded(&s, || {
                        hialpha_aircraft_set_controls(s.ptr, c[0], c[1], c[2], c[3])
                    });
                    if st == HIALPHA_OK && c.iter().any(|x| x.abs() > 1e6) {
                        slots[i].physical = false;
                    }
                }
                Op::Step { slot, dt_ms, n } => {
                    let Some(i) = pick(&slots, slot) else {
                        continue;
                    };
                    let s = slots[i];
                    let dt = f64::from(dt_ms % 50 + 1) * 1e-3;
                    for _ in 0..(n % 16) {
                        guarded(&s, || hialpha_aircraft_step(s.ptr, dt));
                    }
                    check_physical_output(&s);
                }
                Op::RawStep { slot, dt } => {
                    let Some(i) = pick(&slots, slot) else {
                        continue;
                    };
                    let s = slots[i];
                    let st = guarded(&s, || hialpha_aircraft_step(s.ptr, dt));
                    if st == HIALPHA_OK {
                        check_physical_output(&s);
                    }
                }
                Op::Release { slot, mask } => {
                    let Some(i) = pick(&slots, slot) else {
                        continue;
                    };
                    let s = slots[i];
                    guarded(&s, || hialpha_aircraft_release_stores(s.ptr, mask));
                    check_physical_output(&s);
                }
                Op::MoveSnapshot { from, to, flip } => {
                    let (Some(a), Some(b)) = (pick(&slots, from), pick(&slots, to)) else {
                        continue;
                    };
                    let (sa, sb) = (slots[a], slots[b]);
                    if sa.dead {
                        continue;
                    }
                    let Some(mut bytes) = snapshot(&sa) else {
                        continue;
                    };
                    if let Some((at, bit)) = flip {
                        let at = at as usize % bytes.len();
                        bytes[at] ^= 1 << (bit % 8);
                    }
                    let st = guarded(&sb, || {
                        hialpha_aircraft_set_snapshot(sb.ptr, bytes.as_ptr(), bytes.len())
                    });
                    if st == HIALPHA_OK {
                        assert_eq!(
                            snapshot(&sb).as_deref(),
                            Some(&bytes[..]),
                            "restore is not canonical"
                        );
                        slots[b].physical = sa.physical && flip.is_none();
                    }
                }
                Op::RawSnapshot { slot, bytes } => {
                    let Some(i) = pick(&slots, slot) else {
                        continue;
                    };
                    let s = slots[i];
                    let st = guarded(&s, || {
                        hialpha_aircraft_set_snapshot(s.ptr, bytes.as_ptr(), bytes.len())
                    });
                    if st == HIALPHA_OK {
                        assert_eq!(
                            snapshot(&s).as_deref(),
                            Some(&bytes[..]),
                            "restore is not canonical"
                        );
                        slots[i].physical = false;
                    }
                }
            }
        }
    }
    for s in slots {
        if s.heap && !s.dead {
            // SAFETY: a live heap handle made here.
            assert_eq!(unsafe { hialpha_aircraft_destroy(s.ptr) }, HIALPHA_OK);
        }
    }
});
