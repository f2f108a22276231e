//! The lifecycle every opaque C handle shares (`HialphaAeroModel*`, `HialphaAeroModelF32*`,
//! `HialphaAircraft*`): built on the heap or in caller storage, checked by its magic word on
//! every call, ended by destroy or deinit, its state saved and restored as bytes. The entry
//! points of each family are thin wrappers over the functions here.
//!
//! A handle is `repr(C)` with the magic word first, so that the first four bytes of any
//! handle (of any family) can be read to tell live handles from dead or foreign ones before
//! anything else is touched.

use crate::status::{to_status, Error, HialphaStatus, HIALPHA_OK};
use core::ffi::c_void;
use core::mem::{align_of, size_of};

/// Which allocation scheme made a handle, so that `destroy` and `deinit` can refuse the other.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
#[repr(u32)]
enum Owner {
    /// `*_create`: allocated by this library on the heap, freed by `*_destroy`.
    #[cfg_attr(not(feature = "std"), allow(dead_code))]
    Heap = 1,
    /// `*_init`: lives in storage the caller owns; `*_deinit` only marks it dead.
    Caller = 2,
}

/// Written over the magic word when a handle is destroyed or de-initialised.
const DEAD_MAGIC: u32 = 0xDEAD_A1FA;

/// What a handle holds: one aerodynamic model or one aircraft.
pub(crate) trait Instance: Sized {
    /// First word of a live handle of this family; each family has its own, so a handle of
    /// one is refused by the functions of another.
    const MAGIC: u32;
    /// Bytes of a state snapshot.
    const SNAPSHOT_SIZE: usize;
    /// Exact size of a handle holding this: what the caller-storage variant needs.
    const HANDLE_SIZE: usize = size_of::<Handle<Self>>();
    /// Exact alignment of a handle holding this.
    const HANDLE_ALIGN: usize = align_of::<Handle<Self>>();
    /// A fresh instance of the C caller's kind or mode code.
    fn new(code: i32) -> Result<Self, Error>;
    /// Write the snapshot into `buf` (exactly [`Self::SNAPSHOT_SIZE`] bytes).
    fn snapshot(&self, buf: &mut [u8]) -> Result<(), Error>;
    /// Replace the state by a snapshot, validated completely first: a rejected snapshot
    /// leaves the instance as it was.
    fn restore(&mut self, buf: &[u8]) -> Result<(), Error>;
}

/// A C type whose pointers stand for a `Handle<Self::Instance>`.
pub(crate) trait Opaque {
    /// What the handle holds.
    type Instance: Instance;
}

/// One live (or dead) handle.
#[repr(C)]
#[derive(Debug)]
struct Handle<T> {
    magic: u32,
    owner: Owner,
    instance: T,
}

impl<T: Instance> Handle<T> {
    /// Build a handle in caller storage. Checks size and alignment before writing anything.
    ///
    /// # Safety
    /// `storage` must be NULL or valid for writes of `storage_size` bytes.
    unsafe fn init_in(
        code: i32,
        storage: *mut u8,
        storage_size: usize,
    ) -> Result<*mut Self, Error> {
        if storage.is_null() {
            return Err(Error::NullPointer);
        }
        if storage_size < T::HANDLE_SIZE {
            return Err(Error::StorageTooSmall);
        }
        if (storage as usize) % T::HANDLE_ALIGN != 0 {
            return Err(Error::StorageMisaligned);
        }
        let h = Handle {
            magic: T::MAGIC,
            owner: Owner::Caller,
            instance: T::new(code)?,
        };
        let p = storage.cast::<Self>();
        // SAFETY: non-null, aligned, and the caller vouches for enough writable bytes.
        unsafe { p.write(h) };
        Ok(p)
    }

