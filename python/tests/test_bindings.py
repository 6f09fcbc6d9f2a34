"""The Python module against the CLI: the same results and JSON, vectorized
queries, numpy input, errors and Ctrl-C."""
import json
import os
import resource
import signal
import subprocess
import sys
import textwrap
import threading

import numpy as np
import pytest

import caging
from conftest import OBJECTS, SOURCE, cli_json, loads_without, run_cli

MAZE = OBJECTS / "maze.json"
STAR = OBJECTS / "star.json"
CRATE = OBJECTS / "crate.off"


# ---------------------------------------------------------------- cages


@pytest.mark.parametrize(
    "obj, args, options",
    [
        (MAZE, [], {}),
        (STAR, ["--mode", "squeeze"], {"mode": "squeeze"}),
        (CRATE, [], {}),
        (STAR, ["--fingers", "3", "--dispersion", "adj2", "--constraint", "maxdist 1 2 3"],
         {"fingers": 3, "dispersion": "adj2", "constraint": ["maxdist 1 2 3"]}),
        (OBJECTS / "convex_polygon.json", ["--fingers", "3", "--constraint", "mindist 1 2 0.5", "--threads", "2"],
         {"fingers": 3, "constraint": "mindist 1 2 0.5", "threads": 2}),
        (STAR, ["--finger-radius", "0.05"], {"finger_radius": 0.05}),
    ],
    ids=["maze", "star-squeeze", "crate-3d", "star-3-fingers", "mindist-2-threads", "disc-fingers"],
)
def test_cages_json_equals_cli(tmp_path, obj, args, options):
    result = caging.cages(str(obj), **options)
    assert result.to_json() == cli_json(tmp_path, "cages", obj, *args)
    assert len(result.solution_sets) == len(json.loads(result.to_json())["solution_sets"])


def test_cages_of_the_maze_are_its_known_sets():
    result = caging.cages(MAZE)  # a pathlib.Path works as well as a str
    modes = [s.mode for s in result.solution_sets]
    assert modes.count("squeeze") > 0 and modes.count("stretch") > 0
    for s in result.solution_sets:
        assert s.representative.shape == (2, 2)
        assert s.quality > 0
        assert len(s.finger_cells) == 2 and all(c.dtype == np.int32 and c.size > 0 for c in s.finger_cells)
        distance = np.linalg.norm(s.representative[0] - s.representative[1])
        assert distance == pytest.approx(s.representative_dispersion, abs=1e-9)
    assert result.stats["workspace_cells"] > 0
    assert result.dimension == 2 and result.fingers == 2 and result.dispersion == "distance"
    # The default object is the embedded maze.
    assert caging.default_object_name() == "maze.json"
    assert [s.critical_value for s in caging.cages().solution_sets] == [s.critical_value for s in result.solution_sets]


def test_progress_reaches_a_python_callback():
    events = []
    caging.set_progress(lambda stage, fraction: events.append((stage, fraction)))
    try:
        with_progress = caging.cages(MAZE)
    finally:
        caging.set_progress(None)
    stages = [s for s, f in events if f == 0.0]
    assert "squeezing roadmap" in stages and "stretching roadmap" in stages
    assert [s for s, f in events if f == 1.0].count("squeezing roadmap") == 1
    assert all(0.0 <= f <= 1.0 for _, f in events)
    events.clear()
    without = caging.cages(MAZE)
    assert events == []
    assert [s.critical_value for s in without.solution_sets] == [s.critical_value for s in with_progress.solution_sets]
    # A failing callback does not stop the computation; its error goes to sys.unraisablehook.
    unraisable = []
    hook, sys.unraisablehook = sys.unraisablehook, unraisable.append
    caging.set_progress(lambda stage, fraction: 1 / 0)
    try:
        assert len(caging.cages(MAZE).solution_sets) == len(without.solution_sets)
    finally:
        caging.set_progress(None)
        sys.unraisablehook = hook
    assert unraisable and all(u.exc_type is ZeroDivisionError for u in unraisable)
    with pytest.raises(TypeError):
        caging.set_progress(5)


def test_numpy_polygon_equals_file():
    polygons = json.loads(MAZE.read_text())["polygons"]
    from_arrays = caging.cages(caging.polygon([np.array(p, dtype=float) for p in polygons]))
    from_file = caging.cages(str(MAZE))
    a, b = json.loads(from_arrays.to_json()), json.loads(from_file.to_json())
    assert a["object"] == "<array>"
    assert a["solution_sets"] == b["solution_sets"]
    assert len(a["solution_sets"]) > 0


def test_polygon_with_a_hole_gives_a_hole_cage():
    outer = np.array([[0, 0], [4, 0], [4, 4], [0, 4]], dtype=float)
    inner = np.array([[1, 1], [3, 1], [3, 3], [1, 3]], dtype=float)
    ring = caging.polygon([outer, inner])
    assert len(ring.polygons) == 1 and len(ring.holes) == 1 and ring.islands == []
    result = caging.cages(ring)
    holes = json.loads(result.to_json())["hole_cages"]
    assert len(holes) == 1 and holes[0]["unbounded"] is True and holes[0]["point"] == [2.0, 2.0]
    answers = json.loads(result.query(np.array([[[2.0, 2.0], [10.0, 10.0]]])).to_json())
    assert answers[0]["squeeze"]["unbounded"] is True and answers[0]["in_holes"][0]["finger"] == 1


