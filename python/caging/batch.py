"""Batch runs of the caging toolkit on a Dask distributed cluster.

    python3 -m caging.batch MANIFEST --out DIR [--workers N | --scheduler ADDRESS] [--quiet]

The manifest (JSON) names the objects and the tasks to run on each:

    {"objects": ["maze.json", {"path": "crate.off", "options": {"mode": "squeeze"}}],
     "tasks": ["cages", "crosscheck", "validate", "report"],
     "options": {"time": 0.5, "trials": 20},
     "task_options": {"crosscheck": {"seed": 2}}}

Paths are relative to the manifest's directory. Options are the command-line
options of `caging TASK` by their long name ('-' or '_'); an option in
"options" goes to every task that takes it, one in "task_options" to that task
only; an object's own "options"/"task_options" override the manifest's.

One Dask task per (object, task); "validate" fans out to one task per
solution set of the object's cages (it implies "cages"). Each task's result is
written atomically under DIR (NAME/cages.json, NAME/crosscheck.json,
NAME/validate/cage_ID.json, NAME/report/), by this process, as soon as it
arrives; DIR/summary.json lists every task at the end. A rerun with the same
manifest skips the finished tasks. See the README (section "Batch runs").
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import hashlib
import json
import logging
import os
import re
import shutil
import signal
import sys
import tempfile
import time
import uuid

__all__ = ["ManifestError", "Manifest", "load_manifest", "run_batch", "main", "TASKS", "TASK_FUNCTIONS"]

#: The tasks a manifest may ask for, in the order they are listed per object.
TASKS = ("cages", "crosscheck", "validate", "report")

#: Task name -> name of the function of the `caging` module that runs it. The
#: function is looked up on the worker, in the module the worker imports.
TASK_FUNCTIONS = {"cages": "cages", "crosscheck": "crosscheck", "validate": "validate", "report": "report"}

# ---------------------------------------------------------------------------
# Options: the command-line options of each subcommand, by long name with
# '-' replaced by '_' (apps/caging/*.cpp). Kinds: int, float, str, flag,
# strlist (repeatable), quality (a number, or a string such as "5%"), or a
# tuple of allowed strings.

_CAGE_OPTIONS = {
    "mode": ("squeeze", "stretch", "both"),
    "fingers": "int",
    "dispersion": "str",
    "constraint": "strlist",
    "ghost_fingers": "int",
    "threads": "int",
    "max_subproblems": "float",
    "box": "float",
    "decomposition": ("auto", "cover", "merged", "triangulation"),
    "triangulation": "flag",
    "min_quality": "quality",
    "tolerance": "float",
    "max_vertices": "int",
    "max_cells": "int",
    "repair": "flag",
}
_DISC_FINGER_OPTIONS = {"finger_radius": "float", "arc_segments": "int", "sphere_subdivisions": "int"}
_PHYSICS_OPTIONS = {
    "engine": ("mujoco", "bullet", "both"),
    "seconds": "float",
    "seed": "int",
    "exceed_factor": "float",
    "finger_radius": "float",
    "timestep": "float",
}

#: Task -> {option: kind}.
TASK_OPTIONS = {
    "cages": {**_CAGE_OPTIONS, **_DISC_FINGER_OPTIONS},
    "crosscheck": {
        **_CAGE_OPTIONS,
        **_DISC_FINGER_OPTIONS,
        "eps": "float",
        "time": "float",
        "iterations": "int",
        "seed": "int",
        "perturbed": "int",
        "tightness_runs": "int",
        "planner": "str",
    },
    "validate": {**_CAGE_OPTIONS, **_PHYSICS_OPTIONS, "trials": "int", "margin": "float", "no_control": "flag"},
    "report": {
        **{k: _CAGE_OPTIONS[k] for k in ("mode", "fingers", "dispersion", "constraint", "box", "threads", "repair",
                                         "max_cells", "tolerance", "max_vertices", "min_quality")},
        "sets": "int",
        "figures": "int",
        "iterations": "int",
        "time": "float",
        "trials": "int",
        "seconds": "float",
        "engine": ("mujoco", "bullet", "both"),
        "seed": "int",
        "size": "str",
        "snapshot_size": "str",
        "frames": "int",
        "no_crosscheck": "flag",
        "no_physics": "flag",
    },
}

#: Options the batch sets itself (or cannot honour), with the reason.
_RESERVED_OPTIONS = {
    "json": "the batch writes each task's JSON under --out",
    "out": "the batch chooses each report's directory under --out",
    "cage": "validate runs one task per solution set",
    "timing": "wall-clock seconds would make the results differ from run to run (they go to timing.json)",
    "quiet": "the batch's own --quiet covers it",
    "inner": "give a scene file with \"object\": {\"inner\": ..., \"outer\": ...} instead",
    "outer": "give a scene file with \"object\": {\"inner\": ..., \"outer\": ...} instead",
}

#: Options that decide an object's solution sets. "validate" runs one task per
#: set the "cages" task found, so both must see the same values.
_CAGE_SET_OPTIONS = ("mode", "fingers", "dispersion", "constraint", "ghost_fingers", "box", "decomposition",
                     "triangulation", "min_quality", "tolerance", "max_vertices", "max_cells", "repair")

#: Fields of a task's JSON that hold wall-clock measurements, as paths ('*':
#: every element or member). They are moved to timing.json so that a task's
#: result is the same bytes whatever the machine, its load and the workers.
_WALL_CLOCK_FIELDS = {
    "cages": [("stats", "seconds")],
    "crosscheck": [("cages", "*", "seconds")],
    "validate": [("cages", "*", "within", "engines", "*", "trials_per_second"),
                 ("cages", "*", "exceeded", "engines", "*", "trials_per_second")],
    "report": [],
}

#: Options whose Python keyword differs from the command line's: (task, option)
#: -> (keyword, value as the keyword wants it).
_PYTHON_KEYWORDS = {("validate", "no_control"): ("control", lambda v: not v)}


def python_options(task: str, options: dict) -> dict:
    """A task's options (command-line names) as keyword arguments of caging.TASK()."""
    out = {}
    for k, v in options.items():
        k, convert = _PYTHON_KEYWORDS.get((task, k), (k, None))
        out[k] = convert(v) if convert else v
    return out


