//! Pointer-free byte encoding of model states (for FMU state serialization and checkpoints).
//!
//! One description of each state's fields ([`Codec`]) drives both directions, so the writer
//! and the reader cannot disagree. Encoding: floats as little-endian IEEE-754 (bit-exact),
//! booleans as one byte 0/1, small integers as little-endian u32.

use crate::real::Real;

/// Why a byte buffer could not be written or read as a state.
#[derive(Clone, Copy, PartialEq, Eq, Debug, Hash)]
pub enum StateBytesError {
    /// The output buffer is shorter than the serialized length.
    BufferTooSmall,
    /// The input length is not the serialized length of this state type.
    WrongLength,
    /// The input does not start with the state's magic bytes.
    BadMagic,
    /// The input was written by an unsupported format version.
    UnsupportedVersion,
    /// The input holds a state of the other float type (f32 versus f64).
    WrongFloatType,
    /// A field is out of range (non-finite float, boolean other than 0/1, index too large,
    /// unknown model kind).
    InvalidContent,
}

impl core::fmt::Display for StateBytesError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            StateBytesError::BufferTooSmall => "buffer too small for the serialized state",
            StateBytesError::WrongLength => "serialized state has the wrong length",
            StateBytesError::BadMagic => "not a serialized hialpha state (bad magic)",
            StateBytesError::UnsupportedVersion => "unsupported serialized state version",
            StateBytesError::WrongFloatType => "serialized state is of the other float type",
            StateBytesError::InvalidContent => "serialized state holds an out-of-range field",
        })
    }
}

#[cfg(feature = "std")]
impl std::error::Error for StateBytesError {}

/// Visits every field of a state in a fixed order, reading or writing it.
pub(crate) trait Codec<F> {
    /// A float field.
    fn real(&mut self, v: &mut F);
    /// A boolean field.
    #[allow(dead_code)] // used by the hysteresis block state
    fn flag(&mut self, v: &mut bool);
    /// A small unsigned integer field.
    fn word(&mut self, v: &mut u32);
}

/// Writes fields into a buffer; `ok` turns false if the buffer ran out.
pub(crate) struct Encoder<'b> {
    pub buf: &'b mut [u8],
    pub pos: usize,
    pub ok: bool,
}

impl Encoder<'_> {
    fn put(&mut self, bytes: &[u8]) {
        let end = self.pos + bytes.len();
        match self.buf.get_mut(self.pos..end) {
            Some(dst) => {
                dst.copy_from_slice(bytes);
                self.pos = end;
            }
            None => self.ok = false,
        }
    }
}

impl<F: Real> Codec<F> for Encoder<'_> {
    fn real(&mut self, v: &mut F) {
        let end = self.pos + F::BYTES;
        let written = match self.buf.get_mut(self.pos..end) {
            Some(dst) => v.write_le(dst),
            None => false,
        };
        if written {
            self.pos = end;
        } else {
            self.ok = false;
        }
    }
    fn flag(&mut self, v: &mut bool) {
        self.put(&[u8::from(*v)]);
    }
    fn word(&mut self, v: &mut u32) {
        self.put(&v.to_le_bytes());
    }
}

/// Reads fields from a buffer; `ok` turns false on a short buffer or an invalid field
/// (non-finite float, boolean byte other than 0/1).
pub(crate) struct Decoder<'b> {
    pub buf: &'b [u8],
    pub pos: usize,
    pub ok: bool,
}

impl<'b> Decoder<'b> {
    fn take(&mut self, n: usize) -> Option<&'b [u8]> {
        let s = self.buf.get(self.pos..self.pos + n);
        match s {
            Some(_) => self.pos += n,
            None => self.ok = false,
        }
        s
    }
}

impl<F: Real> Codec<F> for Decoder<'_> {
    fn real(&mut self, v: &mut F) {
        match self.take(F::BYTES).and_then(F::read_le) {
            Some(x) if x.is_finite() => *v = x,
            _ => self.ok = false,
        }
    }
    fn flag(&mut self, v: &mut bool) {
        match self.take(1) {
            Some([0]) => *v = false,
            Some([1]) => *v = true,
            _ => self.ok = false,
        }
    }
    fn word(&mut self, v: &mut u32) {
        match self.take(4).and_then(|b| <[u8; 4]>::try_from(b).ok()) {
            Some(b) => *v = u32::from_le_bytes(b),
            None => self.ok = false,
        }
    }
}
