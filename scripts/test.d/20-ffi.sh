#!/usr/bin/env bash
# The C ABI stage (issues 6 and 7): builds hialpha-ffi's static and shared libraries; checks that the
# header compiles on its own as C99 and C++17; builds the C tests (C99, -Wall -Wextra -Werror
# -pedantic) and the C++17 example and runs them: the API test (every error path), the
# comparison with the Rust core's own outputs (ffi/examples/core_reference.rs, 1e-12), the
# new-user program and the C++ example; the aircraft API test (every error path) and the
# replay of the Rust core's aircraft flights (ffi/examples/aircraft_reference.rs, bit for bit);
# the C examples of the README's C API section; runs them all under valgrind (no errors, no leaks) and
# once with AddressSanitizer + UBSan; builds the thumbv7em static library, links the C firmware
# (tests/c/embedded) with arm-none-eabi-gcc, runs it on QEMU mps2-an386 and compares its output
# bit for bit with the same program's host run, and likewise a double-precision aircraft flight
# (tests/c/embedded/aircraft_trace.c); runs the cargo-fuzz targets (c_api, aircraft_api) for a
# bounded time each.
# Every tool is required: a missing one fails the stage (scripts/setup.sh installs them).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
root=$(pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "20-ffi: FAIL: $*" >&2; exit 1; }
t0=$(date +%s)
step() { echo "--- $* (at $(( $(date +%s) - t0 )) s)"; }
# shellcheck source=../lib/readme-c.sh
source scripts/lib/readme-c.sh

fuzz_seconds=${HIALPHA_FUZZ_SECONDS:-20}
fuzz_aircraft_seconds=${HIALPHA_FUZZ_AIRCRAFT_SECONDS:-10}
thumb=thumbv7em-none-eabihf
inc="$root/ffi/include"
cflags=(-std=c99 -Wall -Wextra -Werror -pedantic -O2 -g -I"$inc")
cxxflags=(-std=c++17 -Wall -Wextra -Werror -pedantic -O2 -g -I"$inc")
libs=(-lpthread -ldl -lm)

for tool in gcc g++ valgrind arm-none-eabi-gcc arm-none-eabi-size arm-none-eabi-nm arm-none-eabi-objdump python3 qemu-system-arm timeout cmp; do
  command -v "$tool" >/dev/null || fail "'$tool' not found (run scripts/setup.sh)"
done
targets=$(rustup target list --installed)
grep -qx "$thumb" <<<"$targets" || fail "Rust target $thumb not installed (run scripts/setup.sh)"
toolchains=$(rustup toolchain list)
grep -q '^nightly' <<<"$toolchains" || fail "no nightly Rust toolchain (cargo fuzz needs one)"
cargo +nightly fuzz --version >/dev/null 2>&1 || fail "cargo-fuzz not installed (run scripts/setup.sh)"

