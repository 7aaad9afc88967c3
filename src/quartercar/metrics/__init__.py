"""What signals mean: spectra, band statistics, comparisons between variants, measured records.

Imported lazily: each name loads its module on first use.
"""

from __future__ import annotations

from .._lazy import lazy_attributes

_LAZY = {
    "BANDS": "bands",
    "BAND_INDICATORS": "bands",
    "BandStatistics": "bands",
    "METRIC_NAMES": "bands",
    "NOISE_METRICS": "bands",
    "COHERENCE_SEGMENT_S": "spectra",
    "band_coherence": "spectra",
    "DEFAULT_SEGMENT_S": "spectra",
    "Spectrum": "spectra",
    "segment_samples": "spectra",
    "welch_psd": "spectra",
    "welch_matrix": "spectra",
    "band_power": "spectra",
    "band_rms_filtered": "spectra",
    "find_peaks": "spectra",
    "wk_weighting": "spectra",
    "wk_state_space": "spectra",
    "Comparison": "statistics",
    "compare_variants": "statistics",
    "time_domain_statistics": "statistics",
    "G": "measurements",
    "Measurement": "measurements",
    "load_measurement": "measurements",
    "resample": "measurements",
    "psd_with_confidence": "measurements",
    "UNITS": "measurements",
    "UNIT_SUFFIXES": "measurements",
    "column_units": "measurements",
    "read_csv_columns": "measurements",
}

__all__ = list(_LAZY)

__getattr__ = lazy_attributes(__name__, _LAZY)
