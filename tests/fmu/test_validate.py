"""fmpy's validator finds nothing in either FMU, and the XML inside each FMU is the one
committed under modelDescription/ (for the default model, which the tests build)."""
import unittest
import zipfile

from fmpy.validation import validate_fmu

import fmutest as ft


class Validate(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        ft.require_built()

    def test_fmpy_reports_no_problem(self):
        for version, fmu in ft.FMUS.items():
            with self.subTest(version=version):
                self.assertEqual(validate_fmu(str(fmu)), [])

    def test_packaged_xml_is_the_committed_one(self):
        for version, fmu in ft.FMUS.items():
            with self.subTest(version=version):
                with zipfile.ZipFile(fmu) as z:
                    packaged = z.read("modelDescription.xml").decode()
                    names = z.namelist()
                committed = (ft.ROOT / "modelDescription" / version / "modelDescription.xml").read_text()
                self.assertEqual(packaged, committed)
                plat = "linux64" if version == "fmi2" else "x86_64-linux"
                self.assertIn(f"binaries/{plat}/hialpha_aero.so", names)

    def test_required_variables_exist_with_fixed_names(self):
        from fmpy import read_model_description

        for version, fmu in ft.FMUS.items():
            md = read_model_description(str(fmu))
            by = {v.name: v for v in md.modelVariables}
            for n in ft.INPUTS:
                self.assertEqual(by[n].causality, "input", n)
            for n in ft.OUTPUTS:
                self.assertEqual(by[n].causality, "output", n)
            for n in ["model", "reference_length_m", "tau1", "tau2"]:
                self.assertEqual(by[n].causality, "parameter", n)
            self.assertEqual(by["tau1"].variability, "tunable")


if __name__ == "__main__":
    unittest.main()
