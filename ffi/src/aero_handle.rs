//! What an opaque `HialphaAeroModel*` / `HialphaAeroModelF32*` holds: one aerodynamic model
//! (parameters + state + last outputs), generic over the float type so that both precisions
//! run the same code. The handle around it (magic word, owner, lifecycle) is [`crate::handle`].

use crate::handle::Instance;
use crate::limits::HIALPHA_AERO_SNAPSHOT_SIZE;
use crate::status::Error;
use hialpha_core::aero::{AeroInput, AeroModel, AeroModelSet, AeroOutput, AeroState, ModelKind};
use hialpha_core::{default_model, Real};

/// What differs between the two precisions of the API: the magic word (so a handle of one
/// precision is refused by the other's functions), the rounding of pi/180 and the built-in
/// model set.
pub(crate) trait Family: Real {
    /// First word of a live handle of this precision.
    const MAGIC: u32;
    /// pi/180 rounded once to this type, as `f64::to_radians` / `f32::to_radians` use it, so
    /// a Rust caller of the core converting with `to_radians` feeds it the same bits.
    const RAD_PER_DEG: Self;
    /// The shipped default model set of this precision.
    fn default_set() -> &'static AeroModelSet<'static, Self>;
}
impl Family for f64 {
    const MAGIC: u32 = 0x4841_3634; // "HA64"
    const RAD_PER_DEG: f64 = core::f64::consts::PI / 180.0;
    fn default_set() -> &'static AeroModelSet<'static, f64> {
        default_model::aero_set_f64()
    }
}
impl Family for f32 {
    const MAGIC: u32 = 0x4841_3332; // "HA32"
    const RAD_PER_DEG: f32 = core::f32::consts::PI / 180.0;
    fn default_set() -> &'static AeroModelSet<'static, f32> {
        default_model::aero_set_f32()
    }
}

/// One model instance. `repr(C)` like the handle around it: fields in declaration order, so
/// the storage size a build reports does not depend on the compiler's choice of field order.
#[repr(C)]
#[derive(Debug)]
pub(crate) struct AeroInstance<F: Family> {
    /// False between init/create and the first successful reset or restore: the core model
    /// starts settled at alpha = 0, V = 0, which is no caller's initial condition.
    ready: bool,
    /// Parameters, overrides and dynamic state; the outputs are a function of the state.
    model: AeroModel<'static, F>,
}

/// The flow of one sample as the C caller gives it (degrees), before conversion.
#[derive(Clone, Copy, Debug)]
pub(crate) struct DegInput<F> {
    alpha_deg: F,
    q_deg_s: F,
    airspeed_m_s: F,
    canard_deg: F,
}

impl<F: Family> DegInput<F> {
    /// The four values in the order every C entry point takes them.
    #[inline]
    pub(crate) fn new(alpha_deg: F, q_deg_s: F, airspeed_m_s: F, canard_deg: F) -> Self {
        DegInput {
            alpha_deg,
            q_deg_s,
            airspeed_m_s,
            canard_deg,
        }
    }

    /// Degrees to radians with the float type's own rounding of pi/180 (what
    /// `f64::to_radians` / `f32::to_radians` do), so a Rust caller of the core that converts
    /// with `to_radians` feeds it the same bits.
    #[inline]
    fn to_input(self) -> AeroInput<F> {
        AeroInput {
            alpha_rad: self.alpha_deg * F::RAD_PER_DEG,
            q_rad_s: self.q_deg_s * F::RAD_PER_DEG,
            airspeed_m_s: self.airspeed_m_s,
            canard_rad: self.canard_deg * F::RAD_PER_DEG,
        }
    }
}

impl<F: Family> Instance for AeroInstance<F> {
    const MAGIC: u32 = F::MAGIC;
    /// The core's serialized [`AeroState`] (its own header carries a magic word, format
    /// version, float width and model kind, all checked on restore).
    const SNAPSHOT_SIZE: usize = AeroState::<F>::SERIALIZED_LEN;

    fn new(kind: i32) -> Result<Self, Error> {
        let kind = u32::try_from(kind)
            .ok()
            .and_then(ModelKind::from_index)
            .ok_or(Error::InvalidModelKind)?;
        let model = AeroModel::new(F::default_set(), kind).map_err(|e| match e {
            hialpha_core::aero::AeroError::KindUnavailable => Error::ModelUnavailable,
            _ => Error::InvalidParameter,
        })?;
        Ok(AeroInstance {
            ready: false,
            model,
        })
    }

    fn snapshot(&self, buf: &mut [u8]) -> Result<(), Error> {
        if buf.len() != Self::SNAPSHOT_SIZE {
            return Err(Error::InvalidSnapshot);
        }
        if !self.ready {
            return Err(Error::NotReset);
        }
        self.model
            .state()
            .to_bytes(buf)
            .map(|_| ())
            .map_err(|_| Error::InvalidSnapshot)
    }

