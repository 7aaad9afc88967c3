"""Acoustics for the sound at the ear (``docs/model.md``, "At the ear"): A-weighting and 1/3-octave bands
(``levels``), noise transfer functions as data (``ntf``; the car's matrix of them, ``ntf_matrix``), a seat's
pressure from its paths (``paths``), choosing references (``selection``), what road-noise cancellation can cancel
(``coherence``) and what a canceller that must act in time can (``causal``: spectral factors, the Wiener-Hopf
excess). numpy only; the case-level composition is :func:`quartercar.interior_noise`."""

from .causal import SpectralFactor, SpectralFactorError, causal_excess, minimum_phase, spectral_factor
from .coherence import attainable_attenuation_db, multiple_coherence
from .levels import (
    P_REF,
    ThirdOctave,
    a_weighting_db,
    a_weighting_gain2,
    a_weighting_response,
    level_db,
    third_octave_bands,
)
from .ntf import EXAMPLE_NTF, NoiseTransfer, load_ntf
from .ntf_matrix import EXAMPLE_CAR_NTF, NtfMatrix, load_ntf_matrix
from .paths import path_psd, residual_psd, seat_cross, seat_psd
from .selection import best_subsets

__all__ = [
    "EXAMPLE_CAR_NTF",
    "EXAMPLE_NTF",
    "NtfMatrix",
    "NoiseTransfer",
    "P_REF",
    "SpectralFactor",
    "SpectralFactorError",
    "ThirdOctave",
    "a_weighting_db",
    "a_weighting_gain2",
    "a_weighting_response",
    "causal_excess",
    "attainable_attenuation_db",
    "best_subsets",
    "level_db",
    "load_ntf",
    "load_ntf_matrix",
    "minimum_phase",
    "multiple_coherence",
    "path_psd",
    "residual_psd",
    "seat_cross",
    "seat_psd",
    "spectral_factor",
    "third_octave_bands",
]
