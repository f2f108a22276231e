//! hialpha on a Cortex-M4F: runs the model sequence of `hialpha-embedded-scenario` on QEMU's
//! mps2-an386 and prints its lines to the host over semihosting; then reports its peak stack
//! use (a `#` line, not part of the comparison) and exits through semihosting with success,
//! or with failure on any error or panic, so that QEMU's exit status tells the test.
#![no_std]
#![no_main]

use core::fmt::{self, Write};

use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hio};

/// Buffers one line and hands it to the host in one semihosting write (one trap per line
/// instead of one per formatted fragment).
struct LineWriter {
    stream: hio::HostStream,
    buf: [u8; 512],
    len: usize,
}

impl LineWriter {
    fn flush(&mut self) -> fmt::Result {
        let data = self.buf.get(..self.len).ok_or(fmt::Error)?;
        let r = self.stream.write_all(data).map_err(|()| fmt::Error);
        self.len = 0;
        r
    }
}

impl Write for LineWriter {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        for &b in s.as_bytes() {
            if self.len == self.buf.len() {
                self.flush()?;
            }
            if let Some(slot) = self.buf.get_mut(self.len) {
                *slot = b;
                self.len += 1;
            }
            if b == b'\n' {
                self.flush()?;
            }
        }
        Ok(())
    }
}

/// Bytes of the stack that were written since reset: cortex-m-rt (feature `paint-stack`)
/// filled `_stack_end.._stack_start` with `STACK_PAINT_VALUE`; the stack grows down from
/// `_stack_start`, so the lowest word no longer holding the paint marks the peak.
fn peak_stack_bytes() -> usize {
    extern "C" {
        static _stack_start: u32;
        static _stack_end: u32;
    }
    // Only the addresses of the two linker symbols are taken (never their values).
    let top = core::ptr::addr_of!(_stack_start) as usize;
    let bottom = core::ptr::addr_of!(_stack_end) as usize;
    let mut addr = bottom;
    while addr < top {
        // SAFETY: `addr` is word-aligned (both bounds are, per link.x) and lies in the stack
        // region, RAM owned by this single-threaded program.
        let w = unsafe { core::ptr::read_volatile(addr as *const u32) };
        if w != cortex_m_rt::STACK_PAINT_VALUE {
            break;
        }
        addr += 4;
    }
    top - addr
}

fn fail() -> ! {
    debug::exit(debug::EXIT_FAILURE);
    loop {
        cortex_m::asm::bkpt();
    }
}

#[entry]
fn main() -> ! {
    if cfg!(feature = "panic-check") {
        panic!("deliberate panic (feature panic-check)");
    }
    let Ok(stream) = hio::hstdout() else { fail() };
    let mut out = LineWriter {
        stream,
        buf: [0; 512],
        len: 0,
    };
    match hialpha_embedded_scenario::run(&mut out) {
        Ok(summary) => {
            let r = writeln!(
                out,
                "# firmware: {} lines, checksum {:016x}, peak stack {} bytes",
                summary.lines,
                summary.checksum,
                peak_stack_bytes()
            );
            if r.is_err() {
                fail();
            }
            debug::exit(debug::EXIT_SUCCESS);
        }
        Err(e) => {
            cortex_m_semihosting::heprintln!("firmware: {}", e);
            fail();
        }
    }
    loop {
        cortex_m::asm::bkpt();
    }
}

#[panic_handler]
fn panic(info: &core::panic::PanicInfo) -> ! {
    cortex_m_semihosting::heprintln!("firmware panic: {}", info);
    fail()
}
