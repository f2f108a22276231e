#!/usr/bin/env bash
# FMU platform stage: the binaries that `cargo xtask fmu` puts into the FMUs for x86-64 Linux,
# x86-64 Windows (mingw-w64) and aarch64 Linux. Checks each FMU's file list, that every binary
# is stripped, exports exactly the standard's functions (FMI 2.0 common + co-simulation, all of
# FMI 3.0; read from the standard's headers) and needs only system libraries; then runs one C
# co-simulation master (tests/fmu/cosim_trace.c) built natively, with mingw-w64 under wine64 and
# with aarch64 gcc under qemu-aarch64 on a fixed input sequence, and requires the three traces
# to be equal bit for bit (every output printed as its hex bit pattern). Any missing tool is a
# failure (scripts/setup.sh installs them). Runs after 30-fmu.sh, which builds the FMUs.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
t0=$(date +%s)
fail() { echo "31-fmu-platforms: FAIL: $*" >&2; exit 1; }

wine=$(command -v wine64 || echo /usr/lib/wine/wine64)
for tool in x86_64-w64-mingw32-gcc x86_64-w64-mingw32-objdump aarch64-linux-gnu-gcc aarch64-linux-gnu-nm \
  aarch64-linux-gnu-readelf aarch64-linux-gnu-objdump qemu-aarch64 "$wine" nm readelf objdump; do
  command -v "$tool" >/dev/null || fail "'$tool' not found (run scripts/setup.sh)"
done
py=.venv/bin/python
[ -x "$py" ] || fail "$py missing (run scripts/setup.sh)"

meta=$(cargo metadata --format-version 1 --locked)
target=$("$py" -c 'import json,sys; print(json.load(sys.stdin)["target_directory"])' <<<"$meta")
headers=$("$py" -c 'import json,sys,os; print([os.path.dirname(p["manifest_path"]) for p in json.load(sys.stdin)["packages"] if p["name"] == "fmi-sys"][0])' <<<"$meta")
fmu_dir="$target/fmu"
[ -f "$fmu_dir/hialpha_aircraft-aarch64.fmu" ] || cargo xtask fmu
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

echo "31-fmu-platforms: the standard's function names (fmi-sys's copy of the FMI headers)"
# FMI 2.0: the common and co-simulation functions (not model exchange); FMI 3.0: all of them.
awk '/Functions for FMI2 for Model Exchange/ {me = 1} /Functions for FMI2 for Co-Simulation/ {me = 0}
     /^#define fmi2[A-Za-z]+ +fmi2FullName/ && !me {print $2}' "$headers/fmi-standard2/headers/fmi2Functions.h" >"$work/std"
awk '/^#define fmi3[A-Za-z0-9]+ +fmi3FullName/ {print $2}' "$headers/fmi-standard3/headers/fmi3Functions.h" >>"$work/std"
sort -o "$work/std" "$work/std"
[ "$(wc -l <"$work/std")" -eq 109 ] || fail "expected 34 + 75 standard functions, read $(wc -l <"$work/std")"

echo "31-fmu-platforms: FMU contents"
for id in hialpha_aero hialpha_aircraft; do
  for fmu in "$id.fmu" "$id-fmi3.fmu" "$id-aarch64.fmu"; do
    mkdir -p "$work/$fmu"
    (cd "$work/$fmu" && "$OLDPWD/$py" -m zipfile -e "$fmu_dir/$fmu" .)
  done
  diff <(cd "$work/$id.fmu" && find . -type f | sort) - <<EOF || fail "$id.fmu: unexpected file list"
./binaries/linux64/$id.so
./binaries/win64/$id.dll
./documentation/index.html
./modelDescription.xml
EOF
  diff <(cd "$work/$id-fmi3.fmu" && find . -type f | sort) - <<EOF || fail "$id-fmi3.fmu: unexpected file list"
./binaries/aarch64-linux/$id.so
./binaries/x86_64-linux/$id.so
./binaries/x86_64-windows/$id.dll
./documentation/index.html
./modelDescription.xml
EOF
  diff <(cd "$work/$id-aarch64.fmu" && find . -type f | sort) - <<EOF || fail "$id-aarch64.fmu: unexpected file list"
