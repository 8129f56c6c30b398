"""``waterjoint-fleet study``: a Monte Carlo study of the FMU on Dask. Each run is the
scenario-1 position step (docs/scenarios.md: Maestro, 0 -> 2 rad at 0.2 s, Kp 5 /rad,
Kv 0.1 s/rad, Ki 23.95 /(rad.s) with conditional integration, 1 ms sampled) with the
FMU's parameters drawn from their distributions, stepped through fmpy; the figures are
the overshoot, the time to 95 % and the peak chamber pressure.
"""

from __future__ import annotations

import hashlib
import io
import json
import math
import os
import tempfile
import time
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

# The tolerances: J +-5 %, beta +-10 %, friction +-30 %, supply 180-210 bar.
DEFAULT_PARAMS = [
    "load.J=rel:0.05",
    "fluid.beta=rel:0.10",
    "friction.b_v=rel:0.30",
    "friction.b_c=rel:0.30",
    "friction.b_s=rel:0.30",
    "p_S=uniform:180e5:210e5",
]

H = 1e-3
T_END = 3.0
T_STEP = 0.2
TARGET = 2.0
OMEGA_SAT = 2.37  # rad/s, the Maestro valve's speed limit (docs/scenarios.md)
KP, KV, ZETA = 5.0, 0.1, 1 / math.sqrt(2)
KI = OMEGA_SAT * KP**2 / (4 * ZETA**2 * (1 + OMEGA_SAT * KV))


@dataclass(frozen=True)
class Distribution:
    name: str
    kind: str  # "uniform" (absolute bounds) or "rel" (uniform +-rel of nominal) or "normal" (rel sigma)
    a: float
    b: float = 0.0

    def draw(self, rng: np.random.Generator, nominal: float, n: int) -> np.ndarray:
        if self.kind == "uniform":
            return rng.uniform(self.a, self.b, n)
        if self.kind == "rel":
            return nominal * rng.uniform(1 - self.a, 1 + self.a, n)
        return nominal * (1 + self.a * rng.standard_normal(n))


def parse_distribution(text: str) -> Distribution:
    """``NAME=rel:R``, ``NAME=normal:S`` (relative sigma) or ``NAME=uniform:LO:HI``."""
    name, sep, spec = text.partition("=")
    parts = spec.split(":")
    try:
        numbers = [float(x) for x in parts[1:]]
    except ValueError:
        raise ValueError(f"--param '{text}': the distribution's numbers are not numbers") from None
    kinds = {"rel": 1, "normal": 1, "uniform": 2}
    if not sep or not name.strip() or parts[0] not in kinds or len(numbers) != kinds[parts[0]] or not all(map(math.isfinite, numbers)):
        raise ValueError(f"--param '{text}': expected NAME=rel:R, NAME=normal:S or NAME=uniform:LO:HI")
    if parts[0] == "uniform" and not numbers[0] < numbers[1]:
        raise ValueError(f"--param '{text}': LO must be below HI")
    if parts[0] != "uniform" and not 0 <= numbers[0] < 1:
        raise ValueError(f"--param '{text}': the relative spread must be in [0, 1)")
    return Distribution(name.strip(), parts[0], *numbers)


class _Fmu:
    """An FMU unzipped once per process, from its bytes (so workers need no shared disk)."""

    cache: dict[str, "_Fmu"] = {}

    def __init__(self, data: bytes):
        from fmpy import read_model_description

        self.dir = tempfile.mkdtemp(prefix="waterjoint-study-")
        with zipfile.ZipFile(io.BytesIO(data)) as z:
            z.extractall(self.dir)
        self.md = read_model_description(self.dir)
        self.vars = {v.name: v for v in self.md.modelVariables}

    @classmethod
    def of(cls, data: bytes) -> "_Fmu":
        key = hashlib.sha1(data).hexdigest()
        if key not in cls.cache:
            cls.cache[key] = cls(data)
        return cls.cache[key]


def nominal_values(fmu_bytes: bytes, names: list[str]) -> dict[str, float]:
    fmu = _Fmu.of(fmu_bytes)
    missing = [n for n in names if n not in fmu.vars]
    if missing:
        raise ValueError(f"the FMU has no variable {', '.join(missing)}")
    return {n: float(fmu.vars[n].start) for n in names}


