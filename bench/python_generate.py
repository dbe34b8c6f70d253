#!/usr/bin/env python3
"""Python's Plan.generate against the same C++ call, in one run: 256 realizations x 25,000 samples
x 6 components (von Karman, sos-reinsch, the default job's grid), into new NumPy-owned arrays and
into caller-provided ones (out=). The C++ side is generate_rows timed in C++ (PlanCore.cpp_seconds)
into buffers allocated as generate() allocates them (fresh) or reused (as out=). Calls alternate;
the ratios of the medians and of the fastest calls, in wall and in process CPU time, are printed
with the CPU model.

    python3 bench/python_generate.py [--repeats 15] [--realizations 256] [--method sos-reinsch]
"""
import argparse
import os
import platform
import statistics
import time

import numpy as np

import gustmc


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=15)
    ap.add_argument("--realizations", type=int, default=256)
    ap.add_argument("--method", default="sos-reinsch")
    a = ap.parse_args()
    plan = gustmc.Plan(method=a.method, components="uvwpqr", dx_ft=4, length_ft=1e5)
    n = a.realizations
    core = plan._core
    out = {c: np.empty((n, plan.samples), np.float32) for c in plan.components}
    plan.generate(seed=1, realizations=n, out=out)          # warm-up: pages, plans, threads
    core.cpp_seconds(1, 0, n, 1, False)
    # (wall, cpu) per call; CPU time is that of the whole process (every thread), which other
    # load on the machine disturbs less than the wall time.
    py_new, cpp_new, py_out, cpp_out = [], [], [], []

    def timed(f):
        # The result is freed after the clock stops, as the C++ side frees its buffers.
        t0, c0 = time.perf_counter(), time.process_time()
        result = f()
        t = time.perf_counter() - t0, time.process_time() - c0
        del result
        return t

    def cpp(seed, fresh):
        w = core.cpp_seconds(seed, 0, n, 1, fresh)
        return w[0], w[1]

    # The order alternates, so that neither side always finds the pages the other just freed.
    for i in range(a.repeats):
        steps = [lambda: py_new.append(timed(lambda: plan.generate(seed=1 + i, realizations=n))),
                 lambda: cpp_new.append(cpp(1 + i, True))]
        steps += [lambda: py_out.append(timed(lambda: plan.generate(seed=1 + i, realizations=n, out=out))),
                  lambda: cpp_out.append(cpp(1 + i, False))]
        if i % 2:
            steps = [steps[1], steps[0], steps[3], steps[2]]
        for step in steps:
            step()
    print("cpu: %s; %d cores (OMP_NUM_THREADS=%s); backend %s; gustmc %s" % (
        cpu_model(), os.cpu_count(), os.environ.get("OMP_NUM_THREADS", "unset"), plan.backend,
        gustmc.__version__))
    print("job: %s, %d realizations x %d samples x %d components (%.1f MB), %d repeats, medians" % (
        plan.method, n, plan.samples, len(plan.components),
        n * plan.samples * len(plan.components) * 4 / 1e6, a.repeats))
    for name, p, c in (("new arrays", py_new, cpp_new), ("out=", py_out, cpp_out)):
        for what, j in (("wall", 0), ("cpu", 1)):
            pj, cj = [x[j] for x in p], [x[j] for x in c]
            print("  %-10s %-4s  Python / C++ = %.3f (medians), %.3f (fastest calls), pairwise "
                  "%.3f ... %.3f" % (name, what, statistics.median(pj) / statistics.median(cj),
                                     min(pj) / min(cj), min(x / y for x, y in zip(pj, cj)),
                                     max(x / y for x, y in zip(pj, cj))))

if __name__ == "__main__":
    main()
