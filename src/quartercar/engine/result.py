"""The signals of one simulated run, recorded at the plant rate, and what they give: PSDs, metrics, decimation."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError, unknown_name_error

__all__ = ["SimulationResult", "anti_alias_taps", "decimation_stages"]


def decimation_stages(factor: int) -> list[int]:
    """The stages :meth:`SimulationResult.decimate` splits a whole ``factor`` into (scipy recommends at most 13)."""
    stages, remaining = [], factor
    while remaining > 1:
        stage = next(s for s in (10, 8, 5, 4, 3, 2, remaining) if remaining % s == 0)
        stages.append(stage)
        remaining //= stage
    return stages


def anti_alias_taps(factor: int) -> np.ndarray:
    """The one zero-phase FIR, at the original rate, that :meth:`SimulationResult.decimate` applies before it keeps
    every ``factor``-th sample: ``scipy.signal.decimate``'s filter of each stage (``firwin(20 s + 1, 1 / s)``, Hamming),
    later stages spread to the original rate, in cascade. Odd length, centred (tested against the decimation)."""
    from scipy.signal import firwin

    taps, spacing = np.ones(1), 1
    for stage in decimation_stages(factor):
        b = firwin(20 * stage + 1, 1.0 / stage, window="hamming")
        spread = np.zeros(spacing * (b.size - 1) + 1)
        spread[::spacing] = b
        taps, spacing = np.convolve(taps, spread), spacing * stage
    return taps


@dataclass
class SimulationResult:
    """Signals of one run, recorded at the plant rate.

    Attributes
    ----------
    signals : dict
        Output name -> array [SI units] at ``sample_rate_hz``.
    sample_rate_hz : float
    commands : ndarray
        Command computed at each control instant [N].
    control_rate_hz : float
    transient_s : float
        Start-up time to discard before metrics [s].
    settings : dict
        Everything needed to repeat the run.
    sensor_noise : dict
        Sensor name -> the noise its samples carried, one per control period [sensor unit] (an LQG's; empty for a
        controller that reads no noisy sensor).
    """

    signals: dict
    sample_rate_hz: float
    commands: np.ndarray
    control_rate_hz: float
    transient_s: float = 2.0
    settings: dict = field(default_factory=dict)
    sensor_noise: dict = field(default_factory=dict)

    @property
    def n_samples(self) -> int:
        return len(next(iter(self.signals.values())))

    @property
    def time(self) -> np.ndarray:
        """Sample times [s] (made on request; not stored)."""
        return np.arange(self.n_samples) / self.sample_rate_hz

    def steady(self, name: str) -> np.ndarray:
        """The named signal after the transient."""
        start = int(round(self.transient_s * self.sample_rate_hz))
        if start >= self.n_samples:
            raise InputError(
                f"the transient ({self.transient_s:g} s) is as long as the record "
                f"({self.n_samples / self.sample_rate_hz:g} s)"
            )
        return self.signals[name][start:]

    def decimate(self, rate_hz: float, anti_alias: bool = True) -> SimulationResult:
        """Resample to ``rate_hz`` (an integer divisor of the sample rate).

        With ``anti_alias`` a zero-phase FIR low-pass (``scipy.signal.decimate``, Hamming
        window, order 20 per stage, stages of at most 10) removes what would alias; it is flat
        in the pass band (a Chebyshev IIR would ripple by 0.1 dB, 1 % on band RMS). Without,
        every q-th sample is kept (aliasing included, as a plain sampler would).
        """
        from scipy.signal import decimate

        factor = self.sample_rate_hz / rate_hz
        q = int(round(factor))
        if q < 1 or abs(factor - q) > 1e-9 * factor:
            raise InputError(
                f"analysis rate {rate_hz:g} Hz must divide the sample rate {self.sample_rate_hz:g} Hz by a whole number"
            )
        signals = {}
        for name, x in self.signals.items():
            if q == 1:
                signals[name] = x.copy()
            elif anti_alias:
                y = x
                for stage in decimation_stages(q):
                    y = decimate(y, stage, ftype="fir", zero_phase=True)
                signals[name] = y
            else:
                signals[name] = x[::q].copy()
        return SimulationResult(
            signals,
            self.sample_rate_hz / q,
            self.commands,
            self.control_rate_hz,
            self.transient_s,
            {**self.settings, "decimated_to_hz": self.sample_rate_hz / q, "anti_alias": anti_alias},
            self.sensor_noise,
        )

    def psd(self, names=None, segment_s: float | None = None):
        """One-sided Welch PSDs of the recorded signals after the transient.

        Parameters
        ----------
        names : sequence of str, optional
            Signals to estimate; default every recorded one.
        segment_s : float, optional
            Welch segment [s]; default :data:`quartercar.metrics.DEFAULT_SEGMENT_S` (Hann, 50 % overlap).

        Returns
        -------
        Spectrum
            ``frequency_hz`` [Hz] and ``psd[name]`` [unit^2/Hz] (e.g. ``(m/s^2)^2/Hz`` for ``body_acc``,
            see :func:`quartercar.model.psd_unit`); integrating it over a band gives the band's mean square.
        """
        from ..metrics.spectra import DEFAULT_SEGMENT_S, welch_psd

        names = list(self.signals) if names is None else [names] if isinstance(names, str) else list(names)
        for name in names:
            if name not in self.signals:
                raise unknown_name_error("recorded signal", name, self.signals)
        return welch_psd({n: self.steady(n) for n in names}, self.sample_rate_hz, segment_s or DEFAULT_SEGMENT_S)

    def to_frame(self):
        """Signals as a :class:`pandas.DataFrame` indexed by time [s]."""
        import pandas as pd

        return pd.DataFrame(self.signals, index=pd.Index(self.time, name="time_s"))

    def metrics(self, **options):
        """Band RMS values and effort (:func:`quartercar.metrics.time_domain_statistics`)."""
        from ..metrics.statistics import time_domain_statistics

        return time_domain_statistics(self, **options)