_MANIFEST_KEYS = ("objects", "tasks", "options", "task_options")
_OBJECT_KEYS = ("path", "name", "tasks", "options", "task_options")
_NAME_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._+-]*$")
_RESERVED_NAMES = {"summary.json", "timing.json"}
_STATE_DIR = ".batch"
_CAGES_PRIORITY = 1 << 30  # Dask runs higher priorities first  # DIR/.batch/KEY.json: the spec each finished output was computed from


class ManifestError(Exception):
    """A manifest that cannot be run (the message is one line)."""


@dataclasses.dataclass(frozen=True)
class ObjectEntry:
    index: int
    source: str  # as written in the manifest
    path: str  # absolute, normalized: what the tasks get (and what their JSON names)
    sha256: str  # of the file's bytes: a changed file is computed again on a rerun
    name: str  # directory under --out
    tasks: tuple  # requested for this object, in TASKS order
    options: dict
    task_options: dict

    @property
    def run_tasks(self):
        """The tasks run: the requested ones, with "cages" when "validate" needs it."""
        return _with_dependencies(self.tasks)


@dataclasses.dataclass(frozen=True)
class Manifest:
    path: str
    objects: tuple
    tasks: tuple  # requested by default, in TASKS order
    options: dict
    task_options: dict

    def options_for(self, obj: ObjectEntry, task: str) -> dict:
        """Effective options of one task of one object (sorted by name)."""
        accepted = TASK_OPTIONS[task]
        merged = {}
        for layer in (self.options, self.task_options.get(task, {}), obj.options, obj.task_options.get(task, {})):
            merged.update({k: v for k, v in layer.items() if k in accepted})
        return dict(sorted(merged.items()))


def _with_dependencies(tasks):
    wanted = set(tasks) | ({"cages"} if "validate" in tasks else set())
    return tuple(t for t in TASKS if t in wanted)


def _check_tasks(where, tasks):
    if not isinstance(tasks, list) or not tasks or not all(isinstance(t, str) for t in tasks):
        raise ManifestError(f"{where}: 'tasks' must be a non-empty list of task names")
    for t in tasks:
        if t not in TASKS:
            raise ManifestError(f"{where}: tasks: unknown task '{t}' (tasks: {', '.join(TASKS)})")
    if len(set(tasks)) != len(tasks):
        raise ManifestError(f"{where}: tasks: a task is listed twice")
    return tuple(t for t in TASKS if t in tasks)


def _where(path, *parts):
    return path + ": " + "".join(parts)


def _no_duplicate_keys(pairs):
    out = {}
    for k, v in pairs:
        if k in out:
            raise ManifestError(f"duplicate key '{k}'")
        out[k] = v
    return out


def _type_name(v):
    return {bool: "a boolean", int: "an integer", float: "a number", str: "a string", list: "a list",
            dict: "an object", type(None): "null"}.get(type(v), type(v).__name__)


def _check_value(where, name, kind, value):
    """Checks one option value against its kind; returns it normalized."""
    if kind == "flag":
        if not isinstance(value, bool):
            raise ManifestError(f"{where}: option '{name}' is a flag: expected true or false, got {_type_name(value)}")
        return value
    if kind == "int":
        if isinstance(value, bool) or not isinstance(value, int):
            raise ManifestError(f"{where}: option '{name}': expected an integer, got {_type_name(value)}")
        return value
    if kind == "float":
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ManifestError(f"{where}: option '{name}': expected a number, got {_type_name(value)}")
        if value != value or value in (float("inf"), float("-inf")):
            raise ManifestError(f"{where}: option '{name}': expected a finite number")
        return float(value)
    if kind == "str":
        if not isinstance(value, str):
            raise ManifestError(f"{where}: option '{name}': expected a string, got {_type_name(value)}")
        return value
    if kind == "quality":
        if isinstance(value, str):
            return value  # "Q" or "Q%": the module checks it as the CLI does
        return _check_value(where, name, "float", value)
    if kind == "strlist":
        values = [value] if isinstance(value, str) else value
        if not isinstance(values, list) or not all(isinstance(v, str) for v in values):
            raise ManifestError(f"{where}: option '{name}': expected a string or a list of strings")
        return list(values)
    assert isinstance(kind, tuple)
    if not isinstance(value, str) or value not in kind:
        raise ManifestError(f"{where}: option '{name}': expected one of {', '.join(kind)}, got {json.dumps(value)}")
    return value


