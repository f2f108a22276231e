"""Shared helpers of the FMU tests: where the built FMUs and the reference tool are, the
input signal, the core's own simulation of it (through hialpha-fmu-tool), and fmpy runs.

The FMUs are built by `cargo xtask fmu`; scripts/test.d/30-fmu.sh passes their directory in
HIALPHA_FMU_DIR and the tool in HIALPHA_FMU_TOOL (defaults: <repo>/target/fmu and
<repo>/target/release/hialpha-fmu-tool, or under $CARGO_TARGET_DIR).
"""
import os
import subprocess
import tempfile
import zipfile
from pathlib import Path

import numpy as np
from fmpy import read_model_description, simulate_fmu

ROOT = Path(__file__).resolve().parents[2]
TARGET = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
FMU_DIR = Path(os.environ.get("HIALPHA_FMU_DIR", TARGET / "fmu"))
TOOL = Path(os.environ.get("HIALPHA_FMU_TOOL", TARGET / "release" / "hialpha-fmu-tool"))
FMU2 = FMU_DIR / "hialpha_aero.fmu"
FMU3 = FMU_DIR / "hialpha_aero-fmi3.fmu"
FMUS = {"fmi2": FMU2, "fmi3": FMU3}

INPUTS = ["alpha_deg", "q_deg_s", "airspeed_m_s", "canard_deg"]
OUTPUTS = ["cl", "cd", "cm", "x_sep"]

def model_kinds():
    """The model kinds the compiled-in model set provides (asked from the build's tool)."""
    out = subprocess.run([str(TOOL), "kinds"], capture_output=True, text=True, check=True).stdout
    return [int(k) for k in out.split()]


def require_built():
    for p in (FMU2, FMU3, TOOL):
        if not p.exists():
            raise FileNotFoundError(f"{p} is missing: run `cargo xtask fmu` first")


def extract(fmu):
    """Unzip an FMU into a temporary directory (kept for the process lifetime)."""
    d = tempfile.mkdtemp(prefix="hialpha-fmu-")
    with zipfile.ZipFile(fmu) as z:
        z.extractall(d)
    return d


def shared_library(unzipdir, version):
    plat = "linux64" if version == "fmi2" else "x86_64-linux"
    return str(Path(unzipdir) / "binaries" / plat / "hialpha_aero.so")


def signal(stop_time=2.0, h=1e-3, alpha_mean=14.0, alpha_amp=16.0, freq_hz=1.3):
    """A large-amplitude pitch oscillation through stall, with a consistent pitch rate, a
    slowly varying airspeed and a canard sweep. Columns are the FMU's input names."""
    n = int(round(stop_time / h))
    t = np.arange(n + 1) * h
    w = 2 * np.pi * freq_hz
    alpha = alpha_mean + alpha_amp * np.sin(w * t)
    q = alpha_amp * w * np.cos(w * t)
    v = 30.0 + 5.0 * np.sin(0.7 * t)
    canard = 4.0 * np.sin(2.1 * t)
    sig = np.zeros(n + 1, dtype=[("time", float)] + [(k, float) for k in INPUTS])
    sig["time"], sig["alpha_deg"], sig["q_deg_s"], sig["airspeed_m_s"], sig["canard_deg"] = t, alpha, q, v, canard
    return sig


def simulate(fmu, sig, h, start_values=None):
    return simulate_fmu(
        str(fmu),
        start_time=0.0,
        stop_time=float(sig["time"][-1]),
        step_size=h,
        output_interval=h,
        input=sig,
        start_values=start_values or {},
        output=INPUTS + OUTPUTS + ["status_flags"],
    )


def reference(rows, model=None, tau1=None, tau2=None, reference_length_m=None):
    """The core's own simulation: rows of (dt_s, alpha_deg, q_deg_s, airspeed_m_s,
    canard_deg), the first with dt_s = 0 (initial steady state). Returns an (n, 5) array of
    cl, cd, cm, x_sep, flags."""
    args = [str(TOOL), "reference"]
    for name, val in [("--model", model), ("--tau1", tau1), ("--tau2", tau2), ("--reference-length-m", reference_length_m)]:
        if val is not None:
            args += [name, repr(val)]
    text = "\n".join(",".join(repr(float(x)) for x in r) for r in rows) + "\n"
    p = subprocess.run(args, input=text, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(args)} failed: {p.stderr}")
    return np.array([[float(x) for x in line.split(",")] for line in p.stdout.splitlines()])


