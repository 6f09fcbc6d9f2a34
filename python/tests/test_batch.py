"""caging.batch: manifests on a Dask LocalCluster of worker processes on 127.0.0.1.

Runs the real `caging` module (PYTHONPATH=<build>/python) on the canonical
objects with small budgets: a 1-worker run, a 2-worker run, a 2-worker run
with one worker process killed (SIGKILL) while it runs a task, and a rerun;
then checks completion, byte-identical results and resume. No timing
assertions (speed: bench/bench_batch.py).
"""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import caging
from caging import batch
from conftest import BINARY, OBJECTS

distributed = pytest.importorskip("distributed")

TIMEOUT = 900  # seconds per batch run: generous for a loaded 2-core machine

# Every canonical object's cages; the OMPL cross-check, the physics and the
# report on small ones (per-object task lists), with small budgets: about 25 s
# of work on one core.
CANONICAL = sorted(p.name for p in OBJECTS.iterdir() if p.suffix in (".json", ".off"))
CROSSCHECKED = {"convex_polygon.json", "convex_polyhedron.off", "hexagon.off", "phone.json", "saw_k3.json", "star.json"}
VALIDATED = {"phone.json", "hexagon.off"}
REPORTED = {"saw_k3.json"}


def canonical_manifest():
    objects = []
    for name in CANONICAL:
        tasks = ["cages"] + [t for t, chosen in (("crosscheck", CROSSCHECKED), ("validate", VALIDATED),
                                                 ("report", REPORTED)) if name in chosen]
        entry = {"path": str(OBJECTS / name), "tasks": tasks}
        if name == "hexagon.off":  # its exceeded control searches OMPL paths for seconds
            entry["task_options"] = {"validate": {"no_control": True}}
        objects.append(entry)
    return {"objects": objects, "tasks": ["cages"], "options": {"time": 0.05, "trials": 2, "seconds": 0.5},
            "task_options": {"validate": {"engine": "mujoco"},
                             # bound by iterations (a time far above them): verdicts that do not depend on the load
                             "crosscheck": {"time": 30, "iterations": 1000},
                             # the report's cross-check bound by iterations, not by the clock: reproducible
                             "report": {"time": 30, "iterations": 2000, "sets": 1, "figures": 1}}}


# Cross-check verdicts within a wall-clock budget (crosscheck's `time`) depend
# on the machine's load: tightness (an escape found just above the critical
# value) is compared only when the batch can give crosscheck an iteration budget.
DETERMINISTIC_CROSSCHECK = "iterations" in batch.TASK_OPTIONS["crosscheck"]
LOAD_DEPENDENT = ("tightness", "tightness_runs", "detail")


def run_batch_cli(*args, timeout=TIMEOUT):
    """python3 -m caging.batch ARGS; returns the CompletedProcess (text)."""
    return subprocess.run([sys.executable, "-m", "caging.batch", *map(str, args)], capture_output=True, text=True,
                          timeout=timeout, env=dict(os.environ))


def result_files(out):
    """Relative path -> bytes of every result under OUT (timing.json and the reports' HTML, which shows
    wall-clock seconds, left out; crosscheck's load-dependent verdicts too, see above)."""
    files = {}
    for path in sorted(Path(out).rglob("*")):
        rel = path.relative_to(out).as_posix()
        if path.is_file() and rel != "timing.json" and not rel.endswith("/report/index.html"):
            files[rel] = path.read_bytes()
            if rel.endswith("/crosscheck.json") and not rel.startswith(".batch/") and not DETERMINISTIC_CROSSCHECK:
                data = json.loads(files[rel])
                for c in data["cages"]:
                    for k in LOAD_DEPENDENT:
                        c.pop(k, None)
                files[rel] = json.dumps(data).encode()
    return files


def summary(out):
    return json.loads((Path(out) / "summary.json").read_text())


@pytest.fixture(scope="module")
def manifest(tmp_path_factory):
    path = tmp_path_factory.mktemp("manifest") / "canonical.json"
    path.write_text(json.dumps(canonical_manifest(), indent=2))
    return path


@pytest.fixture(scope="module")
def one_worker(manifest, tmp_path_factory):
    out = tmp_path_factory.mktemp("one") / "out"
    r = run_batch_cli(manifest, "--out", out, "--workers", 1)
    assert r.returncode == 0, r.stderr
    return out


@pytest.fixture(scope="module")
def two_workers(manifest, tmp_path_factory):
    out = tmp_path_factory.mktemp("two") / "out"
    r = run_batch_cli(manifest, "--out", out, "--workers", 2)
    assert r.returncode == 0, r.stderr
    return out


