#!/usr/bin/env bash
# Runs every case class of the fourth virtual lab (train/tests/lab4) at N fresh seeds and
# prints a table: case, seed, named effects, parameters against truth with gains, pass/fail,
# and the pass rates. Usage: scripts/lab4-sweep.sh N [FIRST_SEED]   (default: 3 seeds from 1000)
# LAB4_SWEEP_CLASSES=separation_lag,clean (labels as in the table) runs only those classes.
# Each diagnosis takes 3-50 s; two run at a time.
set -euo pipefail

count="${1:-3}"
first="${2:-1000}"
case "$count$first" in
  *[!0-9]*) echo "usage: $0 N [FIRST_SEED] (whole numbers)" >&2; exit 2 ;;
esac

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
table="$(mktemp)"
trap 'rm -f "$table"' EXIT

cd "$root"
LAB4_SWEEP_SEEDS="$count" LAB4_SWEEP_FIRST="$first" LAB4_SWEEP_TABLE="$table" \
  LAB4_SWEEP_CLASSES="${LAB4_SWEEP_CLASSES:-}" \
  cargo nextest run --release -p hialpha-train --test diagnose_lab4 \
  --run-ignored only --no-capture -E 'test(=sweep)' >&2
echo "lab4 sweep: seeds $first..$((first + count - 1))"
cat "$table"
