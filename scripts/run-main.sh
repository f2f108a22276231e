#!/usr/bin/env bash
# The main job: diagnose the bundled example campaign (see README).
# With no arguments: hialpha diagnose examples/campaign --out out/diagnosis.
# With arguments: they are passed to hialpha unchanged.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/setup.sh
if [ "$#" -eq 0 ]; then
  set -- diagnose examples/campaign --out out/diagnosis
fi
cargo run --release --locked -p hialpha-train --bin hialpha -- "$@"
