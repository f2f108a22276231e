#!/usr/bin/env bash
# Installs what a fresh machine of this kind lacks, idempotently.
# Debian packages: libclang-dev (bindgen, for fmi-sys), qemu-system-arm (firmware runs),
# gcc-arm-none-eabi + libnewlib-arm-none-eabi (C firmware test), valgrind (C/FMU leak tests).
# Rust: the thumbv7em-none-eabihf target. Python: a venv with pinned fmpy for the FMU tests.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

need_pkgs=()
for p in libclang-dev qemu-system-arm gcc-arm-none-eabi libnewlib-arm-none-eabi valgrind clang; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need_pkgs+=("$p")
done
if [ ${#need_pkgs[@]} -gt 0 ]; then
  echo "setup: installing Debian packages: ${need_pkgs[*]}"
  if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; else SUDO=; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${need_pkgs[@]}" >/dev/null
fi

if ! rustup target list --installed | grep -q '^thumbv7em-none-eabihf$'; then
  echo "setup: adding Rust target thumbv7em-none-eabihf"
  rustup target add thumbv7em-none-eabihf
fi
for comp in rustfmt clippy; do
  rustup component list --installed | grep -q "^$comp" || rustup component add "$comp"
done

# cargo-nextest runs the workspace tests (scripts/test-all.sh); a machine of this kind has it.
if ! cargo nextest --version >/dev/null 2>&1; then
  echo "setup: installing cargo-nextest"
  cargo install --locked cargo-nextest
fi

# cargo-fuzz (from crates.io) for the C ABI's bounded fuzz run (scripts/test.d/20-ffi.sh); it
# drives the machine's nightly toolchain.
if ! command -v cargo-fuzz >/dev/null 2>&1; then
  echo "setup: installing cargo-fuzz"
  cargo install --locked cargo-fuzz
fi

venv="$here/.venv"
if [ ! -x "$venv/bin/python" ]; then
  echo "setup: creating Python venv $venv"
  python3 -m venv "$venv"
fi
if ! "$venv/bin/python" -c 'import fmpy' 2>/dev/null; then
  echo "setup: installing pinned Python packages"
  "$venv/bin/pip" install -q -r "$here/scripts/requirements-test.txt"
fi
echo "setup: ok"
