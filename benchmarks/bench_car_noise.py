"""Speed of the ear in the car (issue: the ear in the car).

In one run, the exact noise table of the car at ``interior_noise``'s defaults (every seat of the synthetic NTF
matrix, the eight candidates, the best 1 .. 4 per seat with their causal bounds at 0, 2 and 5 ms and the case's
2 ms, the canceller at 8 kHz), with and without the ECS's eleven sensors as a further set:

* cold: a fresh interpreter (imports, the NTF matrix read, the car built);
* warm: the second call in a process, on a new case (a sprung-mass variant: model, loop and spectra built anew);
* the same table from a 240 s simulation in 8 s Welch segments (the obvious alternative; the segments must be long,
  docs/model.md, "The ear in the car"), against the warm exact one.

Run: python benchmarks/bench_car_noise.py
"""

from __future__ import annotations

import subprocess
import sys
import time
import warnings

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


def cold(ecs: bool) -> float:
    out = subprocess.run([sys.executable, "-c", COLD.format(ecs=ecs)], capture_output=True, text=True, check=True)
    return float(out.stdout.strip().splitlines()[-1])


def timed(fn) -> float:
    start = time.perf_counter()
    fn()
    return time.perf_counter() - start


def main() -> None:
    warnings.simplefilter("ignore")
    print(f"{'the car at the defaults':34s} {'cold [s]':>9s} {'warm [s]':>9s} {'240 s run [s]':>14s} {'ratio':>6s}")
    for ecs in (True, False):
        base = Case("hfm-rb", vehicle="car", noise=NoiseSpec(ecs_references=ecs), run=RunSpec(duration_s=240.0))
        interior_noise(base, ntf=EXAMPLE_CAR_NTF)  # the first call in this process
        variant = base.with_value("model.parameters.sprung_mass", 1210.0)
        warm = timed(lambda case=variant: interior_noise(case, ntf=EXAMPLE_CAR_NTF))
        simulated = timed(lambda case=variant: interior_noise(case, "time", ntf=EXAMPLE_CAR_NTF, segment_s=8.0))
        label = "with the ECS's sensors" if ecs else "without the ECS's sensors"
        print(f"{label:34s} {cold(ecs):9.2f} {warm:9.2f} {simulated:14.2f} {simulated / warm:6.1f}")


if __name__ == "__main__":
    main()