def _check_options(where, block, tasks, label="options"):
    """Checks an options block used by `tasks`; returns it with '_' names and normalized values."""
    if not isinstance(block, dict):
        raise ManifestError(f"{where}: '{label}' must be an object (option name: value)")
    out = {}
    for raw, value in block.items():
        name = raw.replace("-", "_")
        if name in _RESERVED_OPTIONS:
            raise ManifestError(f"{where}: option '{raw}' is set by caging.batch: {_RESERVED_OPTIONS[name]}")
        kinds = {TASK_OPTIONS[t][name] for t in tasks if name in TASK_OPTIONS[t]}
        if not kinds:
            known = [t for t in TASKS if name in TASK_OPTIONS[t]]
            if known:
                raise ManifestError(f"{where}: option '{raw}' is not used by the tasks {', '.join(tasks)} "
                                    f"(only by {', '.join(known)})")
            raise ManifestError(f"{where}: unknown option '{raw}'")
        if name in out:
            raise ManifestError(f"{where}: option '{name}' given twice")
        for kind in sorted(kinds, key=str):
            out[name] = _check_value(where, name, kind, value)
    return out


def _check_task_options(where, block, tasks):
    if not isinstance(block, dict):
        raise ManifestError(f"{where}: 'task_options' must be an object (task: options)")
    out = {}
    for task, opts in block.items():
        if task not in TASKS:
            raise ManifestError(f"{where}: task_options: unknown task '{task}' (tasks: {', '.join(TASKS)})")
        if task not in tasks:
            raise ManifestError(f"{where}: task_options: '{task}' is not among the tasks run")
        out[task] = _check_options(where, opts, (task,), label=f"task_options.{task}")
    return out


def load_manifest(path: str) -> Manifest:
    """Reads and checks a manifest; raises ManifestError (one line) on anything wrong."""
    try:
        with open(path, "rb") as f:
            text = f.read().decode("utf-8")
    except (OSError, UnicodeDecodeError) as e:
        raise ManifestError(_where(path, f"cannot read the manifest: {e.strerror if isinstance(e, OSError) else e}"))
    try:
        data = json.loads(text, object_pairs_hook=_no_duplicate_keys)
    except json.JSONDecodeError as e:
        raise ManifestError(_where(path, f"line {e.lineno}, column {e.colno}: malformed JSON: {e.msg}"))
    except ManifestError as e:
        raise ManifestError(_where(path, str(e)))
    if not isinstance(data, dict):
        raise ManifestError(_where(path, "expected a JSON object with 'objects' and 'tasks'"))
    for key in data:
        if key not in _MANIFEST_KEYS:
            raise ManifestError(_where(path, f"unknown key '{key}' (expected {', '.join(_MANIFEST_KEYS)})"))
    for key in ("objects", "tasks"):
        if key not in data:
            raise ManifestError(_where(path, f"missing '{key}'"))

    tasks = _check_tasks(path, data["tasks"])
    objects = data["objects"]
    if not isinstance(objects, list) or not objects:
        raise ManifestError(_where(path, "'objects' must be a non-empty list of paths or {\"path\": ...} objects"))
    base = os.path.dirname(os.path.abspath(path))
    raw = []
    for i, entry in enumerate(objects):
        where = f"{path}: objects[{i}]"
        if isinstance(entry, str):
            entry = {"path": entry}
        if not isinstance(entry, dict):
            raise ManifestError(f"{where}: expected a path or an object with 'path'")
        for key in entry:
            if key not in _OBJECT_KEYS:
                raise ManifestError(f"{where}: unknown key '{key}' (expected {', '.join(_OBJECT_KEYS)})")
        source = entry.get("path")
        if not isinstance(source, str) or not source:
            raise ManifestError(f"{where}: 'path' must be a non-empty string")
        full = os.path.normpath(os.path.join(base, source))
        if not os.path.isfile(full):
            raise ManifestError(f"{where}: no such file: {source}" + (f" ({full})" if full != source else ""))
        name = entry.get("name")
        if name is not None and (not isinstance(name, str) or not _NAME_RE.match(name) or name in _RESERVED_NAMES):
            raise ManifestError(f"{where}: 'name' must be a file name of letters, digits, '.', '_', '+' or '-' "
                                f"(not starting with '.'; not summary.json or timing.json)")
        obj_tasks = _check_tasks(where, entry["tasks"]) if "tasks" in entry else tasks
        run = _with_dependencies(obj_tasks)
        obj_options = _check_options(where, entry.get("options", {}), run)
        obj_task_options = _check_task_options(where, entry.get("task_options", {}), run)
        raw.append((i, source, full, name, obj_tasks, obj_options, obj_task_options))
    digests = {}
    for r in raw:
        if r[2] not in digests:
            try:
                with open(r[2], "rb") as f:
                    digests[r[2]] = hashlib.sha256(f.read()).hexdigest()
            except OSError as e:
                raise ManifestError(f"{path}: objects[{r[0]}]: cannot read {r[1]}: {e.strerror}")

    # The manifest's options: each must be used by a task of some object.
    run = _with_dependencies({t for r in raw for t in r[4]})
    options = _check_options(path, data.get("options", {}), run)
    task_options = _check_task_options(path, data.get("task_options", {}), run)

    # Names: explicit ones as given (unique), else the file's stem, then
    # stem-2, stem-3, ... in manifest order for repeated stems.
    explicit = [r[3] for r in raw if r[3] is not None]
    if len(set(explicit)) != len(explicit):
        dup = next(n for n in explicit if explicit.count(n) > 1)
        raise ManifestError(_where(path, f"objects: the name '{dup}' is given twice"))
    taken = set(explicit)
    entries = []
    for i, source, full, name, obj_tasks, obj_options, obj_task_options in raw:
        if name is None:
            stem = os.path.splitext(os.path.basename(full))[0]
            stem = re.sub(r"[^A-Za-z0-9._+-]", "_", stem).lstrip(".") or "object"
            name, n = stem, 1
            while name in taken or name in _RESERVED_NAMES:
                n += 1
                name = f"{stem}-{n}"
            taken.add(name)
        entries.append(ObjectEntry(i, source, full, digests[full], name, obj_tasks, obj_options, obj_task_options))

    manifest = Manifest(os.path.abspath(path), tuple(entries), tasks, options, task_options)
    _check_validate_consistency(manifest, path)
    return manifest


