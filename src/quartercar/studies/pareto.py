"""The full-band front: 0-20 Hz comfort against 50-500 Hz body acceleration as the band weight grows.

For each controller (``lqr``: the full-state discrete LQR; ``lqg``: the Kalman filter on the production sensors, on
the whole car its 11) and each band weight ``rho_hf`` (:mod:`quartercar.control.bandweight`; on the car each
corner's body acceleration weighed), the exact statistics of the sampled-data loop as it runs
(:meth:`~quartercar.case.Case.bands`; the time domain when actuator limits make it nonlinear) give the band metrics,
the ISO 2631-1 W_k-weighted body acceleration and the RMS force (``docs/model.md``, "Full-band design"). ``rho_hf =
0`` is the unweighted design.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace

from ..case import Case
from ..errors import InputError, unknown_name_error
from ..specs.controllers import HF_BAND_HZ, LqgSpec
from ..specs.run import ActuatorSpec, RunSpec

__all__ = [
    "PARETO_CONTROLLERS",
    "POINT_METRICS",
    "CAR_POINT_METRICS",
    "point_metrics",
    "ParetoSettings",
    "ParetoResult",
    "run_pareto",
]

#: The controllers of the front, as LQG sensor sets: the LQR sees every state without noise.
PARETO_CONTROLLERS = {"lqr": ("state",), "lqg": LqgSpec().sensors}
#: Figures of every point, as ``BandStatistics`` gives them: (band, output) or an ``extra`` key. Their roles, in
#: order: comfort 0-20 Hz, its W_k-weighted RMS, travel, tire load, 20-50 Hz, and the 50-500 Hz figure the front is
#: drawn against.
POINT_METRICS = {
    "body_acc 0-20": ("0-20", "body_acc"),
    "body_acc_wk_rms": "body_acc_wk_rms",
    "susp_defl 0-20": ("0-20", "susp_defl"),
    "tire_load 0-20": ("0-20", "tire_load"),
    "body_acc 20-50": ("20-50", "body_acc"),
    "body_acc 50-500": ("50-500", "body_acc"),
}
#: The same roles on the whole car: the seat, and the front-left corner's travel and tire load.
CAR_POINT_METRICS = {
    "seat_acc 0-20": ("0-20", "seat_acc"),
    "seat_acc_wk_rms": "seat_acc_wk_rms",
    "fl_susp_defl 0-20": ("0-20", "fl_susp_defl"),
    "fl_tire_load 0-20": ("0-20", "fl_tire_load"),
    "seat_acc 20-50": ("20-50", "seat_acc"),
    "seat_acc 50-500": ("50-500", "seat_acc"),
}


def point_metrics(case: Case) -> dict:
    """The figures of a point of the front on ``case``'s vehicle (:data:`POINT_METRICS`, :data:`CAR_POINT_METRICS`)."""
    return CAR_POINT_METRICS if case.is_car else POINT_METRICS


@dataclass(frozen=True)
class ParetoSettings:
    """What the front runs: controllers, band weights and the base case (model, actuator, road, loop, run)."""

    controllers: tuple = ("lqr", "lqg")
    hf_weights: tuple = (0.0, 0.1, 1.0, 10.0, 100.0)
    hf_band_hz: tuple = HF_BAND_HZ
    base: Case = field(default_factory=lambda: Case("hfm-rb", actuator=ActuatorSpec("first-order"), run=RunSpec(30.0)))

    def __post_init__(self) -> None:
        for name in self.controllers:
            if name not in PARETO_CONTROLLERS:
                raise unknown_name_error("controller of the front", name, PARETO_CONTROLLERS, "--controllers")
        if not self.controllers or not self.hf_weights:
            raise InputError("the front needs at least one controller and one band weight")
        for w in self.hf_weights:
            if not (isinstance(w, (int, float)) and 0 <= w < float("inf")):
                raise InputError(f"--hf-weights must be finite and >= 0, got {w!r}")

    def case(self, controller: str, hf_weight: float) -> Case:
        spec = LqgSpec(sensors=PARETO_CONTROLLERS[controller], hf_weight=float(hf_weight), hf_band_hz=self.hf_band_hz)
        return replace(self.base, controller=spec)

    def to_dict(self) -> dict:
        return {
            "controllers": list(self.controllers),
            "hf_weights": [float(w) for w in self.hf_weights],
            "hf_band_hz": list(self.hf_band_hz),
            "case": self.base.to_dict(),
        }


@dataclass(frozen=True)
class ParetoResult:
    """One row per (controller, weight): the metrics in ``POINT_METRICS`` and ``force_rms`` [SI units]."""

    settings: ParetoSettings
    points: list
    elapsed_s: float

    def frame(self):
        import pandas as pd

        return pd.DataFrame(self.points).set_index(["controller", "hf_weight"])

    def to_dict(self) -> dict:
        method = self.settings.case(self.settings.controllers[0], self.settings.hf_weights[0]).method()
        return {
            "settings": self.settings.to_dict(),
            "method": method,
            "points": self.points,
            "elapsed_s": self.elapsed_s,
        }


def run_pareto(settings: ParetoSettings, log=None) -> ParetoResult:
    """Every (controller, band weight) point, exact (a few ms each; simulated only for a nonlinear loop)."""
    started = time.perf_counter()
    points = []
    metrics = point_metrics(settings.base)
    high = list(metrics)[-1]
    for controller in settings.controllers:
        for weight in settings.hf_weights:
            case = settings.case(controller, weight)
            stats = case.bands(case.method())
            point = {"controller": controller, "hf_weight": float(weight)}
            for name, where in metrics.items():
                point[name] = float(stats.bands[where[0]][where[1]] if isinstance(where, tuple) else stats.extra[where])
            point["force_rms"] = float(stats.force_rms)
            points.append(point)
            if log:
                log(f"{controller} rho_hf = {weight:g}: {high} {point[high]:.4g} m/s^2")
    return ParetoResult(settings, points, time.perf_counter() - started)
