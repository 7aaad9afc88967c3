"""What a model is without time: modes, frequency responses, analytic stationary statistics (imported lazily)."""

from __future__ import annotations

import importlib
from typing import Any

from ..evaluation import BAND_INDICATORS, BANDS, BandStatistics

_LAZY = {
    "analytic_band_statistics": "bands",
    "band_integral": "bands",
    "total_variance": "bands",
    "FrequencyResponse": "frequency",
    "frequency_response": "frequency",
    "log_frequency_grid": "frequency",
    "ModalResult": "modal",
    "Mode": "modal",
    "RealPole": "modal",
    "modal_analysis": "modal",
    "modal_deviation": "modal",
}

__all__ = [*_LAZY, "BANDS", "BAND_INDICATORS", "BandStatistics"]


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
