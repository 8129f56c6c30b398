"""A small fmpy co-simulation master: builds the pythonfmu FMUs, instantiates
FMU2Slave components and steps them at a fixed communication step."""
import pathlib
import subprocess
import sys

from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave

# The FMU unzipped once with its model description: the helper the FMU checks use.
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent))
from fmu_helpers import Fmu as Unzipped  # noqa: E402

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent.parent
WATERJOINT = ROOT / "fmu" / "WaterJoint.fmu"
SOURCES = ["PositionController", "CeaHybridController", "Arm3", "Link"]


def build_fmus(outdir):
    """`pythonfmu build -f <source>.py -d outdir` for each third-party model; name -> .fmu path."""
    outdir = pathlib.Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    paths = {}
    for name in SOURCES:
        cmd = [sys.executable, "-m", "pythonfmu", "build", "-f", str(HERE / f"{name}.py"), "-d", str(outdir)]
        subprocess.run(cmd, check=True, capture_output=True, text=True)
        paths[name] = outdir / f"{name}.fmu"
        assert paths[name].is_file(), f"pythonfmu did not write {paths[name]}"
    return paths


class Component:
    """One FMU2Slave instance, addressed by variable names."""

    def __init__(self, fmu, name, start=None, tolerance=None, t0=0.0):
        self.fmu, self.name = fmu, name
        self.slave = FMU2Slave(guid=fmu.md.guid, unzipDirectory=str(fmu.dir),
                               modelIdentifier=fmu.md.coSimulation.modelIdentifier, instanceName=name)
        self.slave.instantiate()
        self.slave.setupExperiment(tolerance=tolerance, startTime=t0)
        self.slave.enterInitializationMode()
        self.set(start or {})
        self.slave.exitInitializationMode()
        self._cache = {}

    def _vr(self, name):
        v = self.fmu.vars.get(name)
        assert v is not None, f"{self.fmu.path.name} has no variable {name}"
        return v

    def set(self, values):
        by_type = {}
        for n, x in values.items():
            v = self._vr(n)
            by_type.setdefault(v.type, ([], []))
            by_type[v.type][0].append(v.valueReference)
            by_type[v.type][1].append(x)
        for t, (vrs, xs) in by_type.items():
            if t == "Real":
                self.slave.setReal(vrs, [float(x) for x in xs])
            elif t == "Integer":
                self.slave.setInteger(vrs, [int(x) for x in xs])
            elif t == "Boolean":
                self.slave.setBoolean(vrs, [bool(x) for x in xs])
            else:
                raise TypeError(t)

    def getter(self, names):
        """A fast function returning the Real values of `names` as a list."""
        vrs = [self._vr(n).valueReference for n in names]
        return lambda: self.slave.getReal(vrs)

    def setter(self, names):
        vrs = [self._vr(n).valueReference for n in names]
        return lambda values: self.slave.setReal(vrs, [float(x) for x in values])

    def get(self, name):
        return self.slave.getReal([self._vr(name).valueReference])[0]

    def step(self, t, h):
        status = self.slave.doStep(t, h)
        return status

    def free(self):
        try:
            self.slave.terminate()
        except FMICallException:
            pass  # an instance in the Error state (a refused input) is freed without it
        finally:
            if "PythonFMU" in (self.fmu.md.generationTool or ""):
                # fmpy's freeInstance also dlcloses the library. A pythonfmu library runs
                # inside this interpreter, and Python objects it created can outlive the
                # instance (freed by the GC later, at the latest at interpreter shutdown):
                # unmapping their code first corrupts the heap. Keep it loaded.
                self.slave.fmi2FreeInstance(self.slave.component)
            else:
                self.slave.freeInstance()
