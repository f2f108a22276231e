#!/usr/bin/env bash
# Every benchmark hialpha has, with the figures printed at the end:
#  1. the criterion benches of the workspace packages that have any (core, ffi, fmu: ns per
#     model step / call), read back from target/criterion/*/new/estimates.json;
#  2. the peers in bench/: bench/tract-peer (the same MLP in tract and in hialpha-core, side by
#     side in one process, ns per evaluation and the ratio), and any other bench/<peer>/ that
#     has a run.sh (run as is) or a Cargo.toml (cargo run --release --locked).
# Speed is measured here, never asserted in tests. Not part of scripts/test-all.sh: benchmarks
# need a quiet machine and minutes. Options: --quick (shorter criterion runs), or criterion
# arguments after `--`.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
root=$(pwd)

crit_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) crit_args+=(--warm-up-time 1 --measurement-time 3); shift ;;
    --) shift; crit_args+=("$@"); break ;;
    *) echo "bench.sh: unknown option '$1' (use --quick, or -- <criterion args>)" >&2; exit 2 ;;
  esac
done

failed=()
echo "=== machine"
lscpu | head -20
echo "rustc: $(rustc --version)"

echo
echo "=== criterion benches"
for pkg_dir in core ffi fmu train; do
  [ -d "$pkg_dir/benches" ] || continue
  ls "$pkg_dir"/benches/*.rs >/dev/null 2>&1 || continue
  pkg=$(sed -n 's/^name = "\(.*\)"$/\1/p' "$pkg_dir/Cargo.toml" | head -1)
  echo "--- $pkg"
  # Each bench target on its own (the library's unit-test harness, which `--benches` would
  # include, rejects criterion's options); the options go only to criterion benches (a
  # harness = false bench of its own, like train's lm_peer, takes none).
  for f in "$pkg_dir"/benches/*.rs; do
    b=$(basename "$f" .rs)
    args=()
    if grep -q 'criterion_main!' "$f"; then args=("${crit_args[@]}"); fi
    if ! cargo bench --locked -p "$pkg" --bench "$b" -- "${args[@]}"; then
      failed+=("bench $pkg/$b")
    fi
  done
done

echo
echo "=== peers"
peer_out=$(mktemp)
trap 'rm -f "$peer_out"' EXIT
for dir in bench/*/; do
  dir=${dir%/}
  name=$(basename "$dir")
  if [ -x "$dir/run.sh" ]; then
    echo "--- $name ($dir/run.sh)"
    ( cd "$dir" && ./run.sh ) | tee -a "$peer_out" || failed+=("peer $name")
  elif [ -f "$dir/Cargo.toml" ]; then
    echo "--- $name (cargo run --release)"
    ( cd "$dir" && cargo run --locked --release -q ) | tee -a "$peer_out" || failed+=("peer $name")
  fi
done

echo
echo "=== figures"
printf '%-60s %14s\n' "criterion benchmark" "median (ns)"
found=0
while IFS= read -r est; do
  id=${est#"$root"/target/criterion/}
  id=${id%/new/estimates.json}
  ns=$(python3 -c 'import json,sys; print("%.1f" % json.load(open(sys.argv[1]))["median"]["point_estimate"])' "$est")
  printf '%-60s %14s\n' "$id" "$ns"
  found=1
done < <(find "$root/target/criterion" -path '*/new/estimates.json' 2>/dev/null | sort)
[ "$found" -eq 1 ] || echo "(no criterion results)"
echo
echo "peers:"
if [ -s "$peer_out" ]; then cat "$peer_out"; else echo "(no peer results)"; fi

if [ ${#failed[@]} -gt 0 ]; then
  echo "bench.sh: FAILED: ${failed[*]}" >&2
  exit 1
fi
