#!/usr/bin/env bash
# FMU stage: build both FMUs with `cargo xtask fmu`, run the Python tests (fmpy from the
# repo's .venv) against them, and check 10 000 instantiate/free cycles under valgrind.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."

py=.venv/bin/python
[ -x "$py" ] || { echo "30-fmu: $py missing; run scripts/setup.sh" >&2; exit 1; }
command -v valgrind >/dev/null || { echo "30-fmu: valgrind missing; run scripts/setup.sh" >&2; exit 1; }
command -v cc >/dev/null || { echo "30-fmu: no C compiler (cc)" >&2; exit 1; }

target=$(cargo metadata --format-version 1 --no-deps | "$py" -c 'import json,sys; print(json.load(sys.stdin)["target_directory"])')

# 1. A user's model: the default model.rs with another tau1, built into its own FMUs.
user="$target/fmu-user"
mkdir -p "$user"
tau1=6.25
sed "s/^pub const TAU1_F64: f64 = .*;/pub const TAU1_F64: f64 = $tau1;/" core/src/default_model.rs > "$user/model.rs"
grep -q "TAU1_F64: f64 = $tau1;" "$user/model.rs" || { echo "30-fmu: could not make the user model" >&2; exit 1; }
cargo xtask fmu --model "$user/model.rs" --out "$user"
cp "$target/release/hialpha-fmu-tool" "$user/hialpha-fmu-tool"

# 2. The default FMUs (built last, so target/release holds the default build).
cargo xtask fmu
export HIALPHA_FMU_DIR="$target/fmu"
export HIALPHA_FMU_TOOL="$target/release/hialpha-fmu-tool"

echo "30-fmu: Python tests (fmpy $("$py" -c 'import fmpy; print(fmpy.__version__)'))"
(cd tests/fmu && "../../$py" -m unittest -v test_validate test_simulate test_instances_state test_c_api test_readme_example)

echo "30-fmu: FMU of a user model.rs"
(cd tests/fmu && HIALPHA_FMU_DIR="$user" HIALPHA_FMU_TOOL="$user/hialpha-fmu-tool" HIALPHA_USER_MODEL_TAU1="$tau1" \
  HIALPHA_DEFAULT_FMU_DIR="$target/fmu" "../../$py" -m unittest -v test_user_model)

echo "30-fmu: 10 000 instantiate/free cycles under valgrind"
driver="$target/fmu/fmu_driver"
cc -O2 -Wall -Wextra -Werror -o "$driver" tests/fmu/fmu_driver.c -ldl -lm
token=$("$HIALPHA_FMU_TOOL" token)
valgrind --quiet --leak-check=full --show-leak-kinds=definite,indirect,possible \
  --errors-for-leak-kinds=definite,indirect,possible --error-exitcode=9 \
  "$driver" leak "$target/release/libhialpha_fmu.so" "$token" 10000
echo "30-fmu: ok"
