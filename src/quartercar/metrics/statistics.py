"""What the signals and statistics mean: band statistics of recorded signals, and comparisons
between model variants (``docs/model.md``, "Bands, indicators and comparisons").

For variants ``X_0, X_1, ..., X_m`` of one indicator (e.g. LFM, HFM-RT, HFM-RB), the
change each modelling step adds, relative to the first variant, is
``dX_k = (X_k - X_{k-1}) / X_0`` and its contribution
``C_k = dX_k / sum_j |dX_j| x 100 %``. With (LFM, RT, RB) these are the published
``dX_RT = (X_RT - X_LFM) / X_LFM`` and ``dX_RB = (X_RB - X_RT) / X_LFM``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from .bands import BAND_INDICATORS, BANDS, BandStatistics

__all__ = ["Comparison", "compare_variants", "time_domain_statistics"]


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
        return {
            "variants": list(self.variants),
            "indicators": list(self.indicators),
            "values": {v: dict(zip(self.indicators, map(float, self.values[i]))) for i, v in enumerate(self.variants)},
            "changes": {
                v: dict(zip(self.indicators, map(float, self.changes[k]))) for k, v in enumerate(self.variants[1:])
            },
            "contributions_percent": {
                v: dict(zip(self.indicators, map(float, self.contributions[k])))
                for k, v in enumerate(self.variants[1:])
            },
        }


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


# -- time-domain band statistics ---------------------------------------------------------------------
def time_domain_statistics(
    result,
    segment_s: float | None = None,
    method: str = "welch",
    indicators: Mapping[str, tuple[str, ...]] | None = None,
    bands: Mapping[str, tuple[float, float]] | None = None,
) -> BandStatistics:
    """Band RMS values, effort and the ISO 2631-1 weighted RMS of a simulation after its transient.

    Parameters
    ----------
    result : SimulationResult
    segment_s : float, optional
        Welch segment [s]; default :data:`quartercar.metrics.DEFAULT_SEGMENT_S`.
    method : {"welch", "filter"}
        Band RMS as the integral of the Welch PSD over the band, or as the RMS after an
        ideal zero-phase (FFT) band-pass: two independent estimates of the same quantity.

    Returns
    -------
    BandStatistics
        ``extra`` holds ``J_u`` = ``int u^2 dt`` [N^2 s], ``force_peak`` [N],
        ``body_acc_wk_rms`` [m/s^2] (W_k-weighted, from the Welch PSD) and the record length.
    """
    from .spectra import DEFAULT_SEGMENT_S, band_power, band_rms_filtered, welch_psd, wk_weighting

    if method not in ("welch", "filter"):
        raise InputError(f"method must be 'welch' or 'filter', got {method!r}")
    indicators = indicators or BAND_INDICATORS
    bands = bands or BANDS
    segment_s = segment_s or DEFAULT_SEGMENT_S
    fs = result.sample_rate_hz
    names = sorted({n for outs in indicators.values() for n in outs} | ({"body_acc"} & set(result.signals)))
    missing = [n for n in names if n not in result.signals]
    if missing:
        raise InputError(f"the simulation did not record {missing}; record them with outputs=[...]")
    steady = {n: result.steady(n) for n in names}
    spectrum = welch_psd(steady, fs, segment_s)
    values = {}
    for band, outs in indicators.items():
        f1, f2 = bands[band]
        if f2 > fs / 2:
            raise InputError(f"band {band} Hz reaches above the Nyquist frequency {fs / 2:g} Hz of the record")
        if method == "welch":
            values[band] = {o: float(np.sqrt(band_power(spectrum.frequency_hz, spectrum.psd[o], f1, f2))) for o in outs}
        else:
            values[band] = {o: band_rms_filtered(steady[o], fs, f1, f2) for o in outs}
    extra = {"record_s": steady[names[0]].size / fs, "segment_s": segment_s, "method": method}
    if "body_acc" in steady:
        weighted = spectrum.psd["body_acc"] * wk_weighting(spectrum.frequency_hz) ** 2
        extra["body_acc_wk_rms"] = float(np.sqrt(band_power(spectrum.frequency_hz, weighted, 0.0, fs / 2)))
    force_rms = 0.0
    if "force" in result.signals:
        u = result.steady("force")
        force_rms = float(np.sqrt(np.mean(u**2)))
        extra.update({"J_u": float(np.sum(u**2) / fs), "force_peak": float(np.max(np.abs(u)))})
    if "wheel_acc" in result.signals and "body_acc" in result.signals:  # what road-noise cancellation relies on
        from .spectra import band_coherence

        wanted = {b: bands[b] for b in ("20-50", "50-500") if b in bands and bands[b][1] <= fs / 2}
        means, info = band_coherence(result.steady("wheel_acc"), result.steady("body_acc"), fs, wanted)
        extra.update({f"coherence {b}": v for b, v in means.items()})
        extra.update({"coherence_segment_s": info["segment_s"], "coherence_bias_floor": info["bias_floor"]})
    if "damper_force" in result.signals:
        f = result.steady("damper_force")
        extra.update({"damper_force_rms": float(np.sqrt(np.mean(f**2))), "damper_force_peak": float(np.max(np.abs(f)))})
    return BandStatistics(values, force_rms, {**result.settings, "method": f"time ({method})"}, extra)
