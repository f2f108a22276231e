#!/usr/bin/env bash
# Module cycles: lists every import cycle among sibling modules of the workspace's crates
# (scripts/module-cycles.py) and fails on one in a folder that has none today, so that such a
# folder stays acyclic.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
acyclic=(ffi/src core/src/aircraft core/src/blocks fmu/src/bin train/src/campaign train/src/compare
  train/src/emit train/src/faults train/src/flight train/src/generate train/src/identify
  train/src/nn train/src/simulate)
deny=()
for d in "${acyclic[@]}"; do
  [ -d "$d" ] || { echo "05-module-cycles: FAIL: no folder $d" >&2; exit 1; }
  deny+=(--deny "$d")
done
python3 scripts/module-cycles.py core/src ffi/src fmu/src train/src "${deny[@]}" ||
  { echo "05-module-cycles: FAIL: a cycle in a folder that had none" >&2; exit 1; }
echo "05-module-cycles: ok"
