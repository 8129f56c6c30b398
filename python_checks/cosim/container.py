"""Scenario 1's position loop as one fmpy container FMU (fmpy.container_fmu, fmpy 0.3.32):
WaterJoint.fmu and the pythonfmu PositionController.fmu inside, theta_ref in, theta and u out.

Two fmpy 0.3.32 quirks are worked around here (docs/coupling.md): connections must carry
the container's type names (Float64, not Real), and value reference 0 is the container's
time, so the first model variable is a placeholder for it.
"""
import pathlib
import tempfile
import uuid

import attrs
import numpy as np
from fmpy import read_model_description, simulate_fmu
from fmpy.container_fmu.cli import create_container_fmu
from fmpy.container_fmu.config import Component, Configuration, Connection
from fmpy.model_description import CoSimulation, ModelDescription, ModelVariable


def build(joint_fmu, controller_fmu, filename, h, gains):
    comps = {n: Component(name=n, filename=pathlib.Path(p), modelDescription=read_model_description(p))
             for n, p in [("joint", joint_fmu), ("ctrl", controller_fmu)]}

    def var(c, name, container_type=False):
        v = next(v for v in comps[c].modelDescription.modelVariables if v.name == name)
        return attrs.evolve(v, type="Float64") if container_type else v

    variables = []

    def own(name, causality, variability, start=None):
        v = ModelVariable(name=name, type="Real", causality=causality, variability=variability)
        v.start = start
        variables.append(v)
        return v

    own("time", "independent", "continuous")
    mappings = {own("theta_ref", "input", "continuous", "0.0"): [(comps["ctrl"], var("ctrl", "theta_ref"))],
                own("theta", "output", "continuous"): [(comps["joint"], var("joint", "theta"))],
                own("u", "output", "continuous"): [(comps["ctrl"], var("ctrl", "u"))]}
    for k, value in gains.items():
        mappings[own(k, "parameter", "tunable", repr(float(value)))] = [(comps["ctrl"], var("ctrl", k))]
    md = ModelDescription(fmiVersion="2.0", modelName="PositionLoop", instantiationToken="{%s}" % uuid.uuid4(),
                          coSimulation=CoSimulation(modelIdentifier="container_fmu", fixedInternalStepSize=h))
    md.modelVariables = variables
    conns = [Connection(comps["joint"], [var("joint", "theta", True), var("joint", "omega", True)],
                        comps["ctrl"], [var("ctrl", "theta", True), var("ctrl", "omega", True)]),
             Connection(comps["ctrl"], [var("ctrl", "u", True)], comps["joint"], [var("joint", "u", True)])]
    cfg = Configuration(parallelDoStep=False, modelDescription=md, components=list(comps.values()),
                        connections=conns, variableMappings=mappings)
    with tempfile.TemporaryDirectory(prefix="container-") as d:
        create_container_fmu(cfg, pathlib.Path(d), pathlib.Path(filename))
    return pathlib.Path(filename)


def position_step(fmu, h, T=3.0, t_step=0.2, target=2.0):
    """Time, theta and u of the container for scenario 1's step, stepped by fmpy's simulate_fmu."""
    t = np.arange(0.0, T + h / 2, h)
    ref = np.array(list(zip(t, np.where(t >= t_step - 1e-9, target, 0.0))), dtype=[("time", float), ("theta_ref", float)])
    r = simulate_fmu(str(fmu), stop_time=T, step_size=h, output_interval=h, input=ref, output=["theta", "u"])
    return r["time"], r["theta"], r["u"]
