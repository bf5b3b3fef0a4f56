"""The Python module's overhead (issue 15's goal: at most 1.5x the C++ batch call).

    PYTHONPATH=build/python python3 verify/bench/python_overhead.py [--points 1000000] [--repeats 5]

Times, side by side in one run and alternating, enrich.shape_functions() on a numpy array of
points (numpy in, the commands' sweep, numpy arrays of first/count/N/alpha out) against the
same C++ sweep called with no Python around it and nothing stored (enrich._enrich._time_sweep),
on the benchmark's problem (verify/bench: p = 1, m = 3, 64 elements, particle spacing 1/128,
rho = 3.5 spacings, cubic spline, k = 0; and k = 2 with p = 2). Prints a Markdown table of the medians;
data/reports/regenerate's `python` group writes it to data/reports/perf/python.md.
"""
import argparse
import statistics
import time

import numpy as np

import enrich


def bench_scene(K):
    # k = 2 needs p = 2 through the scene reader (k <= p); the C++ benchmark builds its
    # p = 1, k = 2 problem without the reader.
    return enrich.scene_from_dict({
        "description": "the benchmark's problem (verify/bench/bench_problem.hpp)",
        "mesh": {"domain": [0, 1], "elements": 64, "order": 1 if K == 0 else 2},
        "particles": {"spacing": "1/128", "dilation": "7/256", "window": "cubic-spline"},
        "enrichment": {"consistency": 3},
        "sample": {"derivatives": K}}, "bench problem")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=1_000_000)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    x = np.linspace(0, 1, args.points)
    print("| k | p | points | C++ sweep (s, median) | Python shape_functions (s, median) | ratio |")
    print("|---|---|---:|---:|---:|---:|")
    for K in (0, 2):
        sc = bench_scene(K)
        cpp, py = [], []
        for _ in range(args.repeats):
            cpp.append(enrich._enrich._time_sweep(sc, x, K))
            start = time.perf_counter()
            enrich.shape_functions(sc, x, "double", derivatives=K)
            py.append(time.perf_counter() - start)
        c, p = statistics.median(cpp), statistics.median(py)
        print(f"| {K} | {1 if K == 0 else 2} | {args.points} | {c:.3f} | {p:.3f} | {p / c:.2f}x |")
    print()
    print(f"Medians of {args.repeats} alternating repeats in one run (1 thread). The C++ column is "
          "core::sweep_points visiting every point without storing its values; the Python column "
          "includes converting the points, the same sweep, and filling the numpy arrays it returns.")


if __name__ == "__main__":
    main()
