//! The object behind an opaque `HialphaAeroModel*` / `HialphaAeroModelF32*`: one aerodynamic
//! model (parameters + state + last outputs), and the checks every entry point runs on it.
//!
//! The struct is `repr(C)` with the magic word first, so that the first four bytes of any
//! handle (of either precision) can be read to tell live handles from dead or foreign ones
//! before anything else is touched.

use crate::status::Error;
use core::mem::{align_of, size_of};
use hialpha_core::aero::{AeroInput, AeroModel, AeroModelSet, AeroOutput, AeroState, ModelKind};
use hialpha_core::{default_model, Real};

/// Which allocation scheme made a handle, so that `destroy` and `deinit` can refuse the other.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
#[repr(u32)]
pub(crate) enum Owner {
    /// `*_create`: allocated by this library on the heap, freed by `*_destroy`.
    #[cfg_attr(not(feature = "std"), allow(dead_code))]
    Heap = 1,
    /// `*_init`: lives in storage the caller owns; `*_deinit` only marks it dead.
    Caller = 2,
}

/// Written over the magic word when a handle is destroyed or de-initialised.
pub(crate) const DEAD_MAGIC: u32 = 0xDEAD_A1FA;

/// What differs between the two precisions of the API.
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

/// One model instance.
#[repr(C)]
#[derive(Debug)]
pub(crate) struct Handle<F: Family> {
    magic: u32,
    owner: Owner,
    /// False between init/create and the first successful reset or restore: the core model
    /// starts settled at alpha = 0, V = 0, which is no caller's initial condition.
    ready: bool,
    /// Parameters, overrides and dynamic state; the outputs are a function of the state.
    model: AeroModel<'static, F>,
}

/// The flow of one sample as the C caller gives it (degrees), before conversion.
#[derive(Clone, Copy, Debug)]
pub(crate) struct DegInput<F> {
    pub alpha_deg: F,
    pub q_deg_s: F,
    pub airspeed_m_s: F,
    pub canard_deg: F,
}

impl<F: Family> DegInput<F> {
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

impl<F: Family> Handle<F> {
    /// Exact storage size for the caller-storage variant.
    pub(crate) const SIZE: usize = size_of::<Self>();
    /// Exact storage alignment for the caller-storage variant.
    pub(crate) const ALIGN: usize = align_of::<Self>();
    /// Bytes of a snapshot: the core's serialized [`AeroState`] (its own header carries a
    /// magic word, format version, float width and model kind, all checked on restore).
    pub(crate) const SNAPSHOT_SIZE: usize = AeroState::<F>::SERIALIZED_LEN;

    fn new(kind: i32, owner: Owner) -> Result<Self, Error> {
        let kind = u32::try_from(kind)
            .ok()
            .and_then(ModelKind::from_index)
            .ok_or(Error::InvalidModelKind)?;
        let model = AeroModel::new(F::default_set(), kind).map_err(|e| match e {
            hialpha_core::aero::AeroError::KindUnavailable => Error::ModelUnavailable,
            _ => Error::InvalidParameter,
        })?;
        Ok(Handle {
            magic: F::MAGIC,
            owner,
            ready: false,
            model,
        })
    }

    /// Build a handle in caller storage. Checks size and alignment before writing anything.
    ///
    /// # Safety
    /// `storage` must be NULL or valid for writes of `storage_size` bytes.
    pub(crate) unsafe fn init_in(
        kind: i32,
        storage: *mut u8,
        storage_size: usize,
    ) -> Result<*mut Self, Error> {
        if storage.is_null() {
            return Err(Error::NullPointer);
        }
        if storage_size < Self::SIZE {
            return Err(Error::StorageTooSmall);
        }
        if (storage as usize) % Self::ALIGN != 0 {
            return Err(Error::StorageMisaligned);
        }
        let h = Self::new(kind, Owner::Caller)?;
        let p = storage.cast::<Self>();
        // SAFETY: non-null, aligned, and the caller vouches for SIZE writable bytes.
        unsafe { p.write(h) };
        Ok(p)
    }

    /// Build a handle on the heap (hosted builds only).
    #[cfg(feature = "std")]
    pub(crate) fn create(kind: i32) -> Result<*mut Self, Error> {
        let h = Self::new(kind, Owner::Heap)?;
        let layout = std::alloc::Layout::new::<Self>();
        // SAFETY: the layout has non-zero size (the handle holds at least the magic word).
        let p = unsafe { std::alloc::alloc(layout) }.cast::<Self>();
        if p.is_null() {
            return Err(Error::OutOfMemory);
        }
        // SAFETY: freshly allocated with this type's layout.
        unsafe { p.write(h) };
        Ok(p)
    }

