"""What the signals and statistics mean: comparisons between model variants (``SPEC.md`` section 9).

For variants ``X_0, X_1, ..., X_m`` of one indicator (e.g. LFM, HFM-RT, HFM-RB), the
change each modelling step adds, relative to the first variant, is
``dX_k = (X_k - X_{k-1}) / X_0`` and its contribution
``C_k = dX_k / sum_j |dX_j| x 100 %``. With (LFM, RT, RB) these are the published
``dX_RT = (X_RT - X_LFM) / X_LFM`` and ``dX_RB = (X_RB - X_RT) / X_LFM``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np

from .errors import InputError

__all__ = ["Comparison", "compare_variants"]


@dataclass(frozen=True)
class Comparison:
    """Indicator values of several variants with the step changes and contributions.

    Attributes
    ----------
    variants : tuple of str
        In order; the first is the reference.
    indicators : tuple of str
    values : ndarray, shape (variants, indicators)
    changes : ndarray, shape (variants - 1, indicators)
        ``dX_k`` [-] for variants 1..m.
    contributions : ndarray, shape (variants - 1, indicators)
        ``C_k`` [%].
    """

    variants: tuple[str, ...]
    indicators: tuple[str, ...]
    values: np.ndarray
    changes: np.ndarray
    contributions: np.ndarray

    def to_frame(self):
        """One row per indicator: the values, then ``dX <variant>`` and ``C <variant> [%]`` columns."""
        import pandas as pd

        data = {v: self.values[i] for i, v in enumerate(self.variants)}
        for k, v in enumerate(self.variants[1:]):
            data[f"dX {v}"] = self.changes[k]
        for k, v in enumerate(self.variants[1:]):
            data[f"C {v} [%]"] = self.contributions[k]
        return pd.DataFrame(data, index=pd.Index(self.indicators, name="indicator"))

    def to_dict(self) -> dict:
        return {"variants": list(self.variants), "indicators": list(self.indicators),
                "values": {v: dict(zip(self.indicators, map(float, self.values[i])))
                           for i, v in enumerate(self.variants)},
                "changes": {v: dict(zip(self.indicators, map(float, self.changes[k])))
                            for k, v in enumerate(self.variants[1:])},
                "contributions_percent": {v: dict(zip(self.indicators, map(float, self.contributions[k])))
                                          for k, v in enumerate(self.variants[1:])}}


def compare_variants(values: Mapping[str, Mapping[str, float]]) -> Comparison:
    """Build a :class:`Comparison` from ``{variant: {indicator: value}}`` (insertion order kept).

    Examples
    --------
    >>> c = compare_variants({"LFM": {"a": 1.0}, "RT": {"a": 1.2}, "RB": {"a": 1.1}})
    >>> [round(float(x), 3) for x in c.changes[:, 0]], [round(float(x), 1) for x in c.contributions[:, 0]]
    ([0.2, -0.1], [66.7, -33.3])
    """
    variants = tuple(values)
    if len(variants) < 2:
        raise InputError("a comparison needs at least two variants")
    indicators = tuple(values[variants[0]])
    for v in variants:
        if tuple(values[v]) != indicators:
            raise InputError(f"variant '{v}' has indicators {list(values[v])}, expected {list(indicators)}")
    table = np.array([[float(values[v][i]) for i in indicators] for v in variants])
    reference = table[0]
    if np.any(reference == 0):
        raise InputError(f"the reference variant '{variants[0]}' has a zero indicator; relative changes undefined")
    changes = np.diff(table, axis=0) / reference
    total = np.sum(np.abs(changes), axis=0)
    contributions = np.divide(changes, total, out=np.zeros_like(changes), where=total > 0) * 100.0
    return Comparison(variants, indicators, table, changes, contributions)