def test_hole_cages_and_hole_fingers_as_python_objects():
    outer = np.array([[0, 0], [4, 0], [4, 4], [0, 4]], dtype=float)
    inner = np.array([[1, 1], [3, 1], [3, 3], [1, 3]], dtype=float)
    result = caging.cages(caging.polygon([outer, inner]))
    (hole,) = result.hole_cages
    assert hole.hole == 0 and hole.polygon == 1 and hole.fingers == [1, 2]
    assert hole.point.tolist() == [2.0, 2.0] and hole.clearance == pytest.approx(1.0)
    assert result.void_cages == []
    answers = result.query(np.array([[[2.0, 2.0], [10.0, 10.0]], [[10.0, 10.0], [2.5, 2.0]], [[-1, 2], [5, 2]]]))
    assert answers.hole_finger.tolist() == [1, 2, 0] and answers.void_finger.tolist() == [0, 0, 0]
    assert answers.squeeze_caged.tolist()[:2] == [True, True]
    assert np.isinf(answers.squeeze_critical_value[:2]).all()


def _box_off(lo, hi, base, outward):
    quads = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (2, 3, 7, 6), (0, 4, 7, 3), (1, 2, 6, 5)]
    vertices = [(x, y, z) for z in (lo, hi) for x, y in ((lo, lo), (hi, lo), (hi, hi), (lo, hi))]
    faces = [q if outward else q[::-1] for q in quads]
    return vertices, [[base + i for i in f] for f in faces]


def test_void_cages_of_a_hollow_box(tmp_path):
    outer_v, outer_f = _box_off(-1.0, 1.0, 0, True)
    void_v, void_f = _box_off(-0.5, 0.5, 8, False)  # facing into the void
    lines = ["OFF", "16 12 0"] + ["%g %g %g" % v for v in outer_v + void_v]
    lines += ["4 " + " ".join(map(str, f)) for f in outer_f + void_f]
    path = tmp_path / "hollow.off"
    path.write_text("\n".join(lines) + "\n")
    result = caging.cages(str(path))
    (void,) = result.void_cages
    assert void.void == 0 and void.fingers == [1, 2]
    assert void.point == pytest.approx([0.0, 0.0, 0.0]) and void.clearance == pytest.approx(0.5)
    assert result.hole_cages == []
    assert json.loads(result.to_json())["void_cages"][0]["clearance"] == pytest.approx(0.5)
    answers = result.query(np.array([[[0.0, 0.0, 0.1], [3.0, 0.0, 0.0]], [[3.0, 0.0, 0.0], [-3.0, 0.0, 0.0]]]))
    assert answers.void_finger.tolist() == [1, 0] and answers.hole_finger.tolist() == [0, 0]
    assert answers.squeeze_caged.tolist() == [True, False] and np.isinf(answers.squeeze_critical_value[0])


def test_numpy_mesh_equals_file():
    crate = caging.load(CRATE)
    rebuilt = caging.mesh(crate.vertices, crate.faces, name="crate")
    assert rebuilt.vertex_count == crate.vertex_count
    a = json.loads(caging.cages(rebuilt, mode="squeeze").to_json())
    b = json.loads(caging.cages(CRATE, mode="squeeze").to_json())
    assert a["solution_sets"] == b["solution_sets"] and len(a["solution_sets"]) > 0


def noisy_c_shape():
    """The C shape's outline every 0.04 along its edges, each sample but the corners 0.005-0.01 off the edge."""
    rng = np.random.default_rng(7)
    corners = np.array([[0, 0], [4, 0], [4, 1], [1, 1], [1, 3], [4, 3], [4, 4], [0, 4]], dtype=float)
    ring, sign = [], 1.0
    for k in range(len(corners)):
        a, b = corners[k], corners[(k + 1) % len(corners)]
        normal = np.array([(b - a)[1], -(b - a)[0]]) / np.linalg.norm(b - a)
        steps = int(np.ceil(np.linalg.norm(b - a) / 0.04))
        ring.append(a)
        for i in range(1, steps):
            ring.append(a + (b - a) * i / steps + sign * 0.01 * rng.uniform(0.5, 1.0) * normal)
            sign = -sign
    return caging.polygon(np.array(ring))


def test_tolerance_min_quality_and_max_vertices_as_on_the_cli():
    noisy = noisy_c_shape()
    exact = caging.cages(noisy, max_vertices=0)
    assert len(exact.solution_sets) > 500  # the pockets between the noise
    within = caging.cages(noisy, tolerance=0.05)
    assert len(within.solution_sets) == 1  # the wall's cage; sets of quality below the tolerance dropped
    assert within.solution_sets[0].mode == "squeeze"
    assert abs(within.solution_sets[0].critical_value - np.sqrt(2)) < 2 * 0.06 * np.sqrt(2)
    assert any("--tolerance 0.05" in note for note in within.notes)
    # The same sets as --min-quality given as a number or as text.
    kept = caging.cages(noisy, tolerance=0.05, min_quality=0.0)
    assert len(kept.solution_sets) > 1
    assert len(caging.cages(noisy, tolerance=0.05, min_quality="0.05").solution_sets) == 1
    with pytest.raises(caging.InputError, match="--tolerance"):
        caging.cages(noisy, tolerance=-1.0)


