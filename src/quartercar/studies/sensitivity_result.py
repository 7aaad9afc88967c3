"""What a sensitivity result is, and how one elasticity is taken: the pieces the corner's sensitivity
(:mod:`quartercar.studies.sensitivity`) and the whole car's (:mod:`quartercar.studies.car_sensitivity`) share."""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np

from ..case import Case
from ..errors import ParameterWarning
from ..specs.controllers import WeightedSpec

__all__ = ["STEP", "SensitivityResult", "elasticity", "gains_setting", "case_settings", "quiet"]

#: Relative step of the central differences: the analytic statistics are exact to ~1e-12, so the total
#: error (truncation ~h^2 + rounding ~1e-12 / h) is smallest near h = 1e-12^(1/3) = 1e-4 (the step study
#: of the tests shows the plateau).
STEP = 1e-4


def quiet(function, *args, **kwargs):
    with warnings.catch_warnings():  # a perturbed set breaks the identities by design
        warnings.simplefilter("ignore", ParameterWarning)
        return function(*args, **kwargs)


@dataclass
class SensitivityResult:
    """Indices per metric and parameter, with the settings that made them."""

    method: str
    parameters: list
    metrics: list
    values: dict  # metric -> parameter -> index (elasticity, derivative, S1 ...)
    kind: dict = field(default_factory=dict)  # parameter -> "elasticity" | "absolute"
    confidence: dict = field(default_factory=dict)  # metric -> parameter -> half-width (sobol)
    total: dict = field(default_factory=dict)  # sobol ST
    total_confidence: dict = field(default_factory=dict)
    uncertainty: dict = field(default_factory=dict)  # metric -> {mean, std, q05, q50, q95}
    nominal: dict = field(default_factory=dict)
    settings: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        return {k: v for k, v in self.__dict__.items()}

    def frame(self, which: str = "values"):
        import pandas as pd

        return pd.DataFrame(getattr(self, which)).reindex(index=self.parameters)

    def largest(self, metric: str, count: int = 3) -> list[tuple[str, float]]:
        """The ``count`` parameters with the largest magnitude of the index for ``metric`` (of a local study, the
        elasticities only: an absolute derivative has units and does not rank beside them)."""
        row = self.values[metric]
        comparable = [p for p in self.parameters if self.kind.get(p) in ("elasticity", "sobol")]
        ranked = ((p, row[p]) for p in comparable if np.isfinite(row[p]))
        return sorted(ranked, key=lambda pv: -abs(pv[1]))[:count]

    def of_kind(self, kind: str) -> list[str]:
        """The parameters whose index is of ``kind`` (``"elasticity"``, ``"absolute"``, ``"sobol"``)."""
        return [p for p in self.parameters if self.kind.get(p) == kind]


def elasticity(evaluate, value: float, nominal: dict, step: float = STEP, absolute_step: float = 1.0) -> tuple:
    """``("elasticity", {metric: d ln X / d ln p})`` by central differences of ``evaluate(p)`` at ``value``,
    or, at ``value == 0``, ``("absolute", {metric: dX/dp})`` by a forward step ``absolute_step``."""
    if value > 0:
        up, down = evaluate(value * (1 + step)), evaluate(value * (1 - step))
        scale = math.log1p(step) - math.log1p(-step)
        return "elasticity", {
            m: (math.log(up[m]) - math.log(down[m])) / scale if up[m] > 0 and down[m] > 0 else 0.0 for m in nominal
        }
    up = evaluate(absolute_step)
    return "absolute", {m: (up[m] - nominal[m]) / absolute_step for m in nominal}


def gains_setting(case: Case, fixed_gains: bool) -> str:
    """What happens to the control law at the other parameters, in words: nothing for a law without a design
    (passive, semi-active, fixed gains), else its nominal gains kept or redesigned per point."""
    if not isinstance(case.controller, WeightedSpec):  # passive, semi-active, fixed or user gains: no design
        return "none (no designed feedback)" if case.controller.kind == "passive" else "as given (no design)"
    return "fixed (nominal)" if fixed_gains else "redesigned per point"


def case_settings(case: Case) -> dict:
    """What a sensitivity result records of its case."""
    return {
        "model": case.model,
        "parameters": case.parameters.name,
        "controller": case.controller.kind,
        "actuator": case.actuator.kind,
        "road": case.roughness.to_dict(),
        "statistics": {
            "sampled": "exact, the sampled-data loop as it runs",
            "continuous": "exact, the continuous loop",
        }.get(case.method(), case.method()),
    }
