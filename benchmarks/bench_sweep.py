"""Sweep throughput: cases of 20 s (HFM-RB, 300 rad/s actuator, LQR at 1 kHz, band metrics).

Target: 1 000 cases in under 60 s on this 2-core machine, and near-linear speed-up from 1 to 2
workers. Measured in one run: 1 worker and 2 workers on the same 200 cases (the ratio), then
1 000 cases on 2 workers (local process pool; pool start-up included).

Run: python benchmarks/bench_sweep.py [--cases 1000]
"""

from __future__ import annotations

import sys
import tempfile
import time
import warnings

from quartercar.execution import local_executor
from quartercar.studies.sweep import load_sweep, run_sweep


def sweep(cases: int):
    return load_sweep(
        {
            "base": {
                "model": {"name": "hfm-rb"},
                "actuator": {"kind": "first-order"},
                "controller": {"kind": "lqr"},
                "loop": {"control_rate_hz": 1000},
                "run": {"duration_s": 20.0},
            },
            "axes": {"road.speed_mps": [20.0]},
            "seeds": {"count": cases},
        }
    )


def timed(s, workers: int) -> tuple[float, float]:
    """(wall time including the pool's start-up, time of the cases alone)."""
    with tempfile.TemporaryDirectory() as out:
        start = time.perf_counter()
        with local_executor(workers) as pool:
            list(pool.map(abs, range(workers * 4)))  # start every worker (imports) before timing cases
            ready = time.perf_counter()
            table = run_sweep(s, out, pool)
        end = time.perf_counter()
    assert (table["status"] == "ok").all(), table[table["status"] != "ok"]["error"].iloc[0]
    return end - start, end - ready


def main():
    total = int(sys.argv[sys.argv.index("--cases") + 1]) if "--cases" in sys.argv else 1000
    warnings.simplefilter("ignore")
    small = sweep(200)
    (w1, c1), (w2, c2) = timed(small, 1), timed(small, 2)
    print(
        f"200 cases: 1 worker {w1:.1f} s, 2 workers {w2:.1f} s, speed-up {w1 / w2:.2f}x with the pool start-up, "
        f"{c1 / c2:.2f}x for the cases alone (ideal 2)"
    )
    t, _ = timed(sweep(total), 2)
    print(
        f"{total} cases of 20 s on 2 workers: {t:.1f} s ({t / total * 1e3:.0f} ms per case, "
        f"{'within' if t < 60 else 'over'} the 60 s target)"
    )


if __name__ == "__main__":
    main()