def position_step(fmu_bytes: bytes, values: dict[str, float]) -> dict:
    """One run: the position step with ``values`` set (parameters before initialisation,
    inputs as held inputs); its figures and wall time."""
    from fmpy.fmi2 import FMU2Slave

    start = time.perf_counter()
    fmu = _Fmu.of(fmu_bytes)
    vr = lambda n: fmu.vars[n].valueReference
    inputs = {n: v for n, v in values.items() if fmu.vars[n].causality == "input"}
    params = {n: v for n, v in values.items() if n not in inputs}
    slave = FMU2Slave(guid=fmu.md.guid, unzipDirectory=fmu.dir, modelIdentifier=fmu.md.coSimulation.modelIdentifier, instanceName="study")
    try:
        slave.instantiate()
        slave.setupExperiment(tolerance=1e-6, startTime=0.0)
        slave.enterInitializationMode()
        if params:
            slave.setReal([vr(n) for n in params], list(params.values()))
        if inputs:
            slave.setReal([vr(n) for n in inputs], list(inputs.values()))
        slave.exitInitializationMode()
        out_vrs = [vr("theta"), vr("omega"), vr("p_A"), vr("p_B")]
        u_vr = [vr("u")]
        n = int(round(T_END / H))
        rec = np.empty((n + 1, 4))
        integral = 0.0
        for k in range(n + 1):
            t = k * H
            y = slave.getReal(out_vrs)
            rec[k] = y
            if k == n:
                break
            e = (TARGET if t >= T_STEP - 1e-9 else 0.0) - y[0]
            raw = KP * e - KV * y[1] + KI * integral
            u = max(-1.0, min(1.0, raw))
            if u == raw:
                integral += e * H
            slave.setReal(u_vr, [u])
            slave.doStep(currentCommunicationPoint=t, communicationStepSize=H)
        slave.terminate()
    except Exception as e:  # an FMU error of this parameter set is this run's result
        return {"error": f"{type(e).__name__}: {e}", "wall_s": time.perf_counter() - start}
    finally:
        slave.freeInstance()
    t = np.arange(n + 1) * H
    after = t >= T_STEP - 1e-12
    y = rec[after, 0] / TARGET
    reached = np.nonzero(y >= 0.95)[0]
    return {
        "error": "",
        "overshoot_pct": float(max(0.0, y.max() - 1.0) * 100),
        "t95_s": float(t[after][reached[0]] - T_STEP) if len(reached) else math.nan,
        "peak_pressure_bar": float(rec[:, 2:4].max() / 1e5),
        "wall_s": time.perf_counter() - start,
    }


def samples(dists: list[Distribution], nominal: dict[str, float], runs: int, seed: int) -> pd.DataFrame:
    rng = np.random.default_rng(seed)
    return pd.DataFrame({d.name: d.draw(rng, nominal[d.name], runs) for d in dists})


FIGURES = [("overshoot_pct", "overshoot [%]"), ("t95_s", "time to 95 % [s]"), ("peak_pressure_bar", "peak chamber pressure [bar]")]


