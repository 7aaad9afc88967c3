"""Speed of the exact sampled-data analysis (issue: the digital loop, exactly).

In one run, against the simulation that gave the same numbers before (the sampled-data engine, Welch band
powers):

* one exact band table of a fresh A-HFM-RB-AD1 case (a new ``with_value`` variant of the sprung mass, nothing
  cached for it, its LQR design included):
  target under 50 ms; the baseline one 100 s simulation of the same case (what a 1 % answer needs);
* the dense control-rate sweep, 200 rates 10 kHz / N (N = 2 ... 201) of one actuator and delay, exact on 2
  worker processes: target under 10 s; the baseline 60 s simulations of those rates (the former study's record),
  timed on every 25th rate and scaled to 200;
* the two evaluations of the exact spectra, the plant-rate form and the lifted responses, on one 50 Hz loop (the
  lifted one's cost grows with N = 201 steps per period).

Run: python benchmarks/bench_sampled.py
"""

from __future__ import annotations

import time

import numpy as np
from _timing import best_of

from quartercar import Case
from quartercar.execution import local_executor, map_cases
from quartercar.specs import ActuatorSpec, LqrSpec, RunSpec
from quartercar.studies.control_rate import _exact_statistics


def fresh_table(base: Case, masses) -> float:
    """The best time of one exact band table of a case not seen before (its own LQR design included) [s]."""
    times = []
    for mass in masses:
        case = base.with_value("model.parameters.sprung_mass", float(mass))
        start = time.perf_counter()
        case.bands("sampled")
        times.append(time.perf_counter() - start)
    return min(times)


def main():
    base = Case("hfm-rb", controller=LqrSpec(), actuator=ActuatorSpec("first-order"))
    base.bands("sampled")  # the LQR design and the imports, once (a fresh case reuses neither)
    exact = fresh_table(base, np.linspace(301.0, 307.0, 7))
    run = base.replace(run=RunSpec(100.0, 2.0, 1))
    simulated = best_of(lambda: run.simulate().metrics(), repeat=2)
    print(f"fresh A-HFM-RB-AD1 exact band table {exact * 1e3:8.1f} ms (target < 50 ms)")
    print(f"one 100 s simulation and its metrics {simulated * 1e3:8.1f} ms: exact x{simulated / exact:.0f} faster")

    rates = [10_000.0 / n for n in range(2, 202)]
    cases = [base.with_value("loop.control_rate_hz", r) for r in rates]
    blocks = [cases[i : i + 25] for i in range(0, len(cases), 25)]
    with local_executor(2) as pool:
        map_cases(_exact_statistics, blocks[:2], pool)  # the workers' imports
        start = time.perf_counter()
        map_cases(_exact_statistics, blocks, pool)
        dense = time.perf_counter() - start
    sample = [c.replace(run=RunSpec(60.0, 2.0, 1)) for c in cases[::25]]
    start = time.perf_counter()
    for case in sample:
        case.simulate().metrics()
    per_rate = (time.perf_counter() - start) / len(sample)
    print(f"200 control rates, exact, 2 workers    {dense:8.2f} s (target < 10 s)")
    print(
        f"200 x 60 s simulations (from {len(sample)}, 1 core) {200 * per_rate:8.1f} s: "
        f"exact x{200 * per_rate / dense / 2:.0f} faster per core"
    )

    loop = base.with_value("loop.control_rate_hz", 10_000 / 201).sampled()
    f = np.linspace(0.1, 4999.0, 4000)
    plant_rate = best_of(lambda: loop.psd(["body_acc", "tire_load"], f), repeat=5)
    held, loop.held = loop.held, None
    lifted = best_of(lambda: loop.psd(["body_acc", "tire_load"], f), repeat=5)
    loop.held = held
    print(
        f"4000-point PSD of a 50 Hz loop (N = 201): plant-rate form {plant_rate * 1e3:.1f} ms, lifted "
        f"{lifted * 1e3:.1f} ms (x{lifted / plant_rate:.0f})"
    )


if __name__ == "__main__":
    main()
