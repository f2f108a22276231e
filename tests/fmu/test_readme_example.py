"""The fmpy example the README shows (tests/fmu/readme_example.py) runs as pasted, against
the FMU this test run built (its path substituted when the target directory is not the
default one), and prints a plausible lift loop."""
import subprocess
import sys
import unittest
from pathlib import Path

import fmutest as ft


class ReadmeExample(unittest.TestCase):
    def test_runs_and_prints_the_lift_range(self):
        ft.require_built()
        src = (Path(__file__).parent / "readme_example.py").read_text()
        self.assertLessEqual(len([l for l in src.splitlines() if l.strip()]), 10)
        self.assertIn('"target/fmu/hialpha_aero.fmu"', src)
        src = src.replace('"target/fmu/hialpha_aero.fmu"', repr(str(ft.FMU2)))
        p = subprocess.run([sys.executable, "-c", src], capture_output=True, text=True, cwd=ft.ROOT)
        self.assertEqual(p.returncode, 0, p.stderr)
        words = p.stdout.split()
        cl_min, cl_max = float(words[2]), float(words[4].rstrip(";"))
        self.assertLess(cl_min, 0.2)
        self.assertGreater(cl_max, 0.8)


if __name__ == "__main__":
    unittest.main()
