"""Speed of the analytic band statistics (issue: target well under 100 ms per model).

Compares, in one run, the closed-form band integrals (`analytic_band_statistics`)
with two obvious baselines computing the same numbers:

* adaptive quadrature (`scipy.integrate.quad`, split at the modal frequencies),
* the trapezoidal rule on a uniform 0.01 Hz grid of |H|^2 (50 001 points per output).

Run: python benchmarks/bench_analytic_bands.py
"""

from __future__ import annotations

import numpy as np
from _timing import best_of

from quartercar import build_model, closed_loop
from quartercar.analysis import BANDS, analytic_band_statistics, band_integral, frequency_response
from quartercar.analysis.bands import with_road_shape
from quartercar.control import design_lqr
from quartercar.metrics.bands import BAND_INDICATORS
from quartercar.model.actuators import with_first_order_lag
from quartercar.road.roughness import RoadRoughness


def quadrature(system, road):
    system = with_road_shape(system, road)  # the same road spectrum as the analytic statistics
    return {
        b: np.sqrt(road.velocity_psd * band_integral(system.select(list(o)), *BANDS[b], method="quadrature"))
        for b, o in BAND_INDICATORS.items()
    }


def trapezoid(system, road):
    system = with_road_shape(system, road)
    out = {}
    for band, names in BAND_INDICATORS.items():
        f = np.arange(BANDS[band][0], BANDS[band][1] + 1e-9, 0.01)
        fr = frequency_response(system, f, outputs=list(names))
        out[band] = {n: float(np.sqrt(road.velocity_psd * np.trapezoid(np.abs(fr.response[n]) ** 2, f))) for n in names}
    return out


def main():
    road = RoadRoughness.from_class("C", 20.0)
    systems = {}
    for name in ("lfm", "hfm-rt", "hfm-rb"):
        model = build_model(name)
        systems[f"P-{name}"] = model.open_loop()
        design = design_lqr(model)
        systems[f"A-{name}-AD1"] = closed_loop(with_first_order_lag(model), design.feedback)
    print(
        f"{'system':16s} {'analytic [ms]':>14s} {'quad [ms]':>10s} {'ratio':>7s} {'trapz [ms]':>11s} {'ratio':>7s}"
        f" {'max rel. err trapz':>19s}"
    )
    for name, system in systems.items():
        t_exact = best_of(lambda: analytic_band_statistics(system, road))
        t_quad = best_of(lambda: quadrature(system, road), repeat=2)
        t_trap = best_of(lambda: trapezoid(system, road), repeat=2)
        exact = analytic_band_statistics(system, road).bands
        trap = trapezoid(system, road)
        err = max(abs(trap[b][o] / exact[b][o] - 1) for b in exact for o in exact[b])
        print(
            f"{name:16s} {t_exact * 1e3:14.2f} {t_quad * 1e3:10.1f} {t_quad / t_exact:6.0f}x {t_trap * 1e3:11.1f}"
            f" {t_trap / t_exact:6.0f}x {err:19.1e}"
        )


if __name__ == "__main__":
    main()
