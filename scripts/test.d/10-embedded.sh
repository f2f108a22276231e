#!/usr/bin/env bash
# The embedded stage: hialpha-core builds for thumbv7em-none-eabihf without std; the firmware
# (firmware/, its own workspace) builds, passes clippy, and runs the shared model sequence on
# QEMU's mps2-an386 (Cortex-M4F); the host runs the same sequence (hialpha-tests'
# embedded-reference); the two outputs must agree bit for bit (every f32 is printed as its hex
# bit pattern). Also checks that the comparison and the firmware's failure exit can fail, and
# reports the firmware's flash and RAM and the QEMU run time. Any missing tool is a failure.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
root=$(pwd)
target=thumbv7em-none-eabihf
# Cargo's target folder of the firmware workspace (CARGO_TARGET_DIR, if set, relative to firmware/).
case "${CARGO_TARGET_DIR:-}" in
  "") fw_target="$root/firmware/target" ;;
  /*) fw_target="$CARGO_TARGET_DIR" ;;
  *) fw_target="$root/firmware/$CARGO_TARGET_DIR" ;;
esac
built_elf="$fw_target/$target/release/hialpha-firmware"
work=$(mktemp -d)
fw_elf="$work/hialpha-firmware.elf"
trap 'rm -rf "$work"' EXIT

for tool in qemu-system-arm arm-none-eabi-size timeout; do
  command -v "$tool" >/dev/null || { echo "10-embedded: FAIL: '$tool' not found (run scripts/setup.sh)" >&2; exit 1; }
done
grep -qx "$target" <<<"$(rustup target list --installed)" \
  || { echo "10-embedded: FAIL: Rust target $target not installed (run scripts/setup.sh)" >&2; exit 1; }

run_qemu() { # elf stdout stderr -> QEMU's exit status
  timeout 120 qemu-system-arm -machine mps2-an386 -cpu cortex-m4 -nographic \
    -semihosting-config enable=on,target=native -kernel "$1" >"$2" 2>"$3" </dev/null
}

# Only the model lines are compared: '#' lines are side-specific notes (stack, timing).
compare() { # firmware-output host-output -> 0 when equal model lines, else the first differences
  local a="$work/cmp.a" b="$work/cmp.b"
  grep -v '^#' "$1" >"$a" || true
  grep -v '^#' "$2" >"$b" || true
  if ! grep -q '^total lines=[1-9][0-9]* fnv=[0-9a-f]\{16\}$' "$a"; then
    echo "firmware output has no 'total' checksum line (incomplete run)"; return 1
  fi
  if ! cmp -s "$a" "$b"; then
    echo "outputs differ ($(wc -l <"$a") firmware lines, $(wc -l <"$b") host lines); first differences:"
    diff "$a" "$b" | head -20 || true
    return 1
  fi
}

echo "--- hialpha-core for $target (no std)"
cargo build --locked --release -p hialpha-core --target "$target"

echo "--- firmware: clippy and build"
(cd firmware && cargo clippy --locked --release -- -D warnings && cargo build --locked --release)
cp "$built_elf" "$fw_elf"

echo "--- firmware on QEMU mps2-an386"
# bash's `time`: wall, user and system seconds of QEMU (the wall time depends on the load).
TIMEFORMAT='%R %U %S'
set +e
{ time run_qemu "$fw_elf" "$work/fw.out" "$work/fw.err"; } 2>"$work/qemu.time"
rc=$?
set -e
read -r q_wall q_user q_sys <"$work/qemu.time"
if [ "$rc" -ne 0 ]; then
  echo "10-embedded: FAIL: firmware exited with status $rc on QEMU (124 = timeout)" >&2
  cat "$work/fw.err" >&2; tail -5 "$work/fw.out" >&2; exit 1
fi

echo "--- host reference"
cargo run --locked --release -q -p hialpha-tests --bin embedded-reference >"$work/host.out"

echo "--- bit-for-bit comparison"
if ! why=$(compare "$work/fw.out" "$work/host.out"); then
  echo "10-embedded: FAIL: firmware and host disagree:" >&2; echo "$why" >&2; exit 1
fi
grep '^sum ' "$work/fw.out"
grep '^total ' "$work/fw.out"

# The comparison itself must catch a single flipped bit: the lowest bit of the first output
# of the second line (its 8th hex digit, mapped through its partner digit with bit 0 flipped).
awk 'NR == 2 { i = index($0, "=") + 8; d = substr($0, i, 1)
               p = index("0123456789abcdef", d); $0 = substr($0, 1, i - 1) substr("1032547698badcfe", p, 1) substr($0, i + 1) }
     { print }' "$work/host.out" >"$work/host.flipped"
if cmp -s "$work/host.out" "$work/host.flipped" || compare "$work/fw.out" "$work/host.flipped" >/dev/null; then
  echo "10-embedded: FAIL: the comparison did not catch a changed output" >&2; exit 1
fi

# A firmware that panics must make QEMU exit with failure (not hang, not succeed).
# (Same target dir: only the firmware crate itself is rebuilt with the feature.)
(cd firmware && cargo build --locked --release -q --features panic-check)
cp "$built_elf" "$work/panic.elf"
rc=0; run_qemu "$work/panic.elf" "$work/panic.out" "$work/panic.err" || rc=$?
if [ "$rc" -eq 0 ] || [ "$rc" -eq 124 ] || ! grep -q 'firmware panic' "$work/panic.err"; then
  echo "10-embedded: FAIL: a panicking firmware gave QEMU status $rc (want non-zero, no timeout)" >&2
  cat "$work/panic.err" >&2; exit 1
fi

echo "--- figures"
read -r text data bss _ < <(arm-none-eabi-size "$fw_elf" | tail -1)
stack=$(sed -n 's/^# firmware: .*peak stack \([0-9]*\) bytes$/\1/p' "$work/fw.out")
[ -n "$stack" ] || { echo "10-embedded: FAIL: firmware did not report its stack use" >&2; exit 1; }
echo "firmware flash: $((text + data)) bytes (text $text + data $data)"
echo "firmware RAM: $((data + bss + stack)) bytes (data $data + bss $bss + peak stack $stack)"
echo "firmware output: $(grep -c '^[a-z]* [0-9]* ' "$work/fw.out") model lines, QEMU run: ${q_wall} s wall, ${q_user} s user + ${q_sys} s system CPU"
echo "10-embedded: ok (firmware on QEMU == host, bit for bit)"
