#!/usr/bin/env python3
"""Interactive speed through a vishist.Session from Python (engine, PoCL CPU device): a new TF at one view, a batch
of TFs, and a 72-view sweep with a new TF, first call against later ones (median of several runs, warm-up first).

Usage: PYTHONPATH=build/python /usr/bin/python3 bench/session_speed.py [engine.nhdr] [--json out.json]"""
import json
import os
import statistics
import sys
import time

import numpy as np

import vishist

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def random_tf(rng):
    x = np.linspace(0.0, 1.0, 9)
    return (x, rng.random(9) ** 3)


def timed(call):
    t0 = time.perf_counter()
    out = call()
    return time.perf_counter() - t0, out


def timed_cpu(call):
    """Wall and CPU seconds of call() (CPU: all threads of this process, the OpenCL device's included)."""
    c0, t0 = time.process_time(), time.perf_counter()
    call()
    return time.perf_counter() - t0, time.process_time() - c0


def main():
    argv = sys.argv[1:]
    out_json = None
    if "--json" in argv:
        at = argv.index("--json")
        out_json = argv[at + 1]
        del argv[at:at + 2]
    path = argv[0] if argv else os.path.join(ROOT, "..", "shared", "data", "engine", "engine.nhdr")
    rng = np.random.default_rng(1)
    results = {"volume": path}

    t_session, session = timed(lambda: vishist.Session(path))
    results["session_open_s"] = t_session
    results["device"] = session.device.description

    # One view: the first call builds the view's run cache; every later new TF re-evaluates from it.
    first, _ = timed(lambda: session.histogram(random_tf(rng), views=[(0, 0)], run_cache=True))
    single_runs = [timed_cpu(lambda: session.histogram(random_tf(rng), views=[(0, 0)], run_cache=True))
                   for _ in range(60)]
    singles = [w for w, _ in single_runs]
    full = [timed(lambda: session.histogram(random_tf(rng), views=[(0, 0)]))[0] for _ in range(5)]
    results["one_view"] = {"first_ms": first * 1e3, "new_tf_median_ms": statistics.median(singles) * 1e3,
                           "new_tf_min_ms": min(singles) * 1e3,
                           "new_tf_cpu_median_ms": statistics.median(c for _, c in single_runs) * 1e3,
                           "full_kernel_median_ms": statistics.median(full) * 1e3}

    # A batch of TFs at the view (an editor previewing candidates, a search's population): one launch.
    batches = []
    for _ in range(5):
        tfs = [random_tf(rng) for _ in range(60)]
        batches.append(timed(lambda: session.histograms(tfs, view=(0, 0), run_cache=True))[0])
    batch = statistics.median(batches)
    results["batch_60"] = {"median_ms": batch * 1e3, "per_tf_ms": batch / 60 * 1e3, "histograms_per_s": 60 / batch}

    # 72 views: first sweep builds 72 run caches; a sweep with a new TF reuses them all.
    views = vishist.view_sweep(72, 15.0)
    sweep_first, _ = timed(lambda: session.histogram(random_tf(rng), views=views, run_cache=True))
    sweeps = [timed(lambda: session.histogram(random_tf(rng), views=views, run_cache=True))[0] for _ in range(5)]
    sweep_full = timed(lambda: session.histogram(random_tf(rng), views=views))[0]
    results["sweep_72"] = {"first_s": sweep_first, "new_tf_median_s": statistics.median(sweeps),
                           "speedup": sweep_first / statistics.median(sweeps), "full_kernel_s": sweep_full,
                           "speedup_over_full_kernel": sweep_full / statistics.median(sweeps)}
    results["load_average_1min"] = os.getloadavg()[0]  # the machine may be shared: timings mean little when loaded
    print(json.dumps(results, indent=1))
    if out_json:
        with open(out_json, "w") as f:
            json.dump(results, f, indent=1)


if __name__ == "__main__":
    main()
