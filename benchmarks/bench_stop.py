"""How fast a running command stops (issue 31): the wall time from the signal to the command's exit and to the
last process of its session gone, for SIGINT and SIGTERM on a Sobol study and a sweep on a process pool, and a
sweep on a local Dask cluster. The promise is 2 s; the baseline printed beside it is the time the same command
takes from its start to its workers running (what a restart costs).

    python benchmarks/bench_stop.py
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

PROMISE_S = 2.0
sys.path.insert(0, str(Path(__file__).parents[1] / "tests"))
from test_stopping import SWEEP  # noqa: E402  (the scenario the tests stop)
from test_stopping import _session as _processes  # noqa: E402


def session(sid: int) -> int:
    """How many live processes the session ``sid`` has."""
    return len(_processes(sid))


def measure(argv: list[str], signum: int, processes: int) -> tuple[float, float, float]:
    """(start to workers running, signal to exit, signal to the session empty) [s]."""
    start = time.perf_counter()
    process = subprocess.Popen(
        [sys.executable, "-m", "quartercar.cli", *argv],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    while session(process.pid) < processes:
        time.sleep(0.02)
    running = time.perf_counter() - start
    time.sleep(2.0)
    sent = time.perf_counter()
    os.kill(process.pid, signum)
    process.wait()
    exited = time.perf_counter() - sent
    while session(process.pid):
        time.sleep(0.01)
    return running, exited, time.perf_counter() - sent


def main() -> None:
    folder = Path(tempfile.mkdtemp())
    sweep = folder / "sweep.toml"
    sweep.write_text(SWEEP)
    sobol = ["sensitivity", "--model", "hfm-rb", "--method", "sobol", "--samples", "1024", "--figures", "none"]
    runs = {
        "sensitivity sobol, SIGINT": (sobol, signal.SIGINT, 4),
        "sensitivity sobol, SIGTERM": (sobol, signal.SIGTERM, 4),
        "sweep on a pool, SIGINT": (["sweep", str(sweep)], signal.SIGINT, 4),
        "sweep on local Dask, SIGTERM": (["sweep", str(sweep), "--executor", "dask"], signal.SIGTERM, 4),
    }
    print(f"{'run':32s} {'to workers':>11s} {'to exit':>8s} {'all gone':>9s}  all gone / {PROMISE_S:g} s")
    for i, (name, (argv, signum, processes)) in enumerate(runs.items()):
        out = ["--workers", "2", "--out", str(folder / f"out{i}")]
        running, exited, gone = measure([*argv, *out], signum, processes)
        print(f"{name:32s} {running:10.2f}s {exited:7.2f}s {gone:8.2f}s  {gone / PROMISE_S:.2f}")


if __name__ == "__main__":
    main()
