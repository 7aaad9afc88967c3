"""Spectra of recorded signals: Welch PSD, band integration, peak detection, ISO 2631-1 W_k.

Conventions: one-sided PSDs [unit^2/Hz], Hann window, 50 % overlap, mean removed per
segment, segments of a power-of-two length nearest ``segment_s`` (FFT speed). The default
segment is 10 s (0.1 Hz resolution): the 0-20 Hz band starts at 0 and, under LQR, the
suspension deflection has much of its power below 0.5 Hz (it follows the road's long
wavelengths, cut at ``n_min v`` = 0.22 Hz at 20 m/s), which shorter segments would lose to the
per-segment mean removal. Band integrals average many bins, so their scatter stays small
(~2 % in RMS for a 100 s record in 0-20 Hz). The segment is shortened to a quarter of the
record when the record is short.

The Welch estimator is written here rather than called from :func:`scipy.signal.welch`
because it is on the hot path of every sweep case: windowing a strided view once and
removing the segment mean in the frequency domain (``rfft((x - m) w) = rfft(x w) - m rfft(w)``)
and computing the FFTs in single precision make it 2-3x faster than scipy's. Single precision is
a choice: a PSD estimate scatters by ~1e-2 (its chi-square statistics) while float32 rounding moves
it by ~5e-7 (tested against scipy.signal.welch to 1e-5); sums are accumulated in double precision.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError, check_finite_number

__all__ = [
    "COHERENCE_SEGMENT_S",
    "band_coherence",
    "DEFAULT_SEGMENT_S",
    "Spectrum",
    "segment_samples",
    "welch_psd",
    "welch_matrix",
    "band_power",
    "band_rms_filtered",
    "find_peaks",
    "wk_weighting",
    "wk_state_space",
]

DEFAULT_SEGMENT_S = 10.0

#: Threads of the FFTs (-1: every core; worker processes of a pool set 1).
FFT_WORKERS = -1


@dataclass(frozen=True)
class Spectrum:
    """One-sided PSDs of several signals on one frequency grid.

    Attributes
    ----------
    frequency_hz : ndarray
    psd : dict
        Signal name -> PSD [unit^2/Hz].
    segment_s : float
        Welch segment length [s].
    """

    frequency_hz: np.ndarray
    psd: dict
    segment_s: float

    @property
    def resolution_hz(self) -> float:
        return float(self.frequency_hz[1] - self.frequency_hz[0])

    def to_frame(self):
        import pandas as pd

        return pd.DataFrame(self.psd, index=pd.Index(self.frequency_hz, name="frequency_hz"))


def segment_samples(segment_s: float, sample_rate_hz: float, n_samples: int) -> int:
    """Welch segment length: the power of two nearest ``segment_s``, at most a quarter of the record."""
    nearest = 2 ** int(round(np.log2(max(segment_s * sample_rate_hz, 2.0))))
    cap = 2 ** int(np.floor(np.log2(max(n_samples / 4.0, 2.0))))
    return int(min(nearest, cap))


def welch_psd(signals: dict, sample_rate_hz: float, segment_s: float = DEFAULT_SEGMENT_S) -> Spectrum:
    """Welch PSD (Hann, 50 % overlap, mean removed per segment) of every signal at once.

    Parameters
    ----------
    signals : dict
        Name -> 1-D array, all of one length and rate.
    sample_rate_hz : float
    segment_s : float
        Requested segment length [s] (see :func:`segment_samples`).

    Raises
    ------
    InputError
        If a signal is too short (fewer than 16 samples) or not finite.
    """
    check_finite_number(segment_s, "segment_s", strictly_positive=True)
    names = list(signals)
    data = np.vstack([np.asarray(signals[n], dtype=float) for n in names])
    if data.shape[1] < 16:
        raise InputError(f"a record of {data.shape[1]} samples is too short for a PSD")
    bad = [n for n, row in zip(names, data) if not np.all(np.isfinite(row))]
    if bad:
        raise InputError(f"signals contain NaN or inf: {bad}")
    nperseg = segment_samples(segment_s, sample_rate_hz, data.shape[1])
    step = nperseg // 2
    n_segments = (data.shape[1] - nperseg) // step + 1
    segments = np.lib.stride_tricks.sliding_window_view(data, nperseg, axis=-1)[:, ::step][:, :n_segments]
    window = 0.5 - 0.5 * np.cos(2 * np.pi * np.arange(nperseg) / nperseg)  # periodic Hann (scipy's "hann")
    w32 = window.astype(np.float32)
    import scipy.fft

    spectra = scipy.fft.rfft(segments.astype(np.float32) * w32, axis=-1, workers=FFT_WORKERS, overwrite_x=True)
    spectra -= segments.mean(axis=-1, keepdims=True).astype(np.float32) * scipy.fft.rfft(w32)
    power = spectra.real**2 + spectra.imag**2
    psd = power.mean(axis=1, dtype=np.float64) / (sample_rate_hz * np.sum(window**2))
    psd[:, 1:] *= 2.0
    if nperseg % 2 == 0:
        psd[:, -1] /= 2.0  # the Nyquist bin is not doubled
    f = np.fft.rfftfreq(nperseg, 1.0 / sample_rate_hz)
    return Spectrum(f, {n: psd[i] for i, n in enumerate(names)}, nperseg / sample_rate_hz)


#: Welch segment of the coherence estimate [s]: 1 Hz bins, many averages (a low bias floor).
COHERENCE_SEGMENT_S = 1.0


def band_coherence(
    x: np.ndarray, y: np.ndarray, sample_rate_hz: float, bands: dict, segment_s: float = COHERENCE_SEGMENT_S
) -> tuple[dict, dict]:
    """The magnitude-squared coherence of ``x`` and ``y`` averaged over each band, and how it was estimated.

    ``C(f) = |G_xy|^2 / (G_xx G_yy)`` from Welch estimates (Hann, 50 % overlap, mean removed per segment:
    what :func:`scipy.signal.coherence` computes, tested equal to 1e-10; written here in double precision
    so that a run does not import scipy.signal, 0.4 s). A linear time-invariant path from one input gives
    exactly 1; sampling, noise and switching lower it. With ``K`` overlapping segments the estimate of two
    independent signals is not 0 but about ``1 / n_d``, ``n_d = K / (1 + 2 x 0.167^2)`` independent
    averages: the bias floor returned in ``info``.
    """
    import scipy.fft

    nperseg = segment_samples(segment_s, sample_rate_hz, len(x))
    step = nperseg // 2
    window = 0.5 - 0.5 * np.cos(2 * np.pi * np.arange(nperseg) / nperseg)  # periodic Hann (scipy's "hann")
    spectra = []
    for signal in (x, y):
        windows = np.lib.stride_tricks.sliding_window_view(np.asarray(signal, dtype=float), nperseg)[::step]
        spectra.append(scipy.fft.rfft((windows - windows.mean(axis=1, keepdims=True)) * window, axis=-1))
    sx, sy = spectra
    gxy = np.mean(np.conj(sx) * sy, axis=0)
    gxx, gyy = np.mean(np.abs(sx) ** 2, axis=0), np.mean(np.abs(sy) ** 2, axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        c = np.abs(gxy) ** 2 / (gxx * gyy)  # the one-sided scaling cancels
    f = np.fft.rfftfreq(nperseg, 1.0 / sample_rate_hz)
    means = {}
    for band, (f1, f2) in bands.items():
        sel = (f >= f1) & (f <= f2) & (f > 0)
        means[band] = float(np.mean(c[sel])) if sel.any() else float("nan")
    segments = max(2 * (len(x) // nperseg) - 1, 1)
    info = {
        "segment_s": nperseg / sample_rate_hz,
        "segments": segments,
        "bias_floor": float((1 + 2 * 0.167**2) / segments),
    }
    return means, info


def welch_matrix(signals: dict, sample_rate_hz: float, segment_s: float = COHERENCE_SEGMENT_S) -> tuple:
    """``(frequency_hz, G, segments)``: the one-sided Welch cross-spectral matrix ``G_ij = E[conj(X_i) X_j]``
    [unit_i unit_j/Hz] ``(F, K, K)`` of the signals (Hann, 50 % overlap, mean removed per segment: as
    :func:`welch_psd` and :func:`band_coherence` estimate, so its diagonal equals :func:`welch_psd`), and the number
    of segments averaged."""
    import scipy.fft

    names = list(signals)
    data = np.vstack([np.asarray(signals[n], dtype=float) for n in names])
    nperseg = segment_samples(segment_s, sample_rate_hz, data.shape[1])
    step = nperseg // 2
    window = 0.5 - 0.5 * np.cos(2 * np.pi * np.arange(nperseg) / nperseg)
    windows = np.lib.stride_tricks.sliding_window_view(data, nperseg, axis=-1)[:, ::step]
    spectra = scipy.fft.rfft((windows - windows.mean(axis=-1, keepdims=True)) * window, axis=-1)  # (K, S, F)
    g = np.einsum("ksf,lsf->fkl", np.conj(spectra), spectra) / (spectra.shape[1] * sample_rate_hz * np.sum(window**2))
    g[1:] *= 2.0
    if nperseg % 2 == 0:
        g[-1] /= 2.0
    return np.fft.rfftfreq(nperseg, 1.0 / sample_rate_hz), g, spectra.shape[1]


def band_power(frequency_hz: np.ndarray, psd: np.ndarray, f_low: float, f_high: float) -> float:
    """Integral of a one-sided PSD over ``[f_low, f_high]`` [unit^2].

    Each bin stands for ``[f - df/2, f + df/2]``; bins cut by a band edge count in proportion
    to their overlap, so adjacent bands add up exactly to the whole.
    """
    df = frequency_hz[1] - frequency_hz[0]
    lower = np.maximum(frequency_hz - df / 2, 0.0)
    upper = frequency_hz + df / 2
    overlap = np.clip(np.minimum(upper, f_high) - np.maximum(lower, f_low), 0.0, None)
    return float(np.sum(psd * overlap))


def band_rms_filtered(x: np.ndarray, sample_rate_hz: float, f_low: float, f_high: float) -> float:
    """RMS of ``x`` after an ideal zero-phase band-pass ``[f_low, f_high]`` (FFT, mean removed).

    An independent check of :func:`band_power`: no window, no segments, exact band edges.
    """
    x = np.asarray(x, dtype=float) - np.mean(x)
    spectrum = np.fft.rfft(x)
    f = np.fft.rfftfreq(x.size, 1.0 / sample_rate_hz)
    spectrum[(f < f_low) | (f > f_high)] = 0.0
    return float(np.sqrt(np.mean(np.fft.irfft(spectrum, x.size) ** 2)))


def find_peaks(
    spectrum: Spectrum, name: str, f_min: float = 0.0, f_max: float | None = None, prominence_db: float = 6.0
) -> list[dict]:
    """Peaks of a PSD that stand ``prominence_db`` above their surroundings (on a dB scale).

    Returns
    -------
    list of dict
        ``{"frequency_hz", "psd", "prominence_db"}`` sorted by frequency.
    """
    f, p = spectrum.frequency_hz, spectrum.psd[name]
    f_max = f[-1] if f_max is None else f_max
    sel = (f >= f_min) & (f <= f_max) & (p > 0)
    db = 10 * np.log10(p[sel])
    from scipy.signal import find_peaks as peaks_of

    idx, props = peaks_of(db, prominence=prominence_db)
    fs = f[sel]
    return [
        {"frequency_hz": float(fs[i]), "psd": float(p[sel][i]), "prominence_db": float(pr)}
        for i, pr in zip(idx, props["prominences"])
    ]


# -- ISO 2631-1 frequency weighting W_k (vertical, seated) -----------------------------------------
def _wk_sections():
    """``W_k(s)`` of ISO 2631-1:1997 (Annex A) as four (numerator, denominator) factors:
    band-limiting high-pass (0.4 Hz) and low-pass (100 Hz), acceleration-velocity transition
    (12.5 Hz, Q 0.63) and upward step (2.37 / 3.35 Hz, Q 0.91)."""
    w1, w2, w3, w4, w5, w6 = (2 * np.pi * f for f in (0.4, 100.0, 12.5, 12.5, 2.37, 3.35))
    q1, q4, q5, q6 = 1 / np.sqrt(2), 0.63, 0.91, 0.91
    return [
        (np.array([1.0, 0.0, 0.0]), np.array([1.0, w1 / q1, w1**2])),
        (np.array([w2**2]), np.array([1.0, w2 / q1, w2**2])),
        (np.array([w4**2 / w3, w4**2]), np.array([1.0, w4 / q4, w4**2])),
        (np.array([1.0, w5 / q5, w5**2]), np.array([1.0, w6 / q6, w6**2])),
    ]


def wk_weighting(frequency_hz: np.ndarray) -> np.ndarray:
    """``|W_k(j 2 pi f)|`` of ISO 2631-1 [-] (0.482 at 1 Hz, 1.054 at 6.3 Hz, 0.636 at 20 Hz).

    Examples
    --------
    >>> [round(float(v), 3) for v in wk_weighting([1.0, 6.3, 20.0])]
    [0.482, 1.054, 0.636]
    """
    s = 2j * np.pi * np.asarray(frequency_hz, dtype=float)
    h = np.ones_like(s)
    for num, den in _wk_sections():
        h = h * np.polyval(num, s) / np.polyval(den, s)
    return np.abs(h)


def _second_order_ss(num: np.ndarray, den: np.ndarray):
    """Controllable canonical form of ``num(s) / den(s)`` with a monic second-order ``den`` (as
    :func:`scipy.signal.tf2ss` builds it): ``A = [[-a1, -a2], [1, 0]]``, ``B = [1, 0]'``,
    ``C = b[1:] - b0 a[1:]``, ``D = b0``."""
    b = np.concatenate([np.zeros(3 - len(num)), num])
    a = np.asarray(den, dtype=float)
    A = np.array([[-a[1], -a[2]], [1.0, 0.0]])
    return A, np.array([[1.0], [0.0]]), (b[1:] - b[0] * a[1:])[None, :], np.array([[b[0]]])


def wk_state_space() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``W_k`` as a state-space filter ``(A, B, C, D)``: the four second-order factors in series.

    Realising each factor separately keeps the matrices well scaled (the product polynomial
    has coefficients spanning 20 decades, which makes a single canonical form unusable).
    """
    A = np.zeros((0, 0))
    B = np.zeros((0, 1))
    C = np.zeros((1, 0))
    D = np.ones((1, 1))
    for num, den in _wk_sections():
        a, b, c, d = _second_order_ss(num, den)
        n0, n1 = A.shape[0], a.shape[0]
        # series: this section's input is the previous output y = C x + D u
        A = np.block([[A, np.zeros((n0, n1))], [b @ C, a]])
        B = np.vstack([B, b @ D])
        C = np.hstack([d @ C, c])
        D = d @ D
    return A, B, C, D