def _check_validate_consistency(m: Manifest, shown: str):
    """validate fans out over the cages task's solution sets: both must compute the same sets."""
    validated = [o for o in m.objects if "validate" in o.tasks]
    generic = ([(shown, m.options)] if validated else []) + [(f"{shown}: objects[{o.index}]", o.options)
                                                              for o in validated]
    for where, block in generic:
        if "finger_radius" in block:
            raise ManifestError(f"{where}: option 'finger_radius' means disc fingers for cages/crosscheck and the "
                                f"physics finger radius for validate: give it in task_options")
    for o in validated:
        cages, validate = m.options_for(o, "cages"), m.options_for(o, "validate")
        where = f"{shown}: objects[{o.index}] ({o.source})"
        for k in _CAGE_SET_OPTIONS:
            if cages.get(k) != validate.get(k):
                raise ManifestError(f"{where}: option '{k}' differs between cages and validate (validate runs one "
                                    f"task per solution set of the cages task)")
        for k in _DISC_FINGER_OPTIONS:
            if k in cages:
                raise ManifestError(f"{where}: cages with '{k}' (disc fingers) and validate (point fingers) would "
                                    f"not have the same solution sets: run validate in another manifest")


# ---------------------------------------------------------------------------
# Tasks and their outputs


@dataclasses.dataclass
class Task:
    obj: ObjectEntry
    task: str
    options: dict
    cage: int | None = None
    status: str = "pending"  # pending, running, done, skipped, failed
    error: str | None = None
    error_kind: str | None = None  # input, error, dependency
    notes: dict = dataclasses.field(default_factory=dict)
    timing: dict = dataclasses.field(default_factory=dict)

    @property
    def key(self):
        return f"{self.obj.name}/{self.task}" + (f"/cage_{self.cage}" if self.cage is not None else "")

    @property
    def output(self):
        """The output relative to the batch directory (a directory for report)."""
        if self.task == "validate":
            return f"{self.obj.name}/validate/cage_{self.cage}.json"
        if self.task == "report":
            return f"{self.obj.name}/report"
        return f"{self.obj.name}/{self.task}.json"

    def spec(self):
        """What the output is computed from; a finished output is reused only for the same spec."""
        s = {"object": self.obj.path, "sha256": self.obj.sha256, "task": self.task, "options": self.options}
        if self.cage is not None:
            s["cage"] = self.cage
        return json.loads(json.dumps(s))

    def order(self):
        return (self.obj.index, TASKS.index(self.task), -1 if self.cage is None else self.cage)