def test_repair_and_max_cells_as_on_the_cli(tmp_path):
    """A mesh refused as it is (a duplicated face) is caged between scan bounds, with the note, as the CLI does."""
    broken = SOURCE / "tests" / "data" / "meshes" / "duplicate_face.off"
    result = caging.cages(str(broken), repair=True, max_cells=400)
    assert result.to_json() == cli_json(tmp_path, "cages", broken, "--repair", "--max-cells", "400")
    assert any("caged between" in note for note in result.notes)
    with pytest.raises(caging.InputError, match="--max-cells"):
        caging.cages(str(broken), repair=True, max_cells=0)
    with pytest.raises(TypeError, match="cannot change a CageResult"):
        caging.crosscheck(result, repair=True) if hasattr(caging, "crosscheck") else caging.validate(result, repair=True)


def test_mujoco_body_equals_cli(tmp_path):
    """A MuJoCo model's body is caged from Python as `caging cages MODEL --body NAME` does."""
    model = tmp_path / "cup.xml"
    model.write_text(
        "<mujoco><worldbody><body name='u'><geom type='box' size='1 1 0.1'/>"
        "<geom type='box' size='0.1 1 0.6' pos='-0.9 0 0.7'/><geom type='box' size='0.1 1 0.6' pos='0.9 0 0.7'/>"
        "<geom type='box' size='0.8 0.1 0.6' pos='0 -0.9 0.7'/><geom type='box' size='0.8 0.1 0.6' pos='0 0.9 0.7'/>"
        "</body></worldbody></mujoco>")
    result = caging.cages(str(model), body="u")
    assert result.to_json() == cli_json(tmp_path, "cages", model, "--body", "u")
    assert [round(s["critical_value"], 9) for s in json.loads(result.to_json())["solution_sets"]] == [round(0.2 * 2 ** 0.5, 9)]
    with pytest.raises(caging.InputError, match="no body named 'nope'"):
        caging.cages(str(model), body="nope")
    with pytest.raises(caging.InputError, match="--body: only with a MuJoCo model"):
        caging.cages(str(OBJECTS / "star.json"), body="u")


def test_shape_bounds_from_objects_equal_files(tmp_path):
    scene = json.loads((OBJECTS.parent / "partial_observation.json").read_text())
    paths = {k: (OBJECTS.parent / v) for k, v in scene["object"].items()}
    by_paths = caging.cages(inner=str(paths["inner"]), outer=str(paths["outer"]))
    by_objects = caging.cages(caging.bounds(caging.load(paths["inner"]), caging.load(paths["outer"])))
    expected = cli_json(tmp_path, "cages", "--inner", paths["inner"], "--outer", paths["outer"])
    assert by_paths.to_json() == expected
    assert json.loads(by_objects.to_json())["solution_sets"] == json.loads(expected)["solution_sets"]
    assert len(json.loads(expected)["solution_sets"]) > 0


def test_table_equals_cli_stdout():
    result = caging.cages(str(STAR))
    printed = run_cli("cages", STAR).stdout
    # The table's timing (ms) differs run to run; every other line is the CLI's.
    strip = lambda text: [l for l in text.splitlines() if " ms" not in l]
    assert strip(result.table()) == strip(printed)


# ---------------------------------------------------------------- queries


def random_placements(result, n, seed=3):
    rng = np.random.default_rng(seed)
    reps = np.array([s.representative for s in result.solution_sets])
    picks = reps[rng.integers(0, len(reps), n)]
    return picks + rng.normal(0.0, 0.02, picks.shape)


def free_placements(result, n):
    """Placements with no finger inside the object (queries refuse those)."""
    out = []
    candidates = random_placements(result, 50 * n)
    for p in candidates:
        try:
            result.query(p)
        except caging.InputError:
            continue
        out.append(p)
        if len(out) == n:
            break
    return np.array(out)


def test_vectorized_query_equals_one_at_a_time_and_cli(tmp_path):
    result = caging.cages(str(MAZE))
    placements = free_placements(result, 60)
    assert len(placements) == 60
    answers = result.query(placements)
    assert len(answers) == 60
    assert answers.squeeze_caged.dtype == np.bool_ and answers.squeeze_caged.shape == (60,)
    assert answers.squeeze_caged.sum() > 0  # near representatives: many are caged
    for k, p in enumerate(placements):
        one = result.query(p)
        assert one.squeeze_caged[0] == answers.squeeze_caged[k]
        assert one.stretch_caged[0] == answers.stretch_caged[k]
        assert one.squeeze_solution_set[0] == answers.squeeze_solution_set[k]
        np.testing.assert_array_equal(one.squeeze_critical_value, answers.squeeze_critical_value[k : k + 1])
    assert np.all(np.isnan(answers.squeeze_critical_value[~answers.squeeze_caged]))
    assert np.all(answers.squeeze_solution_set[~answers.squeeze_caged] == -1)
    # Two threads of our own and two Python threads on the one roadmap give the same.
    np.testing.assert_array_equal(result.query(placements, threads=2).squeeze_solution_set, answers.squeeze_solution_set)
    outputs = [None, None]

    def worker(i):
        outputs[i] = result.query(placements).to_json()

    threads = [threading.Thread(target=worker, args=(i,)) for i in range(2)]
    [t.start() for t in threads]
    [t.join() for t in threads]
    assert outputs[0] == outputs[1] == answers.to_json()
    # The CLI's --placements JSON, byte for byte.
    path = tmp_path / "placements.json"
    path.write_text(json.dumps(placements.tolist()))
    assert answers.to_json() == cli_json(tmp_path, "query", MAZE, "--placements", path)


