"""The aircraft FMU `hialpha_aircraft` (FMI 2.0 and 3.0): fmpy's validator finds nothing, the
packaged XML is the committed one, simulate_fmu of a control sequence equals the core's own
flight (hialpha-fmu-tool aircraft-reference, which calls the core directly) to 1e-12 for both
aerodynamic models, FMI 2.0 = FMI 3.0 bitwise, two instances in turn equal each alone, FMU
states roll back exactly (get/set and serialize into a fresh instance), and misuse returns
errors with the state left as it was."""
import math
import subprocess
import unittest
import zipfile

import numpy as np
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

import fmutest as ft

FMUS = {"fmi2": ft.FMU_DIR / "hialpha_aircraft.fmu", "fmi3": ft.FMU_DIR / "hialpha_aircraft-fmi3.fmu"}
ID = "hialpha_aircraft"
INPUTS = ["elevator_deg", "aileron_deg", "rudder_deg", "throttle"]
OUTPUTS = ["airspeed_m_s", "alpha_deg", "beta_deg", "p_deg_s", "q_deg_s", "r_deg_s", "phi_deg",
           "theta_deg", "psi_deg", "north_m", "east_m", "altitude_m", "nz"]
H = 0.01  # communication step: two internal RK4 steps of 5 ms


def trim_start_values():
    md = read_model_description(str(FMUS["fmi2"]))
    by = {v.name: v for v in md.modelVariables}
    return float(by["elevator_deg"].start), float(by["throttle"].start)


def controls(stop_time, h, e0, th0, scale=1.0):
    """Elevator pull and release, an aileron doublet, a rudder pulse and a throttle step
    around the trim controls (e0, th0)."""
    n = int(round(stop_time / h))
    t = np.arange(n + 1) * h
    sig = np.zeros(n + 1, dtype=[("time", float)] + [(k, float) for k in INPUTS])
    sig["time"] = t
    sig["elevator_deg"] = e0 - scale * 6.0 * ((t > 0.3) & (t < 1.5))
    sig["aileron_deg"] = scale * 8.0 * (((t > 0.8) & (t < 1.3)) * 1.0 - ((t > 1.3) & (t < 1.8)))
    sig["rudder_deg"] = scale * 5.0 * ((t > 1.6) & (t < 2.2))
    sig["throttle"] = np.where(t > 1.0, min(1.0, th0 + 0.3), th0)
    return sig


def reference(rows, aero_model=1, trim_airspeed_m_s=None, trim_altitude_m=None):
    args = [str(ft.TOOL), "aircraft-reference", "--aero-model", str(aero_model)]
    if trim_airspeed_m_s is not None:
        args += ["--trim-airspeed-m-s", repr(trim_airspeed_m_s)]
    if trim_altitude_m is not None:
        args += ["--trim-altitude-m", repr(trim_altitude_m)]
    text = "\n".join(",".join(repr(float(x)) for x in r) for r in rows) + "\n"
    p = subprocess.run(args, input=text, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(args)} failed: {p.stderr}")
    return np.array([[float(x) for x in line.split(",")] for line in p.stdout.splitlines()])


def rows_from_result(res):
    t = res["time"]
    rows = [(0.0, *[res[k][0] for k in INPUTS])]
    for k in range(1, len(t)):
        rows.append((t[k] - t[k - 1], *[res[n][k] for n in INPUTS]))
    return rows


def simulate(fmu, sig, start_values=None):
    return simulate_fmu(str(fmu), start_time=0.0, stop_time=float(sig["time"][-1]), step_size=H,
                        output_interval=H, input=sig, start_values=start_values or {},
                        output=INPUTS + OUTPUTS + ["status_flags"])


def slave(version, d, name):
    return ft.Slave(version, d, name, identifier=ID, inputs=INPUTS, outputs=OUTPUTS, kind_param="aero_model")


