"""Speed of the ear in the car (issue: the ear in the car; targets: under 2 s warm, under 5 s cold).

In one run, the exact noise table of the car at ``interior_noise``'s defaults (every seat of the synthetic NTF
matrix, the eight candidates, the best 1 .. 4 per seat with their causal bounds at 0, 2 and 5 ms and the case's
2 ms, the canceller at the car's 2 kHz), with and without the ECS's eleven sensors as a further set:

* cold: a fresh interpreter (imports, the NTF matrix read, the car built), numba's compiled kernels on disk;
* first: the same with an empty numba cache (the first run after an install compiles Wilson's Newton step once);
* warm: the second call in a process, on a new case (a sprung-mass variant: model, loop and spectra built anew);
* the same table from a 240 s simulation in 8 s Welch segments (the obvious alternative; the segments must be long,
  docs/model.md, "The ear in the car"), against the warm exact one.

Run: python benchmarks/bench_car_noise.py
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
import warnings

import numpy as np

from quartercar import Case, interior_noise
from quartercar.acoustics import EXAMPLE_CAR_NTF
from quartercar.specs import RunSpec
from quartercar.specs.noise import NoiseSpec

COLD = """
import time, warnings
start = time.perf_counter()
warnings.simplefilter("ignore")
from quartercar import Case, interior_noise
from quartercar.acoustics import EXAMPLE_CAR_NTF
from quartercar.specs.noise import NoiseSpec
interior_noise(Case("hfm-rb", vehicle="car", noise=NoiseSpec(ecs_references={ecs})), ntf=EXAMPLE_CAR_NTF)
print(time.perf_counter() - start)
"""


def cold(ecs: bool, compiled: bool = True) -> float:
    """A fresh interpreter's time; ``compiled`` False: with an empty numba cache of its own."""
    with tempfile.TemporaryDirectory() as empty:
        env = {**os.environ, **({} if compiled else {"NUMBA_CACHE_DIR": empty})}
        command = [sys.executable, "-c", COLD.format(ecs=ecs)]
        out = subprocess.run(command, capture_output=True, text=True, check=True, env=env)
    return float(out.stdout.strip().splitlines()[-1])


def timed(fn) -> float:
    start = time.perf_counter()
    fn()
    return time.perf_counter() - start


def main() -> None:
    warnings.simplefilter("ignore")
    print(
        f"{'the car at the defaults':27s} {'first [s]':>9s} {'cold [s]':>9s} {'warm [s]':>9s} {'240 s run [s]':>14s} "
        f"{'run / warm':>10s}"
    )
    for ecs in (False, True):
        base = Case("hfm-rb", vehicle="car", noise=NoiseSpec(ecs_references=ecs), run=RunSpec(duration_s=240.0))
        interior_noise(base, ntf=EXAMPLE_CAR_NTF)  # the first call in this process
        variant = base.with_value("model.parameters.sprung_mass", 1210.0)
        warm = timed(lambda case=variant: interior_noise(case, ntf=EXAMPLE_CAR_NTF))
        simulated = timed(lambda case=variant: interior_noise(case, "time", ntf=EXAMPLE_CAR_NTF, segment_s=8.0))
        label = "with the ECS's sensors" if ecs else "without the ECS's sensors"
        first = cold(ecs, compiled=False)
        print(f"{label:27s} {first:9.2f} {cold(ecs):9.2f} {warm:9.2f} {simulated:14.2f} {simulated / warm:10.1f}")
    newton_step()


def newton_step() -> None:
    """One Wilson step on the four wheels' 16 s circle at 2 kHz (16 385 frequencies of 4 x 4): numpy's stacked
    inverse and products against the compiled kernels (the FFT pair between them is numpy's in both)."""
    from quartercar.acoustics.factor_kernels import advanced, whitened

    rng = np.random.default_rng(0)
    shape = (16385, 4, 4)
    a = rng.standard_normal(shape) + 1j * rng.standard_normal(shape)
    s = a @ np.conj(np.swapaxes(a, 1, 2)) + np.eye(4)
    psi = 3 * np.eye(4) + a
    g, step = np.empty_like(s), np.empty_like(s)

    def stacked():
        inverse = np.linalg.inv(psi)
        plus = inverse @ s @ np.conj(np.swapaxes(inverse, 1, 2)) + np.eye(4)
        after = psi @ plus
        product = after @ np.conj(np.swapaxes(after, 1, 2))
        return np.max(np.linalg.norm(product - s, axis=(1, 2)) / np.linalg.norm(s, axis=(1, 2)))

    def compiled():
        whitened(psi, s, g)
        return advanced(psi, g, s, step)

    compiled()  # loaded from numba's cache (or compiled) once
    numpy_s = min(timed(stacked) for _ in range(5))
    numba_s = min(timed(compiled) for _ in range(5))
    print(
        f"one Newton step's products (16385 x 4 x 4): numpy {1e3 * numpy_s:.1f} ms, compiled {1e3 * numba_s:.1f} ms, "
        f"x{numpy_s / numba_s:.1f}"
    )


if __name__ == "__main__":
    main()
