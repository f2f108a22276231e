#!/usr/bin/env bash
# Side-by-side speed benchmark: hialpha's LM with Bayesian regularization (release build)
# against scipy.optimize.least_squares(method="lm") with an analytic Jacobian, on the same
# 50 000-sample, 3-input, 16-hidden-unit (81-weight) problem and the same initial weights.
# Both are timed to the noise floor (training MSE within 1 % of the realised noise variance).
# Not part of the default test: scipy is installed into a private venv here.
#
# Usage: bench/scipy-peer/run.sh [MAX_SCIPY_EVALUATIONS]      (from anywhere)
#   INIT_SEEDS="default 1 3"  initial-weight seeds to compare on ("default" = the benchmark's
#                             own, seed ^ 0x5EED); LM convergence depends on the start, so
#                             one start alone is not a fair figure.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
venv="$here/.venv"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
    "$venv/bin/pip" install --quiet scipy numpy
fi

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), load $(cut -d' ' -f1-3 /proc/loadavg)"
(cd "$repo" && cargo bench -p hialpha-train --bench lm_peer --no-run) >/dev/null 2>&1
for s in ${INIT_SEEDS:-default 1 3}; do
    out="$work/$s"
    mkdir -p "$out"
    args=(--out "$out")
    [ "$s" = default ] || args+=(--init-seed "$s")
    echo
    echo "=== initial weights: $s ==="
    # Writes data.csv + network.json (data, scalings, initial weights) and rust.json.
    (cd "$repo" && cargo bench -q -p hialpha-train --bench lm_peer -- "${args[@]}") >/dev/null
    "$venv/bin/python" "$here/peer.py" "$out" "${1:-100}" | tail -n +2
done
