# Sourced by the C stages (scripts/test.d/20-ffi.sh, 21-dist.sh): the README's C examples as
# they stand in its section 'Using the C ABI'. Expects a `fail` function.

# readme_c_extract DIR: the two ```c blocks as DIR/readme_1.c and DIR/readme_2.c, the ```cmake
# block as DIR/CMakeLists.txt.
readme_c_extract() {
  local dir=$1 n
  awk '/^## Using the C ABI/ {s = 1; next} /^## / {s = 0}
       s && /^```c$/ {n++; f = sprintf("%s/readme_%d.c", dir, n); inb = 1; next}
       s && /^```cmake$/ {f = dir "/CMakeLists.txt"; inb = 1; next}
       inb && /^```$/ {inb = 0; next} inb {print > f}' dir="$dir" README.md
  n=$(ls "$dir"/readme_*.c 2>/dev/null | wc -l)
  [ "$n" -eq 2 ] || fail "expected 2 C blocks in the README's C API section, found $n"
}

# readme_c_check AERO AIRCRAFT [RUNNER...]: run the two programs (through RUNNER, if given) and
# check that they print what the README says.
readme_c_check() {
  local aero=$1 aircraft=$2
  shift 2
  "$@" "$aero" >"$aero.out" || fail "README aero example failed ($aero)"
  grep -Eq '^cl [0-9.-]+ cd [0-9.-]+ cm [0-9.-]+ x_sep [0-9.]+$' "$aero.out" || fail "README aero example printed: $(cat "$aero.out")"
  "$@" "$aircraft" >"$aircraft.out" || fail "README aircraft example failed ($aircraft)"
  # What the README says it shows: alpha past 80 deg, then back under 30 deg, speed down to ~76 m/s.
  awk '{a[NR] = $5; v[NR] = $11} END {
         m = 0; for (i in a) if (a[i] + 0 > m) m = a[i] + 0;
         exit !(NR == 12 && m > 80 && a[NR] + 0 < 30 && v[NR] + 0 < 85 && v[NR] + 0 > 65) }' "$aircraft.out" \
    || { cat "$aircraft.out"; fail "README aircraft example does not fly the Cobra it describes ($aircraft)"; }
}
