//! Drives the C API with arbitrary call sequences: up to four live handles of either precision
//! (heap or caller storage at arbitrary offsets and sizes), steps and resets with arbitrary
//! float bits, parameter setters, snapshots moved between handles or corrupted, NULL and dead
//! handles. Checks on every call:
//! - no crash, no sanitizer report, no leak (every heap handle is destroyed at the end);
//! - the status is a defined code and never HIALPHA_ERR_INTERNAL (a caught panic);
//! - a refused step/reset/restore leaves the snapshot bytes unchanged;
//! - physical inputs (|alpha| <= 720 deg, |q| <= 1e4 deg/s, 0 <= V <= 1e3 m/s, |canard| <= 90
//!   deg, 1e-6 s <= dt <= 10 s) give finite outputs;
//! - a snapshot restored into a handle of the same kind reproduces the same snapshot.
#![no_main]

use hialpha_ffi::*;
use libfuzzer_sys::arbitrary::{self, Arbitrary};
use libfuzzer_sys::fuzz_target;

#[derive(Arbitrary, Debug, Clone, Copy)]
enum Prec {
    F64,
    F32,
}

#[derive(Arbitrary, Debug)]
enum Op {
    Create {
        prec: Prec,
        kind: i8,
    },
    Init {
        prec: Prec,
        kind: i8,
        offset: u8,
        size: u16,
    },
    Destroy {
        slot: u8,
    },
    Deinit {
        slot: u8,
    },
    Reset {
        slot: u8,
        x: [f64; 4],
    },
    Step {
        slot: u8,
        dt: f64,
        x: [f64; 4],
    },
    Physical {
        slot: u8,
        dt: u16,
        x: [i16; 4],
    },
    SetParam {
        slot: u8,
        which: u8,
        v: f64,
    },
    GetParams {
        slot: u8,
    },
    Output {
        slot: u8,
    },
    MoveSnapshot {
        from: u8,
        to: u8,
        flip_at: Option<(u8, u8)>,
    },
    RawSnapshot {
        slot: u8,
        bytes: Vec<u8>,
    },
    Nulls {
        prec: Prec,
    },
    Message {
        code: i32,
    },
}

/// A live (or deliberately dead) handle.
#[derive(Clone, Copy)]
struct Slot {
    prec: Prec,
    ptr: *mut u8,
    heap: bool,
    dead: bool,
}

const STORAGE_WORDS: usize = HIALPHA_AERO_STORAGE_MAX_SIZE / 8 + 8;

fn check_code(s: HialphaStatus) {
    assert!(
        (HIALPHA_OK..HIALPHA_ERR_INTERNAL).contains(&s),
        "status {s} is undefined or internal"
    );
}

/// The snapshot of a slot (None when the handle refuses, e.g. not reset yet).
unsafe fn snapshot(s: &Slot) -> Option<Vec<u8>> {
    let mut buf = vec![0u8; 256];
    let st = unsafe {
        match s.prec {
            Prec::F64 => {
                buf.truncate(HIALPHA_AERO_SNAPSHOT_SIZE);
                hialpha_aero_get_snapshot(s.ptr.cast(), buf.as_mut_ptr(), buf.len())
            }
            Prec::F32 => {
                buf.truncate(HIALPHA_AERO_F32_SNAPSHOT_SIZE);
                hialpha_aero_f32_get_snapshot(s.ptr.cast(), buf.as_mut_ptr(), buf.len())
            }
        }
    };
    check_code(st);
    (st == HIALPHA_OK).then_some(buf)
}

unsafe fn outputs(s: &Slot) -> Option<[f64; 4]> {
    unsafe {
        match s.prec {
            Prec::F64 => {
                let mut o = HialphaAeroOutput::default();
                let st = hialpha_aero_get_output(s.ptr.cast(), &mut o);
                check_code(st);
                (st == HIALPHA_OK).then_some([o.cl, o.cd, o.cm, o.x_sep])
            }
            Prec::F32 => {
                let mut o = HialphaAeroOutputF32::default();
                let st = hialpha_aero_f32_get_output(s.ptr.cast(), &mut o);
                check_code(st);
                (st == HIALPHA_OK).then_some([o.cl, o.cd, o.cm, o.x_sep].map(f64::from))
            }
        }
    }
}

