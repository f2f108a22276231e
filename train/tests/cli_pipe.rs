//! The command line as a Unix pipeline stage: when the reader of its output has gone (`hialpha
//! diagnose ... | head -1`), the tool ends as Unix tools do (SIGPIPE's default action), not
//! with a panic message, and the files it writes are whole.

use std::path::Path;
use std::process::{Command, Stdio};

#[cfg(unix)]
#[test]
fn a_closed_pipe_ends_the_command_without_a_panic_and_the_report_is_whole() {
    use std::os::unix::process::ExitStatusExt;
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/campaign");
    let out = tempfile::tempdir().expect("temp dir");
    let mut child = Command::new(env!("CARGO_BIN_EXE_hialpha"))
        .arg("diagnose")
        .arg(&dir)
        .arg("--no-ceiling")
        .arg("--out")
        .arg(out.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run hialpha");
    // The only read end of the pipe closes before the tool prints its summary.
    drop(child.stdout.take());
    let done = child.wait_with_output().expect("wait for hialpha");
    let stderr = String::from_utf8_lossy(&done.stderr);
    assert!(
        !stderr.contains("panicked"),
        "the tool panicked on a closed pipe: {stderr}"
    );
    assert!(
        done.status.success() || done.status.signal() == Some(13),
        "unexpected end: {:?}, stderr: {stderr}",
        done.status
    );
    let report = std::fs::read_to_string(out.path().join("report.json")).expect("report.json");
    let v: serde_json::Value = serde_json::from_str(&report).expect("report.json is whole JSON");
    assert_eq!(v["format"], "diagnosis/1");
}
