"""Shared paths for the fmpy-driven checks."""
import pathlib

ROOT = pathlib.Path(__file__).resolve().parent.parent
# The spec's conformance vectors and the practice recordings ship with the repository.
DATA = ROOT / "data"
# Measured rig recordings may not be copied into the product: read from beside the clone
# when there, and skipped (saying so) when not.
REALDATA = ROOT.parent / "shared" / "realdata"
BINARY = ROOT / "target" / "release" / "waterjoint"
FMU = ROOT / "fmu" / "WaterJoint.fmu"
