"""The control-rate study (``docs/model.md``, "Control-rate study").

A digital controller samples the state at ``f_c`` and holds its command: what the structure
does at a modal frequency ``f_m`` comes back in the held force at the images ``|k f_c +- f_m|``.
For each control rate (and delay, and actuator) the study simulates the LQR loop on one road,
estimates the body-acceleration PSD, detects its peaks above 20 Hz, predicts the modulation
lines ``|k f_c +- f_m|`` (k = 0, 1, 2, ...; ``f_m`` the passive body, wheel and ring modes) inside
0-500 Hz, matches detected to predicted peaks, tabulates the band metrics against ``f_c`` and
recommends the rates whose lines (k >= 1) stay clear of the structural modes.

Clearance (a choice of ours: the published framework is silent): a line is too close to a mode when it falls within
three half-power half-widths, ``3 zeta_m f_m``, of it (the mode would amplify it); a rate is
recommended when none of its in-band lines with k >= 1 is too close to any mode, and flagged
"above the band" when even its first lines ``f_c - f_m`` lie above the analysis band.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..case import Case
from ..evaluation import BandStatistics
from ..execution import map_cases
from ..parameters import ParameterSet, resolve_parameters
from ..spectra import Spectrum, find_peaks, welch_psd
from .settings import ControlRateSettings

__all__ = [
    "ControlRateSettings",
    "ControlRateResult",
    "predicted_lines",
    "match_peaks",
    "recommend_rates",
    "run_control_rate_study",
]


def predicted_lines(rate_hz: float, modes_hz: dict[str, float], f_max_hz: float = 500.0) -> list[dict]:
    """Modulation lines ``|k f_c +- f_m|`` in ``[0, f_max]`` for k = 0, 1, 2, ...

    Returns
    -------
    list of dict
        ``{"frequency_hz", "k", "sign", "mode", "mode_hz"}`` sorted by frequency (k = 0 is the mode itself).

    Examples
    --------
    >>> [round(line["frequency_hz"], 1) for line in predicted_lines(100.0, {"ring": 94.6}, 250.0)]
    [5.4, 94.6, 105.4, 194.6, 205.4]
    """
    lines = []
    k_max = int((f_max_hz + max(modes_hz.values())) // rate_hz) + 1
    for mode, f_m in modes_hz.items():
        for k in range(k_max + 1):
            for sign in (+1,) if k == 0 else (-1, +1):
                f = abs(k * rate_hz + sign * f_m)
                if f <= f_max_hz:
                    lines.append(
                        {"frequency_hz": f, "k": k, "sign": "+" if sign > 0 else "-", "mode": mode, "mode_hz": f_m}
                    )
    return sorted(lines, key=lambda line: line["frequency_hz"])


def match_peaks(
    peaks: list[dict], lines: list[dict], tolerance_hz: float = 2.0, relative_tolerance: float = 0.03
) -> list[dict]:
    """Each detected peak with the nearest predicted line within ``max(tolerance_hz, relative x f)``.

    Returns
    -------
    list of dict
        The peak's fields plus ``matched`` (bool) and the line's ``k``, ``sign``, ``mode``,
        ``predicted_hz`` and ``error_hz`` when matched.
    """
    out = []
    for peak in peaks:
        f = peak["frequency_hz"]
        row = {**peak, "matched": False, "k": None, "sign": None, "mode": None, "predicted_hz": None, "error_hz": None}
        if lines:
            nearest = min(lines, key=lambda line: abs(line["frequency_hz"] - f))
            error = f - nearest["frequency_hz"]
            if abs(error) <= max(tolerance_hz, relative_tolerance * f):
                row.update(
                    {
                        "matched": True,
                        "k": nearest["k"],
                        "sign": nearest["sign"],
                        "mode": nearest["mode"],
                        "predicted_hz": nearest["frequency_hz"],
                        "error_hz": error,
                    }
                )
        out.append(row)
    return out


def recommend_rates(
    rates_hz, modes: dict[str, tuple[float, float]], f_max_hz: float = 500.0, widths: float = 3.0
) -> list[dict]:
    """Which rates keep their lines (k >= 1) clear of the structural modes.

    Parameters
    ----------
    modes : dict
        Mode label -> (damped frequency [Hz], damping ratio).
    widths : float
        Clearance in half-power half-widths ``zeta f``.

    Returns
    -------
    list of dict
        ``{"rate_hz", "recommended", "above_band", "conflicts", "reason"}`` per rate.
    """
    freqs = {label: f for label, (f, _) in modes.items()}
    out = []
    for rate in rates_hz:
        conflicts = []
        for line in predicted_lines(rate, freqs, f_max_hz):
            if line["k"] == 0:
                continue
            for label, (f_m, zeta) in modes.items():
                if abs(line["frequency_hz"] - f_m) < widths * zeta * f_m:
                    conflicts.append(
                        f"{line['k']} f_c {line['sign']} f_{line['mode']} = {line['frequency_hz']:.1f} Hz "
                        f"lies {abs(line['frequency_hz'] - f_m):.1f} Hz from the {label} mode ({f_m:.1f} Hz)"
                    )
        above = rate - max(freqs.values()) > f_max_hz
        if conflicts:
            reason = "; ".join(conflicts)
        elif above:
            reason = f"all modulation lines lie above {f_max_hz:g} Hz (f_c - f_max mode > {f_max_hz:g} Hz)"
        else:
            reason = "every in-band line with k >= 1 stays clear of the modes by more than 3 half-power half-widths"
        out.append(
            {
                "rate_hz": rate,
                "recommended": not conflicts,
                "above_band": above,
                "conflicts": conflicts,
                "reason": reason,
            }
        )
    return out


@dataclass
class RateCase:
    """One simulated case of the study."""

    actuator: str
    rate_hz: float
    delay_s: float
    delay: str
    statistics: BandStatistics
    spectrum: Spectrum
    peaks: list
    lines: list
    matches: list


@dataclass
class ControlRateResult:
    parameters: ParameterSet
    settings: ControlRateSettings
    modes: dict
    cases: list
    recommendation: list

    def metrics_frame(self):
        import pandas as pd

        rows = [
            {
                "actuator": c.actuator,
                "rate_hz": c.rate_hz,
                "delay": c.delay,
                "delay_s": c.delay_s,
                **c.statistics.indicators(),
                "force_rms": c.statistics.force_rms,
            }
            for c in self.cases
        ]
        return pd.DataFrame(rows)

    def peaks_frame(self):
        import pandas as pd

        rows = [
            {"actuator": c.actuator, "rate_hz": c.rate_hz, "delay_s": c.delay_s, **m}
            for c in self.cases
            for m in c.matches
        ]
        columns = [
            "actuator",
            "rate_hz",
            "delay_s",
            "frequency_hz",
            "prominence_db",
            "matched",
            "k",
            "sign",
            "mode",
            "predicted_hz",
            "error_hz",
        ]
        return pd.DataFrame(rows, columns=columns)

    def to_dict(self) -> dict:
        return {
            "settings": self.settings.to_dict(),
            "parameters": self.parameters.name,
            "modes": self.modes,
            "cases": [
                {
                    "actuator": c.actuator,
                    "rate_hz": c.rate_hz,
                    "delay": c.delay,
                    "delay_s": c.delay_s,
                    "statistics": c.statistics.to_dict(),
                    "peaks": c.matches,
                    "predicted_lines": c.lines,
                }
                for c in self.cases
            ],
            "recommendation": self.recommendation,
        }


def _run_case(job: tuple) -> tuple:
    """One simulation and its peak spectrum (top level, picklable, for process pools)."""
    case, segment_s = job
    run = case.simulate()
    spectrum = welch_psd({"body_acc": run.steady("body_acc")}, run.sample_rate_hz, segment_s)
    return run.metrics(), spectrum


def run_control_rate_study(
    parameters: ParameterSet | str = "c-class",
    settings: ControlRateSettings | None = None,
    executor=None,
    progress: bool | None = False,
) -> ControlRateResult:
    """Run the study; independent cases go to ``executor`` (e.g. :func:`quartercar.execution.local_executor`)."""
    s = settings or ControlRateSettings()
    p = resolve_parameters(parameters)
    combos = [(actuator, rate, delay) for actuator in s.actuators for rate in s.rates_hz for delay in s.delays]
    cases = [s.case(p, actuator, rate, s.delay_s(delay, rate)) for actuator, rate, delay in combos]  # all checked first
    modal = Case(s.model, p).modal()
    modes = {m.label: (m.damped_frequency_hz, m.damping_ratio) for m in modal.modes}
    outputs = map_cases(_run_case, [(c, s.peak_segment_s) for c in cases], executor, progress, "control rates")
    results = []
    freqs = {label: f for label, (f, _) in modes.items()}
    for (actuator, rate, delay), case, (stats, spectrum) in zip(combos, cases, outputs):
        peaks = find_peaks(spectrum, "body_acc", f_min=20.0, f_max=s.f_max_hz, prominence_db=s.prominence_db)
        lines = predicted_lines(rate, freqs, s.f_max_hz)
        tolerance = 2.0 * spectrum.resolution_hz
        results.append(
            RateCase(
                actuator,
                rate,
                case.loop.delay_s,
                s.delay_label(delay),
                stats,
                spectrum,
                peaks,
                lines,
                match_peaks(peaks, lines, tolerance_hz=max(2.0, tolerance)),
            )
        )
    return ControlRateResult(
        p,
        s,
        {k: {"frequency_hz": f, "damping_ratio": z} for k, (f, z) in modes.items()},
        results,
        recommend_rates(s.rates_hz, modes, s.f_max_hz),
    )
