#!/usr/bin/env bash
# How the diagnosis's cost grows with the data: the machine, then train's diagnose_scaling
# bench (campaigns of 30 to 250 runs and one with twice the samples per run; see
# train/benches/diagnose_scaling.rs), which prints the load average beside every row.
# Usage: bench/diagnose-scaling.sh [--repeat N] [--max-runs N]   (honours CARGO_TARGET_DIR, RAYON_NUM_THREADS)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
echo "machine: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores, $(free -g | awk '/^Mem:/ {print $2}') GiB; $(rustc --version)"
echo "commit: $(git rev-parse --short HEAD 2>/dev/null || echo '?')"
cargo bench --locked -p hialpha-train --bench diagnose_scaling -- "$@"
