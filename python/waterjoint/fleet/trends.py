"""Trends over operating hours: per joint and effect, the fitted parameter with its 95 %
interval, the onset (the first hours at which the diagnosis names the effect and keeps
naming it in every later usable recording), the growth rate after onset, and an HTML
report with one panel per parameter (the joint's healthy band shaded) and the onsets.
"""

from __future__ import annotations

import html
import math
import os
import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from .run import named_effects

# Robust sigma of a normal sample from its median absolute deviation.
MAD_TO_SIGMA = 1.4826
Z95 = 1.959964


@dataclass
class Onset:
    joint: str
    effect: str
    param: str
    onset_hours: float  # NaN when the effect is not named persistently
    named_in: int  # usable recordings that name the effect
    usable: int
    growth_per_hour: float
    growth_ci95: tuple[float, float]
    baseline: tuple[float, float]  # the healthy band of the parameter (before onset)
    interval_hours: float  # median spacing of the joint's recordings


def usable(results: pd.DataFrame) -> pd.DataFrame:
    """Recordings a trend may use: diagnosed without error and without a warning (a
    warning such as "is this the right preset?" says the fit stands in for something else)."""
    return results[(results["error"].fillna("") == "") & (results["warnings"].fillna("") == "")]


def bad_recordings(results: pd.DataFrame) -> pd.DataFrame:
    bad = results[(results["error"].fillna("") != "") | (results["warnings"].fillna("") != "")]
    return bad[["file", "joint", "hours", "verdict", "error", "warnings"]]


def effect_params(results: pd.DataFrame, effect: str) -> list[str]:
    prefix = f"{effect}."
    return [c[len(prefix) :] for c in results.columns if c.startswith(prefix) and not c.endswith((".lo", ".hi", ".delta_aic"))]


def onset_of(hours: np.ndarray, named: np.ndarray) -> float:
    """The first hours from which every later recording names the effect (NaN if the last does not)."""
    if len(named) == 0 or not named[-1]:
        return math.nan
    first = len(named) - 1
    while first > 0 and named[first - 1]:
        first -= 1
    return float(hours[first])


