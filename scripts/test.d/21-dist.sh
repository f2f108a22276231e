#!/usr/bin/env bash
# The installed C library stage: `cargo xtask dist PREFIX` writes the prefix tree (header,
# static and shared library, pkg-config file, CMake package); the tree is moved elsewhere (it
# must be relocatable) and the README's two C examples are built from it alone, as its C ABI
# section shows: with the README's CMakeLists.txt (find_package(hialpha REQUIRED), the shared
# and the static imported target) and with `pkg-config --cflags --libs hialpha`; each program
# runs and prints what the README says. Also checks the shared library's soname and that it
# exports the C API only. Any missing tool is a failure (scripts/setup.sh installs them).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
t0=$(date +%s)
fail() { echo "21-dist: FAIL: $*" >&2; exit 1; }
# shellcheck source=../lib/readme-c.sh
source scripts/lib/readme-c.sh
for tool in cmake pkg-config gcc ldd nm readelf; do
  command -v "$tool" >/dev/null || fail "'$tool' not found (run scripts/setup.sh)"
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cargo xtask dist "$work/install" >/dev/null
mv "$work/install" "$work/prefix"
prefix="$work/prefix"
diff <(cd "$prefix" && find . \( -type f -o -type l \) | sort) - <<'LIST' || fail "unexpected prefix tree"
./include/hialpha.h
./lib/cmake/hialpha/hialphaConfig.cmake
./lib/cmake/hialpha/hialphaConfigVersion.cmake
./lib/libhialpha.a
./lib/libhialpha.so
./lib/libhialpha.so.0.1
./lib/libhialpha.so.0.1.0
./lib/pkgconfig/hialpha.pc
LIST
grep -q 'Library soname: \[libhialpha.so.0.1\]' <<<"$(readelf -d "$prefix/lib/libhialpha.so")" || fail "soname is not libhialpha.so.0.1"
extra=$(nm -D --defined-only "$prefix/lib/libhialpha.so" | awk '{print $3}' | grep -v '^hialpha_' || true)
[ -z "$extra" ] || fail "the shared library exports more than the C API: $extra"
echo "21-dist: prefix tree relocatable: libhialpha.a $(stat -c %s "$prefix/lib/libhialpha.a") bytes," \
  "libhialpha.so $(stat -L -c %s "$prefix/lib/libhialpha.so") bytes ($(nm -D --defined-only "$prefix/lib/libhialpha.so" | wc -l) exports, all hialpha_*)"

src="$work/src"
mkdir -p "$src"
readme_c_extract "$src"
[ -f "$src/CMakeLists.txt" ] || fail "no cmake block in the README's C API section"
mv "$src/readme_1.c" "$src/aero.c"
mv "$src/readme_2.c" "$src/cobra.c"

echo "21-dist: CMake, find_package(hialpha REQUIRED) (the README's CMakeLists.txt)"
cmake -S "$src" -B "$work/build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_C_FLAGS="-Wall -Wextra -Werror -pedantic" >"$work/cmake.log" 2>&1 || { cat "$work/cmake.log"; fail "cmake configure failed"; }
cmake --build "$work/build" -j 2 >"$work/build.log" 2>&1 || { cat "$work/build.log"; fail "cmake build failed"; }
grep -q "$prefix/lib/libhialpha.so.0.1" <<<"$(ldd "$work/build/aero")" || fail "aero (hialpha::hialpha) does not use the installed shared library"
if grep -q libhialpha <<<"$(ldd "$work/build/cobra")"; then fail "cobra (hialpha::hialpha_static) uses the shared library"; fi
readme_c_check "$work/build/aero" "$work/build/cobra"

echo "21-dist: pkg-config --cflags --libs hialpha"
export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
[ "$(pkg-config --modversion hialpha)" = 0.1.0 ] || fail "pkg-config --modversion hialpha: $(pkg-config --modversion hialpha)"
for prog in aero cobra; do
  # shellcheck disable=SC2046 # pkg-config's output is a list of words
  gcc -std=c99 -Wall -Wextra -Werror -pedantic -O2 -o "$work/pc_$prog" "$src/$prog.c" $(pkg-config --cflags --libs hialpha)
done
readme_c_check "$work/pc_aero" "$work/pc_cobra" env LD_LIBRARY_PATH="$prefix/lib"
# The link must record the soname (DT_NEEDED), not a path: what the loader then finds depends on
# the machine (LD_LIBRARY_PATH, ld.so.cache), so the dynamic section is read, not ldd. Outputs
# are read whole before grep -q: under pipefail a writer cut short by grep's exit fails the line.
grep -q 'Shared library: \[libhialpha.so.0.1\]' <<<"$(readelf -d "$work/pc_aero")" || fail "the pkg-config build does not record libhialpha.so.0.1 (DT_NEEDED)"
if grep -E 'R(UN)?PATH' <<<"$(readelf -d "$work/pc_aero")" | grep -q "$prefix"; then fail "the pkg-config build hard-codes the prefix as its run path"; fi
echo "21-dist: ok: 2 README examples x (CMake shared, CMake static, pkg-config) built from the prefix and run ($(( $(date +%s) - t0 )) s)"
