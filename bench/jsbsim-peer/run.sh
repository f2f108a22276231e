#!/usr/bin/env bash
# Side-by-side step timing: JSBSim's F-16 (PyPI `jsbsim`, stepped from its Python loop) and
# hialpha's aircraft RK4 step (a small Rust binary), in one run; prints both and the ratio.
# Heavy peer: not part of the default test. Usage: bench/jsbsim-peer/run.sh [steps]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
steps="${1:-200000}"
venv="$here/.venv"
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
    "$venv/bin/pip" install --quiet jsbsim
fi
cargo build --quiet --release --manifest-path "$here/Cargo.toml"
hialpha_line="$("$here/target/release/aircraft-step-peer" "$steps")"
jsbsim_line="$("$venv/bin/python" - "$steps" <<'PY'
import sys, time, jsbsim
n = int(sys.argv[1])
fdm = jsbsim.FGFDMExec(None)  # the package's own aircraft/engine/systems data
fdm.set_debug_level(0)
fdm.load_model("f16")
fdm["ic/h-sl-ft"] = 3280.0
fdm["ic/vc-kts"] = 272.0
fdm["ic/gamma-deg"] = 0.0
fdm.run_ic()
fdm["fcs/throttle-cmd-norm"] = 0.4
t0 = time.perf_counter()
for _ in range(n):
    fdm.run()
dt = time.perf_counter() - t0
print(f"jsbsim_us_per_step {dt * 1e6 / n:.4f}")
PY
)"
echo "$hialpha_line"
echo "$jsbsim_line"
h="${hialpha_line##* }"; j="${jsbsim_line##* }"
python3 -c "print(f'ratio jsbsim/hialpha {float(\"$j\") / float(\"$h\"):.2f}')"
