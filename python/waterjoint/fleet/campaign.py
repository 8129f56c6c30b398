"""The endurance campaign generator (issue 17's test data): joints recorded over operating
hours through the binding's ``record`` (``waterjoint record``), seeds fixed, with the
campaign's truth beside META.csv.

Joint 1 is healthy throughout; joint 2 has internal leakage appearing at 300 h and growing
linearly (C_L = 1e-14 m3/(s.Pa) per hour after onset); joint 3 a valve null offset
appearing at 420 h (u0 = 0.015, growing by 1e-4 per hour). Every recording draws J (+-2 %),
beta (+-3 %) and the supply (60-210 bar) afresh, as the rig recordings do, and beta drifts
by -2 % over the campaign (the fluid warming and taking up air).
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from .. import record

PRESET = "maestro_water"
# maestro_water's fluid.beta [Pa], which the drift scales.
NOMINAL_BETA = 1.5e9
BETA_DRIFT_OVER_CAMPAIGN = -0.02


@dataclass(frozen=True)
class Growth:
    """An effect that appears at ``onset`` hours with ``start`` and grows by ``rate`` per hour."""

    effect: str
    param: str
    onset: float
    start: float
    rate: float

    def value(self, hours: float) -> float | None:
        return None if hours < self.onset else self.start + self.rate * (hours - self.onset)


# The truth of joints 1..3 (joints beyond 3 repeat the pattern).
EFFECTS: tuple[Growth | None, ...] = (
    None,
    Growth("internal_leakage", "C_L", onset=300.0, start=0.0, rate=1e-14),
    Growth("valve_offset", "u0", onset=420.0, start=0.015, rate=1e-4),
)


def truth_of(joint: int) -> Growth | None:
    return EFFECTS[(joint - 1) % len(EFFECTS)]


def hours_of(recordings: int, total_hours: float) -> np.ndarray:
    return np.linspace(0.0, total_hours, recordings)


def generate(
    out_dir: str | os.PathLike,
    joints: int = 3,
    recordings: int = 100,
    total_hours: float = 500.0,
    duration: float = 6.0,
    bad_rows: bool = True,
) -> Path:
    """Writes the recordings, META.csv (file,joint,hours,preset) and truth.csv into
    ``out_dir``; with ``bad_rows``, also the four kinds of bad input the fleet run must
    survive. Returns META.csv's path."""
    out = Path(out_dir)
    (out / "recordings").mkdir(parents=True, exist_ok=True)
    meta, truth = [], []
    for joint in range(1, joints + 1):
        growth = truth_of(joint)
        for i, hours in enumerate(hours_of(recordings, total_hours)):
            file = f"recordings/j{joint}_{i:03d}.csv"
            value = growth.value(hours) if growth else None
            # A grown value of 0 (exactly at onset) is no effect at all.
            effect = growth.effect if value else "none"
            params = {growth.param: value} if value else {}
            beta = NOMINAL_BETA * (1.0 + BETA_DRIFT_OVER_CAMPAIGN * hours / total_hours)
            record(PRESET, effect, params, seed=1000 * joint + i, duration=duration, settings={"fluid.beta": beta}, out=out / file)
            meta.append((file, joint, round(float(hours), 3), PRESET))
            truth.append((file, joint, round(float(hours), 3), effect, growth.param if value else "", value if value else 0.0))
    if bad_rows:
        mid = round(float(total_hours) / 2 + 1.25, 3)
        # another rig's recording listed as this campaign's preset
        record("iha_tapwater", "none", seed=9001, duration=duration, out=out / "recordings/other_rig.csv")
        (out / "recordings/malformed.csv").write_text("time,u,theta\n0,0,0\n0.001,zero,0\n")
        meta += [
            ("recordings/other_rig.csv", 1, mid, PRESET),
            ("recordings/malformed.csv", 2, mid, PRESET),
            ("recordings/never_written.csv", 3, mid, PRESET),
            ("", 1, mid + 1.0, PRESET),
        ]
    pd.DataFrame(meta, columns=["file", "joint", "hours", "preset"]).to_csv(out / "META.csv", index=False)
    pd.DataFrame(truth, columns=["file", "joint", "hours", "effect", "param", "value"]).to_csv(out / "truth.csv", index=False)
    (out / "campaign.json").write_text(
        json.dumps(
            {
                "joints": joints,
                "recordings_per_joint": recordings,
                "total_hours": total_hours,
                "duration_s": duration,
                "effects": {str(j): (truth_of(j).__dict__ if truth_of(j) else None) for j in range(1, joints + 1)},
                "beta_drift_over_campaign": BETA_DRIFT_OVER_CAMPAIGN,
            },
            indent=1,
        )
    )
    return out / "META.csv"
