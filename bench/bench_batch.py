#!/usr/bin/python3
"""Benchmark of caging.batch: speedup of 2 workers over 1, and per-task overhead.

    PYTHONPATH=build/python nice /usr/bin/python3 bench/bench_batch.py [--runs 3] [--time 0.5]

1. The canonical set (scenes/objects/*): cages + crosscheck, on a LocalCluster
   of 1 and of 2 worker processes; median wall time of --runs runs each (the
   cluster started once per worker count, outside the timing; a fresh output
   directory per run). Prints the speedup (target: >= 1.7 on 2 cores).
2. Per-task overhead: --trivial tasks that do almost nothing (cages of the
   6-vertex convex polygon, no cages), on 1 worker: (wall time - the tasks' own
   seconds) / tasks. Target: < 50 ms.

Nothing here asserts; the numbers are printed (and written as JSON with --json).
"""

import argparse
import json
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

from caging import batch

ROOT = Path(__file__).resolve().parents[1]


def timed_run(manifest_path, client, label):
    with tempfile.TemporaryDirectory(prefix="bench-batch-") as tmp:
        m = batch.load_manifest(str(manifest_path))
        start = time.perf_counter()
        code = batch.run_batch(m, os.path.join(tmp, "out"), client, batch.Progress(quiet=True), label)
        wall = time.perf_counter() - start
        if code != 0:
            sys.exit(f"bench_batch: the batch failed (exit {code}): see {tmp}/out/summary.json")
        timing = json.loads((Path(tmp) / "out" / "timing.json").read_text())
        own = sum(t.get("seconds") or 0.0 for t in timing["tasks"].values())
        return wall, own, len(timing["tasks"])


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", type=int, default=3, help="runs per worker count (median)")
    p.add_argument("--time", type=float, default=0.5, help="crosscheck budget per planner run (the CLI's default)")
    p.add_argument("--objects", default=str(ROOT / "scenes" / "objects"), help="directory of the objects")
    p.add_argument("--workers", default="1,2", help="worker counts to compare")
    p.add_argument("--trivial", type=int, default=200, help="trivial tasks for the overhead (0: skip)")
    p.add_argument("--json", help="write the numbers here")
    args = p.parse_args()

    objects = sorted(str(q) for q in Path(args.objects).iterdir() if q.suffix in (".json", ".off", ".obj", ".stl"))
    tmp = Path(tempfile.mkdtemp(prefix="bench-batch-manifests-"))
    canonical = tmp / "canonical.json"
    canonical.write_text(json.dumps({"objects": objects, "tasks": ["cages", "crosscheck"],
                                     "options": {"time": args.time}}))
    trivial = tmp / "trivial.json"
    trivial.write_text(json.dumps({"objects": [str(ROOT / "scenes" / "objects" / "convex_polygon.json")] * args.trivial,
                                   "tasks": ["cages"]}))

    results = {"objects": len(objects), "crosscheck_time": args.time, "runs": args.runs, "walls": {}}
    for n in [int(x) for x in args.workers.split(",")]:
        t0 = time.perf_counter()
        with batch.connect(workers=n) as (client, label):
            client.wait_for_workers(n)
            startup = time.perf_counter() - t0
            walls = []
            for r in range(args.runs):
                wall, own, tasks = timed_run(canonical, client, label)
                walls.append(wall)
                print(f"canonical cages+crosscheck, {n} worker(s), run {r + 1}: {wall:.1f} s "
                      f"({tasks} tasks, {own:.1f} s in the tasks)", flush=True)
            results["walls"][n] = {"median": statistics.median(walls), "all": walls, "cluster_start": startup}
            if n == 1 and args.trivial:
                wall, own, tasks = timed_run(trivial, client, label)
                results["overhead_ms"] = 1e3 * (wall - own) / tasks
                results["trivial"] = {"tasks": tasks, "wall": wall, "in_tasks": own}
                print(f"{tasks} trivial tasks on 1 worker: {wall:.2f} s, {own:.2f} s in the tasks: "
                      f"overhead {results['overhead_ms']:.1f} ms per task", flush=True)
        print(f"{n} worker(s): median {results['walls'][n]['median']:.1f} s (cluster start {startup:.1f} s)", flush=True)
    if 1 in results["walls"] and 2 in results["walls"]:
        results["speedup_2_over_1"] = results["walls"][1]["median"] / results["walls"][2]["median"]
        print(f"speedup 2 workers / 1: {results['speedup_2_over_1']:.2f} (target >= 1.7)")
    if "overhead_ms" in results:
        print(f"per-task overhead: {results['overhead_ms']:.1f} ms (target < 50 ms)")
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=2) + "\n")


if __name__ == "__main__":
    main()
