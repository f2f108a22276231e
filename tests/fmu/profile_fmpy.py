"""How much of fmpy's simulate_fmu (10 s at 1 ms communication steps, all four inputs
driven, the four outputs recorded) is fmpy and how much the FMU.

The FMU's share is measured natively: tests/fmu/fmu_driver (C, dlopen) makes the same FMU
calls per step (set 4 inputs, doStep, get 4 outputs) without any Python. The rest of the
wall time is fmpy (input interpolation, ctypes marshalling, recording).

Usage (after `cargo xtask fmu` and compiling the driver as 30-fmu.sh does):
  .venv/bin/python tests/fmu/profile_fmpy.py DRIVER
"""
import subprocess
import sys
import time

sys.path.insert(0, __file__.rsplit("/", 1)[0])
import fmutest as ft  # noqa: E402

from fmpy import read_model_description  # noqa: E402


def main():
    driver = sys.argv[1]
    ft.require_built()
    h, stop = 1e-3, 10.0
    n = int(round(stop / h))
    sig = ft.signal(stop_time=stop, h=h)
    unzip = ft.extract(ft.FMU2)
    best = float("inf")
    for _ in range(3):
        t0 = time.perf_counter()
        res = ft.simulate(unzip, sig, h)
        best = min(best, time.perf_counter() - t0)
    assert len(res) == n + 1
    token = read_model_description(unzip).guid
    out = subprocess.run([driver, "time", ft.shared_library(unzip, "fmi2"), token, str(n * 20)],
                         capture_output=True, text=True, check=True).stdout
    per_step_ns = float(next(l.split()[1] for l in out.splitlines() if l.startswith("set4+doStep+get4_ns")))
    fmu_s = per_step_ns * n * 1e-9
    print(f"fmpy simulate_fmu, {stop:g} s at {h * 1e3:g} ms ({n} steps): {best:.3f} s wall (best of 3)")
    print(f"FMU native time for the same calls: {per_step_ns:.0f} ns/step x {n} = {fmu_s * 1e3:.1f} ms")
    print(f"share: FMU {100 * fmu_s / best:.2f} %, fmpy {100 * (1 - fmu_s / best):.2f} %")


if __name__ == "__main__":
    main()
