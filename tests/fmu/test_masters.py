"""The FMUs in other FMI masters: DNV's libcosim (Open Simulation Platform, PyPI libcosimpy,
through the FMI Library) and Ecos (PyPI ecospy, through fmi4c). Each master drives the
aerodynamic FMU (every model kind) and the aircraft FMU (both aerodynamic models) through the
same fixed input sequence as fmpy, called step by step (set inputs, doStep, get outputs) on
the master's own time grid; the outputs must equal fmpy's bit for bit, and fmpy's equal the
core's own simulation (hialpha-fmu-tool) to 1e-12, as in test_simulate and test_aircraft.

The time grids: Ecos (like fmpy) adds the step size to the time, doStep(t, h) with h fixed.
libcosim keeps time in integer nanoseconds and hands the FMU the communication point
t_k = k h_ns / 1e9 and the step t_{k+1} - t_k, both rounded to double, so its step sizes differ
from h by an ulp or two; the FMU integrates over exactly the step it is given, so an fmpy run
with h fixed differs from libcosim's in the last bits (up to 5e-13 m/s in the aircraft's
airspeed). Driven on libcosim's grid, fmpy and libcosim agree bit for bit.

libcosim reads FMI 1.0 and 2.0 only (libcosimpy 0.0.6): given an FMI 3.0 FMU, its
CosimExecution.add_local_slave kills the process with a segmentation fault; the test of that
runs it in a child process and expects exactly that, so a libcosim that learns FMI 3.0 shows
up here. Ecos runs both FMI versions."""
import subprocess
import sys
import unittest

import numpy as np
from fmpy import read_model_description

import fmutest as ft
import test_aircraft as ac

H_AERO, N_AERO = 0.005, 240
H_AIRCRAFT, N_AIRCRAFT = 0.01, 300
AERO_FMUS = {"fmi2": ft.FMU_DIR / "hialpha_aero.fmu", "fmi3": ft.FMU_DIR / "hialpha_aero-fmi3.fmu"}
AIRCRAFT_FMUS = ac.FMUS


