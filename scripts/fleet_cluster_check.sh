#!/usr/bin/env bash
# A campaign through a real Dask cluster on loopback (`dask scheduler` + 2 `dask worker`
# processes), one worker killed by its pid after KILL_AT recordings; then the results are
# compared with a LocalCluster run's (all columns but wall_s).
#   scripts/fleet_cluster_check.sh CAMPAIGN_DIR LOCAL_RESULTS.parquet [KILL_AT=100]
# LOCAL_RESULTS from `waterjoint-fleet diagnose $PWD/CAMPAIGN_DIR/recordings --meta
# $PWD/CAMPAIGN_DIR/META.csv ...` (absolute paths: error lines name the paths as given).
set -euo pipefail
campaign=$(realpath "$1"); local_results=$(realpath "$2"); kill_at=${3:-100}
V=$(realpath "$(dirname "$0")/../.venv/bin")
work=$(mktemp -d); cd "$work"
"$V/dask" scheduler --host 127.0.0.1 --port 0 --dashboard-address :0 --scheduler-file sched.json > sched.log 2>&1 & S=$!
trap 'kill $S ${W1:-} ${W2:-} 2>/dev/null || true' EXIT
while [ ! -s sched.json ]; do sleep 0.5; done
address=$("$V/python" -c "import json; print(json.load(open('sched.json'))['address'])")
"$V/dask" worker "$address" --nthreads 1 --no-nanny --host 127.0.0.1 --dashboard-address :0 > w1.log 2>&1 & W1=$!
"$V/dask" worker "$address" --nthreads 1 --no-nanny --host 127.0.0.1 --dashboard-address :0 > w2.log 2>&1 & W2=$!
start=$(date +%s)
"$V/waterjoint-fleet" diagnose "$campaign/recordings" --meta "$campaign/META.csv" --out cluster.parquet \
    --scheduler "$address" --no-progress > fleet.log 2>&1 & F=$!
while [ "$(ls cluster.parquet.parts 2>/dev/null | wc -l)" -lt "$kill_at" ]; do sleep 1; done
kill -KILL "$W1"; echo "killed worker pid $W1 after $(ls cluster.parquet.parts | wc -l) recordings"
wait "$F" && rc=0 || rc=$?; echo "waterjoint-fleet exit code $rc after $(( $(date +%s) - start )) s"
[ "$rc" = 0 ]
"$V/python" - "$local_results" cluster.parquet <<'PY'
import sys
import pandas as pd
local, cluster = (pd.read_parquet(p).drop(columns="wall_s") for p in sys.argv[1:])
assert cluster["meta_row"].tolist() == list(range(len(local))), "a META row missing or twice"
pd.testing.assert_frame_equal(local, cluster)
print(f"{len(cluster)} rows, each META row once, identical to the local run (all columns but wall_s)")
PY
