"""Timing helpers shared by the benchmark scripts (run as ``python benchmarks/bench_*.py``, so
this folder is on ``sys.path``)."""

from __future__ import annotations

import statistics
import time


def median_time(func, repeat: int, warm_up: bool = False) -> float:
    """Median wall time of ``func()`` over ``repeat`` calls [s]; ``warm_up`` calls it once
    first (caches, compilation) without timing it."""
    if warm_up:
        func()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        func()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)