def reference_rows_from_result(res):
    """Rows for `reference` from an fmpy result: row k (k >= 1) is recorded after the step
    t[k-1] -> t[k], so its input columns hold what fmpy applied at t[k-1], which is what that
    step used; row 0 holds the inputs of initialization."""
    t = res["time"]
    rows = [(0.0, *[res[k][0] for k in INPUTS])]
    for k in range(1, len(t)):
        rows.append((t[k] - t[k - 1], *[res[n][k] for n in INPUTS]))
    return rows


def assert_close(test, a, b, tol=1e-12, what=""):
    a, b = np.asarray(a, float), np.asarray(b, float)
    err = np.abs(a - b) / np.maximum(1.0, np.abs(b))
    i = int(np.argmax(err))
    test.assertLessEqual(float(err.flat[i]), tol, f"{what}: worst at {i}: {a.flat[i]!r} vs {b.flat[i]!r}")


class Slave:
    """One instance driven call by call through fmpy's FMU2Slave / FMU3Slave."""

    def __init__(self, version, unzipdir, name="hialpha", identifier="hialpha_aero", inputs=INPUTS, outputs=OUTPUTS, kind_param="model"):
        from fmpy.fmi2 import FMU2Slave
        from fmpy.fmi3 import FMU3Slave

        md = read_model_description(unzipdir)
        self.version = version
        self.inputs, self.outputs, self.kind_param = inputs, outputs, kind_param
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        if version == "fmi2":
            self.f = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=identifier, instanceName=name)
            self.f.instantiate()
        else:
            self.f = FMU3Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=identifier, instanceName=name)
            self.f.instantiate()
        self.t = 0.0

    def set_real(self, names, values):
        vrs = [self.vr[n] for n in names]
        (self.f.setReal if self.version == "fmi2" else self.f.setFloat64)(vrs, list(values))

    def get_real(self, names):
        vrs = [self.vr[n] for n in names]
        return list((self.f.getReal if self.version == "fmi2" else self.f.getFloat64)(vrs))

    def set_int(self, names, values):
        vrs = [self.vr[n] for n in names]
        (self.f.setInteger if self.version == "fmi2" else self.f.setInt32)(vrs, list(values))

    def initialize(self, inputs, model=None):
        if self.version == "fmi2":
            self.f.setupExperiment(startTime=0.0)
            self.f.enterInitializationMode()
        else:
            self.f.enterInitializationMode(startTime=0.0)
        if model is not None:
            self.set_int([self.kind_param], [model])
        self.set_real(self.inputs, inputs)
        self.f.exitInitializationMode()
        self.t = 0.0
        return self.get_real(self.outputs)

    def step(self, h, inputs):
        self.set_real(self.inputs, inputs)
        self.f.doStep(currentCommunicationPoint=self.t, communicationStepSize=h)
        self.t += h
        return self.get_real(self.outputs)

    def get_state(self):
        return self.f.getFMUstate() if self.version == "fmi2" else self.f.getFMUState()

    def set_state(self, s):
        (self.f.setFMUstate if self.version == "fmi2" else self.f.setFMUState)(s)

    def free_state(self, s):
        (self.f.freeFMUstate if self.version == "fmi2" else self.f.freeFMUState)(s)

    def serialize(self, s):
        return (self.f.serializeFMUstate if self.version == "fmi2" else self.f.serializeFMUState)(s)

    def deserialize(self, b):
        return (self.f.deSerializeFMUstate if self.version == "fmi2" else self.f.deserializeFMUState)(b)

    def free(self):
        self.f.terminate()
        self.f.freeInstance()


def input_rows(sig):
    return [tuple(float(sig[n][k]) for n in INPUTS) for k in range(len(sig))]
