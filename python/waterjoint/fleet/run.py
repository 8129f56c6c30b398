"""``waterjoint-fleet diagnose``: one Dask task per META.csv row, results kept one part file
per finished recording (so a rerun resumes and nothing finished is lost), gathered into
one Parquet file at the end.
"""

from __future__ import annotations

import glob
import hashlib
import json
import math
import os
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import pandas as pd

# The first columns of the results, in this order; the fitted parameters, their intervals
# and the held-out figures follow.
COLUMNS = ["file", "joint", "hours", "preset", "verdict", "error", "warnings", "wall_s"]
META_COLUMNS = ["file", "joint", "hours", "preset"]


class FleetError(Exception):
    """A problem with the run as a whole (META.csv unreadable, output not writable)."""


@dataclass(frozen=True)
class Row:
    """One META row: what to diagnose, or why it cannot be."""

    index: int
    file: str
    joint: str
    hours: float
    preset: str
    path: str | None
    problem: str | None

    @property
    def key(self) -> str:
        """Names the row's part file: its position and content, so an edited META row is
        diagnosed again and two identical rows stay two."""
        text = "\0".join([str(self.index), self.file, self.joint, repr(self.hours), self.preset])
        return f"{self.index:06d}-{hashlib.sha1(text.encode()).hexdigest()[:12]}"


def _candidates(source: str) -> set[str]:
    """The real paths that DIR_OR_GLOB names: a directory's files (recursively) or a glob's matches."""
    if os.path.isdir(source):
        matches = glob.glob(os.path.join(glob.escape(source), "**", "*"), recursive=True)
    else:
        matches = glob.glob(source, recursive=True)
    return {os.path.realpath(m) for m in matches if os.path.isfile(m)}


def read_meta(meta_path: str, source: str) -> list[Row]:
    """META's rows, each resolved against META's folder and checked against DIR_OR_GLOB."""
    try:
        meta = pd.read_csv(meta_path, dtype=str, keep_default_na=False)
    except (OSError, ValueError) as e:
        raise FleetError(f"--meta {meta_path}: {e}") from e
    missing = [c for c in META_COLUMNS if c not in meta.columns]
    if missing:
        raise FleetError(f"--meta {meta_path}: missing column(s) {', '.join(missing)} (expected {','.join(META_COLUMNS)})")
    base = os.path.dirname(os.path.abspath(meta_path))
    available = _candidates(source)
    rows = []
    for index, r in enumerate(meta.itertuples(index=False)):
        line = index + 2  # the header is line 1
        file, joint, preset = r.file.strip(), r.joint.strip(), r.preset.strip()
        problem, path = None, None
        try:
            hours = float(r.hours)
            if not math.isfinite(hours):
                raise ValueError
        except ValueError:
            hours, problem = math.nan, f"{meta_path}:{line}: hours '{r.hours}' is not a number"
        if not file:
            problem = problem or f"{meta_path}:{line}: META row without a file"
        else:
            path = os.path.normpath(os.path.join(base, file))
            if not os.path.isfile(path):
                problem = problem or f"missing file: {path} (META line {line})"
            elif os.path.realpath(path) not in available:
                problem = problem or f"{path} is not among {source} (META line {line})"
        if not preset:
            problem = problem or f"{meta_path}:{line}: no preset"
        rows.append(Row(index, r.file, joint, hours, preset, path, problem))
    return rows


def diagnose_one(path: str, preset: str) -> dict:
    """The task a worker runs: the binding's diagnosis of one recording, never raising for
    the recording's sake (its error is the result)."""
    from .. import InputError, WaterJointError, diagnose

    start = time.perf_counter()
    try:
        result = diagnose(path, preset=preset)
        error, text = "", json.dumps(result)
    except (InputError, WaterJointError) as e:
        error, text = str(e), ""
    except BaseException as e:  # a bug (pyo3's PanicException is a BaseException): this recording's error
        if isinstance(e, (KeyboardInterrupt, SystemExit, GeneratorExit)):
            raise
        error, text = f"internal error of the diagnosis: {type(e).__name__}: {e}", ""
    return {"error": error, "json": text, "wall_s": time.perf_counter() - start}


def named_effects(verdict: str) -> list[str]:
    """The effects a verdict names: `<id>` or `<id>+<id>`; none for "none", "unexplained"
    or an undecided "A or B"."""
    if verdict in ("", "none", "unexplained") or " or " in verdict:
        return []
    return [v.strip() for v in verdict.split("+") if v.strip()]


def _put_params(out: dict, prefix: str, entry: dict) -> None:
    for name, value in (entry.get("params") or {}).items():
        lo, hi = (entry.get("ci95") or {}).get(name, [math.nan, math.nan])
        out[f"{prefix}.{name}"] = value
        out[f"{prefix}.{name}.lo"] = lo
        out[f"{prefix}.{name}.hi"] = hi


