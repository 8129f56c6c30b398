"""The spec's four conformance vectors replayed through the packaged FMU with
fmpy.fmi2.FMU2Slave at 1 ms steps, tolerance 1e-8 via fmi2SetupExperiment, and
the wall time of simulate_fmu for 10 s at 1 ms (printed only; run pytest -s)."""
import time

import numpy as np
import pytest
from fmpy import simulate_fmu

from fmu_helpers import BOUNDS_1E8, COMPARED, VECTORS, Fmu, replay, require_fmu


@pytest.fixture(scope="module")
def fmu():
    f = Fmu(require_fmu())
    yield f
    f.close()


@pytest.mark.parametrize("name", list(VECTORS))
def test_conformance_vector_through_fmu2slave(fmu, name):
    errors, worst, sim, applied, ref = replay(fmu, name, tolerance=1e-8)
    relax = VECTORS[name]["relax"]
    print(f"\n{name} through the FMU @1e-8: "
          f"|dtheta| {errors['theta']:.3e} rad, |domega| {errors['omega']:.3e} rad/s, "
          f"|dp_A| {errors['p_A']:.3e} Pa, |dp_B| {errors['p_B']:.3e} Pa")
    if VECTORS[name]["closed_loop"]:
        # The last row's u is never applied (no step follows it).
        print(f"  closed in Python: max |u - u_file| over the applied rows {np.max(np.abs(applied[:-1] - ref['u'][:-1])):.3e}")
    failures = [f"{c}: max |error| {errors[c]:.3e} > {BOUNDS_1E8[c] * relax:.1e} at t = {ref['time'][worst[c]]}"
                for c in COMPARED if not errors[c] <= BOUNDS_1E8[c] * relax]
    assert failures == [], f"{name}: " + "; ".join(failures)
    if relax > 1.0:
        # The vectors that need the 10x allowance do reach the cavitation floor, and never go below it.
        p_vap = float(fmu.var("fluid.p_vap").start)
        p_min = min(sim["p_A"].min(), sim["p_B"].min())
        assert p_min >= p_vap, f"{name}: a chamber pressure {p_min} Pa is below p_vap {p_vap} Pa"
        assert p_min <= p_vap * 1.01, f"{name}: the floor is never reached (min pressure {p_min} Pa)"


# Spec v1 bounds at the default tolerance (|dtheta| <= 1e-4 rad, |dp| <= 1e4 Pa), x10 with cavitation.
BOUNDS_DEFAULT = {"theta": 1e-4, "p_A": 1e4, "p_B": 1e4}


@pytest.mark.parametrize("name", list(VECTORS))
def test_conformance_vector_at_the_fmu_default_tolerance(fmu, name):
    """No tolerance in fmi2SetupExperiment: the FMU's default (1e-6) must meet the looser spec bounds."""
    errors, worst, _, _, ref = replay(fmu, name, tolerance=None)
    relax = VECTORS[name]["relax"]
    print(f"\n{name} through the FMU @default tolerance: |dtheta| {errors['theta']:.3e} rad, "
          f"|dp_A| {errors['p_A']:.3e} Pa, |dp_B| {errors['p_B']:.3e} Pa")
    failures = [f"{c}: {errors[c]:.3e} > {b * relax:.1e} at t = {ref['time'][worst[c]]}"
                for c, b in BOUNDS_DEFAULT.items() if not errors[c] <= b * relax]
    assert failures == [], f"{name}: " + "; ".join(failures)


def test_setup_experiment_tolerance_drives_the_integrator(fmu):
    tight, _, sim_tight, _, _ = replay(fmu, "maestro_sine_gravity", tolerance=1e-8)
    loose, _, sim_loose, _, _ = replay(fmu, "maestro_sine_gravity", tolerance=1e-3)
    assert not np.array_equal(sim_tight["theta"], sim_loose["theta"]), "tolerance 1e-3 and 1e-8 give the same trajectory"
    assert loose["theta"] > tight["theta"] and loose["p_A"] > tight["p_A"], (loose, tight)


def test_iha_preset_comes_from_the_fmu_resources(fmu):
    """The iha_tapwater replay really changes the start values it needs (spec preset table)."""
    iha = fmu.ssv("iha_tapwater")
    expected = {"p_S": 141e5, "valve.Q_rated": 1.6e-4, "valve.f_n": 22.0, "actuator.D": 7.5e-5, "load.J": 31.2,
                "load.M_x": 0.0, "friction.b_v": 150.0, "friction.b_c": 0.0, "friction.b_s": 0.0}
    for name, value in expected.items():
        assert iha[name] == pytest.approx(value, rel=1e-12), f"iha_tapwater.ssv: {name} = {iha[name]}"
        assert float(fmu.var(name).start) != pytest.approx(value, rel=1e-12), f"{name} is already the default"
    unknown = [n for n in iha if n not in fmu.vars]
    assert unknown == [], f"iha_tapwater.ssv sets names the FMU does not have: {unknown}"


def test_simulate_fmu_wall_time_10_s_at_1_ms(fmu):
    t0 = time.perf_counter()
    result = simulate_fmu(str(fmu.path), stop_time=10.0, output_interval=1e-3, step_size=1e-3)
    wall = time.perf_counter() - t0
    assert len(result) == 10001
    assert np.all(np.isfinite(result["theta"]))
    print(f"\nsimulate_fmu, 10 s at 1 ms steps: {wall:.3f} s wall time ({10.0 / wall:.1f} simulated s per wall s)")


def test_pressure_servovalve_through_simulate_fmu(fmu):
    """valve_type = 1 through fmpy: a held vane (motion coupling, no cross-vane leakage)
    reaches the blocked-port pressure gain, 205 bar at 10 mA (seed: 210 bar +-5 %), and the
    leaky prototype's c_fb = 6.5 um stays near 150 bar."""
    held = {"valve_type": 1, "coupling": 1, "actuator.C_L": 0.0, "i": 10.0}
    design = simulate_fmu(str(fmu.path), stop_time=1.0, output_interval=1e-3, step_size=1e-3, start_values=held)
    leaky = simulate_fmu(str(fmu.path), stop_time=1.0, output_interval=1e-3, step_size=1e-3,
                         start_values={**held, "pvalve.c_fb": 6.5e-6})
    dp = lambda r: (r["p_A"][-1] - r["p_B"][-1]) * 1e-5
    assert abs(dp(design) - 210.0) <= 0.05 * 210.0, f"design: {dp(design):.1f} bar"
    assert abs(dp(leaky) - 150.0) <= 0.10 * 150.0, f"leaky prototype: {dp(leaky):.1f} bar"
    assert design["x_v"][-1] == 0.0 and design["x_s"][-1] > 0.0
