//! FMU states: the boxed snapshot behind an `fmi2FMUstate` / `fmi3FMUState` pointer, and its
//! serialized form.
//!
//! Serialized layout (little-endian, no pointers, no padding):
//! `MAGIC[8] | token_len u16 | token bytes | mode u8 | has_stop u8 | has_state u8 |
//! kind i32 | time, start_time, stop_time, alpha_deg, q_deg_s, airspeed_m_s, canard_deg,
//! reference_length_m, tau1, tau2, cl, cd, cm, x_sep: f64 | flags u32 | state_len u16 |
//! state bytes`. The token (the instantiation token / GUID) ties a state to the model it was
//! taken from: a state of another build is refused, not misread.

use crate::instance::{mode_from_u8, Saved, Values};
use crate::plant::{state_from_bytes, state_to_bytes, Inputs, Outputs, Params, State};
use crate::token::TOKEN;

/// First bytes of every serialized state (name and format version).
pub const MAGIC: [u8; 8] = *b"hiaFMUs1";

/// Marks a live snapshot object.
const SNAPSHOT_MAGIC: u64 = u64::from_le_bytes(*b"hiaSnap1");

/// The object an FMU state pointer points to.
#[derive(Debug)]
pub struct Snapshot {
    magic: u64,
    /// The captured values.
    pub values: Saved,
}

impl Snapshot {
    /// Box `values` for handing out as an opaque pointer.
    pub fn boxed(values: Saved) -> *mut core::ffi::c_void {
        Box::into_raw(Box::new(Snapshot {
            magic: SNAPSHOT_MAGIC,
            values,
        })) as *mut _
    }

    /// The snapshot behind `p`, if `p` is non-NULL and looks like one of ours.
    ///
    /// # Safety
    /// `p` must be NULL or a pointer returned by [`Snapshot::boxed`] and not yet freed.
    pub unsafe fn from_ptr<'a>(p: *mut core::ffi::c_void) -> Option<&'a mut Snapshot> {
        let p = p as *mut Snapshot;
        if p.is_null() || !p.is_aligned() {
            return None;
        }
        // SAFETY: guaranteed by the caller.
        let s = unsafe { &mut *p };
        (s.magic == SNAPSHOT_MAGIC).then_some(s)
    }

    /// Free a snapshot.
    ///
    /// # Safety
    /// As [`Snapshot::from_ptr`]; `p` must not be used afterwards.
    pub unsafe fn free(p: *mut core::ffi::c_void) -> bool {
        // SAFETY: guaranteed by the caller.
        match unsafe { Snapshot::from_ptr(p) } {
            Some(s) => {
                s.magic = 0;
                // SAFETY: `p` came from Box::into_raw in `boxed`.
                drop(unsafe { Box::from_raw(p as *mut Snapshot) });
                true
            }
            None => false,
        }
    }
}

/// Serialize `s`.
pub fn serialize(s: &Saved) -> Vec<u8> {
    let v = &s.values;
    let mut b = Vec::with_capacity(serialized_len(s));
    b.extend_from_slice(&MAGIC);
    b.extend_from_slice(&(TOKEN.len() as u16).to_le_bytes());
    b.extend_from_slice(TOKEN.as_bytes());
    b.push(v.mode as u8);
    b.push(v.stop_time.is_some() as u8);
    b.push(s.state.is_some() as u8);
    b.extend_from_slice(&v.params.kind.to_le_bytes());
    for x in [
        v.time,
        v.start_time,
        v.stop_time.unwrap_or(0.0),
        v.inputs.alpha_deg,
        v.inputs.q_deg_s,
        v.inputs.airspeed_m_s,
        v.inputs.canard_deg,
        v.params.reference_length_m,
        v.params.tau1,
        v.params.tau2,
        v.outputs.cl,
        v.outputs.cd,
        v.outputs.cm,
        v.outputs.x_sep,
    ] {
        b.extend_from_slice(&x.to_le_bytes());
    }
    b.extend_from_slice(&v.outputs.flags.to_le_bytes());
    match &s.state {
        Some(st) => {
            let sb = state_to_bytes(st);
            b.extend_from_slice(&(sb.len() as u16).to_le_bytes());
            b.extend_from_slice(&sb);
        }
        None => b.extend_from_slice(&0u16.to_le_bytes()),
    }
    b
}

/// Length of `serialize(s)` without building it.
pub fn serialized_len(s: &Saved) -> usize {
    8 + 2 + TOKEN.len() + 3 + 4 + 14 * 8 + 4 + 2 + s.state.map_or(0, |_| State::SERIALIZED_LEN)
}

