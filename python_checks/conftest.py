"""Shared paths for the fmpy-driven checks."""
import pathlib

ROOT = pathlib.Path(__file__).resolve().parent.parent
SHARED = ROOT.parent / "shared"
BINARY = ROOT / "target" / "release" / "waterjoint"
FMU = ROOT / "fmu" / "WaterJoint.fmu"