def growth(hours: np.ndarray, value: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> tuple[float, tuple[float, float]]:
    """Weighted least-squares slope of value over hours (weights from the intervals) and its
    95 % interval; the residual scatter inflates the intervals when they are too narrow."""
    sigma = np.maximum((hi - lo) / (2 * Z95), 1e-300)
    ok = np.isfinite(value) & np.isfinite(sigma)
    if ok.sum() < 2:
        return math.nan, (math.nan, math.nan)
    h, v, w = hours[ok], value[ok], 1.0 / sigma[ok] ** 2
    design = np.column_stack([np.ones_like(h), h])
    normal = design.T @ (design * w[:, None])
    coef = np.linalg.solve(normal, design.T @ (w * v))
    residual = v - design @ coef
    dof = max(len(v) - 2, 1)
    scale = max(float(np.sum(w * residual**2)) / dof, 1.0)
    se = math.sqrt(np.linalg.inv(normal)[1, 1] * scale)
    return float(coef[1]), (float(coef[1] - Z95 * se), float(coef[1] + Z95 * se))


def band(values: np.ndarray) -> tuple[float, float]:
    values = values[np.isfinite(values)]
    if len(values) == 0:
        return math.nan, math.nan
    median = float(np.median(values))
    spread = MAD_TO_SIGMA * float(np.median(np.abs(values - median)))
    return median - Z95 * spread, median + Z95 * spread


def campaign_effects(results: pd.DataFrame) -> list[str]:
    """Effects named in at least one usable recording of the campaign."""
    seen: list[str] = []
    for verdict in usable(results)["verdict"]:
        for e in named_effects(str(verdict)):
            if e not in seen:
                seen.append(e)
    return seen


def onsets(results: pd.DataFrame) -> list[Onset]:
    """Every (joint, effect named anywhere in the campaign, parameter)."""
    good = usable(results)
    out = []
    for joint, rows in good.groupby("joint", sort=True):
        rows = rows.sort_values("hours")
        hours = rows["hours"].to_numpy(float)
        spacing = float(np.median(np.diff(hours))) if len(hours) > 1 else math.nan
        for effect in campaign_effects(results):
            named = np.array([effect in named_effects(str(v)) for v in rows["verdict"]])
            onset = onset_of(hours, named)
            after = hours >= onset if math.isfinite(onset) else np.zeros(len(hours), bool)
            for param in effect_params(results, effect):
                col = f"{effect}.{param}"
                value, lo, hi = (rows[c].to_numpy(float) for c in (col, f"{col}.lo", f"{col}.hi"))
                rate, rate_ci = growth(hours[after], value[after], lo[after], hi[after]) if after.any() else (math.nan, (math.nan, math.nan))
                out.append(Onset(str(joint), effect, param, onset, int(named.sum()), len(rows), rate, rate_ci, band(value[~after]), spacing))
    return out


def _fmt(x: float) -> str:
    return "" if not math.isfinite(x) else f"{x:.4g}"


def _plot(results: pd.DataFrame, found: list[Onset], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    good = usable(results)
    joints = sorted({o.joint for o in found})
    panels = sorted({(o.effect, o.param) for o in found})
    fig, axes = plt.subplots(len(panels), len(joints), figsize=(4.2 * len(joints), 2.8 * len(panels)), squeeze=False, sharex=True)
    for col, joint in enumerate(joints):
        rows = good[good["joint"].astype(str) == joint].sort_values("hours")
        for r, (effect, param) in enumerate(panels):
            ax = axes[r][col]
            o = next(o for o in found if o.joint == joint and o.effect == effect and o.param == param)
            name = f"{effect}.{param}"
            h, v, lo, hi = (rows[c].to_numpy(float) for c in ("hours", name, f"{name}.lo", f"{name}.hi"))
            if all(map(math.isfinite, o.baseline)):
                ax.axhspan(*o.baseline, color="tab:green", alpha=0.18, label="healthy band")
            named = np.array([effect in named_effects(str(x)) for x in rows["verdict"]], bool)
            ax.errorbar(h[~named], v[~named], yerr=[v[~named] - lo[~named], hi[~named] - v[~named]], fmt=".", color="0.5", ms=3, lw=0.6, label="not named")
            ax.errorbar(h[named], v[named], yerr=[v[named] - lo[named], hi[named] - v[named]], fmt=".", color="tab:red", ms=3, lw=0.6, label="named")
            if math.isfinite(o.onset_hours):
                ax.axvline(o.onset_hours, color="k", lw=0.8, ls="--", label=f"onset {o.onset_hours:.0f} h")
            ax.set_title(f"joint {joint}: {name}", fontsize=9)
            ax.tick_params(labelsize=7)
            if r == len(panels) - 1:
                ax.set_xlabel("operating hours")
            ax.legend(fontsize=6, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def _table(header: list[str], rows: list[list[str]]) -> str:
    head = "".join(f"<th>{html.escape(h)}</th>" for h in header)
    body = "".join("<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in r) + "</tr>" for r in rows)
    return f"<table><tr>{head}</tr>{body}</table>"


def write_report(results: pd.DataFrame, out_dir: str | os.PathLike, truth: pd.DataFrame | None = None) -> Path:
    """The HTML report (index.html, trends.png, onsets.csv), built beside ``out_dir`` and
    swapped in whole."""
    out = Path(out_dir)
    out.parent.mkdir(parents=True, exist_ok=True)
    build = Path(tempfile.mkdtemp(prefix=f".{out.name}.", dir=out.parent))
    try:
        found = onsets(results)
        if found:
            _plot(results, found, build / "trends.png")
        pd.DataFrame([o.__dict__ for o in found]).to_csv(build / "onsets.csv", index=False)
        onset_rows = [
            [o.joint, o.effect, o.param, _fmt(o.onset_hours) or "none", f"{o.named_in}/{o.usable}", _fmt(o.growth_per_hour),
             f"[{_fmt(o.growth_ci95[0])}, {_fmt(o.growth_ci95[1])}]", f"[{_fmt(o.baseline[0])}, {_fmt(o.baseline[1])}]", _fmt(o.interval_hours)]
            for o in found
        ]
        bad = bad_recordings(results)
        parts = [
            "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>WaterJoint fleet trends</title>",
            "<style>body{font-family:sans-serif;max-width:90em;margin:auto}table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:3px 6px;font-size:90%}</style></head><body>",
            "<h1>Fleet trends</h1>",
            f"<p>{len(results)} recordings, {len(usable(results))} usable, {len(bad)} bad; joints {', '.join(sorted(results['joint'].astype(str).unique()))}.</p>",
            "<h2>Onsets</h2><p>Onset: the first operating hours from which the diagnosis names the effect in every later usable recording. "
            "Growth: weighted least-squares slope of the parameter after onset (per hour), 95 % interval. Healthy band: median +- 1.96 robust sigma before onset.</p>",
            _table(["joint", "effect", "parameter", "onset [h]", "named in", "growth / h", "growth 95 %", "healthy band", "recording interval [h]"], onset_rows),
        ]
        if found:
            parts.append("<h2>Trends</h2><img src='trends.png' alt='parameters over operating hours with 95 % intervals'>")
        if truth is not None:
            parts.append("<h2>Against the campaign's truth</h2>" + _table(["check", "value"], [[k, str(v)] for k, v in score(results, truth).items()]))
        parts.append("<h2>Bad recordings</h2>")
        parts.append(_table(["file", "joint", "hours", "verdict", "error", "warnings"], bad.astype(str).values.tolist()) if len(bad) else "<p>none</p>")
        parts.append("</body></html>\n")
        (build / "index.html").write_text("\n".join(parts))
        if out.exists():
            old = out.with_name(f".{out.name}.old.{os.getpid()}")
            os.replace(out, old)
            os.replace(build, out)
            shutil.rmtree(old)
        else:
            os.replace(build, out)
    finally:
        if build.exists():
            shutil.rmtree(build)
    return out / "index.html"


def score(results: pd.DataFrame, truth: pd.DataFrame) -> dict:
    """The campaign's acceptance figures against its truth (campaign.generate's truth.csv):
    per joint the onset found and the true one, effects on healthy joints, and the share of
    recordings after onset whose interval covers the true parameter."""
    merged = usable(results).merge(truth[["file", "effect", "param", "value"]].rename(columns={"effect": "true_effect"}), on="file")
    found = {(o.joint, o.effect): o for o in onsets(results)}
    out: dict = {}
    for joint, rows in merged.groupby("joint"):
        affected = rows[rows["true_effect"] != "none"]
        if affected.empty:
            extra = sorted({e for v in rows["verdict"] for e in named_effects(str(v))})
            out[f"joint {joint}: effects named (healthy joint)"] = ", ".join(extra) or "none"
            continue
        effect, param = affected["true_effect"].iloc[0], affected["param"].iloc[0]
        true_onset = float(affected["hours"].min())
        o = found.get((str(joint), effect))
        out[f"joint {joint}: {effect} onset found / first recording with it [h]"] = f"{_fmt(o.onset_hours) if o else 'none'} / {true_onset:g}"
        col = f"{effect}.{param}"
        covered = (affected[f"{col}.lo"] <= affected["value"]) & (affected["value"] <= affected[f"{col}.hi"])
        out[f"joint {joint}: intervals covering the true {param} after onset"] = f"{int(covered.sum())}/{len(affected)} ({covered.mean():.0%})"
        others = sorted({e for v in rows["verdict"] for e in named_effects(str(v))} - {effect})
        out[f"joint {joint}: other effects named"] = ", ".join(others) or "none"
    return out
