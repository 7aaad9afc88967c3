"""Shared by the benchmark scripts (run as `python benchmarks/<name>.py`, so this folder is on the path)."""

import time


def best_of(fn, repeat=7):
    """Shortest of ``repeat`` wall times of ``fn()`` [s]: the least disturbed by the shared machine."""
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)