def test_placements_inside_the_object():
    result = caging.cages(str(MAZE))
    inside = np.array([[[6.0, 4.6], [4.6, 4.4]], [[0.05, 0.05], [4.6, 4.4]]])  # maze.json: (0, 0) is on the wall
    if result.query(inside[1], invalid="skip").valid[0]:
        pytest.skip("the probe point is not inside the maze's wall")
    with pytest.raises(caging.InputError, match="placement 1: finger 1 is inside the object"):
        result.query(inside)
    answers = result.query(inside, invalid="skip")
    assert answers.valid.tolist() == [True, False]
    assert answers.squeeze_caged.tolist() == [True, False]
    assert np.isnan(answers.dispersion[1]) and answers.squeeze_solution_set[1] == -1
    assert "inside the object" in answers.errors[1] and answers.errors[0] == ""


def test_query_of_a_known_cage():
    # README: the maze placement 6,4.6,4.6,4.4 is squeeze-caged with critical value 6.49.
    answers = caging.query(str(MAZE), np.array([[[6.0, 4.6], [4.6, 4.4]]]))
    assert answers.squeeze_caged[0]
    assert answers.squeeze_critical_value[0] == pytest.approx(6.49, abs=0.005)


def test_query_memory_does_not_grow():
    result = caging.cages(str(MAZE))
    placements = free_placements(result, 10)
    for _ in range(500):  # warm up the allocator
        result.query(placements[0])
    before = rss_kb()
    for k in range(10_000):
        result.query(placements[k % len(placements)])
    assert rss_kb() - before < 8_000  # kB; a leak of even 1 kB per query would show


def rss_kb():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") // 1024


# ---------------------------------------------------------------- bad input


def test_bad_arrays_raise_input_error():
    result = caging.cages(str(MAZE))
    with pytest.raises(caging.InputError, match=r"expected an array of shape \(N, 2, 2\)"):
        result.query(np.zeros((4, 3, 2)))
    bad = np.zeros((2, 2, 2))
    bad[1, 0, 1] = np.nan
    with pytest.raises(caging.InputError, match="placement 1, finger 1: coordinate 2 is not finite"):
        result.query(bad)
    with pytest.raises(caging.InputError, match="expected an array of shape"):
        caging.polygon(np.zeros((4, 3)))
    with pytest.raises(caging.InputError, match="not finite"):
        caging.polygon(np.array([[0, 0], [1, np.inf], [0, 1]]))
    with pytest.raises(caging.InputError, match="vertex index 7 out of range"):
        caging.mesh(np.eye(3), np.array([[0, 1, 7]]))
    with pytest.raises(caging.InputError, match="faces: expected an integer array"):
        caging.mesh(np.eye(3), np.array([[0.0, 1.0, 2.7]]))
    with pytest.raises(caging.InputError, match="expected an array of numbers"):
        caging.polygon(np.array([["0", "0"], ["1", "0"], ["0", "1"]]))
    answers = result.query(np.array([[[6.0, 4.6], [4.6, 4.4]]]))
    with pytest.raises(ValueError):
        answers.placements[0, 0, 0] = 1.0  # read-only: the answers are of these placements
    assert issubclass(caging.InputError, ValueError)


def test_self_intersecting_polygon_has_the_file_message(tmp_path):
    bowtie = [[0, 0], [2, 2], [2, 0], [0, 2]]
    path = tmp_path / "bowtie.json"
    path.write_text(json.dumps({"dimension": 2, "polygons": [bowtie]}))
    cli = run_cli("cages", path, check=False)
    assert cli.returncode == 2
    cli_message = cli.stderr.strip().removeprefix("caging: ")
    with pytest.raises(caging.InputError) as info:
        caging.polygon(np.array(bowtie, dtype=float), name=str(path))
    assert str(info.value) == cli_message
    with pytest.raises(caging.InputError) as info:
        caging.cages(str(path))
    assert str(info.value) == cli_message


def test_bad_options():
    with pytest.raises(TypeError, match="unexpected keyword argument 'fingerz'"):
        caging.cages(str(MAZE), fingerz=3)
    with pytest.raises(caging.InputError, match="--fingers: expected 2 to 8 fingers, got 9"):
        caging.cages(str(MAZE), fingers=9)
    with pytest.raises(caging.InputError, match="--mode"):
        caging.cages(str(MAZE), mode="pinch")
    with pytest.raises(caging.InputError, match="no-such-file"):
        caging.cages("no-such-file.json")
    with pytest.raises(TypeError):
        caging.cages(42)