step "hialpha-ffi static + shared libraries and the reference programs (release)"
# The workspace with its examples resolves the same features as `cargo test --workspace
# --release`, so after the test stage this reuses its build instead of compiling the
# dependencies a second time with another feature set.
cargo build --locked --release --workspace --lib --examples
case "${CARGO_TARGET_DIR:-}" in
  "") tdir="$root/target" ;;
  /*) tdir="$CARGO_TARGET_DIR" ;;
  *) tdir="$root/$CARGO_TARGET_DIR" ;;
esac
lib_a="$tdir/release/libhialpha_ffi.a"
lib_dir="$tdir/release"
[ -f "$lib_a" ] && [ -f "$lib_dir/libhialpha_ffi.so" ] || fail "libraries not built"

step "header stands alone (C99 and C++17, warnings as errors)"
printf '#include "hialpha.h"\nint main(void) { return hialpha_abi_version() == HIALPHA_ABI_VERSION ? 0 : 1; }\n' >"$work/h.c"
gcc "${cflags[@]}" -o "$work/h_c" "$work/h.c" "$lib_a" "${libs[@]}"
g++ "${cxxflags[@]}" -o "$work/h_cpp" -x c++ "$work/h.c" -x none "$lib_a" "${libs[@]}"
"$work/h_c" && "$work/h_cpp" || fail "ABI version of header and library differ"

step "build the C tests and the C++ example"
for t in test_api compare_core new_user test_aircraft compare_aircraft; do
  gcc "${cflags[@]}" -o "$work/$t" "tests/c/$t.c" "$lib_a" "${libs[@]}"
  gcc "${cflags[@]}" -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all \
    -o "$work/$t.asan" "tests/c/$t.c" "$lib_a" "${libs[@]}"
done
g++ "${cxxflags[@]}" -o "$work/example" tests/c/example.cpp -L"$lib_dir" -lhialpha_ffi -Wl,-rpath,"$lib_dir"
ldd "$work/example" >"$work/example.ldd"
grep -q "$lib_dir/libhialpha_ffi.so" "$work/example.ldd" || fail "the C++ example does not use the shared library"

step "Rust core reference runs (aerodynamic models, aircraft flights)"
"$lib_dir/examples/core_reference" >"$work/reference.txt"
"$lib_dir/examples/aircraft_reference" >"$work/aircraft_reference.txt"

step "the README's C examples (section 'Using the C ABI'), compiled as they stand"
readme_c_extract "$work"
for n in 1 2; do
  gcc "${cflags[@]}" -o "$work/readme_$n" "$work/readme_$n.c" "$lib_a" "${libs[@]}"
done

step "run: API test, comparison with the core, new-user program, C++ example"
"$work/test_api" | tail -n 3
"$work/compare_core" "$work/reference.txt"
"$work/new_user" >"$work/new_user.out" || { cat "$work/new_user.out"; fail "new_user failed"; }
tail -n 1 "$work/new_user.out"
"$work/example"
"$work/test_aircraft" | tail -n 2
"$work/compare_aircraft" "$work/aircraft_reference.txt"
readme_c_check "$work/readme_1" "$work/readme_2"
echo "README C examples: 2 compiled and run"

step "the aircraft comparison can fail: one output bit changed is rejected"
awk '/^O / && ++n == 400 { d = substr($3, 16, 1); $3 = substr($3, 1, 15) (d == "0" ? "1" : "0") } {print}' \
  "$work/aircraft_reference.txt" >"$work/aircraft_reference.bad"
if cmp -s "$work/aircraft_reference.txt" "$work/aircraft_reference.bad"; then fail "could not build the corrupted aircraft reference"; fi
if "$work/compare_aircraft" "$work/aircraft_reference.bad" >"$work/bad_ac.out" 2>&1; then
  fail "compare_aircraft accepted a corrupted reference"
fi
grep -q "airspeed_m_s: C" "$work/bad_ac.out" || fail "compare_aircraft failed for another reason: $(tail -n 2 "$work/bad_ac.out")"

step "the comparison can fail: a reference cl changed in its 7th mantissa hex digit (~1e-9) is rejected"
# S lines: S dt alpha q V canard status cl ...; the first f64 step's cl is changed.
awk '/^P 64/ {p = 1} /^P 32/ {p = 0}
     p && /^S / && !done { d = substr($8, 10, 1); $8 = substr($8, 1, 9) (d == "0" ? "1" : "0") substr($8, 11); done = 1 }
     {print}' "$work/reference.txt" >"$work/reference.bad"
if cmp -s "$work/reference.txt" "$work/reference.bad"; then fail "could not build the corrupted reference"; fi
if "$work/compare_core" "$work/reference.bad" >"$work/bad.out" 2>&1; then
  fail "compare_core accepted a corrupted reference"
fi
grep -q "CHECK failed\|cl: C" "$work/bad.out" || fail "compare_core failed for another reason: $(tail -n 2 "$work/bad.out")"

step "valgrind (memcheck: no errors, no leaks of any kind)"
vg=(valgrind -q --error-exitcode=99 --leak-check=full --show-leak-kinds=all --errors-for-leak-kinds=all)
"${vg[@]}" "$work/test_api" >/dev/null || fail "valgrind: test_api"
"${vg[@]}" "$work/compare_core" "$work/reference.txt" >/dev/null || fail "valgrind: compare_core"
"${vg[@]}" "$work/new_user" >/dev/null || fail "valgrind: new_user"
"${vg[@]}" "$work/example" >/dev/null || fail "valgrind: example (shared library)"
"${vg[@]}" "$work/test_aircraft" >/dev/null || fail "valgrind: test_aircraft"
"${vg[@]}" "$work/compare_aircraft" "$work/aircraft_reference.txt" >/dev/null || fail "valgrind: compare_aircraft"
"${vg[@]}" "$work/readme_1" >/dev/null || fail "valgrind: README aero example"
"${vg[@]}" "$work/readme_2" >/dev/null || fail "valgrind: README aircraft example"
echo "valgrind: 8 programs clean"

step "AddressSanitizer + UndefinedBehaviorSanitizer"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
"$work/test_api.asan" >/dev/null || fail "ASan: test_api"
"$work/compare_core.asan" "$work/reference.txt" >/dev/null || fail "ASan: compare_core"
"$work/new_user.asan" >/dev/null || fail "ASan: new_user"
"$work/test_aircraft.asan" >/dev/null || fail "ASan: test_aircraft"
"$work/compare_aircraft.asan" "$work/aircraft_reference.txt" >/dev/null || fail "ASan: compare_aircraft"
unset ASAN_OPTIONS UBSAN_OPTIONS
echo "sanitizers: 5 programs clean"

step "thumbv7em static library (no std) and the C firmware"
cargo rustc --locked --release -p hialpha-ffi --lib --crate-type staticlib --target "$thumb" --no-default-features
lib_thumb="$tdir/$thumb/release/libhialpha_ffi.a"
arm=(-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16)
emb=tests/c/embedded
arm-none-eabi-gcc "${cflags[@]}" -ffp-contract=off "${arm[@]}" -ffunction-sections -fdata-sections \
  -c "$emb/f32_trace.c" -o "$work/f32_trace.o"
arm-none-eabi-gcc -std=c99 -Wall -Wextra -Werror -O2 "${arm[@]}" -c "$emb/startup.c" -o "$work/startup.o"
arm-none-eabi-gcc "${arm[@]}" -T "$emb/mps2_an386.ld" -nostartfiles --specs=nano.specs --specs=rdimon.specs \
  -Wl,--gc-sections -Wl,-z,noexecstack -Wl,--no-warn-rwx-segments -o "$work/firmware.elf" \
  "$work/startup.o" "$work/f32_trace.o" "$lib_thumb" -lm
arm-none-eabi-size "$work/firmware.elf"
arm-none-eabi-nm "$lib_thumb" 2>/dev/null >"$work/lib_thumb.nm" || true
# No Rust panic reachable from the C API (call graph of the linked firmware; see the script).
python3 "$emb/panic_paths.py" "$work/firmware.elf" || fail "a Rust panic is reachable from the C API in the firmware"
grep -q 'T hialpha_aero_f32_step' "$work/lib_thumb.nm" || fail "cannot read the thumbv7em library's symbols"
grep -q 'T hialpha_aircraft_step' "$work/lib_thumb.nm" || fail "the thumbv7em library lacks the aircraft API"
if grep -q 'hialpha_aero_create\|hialpha_aero_f32_create\|hialpha_aircraft_create\|hialpha_aircraft_destroy' "$work/lib_thumb.nm"; then
  fail "the no-std library exports heap functions"
fi
echo "firmware: no heap API in the no-std library"

step "firmware on QEMU mps2-an386 vs the host run of the same program"
rc=0
timeout 120 qemu-system-arm -machine mps2-an386 -cpu cortex-m4 -nographic \
  -semihosting-config enable=on,target=native -kernel "$work/firmware.elf" \
  >"$work/qemu.out" 2>"$work/qemu.err" </dev/null || rc=$?
[ "$rc" -eq 0 ] || { cat "$work/qemu.err"; tail -n 5 "$work/qemu.out"; fail "firmware exited with $rc on QEMU (124 = timeout)"; }
gcc "${cflags[@]}" -ffp-contract=off -o "$work/f32_trace" "$emb/f32_trace.c" "$lib_a" "${libs[@]}"
"$work/f32_trace" >"$work/host.out" || fail "host f32 trace failed: $(grep ERROR "$work/host.out" | head -n 3)"
grep -v '^#' "$work/qemu.out" >"$work/qemu.lines" || true
grep -v '^#' "$work/host.out" >"$work/host.lines" || true
grep -q '^end lines=[1-9][0-9]* failures=0$' "$work/qemu.lines" || fail "firmware run incomplete or failed: $(tail -n 2 "$work/qemu.lines")"
if ! cmp -s "$work/qemu.lines" "$work/host.lines"; then
  diff "$work/qemu.lines" "$work/host.lines" | head -n 10
  fail "firmware and host outputs differ"
fi
for k in 0 1 2 3 4; do # the snapshot replays inside the trace repeat their originals exactly
  if grep -qx "$k unavailable" "$work/host.lines"; then continue; fi
  for n in 199 299; do
    a=$(awk -v k="$k" -v n="$n" '$1==k && $2==n {print $4,$5,$6,$7,$8}' "$work/host.lines")
    b=$(awk -v k="$k" -v n="-$n" '$1==k && $2==n {print $4,$5,$6,$7,$8}' "$work/host.lines")
    [ -n "$a" ] && [ "$a" = "$b" ] || fail "kind $k: replay of step $n differs ('$a' vs '$b')"
  done
done
echo "firmware == host: $(wc -l <"$work/host.lines") lines bit for bit ($(tail -n 1 "$work/host.lines"))"

step "aircraft firmware (f64 in software) on QEMU mps2-an386 vs the host run of the same program"
arm-none-eabi-gcc "${cflags[@]}" -ffp-contract=off "${arm[@]}" -ffunction-sections -fdata-sections \
  -c "$emb/aircraft_trace.c" -o "$work/aircraft_trace.o"
arm-none-eabi-gcc "${arm[@]}" -T "$emb/mps2_an386.ld" -nostartfiles --specs=nano.specs --specs=rdimon.specs \
  -Wl,--gc-sections -Wl,-z,noexecstack -Wl,--no-warn-rwx-segments -o "$work/aircraft_fw.elf" \
  "$work/startup.o" "$work/aircraft_trace.o" "$lib_thumb" -lm
arm-none-eabi-size "$work/aircraft_fw.elf"
python3 "$emb/panic_paths.py" "$work/aircraft_fw.elf" || fail "a Rust panic is reachable from the aircraft C API in the firmware"
rc=0
timeout 300 qemu-system-arm -machine mps2-an386 -cpu cortex-m4 -nographic \
  -semihosting-config enable=on,target=native -kernel "$work/aircraft_fw.elf" \
  >"$work/ac_qemu.out" 2>"$work/ac_qemu.err" </dev/null || rc=$?
[ "$rc" -eq 0 ] || { cat "$work/ac_qemu.err"; tail -n 5 "$work/ac_qemu.out"; fail "aircraft firmware exited with $rc on QEMU (124 = timeout)"; }
gcc "${cflags[@]}" -ffp-contract=off -o "$work/aircraft_trace" "$emb/aircraft_trace.c" "$lib_a" "${libs[@]}"
"$work/aircraft_trace" >"$work/ac_host.out" || fail "host aircraft trace failed: $(grep ERROR "$work/ac_host.out" | head -n 3)"
grep -v '^#' "$work/ac_qemu.out" >"$work/ac_qemu.lines" || true
grep -v '^#' "$work/ac_host.out" >"$work/ac_host.lines" || true
grep -q '^end lines=[1-9][0-9]* failures=0$' "$work/ac_qemu.lines" || fail "aircraft firmware run incomplete or failed: $(tail -n 2 "$work/ac_qemu.lines")"
if ! cmp -s "$work/ac_qemu.lines" "$work/ac_host.lines"; then
  diff "$work/ac_qemu.lines" "$work/ac_host.lines" | head -n 10
  fail "aircraft firmware and host outputs differ"
fi
a=$(awk '$1 == 300 {$1 = ""; print}' "$work/ac_host.lines")
b=$(awk '$1 == -300 {$1 = ""; print}' "$work/ac_host.lines")
c=$(awk '$1 == -301 {$1 = ""; print}' "$work/ac_host.lines")
[ -n "$a" ] && [ "$a" = "$b" ] && [ "$b" = "$c" ] || fail "aircraft snapshot replay or refused calls changed the flight"
echo "aircraft firmware == host: $(wc -l <"$work/ac_host.lines") lines bit for bit ($(tail -n 1 "$work/ac_host.lines"))"

step "cargo fuzz: c_api for ${fuzz_seconds} s from the committed seeds"
mkdir -p "$work/corpus"
(cd ffi/fuzz && cargo +nightly fuzz run c_api "$work/corpus" seeds/c_api -- \
  -max_total_time="$fuzz_seconds" -max_len=2048 -print_final_stats=1 >"$work/fuzz.log" 2>&1) \
  || { grep -v '^#' "$work/fuzz.log" | tail -n 40; fail "fuzzer found a failure (see above)"; }
grep -E '^stat::number_of_executed_units|^#[0-9]+.*DONE' "$work/fuzz.log" | tail -n 2

step "cargo fuzz: aircraft_api for ${fuzz_aircraft_seconds} s from the committed seeds"
mkdir -p "$work/corpus_ac"
(cd ffi/fuzz && cargo +nightly fuzz run aircraft_api "$work/corpus_ac" seeds/aircraft_api -- \
  -max_total_time="$fuzz_aircraft_seconds" -max_len=2048 -print_final_stats=1 >"$work/fuzz_ac.log" 2>&1) \
  || { grep -v '^#' "$work/fuzz_ac.log" | tail -n 40; fail "fuzzer found a failure in the aircraft API (see above)"; }
grep -E '^stat::number_of_executed_units|^#[0-9]+.*DONE' "$work/fuzz_ac.log" | tail -n 2

echo "20-ffi: ok ($(( $(date +%s) - t0 )) s)"
