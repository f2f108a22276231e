"""The aircraft FMU's C entry points called directly through ctypes, as test_c_api does for
the aerodynamic FMU: NULL pointers are answered with errors (never a crash), NaN and infinite
inputs are rejected with the state unchanged (the flight then equals an instance that never
saw them), bad step sizes and communication points change nothing, parameters that cannot be
trimmed are refused with the reason and the old value kept, an FMU state of another FMU or a
corrupted serialization is refused, and instantiation refuses missing arguments or another
token."""
import ctypes as C
import math
import unittest
from pathlib import Path

import test_c_api as base
import fmutest as ft
from fmpy import read_model_description

OK, WARNING, DISCARD, ERROR, FATAL = base.OK, base.WARNING, base.DISCARD, base.ERROR, base.FATAL
FMU2 = ft.FMU_DIR / "hialpha_aircraft.fmu"
FMU3 = ft.FMU_DIR / "hialpha_aircraft-fmi3.fmu"
INPUTS = ["elevator_deg", "aileron_deg", "rudder_deg", "throttle"]
OUTPUTS = ["airspeed_m_s", "alpha_deg", "beta_deg", "p_deg_s", "q_deg_s", "r_deg_s", "phi_deg",
           "theta_deg", "psi_deg", "north_m", "east_m", "altitude_m", "nz"]
H = 0.01