def flatten(diagnosis: dict) -> dict:
    """The result columns of one diagnosis JSON: every candidate's fitted parameters with
    their 95 % intervals (`<effect>.<param>`, `.lo`, `.hi`), the held-out NRMSE of the
    baseline and of the named effect, the chi2 the final model leaves, the warnings; the
    JSON itself in `json`, unchanged."""
    verdict = str(diagnosis.get("verdict", ""))
    out: dict = {"verdict": verdict, "warnings": "; ".join(map(str, diagnosis.get("warnings") or []))}
    findings = [f for f in diagnosis.get("findings") or [] if isinstance(f, dict)]
    for f in findings:
        _put_params(out, str(f.get("effect")), f)
        out[f"{f.get('effect')}.delta_aic"] = f.get("delta_aic", math.nan)
    # The joint fit of the named effects, where the diagnosis gives one, supersedes the
    # one-at-a-time candidates' values.
    effects = diagnosis.get("effects")
    if isinstance(effects, list):
        for e in effects:
            if isinstance(e, dict) and (e.get("effect") or e.get("id")):
                _put_params(out, str(e.get("effect") or e.get("id")), e)
    named = named_effects(verdict)
    if findings:
        for signal, value in (findings[0].get("heldout_nrmse_before") or {}).items():
            out[f"heldout_nrmse.baseline.{signal}"] = value
    best = next((f for f in findings if named and f.get("effect") == named[0]), None)
    for signal, value in ((best or {}).get("heldout_nrmse_after") or {}).items():
        out[f"heldout_nrmse.named.{signal}"] = value
    # chi2 per value the final model leaves on each signal (noise alone: 1)
    remaining = diagnosis.get("remaining")
    if isinstance(remaining, dict):
        for signal, value in remaining.items():
            out[f"remaining_chi2.{signal}"] = value
    out["mismatch_windows"] = len(diagnosis.get("mismatch_windows") or [])
    return out


def result_row(row: Row, outcome: dict) -> dict:
    out = {"file": row.file, "joint": row.joint, "hours": row.hours, "preset": row.preset, "wall_s": outcome.get("wall_s", 0.0)}
    out["error"] = outcome.get("error", "")
    out.update({"verdict": "", "warnings": ""})
    if outcome.get("json"):
        out.update(flatten(json.loads(outcome["json"])))
    out["json"] = outcome.get("json", "")
    out["meta_row"] = row.index
    return out


def _write_atomically(frame: pd.DataFrame, path: Path) -> None:
    """The old file or the new one, also after a crash (as src/atomic_file.rs): a
    temporary beside the target, flushed to disk, renamed over it, the directory flushed."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        frame.to_parquet(tmp, index=False)
        with open(tmp, "rb") as f:
            os.fsync(f.fileno())
        os.replace(tmp, path)
        directory = os.open(path.parent, os.O_RDONLY)
        try:
            os.fsync(directory)
        finally:
            os.close(directory)
    finally:
        if tmp.exists():
            tmp.unlink()


def parts_dir(out: str | os.PathLike) -> Path:
    return Path(f"{os.fspath(out)}.parts")


def _make_client(scheduler: str | None, workers: int | None):
    from dask.distributed import Client, LocalCluster

    if scheduler:
        return Client(scheduler, timeout="30s"), None
    # One thread per worker: each diagnosis already runs its shooting windows on every core.
    cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1, processes=True, dashboard_address=":0")
    return Client(cluster), cluster


def gather(rows: list[Row], parts: Path, out: Path) -> pd.DataFrame:
    """The part files of META's rows, in META's order, as one table written atomically."""
    frames = [pd.read_parquet(parts / f"{r.key}.parquet") for r in rows if (parts / f"{r.key}.parquet").exists()]
    table = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame(columns=COLUMNS + ["json", "meta_row"])
    rest = sorted(c for c in table.columns if c not in COLUMNS and c not in ("json", "meta_row"))
    table = table[COLUMNS + rest + ["json", "meta_row"]]
    _write_atomically(table, out)
    return table


def diagnose_campaign(
    source: str,
    meta: str,
    out: str,
    scheduler: str | None = None,
    workers: int | None = None,
    progress: bool = True,
    log=print,
) -> pd.DataFrame:
    """Diagnoses every META row on Dask; returns the gathered results (also in ``out``)."""
    from dask.distributed import as_completed
    from tqdm import tqdm

    rows = read_meta(meta, source)
    out_path = Path(out)
    parts = parts_dir(out_path)
    try:
        parts.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise FleetError(f"--out {out}: cannot create {parts}: {e}") from e
    done = {p.stem for p in parts.glob("*.parquet")}
    todo = [r for r in rows if r.key not in done]
    for r in todo:
        if r.problem:
            log(f"error: {r.problem}", file=sys.stderr)
            _write_atomically(pd.DataFrame([result_row(r, {"error": r.problem})]), parts / f"{r.key}.parquet")
    todo = [r for r in todo if not r.problem]
    log(f"{len(rows)} META rows: {len(rows) - len(todo)} already done or refused, {len(todo)} to diagnose")
    if todo:
        client, cluster = _make_client(scheduler, workers)
        try:
            log(f"dashboard: {client.dashboard_link}")
            # Keys name the file too: two campaigns on one shared cluster never share a result.
            futures = {
                client.submit(diagnose_one, r.path, r.preset, key=f"waterjoint-diagnose-{r.key}-{hashlib.sha1(r.path.encode()).hexdigest()[:8]}"): r
                for r in todo
            }
            bar = tqdm(total=len(futures), unit="rec", disable=not progress, file=sys.stderr)
            for future in as_completed(futures):
                row = futures[future]
                try:
                    outcome = future.result()
                except Exception as e:  # the cluster gave up on the task (e.g. its workers kept dying)
                    log(f"error: {row.file}: not diagnosed, {type(e).__name__}: {e} (a rerun resumes it)", file=sys.stderr)
                    bar.update()
                    continue
                if outcome["error"]:
                    log(f"error: {row.file}: {outcome['error']}", file=sys.stderr)
                _write_atomically(pd.DataFrame([result_row(row, outcome)]), parts / f"{row.key}.parquet")
                bar.update()
            bar.close()
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    table = gather(rows, parts, out_path)
    missing = len(rows) - len(table)
    if missing:
        log(f"error: {missing} META row(s) not diagnosed; rerun the same command to resume", file=sys.stderr)
    table.attrs["meta_rows"] = len(rows)
    return table
