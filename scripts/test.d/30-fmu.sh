#!/usr/bin/env bash
# FMU stage: build the FMUs (hialpha_aero and hialpha_aircraft, FMI 2.0 and 3.0) with `cargo xtask fmu`, run the Python tests (fmpy from the
# repo's .venv, and the other masters libcosim and Ecos: test_masters) against them, and check 10 000 instantiate/free cycles under
# valgrind. The user-model FMU is built for the host only (--host-only); the cross-built binaries are checked by 31-fmu-platforms.sh.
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
cargo xtask fmu --model "$user/model.rs" --out "$user" --host-only
cp "$target/release/hialpha-fmu-tool" "$user/hialpha-fmu-tool"

# 2. The default FMUs (built last, so target/release holds the default build).
cargo xtask fmu
export HIALPHA_FMU_DIR="$target/fmu"
export HIALPHA_FMU_TOOL="$target/release/hialpha-fmu-tool"

echo "30-fmu: Python tests (fmpy $("$py" -c 'import fmpy; print(fmpy.__version__)'); other masters: libcosimpy $("$py" -c 'import importlib.metadata as m; print(m.version("libcosimpy"))'), ecospy $("$py" -c 'import importlib.metadata as m; print(m.version("ecospy"))'))"
(cd tests/fmu && "../../$py" -m unittest -v test_validate test_simulate test_instances_state test_c_api test_readme_example test_aircraft test_aircraft_c_api test_masters)

echo "30-fmu: FMU of a user model.rs"
(cd tests/fmu && HIALPHA_FMU_DIR="$user" HIALPHA_FMU_TOOL="$user/hialpha-fmu-tool" HIALPHA_USER_MODEL_TAU1="$tau1" \
  HIALPHA_DEFAULT_FMU_DIR="$target/fmu" "../../$py" -m unittest -v test_user_model)

# The aircraft trims once per parameter set and process (aircraft_plant.rs: Plant::new keeps the
# latest trimmed plant), so its cycles cost about what the aero FMU's do.
echo "30-fmu: instantiate/free cycles under valgrind (10 000 of each FMU)"
driver="$target/fmu/fmu_driver"
cc -O2 -Wall -Wextra -Werror -o "$driver" tests/fmu/fmu_driver.c -ldl -lm
# The binaries as packaged (target/release holds whichever plant was built last).
so_dir="$target/fmu/so"
"$py" - "$target/fmu" "$so_dir" <<'PY'
import sys, zipfile, pathlib
src, dst = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
dst.mkdir(parents=True, exist_ok=True)
for name in ["hialpha_aero", "hialpha_aircraft"]:
    with zipfile.ZipFile(src / f"{name}.fmu") as z:
        (dst / f"{name}.so").write_bytes(z.read(f"binaries/linux64/{name}.so"))
PY
for plant in aero:10000 aircraft:10000; do
  name=${plant%%:*}; n=${plant##*:}
  token=$("$HIALPHA_FMU_TOOL" token "$name")
  valgrind --quiet --leak-check=full --show-leak-kinds=definite,indirect,possible \
    --errors-for-leak-kinds=definite,indirect,possible --error-exitcode=9 \
    "$driver" leak "$so_dir/hialpha_$name.so" "$token" "$n"
done
echo "30-fmu: ok"
