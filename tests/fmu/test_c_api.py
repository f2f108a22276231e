"""The C entry points called directly through ctypes: the state machine refuses misuse with
an error status and a logged reason, NULL pointers are answered with errors, NaN inputs are
rejected with the state unchanged, the instance name is copied, the logger gets "%s", every
resource-location form is accepted, and unsupported functions say why."""
import ctypes as C
import math
import unittest

import fmutest as ft
from fmpy import read_model_description

OK, WARNING, DISCARD, ERROR, FATAL = 0, 1, 2, 3, 4
VR = {}

# FMI 2.0 logger: variadic in C. On x86-64 the first vararg arrives in the sixth integer
# register, so a six-argument callback sees the message that belongs to the "%s" format.
LOGGER2 = C.CFUNCTYPE(None, C.c_void_p, C.c_char_p, C.c_int, C.c_char_p, C.c_char_p, C.c_char_p)


class Callbacks2(C.Structure):
    _fields_ = [
        ("logger", LOGGER2),
        ("allocateMemory", C.c_void_p),
        ("freeMemory", C.c_void_p),
        ("stepFinished", C.c_void_p),
        ("componentEnvironment", C.c_void_p),
    ]


LOGGER3 = C.CFUNCTYPE(None, C.c_void_p, C.c_int, C.c_char_p, C.c_char_p)


def setup_lib(lib2):
    f = lib2
    f.fmi2Instantiate.restype = C.c_void_p
    f.fmi2Instantiate.argtypes = [C.c_char_p, C.c_int, C.c_char_p, C.c_char_p, C.c_void_p, C.c_int, C.c_int]
    f.fmi2FreeInstance.argtypes = [C.c_void_p]
    for n in ["fmi2EnterInitializationMode", "fmi2ExitInitializationMode", "fmi2Terminate", "fmi2Reset", "fmi2CancelStep"]:
        getattr(f, n).argtypes = [C.c_void_p]
    f.fmi2SetupExperiment.argtypes = [C.c_void_p, C.c_int, C.c_double, C.c_double, C.c_int, C.c_double]
    f.fmi2DoStep.argtypes = [C.c_void_p, C.c_double, C.c_double, C.c_int]
    for n in ["fmi2GetReal", "fmi2SetReal"]:
        getattr(f, n).argtypes = [C.c_void_p, C.c_void_p, C.c_size_t, C.c_void_p]
    for n in ["fmi2GetInteger", "fmi2SetInteger", "fmi2GetBoolean", "fmi2SetBoolean"]:
        getattr(f, n).argtypes = [C.c_void_p, C.c_void_p, C.c_size_t, C.c_void_p]
    f.fmi2GetFMUstate.argtypes = [C.c_void_p, C.c_void_p]
    f.fmi2SetFMUstate.argtypes = [C.c_void_p, C.c_void_p]
    f.fmi2FreeFMUstate.argtypes = [C.c_void_p, C.c_void_p]
    f.fmi2SerializedFMUstateSize.argtypes = [C.c_void_p, C.c_void_p, C.c_void_p]
    f.fmi2DeSerializeFMUstate.argtypes = [C.c_void_p, C.c_void_p, C.c_size_t, C.c_void_p]
    f.fmi2SetDebugLogging.argtypes = [C.c_void_p, C.c_int, C.c_size_t, C.c_void_p]
    f.fmi2GetDirectionalDerivative.argtypes = [C.c_void_p] + [C.c_void_p, C.c_size_t] * 2 + [C.c_void_p, C.c_void_p]
    f.fmi2GetRealStatus.argtypes = [C.c_void_p, C.c_int, C.c_void_p]
    f.fmi2GetBooleanStatus.argtypes = [C.c_void_p, C.c_int, C.c_void_p]
    f.fmi2GetTypesPlatform.restype = C.c_char_p
    f.fmi2GetVersion.restype = C.c_char_p
    f.fmi3GetVersion.restype = C.c_char_p
    f.fmi3InstantiateCoSimulation.restype = C.c_void_p
    f.fmi3InstantiateCoSimulation.argtypes = [C.c_char_p, C.c_char_p, C.c_char_p, C.c_bool, C.c_bool, C.c_bool, C.c_bool,
                                             C.c_void_p, C.c_size_t, C.c_void_p, LOGGER3, C.c_void_p]
    f.fmi3InstantiateModelExchange.restype = C.c_void_p
    f.fmi3InstantiateModelExchange.argtypes = [C.c_char_p, C.c_char_p, C.c_char_p, C.c_bool, C.c_bool, C.c_void_p, LOGGER3]
    f.fmi3FreeInstance.argtypes = [C.c_void_p]
    f.fmi3EnterInitializationMode.argtypes = [C.c_void_p, C.c_bool, C.c_double, C.c_double, C.c_bool, C.c_double]
    f.fmi3ExitInitializationMode.argtypes = [C.c_void_p]
    f.fmi3EnterEventMode.argtypes = [C.c_void_p]
    f.fmi3DoStep.argtypes = [C.c_void_p, C.c_double, C.c_double, C.c_bool, C.c_void_p, C.c_void_p, C.c_void_p, C.c_void_p]
    for n in ["fmi3GetFloat64", "fmi3SetFloat64", "fmi3GetInt32", "fmi3SetInt32", "fmi3GetFloat32", "fmi3GetBoolean"]:
        getattr(f, n).argtypes = [C.c_void_p, C.c_void_p, C.c_size_t, C.c_void_p, C.c_size_t]
    f.fmi3GetFMUState.argtypes = [C.c_void_p, C.c_void_p]
    f.fmi3SetFMUState.argtypes = [C.c_void_p, C.c_void_p]