def test_ctrl_c_interrupts_within_seconds():
    # Five fingers around the octahedron on the merged partition: minutes of work.
    script = textwrap.dedent(
        f"""
        import os, signal, threading, time, caging
        def later():
            time.sleep(1.0)
            global sent
            sent = time.monotonic()
            os.kill(os.getpid(), signal.SIGINT)
        threading.Thread(target=later, daemon=True).start()
        try:
            caging.cages({str(OBJECTS / 'convex_polyhedron.off')!r}, fingers=5, decomposition="merged")
            print("finished")
        except KeyboardInterrupt:
            print("interrupted %.3f" % (time.monotonic() - sent))
        # Python's handler is back, the request is forgotten: the next call completes.
        assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
        print(len(caging.cages({str(STAR)!r})))
        """
    )
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120,
                         env=os.environ).stdout.split()
    assert out[0] == "interrupted", out
    assert float(out[1]) < 3.0  # the computation polls every subproblem; 3 s leaves room for a loaded machine
    assert out[2] == "14"  # the star's sets


# ---------------------------------------------------------------- checks


CLOCK_KEYS = {"seconds", "trials_per_second"}


@pytest.mark.skipif(not hasattr(caging, "check"), reason="planners not built")
def test_check_equals_cli(tmp_path):
    placement = np.array([[6.0, 4.6], [4.6, 4.4]])
    report = caging.check(str(MAZE), placement, 7.0, seed=1, iterations=20000, time=60)
    expected = cli_json(tmp_path, "check", MAZE, "--placement", "6,4.6,4.6,4.4", "--level", "7", "--seed", "1",
                        "--iterations", "20000", "--time", "60")
    assert loads_without(report.to_json(), CLOCK_KEYS) == loads_without(expected, CLOCK_KEYS)
    assert report.result == "escaped"  # above the critical value 6.49 the fingers get out
    assert len(report.path) > 1
    with pytest.raises(caging.InputError, match="1 fingers given, expected 2"):
        caging.check(str(MAZE), placement[:1], 7.0)
    with pytest.raises(TypeError):
        caging.check(caging.cages(str(MAZE)), placement, 7.0)


@pytest.mark.skipif(not hasattr(caging, "crosscheck"), reason="planners not built")
def test_crosscheck_equals_cli(tmp_path):
    result = caging.cages(str(STAR), mode="squeeze")
    # An iteration budget (with a time far above it) makes the verdicts independent of the load.
    report = caging.crosscheck(result, time=60, iterations=3000, seed=1)
    expected = cli_json(tmp_path, "crosscheck", STAR, "--mode", "squeeze", "--time", "60", "--iterations", "3000",
                        "--seed", "1")
    assert loads_without(report.to_json(), CLOCK_KEYS) == loads_without(expected, CLOCK_KEYS)
    assert report.iterations_per_run == 3000
    assert len(report.cages) == len(result.solution_sets) > 0
    assert sum(c["tightness"] == "pass" for c in report.cages) > 0
    assert all(c["consistency"] != "fail" for c in report.cages)


@pytest.mark.skipif(not hasattr(caging, "validate"), reason="validation not built")
def test_validate_equals_cli(tmp_path):
    report = caging.validate(str(STAR), cage=0, trials=2, seconds=0.5, engine="mujoco")
    expected = cli_json(tmp_path, "validate", STAR, "--cage", "0", "--trials", "2", "--seconds", "0.5",
                        "--engine", "mujoco")
    assert loads_without(report.to_json(), CLOCK_KEYS) == loads_without(expected, CLOCK_KEYS)
    assert report.summary["cages_run"] == 1
    assert report.summary["escapes_within_tolerance"] == 0


@pytest.mark.skipif(not hasattr(caging, "simulate"), reason="validation not built")
def test_simulate_and_mjcf(tmp_path):
    result = caging.cages(str(STAR))
    report = caging.simulate(result, cage=0, trials=2, seconds=0.5, engine="bullet")
    expected = cli_json(tmp_path, "simulate", STAR, "--cage", "0", "--trials", "2", "--seconds", "0.5",
                        "--engine", "bullet")
    assert loads_without(report.to_json(), CLOCK_KEYS) == loads_without(expected, CLOCK_KEYS)
    assert report.escapes == 0 and report.trials == 2
    text = caging.mjcf(result, cage=0)
    saved = tmp_path / "scene.xml"
    run_cli("simulate", STAR, "--cage", "0", "--trials", "1", "--seconds", "0.05", "--engine", "mujoco",
            "--save-mjcf", saved)
    assert text == saved.read_text()
    assert text.lstrip().startswith("<mujoco")
    try:
        import mujoco  # MuJoCo's own Python package, when installed
    except ImportError:
        return
    mujoco.MjModel.from_xml_string(text)


@pytest.mark.skipif(not hasattr(caging, "report"), reason="reports not built")
def test_report_equals_cli(tmp_path):
    options = ["--no-crosscheck", "--no-physics", "--figures", "1", "--size", "160x120", "--quiet"]
    run_cli("report", STAR, "--out", tmp_path / "cli", *options)
    report = caging.report(str(STAR), out=str(tmp_path / "py"), no_crosscheck=True, no_physics=True, figures=1,
                           size="160x120")
    assert report.to_json() == (tmp_path / "cli" / "report.json").read_text()
    assert (tmp_path / "py" / "index.html").exists()
    assert "1 objects, 14 solution sets" in str(report)
    with pytest.raises(caging.InputError, match="--frames"):
        caging.report(str(STAR), out=str(tmp_path / "bad"), frames=1)


