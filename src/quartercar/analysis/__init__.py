"""What a model is without time: modes, frequency responses, analytic stationary statistics (imported lazily)."""

from __future__ import annotations

from .._lazy import lazy_attributes
from ..metrics.bands import BAND_INDICATORS, BANDS, BandStatistics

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
    "analytic_psd": "bands",
    "continuous_spectral_matrix": "spectral",
    "SampledLoop": "sampled",
    "sampled_loop": "sampled",
}

__all__ = [*_LAZY, "BANDS", "BAND_INDICATORS", "BandStatistics"]

__getattr__ = lazy_attributes(__name__, _LAZY)
