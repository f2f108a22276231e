//! The printed form of a run: one line per step of each model, every output as the hex bit
//! pattern of its `f32` (so that two runs agree exactly when their lines are equal), and a
//! checksum line per model and for the whole sequence.
//!
//! Line formats (fields separated by one space):
//! - `<tag> <step> <name>=<8 hex digits> ... flags=<hex>`: one step of one model;
//! - `<tag> <step> event <text>`: something the sequence checks besides outputs (a refused
//!   step, a state left unchanged), printed so both sides must agree on it too;
//! - `<tag> <step> event <name>=<hex bytes>`: a byte string, e.g. a serialized model state;
//! - `sum <tag> lines=<n> fnv=<16 hex digits>`: the checksum of that model's lines;
//! - `total lines=<n> fnv=<16 hex digits>`: the checksum of everything before it.
//!
//! The checksum is 64-bit FNV-1a over the little-endian bytes of every printed `u32` (f32 bit
//! patterns, flags, step numbers) and of the event texts and byte strings, in order.

use core::fmt::{self, Write};

const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
const FNV_PRIME: u64 = 0x0000_0100_0000_01b3;

/// 64-bit FNV-1a, fed incrementally.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Fnv1a(u64);

impl Default for Fnv1a {
    fn default() -> Self {
        Fnv1a(FNV_OFFSET)
    }
}

impl Fnv1a {
    /// Feed bytes.
    pub fn bytes(&mut self, data: &[u8]) {
        for &b in data {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(FNV_PRIME);
        }
    }
    /// Feed a `u32` as its 4 little-endian bytes.
    pub fn word(&mut self, w: u32) {
        self.bytes(&w.to_le_bytes());
    }
    /// The hash so far.
    pub fn value(&self) -> u64 {
        self.0
    }
}

/// Writes the lines of a sequence to `out` and keeps the checksums.
#[derive(Debug)]
pub struct Recorder<'w, W: Write> {
    out: &'w mut W,
    run: Fnv1a,
    total: Fnv1a,
    run_lines: u32,
    total_lines: u32,
}

impl<'w, W: Write> Recorder<'w, W> {
    /// A recorder printing to `out`.
    pub fn new(out: &'w mut W) -> Self {
        Recorder {
            out,
            run: Fnv1a::default(),
            total: Fnv1a::default(),
            run_lines: 0,
            total_lines: 0,
        }
    }

    fn word(&mut self, w: u32) {
        self.run.word(w);
        self.total.word(w);
    }

    fn text(&mut self, s: &str) {
        self.run.bytes(s.as_bytes());
        self.total.bytes(s.as_bytes());
    }

    fn count(&mut self) {
        self.run_lines += 1;
        self.total_lines += 1;
    }

    /// One step of model `tag`: each named output as its f32 bits, then the status flags.
    pub fn step(
        &mut self,
        tag: &str,
        step: u32,
        values: &[(&str, f32)],
        flags: u32,
    ) -> fmt::Result {
        write!(self.out, "{tag} {step}")?;
        self.word(step);
        for (name, v) in values {
            let bits = v.to_bits();
            write!(self.out, " {name}={bits:08x}")?;
            self.word(bits);
        }
        writeln!(self.out, " flags={flags:x}")?;
        self.word(flags);
        self.count();
        Ok(())
    }

    /// A checked event of model `tag` at `step` (e.g. a refused step).
    pub fn event(&mut self, tag: &str, step: u32, text: &str) -> fmt::Result {
        writeln!(self.out, "{tag} {step} event {text}")?;
        self.word(step);
        self.text(text);
        self.count();
        Ok(())
    }

    /// A checked event whose payload is a byte string (e.g. a serialized state), printed as
    /// `<tag> <step> event <name>=<hex bytes>`.
    pub fn event_bytes(&mut self, tag: &str, step: u32, name: &str, data: &[u8]) -> fmt::Result {
        write!(self.out, "{tag} {step} event {name}=")?;
        self.word(step);
        self.text(name);
        for b in data {
            write!(self.out, "{b:02x}")?;
        }
        writeln!(self.out)?;
        self.run.bytes(data);
        self.total.bytes(data);
        self.count();
        Ok(())
    }

    /// Close the lines of model `tag` with its checksum line, and start the next model afresh.
    pub fn end_run(&mut self, tag: &str) -> fmt::Result {
        writeln!(
            self.out,
            "sum {tag} lines={} fnv={:016x}",
            self.run_lines,
            self.run.value()
        )?;
        self.run = Fnv1a::default();
        self.run_lines = 0;
        Ok(())
    }

    /// Close the sequence with the overall checksum line; returns (lines, checksum).
    pub fn finish(self) -> Result<(u32, u64), fmt::Error> {
        writeln!(
            self.out,
            "total lines={} fnv={:016x}",
            self.total_lines,
            self.total.value()
        )?;
        Ok((self.total_lines, self.total.value()))
    }
}