def test_two_workers_complete_every_task(two_workers):
    s = summary(two_workers)
    statuses = {t["key"]: t["status"] for t in s["tasks"]}
    assert set(statuses.values()) == {"done"}, s
    assert s["exit_code"] == 0 and s["counts"]["failed"] == 0
    names = {t["name"] for t in s["tasks"]}
    assert names == {Path(n).stem for n in CANONICAL}
    # One validation per solution set of the validated objects' cages.
    for name in VALIDATED:
        stem = Path(name).stem
        cages = json.loads((two_workers / stem / "cages.json").read_text())
        ids = sorted(c["id"] for c in cages["solution_sets"])
        assert sorted(t["cage"] for t in s["tasks"] if t["name"] == stem and t["task"] == "validate") == ids
        for i in ids:
            assert json.loads((two_workers / stem / "validate" / f"cage_{i}.json").read_text())["cages"][0]["id"] == i
    for name in REPORTED:
        assert (two_workers / Path(name).stem / "report" / "index.html").is_file()


def test_results_are_the_module_s_json(two_workers):
    # A cages result is the bytes of caging.cages(...).to_json() (= `caging cages --json`).
    text = caging.cages(str(OBJECTS / "star.json")).to_json()
    assert (two_workers / "star" / "cages.json").read_text() == text
    # A validation is caging.validate(object, cage=ID) (= `caging validate --cage ID --json`) without its
    # wall-clock fields, though the batch computes each object's roadmap once per worker.
    text = caging.validate(str(OBJECTS / "phone.json"), cage=3, trials=2, seconds=0.5, engine="mujoco").to_json()
    clean, timing = batch.split_wall_clock("validate", text)
    assert (two_workers / "phone" / "validate" / "cage_3.json").read_text() == clean
    assert timing and all(k.endswith("/trials_per_second") for k in timing)


def test_two_workers_give_the_bytes_of_one(one_worker, two_workers):
    a, b = result_files(one_worker), result_files(two_workers)
    assert sorted(a) == sorted(b)
    assert [k for k in a if a[k] != b[k]] == []


def test_rerun_does_no_work(manifest, two_workers):
    before = {p: p.stat().st_mtime_ns for p in two_workers.rglob("*") if p.is_file() and p.name != "timing.json"
              and p.name != "summary.json"}
    r = run_batch_cli(manifest, "--out", two_workers, "--workers", 2)
    assert r.returncode == 0, r.stderr
    s = summary(two_workers)
    assert s["counts"]["skipped"] == s["counts"]["tasks"] > 0 and s["counts"]["done"] == 0
    assert json.loads((two_workers / "timing.json").read_text())["last_run"]["tasks_run"] == 0
    assert f"{s['counts']['tasks'] - sum(1 for t in s['tasks'] if t['task'] == 'validate')} finished before (skipped)" \
        in r.stderr
    after = {p: p.stat().st_mtime_ns for p in before}
    assert after == before


def test_killed_worker_costs_a_retry_not_the_run(manifest, one_worker, tmp_path):
    """SIGKILL one of 2 worker processes while it runs a task: every task still completes, same bytes."""
    out = tmp_path / "out"
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                  dashboard_address=None, memory_limit=0) as cluster, \
            distributed.Client(cluster) as client:
        pids = client.run(os.getpid)
        proc = subprocess.Popen([sys.executable, "-m", "caging.batch", str(manifest), "--out", str(out), "--scheduler",
                                 cluster.scheduler_address, "--quiet"], stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True)
        try:
            # Mid-run: some result written, and a worker busy with a task.
            victim = None
            deadline = time.monotonic() + TIMEOUT
            while victim is None and proc.poll() is None and time.monotonic() < deadline:
                written = list(out.glob("*/*.json")) if out.exists() else []
                busy = [w for w, keys in client.processing().items() if keys and w in pids]
                if written and busy:
                    victim = busy[0]
                    os.kill(pids[victim], signal.SIGKILL)
                else:
                    time.sleep(0.05)
            assert victim is not None, "the batch ended before a worker could be killed"
            stdout, stderr = proc.communicate(timeout=TIMEOUT)
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
        assert proc.returncode == 0, stderr
        # The scheduler saw the task(s) of the killed worker lose it (and ran them again).
        lost = client.run_on_scheduler(
            lambda dask_scheduler: sum(p.suspicious for p in dask_scheduler.task_prefixes.values()))
        assert lost >= 1
        # The nanny restarted the killed worker: a new process.
        client.wait_for_workers(2, timeout=120)
        assert pids[victim] not in client.run(os.getpid).values()
    s = summary(out)
    assert {t["status"] for t in s["tasks"]} == {"done"}
    a, b = result_files(one_worker), result_files(out)
    assert sorted(a) == sorted(b)
    assert [k for k in a if a[k] != b[k]] == []


