"""What the Python module adds over the C++ calls, side by side in one process:
a single query, a vectorized query against the C++ loop over the same
placements, and cages() against constructing the roadmap in C++.

    PYTHONPATH=build/python /usr/bin/python3 bench/bench_python.py [--repeats 9]

Prints medians over the repeats (seconds per call or per placement).
"""
import argparse
import pathlib
import statistics
import time

import numpy as np

import caging
from caging import _caging

ROOT = pathlib.Path(__file__).resolve().parents[1]
MAZE = str(ROOT / "scenes" / "objects" / "maze.json")
STAR = str(ROOT / "scenes" / "objects" / "star.json")


def placements_of(result, n, seed=5):
    rng = np.random.default_rng(seed)
    reps = np.array([s.representative for s in result.solution_sets])
    out = []
    while len(out) < n:
        p = reps[rng.integers(0, len(reps))] + rng.normal(0.0, 0.02, reps.shape[1:])
        try:
            result.query(p)
        except caging.InputError:
            continue
        out.append(p)
    return np.array(out)


def median_time(f, repeats):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeats", type=int, default=9)
    parser.add_argument("--placements", type=int, default=10000)
    args = parser.parse_args()
    result = caging.cages(MAZE)
    ps = placements_of(result, args.placements)

    # One placement per call: the call's overhead over the C++ query.
    one = ps[:1000]
    py_single = median_time(lambda: [result.query(p) for p in one], args.repeats) / len(one)
    cpp_single = statistics.median(_caging._time_query_loop(result, one, 1)[0] for _ in range(args.repeats)) / len(one)
    print(f"query, one placement per call: python {py_single * 1e6:.2f} us, C++ {cpp_single * 1e6:.2f} us, "
          f"overhead {(py_single - cpp_single) * 1e6:.2f} us per call")

    # Vectorized: the whole array in one call against the C++ loop.
    py_vec = median_time(lambda: result.query(ps), args.repeats) / len(ps)
    cpp_vec = statistics.median(_caging._time_query_loop(result, ps, 1)[0] for _ in range(args.repeats)) / len(ps)
    py_vec2 = median_time(lambda: result.query(ps, threads=2), args.repeats) / len(ps)
    print(f"query, {len(ps)} placements in one call: python {py_vec * 1e6:.3f} us/placement, C++ loop "
          f"{cpp_vec * 1e6:.3f} us/placement, ratio {py_vec / cpp_vec:.3f}; threads=2: {py_vec2 * 1e6:.3f} us")

    for path in (MAZE, STAR):
        py_cages = median_time(lambda: caging.cages(path), args.repeats)
        cpp_cages = statistics.median(_caging._time_cages(path, 1) for _ in range(args.repeats))
        print(f"cages({pathlib.Path(path).name}): python {py_cages * 1e3:.2f} ms, C++ {cpp_cages * 1e3:.2f} ms, "
              f"overhead {(py_cages - cpp_cages) * 1e3:.3f} ms")


if __name__ == "__main__":
    main()