def vrs(*names):
    return (C.c_uint * len(names))(*[VR[n] for n in names])


def reals(*xs):
    return (C.c_double * len(xs))(*xs)


class CApi(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        ft.require_built()
        d2 = ft.extract(ft.FMU2)
        md2 = read_model_description(d2)
        cls.guid = md2.guid.encode()
        VR.update({v.name: v.valueReference for v in md2.modelVariables})
        cls.lib = C.CDLL(ft.shared_library(d2, "fmi2"))
        setup_lib(cls.lib)
        cls.uri = ("file://" + d2.replace(" ", "%20") + "/resources").encode()

    def setUp(self):
        self.log = []

        def logger(env, name, status, category, fmt, arg):
            self.log.append((name.decode() if name else None, status, category.decode(), fmt.decode(), arg.decode() if arg else None))

        self.cb_fn = LOGGER2(logger)
        self.cb = Callbacks2(logger=self.cb_fn)
        self.log3 = []

        def logger3(env, status, category, message):
            self.log3.append((status, category.decode(), message.decode()))

        self.cb3 = LOGGER3(logger3)

    def inst2(self, name=b"c-api", uri=None, guid=None):
        c = self.lib.fmi2Instantiate(name, 1, guid or self.guid, uri, C.byref(self.cb), 0, 0)
        self.assertIsNotNone(c, self.log)
        self.addCleanup(self.lib.fmi2FreeInstance, c)
        return c

    def initialized2(self, **kw):
        c = self.inst2(**kw)
        L = self.lib
        self.assertEqual(L.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK)
        self.assertEqual(L.fmi2EnterInitializationMode(c), OK)
        self.assertEqual(L.fmi2SetReal(c, vrs("alpha_deg"), 1, reals(12.0)), OK)
        self.assertEqual(L.fmi2ExitInitializationMode(c), OK)
        return c

    def outputs2(self, c):
        out = (C.c_double * 4)()
        self.assertEqual(self.lib.fmi2GetReal(c, vrs(*ft.OUTPUTS), 4, out), OK)
        return list(out)

    def last_error(self):
        self.assertTrue(self.log, "no message was logged")
        name, status, cat, fmt, msg = self.log[-1]
        self.assertEqual(fmt, "%s")
        self.assertIn(status, (ERROR, FATAL))
        return msg

    def test_platform_and_version(self):
        self.assertEqual(self.lib.fmi2GetTypesPlatform(), b"default")
        self.assertEqual(self.lib.fmi2GetVersion(), b"2.0")
        self.assertEqual(self.lib.fmi3GetVersion(), b"3.0")

    def test_do_step_before_initialization(self):
        L = self.lib
        c = self.inst2()
        self.assertEqual(L.fmi2DoStep(c, 0.0, 1e-3, 1), ERROR)
        self.assertIn("Instantiated", self.last_error())
        L.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0)
        L.fmi2EnterInitializationMode(c)
        self.assertEqual(L.fmi2DoStep(c, 0.0, 1e-3, 1), ERROR)
        self.assertEqual(L.fmi2Terminate(c), ERROR)
        self.assertEqual(L.fmi2EnterInitializationMode(c), ERROR)

    def test_bad_step_sizes_and_communication_points_change_nothing(self):
        L = self.lib
        c = self.initialized2()
        before = self.outputs2(c)
        for h in [0.0, -1e-3, math.nan, math.inf]:
            self.assertEqual(L.fmi2DoStep(c, 0.0, h, 1), ERROR, h)
            self.assertIn("communicationStepSize", self.last_error())
        self.assertEqual(L.fmi2DoStep(c, 0.5, 1e-3, 1), ERROR)
        self.assertIn("currentCommunicationPoint", self.last_error())
        self.assertEqual(self.outputs2(c), before)
        # A point within the tolerance (rounding of t0 + n h) is accepted.
        self.assertEqual(L.fmi2DoStep(c, 1e-15, 1e-3, 1), OK)
        t = C.c_double()
        self.assertEqual(L.fmi2GetRealStatus(c, 2, C.byref(t)), OK)
        self.assertAlmostEqual(t.value, 1e-3, delta=1e-14)
        # The step after the refused ones equals a fresh instance's step.
        ref = self.initialized2(name=b"fresh")
        self.assertEqual(L.fmi2DoStep(ref, 0.0, 1e-3, 1), OK)
        self.assertEqual(self.outputs2(c), self.outputs2(ref))

    def test_stop_time_is_enforced(self):
        L = self.lib
        c = self.inst2()
        L.fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, 0.01)
        L.fmi2EnterInitializationMode(c)
        L.fmi2ExitInitializationMode(c)
        self.assertEqual(L.fmi2DoStep(c, 0.0, 0.01, 1), OK)
        self.assertEqual(L.fmi2DoStep(c, 0.01, 0.001, 1), ERROR)
        self.assertIn("stopTime", self.last_error())

    def test_unknown_value_references_and_wrong_types(self):
        L = self.lib
        c = self.initialized2()
        out = (C.c_double * 2)()
        bad = (C.c_uint * 2)(VR["cl"], 999)
        self.assertEqual(L.fmi2GetReal(c, bad, 2, out), ERROR)
        self.assertIn("unknown value reference 999", self.last_error())
        self.assertEqual(L.fmi2SetReal(c, (C.c_uint * 1)(999), 1, reals(1.0)), ERROR)
        iv = (C.c_int * 1)()
        self.assertEqual(L.fmi2GetInteger(c, vrs("cl"), 1, iv), ERROR)
        self.assertIn("not Integer", self.last_error())
        self.assertEqual(L.fmi2GetBoolean(c, (C.c_uint * 1)(0), 1, iv), ERROR)
        self.assertEqual(L.fmi2GetBoolean(c, None, 0, None), OK)
        self.assertEqual(L.fmi2SetReal(c, vrs("cl"), 1, reals(1.0)), ERROR)
        self.assertIn("output", self.last_error())
        self.assertEqual(L.fmi2SetReal(c, vrs("reference_length_m"), 1, reals(1.0)), ERROR)
        self.assertIn("fixed parameter", self.last_error())
        self.assertEqual(L.fmi2SetReal(c, vrs("tau1"), 1, reals(-1.0)), ERROR)
        self.assertEqual(L.fmi2SetReal(c, vrs("tau1"), 1, reals(2.0)), OK)
        self.assertEqual(L.fmi2SetInteger(c, vrs("model"), 1, (C.c_int * 1)(0)), ERROR)

    def test_invalid_model_kind_is_refused(self):
        L = self.lib
        c = self.inst2()
        self.assertEqual(L.fmi2SetInteger(c, vrs("model"), 1, (C.c_int * 1)(99)), ERROR)
        self.assertIn("model", self.last_error())
        self.assertEqual(L.fmi2SetInteger(c, vrs("model"), 1, (C.c_int * 1)(-1)), ERROR)
        missing = [k for k in range(5) if k not in ft.model_kinds()]
        for k in missing:
            self.assertEqual(L.fmi2SetInteger(c, vrs("model"), 1, (C.c_int * 1)(k)), ERROR)
            self.assertIn("not in the compiled-in model set", self.last_error())
        for k in ft.model_kinds():
            self.assertEqual(L.fmi2SetInteger(c, vrs("model"), 1, (C.c_int * 1)(k)), OK)

    def test_nan_inputs_are_rejected_and_nothing_changes(self):
        L = self.lib
        c = self.initialized2()
        ref = self.initialized2(name=b"ref")
        self.assertEqual(L.fmi2SetReal(c, vrs("alpha_deg"), 1, reals(13.0)), OK)
        self.assertEqual(L.fmi2SetReal(ref, vrs("alpha_deg"), 1, reals(13.0)), OK)
        # NaN in the second of two values: the first must not be stored either.
        for bad in [math.nan, math.inf, -math.inf]:
            self.assertEqual(L.fmi2SetReal(c, vrs("q_deg_s", "airspeed_m_s"), 2, reals(5.0, bad)), ERROR)
            self.assertIn("finite", self.last_error())
        got = (C.c_double * 2)()
        L.fmi2GetReal(c, vrs("alpha_deg", "q_deg_s"), 2, got)
        self.assertEqual(list(got), [13.0, 0.0])
        self.assertEqual(L.fmi2DoStep(c, 0.0, 1e-3, 1), OK)
        self.assertEqual(L.fmi2DoStep(ref, 0.0, 1e-3, 1), OK)
        self.assertEqual(self.outputs2(c), self.outputs2(ref))

    def test_null_pointers_are_errors(self):
        L = self.lib
        self.assertEqual(L.fmi2DoStep(None, 0.0, 1e-3, 1), ERROR)
        self.assertEqual(L.fmi2EnterInitializationMode(None), ERROR)
        self.assertEqual(L.fmi2GetReal(None, vrs("cl"), 1, (C.c_double * 1)()), ERROR)
        L.fmi2FreeInstance(None)
        c = self.initialized2()
        self.assertEqual(L.fmi2GetReal(c, None, 1, (C.c_double * 1)()), ERROR)
        self.assertIn("vr is NULL", self.last_error())
        self.assertEqual(L.fmi2GetReal(c, vrs("cl"), 1, None), ERROR)
        self.assertEqual(L.fmi2SetReal(c, vrs("alpha_deg"), 1, None), ERROR)
        self.assertEqual(L.fmi2GetReal(c, None, 0, None), OK)
        self.assertEqual(L.fmi2GetFMUstate(c, None), ERROR)
        self.assertEqual(L.fmi2SetFMUstate(c, None), ERROR)
        self.assertEqual(L.fmi2FreeFMUstate(c, None), ERROR)
        self.assertEqual(L.fmi2SerializedFMUstateSize(c, None, C.byref(C.c_size_t())), ERROR)
        self.assertEqual(L.fmi2DeSerializeFMUstate(c, None, 10, C.byref(C.c_void_p())), ERROR)
        self.assertEqual(L.fmi2GetRealStatus(c, 2, None), ERROR)
        self.assertEqual(L.fmi2SetDebugLogging(c, 1, 1, None), ERROR)
        # Instantiate without name, callbacks or GUID, or with another GUID: NULL.
        self.assertIsNone(L.fmi2Instantiate(None, 1, self.guid, None, C.byref(self.cb), 0, 0))
        self.assertIsNone(L.fmi2Instantiate(b"x", 1, self.guid, None, None, 0, 0))
        self.assertIsNone(L.fmi2Instantiate(b"x", 1, None, None, C.byref(self.cb), 0, 0))
        self.assertIsNone(L.fmi2Instantiate(b"x", 1, b"{00000000-0000-0000-0000-000000000000}", None, C.byref(self.cb), 0, 0))
        self.assertIn("does not match", self.last_error())
        self.assertIsNone(L.fmi2Instantiate(b"x", 0, self.guid, None, C.byref(self.cb), 0, 0))
        self.assertIn("Co-Simulation only", self.last_error())
        # FMI 3.0 doStep with NULL out-arguments.
        i3 = L.fmi3InstantiateCoSimulation(b"x3", self.guid, None, False, False, False, False, None, 0, None, self.cb3, None)
        self.assertIsNotNone(i3, self.log3)
        self.addCleanup(L.fmi3FreeInstance, i3)
        L.fmi3EnterInitializationMode(i3, False, 0.0, 0.0, False, 0.0)
        L.fmi3ExitInitializationMode(i3)
        b = C.c_bool()
        t = C.c_double()
        self.assertEqual(L.fmi3DoStep(i3, 0.0, 1e-3, True, None, C.byref(b), C.byref(b), C.byref(t)), ERROR)
        self.assertEqual(L.fmi3DoStep(i3, 0.0, 1e-3, True, C.byref(b), C.byref(b), C.byref(b), C.byref(t)), OK)
        self.assertAlmostEqual(t.value, 1e-3, delta=1e-15)
        self.assertEqual(L.fmi3DoStep(i3, 1e-3, 0.0, True, C.byref(b), C.byref(b), C.byref(b), C.byref(t)), ERROR)
        self.assertEqual(L.fmi3GetFloat64(i3, None, 1, (C.c_double * 1)(), 1), ERROR)
        self.assertEqual(L.fmi3GetFMUState(i3, None), ERROR)
        self.assertEqual(L.fmi3SetFMUState(i3, None), ERROR)
        self.assertEqual(L.fmi3DoStep(None, 0.0, 1e-3, True, C.byref(b), C.byref(b), C.byref(b), C.byref(t)), ERROR)
        L.fmi3FreeInstance(None)

    def test_instance_name_is_copied_and_logger_gets_percent_s(self):
        L = self.lib
        name = C.create_string_buffer(b"copied %s %n name")
        c = L.fmi2Instantiate(C.cast(name, C.c_char_p), 1, self.guid, None, C.byref(self.cb), 0, 0)
        self.assertIsNotNone(c)
        self.addCleanup(L.fmi2FreeInstance, c)
        C.memset(name, ord("X"), len(name.value))
        self.assertEqual(L.fmi2DoStep(c, 0.0, 1e-3, 1), ERROR)
        logged_name, status, cat, fmt, msg = self.log[-1]
        self.assertEqual(logged_name, "copied %s %n name")
        self.assertEqual((status, cat, fmt), (ERROR, "logStatusError", "%s"))
        self.assertTrue(msg.startswith("fmi2DoStep: "), msg)
        # A message containing conversions is passed as data, not as a format.
        cats = (C.c_char_p * 1)(b"%n%n%s%s")
        self.assertEqual(L.fmi2SetDebugLogging(c, 1, 1, cats), ERROR)
        self.assertIn('"%n%n%s%s"', self.log[-1][4])

    def test_debug_logging_categories(self):
        L = self.lib
        c = self.inst2()
        self.assertEqual(L.fmi2SetDebugLogging(c, 1, 0, None), OK)
        n = len(self.log)
        L.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0)
        L.fmi2EnterInitializationMode(c)
        self.assertTrue(any(e[2] == "logEvents" for e in self.log[n:]), self.log[n:])
        self.assertEqual(L.fmi2SetDebugLogging(c, 0, 0, None), OK)
        n = len(self.log)
        L.fmi2ExitInitializationMode(c)
        self.assertEqual(self.log[n:], [])

    def test_resource_locations(self):
        for uri in [None, self.uri, b"file:/tmp/x%20y/resources", b"file://localhost/tmp/r", b"http://example.invalid/r",
                    b"file:///bad%zzescape"]:
            with self.subTest(uri=uri):
                self.inst2(uri=uri)
        i3 = self.lib.fmi3InstantiateCoSimulation(b"r3", self.guid, None, False, False, False, False, None, 0, None, self.cb3, None)
        self.assertIsNotNone(i3)
        self.lib.fmi3FreeInstance(i3)

    def test_unsupported_functions_say_why(self):
        L = self.lib
        c = self.initialized2()
        self.assertEqual(L.fmi2GetDirectionalDerivative(c, None, 0, None, 0, None, None), ERROR)
        self.assertIn("providesDirectionalDerivative", self.last_error())
        self.assertEqual(L.fmi2CancelStep(c), ERROR)
        self.assertIn("canRunAsynchronuously", self.last_error())
        b = C.c_int(5)
        self.assertEqual(L.fmi2GetBooleanStatus(c, 3, C.byref(b)), OK)
        self.assertEqual(b.value, 0)
        self.assertIsNone(L.fmi3InstantiateModelExchange(b"me", self.guid, None, False, False, None, self.cb3))
        self.assertIn("Co-Simulation only", self.log3[-1][2])
        self.assertIsNone(L.fmi3InstantiateCoSimulation(b"ev", self.guid, None, False, False, True, False, None, 0, None, self.cb3, None))
        self.assertIn("Event Mode", self.log3[-1][2])

    def test_fmi3_typed_access(self):
        L = self.lib
        i3 = L.fmi3InstantiateCoSimulation(b"t3", self.guid, None, False, False, False, False, None, 0, None, self.cb3, None)
        self.addCleanup(L.fmi3FreeInstance, i3)
        L.fmi3EnterInitializationMode(i3, False, 0.0, 0.0, False, 0.0)
        m = (C.c_int * 1)()
        self.assertEqual(L.fmi3GetInt32(i3, vrs("model"), 1, m, 1), OK)
        self.assertEqual(L.fmi3SetInt32(i3, vrs("model"), 1, (C.c_int * 1)(0), 1), OK)
        self.assertEqual(L.fmi3GetFloat64(i3, vrs("cl"), 1, (C.c_double * 2)(), 2), ERROR)
        self.assertIn("nValues", self.log3[-1][2])
        self.assertEqual(L.fmi3GetFloat32(i3, None, 0, None, 0), OK)
        self.assertEqual(L.fmi3GetFloat32(i3, vrs("cl"), 1, (C.c_float * 1)(), 1), ERROR)
        self.assertEqual(L.fmi3EnterEventMode(i3), ERROR)
        self.assertIn("Event Mode", self.log3[-1][2])

    def test_fmu_state_of_initialization_can_be_restored(self):
        L = self.lib
        c = self.initialized2()
        s = C.c_void_p()
        self.assertEqual(L.fmi2GetFMUstate(c, C.byref(s)), OK)
        first = s.value
        # Re-getting into the same slot reuses the object.
        self.assertEqual(L.fmi2GetFMUstate(c, C.byref(s)), OK)
        self.assertEqual(s.value, first)
        before = self.outputs2(c)
        L.fmi2DoStep(c, 0.0, 1e-3, 1)
        self.assertEqual(L.fmi2Reset(c), OK)
        self.assertEqual(L.fmi2SetFMUstate(c, s), OK)
        self.assertEqual(self.outputs2(c), before)
        bad = C.create_string_buffer(b"not a state" * 20)
        out = C.c_void_p()
        self.assertEqual(L.fmi2DeSerializeFMUstate(c, bad, len(bad), C.byref(out)), ERROR)
        self.assertIn("magic", self.last_error())
        self.assertEqual(L.fmi2FreeFMUstate(c, C.byref(s)), OK)
        self.assertIsNone(s.value)


if __name__ == "__main__":
    unittest.main()
