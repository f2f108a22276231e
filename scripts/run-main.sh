#!/usr/bin/env bash
# The main job: diagnose the bundled example campaign (see README).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/setup.sh
cargo run --release --locked -p hialpha-train --bin hialpha -- "$@"