./binaries/linux64/$id.so
./documentation/index.html
./modelDescription.xml
EOF
  cmp -s "$work/$id.fmu/binaries/linux64/$id.so" "$work/$id-fmi3.fmu/binaries/x86_64-linux/$id.so" || fail "$id: FMI 2 and 3 Linux binaries differ"
  cmp -s "$work/$id.fmu/binaries/win64/$id.dll" "$work/$id-fmi3.fmu/binaries/x86_64-windows/$id.dll" || fail "$id: FMI 2 and 3 Windows binaries differ"
  cmp -s "$work/$id-aarch64.fmu/binaries/linux64/$id.so" "$work/$id-fmi3.fmu/binaries/aarch64-linux/$id.so" || fail "$id: FMI 2 and 3 aarch64 binaries differ"
done

echo "31-fmu-platforms: format, symbols stripped, exports, dependencies"
for id in hialpha_aero hialpha_aircraft; do
  d="$work/$id-fmi3.fmu/binaries"
  for plat in x86_64-linux aarch64-linux x86_64-windows; do
    case $plat in
      x86_64-linux) lib="$d/$plat/$id.so"; fmt=elf64-x86-64; pre= ;;
      aarch64-linux) lib="$d/$plat/$id.so"; fmt=elf64-littleaarch64; pre=aarch64-linux-gnu- ;;
      x86_64-windows) lib="$d/$plat/$id.dll"; fmt=pei-x86-64; pre=x86_64-w64-mingw32- ;;
    esac
    grep -q "file format $fmt" <<<"$("${pre}objdump" -f "$lib")" || fail "$plat/$id: not $fmt"
    if [ "$plat" = x86_64-windows ]; then
      grep -q '^no symbols' <<<"$(x86_64-w64-mingw32-objdump -t "$lib")" || fail "$plat/$id: not stripped"
      x86_64-w64-mingw32-objdump -p "$lib" >"$work/pe.txt"
      sed -n '/^\[Ordinal\/Name Pointer\] Table/,/^$/p' "$work/pe.txt" | awk '/^\t\[ *[0-9]+\]/ {print $NF}' | sort >"$work/exports"
      # System DLLs only: no libgcc_s_seh-1.dll, libwinpthread-1.dll or other mingw runtime.
      awk '/DLL Name:/ {print tolower($3)}' "$work/pe.txt" | sort -u >"$work/needs"
      bad=$(grep -Ev '^(kernel32|msvcrt|ntdll|userenv|ws2_32|bcryptprimitives|api-ms-win-core-[a-z0-9-]+)\.dll$' "$work/needs" || true)
    else
      grep -q 'no symbols' <<<"$("${pre}nm" "$lib" 2>&1)" || fail "$plat/$id: not stripped"
      "${pre}nm" -D --defined-only "$lib" | awk '{print $3}' | sort >"$work/exports"
      "${pre}readelf" -d "$lib" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p' | sort -u >"$work/needs"
      bad=$(grep -Ev '^(libc\.so\.6|libm\.so\.6|libgcc_s\.so\.1|ld-linux-(x86-64|aarch64)\.so\.[12])$' "$work/needs" || true)
    fi
    [ -z "$bad" ] || fail "$plat/$id needs non-system libraries: $bad"
    if ! cmp -s "$work/exports" "$work/std"; then
      diff "$work/std" "$work/exports" | head -n 10
      fail "$plat/$id: the export table is not exactly the standard's functions (< missing, > extra)"
    fi
    printf '  %-15s %-17s %8d bytes, %d exports (the standard'"'"'s), needs %s\n' "$plat" "$id" \
      "$(stat -c %s "$lib")" "$(wc -l <"$work/exports")" "$(paste -sd ' ' "$work/needs")"
  done
done

