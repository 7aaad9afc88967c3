"""Sensitivity speed: local elasticities of HFM-RB with LQR, and a Sobol study of 10 parameters.

Targets (the sensitivity issue): local, every parameter HFM-RB uses, under 2 s; Sobol with 1024 base
samples over 10 parameters (22 528 evaluations, the LQR redesigned each time) under 90 s on 2 cores.
The baseline printed beside is one evaluation (LQR design + exact band statistics) times the count.

    python benchmarks/bench_sensitivity.py [--quick]     (--quick: 128 base samples)
"""

from __future__ import annotations

import sys
import time

from quartercar import Case
from quartercar.execution import local_executor
from quartercar.specs.controllers import LqrSpec
from quartercar.studies.sensitivity import local_sensitivity, metrics, sobol_sensitivity

VARIED = [
    "sprung_mass",
    "hub_mass",
    "ring_mass",
    "sidewall_stiffness",
    "contact_stiffness",
    "bushing_stiffness",
    "bushing_damping",
    "strut_stiffness",
    "strut_damping",
    "sidewall_damping",
]


def main(quick: bool = False) -> None:
    case = Case("hfm-rb", controller=LqrSpec())
    start = time.perf_counter()
    result = local_sensitivity(case)
    local = time.perf_counter() - start
    start = time.perf_counter()
    for _ in range(20):
        metrics(case.replace(parameters=case.parameters.replace(sprung_mass=301.0)))
    one = (time.perf_counter() - start) / 20
    samples = 128 if quick else 1024
    with local_executor(2) as pool:
        start = time.perf_counter()
        sobol = sobol_sensitivity(case, VARIED, samples=samples, executor=pool)
        elapsed = time.perf_counter() - start
    count = sobol.settings["evaluations"]
    print(f"local, {len(result.parameters)} parameters (LQR redesigned): {local:6.2f} s   (target < 2 s)")
    print(f"one evaluation (LQR design + exact bands): {one * 1e3:6.2f} ms")
    print(
        f"Sobol, {samples} base samples x {len(VARIED)} parameters = {count} evaluations on 2 workers: "
        f"{elapsed:6.1f} s = {elapsed / count * 1e3:.2f} ms per evaluation "
        f"(serial estimate {one * count:.1f} s, ratio {one * count / elapsed:.2f}x; target < 90 s for 22 528)"
    )


if __name__ == "__main__":
    main("--quick" in sys.argv)
