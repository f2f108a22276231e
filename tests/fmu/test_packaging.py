"""What the FMUs carry besides the x86-64 Linux binary: the directory names fmpy loads each
platform's binary from, the Windows and aarch64 binaries in them, the documentation and the
default experiment. The binaries themselves are run by scripts/test.d/31-fmu-platforms.sh."""
import re
import subprocess
import sys
import unittest
import zipfile

from fmpy import read_model_description, supported_platforms
from fmpy.validation import validate_fmu

import fmutest as ft

# ELF e_machine of x86-64 and aarch64; PE machine of x86-64.
ELF_X86_64, ELF_AARCH64, PE_AMD64 = 62, 183, 0x8664

PLANTS = {
    "hialpha_aero": ["alpha_deg", "q_deg_s", "airspeed_m_s", "canard_deg", "cl", "cd", "cm", "x_sep", "model", "tau1", "tau2"],
    "hialpha_aircraft": ["elevator_deg", "throttle", "alpha_deg", "altitude_m", "nz", "trim_airspeed_m_s", "aero_model"],
}
# FMU file -> {binary directory: machine}
LAYOUT = {
    "{id}.fmu": {"linux64": ELF_X86_64, "win64": PE_AMD64},
    "{id}-fmi3.fmu": {"x86_64-linux": ELF_X86_64, "aarch64-linux": ELF_AARCH64, "x86_64-windows": PE_AMD64},
    "{id}-aarch64.fmu": {"linux64": ELF_AARCH64},
}


def machine(data):
    if data[:4] == b"\x7fELF":
        return int.from_bytes(data[18:20], "little")
    if data[:2] == b"MZ":
        pe = int.from_bytes(data[0x3C:0x40], "little")
        assert data[pe:pe + 4] == b"PE\0\0"
        return int.from_bytes(data[pe + 4:pe + 6], "little")
    raise AssertionError("neither ELF nor PE")


def fmpy_platform_on(machine_name):
    """fmpy's FMI 2.0 and FMI 3.0 binary directories as its own import computes them on a
    machine that reports `machine_name` (platform.machine() replaced before fmpy is imported)."""
    code = (
        "import platform, sys; platform.machine = lambda: sys.argv[1]\n"
        "import fmpy; print(fmpy.platform, fmpy.platform_tuple)"
    )
    out = subprocess.run([sys.executable, "-c", code, machine_name], capture_output=True, text=True, check=True)
    return tuple(out.stdout.split())


class Packaging(unittest.TestCase):
    def test_fmpy_loads_fmi2_binaries_of_any_64_bit_linux_from_linux64(self):
        # So an aarch64 FMI 2.0 binary can only go into an FMU of its own (-aarch64.fmu).
        self.assertEqual(fmpy_platform_on("aarch64"), ("linux64", "aarch64-linux"))
        self.assertEqual(fmpy_platform_on("x86_64"), ("linux64", "x86_64-linux"))

    def test_each_fmu_has_each_platform_binary_where_fmpy_looks(self):
        for plant in PLANTS:
            for pattern, dirs in LAYOUT.items():
                fmu = ft.FMU_DIR / pattern.format(id=plant)
                with self.subTest(fmu=fmu.name), zipfile.ZipFile(fmu) as z:
                    found = {}
                    for name in z.namelist():
                        m = re.fullmatch(r"binaries/([^/]+)/" + plant + r"\.(so|dll)", name)
                        if m:
                            found[m.group(1)] = machine(z.read(name))
                    self.assertEqual(found, dirs)

    def test_fmpy_sees_the_windows_and_linux_binaries(self):
        for plant in PLANTS:
            self.assertEqual(supported_platforms(str(ft.FMU_DIR / f"{plant}.fmu")), ["linux64", "win64"])
            self.assertEqual(supported_platforms(str(ft.FMU_DIR / f"{plant}-fmi3.fmu")), ["linux64", "win64"])

    def test_the_aarch64_fmu_validates_and_has_the_plant_s_description(self):
        for plant in PLANTS:
            arm, x86 = ft.FMU_DIR / f"{plant}-aarch64.fmu", ft.FMU_DIR / f"{plant}.fmu"
            self.assertEqual(validate_fmu(str(arm)), [])
            with zipfile.ZipFile(arm) as a, zipfile.ZipFile(x86) as b:
                self.assertEqual(a.read("modelDescription.xml"), b.read("modelDescription.xml"))

    def test_documentation_lists_every_variable_with_its_unit_and_the_sources(self):
        for plant, some in PLANTS.items():
            for pattern in LAYOUT:
                fmu = ft.FMU_DIR / pattern.format(id=plant)
                with self.subTest(fmu=fmu.name), zipfile.ZipFile(fmu) as z:
                    html = z.read("documentation/index.html").decode()
                    md = read_model_description(str(fmu))
                    self.assertTrue(html.startswith("<!DOCTYPE html>") and html.rstrip().endswith("</html>"))
                    for v in md.modelVariables:
                        self.assertIn(f"<tr><td><code>{v.name}</code></td><td>{v.valueReference}</td>", html)
                        if v.unit:
                            self.assertIn(f"<td>{v.unit}</td>", html, v.name)
                    for n in some:
                        self.assertIn(f"<code>{n}</code>", html)
                    for author in ["Ignatyev", "Khrabrov", "Sibilski", "Goman"]:
                        self.assertIn(author, html)
                    self.assertIn(md.guid, html)

    def test_default_experiment_in_every_fmu(self):
        for plant, step in [("hialpha_aero", 0.001), ("hialpha_aircraft", 0.005)]:
            for pattern in LAYOUT:
                md = read_model_description(str(ft.FMU_DIR / pattern.format(id=plant)))
                de = md.defaultExperiment
                self.assertIsNotNone(de, pattern)
                self.assertEqual((float(de.startTime), float(de.stopTime), float(de.stepSize)), (0.0, 10.0, step))


if __name__ == "__main__":
    unittest.main()
