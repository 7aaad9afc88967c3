"""The published study (``SPEC.md`` section 14): what can be computed without time.

Modal tables with deviations, Bode responses, LQR gains, and the analytic band
comparisons of the passive (P-LFM, P-HFM-RT, P-HFM-RB) and LQR-controlled
(A-LFM, A-HFM-RT, A-HFM-RB, A-HFM-RB-AD1) variants with ``dX`` and ``C_i``.
"""

from __future__ import annotations

import platform
import time
from dataclasses import dataclass, field

from .. import __version__
from ..actuators import DEFAULT_BANDWIDTH_RAD_S, with_first_order_lag
from ..analysis.bands import analytic_band_statistics
from ..evaluation import BandStatistics
from ..analysis.frequency import FrequencyResponse, frequency_response
from ..analysis.modal import ModalResult, modal_analysis, modal_deviation
from ..control.lqr import DEFAULT_WEIGHTS, LqrDesign, LqrWeights, design_lqr
from ..metrics import Comparison, compare_variants
from ..models import build_model
from ..parameters import ParameterSet, resolve_parameters
from ..road import RoadRoughness
from ..statespace import closed_loop

__all__ = ["StudyResult", "run_published_study", "REFERENCE_MODELS"]

REFERENCE_MODELS = ("lfm", "hfm-rt", "hfm-rb")
_LABEL = {"lfm": "LFM", "hfm-rt": "HFM-RT", "hfm-rb": "HFM-RB"}


@dataclass
class StudyResult:
    """Everything the published study computes; the report only reads it."""

    parameters: ParameterSet
    road: RoadRoughness
    weights: LqrWeights
    actuator_bandwidth_rad_s: float
    modal: dict[str, ModalResult]
    modal_deviation: dict[str, dict]
    bode: list[FrequencyResponse]
    bode_active: list[FrequencyResponse]
    lqr: dict[str, LqrDesign]
    passive: Comparison
    active: Comparison
    statistics: dict[str, BandStatistics]
    settings: dict = field(default_factory=dict)
    runtime_s: float = 0.0

    def to_dict(self) -> dict:
        return {
            "settings": self.settings,
            "parameters": self.parameters.to_dict(),
            "modal": {k: v.to_dict() for k, v in self.modal.items()},
            "modal_deviation": self.modal_deviation,
            "lqr": {k: v.to_dict() for k, v in self.lqr.items()},
            "bands_passive_analytic": self.passive.to_dict(),
            "bands_active_analytic": self.active.to_dict(),
            "statistics": {k: v.to_dict() for k, v in self.statistics.items()},
            "runtime_s": self.runtime_s,
        }


def run_published_study(parameters: ParameterSet | str = "c-class", road: RoadRoughness | None = None,
                        weights: LqrWeights = DEFAULT_WEIGHTS,
                        actuator_bandwidth_rad_s: float = DEFAULT_BANDWIDTH_RAD_S) -> StudyResult:
    """Run the analytic part of the published study.

    Parameters
    ----------
    parameters : ParameterSet or str
        Default the C-class set.
    road : RoadRoughness, optional
        Default ISO 8608 class C at 20 m/s.
    weights : LqrWeights
    actuator_bandwidth_rad_s : float
        Of the first-order actuator in the AD1 variant [rad/s].
    """
    start = time.perf_counter()
    p = resolve_parameters(parameters)
    road = road or RoadRoughness.from_class("C", 20.0)
    models = {name: build_model(name, p) for name in REFERENCE_MODELS}
    modal = {name: modal_analysis(m) for name, m in models.items()}
    deviation = {name: modal_deviation(modal["lfm"], modal[name]) for name in REFERENCE_MODELS[1:]}
    lqr = {name: design_lqr(m, weights) for name, m in models.items()}

    loops = {f"P-{_LABEL[n]}": models[n].open_loop() for n in REFERENCE_MODELS}
    loops.update({f"A-{_LABEL[n]}": closed_loop(models[n], lqr[n].feedback) for n in REFERENCE_MODELS})
    with_lag = with_first_order_lag(models["hfm-rb"], actuator_bandwidth_rad_s)
    loops["A-HFM-RB-AD1"] = closed_loop(with_lag, lqr["hfm-rb"].feedback)
    statistics = {name: analytic_band_statistics(system, road) for name, system in loops.items()}

    def comparison(names):
        return compare_variants({n: statistics[n].indicators() for n in names})

    passive = comparison([f"P-{_LABEL[n]}" for n in REFERENCE_MODELS])
    active = comparison([f"A-{_LABEL[n]}" for n in REFERENCE_MODELS] + ["A-HFM-RB-AD1"])
    bode = [frequency_response(loops[f"P-{_LABEL[n]}"], outputs="body_acc", name=f"P-{_LABEL[n]}")
            for n in REFERENCE_MODELS]
    bode_active = [frequency_response(loops[n], outputs="body_acc", name=n)
                   for n in list(loops) if n.startswith("A-")]
    settings = {
        "quartercar_version": __version__, "python": platform.python_version(),
        "parameters": p.name, "road": road.to_dict(), "lqr_weights": list(weights.as_tuple()),
        "actuator_bandwidth_rad_s": actuator_bandwidth_rad_s, "method": "analytic (exact band integrals)",
        "lqr_design": "continuous, on the model without actuator dynamics (emulation)",
    }
    return StudyResult(p, road, weights, actuator_bandwidth_rad_s, modal, deviation, bode, bode_active, lqr,
                       passive, active, statistics, settings, time.perf_counter() - start)