unsafe fn step(s: &Slot, dt: f64, x: [f64; 4]) -> HialphaStatus {
    unsafe {
        match s.prec {
            Prec::F64 => hialpha_aero_step(s.ptr.cast(), dt, x[0], x[1], x[2], x[3]),
            Prec::F32 => hialpha_aero_f32_step(
                s.ptr.cast(),
                dt as f32,
                x[0] as f32,
                x[1] as f32,
                x[2] as f32,
                x[3] as f32,
            ),
        }
    }
}

/// A step or reset; a refused one must leave the snapshot bytes as they were.
unsafe fn guarded(s: &Slot, reset: bool, dt: f64, x: [f64; 4]) -> HialphaStatus {
    unsafe {
        let before = if s.dead { None } else { snapshot(s) };
        let st = if reset {
            match s.prec {
                Prec::F64 => hialpha_aero_reset(s.ptr.cast(), x[0], x[1], x[2], x[3]),
                Prec::F32 => hialpha_aero_f32_reset(
                    s.ptr.cast(),
                    x[0] as f32,
                    x[1] as f32,
                    x[2] as f32,
                    x[3] as f32,
                ),
            }
        } else {
            step(s, dt, x)
        };
        check_code(st);
        if s.dead {
            assert_eq!(st, HIALPHA_ERR_INVALID_HANDLE);
        } else if st != HIALPHA_OK {
            assert_eq!(snapshot(s), before, "refused call changed the state");
        }
        st
    }
}

fn pick(slots: &[Slot], i: u8) -> Option<Slot> {
    (!slots.is_empty()).then(|| slots[i as usize % slots.len()])
}

