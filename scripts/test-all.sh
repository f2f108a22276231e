#!/usr/bin/env bash
# Every test hialpha has, on a fresh machine of this kind: installs what is missing
# (scripts/setup.sh), then fmt, clippy with warnings denied, the workspace tests (cargo-nextest,
# then the doctests), and each cross-tool stage in scripts/test.d/ (embedded build and QEMU
# comparison, C ABI under valgrind and ASan, FMUs through fmpy, the bounded fuzz run), in
# file-name order.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
start=$(date +%s)
stage() { printf '\n=== %s (%ss)\n' "$1" "$(( $(date +%s) - start ))"; }

stage setup
bash scripts/setup.sh

stage "cargo fmt --check"
cargo fmt --all -- --check

# In the release profile, so that the build scripts and proc macros it compiles (and fmi-sys's
# bindgen run) are the ones the release test build below reuses.
stage "cargo clippy -D warnings"
cargo clippy --workspace --all-targets --locked --release -- -D warnings

# nextest runs the test binaries side by side (one process a test), so one binary's slowest test
# no longer leaves a core idle while the next binary waits; the doctests it does not run follow.
stage "cargo nextest run --workspace"
cargo nextest run --workspace --locked --release --no-fail-fast

stage "cargo test --workspace --doc"
cargo test --workspace --locked --release --doc

for s in scripts/test.d/*.sh; do
  [ -e "$s" ] || continue
  stage "$s"
  bash "$s"
done

stage "all tests passed"
