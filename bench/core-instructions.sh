#!/usr/bin/env bash
# The core's separation-lag coefficient step (the default model's cl, samples through stall at
# 30 m/s, 5 ms steps), f64 and f32: ns per step (minimum over batches, wall clock, so it depends
# on the machine's load) beside instructions per step (valgrind callgrind, which does not).
# Usage: bench/core-instructions.sh   (needs valgrind; honours CARGO_TARGET_DIR)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bin=$(cargo bench --locked -p hialpha-core --bench core_min_batch --no-run --message-format=json 2>/dev/null |
  python3 -c 'import json,sys
for l in sys.stdin:
    m = json.loads(l)
    if m.get("reason") == "compiler-artifact" and m["target"]["name"] == "core_min_batch" and m.get("executable"):
        print(m["executable"])')
[ -x "$bin" ] || { echo "core-instructions.sh: no core_min_batch executable" >&2; exit 1; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$bin" separation_lag | tail -n +2 >"$out/ns"
printf '%-44s %8s %14s\n' "step" "ns/step" "instr/step"
for f in f64 f32; do
  steps=$(valgrind --tool=callgrind --callgrind-out-file="$out/cg.$f" \
    --toggle-collect="*callgrind_lag_steps_$f*" "$bin" callgrind "$f" 2>/dev/null | sed -n 's/^steps //p')
  ir=$(sed -n 's/^summary: //p' "$out/cg.$f")
  ns=$(awk -v f="$f" '$1 ~ "/" f "$" {print $2}' "$out/ns")
  printf '%-44s %8s %14.1f\n' "coefficient/separation_lag/$f" "$ns" "$(echo "$ir / $steps" | bc -l)"
done
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