def test_bad_object_is_a_failed_task_not_a_crash(tmp_path):
    (tmp_path / "broken.json").write_text('{"dimension": 2, "polygons": [[[0, 0], [1, 0]')
    (tmp_path / "m.json").write_text(json.dumps({"objects": ["broken.json", str(OBJECTS / "convex_polygon.json")],
                                                 "tasks": ["cages"]}))
    r = run_batch_cli(tmp_path / "m.json", "--out", tmp_path / "out", "--workers", 1, "--quiet")
    assert r.returncode == 2, r.stderr
    s = summary(tmp_path / "out")
    status = {t["key"]: t for t in s["tasks"]}
    assert status["convex_polygon/cages"]["status"] == "done"
    failed = status["broken/cages"]
    assert failed["status"] == "failed" and failed["error_kind"] == "input"
    assert "broken.json" in failed["error"] and "\n" not in failed["error"]
    assert not (tmp_path / "out" / "broken" / "cages.json").exists()
    # Repaired, the failed task runs again on a rerun; the finished one is skipped.
    (tmp_path / "broken.json").write_bytes((OBJECTS / "star.json").read_bytes())
    r = run_batch_cli(tmp_path / "m.json", "--out", tmp_path / "out", "--workers", 1, "--quiet")
    assert r.returncode == 0, r.stderr
    assert {t["key"]: t["status"] for t in summary(tmp_path / "out")["tasks"]} == {
        "broken/cages": "done", "convex_polygon/cages": "skipped"}
    assert (tmp_path / "out" / "broken" / "cages.json").read_bytes() == (
        caging.cages(str(tmp_path / "broken.json")).to_json().encode())


BAD_MANIFESTS = [
    ({"objects": ["star.json"], "tasks": ["cages"], "optoins": {}}, "unknown key 'optoins'"),
    ({"objects": ["star.json"], "tasks": ["cages", "simulate"]}, "unknown task 'simulate'"),
    ({"objects": "star.json", "tasks": ["cages"]}, "'objects' must be"),
    ({"objects": ["star.json"], "tasks": ["cages"], "options": {"fingers": "3"}}, "expected an integer"),
    ({"objects": ["star.json"], "tasks": ["cages"], "options": {"trials": 3}}, "option 'trials' is not used"),
    ({"objects": ["star.json"], "tasks": ["cages"], "options": {"colour": 3}}, "unknown option 'colour'"),
    ({"objects": ["star.json"], "tasks": ["cages"], "options": {"json": "x.json"}}, "set by caging.batch"),
    ({"objects": ["missing.json"], "tasks": ["cages"]}, "no such file: missing.json"),
    ({"objects": [{"path": "star.json", "opts": {}}], "tasks": ["cages"]}, "objects[0]: unknown key 'opts'"),
    ({"objects": ["star.json"], "tasks": ["validate"], "task_options": {"cages": {"mode": "squeeze"}}},
     "'mode' differs between cages and validate"),
]


@pytest.mark.parametrize("data,message", BAD_MANIFESTS, ids=[m for _, m in BAD_MANIFESTS])
def test_bad_manifest_exits_2_with_one_line_and_writes_nothing(tmp_path, data, message):
    (tmp_path / "star.json").write_bytes((OBJECTS / "star.json").read_bytes())
    (tmp_path / "m.json").write_text(json.dumps(data))
    r = run_batch_cli(tmp_path / "m.json", "--out", tmp_path / "out", timeout=120)
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0] and lines[0].startswith("caging.batch: error: "), r.stderr
    assert not (tmp_path / "out").exists()


def test_malformed_manifest_json(tmp_path):
    (tmp_path / "m.json").write_text('{"objects": [}')
    r = run_batch_cli(tmp_path / "m.json", "--out", tmp_path / "out", timeout=120)
    assert r.returncode == 2 and "line 1, column 14: malformed JSON" in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1


def test_manifest_paths_names_and_overrides(tmp_path):
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    for d in ("a", "b"):
        (tmp_path / d / "star.json").write_bytes((OBJECTS / "star.json").read_bytes())
    (tmp_path / "m.json").write_text(json.dumps({
        "objects": ["a/star.json", {"path": "b/star.json", "options": {"mode": "squeeze"},
                                    "task_options": {"crosscheck": {"seed": 7}}},
                    {"path": "a/star.json", "name": "star-3", "tasks": ["cages"]}, "b/star.json"],
        "tasks": ["cages", "crosscheck"], "options": {"time": 0.5, "max-subproblems": 1e6, "seed": 2}}))
    m = batch.load_manifest(str(tmp_path / "m.json"))
    assert [o.name for o in m.objects] == ["star", "star-2", "star-3", "star-4"]
    assert [o.path for o in m.objects][:2] == [str(tmp_path / "a" / "star.json"), str(tmp_path / "b" / "star.json")]
    assert m.objects[2].tasks == ("cages",)
    assert m.options_for(m.objects[0], "cages") == {"max_subproblems": 1e6}
    assert m.options_for(m.objects[1], "crosscheck") == {"max_subproblems": 1e6, "mode": "squeeze", "seed": 7,
                                                         "time": 0.5}
    assert m.options_for(m.objects[0], "crosscheck")["seed"] == 2


