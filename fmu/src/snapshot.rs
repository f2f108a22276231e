//! FMU states: the boxed snapshot behind an `fmi2FMUstate` / `fmi3FMUState` pointer, and its
//! serialized form.
//!
//! Serialized layout (little-endian, no pointers, no padding):
//! `plant magic[8] | token_len u16 | token bytes | mode u8 | has_stop u8 | has_state u8 |
//! time, start_time, stop_time: f64 | the plant's inputs, parameters and outputs
//! (`FmuPlant::encode_values`) | state_len u16 | state bytes (`FmuPlant::encode_state`)`.
//! The token (the instantiation token / GUID) ties a state to the model it was taken from:
//! a state of another build is refused, not misread.

use crate::fmu_plant::{finite_f64s, FmuPlant};
use crate::instance::{mode_from_u8, Saved, Values};

/// Marks a live snapshot object.
const SNAPSHOT_MAGIC: u64 = u64::from_le_bytes(*b"hiaSnap1");

/// The object an FMU state pointer points to.
#[derive(Debug)]
pub struct Snapshot<P: FmuPlant> {
    magic: u64,
    /// The captured values.
    pub values: Saved<P>,
}

impl<P: FmuPlant> Snapshot<P> {
    /// Box `values` for handing out as an opaque pointer.
    pub fn boxed(values: Saved<P>) -> *mut core::ffi::c_void {
        Box::into_raw(Box::new(Snapshot {
            magic: SNAPSHOT_MAGIC,
            values,
        })) as *mut _
    }

    /// The snapshot behind `p`, if `p` is non-NULL and looks like one of ours.
    ///
    /// # Safety
    /// `p` must be NULL or a pointer returned by [`Snapshot::boxed`] and not yet freed.
    pub unsafe fn from_ptr<'a>(p: *mut core::ffi::c_void) -> Option<&'a mut Snapshot<P>> {
        let p = p as *mut Snapshot<P>;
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
        match unsafe { Snapshot::<P>::from_ptr(p) } {
            Some(s) => {
                s.magic = 0;
                // SAFETY: `p` came from Box::into_raw in `boxed`.
                drop(unsafe { Box::from_raw(p as *mut Snapshot<P>) });
                true
            }
            None => false,
        }
    }
}

/// Serialize `s`.
pub fn serialize<P: FmuPlant>(s: &Saved<P>) -> Vec<u8> {
    let v = &s.values;
    let mut b = Vec::with_capacity(serialized_len(s));
    b.extend_from_slice(&P::STATE_MAGIC);
    b.extend_from_slice(&(P::TOKEN.len() as u16).to_le_bytes());
    b.extend_from_slice(P::TOKEN.as_bytes());
    b.push(v.mode as u8);
    b.push(v.stop_time.is_some() as u8);
    b.push(s.state.is_some() as u8);
    for x in [v.time, v.start_time, v.stop_time.unwrap_or(0.0)] {
        b.extend_from_slice(&x.to_le_bytes());
    }
    P::encode_values(&v.inputs, &v.params, &v.outputs, &mut b);
    match &s.state {
        Some(st) => {
            let sb = P::encode_state(st);
            b.extend_from_slice(&(sb.len() as u16).to_le_bytes());
            b.extend_from_slice(&sb);
        }
        None => b.extend_from_slice(&0u16.to_le_bytes()),
    }
    b
}

/// Length of `serialize(s)` without building it.
pub fn serialized_len<P: FmuPlant>(s: &Saved<P>) -> usize {
    8 + 2 + P::TOKEN.len() + 3 + 3 * 8 + P::VALUES_LEN + 2 + s.state.map_or(0, |_| P::STATE_LEN)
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
pub fn deserialize<P: FmuPlant>(bytes: &[u8]) -> Result<Saved<P>, String> {
    let mut r = Reader { b: bytes };
    if r.take(8)? != P::STATE_MAGIC {
        return Err(format!(
            "not a serialized {} FMU state (bad magic)",
            P::MODEL_IDENTIFIER
        ));
    }
    let n = u16::from_le_bytes(r.array()?) as usize;
    if r.take(n)? != P::TOKEN.as_bytes() {
        return Err(
            "serialized FMU state belongs to another model (instantiation token differs)".into(),
        );
    }
    let [mode, has_stop, has_state] = r.array()?;
    let mode = mode_from_u8(mode).ok_or("serialized FMU state has an invalid mode")?;
    if has_stop > 1 || has_state > 1 {
        return Err("serialized FMU state has invalid flags".into());
    }
    let t = finite_f64s(r.take(3 * 8)?)?;
    let (inputs, params, outputs) = P::decode_values(r.take(P::VALUES_LEN)?)?;
    let sl = u16::from_le_bytes(r.array()?) as usize;
    let sb = r.take(sl)?;
    if r.b.iter().any(|&x| x != 0) {
        return Err(format!(
            "serialized FMU state has {} trailing bytes that are not zero",
            r.b.len()
        ));
    }
    let state = match has_state {
        1 => Some(P::decode_state(sb)?),
        _ if sl != 0 => {
            return Err("serialized FMU state has model-state bytes but no model state".into())
        }
        _ => None,
    };
    Ok(Saved {
        values: Values {
            mode,
            time: t[0],
            start_time: t[1],
            stop_time: (has_stop == 1).then_some(t[2]),
            inputs,
            params,
            outputs,
        },
        state,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::instance::Mode;
    use crate::plant::{Plant, State};

    fn stepped() -> Saved<Plant> {
        let mut v = Values::<Plant>::initial();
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
            let back = deserialize::<Plant>(&b).unwrap();
            assert_eq!(back.values, s.values);
            assert_eq!(back.state, s.state);
            let mut padded = b.clone();
            padded.extend_from_slice(&[0; 7]);
            assert_eq!(serialize(&deserialize::<Plant>(&padded).unwrap()), b);
        }
    }

    #[test]
    fn corrupt_states_are_refused() {
        let b = serialize(&stepped());
        assert!(deserialize::<Plant>(&b[..b.len() - 1]).is_err());
        let mut c = b.clone();
        c.push(1);
        assert!(deserialize::<Plant>(&c).is_err());
        let mut c = b.clone();
        c[0] ^= 1;
        assert!(deserialize::<Plant>(&c).is_err());
        let mut c = b.clone();
        c[12] ^= 1; // inside the token
        assert!(deserialize::<Plant>(&c).is_err());
        let mut c = b.clone();
        let n = c.len();
        let at = n - State::SERIALIZED_LEN + 8; // alpha_prev_rad, after the state's header
        c[at..at + 8].copy_from_slice(&f64::NAN.to_le_bytes());
        assert!(deserialize::<Plant>(&c).is_err());
        assert!(deserialize::<Plant>(&[]).is_err());
    }
}