fuzz_target!(|ops: Vec<Op>| {
    let mut slots: Vec<Slot> = Vec::new();
    // Caller storage: one buffer per init, kept alive until the end (dead handles stay
    // readable, as the API requires of storage the caller still owns).
    let mut storages: Vec<Box<[u64; STORAGE_WORDS]>> = Vec::new();
    for op in ops.into_iter().take(64) {
        // SAFETY: every pointer passed is NULL, a handle made here, or storage owned here.
        unsafe {
            match op {
                Op::Create { prec, kind } => {
                    if slots.len() >= 4 {
                        continue;
                    }
                    let mut p: *mut u8 = std::ptr::null_mut();
                    let st = match prec {
                        Prec::F64 => {
                            hialpha_aero_create(kind.into(), (&mut p as *mut *mut u8).cast())
                        }
                        Prec::F32 => {
                            hialpha_aero_f32_create(kind.into(), (&mut p as *mut *mut u8).cast())
                        }
                    };
                    check_code(st);
                    assert_eq!(st == HIALPHA_OK, !p.is_null());
                    if st == HIALPHA_OK {
                        slots.push(Slot {
                            prec,
                            ptr: p,
                            heap: true,
                            dead: false,
                        });
                    }
                }
                Op::Init {
                    prec,
                    kind,
                    offset,
                    size,
                } => {
                    if slots.len() >= 4 {
                        continue;
                    }
                    let mut buf = Box::new([0u64; STORAGE_WORDS]);
                    let base = buf.as_mut_ptr().cast::<u8>().add(offset as usize % 64);
                    let size = (size as usize).min(STORAGE_WORDS * 8 - 64);
                    let mut p: *mut u8 = std::ptr::null_mut();
                    let st = match prec {
                        Prec::F64 => hialpha_aero_init(
                            kind.into(),
                            base.cast(),
                            size,
                            (&mut p as *mut *mut u8).cast(),
                        ),
                        Prec::F32 => hialpha_aero_f32_init(
                            kind.into(),
                            base.cast(),
                            size,
                            (&mut p as *mut *mut u8).cast(),
                        ),
                    };
                    check_code(st);
                    assert_eq!(st == HIALPHA_OK, !p.is_null());
                    storages.push(buf);
                    if st == HIALPHA_OK {
                        assert_eq!(p, base);
                        slots.push(Slot {
                            prec,
                            ptr: p,
                            heap: false,
                            dead: false,
                        });
                    }
                }
                Op::Destroy { slot } | Op::Deinit { slot } if slots.is_empty() => {
                    let _ = slot;
                }
                Op::Destroy { slot } => {
                    let i = slot as usize % slots.len();
                    let s = slots[i];
                    if s.heap && !s.dead {
                        // Freed memory must not be touched again: forget the slot.
                        let st = match s.prec {
                            Prec::F64 => hialpha_aero_destroy(s.ptr.cast()),
                            Prec::F32 => hialpha_aero_f32_destroy(s.ptr.cast()),
                        };
                        assert_eq!(st, HIALPHA_OK);
                        slots.remove(i);
                    } else if !s.heap {
                        let st = match s.prec {
                            Prec::F64 => hialpha_aero_destroy(s.ptr.cast()),
                            Prec::F32 => hialpha_aero_f32_destroy(s.ptr.cast()),
                        };
                        let want = if s.dead {
                            HIALPHA_ERR_INVALID_HANDLE
                        } else {
                            HIALPHA_ERR_WRONG_ALLOCATION
                        };
                        assert_eq!(st, want);
                    }
                }
                Op::Deinit { slot } => {
                    let i = slot as usize % slots.len();
                    let s = slots[i];
                    let st = match s.prec {
                        Prec::F64 => hialpha_aero_deinit(s.ptr.cast()),
                        Prec::F32 => hialpha_aero_f32_deinit(s.ptr.cast()),
                    };
                    let want = if s.dead {
                        HIALPHA_ERR_INVALID_HANDLE
                    } else if s.heap {
                        HIALPHA_ERR_WRONG_ALLOCATION
                    } else {
                        HIALPHA_OK
                    };
                    assert_eq!(st, want);
                    if st == HIALPHA_OK {
                        slots[i].dead = true;
                    }
                }
                Op::Reset { slot, x } => {
                    if let Some(s) = pick(&slots, slot) {
                        guarded(&s, true, 0.0, x);
                    }
                }
                Op::Step { slot, dt, x } => {
                    if let Some(s) = pick(&slots, slot) {
                        guarded(&s, false, dt, x);
                    }
                }
                Op::Physical { slot, dt, x } => {
                    let Some(s) = pick(&slots, slot) else {
                        continue;
                    };
                    let dt = 1e-6 + (dt as f64 / u16::MAX as f64) * 10.0;
                    let x = [
                        x[0] as f64 / 32767.0 * 720.0,
                        x[1] as f64 / 32767.0 * 1e4,
                        (x[2] as f64 / 32767.0).abs() * 1e3,
                        x[3] as f64 / 32767.0 * 90.0,
                    ];
                    if guarded(&s, false, dt, x) == HIALPHA_OK {
                        let o = outputs(&s).expect("outputs after a successful step");
                        assert!(
                            o.iter().all(|v| v.is_finite()),
                            "non-finite outputs {o:?} for {x:?}, dt {dt}"
                        );
                    }
                }
                Op::SetParam { slot, which, v } => {
                    let Some(s) = pick(&slots, slot) else {
                        continue;
                    };
                    let st = match (s.prec, which % 3) {
                        (Prec::F64, 0) => hialpha_aero_set_tau1(s.ptr.cast(), v),
                        (Prec::F64, 1) => hialpha_aero_set_tau2(s.ptr.cast(), v),
                        (Prec::F64, _) => hialpha_aero_set_reference_length_m(s.ptr.cast(), v),
                        (Prec::F32, 0) => hialpha_aero_f32_set_tau1(s.ptr.cast(), v as f32),
                        (Prec::F32, 1) => hialpha_aero_f32_set_tau2(s.ptr.cast(), v as f32),
                        (Prec::F32, _) => {
                            hialpha_aero_f32_set_reference_length_m(s.ptr.cast(), v as f32)
                        }
                    };
                    check_code(st);
                    if s.dead {
                        assert_eq!(st, HIALPHA_ERR_INVALID_HANDLE);
                    }
                }
                Op::GetParams { slot } => {
                    let Some(s) = pick(&slots, slot) else {
                        continue;
                    };
                    let (mut a, mut b) = (0.0f64, 0.0f32);
                    let st = match s.prec {
                        Prec::F64 => [
                            hialpha_aero_get_tau1(s.ptr.cast(), &mut a),
                            hialpha_aero_get_tau2(s.ptr.cast(), &mut a),
                            hialpha_aero_get_reference_length_m(s.ptr.cast(), &mut a),
                        ],
                        Prec::F32 => [
                            hialpha_aero_f32_get_tau1(s.ptr.cast(), &mut b),
                            hialpha_aero_f32_get_tau2(s.ptr.cast(), &mut b),
                            hialpha_aero_f32_get_reference_length_m(s.ptr.cast(), &mut b),
                        ],
                    };
                    st.into_iter().for_each(check_code);
                }
                Op::Output { slot } => {
                    if let Some(s) = pick(&slots, slot) {
                        outputs(&s);
                    }
                }
                Op::MoveSnapshot { from, to, flip_at } => {
                    let (Some(a), Some(b)) = (pick(&slots, from), pick(&slots, to)) else {
                        continue;
                    };
                    if a.dead || b.dead {
                        continue;
                    }
                    let Some(mut snap) = snapshot(&a) else {
                        continue;
                    };
                    if let Some((i, x)) = flip_at {
                        let i = i as usize % snap.len();
                        snap[i] ^= x;
                    }
                    let before = snapshot(&b);
                    let st = match b.prec {
                        Prec::F64 => {
                            hialpha_aero_set_snapshot(b.ptr.cast(), snap.as_ptr(), snap.len())
                        }
                        Prec::F32 => {
                            hialpha_aero_f32_set_snapshot(b.ptr.cast(), snap.as_ptr(), snap.len())
                        }
                    };
                    check_code(st);
                    if st == HIALPHA_OK {
                        assert_eq!(
                            snapshot(&b).as_deref(),
                            Some(&snap[..]),
                            "restore then save differs"
                        );
                    } else {
                        assert_eq!(st, HIALPHA_ERR_INVALID_SNAPSHOT);
                        assert_eq!(snapshot(&b), before, "refused restore changed the state");
                    }
                }
                Op::RawSnapshot { slot, bytes } => {
                    let Some(s) = pick(&slots, slot) else {
                        continue;
                    };
                    let before = if s.dead { None } else { snapshot(&s) };
                    let st = match s.prec {
                        Prec::F64 => {
                            hialpha_aero_set_snapshot(s.ptr.cast(), bytes.as_ptr(), bytes.len())
                        }
                        Prec::F32 => {
                            hialpha_aero_f32_set_snapshot(s.ptr.cast(), bytes.as_ptr(), bytes.len())
                        }
                    };
                    check_code(st);
                    if st != HIALPHA_OK && !s.dead {
                        assert_eq!(snapshot(&s), before, "refused restore changed the state");
                    }
                }
                Op::Nulls { prec } => {
                    let null = std::ptr::null_mut::<u8>();
                    let sts = match prec {
                        Prec::F64 => [
                            hialpha_aero_step(null.cast(), 0.01, 1.0, 0.0, 20.0, 0.0),
                            hialpha_aero_reset(null.cast(), 1.0, 0.0, 20.0, 0.0),
                            hialpha_aero_get_output(null.cast(), null.cast()),
                            hialpha_aero_destroy(null.cast()),
                            hialpha_aero_init(0, null.cast(), 4096, null.cast()),
                        ],
                        Prec::F32 => [
                            hialpha_aero_f32_step(null.cast(), 0.01, 1.0, 0.0, 20.0, 0.0),
                            hialpha_aero_f32_reset(null.cast(), 1.0, 0.0, 20.0, 0.0),
                            hialpha_aero_f32_get_output(null.cast(), null.cast()),
                            hialpha_aero_f32_destroy(null.cast()),
                            hialpha_aero_f32_init(0, null.cast(), 4096, null.cast()),
                        ],
                    };
                    assert!(
                        sts.iter().all(|&s| s == HIALPHA_ERR_NULL_POINTER),
                        "{sts:?}"
                    );
                }
                Op::Message { code } => {
                    let m = std::ffi::CStr::from_ptr(hialpha_status_message(code));
                    assert!(!m.to_bytes().is_empty());
                }
            }
        }
    }
    // No leak: every live heap handle is destroyed (LeakSanitizer checks the rest).
    for s in slots {
        if s.heap && !s.dead {
            // SAFETY: a live heap handle made above.
            let st = unsafe {
                match s.prec {
                    Prec::F64 => hialpha_aero_destroy(s.ptr.cast()),
                    Prec::F32 => hialpha_aero_f32_destroy(s.ptr.cast()),
                }
            };
            assert_eq!(st, HIALPHA_OK);
        }
    }
    drop(storages);
});