    /// Build a handle on the heap (hosted builds only).
    #[cfg(feature = "std")]
    fn create(code: i32) -> Result<*mut Self, Error> {
        let h = Handle {
            magic: T::MAGIC,
            owner: Owner::Heap,
            instance: T::new(code)?,
        };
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
    unsafe fn destroy(p: *mut Self) -> Result<(), Error> {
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
    unsafe fn deinit(p: *mut Self) -> Result<(), Error> {
        // SAFETY: forwarded contract.
        let h = unsafe { Self::live_mut(p) }?;
        if h.owner != Owner::Caller {
            return Err(Error::WrongAllocation);
        }
        h.magic = DEAD_MAGIC;
        Ok(())
    }

    /// Check that `p` points at a live handle of this family.
    ///
    /// # Safety
    /// `p` must be NULL or point to at least 4 readable bytes; if those bytes hold this
    /// family's magic, to a handle this library built and nobody else aliases mutably.
    unsafe fn live<'a>(p: *const Self) -> Result<&'a Self, Error> {
        if p.is_null() {
            return Err(Error::NullPointer);
        }
        if (p as usize) % T::HANDLE_ALIGN != 0 {
            return Err(Error::InvalidHandle);
        }
        // SAFETY: aligned, non-null; `magic` is the first field of a repr(C) struct, so this
        // reads the first four bytes only.
        let magic = unsafe { core::ptr::addr_of!((*p).magic).read() };
        if magic != T::MAGIC {
            return Err(Error::InvalidHandle);
        }
        // SAFETY: a live handle of this family, per the magic word and the contract.
        Ok(unsafe { &*p })
    }

    /// As [`Self::live`], mutable.
    ///
    /// # Safety
    /// As [`Self::live`], and no other reference to the handle exists during the call.
    unsafe fn live_mut<'a>(p: *mut Self) -> Result<&'a mut Self, Error> {
        // SAFETY: forwarded contract.
        unsafe { Self::live(p) }?;
        // SAFETY: checked live above; exclusivity is the caller's contract.
        Ok(unsafe { &mut *p })
    }
}

/// The handle type behind the C type `O`.
type HandleOf<O> = Handle<<O as Opaque>::Instance>;

/// `*_init`: build an instance of `code` in `storage` and point `*out` at it; on error
/// `*out` is NULL (if `out` is not) and the storage is not written.
///
/// # Safety
/// `storage` must be NULL or valid for writes of `storage_size` bytes; `out` NULL or valid
/// for a write.
pub(crate) unsafe fn init<O: Opaque>(
    code: i32,
    storage: *mut c_void,
    storage_size: usize,
    out: *mut *mut O,
) -> HialphaStatus {
    if out.is_null() {
        return Error::NullPointer.code();
    }
    // SAFETY: storage per contract.
    let (p, status) = match unsafe { HandleOf::<O>::init_in(code, storage.cast(), storage_size) } {
        Ok(p) => (p.cast(), HIALPHA_OK),
        Err(e) => (core::ptr::null_mut(), e.code()),
    };
    // SAFETY: checked non-null; validity is the caller's contract.
    unsafe { out.write(p) };
    status
}

/// `*_create`: allocate an instance of `code` and point `*out` at it; on error `*out` is
/// NULL (if `out` is not).
///
/// # Safety
/// `out` must be NULL or valid for a write.
#[cfg(feature = "std")]
pub(crate) unsafe fn create<O: Opaque>(code: i32, out: *mut *mut O) -> HialphaStatus {
    if out.is_null() {
        return Error::NullPointer.code();
    }
    let (p, status) = match HandleOf::<O>::create(code) {
        Ok(p) => (p.cast(), HIALPHA_OK),
        Err(e) => (core::ptr::null_mut(), e.code()),
    };
    // SAFETY: checked non-null; validity is the caller's contract.
    unsafe { out.write(p) };
    status
}

/// `*_deinit`: end a handle made by `init`.
///
/// # Safety
/// `p` must be NULL or a pointer from `init`/`create`.
pub(crate) unsafe fn deinit<O: Opaque>(p: *mut O) -> HialphaStatus {
    // SAFETY: forwarded contract.
    to_status(unsafe { HandleOf::<O>::deinit(p.cast()) })
}

/// `*_destroy`: free a handle made by `create`.
///
/// # Safety
/// `p` must be NULL or a pointer from `create`/`init` that was not destroyed yet.
#[cfg(feature = "std")]
pub(crate) unsafe fn destroy<O: Opaque>(p: *mut O) -> HialphaStatus {
    // SAFETY: forwarded contract.
    to_status(unsafe { HandleOf::<O>::destroy(p.cast()) })
}

/// Run `f` on the live instance behind `p`, with the status of the outcome.
///
/// # Safety
/// `p` must be NULL or a pointer obtained from create/init (see the crate's safety note).
#[inline(always)]
pub(crate) unsafe fn with_mut<O: Opaque>(
    p: *mut O,
    f: impl FnOnce(&mut O::Instance) -> Result<(), Error>,
) -> HialphaStatus {
    // SAFETY: forwarded contract.
    to_status(unsafe { HandleOf::<O>::live_mut(p.cast()) }.and_then(|h| f(&mut h.instance)))
}

/// Read a value out of the live instance behind `p` into `*out`.
///
/// # Safety
/// As [`with_mut`]; `out` must be NULL or valid for a write of `T`.
#[inline(always)]
pub(crate) unsafe fn read<O: Opaque, T>(
    p: *const O,
    out: *mut T,
    f: impl FnOnce(&O::Instance) -> Result<T, Error>,
) -> HialphaStatus {
    if out.is_null() {
        return Error::NullPointer.code();
    }
    // SAFETY: forwarded contract.
    match unsafe { HandleOf::<O>::live(p.cast()) }.and_then(|h| f(&h.instance)) {
        Ok(v) => {
            // SAFETY: checked non-null; validity is the caller's contract.
            unsafe { out.write(v) };
            HIALPHA_OK
        }
        Err(e) => e.code(),
    }
}

/// `*_get_snapshot`: save the state behind `p` into `buf` (`buf_size` must be the
/// instance's snapshot size).
///
/// # Safety
/// As [`with_mut`]; `buf` must be NULL or valid for writes of `buf_size` bytes.
pub(crate) unsafe fn get_snapshot<O: Opaque>(
    p: *const O,
    buf: *mut u8,
    buf_size: usize,
) -> HialphaStatus {
    if buf.is_null() {
        return Error::NullPointer.code();
    }
    // SAFETY: forwarded contract for p; buf checked non-null, its extent is the caller's
    // contract.
    to_status(unsafe { HandleOf::<O>::live(p.cast()) }.and_then(|h| {
        if buf_size != O::Instance::SNAPSHOT_SIZE {
            return Err(Error::InvalidSnapshot);
        }
        // SAFETY: buf is valid for buf_size bytes, which is a small constant.
        h.instance
            .snapshot(unsafe { core::slice::from_raw_parts_mut(buf, buf_size) })
    }))
}

/// `*_set_snapshot`: restore the state behind `p` from `buf`.
///
/// # Safety
/// As [`with_mut`]; `buf` must be NULL or valid for reads of `buf_size` bytes.
pub(crate) unsafe fn set_snapshot<O: Opaque>(
    p: *mut O,
    buf: *const u8,
    buf_size: usize,
) -> HialphaStatus {
    if buf.is_null() {
        return Error::NullPointer.code();
    }
    // SAFETY: as in get_snapshot.
    unsafe {
        with_mut(p, |h| {
            if buf_size != O::Instance::SNAPSHOT_SIZE {
                return Err(Error::InvalidSnapshot);
            }
            // SAFETY: buf is valid for buf_size bytes, which is a small constant.
            h.restore(core::slice::from_raw_parts(buf, buf_size))
        })
    }
}