def _write_atomically(path, data: bytes):
    """Writes a file through a temporary file in the same directory and os.replace."""
    directory = os.path.dirname(path)
    os.makedirs(directory, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=directory, prefix="." + os.path.basename(path) + ".", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def _replace_directory(path, files: dict):
    """Writes a directory of files (relative path -> bytes) next to PATH, then swaps it in."""
    parent = os.path.dirname(path)
    os.makedirs(parent, exist_ok=True)
    tmp = tempfile.mkdtemp(dir=parent, prefix="." + os.path.basename(path) + ".", suffix=".tmp")
    try:
        for rel, data in sorted(files.items()):
            target = os.path.join(tmp, rel)
            os.makedirs(os.path.dirname(target), exist_ok=True)
            with open(target, "wb") as f:
                f.write(data)
                f.flush()
                os.fsync(f.fileno())
        old = None
        if os.path.lexists(path):
            old = tempfile.mkdtemp(dir=parent, prefix="." + os.path.basename(path) + ".", suffix=".old")
            os.replace(path, os.path.join(old, "d"))
        os.replace(tmp, path)
        if old:
            shutil.rmtree(old, ignore_errors=True)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def _read_json(path):
    try:
        with open(path, "rb") as f:
            return json.loads(f.read().decode("utf-8"))
    except (OSError, ValueError):
        return None


def _finished(out_dir, task: Task) -> bool:
    """True when the task's output exists, parses and was computed from the same spec."""
    stored = _read_json(os.path.join(out_dir, _STATE_DIR, task.key + ".json"))
    if stored != task.spec():
        return False
    out = os.path.join(out_dir, task.output)
    if task.task == "report":
        return os.path.isdir(out) and _read_json(os.path.join(out, "report.json")) is not None
    return _read_json(out) is not None


def _commit(out_dir, task: Task, payload: dict):
    """Writes a finished task's output, then its spec (so a crash in between only costs a rerun)."""
    final = os.path.join(out_dir, task.output)
    if task.task == "report":
        files = dict(payload["files"])
        files.setdefault("report.json", payload["json"].encode("utf-8"))
        _replace_directory(final, files)
    else:
        _write_atomically(final, payload["json"].encode("utf-8"))
    _write_atomically(os.path.join(out_dir, _STATE_DIR, task.key + ".json"),
                      (json.dumps(task.spec(), indent=2, sort_keys=True) + "\n").encode("utf-8"))


def _task_notes(task: str, data) -> dict:
    """Deterministic facts about a result worth a line in the summary."""
    notes = {}
    if not isinstance(data, dict):
        return notes
    if task == "cages" and isinstance(data.get("solution_sets"), list):
        notes["solution_sets"] = len(data["solution_sets"])
    if task == "crosscheck" and isinstance(data.get("cages"), list):
        fails = sum(1 for c in data["cages"] if isinstance(c, dict) and c.get("consistency") == "fail")
        if fails:
            notes["consistency_failures"] = fails
    return notes


# ---------------------------------------------------------------------------
# What runs on the workers


def _pop_fields(node, path, where, out):
    if not path:
        return
    head, rest = path[0], path[1:]
    if head == "*":
        items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(node, list) else ()
        for k, child in list(items):
            if rest:
                _pop_fields(child, rest, f"{where}/{k}", out)
        return
    if not isinstance(node, dict) or head not in node:
        return
    if rest:
        _pop_fields(node[head], rest, f"{where}/{head}", out)
    else:
        out[f"{where}/{head}"] = node.pop(head)


def split_wall_clock(task: str, text: str):
    """(deterministic JSON text, {json path: wall-clock value}) of a task's JSON.

    Without wall-clock fields the text is returned unchanged (the CLI's bytes);
    otherwise it is written again as the CLI writes it (indent 2, keys in
    their order, UTF-8, a final newline) without them."""
    paths = _WALL_CLOCK_FIELDS.get(task, [])
    if not paths:
        return text, {}
    data = json.loads(text)
    popped = {}
    for p in paths:
        _pop_fields(data, p, "", popped)
    if not popped:
        return text, {}
    return json.dumps(data, indent=2, ensure_ascii=False) + "\n", popped


def _read_tree(root):
    files = {}
    for directory, _, names in os.walk(root):
        for n in names:
            full = os.path.join(directory, n)
            with open(full, "rb") as f:
                files[os.path.relpath(full, root)] = f.read()
    return files


#: The last cages computed for validate tasks on this worker process: the
#: validations of one object's sets arrive together and share its roadmap.
_LAST_CAGES = {}


def _cages_for_validate(caging, object_path, digest, options):
    """caging.cages(object, cage options) for validate(result, cage=ID): the same
    sets and JSON as validate(object, cage=ID, options), the roadmap computed once."""
    cage_options = {k: v for k, v in options.items() if k in _CAGE_OPTIONS}
    key = (object_path, digest, json.dumps(cage_options, sort_keys=True))
    if key not in _LAST_CAGES:
        _LAST_CAGES.clear()  # one roadmap at a time: they can be large
        _LAST_CAGES[key] = caging.cages(object_path, **cage_options)
    return _LAST_CAGES[key], {k: v for k, v in options.items() if k not in _CAGE_OPTIONS}


def forget_cages():
    """Drops the worker's cached roadmap (run on every worker when a batch ends)."""
    _LAST_CAGES.clear()


def execute_task(task: str, object_path: str, options: dict, cage=None, digest=None) -> dict:
    """Runs one task on a worker; never raises for a failing task (the failure is the result).

    Returns {"ok": True, "json": text, "files": {...} (report), "wall_clock": {...}, "seconds": s}
    or {"ok": False, "kind": "input" | "error", "error": message}."""
    start = time.perf_counter()
    try:
        import caging  # the module importable on this worker
    except Exception as e:  # noqa: BLE001 - reported, not raised: the worker has no caging
        return {"ok": False, "kind": "error", "error": f"the worker cannot import caging: {type(e).__name__}: {e}"}
    input_error = getattr(caging, "InputError", ())
    options = python_options(task, options)
    try:
        function = getattr(caging, TASK_FUNCTIONS[task])
        files = None
        if task == "report":
            with tempfile.TemporaryDirectory(prefix="caging-batch-report-") as tmp:
                out = os.path.join(tmp, "report")
                result = function(object_path, out=out, **options)
                text = result.to_json()
                files = _read_tree(out) if os.path.isdir(out) else {}
        elif task == "validate" and cage is not None:
            result, physics = _cages_for_validate(caging, object_path, digest, options)
            text = function(result, cage=cage, **physics).to_json()
        else:
            text = function(object_path, **options).to_json()
        text, wall_clock = split_wall_clock(task, text)
    except input_error as e:
        return {"ok": False, "kind": "input", "error": str(e)}
    except Exception as e:  # noqa: BLE001 - a failing task must not look like a dead worker
        return {"ok": False, "kind": "error", "error": f"{type(e).__name__}: {e}"}
    out = {"ok": True, "json": text, "wall_clock": wall_clock, "seconds": time.perf_counter() - start,
           "worker": _worker_address()}
    if files is not None:
        out["files"] = files
    return out


def _worker_address():
    try:
        from distributed import get_worker

        return get_worker().address
    except Exception:  # noqa: BLE001 - not on a worker (a direct call)
        return None


def probe_worker() -> dict:
    """What a worker imports as caging (run on every worker before the batch starts)."""
    try:
        import caging

        return {"ok": True, "file": getattr(caging, "__file__", None), "version": getattr(caging, "__version__", None),
                "functions": [t for t, f in TASK_FUNCTIONS.items() if callable(getattr(caging, f, None))]}
    except Exception as e:  # noqa: BLE001
        return {"ok": False, "error": f"{type(e).__name__}: {e}"}


class IgnoreInterrupts:
    """Worker plugin of the local cluster (restarted workers get it too): Ctrl-C in the
    terminal reaches the whole process group, and the batch stops its workers itself,
    so they ignore it instead of dying mid-task with tracebacks."""

    name = "caging-batch-ignore-sigint"

    def setup(self, worker=None):
        import threading

        if threading.current_thread() is threading.main_thread():
            signal.signal(signal.SIGINT, signal.SIG_IGN)


# ---------------------------------------------------------------------------
# Progress on stderr


class Progress:
    """A bar on a terminal, one line per finished task otherwise; nothing when quiet."""

    def __init__(self, stream=None, quiet=False):
        self.stream = stream if stream is not None else sys.stderr
        self.quiet = quiet
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.start = time.monotonic()
        self._drawn = False

    def message(self, text):
        if self.quiet:
            return
        self._clear()
        print(f"caging.batch: {text}", file=self.stream, flush=True)

    def update(self, finished, total, skipped, failed, last=None):
        if self.quiet:
            return
        elapsed = time.monotonic() - self.start
        clock = f"{int(elapsed // 60):02d}:{int(elapsed % 60):02d}"
        if self.tty:
            width = 30
            filled = int(width * finished / total) if total else width
            bar = "#" * filled + "-" * (width - filled)
            extra = ", ".join(s for s in (f"{skipped} skipped" if skipped else "", f"{failed} failed" if failed else "")
                              if s)
            line = f"[{bar}] {finished}/{total}" + (f" ({extra})" if extra else "") + f" {clock}"
            if last is not None:
                line += f" {last.key}"
            self.stream.write("\r" + line[:160].ljust(100))
            self.stream.flush()
            self._drawn = True
        elif last is not None and last.status != "skipped":
            what = last.status if last.status != "failed" else f"failed: {last.error}"
            secs = last.timing.get("seconds")
            print(f"caging.batch: [{finished}/{total}] {last.key} {what}" + (f" ({secs:.1f} s)" if secs else ""),
                  file=self.stream, flush=True)

    def _clear(self):
        if self.tty and self._drawn:
            self.stream.write("\n")
            self._drawn = False

    def close(self):
        self._clear()


# ---------------------------------------------------------------------------
# The run


def _exit_code(tasks):
    kinds = {t.error_kind for t in tasks if t.status == "failed"}
    if "input" in kinds:
        return 2
    if kinds or any(t.notes.get("consistency_failures") for t in tasks):
        return 1
    return 0


def _summary(manifest: Manifest, tasks, exit_code, interrupted):
    entries = []
    for t in sorted(tasks, key=Task.order):
        e = {"key": t.key, "object": t.obj.path, "name": t.obj.name, "task": t.task}
        if t.cage is not None:
            e["cage"] = t.cage
        e["status"] = t.status
        e["output"] = t.output
        e["error"] = t.error
        if t.error_kind:
            e["error_kind"] = t.error_kind
        e.update(t.notes)
        entries.append(e)
    counts = {s: sum(1 for t in tasks if t.status == s) for s in ("done", "skipped", "failed", "pending")}
    return {"manifest": manifest.path, "tasks": entries, "counts": {"tasks": len(tasks), **counts},
            "interrupted": interrupted, "exit_code": exit_code}


def run_batch(manifest: Manifest, out_dir: str, client, progress: Progress | None = None, workers_label="") -> int:
    """Runs a checked manifest on a connected distributed.Client; writes DIR; returns the exit code."""
    from distributed import as_completed
    from distributed.scheduler import KilledWorker

    progress = progress or Progress(quiet=True)
    out_dir = os.path.abspath(out_dir)
    os.makedirs(out_dir, exist_ok=True)
    run_id = uuid.uuid4().hex[:12]
    started = time.monotonic()

    tasks, by_future = [], {}
    counter = {"finished": 0, "skipped": 0, "failed": 0, "submitted": 0}
    pending = as_completed()

    def record(t: Task):
        counter["finished"] += 1
        counter["skipped"] += t.status == "skipped"
        counter["failed"] += t.status == "failed"
        progress.update(counter["finished"], len(tasks), counter["skipped"], counter["failed"], t)

    cages_of = {}  # object index -> its cages task
    waiting = {}  # object index -> its crosscheck/report tasks, until its cages are known

    def submit(t: Task, priority):
        future = client.submit(execute_task, t.task, t.obj.path, t.options, t.cage, t.obj.sha256,
                               key=f"{t.task}-{run_id}-{counter['submitted']}", pure=False,
                               priority=priority)
        t.status = "running"
        by_future[future] = t
        pending.add(future)
        counter["submitted"] += 1

    def add(t: Task, announce=True):
        tasks.append(t)
        if t.task == "cages":
            cages_of[t.obj.index] = t
        if _finished(out_dir, t):
            t.status = "skipped"
            if t.task == "cages":
                t.notes = _task_notes("cages", _read_json(os.path.join(out_dir, t.output)))
            if announce:
                record(t)
            return t
        # Order: every cages task first (they are quick, and the rest waits for
        # them); then the cross-checks and reports, those of the objects with
        # the most solution sets (the longest) first; the validations.
        cages = cages_of.get(t.obj.index)
        if t.task == "cages":
            submit(t, _CAGES_PRIORITY)
        elif t.task in ("crosscheck", "report") and cages is not None and cages.status == "running":
            t.status = "waiting"
            waiting.setdefault(t.obj.index, []).append(t)
        elif t.task in ("crosscheck", "report") and cages is not None:
            submit(t, cages.notes.get("solution_sets", 0))
        else:
            submit(t, 0)
        return t

    def after_cages(cages_task: Task):
        for t in waiting.pop(cages_task.obj.index, []):
            submit(t, cages_task.notes.get("solution_sets", 0))
        fan_out(cages_task)

    def fan_out(cages_task: Task):
        """validate: one task per solution set of the object's (finished) cages."""
        obj = cages_task.obj
        if "validate" not in obj.tasks:
            return
        if cages_task.status == "failed":
            t = Task(obj, "validate", manifest.options_for(obj, "validate"))
            t.status, t.error_kind = "failed", "dependency"
            t.error = f"no solution sets to validate: the cages task failed ({cages_task.error})"
            tasks.append(t)
            record(t)
            return
        data = _read_json(os.path.join(out_dir, cages_task.output)) or {}
        ids = sorted(s["id"] for s in data.get("solution_sets", []) if isinstance(s, dict) and "id" in s)
        options = manifest.options_for(obj, "validate")
        for cage in ids:
            add(Task(obj, "validate", options, cage=cage))

    # Every task but the validations is known from the manifest.
    initial = [Task(o, t, manifest.options_for(o, t)) for o in manifest.objects for t in o.run_tasks
               if t != "validate"]
    for t in initial:
        add(t, announce=False)
    skipped = [t for t in initial if t.status == "skipped"]
    validations = " (validations follow the cages)" if any("validate" in o.tasks for o in manifest.objects) else ""
    progress.message(f"{len(initial)} tasks{validations}: {len(skipped)} finished before (skipped), "
                     f"{len(initial) - len(skipped)} to run" + (f" on {workers_label}" if workers_label else ""))
    for t in skipped:
        record(t)
    for t in skipped:
        if t.task == "cages":
            fan_out(t)

    interrupted = False
    try:
        for future in pending:
            t = by_future.pop(future)
            # result() waits when a worker died holding the result before it
            # reached us (the scheduler computes it again), and raises for a task
            # that failed (KilledWorker: its workers died each time it ran).
            try:
                payload = future.result()
            except KilledWorker as exc:
                payload = {"ok": False, "kind": "error",
                           "error": f"the worker died each of the {1 + getattr(exc, 'allowed_failures', 0)} times "
                                    f"it ran this task (a crash, or out of memory)"}
            except Exception as exc:  # noqa: BLE001 - cancelled, lost, or an error outside execute_task
                payload = {"ok": False, "kind": "error", "error": f"{type(exc).__name__}: {exc}".rstrip(": ")}
            future.release()
            if payload["ok"]:
                _commit(out_dir, t, payload)
                t.status = "done"
                t.timing = {"seconds": payload.get("seconds"), "worker": payload.get("worker")}
                if payload.get("wall_clock"):
                    t.timing["wall_clock_fields"] = payload["wall_clock"]
                if t.task in ("cages", "crosscheck"):
                    t.notes = _task_notes(t.task, json.loads(payload["json"]))
            else:
                t.status, t.error_kind, t.error = "failed", payload["kind"], payload["error"]
            record(t)
            if t.task == "cages":
                after_cages(t)
    except KeyboardInterrupt:
        interrupted = True
        client.cancel(list(by_future))
        for t in tasks:
            if t.status in ("running", "waiting"):
                t.status = "pending"
    finally:
        progress.close()
        with contextlib.suppress(Exception):
            client.run(forget_cages)

    code = 130 if interrupted else _exit_code(tasks)
    _write_atomically(os.path.join(out_dir, "summary.json"),
                      (json.dumps(_summary(manifest, tasks, code, interrupted), indent=2) + "\n").encode("utf-8"))
    timing_path = os.path.join(out_dir, "timing.json")
    timing = (_read_json(timing_path) or {}).get("tasks", {})
    timing = timing if isinstance(timing, dict) else {}
    for t in tasks:
        if t.status == "done":
            timing[t.key] = t.timing
    _write_atomically(timing_path, (json.dumps({"last_run": {"seconds": time.monotonic() - started,
                                                             "workers": workers_label,
                                                             "tasks_run": counter["submitted"]},
                                                "tasks": dict(sorted(timing.items()))}, indent=2) + "\n").encode())
    counts = {s: sum(t.status == s for t in tasks) for s in ("done", "skipped", "failed", "pending")}
    failed = [t for t in sorted(tasks, key=Task.order) if t.status == "failed"]
    progress.message(f"{len(tasks)} tasks: {counts['done']} done, {counts['skipped']} skipped, {counts['failed']} failed"
                     + (f", {counts['pending']} not run (interrupted)" if interrupted else "")
                     + f"; {os.path.join(out_dir, 'summary.json')}")
    for t in failed:
        print(f"caging.batch: {t.key}: {t.error}", file=sys.stderr)
    return code


# ---------------------------------------------------------------------------
# Clusters


@contextlib.contextmanager
def connect(scheduler=None, workers=None, retries=3, memory_limit=None):
    """A distributed.Client on the given scheduler, or on a LocalCluster of worker processes.

    Yields (client, label)."""
    import dask
    from distributed import Client, LocalCluster

    if scheduler:
        client = Client(scheduler, timeout="60s")
        try:
            yield client, f"the cluster at {scheduler}"
        finally:
            client.close()
        return
    n = workers or len(os.sched_getaffinity(0))
    # A task whose worker dies is tried again on another, up to `retries` times.
    with dask.config.set({"distributed.scheduler.allowed-failures": retries}):
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, host="127.0.0.1",
                               dashboard_address=None, memory_limit=memory_limit or 0,
                               silence_logs=logging.CRITICAL)
        try:
            client = Client(cluster)
            try:
                client.register_worker_plugin(IgnoreInterrupts())
                yield client, f"{n} local worker{'s' if n != 1 else ''}"
            finally:
                client.close()
        finally:
            cluster.close()


