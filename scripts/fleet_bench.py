#!/usr/bin/env python3
"""Scaling of waterjoint-fleet on this machine: recordings per minute diagnosed through Dask
with 1 and 2 workers, against the binding called directly in a loop, and Dask's own
overhead per task (empty tasks). Variants interleaved, repeated; median and spread.

    .venv/bin/python scripts/fleet_bench.py [--recordings 12] [--repeats 3] [--out out/fleet_bench.json]
"""
import argparse
import json
import os
import statistics
import tempfile
import time
from pathlib import Path

import pandas as pd
from dask.distributed import Client, LocalCluster, wait

import waterjoint
from waterjoint.fleet import campaign
from waterjoint.fleet.run import diagnose_one


def warm():
    import waterjoint  # noqa: F401  (so that no timed task pays the import)


def noop(i):
    return i


def through_dask(client, paths):
    start = time.perf_counter()
    futures = [client.submit(diagnose_one, p, campaign.PRESET, pure=False) for p in paths]
    wait(futures)
    assert all(f.result()["error"] == "" for f in futures)
    return time.perf_counter() - start


def direct(paths):
    """Wall time and this process' CPU time of the diagnoses in a loop."""
    start, cpu = time.perf_counter(), time.process_time()
    for p in paths:
        waterjoint.diagnose(p, preset=campaign.PRESET)
    return time.perf_counter() - start, time.process_time() - cpu


def per_task_overhead(client, n=2000):
    start = time.perf_counter()
    wait([client.submit(noop, i, pure=False) for i in range(n)])
    return (time.perf_counter() - start) / n


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--recordings", type=int, default=12)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--duration", type=float, default=6.0)
    ap.add_argument("--out", default="out/fleet_bench.json")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        meta = campaign.generate(tmp, joints=3, recordings=max(1, a.recordings // 3), duration=a.duration, bad_rows=False)
        paths = [str(Path(tmp) / f) for f in pd.read_csv(meta)["file"]]
        clusters = {}
        for n in (1, 2):
            start = time.perf_counter()
            cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=":0")
            client = Client(cluster)
            clusters[n] = (cluster, client, time.perf_counter() - start)
            client.run(warm)
        times = {"direct": [], "dask_1_worker": [], "dask_2_workers": []}
        overhead = {1: [], 2: []}
        cpu = []
        for _ in range(a.repeats):
            wall, used = direct(paths)
            times["direct"].append(wall)
            cpu.append(used / len(paths))
            times["dask_1_worker"].append(through_dask(clusters[1][1], paths))
            times["dask_2_workers"].append(through_dask(clusters[2][1], paths))
            for n in (1, 2):
                overhead[n].append(per_task_overhead(clusters[n][1]))
        # CPU seconds per diagnosis: what the machine's cores bound the throughput by, whatever else runs
        result = {"recordings": len(paths), "recording_s": a.duration, "repeats": a.repeats,
                  "cpu_s_per_recording_median": statistics.median(cpu), "cores": os.cpu_count()}
        for name, ts in times.items():
            per_min = [60 * len(paths) / t for t in ts]
            result[name] = {"recordings_per_min_median": statistics.median(per_min), "min": min(per_min), "max": max(per_min)}
        d, one = statistics.median(times["direct"]), statistics.median(times["dask_1_worker"])
        result["dask_1_worker_overhead_per_recording_s"] = (one - d) / len(paths)
        for n in (1, 2):
            result[f"empty_task_overhead_ms_{n}_workers"] = {"median": 1e3 * statistics.median(overhead[n]), "min": 1e3 * min(overhead[n]), "max": 1e3 * max(overhead[n])}
            result[f"cluster_start_s_{n}_workers"] = clusters[n][2]
        for cluster, client, _ in clusters.values():
            client.close()
            cluster.close()
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    Path(a.out).write_text(json.dumps(result, indent=1))
    print(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
