//! The aircraft snapshot: the flight state, the held controls and the last step's flags as
//! plain little-endian bytes (no pointers), and its validating reader.
//!
//! Layout (`LEN` = 1768 bytes):
//! - bytes 0..4 magic `HAAS`, 4 format version (2), 5 float width (8), 6 aerodynamic mode
//!   (`HIALPHA_AIRCRAFT_AERO_*`), 7 reserved (0), 8..12 stores attached (u32 bit mask);
//! - 219 f64: the integrated state (15: position NED, quaternion, body velocity, body rates,
//!   spool speed and rate), per strip (16 each) the separation variable, the section angle and
//!   the lag input, the downwash, the fuel-flow history newest first (64), the step length
//!   of each of those samples (64; 0 = unknown), the mass
//!   properties (mass, cg 3, inertia 9, inverse inertia 9, row by row), the time, the held
//!   controls (elevator, aileron, rudder in rad, throttle);
//! - u32 flags of the last step.
//!
//! The mass properties are stored, not recomputed from the stores: burning fuel changes them in
//! flight. The fuel delay line is stored as its history of samples and their step lengths (not
//! as its ring position) and rebuilt on restore, so steps of any length replay exactly. A snapshot is accepted only if every number is finite, the mass and
//! the inertia's diagonal (and its inverse's) are positive, the stores exist, and it is
//! canonical (the restored state serializes back to the same bytes).

use crate::status::Error;
use hialpha_core::aircraft::engine::{FuelDelay, FUEL_DELAY_CAPACITY};
use hialpha_core::aircraft::mass::MassProperties;
use hialpha_core::aircraft::{AeroMode, Aircraft, AircraftState, Controls, MAX_STRIPS, STATE_LEN};
use hialpha_core::Flags;

/// Code of the quasi-steady strips.
pub(crate) const MODE_QUASI_STEADY: i32 = 0;
/// Code of the Goman-Khrabrov strips.
pub(crate) const MODE_UNSTEADY: i32 = 1;

const MAGIC: [u8; 4] = *b"HAAS";
const VERSION: u8 = 2;
const HEADER: usize = 12;
const FLOATS: usize = STATE_LEN + 3 * MAX_STRIPS + 1 + 2 * FUEL_DELAY_CAPACITY + 22 + 1 + 4;
/// Bytes of a snapshot.
pub(crate) const LEN: usize = HEADER + 8 * FLOATS + 4;

/// The mode of a `HIALPHA_AIRCRAFT_AERO_*` code.
pub(crate) fn mode_from_code(code: i32) -> Option<AeroMode> {
    match code {
        MODE_QUASI_STEADY => Some(AeroMode::QuasiSteady),
        MODE_UNSTEADY => Some(AeroMode::Unsteady),
        _ => None,
    }
}

/// The `HIALPHA_AIRCRAFT_AERO_*` code of a mode.
pub(crate) fn mode_code(mode: AeroMode) -> i32 {
    match mode {
        AeroMode::QuasiSteady => MODE_QUASI_STEADY,
        AeroMode::Unsteady => MODE_UNSTEADY,
    }
}

/// Serialize into `buf` (exactly [`LEN`] bytes).
pub(crate) fn write(
    buf: &mut [u8],
    mode: AeroMode,
    s: &AircraftState<f64>,
    c: &Controls<f64>,
    flags: Flags,
) -> Result<(), Error> {
    if buf.len() != LEN {
        return Err(Error::InvalidSnapshot);
    }
    let (head, rest) = buf.split_at_mut(HEADER);
    head[..4].copy_from_slice(&MAGIC);
    head[4] = VERSION;
    head[5] = 8;
    head[6] = mode_code(mode) as u8;
    head[7] = 0;
    head[8..12].copy_from_slice(&s.stores_attached.to_le_bytes());
    let (floats, tail) = rest.split_at_mut(8 * FLOATS);
    let mut chunks = floats.chunks_exact_mut(8);
    let mut put = |x: f64| {
        if let Some(d) = chunks.next() {
            d.copy_from_slice(&x.to_le_bytes());
        }
    };
    s.x.iter().for_each(|x| put(*x));
    s.separation.iter().for_each(|x| put(*x));
    s.section_angle_rad.iter().for_each(|x| put(*x));
    s.lag_input.iter().for_each(|x| put(*x));
    put(s.downwash_rad);
    (0..FUEL_DELAY_CAPACITY).for_each(|k| put(s.fuel_delay.delayed(k).0));
    (0..FUEL_DELAY_CAPACITY).for_each(|k| put(s.fuel_delay.duration(k)));
    put(s.mass.mass_kg);
    s.mass.cg_m.iter().for_each(|x| put(*x));
    s.mass.inertia_kg_m2.iter().flatten().for_each(|x| put(*x));
    s.mass
        .inverse_inertia
        .iter()
        .flatten()
        .for_each(|x| put(*x));
    put(s.time_s);
    [c.elevator_rad, c.aileron_rad, c.rudder_rad, c.throttle]
        .iter()
        .for_each(|x| put(*x));
    tail.copy_from_slice(&flags.0.to_le_bytes());
    Ok(())
}