def _parse_args(argv):
    p = argparse.ArgumentParser(
        prog="python3 -m caging.batch",
        description="Run a manifest of caging tasks on a Dask distributed cluster (a LocalCluster by default).")
    p.add_argument("manifest", metavar="MANIFEST", help="JSON: {\"objects\": [...], \"tasks\": [...], \"options\": {...}}")
    p.add_argument("--out", required=True, metavar="DIR", help="output directory (created; a rerun resumes)")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, metavar="N",
                       help="worker processes of the local cluster (default: the CPUs this process may use)")
    where.add_argument("--scheduler", metavar="ADDRESS", help="run on this running cluster (tcp://HOST:8786)")
    p.add_argument("--retries", type=int, default=3, metavar="N",
                   help="local cluster: times a task may lose its worker and run again (default 3)")
    p.add_argument("--memory-limit", metavar="LIMIT",
                   help="local cluster: memory per worker before it is restarted, e.g. 4GB (default: no limit)")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    args = p.parse_args(argv)
    if args.workers is not None and args.workers < 1:
        p.error("--workers: expected at least 1")
    if args.retries < 0:
        p.error("--retries: expected 0 or more")
    return args


def main(argv=None) -> int:
    args = _parse_args(argv)
    try:
        manifest = load_manifest(args.manifest)
    except ManifestError as e:
        print(f"caging.batch: error: {e}", file=sys.stderr)
        return 2
    if os.path.exists(args.out) and not os.path.isdir(args.out):
        print(f"caging.batch: error: --out {args.out}: not a directory", file=sys.stderr)
        return 2
    progress = Progress(quiet=args.quiet)
    # SIGTERM stops the run like Ctrl-C: the summary is written, finished outputs stay.
    signal.signal(signal.SIGTERM, signal.default_int_handler)
    try:
        with connect(args.scheduler, args.workers, args.retries, args.memory_limit) as (client, label):
            probes = client.run(probe_worker)
            bad = {w: p for w, p in probes.items() if not p.get("ok")}
            if bad:
                w, p = sorted(bad.items())[0]
                print(f"caging.batch: error: worker {w} cannot import caging: {p['error']}", file=sys.stderr)
                return 1
            missing = {w: p for w, p in probes.items() if set(TASK_FUNCTIONS) - set(p.get("functions", []))}
            if missing:
                w, p = sorted(missing.items())[0]
                lacking = sorted(set(TASK_FUNCTIONS) - set(p.get("functions", [])))
                print(f"caging.batch: error: worker {w}: caging ({p.get('file')}) has no {', '.join(lacking)}",
                      file=sys.stderr)
                return 1
            if not probes:
                progress.message("no workers yet: the tasks wait for the first one")
            return run_batch(manifest, args.out, client, progress, label)
    except KeyboardInterrupt:
        print("caging.batch: interrupted", file=sys.stderr)
        return 130
    except OSError as e:
        print(f"caging.batch: error: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    # Run the functions from the importable module, not from __main__, so
    # that workers find them as caging.batch.execute_task.
    from caging.batch import main as _main

    sys.exit(_main())
