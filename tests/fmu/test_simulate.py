"""fmpy's simulate_fmu of an alpha signal gives the core's own simulation of the same input
to 1e-12, for every model kind; FMI 2.0 and FMI 3.0 give the same bits."""
import unittest

import numpy as np

import fmutest as ft

H = 1e-3


class Simulate(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        ft.require_built()
        cls.sig = ft.signal(stop_time=2.0, h=H)
        cls.kinds = ft.model_kinds()
        cls.results = {}
        for k in cls.kinds:
            for version, fmu in ft.FMUS.items():
                cls.results[(k, version)] = ft.simulate(fmu, cls.sig, H, start_values={"model": k})

    def test_inputs_arrive_as_set(self):
        # Row k >= 1 shows the inputs fmpy applied at t[k-1].
        res = self.results[(self.kinds[0], "fmi2")]
        for n in ft.INPUTS:
            ft.assert_close(self, res[n][1:], self.sig[n][:-1], 1e-12, n)

    def test_equals_core_simulation(self):
        for k in self.kinds:
            for version in ft.FMUS:
                with self.subTest(model=k, version=version):
                    res = self.results[(k, version)]
                    ref = ft.reference(ft.reference_rows_from_result(res), model=k)
                    self.assertEqual(len(ref), len(res))
                    for j, n in enumerate(ft.OUTPUTS):
                        ft.assert_close(self, res[n], ref[:, j], 1e-12, f"{n} model {k} {version}")
                    np.testing.assert_array_equal(res["status_flags"], ref[:, 4].astype(int))

    def test_outputs_move(self):
        # Guard against a comparison of two constant signals.
        for k in self.kinds:
            res = self.results[(k, "fmi2")]
            self.assertGreater(np.ptp(res["cl"]), 0.1, f"cl of model {k} barely moves")

    def test_fmi2_and_fmi3_agree_bitwise(self):
        for k in self.kinds:
            a, b = self.results[(k, "fmi2")], self.results[(k, "fmi3")]
            for n in ft.OUTPUTS + ["status_flags"]:
                np.testing.assert_array_equal(a[n], b[n], f"{n}, model {k}")

    def test_tuned_parameters_reach_the_model(self):
        k = 1 if 1 in self.kinds else self.kinds[0]
        sv = {"model": k, "tau1": 3.5, "tau2": 0.7, "reference_length_m": 0.3}
        res = ft.simulate(ft.FMU2, self.sig, H, start_values=sv)
        ref = ft.reference(ft.reference_rows_from_result(res), model=k, tau1=3.5, tau2=0.7, reference_length_m=0.3)
        for j, n in enumerate(ft.OUTPUTS):
            ft.assert_close(self, res[n], ref[:, j], 1e-12, n)
        base = self.results[(k, "fmi2")]
        self.assertGreater(np.max(np.abs(res["x_sep"] - base["x_sep"])), 1e-6, "tau1 had no effect")


if __name__ == "__main__":
    unittest.main()
