"""Shared fixtures of the Python tests: the source tree, the CLI binary, and
running it for the JSON the bindings must equal."""
import json
import os
import pathlib
import subprocess

import pytest

SOURCE = pathlib.Path(os.environ.get("CAGING_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
OBJECTS = SOURCE / "scenes" / "objects"
BINARY = os.environ.get("CAGING_BINARY", str(SOURCE / "build" / "bin" / "caging"))


def run_cli(*args, check=True):
    """Runs the caging program; returns the CompletedProcess (text)."""
    result = subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True, timeout=600)
    if check and result.returncode != 0:
        raise AssertionError(f"caging {' '.join(map(str, args))} exited {result.returncode}: {result.stderr}")
    return result


def cli_json(tmp_path, *args):
    """The text the CLI writes with --json for these arguments."""
    out = tmp_path / f"cli_{len(list(tmp_path.iterdir()))}.json"
    run_cli(*args, "--json", out)
    return out.read_text()


def without(value, keys):
    """A JSON value without the given keys anywhere (wall-clock numbers)."""
    if isinstance(value, dict):
        return {k: without(v, keys) for k, v in value.items() if k not in keys}
    if isinstance(value, list):
        return [without(v, keys) for v in value]
    return value


def loads_without(text, keys):
    return without(json.loads(text), keys)


@pytest.fixture(scope="session")
def objects():
    return OBJECTS