def aero_inputs(k):
    """alpha up from 2 deg at 80 deg/s to 50 deg and back, q with it, the airspeed drifting,
    the canard switching every 30 steps."""
    up = k <= N_AERO // 2
    kk = k if up else N_AERO - k
    return [2.0 + 0.4 * kk, 80.0 if up else -80.0, 30.0 + 0.02 * k, 4.0 if (k // 30) % 2 else -2.0]


def aircraft_inputs(k, e0, th0):
    """An elevator doublet, an aileron pulse, a rudder pulse, a throttle step around the trim."""
    e = e0 + (-6.0 if 30 < k <= 90 else 3.0 if 90 < k <= 140 else 0.0)
    return [e, 8.0 if 100 < k <= 130 else 0.0, -4.0 if 160 < k <= 190 else 0.0, th0 + (0.2 if k > 200 else 0.0)]


class Case:
    """One run: the FMU, its plant's variable names, parameters, inputs of initialization and
    of each step."""

    def __init__(self, fmu, identifier, inputs, outputs, params, u0, steps, h):
        self.fmu, self.identifier, self.inputs, self.outputs = fmu, identifier, inputs, outputs
        self.params, self.u0, self.steps, self.h = params, u0, steps, h
        self.grid = "sum"
        md = read_model_description(str(fmu))
        self.var = {v.name: v for v in md.modelVariables}
        self.version = "fmi3" if md.fmiVersion.startswith("3") else "fmi2"

    def times(self):
        """(t_k, h_k) of each doStep on the master's grid: "sum" adds h to t (fmpy, Ecos),
        "ns" is libcosim's integer-nanosecond clock."""
        if self.grid == "sum":
            t, out = 0.0, []
            for _ in self.steps:
                out.append((t, self.h))
                t += self.h
            return out
        ns = int(round(self.h * 1e9))
        return [(k * ns / 1e9, (k + 1) * ns / 1e9 - k * ns / 1e9) for k in range(len(self.steps))]


def aero_case(version, kind):
    return Case(AERO_FMUS[version], "hialpha_aero", ft.INPUTS, ft.OUTPUTS, {"model": kind}, aero_inputs(0),
                [aero_inputs(k) for k in range(1, N_AERO + 1)], H_AERO)


def aircraft_case(version, aero_model):
    e0, th0 = ac.trim_start_values()
    return Case(AIRCRAFT_FMUS[version], ac.ID, ac.INPUTS, ac.OUTPUTS, {"aero_model": aero_model},
                aircraft_inputs(0, e0, th0), [aircraft_inputs(k, e0, th0) for k in range(1, N_AIRCRAFT + 1)],
                H_AIRCRAFT)


def run_fmpy(c):
    d = ft.extract(c.fmu)
    s = ft.Slave(c.version, d, "fmpy", identifier=c.identifier, inputs=c.inputs, outputs=c.outputs,
                 kind_param=next(iter(c.params)))
    s.initialize(c.u0, model=next(iter(c.params.values())))
    out = []
    for (t, h), u in zip(c.times(), c.steps):
        s.t = t
        out.append(s.step(h, u))
    s.free()
    return np.array(out)


def run_libcosim(c):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(CosimLogLevel.ERROR)
    ex = CosimExecution.from_step_size(step_size=int(round(c.h * 1e9)))  # nanoseconds
    idx = ex.add_local_slave(local_slave=CosimLocalSlave(fmu_path=str(c.fmu), instance_name="hialpha"))
    for name, value in c.params.items():
        ex.integer_initial_value(idx, c.var[name].valueReference, value)
    in_vr = [c.var[n].valueReference for n in c.inputs]
    out_vr = [c.var[n].valueReference for n in c.outputs]
    for vr, x in zip(in_vr, c.u0):
        ex.real_initial_value(idx, vr, x)
    manipulator = CosimManipulator.create_override()
    ex.add_manipulator(manipulator=manipulator)
    observer = CosimObserver.create_last_value()
    ex.add_observer(observer=observer)
    out = []
    for u in c.steps:
        manipulator.slave_real_values(idx, in_vr, u)
        if not ex.step(1):
            raise RuntimeError("libcosim: step failed")
        out.append(observer.last_real_values(idx, out_vr))
    return np.array(out)


def run_ecos(c):
    from ecospy import EcosSimulation, EcosSimulationStructure

    structure = EcosSimulationStructure()
    structure.add_model("hialpha", str(c.fmu))
    init = {f"hialpha::{n}": int(v) for n, v in c.params.items()}
    init.update({f"hialpha::{n}": float(x) for n, x in zip(c.inputs, c.u0)})
    structure.add_parameter_set("init", init)
    sim = EcosSimulation(structure=structure, step_size=c.h)
    if not sim.init(parameter_set="init"):
        raise RuntimeError("ecos: init failed")
    out = []
    for u in c.steps:
        for n, x in zip(c.inputs, u):
            sim.set_real(f"hialpha::{n}", x)
        sim.step(1)
        out.append([sim.get_real(f"hialpha::{n}") for n in c.outputs])
    sim.terminate()
    return np.array(out)


def core_aero(c):
    rows = [(0.0, *c.u0)] + [(h, *u) for (_, h), u in zip(c.times(), c.steps)]
    ref = ft.reference(rows, model=c.params["model"])
    return ref[1:, :len(c.outputs)]


def core_aircraft(c):
    rows = [(0.0, *c.u0)] + [(h, *u) for (_, h), u in zip(c.times(), c.steps)]
    ref = ac.reference(rows, aero_model=c.params["aero_model"])
    return ref[1:, :len(c.outputs)]


class Masters(unittest.TestCase):
    def check(self, run, versions, grid="sum"):
        for version in versions:
            cases = [(aero_case(version, k), core_aero) for k in ft.model_kinds()]
            cases += [(aircraft_case(version, m), core_aircraft) for m in (0, 1)]
            for c, core in cases:
                c.grid = grid
                with self.subTest(fmu=c.fmu.name, params=c.params):
                    got, ref = run(c), run_fmpy(c)
                    self.assertEqual(got.shape, (len(c.steps), len(c.outputs)))
                    np.testing.assert_array_equal(got, ref)
                    ft.assert_close(self, ref, core(c), 1e-12, f"fmpy vs the core, {c.fmu.name} {c.params}")
                    self.assertGreater(float(np.ptp(ref[:, 1])), 1e-3, "an output that barely moves proves little")

    def test_libcosim_fmi2_equals_fmpy_and_the_core(self):
        self.check(run_libcosim, ["fmi2"], grid="ns")

    def test_libcosim_s_grid_is_not_fmpy_s(self):
        # Why the libcosim runs are compared on its own grid: on fmpy's they differ.
        c = aircraft_case("fmi2", 1)
        got = run_libcosim(c)
        self.assertFalse(np.array_equal(got, run_fmpy(c)))
        c.grid = "ns"
        np.testing.assert_array_equal(got, run_fmpy(c))

    def test_libcosim_does_not_load_fmi3(self):
        code = (
            "from libcosimpy.CosimExecution import CosimExecution\n"
            "from libcosimpy.CosimSlave import CosimLocalSlave\n"
            "import sys\n"
            "ex = CosimExecution.from_step_size(step_size=1000000)\n"
            "ex.add_local_slave(local_slave=CosimLocalSlave(fmu_path=sys.argv[1], instance_name='x'))\n"
            "print('loaded')\n"
        )
        for fmu in [AERO_FMUS["fmi3"], AIRCRAFT_FMUS["fmi3"]]:
            p = subprocess.run([sys.executable, "-c", code, str(fmu)], capture_output=True, text=True)
            self.assertEqual((p.returncode, "loaded" in p.stdout), (-11, False),
                             f"libcosim and FMI 3.0 ({fmu.name}): exit {p.returncode}; if it now loads, test it above")

    def test_ecos_fmi2_and_fmi3_equal_fmpy_and_the_core(self):
        self.check(run_ecos, ["fmi2", "fmi3"])


if __name__ == "__main__":
    unittest.main()
