"""Speed of the sound at the ear (issue: from the strut top to the driver's ear).

In one run, for cases not seen before (a new sprung-mass variant each time: model, design and analysis built anew):

* the exact noise table (levels per band and 18 1/3-octaves, the RNC's coherence and attainable attenuation) of
  the passive car (continuous) and of LQR-AD1 at 1 kHz (the lifted digital loop);
* the band table of the same case, the baseline (what the ear adds to it);
* the same noise table from a 100 s simulation with Welch estimates (the obvious alternative).

Run: python benchmarks/bench_noise.py
"""

from __future__ import annotations

import time
import warnings

import numpy as np

from quartercar import Case, interior_noise
from quartercar.acoustics import EXAMPLE_NTF, load_ntf
from quartercar.specs import ActuatorSpec, LqrSpec, RunSpec


def best(fn, bases, masses) -> float:
    """The shortest time of ``fn`` on the bases with each new sprung mass [s]."""
    times = []
    for mass in masses:
        cases = [b.with_value("model.parameters.sprung_mass", float(mass)) for b in bases]
        start = time.perf_counter()
        fn(cases)
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> None:
    warnings.simplefilter("ignore")
    ntf = load_ntf(EXAMPLE_NTF)
    masses = iter(np.linspace(290.0, 310.0, 80))
    passive = Case("hfm-rb")
    active = Case("hfm-rb", actuator=ActuatorSpec("first-order"), controller=LqrSpec(), run=RunSpec(100.0))
    rows = []
    for label, base in (("P-HFM-RB continuous", passive), ("A-HFM-RB-AD1 sampled", active)):
        noise = best(lambda c: interior_noise(c[0], ntf=ntf), [base], [next(masses) for _ in range(8)])
        table = best(lambda c: c[0].bands(), [base], [next(masses) for _ in range(8)])
        rows.append((label, table, noise))
    start = time.perf_counter()
    interior_noise(active.with_value("model.parameters.sprung_mass", 301.234), "time", ntf=ntf)
    simulated = time.perf_counter() - start
    print(f"{'case':22s} {'band table [ms]':>16s} {'noise table [ms]':>17s} {'ratio':>6s}")
    for label, table, noise in rows:
        print(f"{label:22s} {1e3 * table:16.1f} {1e3 * noise:17.1f} {noise / table:6.1f}")
    print(f"A-HFM-RB-AD1 from a 100 s simulation + Welch: {simulated:.2f} s = x{simulated / rows[1][2]:.0f} the exact")


if __name__ == "__main__":
    main()