def test_dense_contour_options_are_routed(tmp_path):
    """--min-quality (a number or "Q%"), --tolerance and --max-vertices reach cages and validate alike."""
    (tmp_path / "star.json").write_bytes((OBJECTS / "star.json").read_bytes())
    (tmp_path / "m.json").write_text(json.dumps({
        "objects": ["star.json", {"path": "star.json", "options": {"min_quality": 0.02}}],
        "tasks": ["cages", "validate"], "options": {"min_quality": "5%", "tolerance": 0.05, "max_vertices": 200}}))
    m = batch.load_manifest(str(tmp_path / "m.json"))
    for task in ("cages", "validate"):
        assert m.options_for(m.objects[0], task) == {"min_quality": "5%", "tolerance": 0.05, "max_vertices": 200}
        assert m.options_for(m.objects[1], task)["min_quality"] == 0.02
    every = json.loads(batch.execute_task("cages", str(OBJECTS / "star.json"), {})["json"])
    r = batch.execute_task("cages", str(OBJECTS / "star.json"), {"min_quality": "30%"})
    assert r["ok"], r["error"]
    kept = json.loads(r["json"])
    assert 0 < kept["quality_filter"]["dropped_sets"] < len(every["solution_sets"])
    assert len(kept["solution_sets"]) + kept["quality_filter"]["dropped_sets"] == len(every["solution_sets"])
    (tmp_path / "bad.json").write_text(json.dumps({"objects": ["star.json"], "tasks": ["cages"], "options": {"min_quality": True}}))
    with pytest.raises(batch.ManifestError, match="min_quality"):
        batch.load_manifest(str(tmp_path / "bad.json"))


def test_option_table_matches_the_cli():
    """Every option the batch routes to a task is one of `caging TASK --help`'s (when the CLI is built)."""
    if not os.access(BINARY, os.X_OK):
        pytest.skip("no caging CLI at " + BINARY + " (set CAGING_BINARY)")
    for task, options in batch.TASK_OPTIONS.items():
        r = subprocess.run([BINARY, task, "--help"], capture_output=True, text=True, timeout=60)
        assert r.returncode == 0, r.stderr
        for name in options:
            assert "--" + name.replace("_", "-") in r.stdout, (task, name)


# A valid value of every option the batch routes (convex_polygon: no cages, so every call is quick).
SAMPLE_VALUES = {
    "mode": "both", "fingers": 2, "dispersion": "distance", "constraint": [], "ghost_fingers": 0, "threads": 1,
    "max_subproblems": 5e7, "box": 4.0, "decomposition": "auto", "triangulation": False, "finger_radius": 0.0,
    "arc_segments": 16, "sphere_subdivisions": 1, "eps": 0.02, "time": 0.05, "seed": 1, "perturbed": 0,
    "tightness_runs": 1, "planner": "RRTConnect", "engine": "mujoco", "seconds": 0.05, "exceed_factor": 1.75,
    "timestep": 0.001, "trials": 1, "margin": 0.05, "no_control": True, "sets": 0, "figures": 0, "iterations": 10,
    "size": "64x48", "snapshot_size": "64x48", "frames": 0, "no_crosscheck": True, "no_physics": True,
    "min_quality": "1%", "tolerance": 0.01, "max_vertices": 1000, "max_cells": 2000, "repair": False,
}


@pytest.mark.parametrize("task", batch.TASKS)
def test_option_table_matches_the_module(task):
    """caging.TASK() takes every option the batch may give it (an unknown keyword is a TypeError)."""
    options = {k: SAMPLE_VALUES[k] for k in batch.TASK_OPTIONS[task]}
    r = batch.execute_task(task, str(OBJECTS / "convex_polygon.json"), options)
    assert r["ok"], r["error"]


def test_wall_clock_fields_are_split_off():
    text = json.dumps({"cages": [{"id": 0, "seconds": 1.25, "tightness": "pass"}], "time_per_run": 0.5},
                      indent=2) + "\n"
    clean, timing = batch.split_wall_clock("crosscheck", text)
    assert json.loads(clean) == {"cages": [{"id": 0, "tightness": "pass"}], "time_per_run": 0.5}
    assert timing == {"/cages/0/seconds": 1.25}
    same = json.dumps({"object": "x", "solution_sets": []}, indent=2) + "\n"
    assert batch.split_wall_clock("cages", same) == (same, {})