# The slot box of tests/apps/test_cli_robust.cpp: two fingers 2.8 apart in a
# 3 x 1 cavity under a slot 0.5 wide get out only when each moves
# (2.8 - sqrt(4.0625)) / 2 = 0.3922 towards the other (p = inf).
SLOT_BOX = np.array([[-2, -1], [2, -1], [2, 1], [0.25, 1], [0.25, 0.5], [1.5, 0.5], [1.5, -0.5], [-1.5, -0.5],
                     [-1.5, 0.5], [-0.25, 0.5], [-0.25, 1], [-2, 1]], dtype=float)


def test_report_with_a_formation_equals_cli(tmp_path):
    """report(formation=..., combined=True) writes the robust and combined sets as `caging report --formation`."""
    path = tmp_path / "slot_box.json"
    path.write_text(json.dumps({"dimension": 2, "polygons": [SLOT_BOX.tolist()]}))
    options = ["--no-crosscheck", "--no-physics", "--figures", "1", "--size", "160x120", "--quiet"]
    run_cli("report", path, "--out", tmp_path / "cli", "--formation", "-1.4,0,1.4,0", "--p", "inf", "--combined",
            "--lambda", "0.5", *options)
    report = caging.report(str(path), out=str(tmp_path / "py"), formation=[(-1.4, 0.0), (1.4, 0.0)], p="inf",
                           combined=True, lambda_=0.5, no_crosscheck=True, no_physics=True, figures=1, size="160x120")
    assert report.to_json() == (tmp_path / "cli" / "report.json").read_text()
    data = json.loads(report.to_json())["objects"][0]
    assert len(data["robust"]["solution_sets"]) == 2
    assert 0.3653 <= data["robust"]["solution_sets"][0]["tolerance"] <= 0.3923
    assert "combined" in data
    with pytest.raises(caging.InputError, match="--combined: give formation"):
        caging.report(str(path), out=str(tmp_path / "bad"), combined=True)


def test_robust_equals_cli_and_rates_the_grasp(tmp_path):
    path = tmp_path / "slot_box.json"
    path.write_text(json.dumps({"dimension": 2, "polygons": [SLOT_BOX.tolist()]}))
    formation = np.array([[-1.4, 0.0], [1.4, 0.0]])
    r = caging.robust(str(path), formation, p="inf", m=16, M=64)
    assert r.kind == "robust"
    assert r.to_json() == cli_json(tmp_path, "robust", path, "--formation", "-1.4,0,1.4,0", "--p", "inf")
    q = r.query
    assert q["caged"]
    # Certified never above the truth, within the chord gap of m = 16 below it.
    assert (2.8 * np.cos(np.pi / 16) - np.sqrt(4.0625)) / 2 <= q["tolerance"] <= (2.8 - np.sqrt(4.0625)) / 2
    assert len(r.solution_sets) == 2
    # The same object from an array, p as a number, another grasp: not caged above the slot.
    obj = caging.polygon(SLOT_BOX)
    above = caging.robust(obj, formation, p=2, m=8, M=16, placement=[[-1.4, 3.0], [1.4, 3.0]])
    assert not above.query["caged"]
    with pytest.raises(caging.InputError, match="finger 2 is inside the object"):
        caging.robust(obj, [[-1.4, 0.0], [1.8, 0.0]])
    with pytest.raises(caging.InputError, match="is not 1, 2 or inf"):
        caging.robust(obj, formation, p=3)
    with pytest.raises(TypeError, match="unexpected keyword argument 'q'"):
        caging.robust(obj, formation, q=1)
    if hasattr(caging, "crosscheck"):
        checked = caging.robust(obj, formation, p=2, m=16, crosscheck=True, time=0.3)
        verdicts = checked.crosscheck["cages"]
        assert len(verdicts) == 2 and all(v["consistency"] == "pass" for v in verdicts)


def closed_slot_prism_off():
    """The slot box extruded along z over [-1, 1] with solid caps to +-1.5:
    grid cells (x, y, z breakpoints below), faces between solid and empty."""
    xs, ys, zs = [-2, -1.5, -0.25, 0.25, 1.5, 2], [-1, -0.5, 0.5, 1], [-1.5, -1, 1, 1.5]

    def solid(c):
        i, j, k = c
        if not (0 <= i < 5 and 0 <= j < 3 and 0 <= k < 3):
            return False
        return k != 1 or not ((j == 1 and 1 <= i <= 3) or (j == 2 and i == 2))

    grids, index, faces = (xs, ys, zs), {}, []

    def vertex(g):
        return index.setdefault(tuple(g), len(index))

    for cell in [(i, j, k) for i in range(5) for j in range(3) for k in range(3)]:
        if not solid(cell):
            continue
        for d in range(3):
            for side in (0, 1):
                nxt = list(cell)
                nxt[d] += 1 if side else -1
                if solid(nxt):
                    continue
                a, b = (d + 1) % 3, (d + 2) % 3
                quad = []
                for ca, cb in ((0, 0), (1, 0), (1, 1), (0, 1)):
                    g = list(cell)
                    g[d] += side
                    g[a] += ca
                    g[b] += cb
                    quad.append(vertex(g))
                if side == 0:
                    quad[1], quad[3] = quad[3], quad[1]
                faces += [(quad[0], quad[1], quad[2]), (quad[0], quad[2], quad[3])]
    points = sorted(index, key=index.get)
    lines = ["OFF", f"{len(points)} {len(faces)} 0"]
    lines += [" ".join(repr(float(grids[d][g[d]])) for d in range(3)) for g in points]
    lines += [f"3 {a} {b} {c}" for a, b, c in faces]
    return "\n".join(lines) + "\n"


