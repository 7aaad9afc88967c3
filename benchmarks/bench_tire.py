"""Speed of HFM-FR, the flexible-ring tire (issue: the tire above 100 Hz).

In one run, a fresh band table (a new sprung-mass variant: model, LQR design and analysis built anew) of

* HFM-FR with 8 flexural modes and its cavity, continuous (passive) and exact sampled (LQR at 1 kHz with the
  lagging actuator): target under 50 ms each;
* the same of HFM-RB, the baseline (the rigid ring: 7 states against HFM-FR's 25, the road filter included);
* a 100 s simulation of the HFM-FR loop, the answer the exact table replaces.

Run: python benchmarks/bench_tire.py
"""

from __future__ import annotations

import time
import warnings

import numpy as np

from quartercar import Case
from quartercar.specs import ActuatorSpec, LqrSpec, RunSpec


def fresh_table(base: Case, method: str, masses) -> float:
    """The best time of one band table of a case not seen before [s]."""
    times = []
    for mass in masses:
        case = base.with_value("model.parameters.sprung_mass", float(mass))
        start = time.perf_counter()
        case.bands(method)
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> None:
    warnings.simplefilter("ignore")
    masses = iter(np.linspace(290.0, 310.0, 60))
    rows = []
    for model in ("hfm-fr", "hfm-rb"):
        passive = Case(model)
        active = Case(model, actuator=ActuatorSpec("first-order"), controller=LqrSpec())
        rows.append(
            (
                model,
                len(passive.system().A),
                fresh_table(passive, "continuous", [next(masses) for _ in range(10)]),
                fresh_table(active, "sampled", [next(masses) for _ in range(10)]),
            )
        )
    simulated = Case("hfm-fr", actuator=ActuatorSpec("first-order"), controller=LqrSpec(), run=RunSpec(100.0))
    start = time.perf_counter()
    simulated.bands("time")
    simulation = time.perf_counter() - start
    print(f"{'model':8s} {'states':>6s} {'continuous [ms]':>16s} {'exact sampled [ms]':>19s}")
    for model, states, continuous, sampled in rows:
        print(f"{model:8s} {states:6d} {1e3 * continuous:16.1f} {1e3 * sampled:19.1f}")
    fr, rb = rows
    print(f"HFM-FR / HFM-RB: continuous x{fr[2] / rb[2]:.1f}, exact sampled x{fr[3] / rb[3]:.1f}")
    print(f"100 s simulation of HFM-FR: {simulation:.2f} s = x{simulation / fr[3]:.0f} the exact sampled table")
    for label, value in (("continuous", fr[2]), ("exact sampled", fr[3])):
        print(f"HFM-FR {label} table under 50 ms: {'yes' if value < 0.05 else 'NO'}")


if __name__ == "__main__":
    main()