echo "31-fmu-platforms: the C co-simulation master, built for each platform"
cflags=(-std=c99 -O2 -Wall -Wextra -Werror -ffp-contract=off)
gcc "${cflags[@]}" -o "$work/cosim_trace" tests/fmu/cosim_trace.c -ldl
x86_64-w64-mingw32-gcc "${cflags[@]}" -o "$work/cosim_trace.exe" tests/fmu/cosim_trace.c
aarch64-linux-gnu-gcc "${cflags[@]}" -o "$work/cosim_trace.arm" tests/fmu/cosim_trace.c -ldl
tool="$target/release/hialpha-fmu-tool"
ta=$("$tool" token aero)
tc=$("$tool" token aircraft)
d="$work/hialpha_aero-fmi3.fmu/binaries"
da="$work/hialpha_aircraft-fmi3.fmu/binaries"
"$work/cosim_trace" "$d/x86_64-linux/hialpha_aero.so" "$ta" "$da/x86_64-linux/hialpha_aircraft.so" "$tc" \
  >"$work/linux.out" || fail "native run failed"
s=$(date +%s)
qemu-aarch64 -L /usr/aarch64-linux-gnu "$work/cosim_trace.arm" "$d/aarch64-linux/hialpha_aero.so" "$ta" \
  "$da/aarch64-linux/hialpha_aircraft.so" "$tc" >"$work/aarch64.out" || fail "qemu-aarch64 run failed"
echo "  qemu-aarch64: $(( $(date +%s) - s )) s"
export WINEPREFIX="$target/wine" WINEDEBUG=-all WINEDLLOVERRIDES="mscoree,mshtml="
s=$(date +%s)
# Windows paths through wine's Z: drive (the root of the Linux file system).
(cd "$work" && "$wine" cosim_trace.exe "Z:$d/x86_64-windows/hialpha_aero.dll" "$ta" \
  "Z:$da/x86_64-windows/hialpha_aircraft.dll" "$tc" >"$work/windows.out" 2>"$work/windows.err") \
  || { cat "$work/windows.err"; fail "wine64 run failed"; }
echo "  wine64: $(( $(date +%s) - s )) s (the first run creates $WINEPREFIX)"

lines=$(wc -l <"$work/linux.out")
# 2 FMI versions x (5 models x 360 aero lines + 2 aerodynamics x 600 aircraft lines) + "end"
[ "$lines" -eq 6001 ] && [ "$(tail -n 1 "$work/linux.out")" = end ] || fail "native trace incomplete ($lines lines)"
# The runs continued from the FMU state taken half-way repeat the original steps exactly.
awk '$1 ~ /r$/ {k = substr($1, 1, length($1) - 1) " " $2; $1 = ""; $2 = ""; r[k] = $0}
     $1 !~ /r$/ {k = $1 " " $2; $1 = ""; $2 = ""; o[k] = $0}
     END {n = 0; for (k in r) { n++; if (r[k] != o[k]) { print "replay differs: " k; exit 1 } } if (n != 2000) exit 1}' \
  "$work/linux.out" || fail "a replay from a saved FMU state differs from the original run"
for p in aarch64 windows; do
  if ! cmp -s "$work/linux.out" "$work/$p.out"; then
    diff "$work/linux.out" "$work/$p.out" | head -n 6
    fail "$p trace differs from x86-64 Linux"
  fi
done
# The comparison can fail: one bit of one output changed is seen.
awk 'NR == 2000 { d = substr($3, 16, 1); $3 = substr($3, 1, 15) (d == "0" ? "1" : "0") } {print}' \
  "$work/linux.out" >"$work/bad.out"
if cmp -s "$work/linux.out" "$work/bad.out"; then fail "could not corrupt the trace"; fi
echo "  x86-64 Linux == aarch64 Linux (qemu) == x86-64 Windows (wine): $lines lines bit for bit, incl. 2000 replayed steps"

echo "31-fmu-platforms: fmpy's platform names and the FMUs it is given"
(cd tests/fmu && HIALPHA_FMU_DIR="$fmu_dir" "../../$py" -m unittest -v test_packaging)
echo "31-fmu-platforms: ok ($(( $(date +%s) - t0 )) s)"
