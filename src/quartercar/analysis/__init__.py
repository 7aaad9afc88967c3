"""What a model is without time: modes, frequency responses, analytic stationary statistics."""

from .modal import ModalResult, Mode, RealPole, modal_analysis, modal_deviation
from .frequency import FrequencyResponse, frequency_response, log_frequency_grid
from .bands import BANDS, BandStatistics, band_integral, analytic_band_statistics

__all__ = ["ModalResult", "Mode", "RealPole", "modal_analysis", "modal_deviation", "FrequencyResponse",
           "frequency_response", "log_frequency_grid", "BANDS", "BandStatistics", "band_integral",
           "analytic_band_statistics"]