struct Reader<'a> {
    b: &'a [u8],
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        if self.b.len() < n {
            return Err("serialized FMU state is truncated".into());
        }
        let (h, t) = self.b.split_at(n);
        self.b = t;
        Ok(h)
    }
    fn array<const N: usize>(&mut self) -> Result<[u8; N], String> {
        let mut a = [0u8; N];
        a.copy_from_slice(self.take(N)?);
        Ok(a)
    }
}

/// Parse a serialized state, checking format, model token and every value. Zero bytes after
/// the state are accepted (serialization pads a larger buffer with them).
pub fn deserialize(bytes: &[u8]) -> Result<Saved, String> {
    let mut r = Reader { b: bytes };
    if r.take(8)? != MAGIC {
        return Err("not a serialized hialpha FMU state (bad magic)".into());
    }
    let n = u16::from_le_bytes(r.array()?) as usize;
    if r.take(n)? != TOKEN.as_bytes() {
        return Err(
            "serialized FMU state belongs to another model (instantiation token differs)".into(),
        );
    }
    let [mode, has_stop, has_state] = r.array()?;
    let mode = mode_from_u8(mode).ok_or("serialized FMU state has an invalid mode")?;
    if has_stop > 1 || has_state > 1 {
        return Err("serialized FMU state has invalid flags".into());
    }
    let kind = i32::from_le_bytes(r.array()?);
    let mut f = [0.0; 14];
    for x in f.iter_mut() {
        *x = f64::from_le_bytes(r.array()?);
        if !x.is_finite() {
            return Err("serialized FMU state holds a non-finite number".into());
        }
    }
    let flags = u32::from_le_bytes(r.array()?);
    let sl = u16::from_le_bytes(r.array()?) as usize;
    let sb = r.take(sl)?;
    if r.b.iter().any(|&x| x != 0) {
        return Err(format!(
            "serialized FMU state has {} trailing bytes that are not zero",
            r.b.len()
        ));
    }
    let state = match has_state {
        1 => Some(state_from_bytes(sb)?),
        _ if sl != 0 => {
            return Err("serialized FMU state has model-state bytes but no model state".into())
        }
        _ => None,
    };
    Ok(Saved {
        values: Values {
            mode,
            time: f[0],
            start_time: f[1],
            stop_time: (has_stop == 1).then_some(f[2]),
            inputs: Inputs {
                alpha_deg: f[3],
                q_deg_s: f[4],
                airspeed_m_s: f[5],
                canard_deg: f[6],
            },
            params: Params {
                kind,
                reference_length_m: f[7],
                tau1: f[8],
                tau2: f[9],
            },
            outputs: Outputs {
                cl: f[10],
                cd: f[11],
                cm: f[12],
                x_sep: f[13],
                flags,
            },
        },
        state,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::instance::Mode;
    use crate::plant::Plant;

    fn stepped() -> Saved {
        let mut v = Values::initial();
        let mut plant = Plant::new(&v.params).unwrap();
        v.inputs.alpha_deg = 12.0;
        plant.reset(&v.inputs).unwrap();
        v.inputs.alpha_deg = 14.0;
        v.outputs = plant.step(&v.inputs, 1e-3).unwrap();
        v.mode = Mode::Step;
        v.stop_time = Some(10.0);
        Saved {
            values: v,
            state: Some(plant.state()),
        }
    }

    #[test]
    fn round_trip_is_exact_and_length_is_predicted() {
        for s in [
            Saved {
                values: Values::initial(),
                state: None,
            },
            stepped(),
        ] {
            let b = serialize(&s);
            assert_eq!(b.len(), serialized_len(&s));
            assert_eq!(deserialize(&b).unwrap(), s);
            let mut padded = b.clone();
            padded.extend_from_slice(&[0; 7]);
            assert_eq!(deserialize(&padded).unwrap(), s);
        }
    }

    #[test]
    fn corrupt_states_are_refused() {
        let b = serialize(&stepped());
        assert!(deserialize(&b[..b.len() - 1]).is_err());
        let mut c = b.clone();
        c.push(1);
        assert!(deserialize(&c).is_err());
        let mut c = b.clone();
        c[0] ^= 1;
        assert!(deserialize(&c).is_err());
        let mut c = b.clone();
        c[12] ^= 1; // inside the token
        assert!(deserialize(&c).is_err());
        let mut c = b.clone();
        let n = c.len();
        let at = n - State::SERIALIZED_LEN + 8; // alpha_prev_rad, after the state's header
        c[at..at + 8].copy_from_slice(&f64::NAN.to_le_bytes());
        assert!(deserialize(&c).is_err());
        assert!(deserialize(&[]).is_err());
    }
}