def _plots(runs: pd.DataFrame, dists: list[Distribution], out: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ok = runs[runs["error"] == ""]
    fig, axes = plt.subplots(1, len(FIGURES), figsize=(4.2 * len(FIGURES), 3.2))
    for ax, (col, label) in zip(axes, FIGURES):
        ax.hist(ok[col].dropna(), bins=40, color="tab:blue", alpha=0.8)
        ax.set_xlabel(label)
        ax.set_ylabel("runs")
    fig.suptitle(f"2 rad position step, {len(ok)} runs")
    fig.tight_layout()
    fig.savefig(out / "distributions.png", dpi=90)
    plt.close(fig)
    fig, axes = plt.subplots(len(FIGURES), len(dists), figsize=(2.6 * len(dists), 2.3 * len(FIGURES)), squeeze=False)
    for r, (col, label) in enumerate(FIGURES):
        for c, d in enumerate(dists):
            ax = axes[r][c]
            ax.plot(ok[d.name], ok[col], ".", ms=2, alpha=0.5)
            ax.tick_params(labelsize=6)
            if r == len(FIGURES) - 1:
                ax.set_xlabel(d.name, fontsize=8)
            if c == 0:
                ax.set_ylabel(label, fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "sensitivities.png", dpi=90)
    plt.close(fig)


def run_study(out_dir, runs, fmu_path, param_texts, seed, scheduler, workers, compare_loop, log=print) -> Path:
    from dask.base import tokenize
    from dask.distributed import Client, LocalCluster, as_completed
    from tqdm import tqdm

    dists = [parse_distribution(t) for t in (param_texts or DEFAULT_PARAMS)]
    try:
        fmu_bytes = Path(fmu_path).read_bytes()
    except OSError as e:
        raise ValueError(f"--fmu {fmu_path}: {e} (build it with `cargo build --release && ./target/release/waterjoint package`)") from e
    nominal = nominal_values(fmu_bytes, [d.name for d in dists])
    table = samples(dists, nominal, runs, seed)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)

    if scheduler:
        client, cluster = Client(scheduler, timeout="30s"), None
    else:
        cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1, processes=True, dashboard_address=":0")
        client = Client(cluster)
    try:
        log(f"dashboard: {client.dashboard_link}")
        fmu_future = client.scatter(fmu_bytes, broadcast=True)
        start = time.perf_counter()
        # Keys name the FMU and the values: two studies on one shared cluster never share a result.
        token = hashlib.sha1(fmu_bytes).hexdigest()[:8]
        futures = {client.submit(position_step, fmu_future, row, key=f"waterjoint-study-{token}-{tokenize(row)}-{i}"): i
                   for i, row in enumerate(table.to_dict("records"))}
        results: dict[int, dict] = {}
        for future in tqdm(as_completed(futures), total=len(futures), unit="run"):
            results[futures[future]] = future.result()
        dask_wall = time.perf_counter() - start
        n_workers = len(client.scheduler_info()["workers"])
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    figures = pd.DataFrame([results[i] for i in range(runs)])
    frame = pd.concat([table, figures], axis=1)
    frame.to_parquet(out / "runs.parquet", index=False)

    summary: dict = {"runs": runs, "workers": n_workers, "failed": int((frame["error"] != "").sum()),
                     "dask_wall_s": dask_wall, "dask_s_per_run": dask_wall / runs,
                     "task_s_per_run_median": float(frame["wall_s"].median()), "params": [d.__dict__ for d in dists]}
    ok = frame[frame["error"] == ""]
    for col, _ in FIGURES:
        q = ok[col].quantile([0.05, 0.5, 0.95])
        summary[col] = {"mean": float(ok[col].mean()), "std": float(ok[col].std()), "p05": float(q[0.05]), "median": float(q[0.5]), "p95": float(q[0.95])}
    if compare_loop:
        start = time.perf_counter()
        for row in table.head(compare_loop).to_dict("records"):
            position_step(fmu_bytes, row)
        summary["loop_runs"] = compare_loop
        summary["loop_s_per_run"] = (time.perf_counter() - start) / compare_loop
    (out / "summary.json").write_text(json.dumps(summary, indent=1))
    _plots(frame, dists, out)
    rows = "".join(
        f"<tr><td>{label}</td>" + "".join(f"<td>{summary[col][k]:.4g}</td>" for k in ("mean", "std", "p05", "median", "p95")) + "</tr>"
        for col, label in FIGURES
    )
    timing = f"{summary['dask_s_per_run'] * 1e3:.1f} ms per run on {n_workers} Dask worker(s) (wall time / runs)"
    if compare_loop:
        timing += f"; {summary['loop_s_per_run'] * 1e3:.1f} ms per run in a plain loop in one process ({compare_loop} runs)"
    (out / "index.html").write_text(
        "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>WaterJoint study</title>"
        "<style>body{font-family:sans-serif;max-width:80em;margin:auto}td,th{border:1px solid #ccc;padding:3px 6px}table{border-collapse:collapse}</style></head><body>"
        f"<h1>Position step study: {runs} runs</h1><p>Parameters: {', '.join(param_texts or DEFAULT_PARAMS)}; seed {seed}; "
        f"{summary['failed']} runs failed.</p><p>{timing}.</p>"
        f"<table><tr><th>figure</th><th>mean</th><th>std</th><th>5 %</th><th>median</th><th>95 %</th></tr>{rows}</table>"
        "<img src='distributions.png' alt='distributions'><img src='sensitivities.png' alt='figures against parameters'></body></html>\n"
    )
    return out / "index.html"