class Package(unittest.TestCase):
    def test_fmpy_reports_no_problem(self):
        for version, fmu in FMUS.items():
            with self.subTest(version=version):
                self.assertEqual(validate_fmu(str(fmu)), [])

    def test_packaged_xml_is_the_committed_one(self):
        for version, fmu in FMUS.items():
            with zipfile.ZipFile(fmu) as z:
                packaged = z.read("modelDescription.xml").decode()
                names = z.namelist()
            committed = (ft.ROOT / "modelDescription" / "aircraft" / version / "modelDescription.xml").read_text()
            self.assertEqual(packaged, committed)
            plat = "linux64" if version == "fmi2" else "x86_64-linux"
            self.assertIn(f"binaries/{plat}/{ID}.so", names)

    def test_variables_have_their_causality(self):
        md = read_model_description(str(FMUS["fmi3"]))
        by = {v.name: v for v in md.modelVariables}
        for n in INPUTS:
            self.assertEqual(by[n].causality, "input", n)
        for n in OUTPUTS:
            self.assertEqual(by[n].causality, "output", n)
        for n in ["trim_airspeed_m_s", "trim_altitude_m", "aero_model"]:
            self.assertEqual(by[n].causality, "parameter", n)


class Simulate(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        e0, th0 = trim_start_values()
        cls.sig = controls(3.0, H, e0, th0)
        cls.results = {(m, v): simulate(f, cls.sig, {"aero_model": m}) for m in (0, 1) for v, f in FMUS.items()}

    def test_equals_core_flight(self):
        for (m, version), res in self.results.items():
            with self.subTest(aero_model=m, version=version):
                ref = reference(rows_from_result(res), aero_model=m)
                self.assertEqual(len(ref), len(res))
                for j, n in enumerate(OUTPUTS):
                    ft.assert_close(self, res[n], ref[:, j], 1e-12, f"{n} aero_model {m} {version}")

    def test_the_aircraft_manoeuvres_and_models_differ(self):
        for m in (0, 1):
            res = self.results[(m, "fmi2")]
            self.assertGreater(np.ptp(res["alpha_deg"]), 1.0)
            self.assertGreater(np.ptp(res["phi_deg"]), 5.0)
            self.assertGreater(np.ptp(res["north_m"]), 300.0)
        a, b = self.results[(0, "fmi2")], self.results[(1, "fmi2")]
        self.assertGreater(np.max(np.abs(a["q_deg_s"] - b["q_deg_s"])), 1e-6)

    def test_fmi2_and_fmi3_agree_bitwise(self):
        for m in (0, 1):
            a, b = self.results[(m, "fmi2")], self.results[(m, "fmi3")]
            for n in OUTPUTS + ["status_flags"]:
                np.testing.assert_array_equal(a[n], b[n], f"{n}, aero_model {m}")

    def test_trim_parameters_reach_the_model(self):
        sv = {"trim_airspeed_m_s": 120.0, "trim_altitude_m": 1000.0}
        res = simulate(FMUS["fmi2"], self.sig, sv)
        self.assertAlmostEqual(res["airspeed_m_s"][0], 120.0, places=9)
        self.assertAlmostEqual(res["altitude_m"][0], 1000.0, places=9)
        ref = reference(rows_from_result(res), trim_airspeed_m_s=120.0, trim_altitude_m=1000.0)
        for j, n in enumerate(OUTPUTS):
            ft.assert_close(self, res[n], ref[:, j], 1e-12, n)

    def test_unconnected_inputs_keep_level_flight(self):
        res = simulate_fmu(str(FMUS["fmi2"]), stop_time=2.0, step_size=H, output=OUTPUTS)
        self.assertLess(np.max(np.abs(res["altitude_m"] - 3000.0)), 1.0)
        self.assertLess(np.max(np.abs(res["airspeed_m_s"] - 150.0)), 0.1)


class Instances(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dirs = {v: ft.extract(f) for v, f in FMUS.items()}
        e0, th0 = trim_start_values()
        s = controls(1.0, H, e0, th0)
        s2 = controls(1.0, H, e0, th0, scale=-1.5)
        cls.a = [tuple(float(s[n][k]) for n in INPUTS) for k in range(len(s))]
        cls.b = [tuple(float(s2[n][k]) for n in INPUTS) for k in range(len(s2))]

    def alone(self, version, rows):
        s = slave(version, self.dirs[version], "alone")
        out = [s.initialize(rows[0])] + [s.step(H, r) for r in rows[:-1]]
        s.free()
        return np.array(out)

    def test_two_instances_in_turn_equal_each_alone(self):
        for version in FMUS:
            with self.subTest(version=version):
                sa, sb = slave(version, self.dirs[version], "A"), slave(version, self.dirs[version], "B")
                oa, ob = [sa.initialize(self.a[0])], [sb.initialize(self.b[0])]
                for ra, rb in zip(self.a[:-1], self.b[:-1]):
                    oa.append(sa.step(H, ra))
                    ob.append(sb.step(H, rb))
                sa.free()
                sb.free()
                np.testing.assert_array_equal(np.array(oa), self.alone(version, self.a))
                np.testing.assert_array_equal(np.array(ob), self.alone(version, self.b))
                self.assertGreater(np.max(np.abs(np.array(oa) - np.array(ob))), 1e-3)

    def test_variable_steps_land_exactly_and_follow_the_core(self):
        rng = np.random.default_rng(3)
        hs = rng.uniform(1e-3, 0.03, size=60)
        rows = self.a[: len(hs) + 1]
        for version in FMUS:
            s = slave(version, self.dirs[version], "var")
            out = [s.initialize(rows[0])] + [s.step(h, r) for h, r in zip(hs, rows[1:])]
            s.free()
            ref = reference([(0.0, *rows[0])] + [(h, *r) for h, r in zip(hs, rows[1:])])
            ft.assert_close(self, np.array(out), ref, 1e-12, f"variable steps {version}")

    def test_state_get_set_and_serialize_roll_back_exactly(self):
        for version in FMUS:
            with self.subTest(version=version):
                s = slave(version, self.dirs[version], "state")
                s.initialize(self.a[0])
                for r in self.a[:40]:
                    s.step(H, r)
                t_saved, st = s.t, s.get_state()
                blob = s.serialize(st)
                first = [s.step(H, r) for r in self.a[40:90]]
                s.set_state(st)
                s.t = t_saved
                again = [s.step(H, r) for r in self.a[40:90]]
                np.testing.assert_array_equal(np.array(first), np.array(again))
                other = slave(version, self.dirs[version], "other")
                st2 = other.deserialize(blob)
                other.set_state(st2)
                other.t = t_saved
                third = [other.step(H, r) for r in self.a[40:90]]
                np.testing.assert_array_equal(np.array(first), np.array(third))
                self.assertEqual(bytes(other.serialize(st2)), bytes(blob))
                other.free_state(st2)
                other.free()
                s.free_state(st)
                s.free()

    def test_misuse_is_refused_and_changes_nothing(self):
        for version in FMUS:
            with self.subTest(version=version):
                s = slave(version, self.dirs[version], "errors")
                with self.assertRaises(Exception):  # doStep before initialization
                    s.f.doStep(currentCommunicationPoint=0.0, communicationStepSize=H)
                with self.assertRaises(Exception):  # aero_model out of range
                    s.set_int(["aero_model"], [2])
                s.initialize(self.a[0])
                s.step(H, self.a[0])
                st = s.get_state()
                before = bytes(s.serialize(st))
                for h in (0.0, -H, math.nan):
                    with self.assertRaises(Exception):
                        s.f.doStep(currentCommunicationPoint=s.t, communicationStepSize=h)
                with self.assertRaises(Exception):  # NaN input
                    s.set_real(["throttle"], [math.nan])
                with self.assertRaises(Exception):  # fixed parameter after initialization
                    s.set_real(["trim_airspeed_m_s"], [100.0])
                with self.assertRaises(Exception):  # an output
                    s.set_real(["alpha_deg"], [3.0])
                get = s.f.getReal if version == "fmi2" else s.f.getFloat64
                with self.assertRaises(Exception):  # unknown value reference
                    get([9999])
                with self.assertRaises(Exception):  # wrong communication point
                    s.f.doStep(currentCommunicationPoint=s.t + 1.0, communicationStepSize=H)
                st2 = s.get_state()
                self.assertEqual(bytes(s.serialize(st2)), before)
                s.step(H, self.a[1])  # still usable
                s.free_state(st)
                s.free_state(st2)
                s.free()


if __name__ == "__main__":
    unittest.main()
