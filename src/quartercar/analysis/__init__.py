"""What a model is without time: modes, frequency responses, analytic stationary statistics."""

from ..evaluation import BAND_INDICATORS, BANDS, BandStatistics
from .bands import analytic_band_statistics, band_integral, total_variance
from .frequency import FrequencyResponse, frequency_response, log_frequency_grid
from .modal import ModalResult, Mode, RealPole, modal_analysis, modal_deviation

__all__ = [
    "ModalResult",
    "Mode",
    "RealPole",
    "modal_analysis",
    "modal_deviation",
    "FrequencyResponse",
    "frequency_response",
    "log_frequency_grid",
    "BANDS",
    "BAND_INDICATORS",
    "BandStatistics",
    "band_integral",
    "total_variance",
    "analytic_band_statistics",
]
