"""The sound at the ear's levels: a band's dB and dB(A) from its integrals, the metrics of a band table and the
references' default noise (``docs/model.md``, "At the ear"); shared by the corner's and the car's ear."""

from __future__ import annotations

import math

import numpy as np

from ..acoustics.levels import P_REF, level_db
from ..metrics.bands import NOISE_METRICS

__all__ = [
    "OVERALL_HZ",
    "band_levels",
    "band_metrics",
    "bin_pieces",
    "default_reference_noise",
    "exact_pieces",
    "noisy_record",
]

#: The span of the overall levels [Hz]: the quartercar bands'.
OVERALL_HZ = (0.0, 500.0)
#: The sample rate [Hz] at which the LQG sensors' default noise RMS per sample is read as a density.
_DEFAULT_NOISE_RATE_HZ = 1000.0


def default_reference_noise(name: str) -> float:
    """A reference's default noise density [(m/s^2)/sqrt(Hz), or the sensor's unit]: the LQG sensor's default RMS
    per sample (``body_acc`` 1.47 mg, ``wheel_acc`` 9.8 mg, ``susp_defl_body`` 0.1 mm; ``ring_acc`` and any other
    accelerometer as the wheel's) read at 1 kHz,
    ``sigma sqrt(2 / 1 kHz)`` (about 66 and 430 ug/sqrt(Hz))."""
    from ..control.sensors import DEFAULT_NOISE_RMS

    sigma = DEFAULT_NOISE_RMS.get(name, DEFAULT_NOISE_RMS["wheel_acc"])
    return sigma * math.sqrt(2.0 / _DEFAULT_NOISE_RATE_HZ)


def band_metrics(bands: dict) -> dict[str, float]:
    """:data:`~quartercar.metrics.NOISE_METRICS` of a band table (``InteriorNoise.bands``' form)."""
    out: dict[str, float] = {}
    for band, row in bands.items():
        out[f"LA {band}"], out[f"LZ {band}"], out[f"RNC {band}"] = row["LA_dBA"], row["LZ_dB"], row["rnc_dBA"]
        out[f"RNC causal {band}"] = row.get("rnc_causal_dBA", math.nan)  # none without the NTF's phase
        causal = row.get("residual_causal_LA_dBA", math.nan)
        out[f"pA_causal_residual_rms {band}"] = P_REF * 10.0 ** (causal / 20.0)
        out[f"pA_rms {band}"] = P_REF * 10.0 ** (row["LA_dBA"] / 20.0)
        out[f"pA_residual_rms {band}"] = P_REF * 10.0 ** (row["residual_LA_dBA"] / 20.0)
    return {k: out[k] for k in NOISE_METRICS}


def band_levels(power: np.ndarray, coverage: float, excess: np.ndarray | None = None) -> dict:
    """A band's levels from its integrals (pressure, A-weighted pressure, residual, A-weighted residual and, on the
    corner, the mount force's power); with ``excess`` (the causal cancellers' A-weighted and unweighted power
    above the non-causal residuals: each its own optimal filter), the causal bound beside the non-causal one."""
    p, pa, r, ra, *force = (float(v) for v in power)  # a fifth: the force's power (the corner's mount)
    out = {
        "LZ_dB": level_db(p),
        "LA_dBA": level_db(pa),
        "residual_LA_dBA": level_db(ra),
        "rnc_dBA": level_db(pa) - level_db(ra) if pa > 0 else math.nan,  # nothing at the ear: nothing to cancel
        "rnc_dB": level_db(p) - level_db(r) if p > 0 else math.nan,
        **({"mount_force_rms_N": math.sqrt(max(force[0], 0.0))} if force else {}),
        "ntf_coverage": coverage,
    }
    if excess is not None:
        causal_a, causal_z = ra + float(excess[0]), r + float(excess[1])
        out["residual_causal_LA_dBA"] = level_db(causal_a)
        out["rnc_causal_dBA"] = level_db(pa) - level_db(causal_a) if pa > 0 else math.nan
        out["rnc_causal_dB"] = level_db(p) - level_db(causal_z) if p > 0 else math.nan
    return out


def noisy_record(result, signals, names, densities, rng: np.random.Generator) -> dict[str, np.ndarray]:
    """A simulation's steady record of ``signals``, the references ``names`` with their own white noise of one-sided
    density ``densities`` [unit/sqrt(Hz)] added (variance ``density^2 fs / 2`` per sample)."""
    fs = result.sample_rate_hz
    record = {n: result.steady(n) for n in signals}
    for name, density in zip(names, densities):
        record[name] = record[name] + rng.normal(0.0, density * math.sqrt(fs / 2.0), record[name].size)
    return record


def exact_pieces(integrand, cuts: np.ndarray, points: np.ndarray, rtol: float) -> np.ndarray:
    """``(pieces, columns)``: every column of ``integrand(f) -> (F, columns)`` integrated over every piece
    ``[cuts_i, cuts_(i+1)]`` in one adaptive pass (the cuts are breakpoints, so each panel lies in one piece and
    fills that piece's block of columns); ``points``: further breakpoints (lines, modes, an NTF's knots)."""
    from ..analysis.integrate import integrate

    count = cuts.size - 1

    def blocks(f: np.ndarray) -> np.ndarray:
        values = integrand(f)
        out = np.zeros((f.size, count, values.shape[1]))
        out[np.arange(f.size), np.clip(np.searchsorted(cuts, f) - 1, 0, count - 1)] = values
        return out.reshape(f.size, -1)

    return integrate(blocks, cuts[0], cuts[-1], np.concatenate([cuts, points]), rtol).reshape(count, -1)


def bin_pieces(f: np.ndarray, values: np.ndarray, cuts: np.ndarray) -> np.ndarray:
    """``(pieces, columns)``: every column of ``values`` (``(F, columns)`` on Welch bins ``f``) summed over every
    piece ``[cuts_i, cuts_(i+1)]`` (:func:`~quartercar.metrics.spectra.band_power`)."""
    from ..metrics.spectra import band_power

    return np.array([[band_power(f, v, a, b) for v in values.T] for a, b in zip(cuts[:-1], cuts[1:])])
