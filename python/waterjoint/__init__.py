"""WaterJoint for Python: the Rust library's simulate, record and diagnose (the CLI's own
code path, through the extension ``waterjoint._native``) and, in ``waterjoint.fleet``,
campaigns of recordings on Dask.

Errors are ``InputError`` (a ``ValueError``: bad file, argument or parameter) or
``WaterJointError`` (a ``RuntimeError``: the work failed), with the CLI's messages.
"""

from __future__ import annotations

import json
import os
import tempfile
from typing import Mapping, Sequence, Union

import pandas as pd

from . import _native
from ._native import InputError, WaterJointError

__all__ = ["diagnose", "record", "simulate", "InputError", "WaterJointError"]

PathLike = Union[str, os.PathLike]


def _pairs(values: Union[Mapping[str, float], Sequence[str], None]) -> list[str]:
    """``{"load.J": 10}`` or ``["load.J=10"]`` as the CLI's ``NAME=VALUE`` texts."""
    if values is None:
        return []
    if isinstance(values, Mapping):
        return [f"{name}={float(value)!r}" for name, value in values.items()]
    if isinstance(values, str):
        raise TypeError("settings/params: a mapping or a list of 'NAME=VALUE' strings, not one string")
    return [str(v) for v in values]


class _AsCsv:
    """A path as it is, or a DataFrame written to a temporary CSV (removed on exit), so
    that a DataFrame is read with every check of the CSV reader."""

    def __init__(self, data: Union[PathLike, pd.DataFrame]):
        self.data = data
        self.tmp = None

    def __enter__(self) -> str:
        if isinstance(self.data, pd.DataFrame):
            fd, self.tmp = tempfile.mkstemp(suffix=".csv", prefix="waterjoint-")
            with os.fdopen(fd, "w", newline="") as f:
                self.data.to_csv(f, index=False, float_format="%.17g")
            return self.tmp
        return os.fspath(self.data)

    def __exit__(self, *exc) -> None:
        if self.tmp is not None:
            os.unlink(self.tmp)


def diagnose(
    recording: Union[PathLike, pd.DataFrame],
    preset: str | None = None,
    settings: Union[Mapping[str, float], Sequence[str], None] = None,
    gauge: bool = False,
    ambient: float | None = None,
    columns: Sequence[str] = (),
) -> dict:
    """Diagnoses a recording (a CSV path or a DataFrame with its columns): the same JSON as
    ``waterjoint diagnose --json``, as a dict, passed through unchanged."""
    extra = {} if ambient is None else {"ambient": float(ambient)}
    with _AsCsv(recording) as path:
        text = _native.diagnose_json(path, preset, _pairs(settings), gauge, columns=list(columns), **extra)
    return json.loads(text)


def record(
    preset: str = "maestro_water",
    effect: Union[str, Sequence[str]] = "none",
    params: Union[Mapping[str, float], Sequence[str], None] = None,
    seed: int = 1,
    duration: float = 12.0,
    settings: Union[Mapping[str, float], Sequence[str], None] = None,
    out: PathLike | None = None,
    physics: Sequence[str] = (),
    setup: Sequence[str] = (),
    sample_time: float = 1e-3,
) -> tuple[pd.DataFrame, dict]:
    """A test-rig-like recording (``waterjoint record``) and what it conceals: ``effect``
    one library effect id or several, ``physics`` and ``setup`` as ``--physics``/``--setup``;
    ``settings`` change the rig's nominal joint (``--set`` names); ``out`` also writes the CSV."""
    effects = [effect] if isinstance(effect, str) else list(effect)
    names, columns, truth = _native.record(
        preset, effects, _pairs(params), int(seed), float(duration), _pairs(settings), list(physics), list(setup),
        float(sample_time), None if out is None else os.fspath(out),
    )
    return pd.DataFrame(dict(zip(names, columns)), columns=names), json.loads(truth)


def simulate(
    inputs: Union[PathLike, pd.DataFrame],
    preset: str = "maestro_water",
    settings: Union[Mapping[str, float], Sequence[str], None] = None,
    out: PathLike | None = None,
    **limits: float,
) -> pd.DataFrame:
    """Simulates an input table (``time,u[,i][,tau_ext][,p_S][,p_T]``; a CSV path or a
    DataFrame) with zero-order hold (``waterjoint simulate``); ``limits`` are
    ``tolerance``, ``step``, ``max_rows``, ``max_time``. Returns the outputs; with
    ``out`` they are also kept in that CSV."""
    with _AsCsv(inputs) as path, tempfile.TemporaryDirectory(prefix="waterjoint-") as tmp:
        target = os.fspath(out) if out is not None else os.path.join(tmp, "out.csv")
        _native.simulate(path, target, preset, _pairs(settings), **{k: float(v) for k, v in limits.items()})
        return pd.read_csv(target)
