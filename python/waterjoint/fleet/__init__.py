"""``waterjoint-fleet``: campaigns of rig recordings and FMU parameter studies on Dask
distributed (a LocalCluster on this machine by default, ``--scheduler tcp://HOST:PORT`` for
an existing cluster). See docs/fleet.md.
"""

from __future__ import annotations

import argparse
import sys

import pandas as pd


def _workers(text: str) -> int:
    n = int(text)
    if n < 1:
        raise argparse.ArgumentTypeError("must be at least 1")
    return n


def _cluster_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--scheduler", help="address of an existing Dask scheduler (tcp://HOST:PORT); default: a LocalCluster")
    p.add_argument("--workers", type=_workers, help="workers of the LocalCluster (default: one per core)")


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="waterjoint-fleet", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)

    d = sub.add_parser("diagnose", help="diagnose every recording META.csv lists, one Dask task each, into Parquet")
    d.add_argument("source", metavar="DIR_OR_GLOB", help="where the recordings are; only META's rows are diagnosed")
    d.add_argument("--meta", required=True, help="CSV with the columns file,joint,hours,preset (file relative to its folder)")
    d.add_argument("--out", required=True, help="results Parquet file; its part files are kept in OUT.parts/ for resuming")
    d.add_argument("--report", help="also write the trends report (index.html) into this directory")
    d.add_argument("--truth", help="the campaign's truth.csv, to score the report against")
    d.add_argument("--no-progress", action="store_true")
    _cluster_args(d)

    r = sub.add_parser("report", help="trends, onsets and bad recordings of a results file, as HTML")
    r.add_argument("results")
    r.add_argument("--out", required=True, help="report directory (replaced as a whole)")
    r.add_argument("--truth", help="the campaign's truth.csv, to score against")

    c = sub.add_parser("campaign", help="generate an endurance campaign (recordings, META.csv, truth.csv)")
    c.add_argument("out", help="directory to write into")
    c.add_argument("--joints", type=_workers, default=3)
    c.add_argument("--recordings", type=_workers, default=100, help="recordings per joint")
    c.add_argument("--hours", type=float, default=500.0, help="operating hours the campaign spans")
    c.add_argument("--duration", type=float, default=6.0, help="seconds per recording")
    c.add_argument("--no-bad-rows", action="store_true", help="leave out the four bad META rows")

    s = sub.add_parser("study", help="Monte Carlo study of the FMU's 2 rad position step on Dask, through fmpy")
    s.add_argument("--out", required=True, help="directory for runs.parquet, summary.json, index.html and the plots")
    s.add_argument("--runs", type=_workers, default=1000)
    s.add_argument("--fmu", default="fmu/WaterJoint.fmu")
    s.add_argument("--param", action="append", default=[], metavar="NAME=DIST",
                   help="a distribution per FMU parameter: NAME=normal:REL_SIGMA, NAME=uniform:LO:HI or NAME=rel:REL (uniform +-REL); default: the issue's J, beta, friction, supply")
    s.add_argument("--seed", type=int, default=1)
    s.add_argument("--compare-loop", type=int, default=0, metavar="N", help="also time N runs in a plain loop in this process")
    _cluster_args(s)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    from .run import FleetError

    def log(*a, **k):
        print(*a, **k, flush=True)

    try:
        if args.command == "diagnose":
            from .run import diagnose_campaign
            from .trends import write_report

            table = diagnose_campaign(args.source, args.meta, args.out, args.scheduler, args.workers, not args.no_progress, log)
            errors = int((table["error"].fillna("") != "").sum())
            log(f"results: {args.out} ({len(table)} rows, {errors} with an error)")
            if args.report:
                truth = pd.read_csv(args.truth) if args.truth else None
                log(f"report: {write_report(table, args.report, truth)}")
            return 0 if len(table) == table.attrs.get("meta_rows", len(table)) else 1
        if args.command == "report":
            from .trends import write_report

            truth = pd.read_csv(args.truth) if args.truth else None
            log(f"report: {write_report(pd.read_parquet(args.results), args.out, truth)}")
            return 0
        if args.command == "campaign":
            from .campaign import generate

            meta = generate(args.out, args.joints, args.recordings, args.hours, args.duration, not args.no_bad_rows)
            log(f"wrote {meta}")
            return 0
        if args.command == "study":
            from .study import run_study

            summary = run_study(args.out, args.runs, args.fmu, args.param, args.seed, args.scheduler, args.workers, args.compare_loop, log)
            log(f"report: {summary}")
            return 0
    except FleetError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except (OSError, ValueError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    return 2
