//! The host side of the embedded comparison: runs the same model sequence as the Cortex-M4F
//! firmware (`hialpha_embedded_scenario::run`, here on x86-64) and prints the same lines to
//! stdout; scripts/test.d/10-embedded.sh compares the two outputs bit for bit.
//! Exit status 1 (and a message on stderr) when the sequence fails or stdout cannot be written.

use std::fmt::{self, Write as _};
use std::io::{self, Write as _};
use std::process::ExitCode;

/// Collects the text; written to stdout in one go at the end.
struct Text(String);

impl fmt::Write for Text {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        self.0.push_str(s);
        Ok(())
    }
}

fn main() -> ExitCode {
    let mut text = Text(String::new());
    match hialpha_embedded_scenario::run(&mut text) {
        Ok(summary) => {
            let _ = writeln!(
                text,
                "# host: {} lines, checksum {:016x}",
                summary.lines, summary.checksum
            );
            let mut stdout = io::stdout().lock();
            if let Err(e) = stdout
                .write_all(text.0.as_bytes())
                .and_then(|()| stdout.flush())
            {
                eprintln!("embedded-reference: writing stdout: {e}");
                return ExitCode::FAILURE;
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("embedded-reference: {e}");
            ExitCode::FAILURE
        }
    }
}