class AircraftCApi(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        ft.require_built()
        d2 = ft.extract(FMU2)
        md2 = read_model_description(d2)
        cls.guid = md2.guid.encode()
        cls.vr = {v.name: v.valueReference for v in md2.modelVariables}
        cls.start = {v.name: v.start for v in md2.modelVariables}
        cls.lib = C.CDLL(str(Path(d2) / "binaries" / "linux64" / "hialpha_aircraft.so"))
        base.setup_lib(cls.lib)
        # The other FMU, for a foreign FMU state.
        d_aero = ft.extract(ft.FMU2)
        cls.aero_guid = read_model_description(d_aero).guid.encode()
        cls.aero = C.CDLL(ft.shared_library(d_aero, "fmi2"))
        base.setup_lib(cls.aero)

    def setUp(self):
        self.log = []

        def logger(env, name, status, category, fmt, arg):
            self.log.append((status, category.decode(), fmt.decode(), arg.decode() if arg else None))

        self.cb_fn = base.LOGGER2(logger)
        self.cb = base.Callbacks2(logger=self.cb_fn)
        self.log3 = []

        def logger3(env, status, category, message):
            self.log3.append((status, category.decode(), message.decode()))

        self.cb3 = base.LOGGER3(logger3)

    def vrs(self, *names):
        return (C.c_uint * len(names))(*[self.vr[n] for n in names])

    @staticmethod
    def reals(*xs):
        return (C.c_double * len(xs))(*xs)

    def last_error(self):
        self.assertTrue(self.log, "no message was logged")
        status, cat, fmt, msg = self.log[-1]
        self.assertEqual(fmt, "%s")
        self.assertIn(status, (ERROR, FATAL))
        return msg

    def inst2(self, name=b"aircraft-c-api"):
        c = self.lib.fmi2Instantiate(name, 1, self.guid, None, C.byref(self.cb), 0, 0)
        self.assertIsNotNone(c, self.log)
        self.addCleanup(self.lib.fmi2FreeInstance, c)
        return c

    def initialized2(self, name=b"aircraft-c-api"):
        c = self.inst2(name)
        L = self.lib
        self.assertEqual(L.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK)
        self.assertEqual(L.fmi2EnterInitializationMode(c), OK)
        self.assertEqual(L.fmi2ExitInitializationMode(c), OK)
        return c

    def outputs2(self, c):
        out = (C.c_double * len(OUTPUTS))()
        self.assertEqual(self.lib.fmi2GetReal(c, self.vrs(*OUTPUTS), len(OUTPUTS), out), OK)
        return list(out)

    def serialized(self, c):
        L = self.lib
        st = C.c_void_p()
        self.assertEqual(L.fmi2GetFMUstate(c, C.byref(st)), OK)
        n = C.c_size_t()
        self.assertEqual(L.fmi2SerializedFMUstateSize(c, st, C.byref(n)), OK)
        buf = C.create_string_buffer(n.value)
        L.fmi2SerializeFMUstate.argtypes = [C.c_void_p, C.c_void_p, C.c_void_p, C.c_size_t]
        self.assertEqual(L.fmi2SerializeFMUstate(c, st, buf, n.value), OK)
        self.assertEqual(L.fmi2FreeFMUstate(c, C.byref(st)), OK)
        return buf.raw

    def test_null_pointers_are_errors(self):
        L = self.lib
        self.assertEqual(L.fmi2DoStep(None, 0.0, H, 1), ERROR)
        self.assertEqual(L.fmi2EnterInitializationMode(None), ERROR)
        self.assertEqual(L.fmi2ExitInitializationMode(None), ERROR)
        self.assertEqual(L.fmi2GetReal(None, self.vrs("alpha_deg"), 1, (C.c_double * 1)()), ERROR)
        self.assertEqual(L.fmi2SetReal(None, self.vrs("elevator_deg"), 1, self.reals(1.0)), ERROR)
        self.assertEqual(L.fmi2Terminate(None), ERROR)
        self.assertEqual(L.fmi2Reset(None), ERROR)
        L.fmi2FreeInstance(None)
        c = self.initialized2()
        self.assertEqual(L.fmi2GetReal(c, None, 1, (C.c_double * 1)()), ERROR)
        self.assertIn("vr is NULL", self.last_error())
        self.assertEqual(L.fmi2GetReal(c, self.vrs("alpha_deg"), 1, None), ERROR)
        self.assertEqual(L.fmi2SetReal(c, self.vrs("elevator_deg"), 1, None), ERROR)
        self.assertEqual(L.fmi2GetInteger(c, self.vrs("status_flags"), 1, None), ERROR)
        self.assertEqual(L.fmi2SetInteger(c, None, 1, (C.c_int * 1)(1)), ERROR)
        self.assertEqual(L.fmi2GetReal(c, None, 0, None), OK)
        self.assertEqual(L.fmi2GetFMUstate(c, None), ERROR)
        self.assertEqual(L.fmi2SetFMUstate(c, None), ERROR)
        self.assertEqual(L.fmi2FreeFMUstate(c, None), ERROR)
        self.assertEqual(L.fmi2SerializedFMUstateSize(c, None, C.byref(C.c_size_t())), ERROR)
        self.assertEqual(L.fmi2DeSerializeFMUstate(c, None, 10, C.byref(C.c_void_p())), ERROR)
        self.assertEqual(L.fmi2GetRealStatus(c, 2, None), ERROR)
        self.assertEqual(L.fmi2SetDebugLogging(c, 1, 1, None), ERROR)
        self.assertEqual(L.fmi2DoStep(c, 0.0, H, 1), OK)  # the instance still works
        # Instantiate without name, callbacks or token, or with another FMU's token: NULL.
        self.assertIsNone(L.fmi2Instantiate(None, 1, self.guid, None, C.byref(self.cb), 0, 0))
        self.assertIsNone(L.fmi2Instantiate(b"x", 1, self.guid, None, None, 0, 0))
        self.assertIsNone(L.fmi2Instantiate(b"x", 1, None, None, C.byref(self.cb), 0, 0))
        self.assertIsNone(L.fmi2Instantiate(b"x", 1, self.aero_guid, None, C.byref(self.cb), 0, 0))
        self.assertIn("does not match", self.last_error())
        # FMI 3.0: NULL out-arguments of doStep, NULL value references, NULL states.
        i3 = L.fmi3InstantiateCoSimulation(b"x3", self.guid, None, False, False, False, False, None, 0, None, self.cb3, None)
        self.assertIsNotNone(i3, self.log3)
        self.addCleanup(L.fmi3FreeInstance, i3)
        self.assertIsNone(L.fmi3InstantiateCoSimulation(b"x3", None, None, False, False, False, False, None, 0, None, self.cb3, None))
        self.assertEqual(L.fmi3EnterInitializationMode(i3, False, 0.0, 0.0, False, 0.0), OK)
        self.assertEqual(L.fmi3ExitInitializationMode(i3), OK)
        b, t = C.c_bool(), C.c_double()
        self.assertEqual(L.fmi3DoStep(i3, 0.0, H, True, None, C.byref(b), C.byref(b), C.byref(t)), ERROR)
        self.assertEqual(L.fmi3DoStep(i3, 0.0, H, True, C.byref(b), C.byref(b), C.byref(b), None), ERROR)
        self.assertEqual(L.fmi3DoStep(i3, 0.0, H, True, C.byref(b), C.byref(b), C.byref(b), C.byref(t)), OK)
        self.assertAlmostEqual(t.value, H, delta=1e-15)
        self.assertEqual(L.fmi3GetFloat64(i3, None, 1, (C.c_double * 1)(), 1), ERROR)
        self.assertEqual(L.fmi3SetFloat64(i3, self.vrs("elevator_deg"), 1, None, 1), ERROR)
        self.assertEqual(L.fmi3GetFMUState(i3, None), ERROR)
        self.assertEqual(L.fmi3SetFMUState(i3, None), ERROR)
        self.assertEqual(L.fmi3DoStep(None, 0.0, H, True, C.byref(b), C.byref(b), C.byref(b), C.byref(t)), ERROR)
        L.fmi3FreeInstance(None)

    def test_nan_inputs_are_rejected_and_nothing_changes(self):
        L = self.lib
        c, ref = self.initialized2(b"nan"), self.initialized2(b"ref")
        e0 = float(self.start["elevator_deg"])
        for inst in (c, ref):
            self.assertEqual(L.fmi2SetReal(inst, self.vrs("elevator_deg"), 1, self.reals(e0 - 4.0)), OK)
            self.assertEqual(L.fmi2DoStep(inst, 0.0, H, 1), OK)
        before = self.serialized(c)
        for name in INPUTS:
            for bad in (math.nan, math.inf, -math.inf):
                # A bad value second of two: the first must not be stored either.
                self.assertEqual(L.fmi2SetReal(c, self.vrs("aileron_deg", name), 2, self.reals(7.0, bad)), ERROR)
                self.assertIn("finite", self.last_error())
        got = (C.c_double * 2)()
        L.fmi2GetReal(c, self.vrs("elevator_deg", "aileron_deg"), 2, got)
        self.assertEqual(list(got), [e0 - 4.0, 0.0])
        self.assertEqual(self.serialized(c), before)
        for inst in (c, ref):
            self.assertEqual(L.fmi2DoStep(inst, H, H, 1), OK)
        self.assertEqual(self.outputs2(c), self.outputs2(ref))

    def test_bad_steps_and_communication_points_change_nothing(self):
        L = self.lib
        c = self.initialized2()
        self.assertEqual(L.fmi2DoStep(c, 0.0, H, 1), OK)
        before, out = self.serialized(c), self.outputs2(c)
        for t, h in [(H, 0.0), (H, -H), (H, math.nan), (H, math.inf), (math.nan, H), (0.0, H), (H + 1.0, H),
                     (H, 1e4)]:  # 1e4 s: more than the 1e6 internal steps a doStep may take
            self.assertEqual(L.fmi2DoStep(c, t, h, 1), ERROR, (t, h))
            self.last_error()
        self.assertEqual(self.serialized(c), before)
        self.assertEqual(self.outputs2(c), out)
        self.assertEqual(L.fmi2DoStep(c, H, H, 1), OK)

    def test_parameters_that_cannot_fly_are_refused(self):
        L = self.lib
        c = self.inst2()
        vr = self.vrs("trim_airspeed_m_s")
        self.assertEqual(L.fmi2SetReal(c, vr, 1, self.reals(20.0)), ERROR)  # in Instantiated
        self.assertIn("no level trim", self.last_error())
        self.assertEqual(L.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK)
        self.assertEqual(L.fmi2EnterInitializationMode(c), OK)
        for bad in (20.0, 0.0, -50.0, math.nan, math.inf):
            self.assertEqual(L.fmi2SetReal(c, vr, 1, self.reals(bad)), ERROR, bad)
            self.last_error()
        got = (C.c_double * 1)()
        self.assertEqual(L.fmi2GetReal(c, vr, 1, got), OK)
        self.assertEqual(got[0], 150.0)  # the old value is kept
        self.assertEqual(L.fmi2SetInteger(c, self.vrs("aero_model"), 1, (C.c_int * 1)(2)), ERROR)
        self.assertIn("must be 0", self.last_error())
        self.assertEqual(L.fmi2SetReal(c, self.vrs("alpha_deg"), 1, self.reals(3.0)), ERROR)
        self.assertIn("output", self.last_error())
        self.assertEqual(L.fmi2GetReal(c, (C.c_uint * 1)(9999), 1, got), ERROR)
        self.assertIn("unknown value reference", self.last_error())
        # A flyable trim is accepted and used.
        self.assertEqual(L.fmi2SetReal(c, vr, 1, self.reals(200.0)), OK)
        self.assertEqual(L.fmi2ExitInitializationMode(c), OK)
        self.assertAlmostEqual(self.outputs2(c)[0], 200.0, delta=1e-9)
        self.assertEqual(L.fmi2SetReal(c, vr, 1, self.reals(150.0)), ERROR)  # fixed after init
        self.last_error()

    def test_foreign_and_corrupted_fmu_states_are_refused(self):
        L = self.lib
        c = self.initialized2()
        self.assertEqual(L.fmi2DoStep(c, 0.0, H, 1), OK)
        good = self.serialized(c)
        out = self.outputs2(c)
        # The aerodynamic FMU's serialized state.
        a = self.aero.fmi2Instantiate(b"aero", 1, self.aero_guid, None, C.byref(self.cb), 0, 0)
        self.assertIsNotNone(a)
        self.addCleanup(self.aero.fmi2FreeInstance, a)
        self.aero.fmi2SetupExperiment(a, 0, 0.0, 0.0, 0, 0.0)
        self.aero.fmi2EnterInitializationMode(a)
        self.aero.fmi2ExitInitializationMode(a)
        sa = C.c_void_p()
        self.assertEqual(self.aero.fmi2GetFMUstate(a, C.byref(sa)), OK)
        n = C.c_size_t()
        self.aero.fmi2SerializedFMUstateSize(a, sa, C.byref(n))
        buf = C.create_string_buffer(n.value)
        self.aero.fmi2SerializeFMUstate.argtypes = [C.c_void_p, C.c_void_p, C.c_void_p, C.c_size_t]
        self.assertEqual(self.aero.fmi2SerializeFMUstate(a, sa, buf, n.value), OK)
        self.aero.fmi2FreeFMUstate(a, C.byref(sa))
        st = C.c_void_p()
        for blob in [buf.raw, good[:-1], good + b"\x01", b"", good[:8] + bytes(len(good) - 8),
                     good[:40] + b"\xff" * 8 + good[48:], good[:-12] + b"\xff" * 8 + good[-4:]]:
            self.assertEqual(L.fmi2DeSerializeFMUstate(c, blob, len(blob), C.byref(st)), ERROR, len(blob))
            self.last_error()
        self.assertEqual(self.serialized(c), good)
        self.assertEqual(self.outputs2(c), out)
        self.assertEqual(L.fmi2DeSerializeFMUstate(c, good, len(good), C.byref(st)), OK)
        self.assertEqual(L.fmi2SetFMUstate(c, st), OK)
        self.assertEqual(L.fmi2FreeFMUstate(c, C.byref(st)), OK)
        self.assertEqual(self.outputs2(c), out)


if __name__ == "__main__":
    unittest.main()