def test_robust_3d_about_an_axis_equals_cli(tmp_path):
    path = tmp_path / "closed_slot_prism.off"
    path.write_text(closed_slot_prism_off())
    formation = np.array([[-1.4, 0.0, 0.0], [1.4, 0.0, 0.0]])
    r = caging.robust(str(path), formation, p="inf", m=8, M=16, axis="z")
    assert r.to_json() == cli_json(tmp_path, "robust", path, "--formation", "-1.4,0,0,1.4,0,0", "--p", "inf",
                                   "--m", "8", "--M", "16")
    assert r.query["caged"]
    # The 2D slot box's tolerance: within the chord gap of m = 8 below the truth.
    assert (2.8 * np.cos(np.pi / 8) - np.sqrt(4.0625)) / 2 <= r.query["tolerance"] <= (2.8 - np.sqrt(4.0625)) / 2
    assert json.loads(r.to_json())["axis"] == [0.0, 0.0, 1.0]
    assert caging.robust(str(path), formation, p="inf", m=8, M=16, axis=[0, 0, 3]).to_json() == r.to_json()
    with pytest.raises(caging.InputError, match="the zero vector is no axis"):
        caging.robust(str(path), formation, axis="0,0,0")
    with pytest.raises(caging.InputError, match="finger 2 is inside the object"):
        caging.robust(str(path), [[-1.4, 0.0, 0.0], [1.8, 0.0, 0.0]])
    if hasattr(caging, "validate"):
        # The physics with the object hinged about the axis: no escape within, none invalid.
        checked = caging.robust(str(path), formation, p=2, m=8, M=16, validate=True, trials=1)
        summary = checked.validation["summary"]
        assert (summary["cages_run"], summary["escapes_within_tolerance"], summary["invalid_trials"]) == (2, 0, 0)
        assert checked.validation["cages"][0]["within"]["setup"]["turning_axis"] == [0.0, 0.0, 1.0]


def test_combined_equals_cli(tmp_path):
    c_shape = tmp_path / "c_shape.json"
    c_shape.write_text(json.dumps({"dimension": 2, "polygons": [[[0, 0], [4, 0], [4, 1], [1, 1], [1, 3], [4, 3], [4, 4],
                                                                 [0, 4]]]}))
    r = caging.combined(str(c_shape), formation=[[-0.1, 2.0], [1.1, 2.0]], lower=0.0)
    assert r.kind == "combined"
    assert r.to_json() == cli_json(tmp_path, "combined", c_shape, "--formation", "-0.1,2,1.1,2", "--lower", "0")
    # Two fingers 1.2 apart around the bar get out at distance sqrt 2: lambda (2 / 1.44 - 1), lambda = 0.5.
    assert [s["critical_value"] for s in r.solution_sets] == pytest.approx([0.5 * (2 / 1.44 - 1)], abs=1e-9)
    squeezing = caging.combined(str(MAZE), dispersion="adj2", fingers=2, lower=-np.inf)
    assert len(squeezing.solution_sets) > 0
    with pytest.raises(caging.InputError, match="formation or dispersion"):
        caging.combined(str(c_shape))
    with pytest.raises(caging.InputError, match="lambda"):
        caging.combined(str(c_shape), formation=[[-0.1, 2.0], [1.1, 2.0]], lambda_=1.5)
    blended = caging.combined(str(c_shape), formation=[[-0.1, 2.0], [1.1, 2.0]], lambda_=0.25)
    assert blended.solution_sets[0]["critical_value"] == pytest.approx(0.25 * (2 / 1.44 - 1), abs=1e-9)
    if hasattr(caging, "crosscheck"):
        checked = caging.combined(str(c_shape), formation=[[-0.1, 2.0], [1.1, 2.0]], crosscheck=True, time=0.2)
        assert [v["consistency"] for v in checked.crosscheck["cages"]] == ["pass"]


