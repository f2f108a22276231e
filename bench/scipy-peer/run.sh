#!/usr/bin/env bash
# Side-by-side speed benchmark: hialpha's LM with Bayesian regularization (release build)
# against scipy.optimize.least_squares(method="lm") with an analytic Jacobian, on the same
# 50 000-sample, 3-input, 16-hidden-unit (81-weight) problem and the same initial weights.
# Not part of the default test: scipy is installed into a private venv here.
#
# Usage: bench/scipy-peer/run.sh [MAX_SCIPY_EVALUATIONS]   (from anywhere)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
venv="$here/.venv"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT

if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
    "$venv/bin/pip" install --quiet scipy numpy
fi

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), load $(cut -d' ' -f1-3 /proc/loadavg)"
# Writes data.csv + network.json (data, scalings, initial weights) and rust.json (timings).
(cd "$repo" && cargo bench -p hialpha-train --bench lm_peer -- --out "$out") >/dev/null
"$venv/bin/python" "$here/peer.py" "$out" "${1:-200}"
