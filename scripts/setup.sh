#!/usr/bin/env bash
# Installs what a fresh machine of this kind lacks, idempotently.
# Debian packages: libclang-dev (bindgen, for fmi-sys), qemu-system-arm (firmware runs),
# gcc-arm-none-eabi + libnewlib-arm-none-eabi (C firmware test), valgrind (C/FMU leak tests);
# for the FMUs' other platforms: gcc-mingw-w64-x86-64 and wine64 (Windows binaries, built and
# run), gcc-aarch64-linux-gnu, libc6-dev-arm64-cross, qemu-user (aarch64 Linux binaries, built
# and run); cmake and pkg-config (the installed C library's test); libtbb12 (Ecos, an FMI master).
# Rust: the thumbv7em-none-eabihf, x86_64-pc-windows-gnu and aarch64-unknown-linux-gnu targets.
# Python: a venv with the pinned FMI masters for the FMU tests (fmpy, libcosimpy, ecospy).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

need_pkgs=()
for p in libclang-dev qemu-system-arm gcc-arm-none-eabi libnewlib-arm-none-eabi valgrind clang \
  gcc-mingw-w64-x86-64 binutils-mingw-w64-x86-64 wine64 gcc-aarch64-linux-gnu binutils-aarch64-linux-gnu \
  libc6-dev-arm64-cross qemu-user cmake pkg-config libtbb12; do
  grep -q "install ok installed" <<<"$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null)" || need_pkgs+=("$p")
done
if [ ${#need_pkgs[@]} -gt 0 ]; then
  echo "setup: installing Debian packages: ${need_pkgs[*]}"
  if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; else SUDO=; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${need_pkgs[@]}" >/dev/null
fi

installed_targets=$(rustup target list --installed)
for t in thumbv7em-none-eabihf x86_64-pc-windows-gnu aarch64-unknown-linux-gnu; do
  if ! grep -qx "$t" <<<"$installed_targets"; then
    echo "setup: adding Rust target $t"
    rustup target add "$t"
  fi
done
for comp in rustfmt clippy; do
  grep -q "^$comp" <<<"$(rustup component list --installed)" || rustup component add "$comp"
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
if ! "$venv/bin/python" - "$here/scripts/requirements-test.txt" 2>/dev/null <<'PY'
import sys, importlib.metadata as m
for line in open(sys.argv[1]):
    line = line.split("#")[0].strip()
    if "==" in line:
        name, version = line.split("==")
        if m.version(name) != version:
            sys.exit(1)
PY
then
  echo "setup: installing pinned Python packages"
  "$venv/bin/pip" install -q -r "$here/scripts/requirements-test.txt"
fi
echo "setup: ok"