/// Validate and decode a snapshot for `aircraft` (its mode and stores). Nothing is changed
/// anywhere on error.
pub(crate) fn read(
    buf: &[u8],
    aircraft: &Aircraft<f64>,
) -> Result<(AircraftState<f64>, Controls<f64>, Flags), Error> {
    let bad = Error::InvalidSnapshot;
    if buf.len() != LEN {
        return Err(bad);
    }
    let (head, rest) = buf.split_at(HEADER);
    let mode = mode_code(aircraft.mode());
    if head[..4] != MAGIC || head[4] != VERSION || head[5] != 8 || head[7] != 0 {
        return Err(bad);
    }
    if i32::from(head[6]) != mode {
        return Err(bad);
    }
    let mut w = [0u8; 4];
    w.copy_from_slice(&head[8..12]);
    let stores = u32::from_le_bytes(w);
    let n = aircraft.data().store_count;
    if n < 32 && stores >> n != 0 {
        return Err(bad);
    }
    let (floats, tail) = rest.split_at(8 * FLOATS);
    let mut vals = [0.0f64; FLOATS];
    for (v, c) in vals.iter_mut().zip(floats.chunks_exact(8)) {
        let mut a = [0u8; 8];
        a.copy_from_slice(c);
        *v = f64::from_le_bytes(a);
        if !v.is_finite() {
            return Err(bad);
        }
    }
    let mut it = vals.iter().copied();
    let mut next = || it.next().unwrap_or(0.0);
    let mut x = [0.0; STATE_LEN];
    x.iter_mut().for_each(|v| *v = next());
    let mut separation = [0.0; MAX_STRIPS];
    separation.iter_mut().for_each(|v| *v = next());
    let mut section = [0.0; MAX_STRIPS];
    section.iter_mut().for_each(|v| *v = next());
    let mut lag = [0.0; MAX_STRIPS];
    lag.iter_mut().for_each(|v| *v = next());
    let downwash_rad = next();
    let mut hist = [0.0; FUEL_DELAY_CAPACITY];
    hist.iter_mut().for_each(|v| *v = next());
    let mut durations = [0.0; FUEL_DELAY_CAPACITY];
    durations.iter_mut().for_each(|v| *v = next());
    let mass_kg = next();
    let mut cg_m = [0.0; 3];
    cg_m.iter_mut().for_each(|v| *v = next());
    let mut inertia_kg_m2 = [[0.0; 3]; 3];
    inertia_kg_m2.iter_mut().flatten().for_each(|v| *v = next());
    let mut inverse_inertia = [[0.0; 3]; 3];
    inverse_inertia
        .iter_mut()
        .flatten()
        .for_each(|v| *v = next());
    let time_s = next();
    let controls = Controls {
        elevator_rad: next(),
        aileron_rad: next(),
        rudder_rad: next(),
        throttle: next(),
    };
    // Every slot pushed again, oldest first, so that `delayed(k)` is hist[k] and
    // `duration(k)` is durations[k] again (a negative length is stored as 0, so the canonical
    // check below refuses it).
    let mut fuel_delay = FuelDelay::filled(hist[FUEL_DELAY_CAPACITY - 1]);
    for (h, d) in hist.iter().zip(durations.iter()).rev() {
        fuel_delay.push_for(*h, *d);
    }
    // Rows and `get`, not `m[i][i]`: no bounds check, so no panic path in the firmware.
    let diagonal_positive = |m: &[[f64; 3]; 3]| {
        m.iter()
            .enumerate()
            .all(|(i, row)| row.get(i).is_some_and(|d| *d > 0.0))
    };
    if !(mass_kg > 0.0 && diagonal_positive(&inertia_kg_m2) && diagonal_positive(&inverse_inertia))
    {
        return Err(bad);
    }
    let mass = MassProperties {
        mass_kg,
        cg_m,
        inertia_kg_m2,
        inverse_inertia,
    };
    let mut f = [0u8; 4];
    f.copy_from_slice(tail);
    let flags = Flags(u32::from_le_bytes(f));
    let state = AircraftState {
        x,
        separation,
        section_angle_rad: section,
        lag_input: lag,
        downwash_rad,
        fuel_delay,
        stores_attached: stores,
        mass,
        time_s,
    };
    // Canonical only: what was accepted must serialize back to the very same bytes.
    let mut again = [0u8; LEN];
    write(&mut again, aircraft.mode(), &state, &controls, flags)?;
    if again[..] != buf[..] {
        return Err(bad);
    }
    Ok((state, controls, flags))
}
