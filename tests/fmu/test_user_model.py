"""An FMU built around a user's model.rs (`cargo xtask fmu --model PATH --out DIR`): run by
30-fmu.sh with HIALPHA_FMU_DIR=DIR, HIALPHA_FMU_TOOL built with the same model,
HIALPHA_USER_MODEL_TAU1 the tau1 written into that model.rs, and HIALPHA_DEFAULT_FMU_DIR the
default build. The user's FMU validates, carries its own GUID and start values, and
simulates as the core does with the user's tables (not the default's)."""
import os
import unittest
from pathlib import Path

import numpy as np
from fmpy import read_model_description
from fmpy.validation import validate_fmu

import fmutest as ft


class UserModel(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        ft.require_built()
        cls.tau1 = float(os.environ["HIALPHA_USER_MODEL_TAU1"])
        cls.default_dir = Path(os.environ["HIALPHA_DEFAULT_FMU_DIR"])

    def test_validates_with_its_own_guid_and_start_values(self):
        committed = read_model_description(str(ft.ROOT / "modelDescription" / "fmi2" / "modelDescription.xml"))
        for version, fmu in ft.FMUS.items():
            self.assertEqual(validate_fmu(str(fmu)), [])
            md = read_model_description(str(fmu))
            self.assertNotEqual(md.guid, committed.guid)
            tau1 = next(v for v in md.modelVariables if v.name == "tau1")
            self.assertEqual(float(tau1.start), self.tau1)

    def test_simulates_the_user_model(self):
        sig = ft.signal(stop_time=1.0, h=1e-3)
        res = ft.simulate(ft.FMU2, sig, 1e-3, start_values={"model": 1})
        ref = ft.reference(ft.reference_rows_from_result(res), model=1)
        for j, n in enumerate(ft.OUTPUTS):
            ft.assert_close(self, res[n], ref[:, j], 1e-12, n)
        default = ft.simulate(self.default_dir / "hialpha_aero.fmu", sig, 1e-3, start_values={"model": 1})
        self.assertGreater(np.max(np.abs(res["x_sep"] - default["x_sep"])), 1e-6, "the user's tau1 had no effect")


if __name__ == "__main__":
    unittest.main()