def test_robust_and_combined_read_scenes_as_the_cli(tmp_path):
    (tmp_path / "slot_box.json").write_text(json.dumps({"dimension": 2, "polygons": [SLOT_BOX.tolist()]}))
    scene = tmp_path / "slot_scene.json"
    scene.write_text(json.dumps({"object": "slot_box.json", "formation": [[-1.4, 0], [1.4, 0]],
                                 "robust": {"p": "inf", "m": 16, "M": 64}}))
    r = caging.robust(str(scene))
    assert r.to_json() == cli_json(tmp_path, "robust", scene)
    assert json.loads(r.to_json())["p"] == "inf" and r.query["tolerance"] >= 0.3653 and len(r.solution_sets) == 2
    # The same as the object with the settings as arguments, but for the object's name.
    same = json.loads(caging.robust(str(tmp_path / "slot_box.json"), [[-1.4, 0], [1.4, 0]], p="inf", m=16,
                                    M=64).to_json())
    same["object"] = str(scene)
    assert json.loads(r.to_json()) == same
    # Arguments override the scene.
    overridden = json.loads(caging.robust(str(scene), p=2, m=8).to_json())
    assert (overridden["p"], overridden["m"], overridden["M"]) == ("2", 8, 64)
    bad = tmp_path / "bad_scene.json"
    for keys, message in [('"robust": {"m": 2}', "key 'robust.m': 2 is below 3"),
                          ('"formation": [[-1.4, 0], [1.8, 0]]', "key 'formation': finger 2 is inside the object"),
                          ('"constraints": [{"type": "maxdist", "fingers": [1, 2], "value": 3}]',
                           "robust caging takes no finger constraints")]:
        bad.write_text('{"object": "slot_box.json", ' + (keys if "formation" in keys else
                                                          '"formation": [[-1.4, 0], [1.4, 0]], ' + keys) + "}")
        with pytest.raises(caging.InputError, match=message):
            caging.robust(str(bad))
    bad.write_text('{"object": "slot_box.json"}')
    with pytest.raises(caging.InputError, match="give formation"):
        caging.robust(str(bad))
    (tmp_path / "c_shape.json").write_text(json.dumps(
        {"dimension": 2, "polygons": [[[0, 0], [4, 0], [4, 1], [1, 1], [1, 3], [4, 3], [4, 4], [0, 4]]]}))
    c_scene = tmp_path / "c_scene.json"
    c_scene.write_text(json.dumps({"object": "c_shape.json", "formation": [[-0.1, 2.0], [1.1, 2.0]],
                                   "combined": {"lambda": 0.25, "lower": 0}}))
    c = caging.combined(str(c_scene))
    assert c.to_json() == cli_json(tmp_path, "combined", c_scene)
    assert c.solution_sets[0]["critical_value"] == pytest.approx(0.25 * (2 / 1.44 - 1), abs=1e-9)
    half = caging.combined(str(c_scene), lambda_=0.5)
    assert half.solution_sets[0]["critical_value"] == pytest.approx(0.5 * (2 / 1.44 - 1), abs=1e-9)
    bad.write_text('{"object": "c_shape.json", "formation": [[-0.1, 2.0], [1.1, 2.0]], "combined": {"lambda": 2}}')
    with pytest.raises(caging.InputError, match="key 'combined.lambda': 2 is not in"):
        caging.combined(str(bad))


def test_combined_and_robust_validate_equal_cli(tmp_path):
    if not hasattr(caging, "validate"):
        pytest.skip("physics validation not built")
    c_shape = tmp_path / "c_shape.json"
    c_shape.write_text(json.dumps({"dimension": 2, "polygons": [[[0, 0], [4, 0], [4, 1], [1, 1], [1, 3], [4, 3], [4, 4],
                                                                 [0, 4]]]}))
    wall_clock = {"trials_per_second"}
    r = caging.combined(str(c_shape), formation=[[-0.1, 2.0], [1.1, 2.0]], lower=0.0, validate=True, trials=2,
                        finger_radius=0.02, seed=3)
    cli = cli_json(tmp_path, "combined", c_shape, "--formation", "-0.1,2,1.1,2", "--lower", "0", "--validate",
                   "--trials", "2", "--finger-radius", "0.02", "--seed", "3")
    assert loads_without(r.to_json(), wall_clock) == loads_without(cli, wall_clock)
    summary = json.loads(r.to_json())["validation"]["summary"]
    assert summary["cages_run"] == 1 and summary["escapes_within_tolerance"] == 0 and summary["invalid_trials"] == 0
    robust = json.loads(caging.robust(str(c_shape), [[-0.1, 2.0], [1.1, 2.0]], p=2, validate=True, trials=1,
                                      engine="bullet").to_json())
    assert robust["validation"]["trials"] == 1
    assert robust["validation"]["summary"]["escapes_within_tolerance"] == 0
    with pytest.raises(caging.InputError, match="--trials"):
        caging.combined(str(c_shape), formation=[[-0.1, 2.0], [1.1, 2.0]], validate=True, trials=0)


def test_options_of_a_result_are_fixed():
    if not hasattr(caging, "crosscheck"):
        pytest.skip("planners not built")
    result = caging.cages(str(STAR))
    with pytest.raises(TypeError, match="cannot change a CageResult"):
        caging.crosscheck(result, fingers=3)


def test_help_explains():
    assert "Every solution set" in caging.cages.__doc__
    assert "InputError" in caging.cages.__doc__
    assert "numpy" in caging.__doc__ or "array" in caging.__doc__
    stub = (SOURCE / "python" / "caging" / "_caging.pyi").read_text()
    for name in ["cages", "query", "polygon", "mesh", "bounds", "check", "crosscheck", "validate", "simulate", "report",
                 "robust", "combined"]:
        assert f"def {name}(" in stub


def test_example_script_runs():
    out = subprocess.run([sys.executable, str(SOURCE / "python" / "examples" / "quickstart.py")], capture_output=True,
                         text=True, timeout=600, env=os.environ)
    assert out.returncode == 0, out.stderr
    assert "solution sets" in out.stdout and "caged" in out.stdout