    /// Free a heap handle.
    ///
    /// # Safety
    /// `p` must be NULL or a pointer this library returned and that was not freed since.
    #[cfg(feature = "std")]
    pub(crate) unsafe fn destroy(p: *mut Self) -> Result<(), Error> {
        // SAFETY: forwarded contract.
        let h = unsafe { Self::live_mut(p) }?;
        if h.owner != Owner::Heap {
            return Err(Error::WrongAllocation);
        }
        h.magic = DEAD_MAGIC;
        // SAFETY: allocated in `create` with this layout; the handle owns no other resource.
        unsafe { std::alloc::dealloc(p.cast(), std::alloc::Layout::new::<Self>()) };
        Ok(())
    }

    /// Mark a caller-storage handle dead (its bytes belong to the caller again).
    ///
    /// # Safety
    /// As [`Self::live_mut`].
    pub(crate) unsafe fn deinit(p: *mut Self) -> Result<(), Error> {
        // SAFETY: forwarded contract.
        let h = unsafe { Self::live_mut(p) }?;
        if h.owner != Owner::Caller {
            return Err(Error::WrongAllocation);
        }
        h.magic = DEAD_MAGIC;
        Ok(())
    }

    /// Check that `p` points at a live handle of this precision.
    ///
    /// # Safety
    /// `p` must be NULL or point to at least 4 readable bytes; if those bytes hold this
    /// precision's magic, to a handle this library built and nobody else aliases mutably.
    pub(crate) unsafe fn live<'a>(p: *const Self) -> Result<&'a Self, Error> {
        if p.is_null() {
            return Err(Error::NullPointer);
        }
        if (p as usize) % Self::ALIGN != 0 {
            return Err(Error::InvalidHandle);
        }
        // SAFETY: aligned, non-null; `magic` is the first field of a repr(C) struct, so this
        // reads the first four bytes only.
        let magic = unsafe { core::ptr::addr_of!((*p).magic).read() };
        if magic != F::MAGIC {
            return Err(Error::InvalidHandle);
        }
        // SAFETY: a live handle of this precision, per the magic word and the contract.
        Ok(unsafe { &*p })
    }

    /// As [`Self::live`], mutable.
    ///
    /// # Safety
    /// As [`Self::live`], and no other reference to the handle exists during the call.
    pub(crate) unsafe fn live_mut<'a>(p: *mut Self) -> Result<&'a mut Self, Error> {
        // SAFETY: forwarded contract.
        unsafe { Self::live(p) }?;
        // SAFETY: checked live above; exclusivity is the caller's contract.
        Ok(unsafe { &mut *p })
    }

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

    /// Write the snapshot into `buf` (exactly [`Self::SNAPSHOT_SIZE`] bytes).
    pub(crate) fn snapshot(&self, buf: &mut [u8]) -> Result<(), Error> {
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

    /// Replace the state by a snapshot. The core validates every byte before the state is
    /// replaced, so a rejected snapshot leaves the handle as it was.
    ///
    /// Only canonical snapshots are accepted: the state must serialize back to exactly `buf`.
    /// The core's reader checks every byte itself (since the fuzzer found it accepting a set
    /// reserved byte); this re-check keeps the promise "restore then save gives the same bytes"
    /// independent of the reader's details.
    pub(crate) fn restore(&mut self, buf: &[u8]) -> Result<(), Error> {
        let state = AeroState::<F>::from_bytes(buf).map_err(|_| Error::InvalidSnapshot)?;
        let mut canonical = [0u8; crate::limits::HIALPHA_AERO_SNAPSHOT_SIZE];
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

// The C caller's compile-time bounds hold for this build's handles.
const _: () = {
    use crate::limits::*;
    assert!(Handle::<f64>::SIZE <= HIALPHA_AERO_STORAGE_MAX_SIZE);
    assert!(Handle::<f32>::SIZE <= HIALPHA_AERO_STORAGE_MAX_SIZE);
    assert!(Handle::<f64>::ALIGN <= HIALPHA_AERO_STORAGE_MAX_ALIGN);
    assert!(Handle::<f32>::ALIGN <= HIALPHA_AERO_STORAGE_MAX_ALIGN);
    assert!(Handle::<f64>::SNAPSHOT_SIZE == HIALPHA_AERO_SNAPSHOT_SIZE);
    assert!(Handle::<f32>::SNAPSHOT_SIZE == HIALPHA_AERO_F32_SNAPSHOT_SIZE);
    // The restore path re-serializes into a stack buffer of HIALPHA_AERO_SNAPSHOT_SIZE bytes.
    assert!(HIALPHA_AERO_F32_SNAPSHOT_SIZE <= HIALPHA_AERO_SNAPSHOT_SIZE);
};