    /// Only canonical snapshots are accepted: the state must serialize back to exactly `buf`.
    /// The core's reader checks every byte itself (since the fuzzer found it accepting a set
    /// reserved byte); this re-check keeps the promise "restore then save gives the same bytes"
    /// independent of the reader's details.
    fn restore(&mut self, buf: &[u8]) -> Result<(), Error> {
        let state = AeroState::<F>::from_bytes(buf).map_err(|_| Error::InvalidSnapshot)?;
        let mut canonical = [0u8; HIALPHA_AERO_SNAPSHOT_SIZE];
        let again = canonical
            .get_mut(..Self::SNAPSHOT_SIZE)
            .ok_or(Error::InvalidSnapshot)?;
        match state.to_bytes(again) {
            Ok(n) if n == buf.len() && again[..] == buf[..] => {}
            _ => return Err(Error::InvalidSnapshot),
        }
        self.model
            .set_state(&state)
            .map_err(|_| Error::InvalidSnapshot)?;
        self.ready = true;
        Ok(())
    }
}

impl<F: Family> AeroInstance<F> {
    pub(crate) fn kind(&self) -> i32 {
        self.model.kind() as i32
    }

    pub(crate) fn set_tau1(&mut self, tau1_c_over_v: F) -> Result<(), Error> {
        self.model
            .set_tau1(tau1_c_over_v)
            .map_err(|_| Error::InvalidParameter)
    }
    pub(crate) fn set_tau2(&mut self, tau2_c_over_v: F) -> Result<(), Error> {
        self.model
            .set_tau2(tau2_c_over_v)
            .map_err(|_| Error::InvalidParameter)
    }
    pub(crate) fn set_reference_length_m(&mut self, reference_length_m: F) -> Result<(), Error> {
        self.model
            .set_reference_length_m(reference_length_m)
            .map_err(|_| Error::InvalidParameter)
    }
    pub(crate) fn tau1(&self) -> Result<F, Error> {
        self.model.tau1().ok_or(Error::NoSuchParameter)
    }
    pub(crate) fn tau2(&self) -> Result<F, Error> {
        self.model.tau2().ok_or(Error::NoSuchParameter)
    }
    pub(crate) fn reference_length_m(&self) -> F {
        self.model.reference_length_m()
    }

    /// Steady state at this flow (alpha_dot = 0). On error nothing changes.
    pub(crate) fn reset(&mut self, input: DegInput<F>) -> Result<(), Error> {
        self.model.reset(&input.to_input())?;
        self.ready = true;
        Ok(())
    }

    /// [`Self::reset`] with every static hysteresis block on the chosen branch where alpha
    /// allows it. On error nothing changes.
    pub(crate) fn reset_on_branch(
        &mut self,
        input: DegInput<F>,
        separated: bool,
    ) -> Result<(), Error> {
        self.model.reset_on_branch(&input.to_input(), separated)?;
        self.ready = true;
        Ok(())
    }

    /// One step of `dt_s` ending at `input`. On error nothing changes.
    #[inline]
    pub(crate) fn step(&mut self, dt_s: F, input: DegInput<F>) -> Result<(), Error> {
        if !self.ready {
            return Err(Error::NotReset);
        }
        self.model.step(&input.to_input(), dt_s)?;
        Ok(())
    }

    /// The outputs of the current state.
    pub(crate) fn output(&self) -> Result<AeroOutput<F>, Error> {
        if self.ready {
            Ok(self.model.output())
        } else {
            Err(Error::NotReset)
        }
    }
}

/// `From<AeroOutput<$float>>` for `$output`, the C output struct of that precision (one C
/// type per precision, with the same fields).
macro_rules! output_from_core {
    ($output:ty, $float:ty) => {
        impl From<hialpha_core::aero::AeroOutput<$float>> for $output {
            fn from(o: hialpha_core::aero::AeroOutput<$float>) -> Self {
                Self {
                    cl: o.cl,
                    cd: o.cd,
                    cm: o.cm,
                    x_sep: o.x_sep,
                    flags: o.flags.0,
                }
            }
        }
    };
}
pub(crate) use output_from_core;

// The C caller's compile-time bounds hold for this build's handles.
const _: () = {
    use crate::limits::*;
    assert!(AeroInstance::<f64>::HANDLE_SIZE <= HIALPHA_AERO_STORAGE_MAX_SIZE);
    assert!(AeroInstance::<f32>::HANDLE_SIZE <= HIALPHA_AERO_STORAGE_MAX_SIZE);
    assert!(AeroInstance::<f64>::HANDLE_ALIGN <= HIALPHA_AERO_STORAGE_MAX_ALIGN);
    assert!(AeroInstance::<f32>::HANDLE_ALIGN <= HIALPHA_AERO_STORAGE_MAX_ALIGN);
    assert!(AeroInstance::<f64>::SNAPSHOT_SIZE == HIALPHA_AERO_SNAPSHOT_SIZE);
    assert!(AeroInstance::<f32>::SNAPSHOT_SIZE == HIALPHA_AERO_F32_SNAPSHOT_SIZE);
    // The restore path re-serializes into a stack buffer of HIALPHA_AERO_SNAPSHOT_SIZE bytes.
    assert!(HIALPHA_AERO_F32_SNAPSHOT_SIZE <= HIALPHA_AERO_SNAPSHOT_SIZE);
};
