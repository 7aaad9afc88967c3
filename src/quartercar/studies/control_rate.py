"""The control-rate study (``docs/model.md``, "Control-rate study").

A digital controller samples the state at ``f_c`` and holds its command: what the structure
does at a modal frequency ``f_m`` comes back in the held force at the images ``|k f_c +- f_m|``.
The study evaluates the LQR loop exactly (:mod:`quartercar.analysis.sampled`: no simulation, no seeds) at a
dense set of control rates (by default the 200 rates ``10 kHz / N``, ``N = 2 ... 201``, 50 Hz to 5 kHz), per
delay and actuator: the band metrics against ``f_c``, and for a few rates (``figure_rates``) the exact
body-acceleration PSD with its peaks above 20 Hz matched to the predicted lines ``|k f_c +- f_m|`` (k = 0, 1,
2, ...; ``f_m`` the passive body, wheel and ring modes). It recommends, per delay, the rates whose lines
(k >= 1) stay clear of the structural modes and whose 20-50 and 50-500 Hz body acceleration stays within
``max_excess`` (1.5) times the continuous loop's at every actuator (:func:`check_measured`), and says it as
ranges of rates (:func:`rate_ranges`).

Clearance (a choice of ours: the published framework is silent): a line is too close to a mode when it falls within
three half-power half-widths, ``3 zeta_m f_m``, of it (the mode would amplify it); a rate is
recommended when none of its in-band lines with k >= 1 is too close to any mode, and flagged
"above the band" when even its first lines ``f_c - f_m`` lie above the analysis band.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..case import Case
from ..execution import map_cases
from ..metrics.bands import BandStatistics
from ..metrics.spectra import Spectrum, find_peaks
from ..model.parameter_files import resolve_parameters
from ..model.parameters import ParameterSet
from ..specs.controllers import PassiveSpec
from .settings import ControlRateSettings

#: The band output in words: a corner's body acceleration, the car's seat's.
OUTPUT_WORDS = {"body_acc": "body acceleration", "seat_acc": "seat acceleration"}

__all__ = [
    "OUTPUT_WORDS",
    "rate_ranges",
    "exact_spectrum",
    "check_measured",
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


def check_measured(
    recommendation: list[dict],
    cases: list,
    continuous: dict,
    max_excess: float,
    passive: dict | None = None,
    output: str = "body_acc",
) -> list[dict]:
    """Add the exact checks to the line-clearance ``recommendation`` (:func:`recommend_rates`), per delay.

    At each delay a rate passes when, with every actuator, its 20-50 and 50-500 Hz ``output`` (the body's
    acceleration; the car's: the seat's) is at most
    ``max_excess`` times the continuous loop's (``continuous[actuator][band]``) and, given the ``passive`` car's
    body acceleration per band, the digital loop keeps its 0-20 Hz benefit (below passive) and is no worse than
    passive in 20-50 and 50-500 Hz. A rate is recommended at a delay when its lines are clear and it passes both
    there; ``recommended`` holds for every delay studied. Each row gains ``lines_clear``, ``per_delay`` (delay
    label -> ``{"recommended", "worst_ratio", "worst", "within_continuous", "against_passive", "beats_passive"}``,
    ``against_passive`` the worst actuator's ratio to passive per band) and a reason in those terms.
    """
    out = []
    by_rate: dict = {}
    for c in cases:
        by_rate.setdefault((c.rate_hz, c.delay), []).append(c)
    for row in recommendation:
        per_delay = {}
        for delay in dict.fromkeys(c.delay for c in cases):
            runs = by_rate[(row["rate_hz"], delay)]
            ratios = {
                f"{c.actuator} actuator, {band} Hz": c.statistics.value(band, output) / continuous[c.actuator][band]
                for c in runs
                for band in ("20-50", "50-500")
            }
            worst = max(ratios, key=lambda k: ratios[k])
            within = ratios[worst] <= max_excess
            check = {"worst_ratio": ratios[worst], "worst": worst, "within_continuous": within}
            if passive is not None:
                against = {
                    band: max(c.statistics.value(band, output) for c in runs) / passive[band]
                    for band in ("0-20", "20-50", "50-500")
                }
                beats = against["0-20"] < 1.0 and against["20-50"] <= 1.0 and against["50-500"] <= 1.0
                check.update({"against_passive": against, "beats_passive": beats})
                within = within and beats
            per_delay[delay] = {"recommended": row["recommended"] and within, **check}
        measured = "; ".join(
            f"delay {d}: at most x{v['worst_ratio']:.2f} the continuous loop ({v['worst']})"
            + (
                ", against passive " + ", ".join(f"{band} Hz x{r:.2f}" for band, r in v["against_passive"].items())
                if "against_passive" in v
                else ""
            )
            for d, v in per_delay.items()
        )
        criterion = f"within x{max_excess:g} of the continuous loop" + (
            ", below passive in 0-20 Hz and no worse than passive in 20-50 and 50-500 Hz" if passive else ""
        )
        verdict = (
            f"lines clear, {criterion} at every delay"
            if all(v["recommended"] for v in per_delay.values())
            else "not recommended at every delay"
        )
        out.append(
            {
                **row,
                "lines_clear": row["recommended"],
                "recommended": all(v["recommended"] for v in per_delay.values()),
                "per_delay": per_delay,
                "reason": f"{verdict}. Lines: {row['reason']}. Exact {OUTPUT_WORDS[output]}: {measured}",
            }
        )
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
    """One case of the study: its exact statistics, and for a figure rate its exact spectrum and peaks."""

    actuator: str
    rate_hz: float
    delay_s: float
    delay: str
    statistics: BandStatistics
    spectrum: Spectrum | None = None
    peaks: list = field(default_factory=list)
    lines: list = field(default_factory=list)
    matches: list = field(default_factory=list)


def rate_ranges(rates_hz, flags) -> list[tuple[float, float]]:
    """The runs of consecutive recommended rates, as ``(lowest, highest)`` [Hz] in increasing order.

    Examples
    --------
    >>> rate_ranges([100, 200, 250, 500, 1000], [False, True, True, False, True])
    [(200, 250), (1000, 1000)]
    """
    ranges: list = []
    start = previous = None
    for rate, ok in sorted(zip(rates_hz, flags)):
        if ok and start is None:
            start = rate
        if not ok and start is not None:
            ranges.append((start, previous))
            start = None
        previous = rate
    if start is not None:
        ranges.append((start, previous))
    return ranges


@dataclass
class ControlRateResult:
    parameters: ParameterSet
    settings: ControlRateSettings
    modes: dict
    cases: list
    recommendation: list
    continuous: dict = field(default_factory=dict)
    passive: dict = field(default_factory=dict)  # the passive car's body (the car: seat) acceleration per band [m/s^2]
    output: str = "body_acc"  # what the bands weigh: the body's acceleration, the car's seat's

    @property
    def output_words(self) -> str:
        """The output in words: "body acceleration", or the car's "seat acceleration"."""
        return OUTPUT_WORDS[self.output]

    def recommended(self, delay: str | None = None) -> list[float]:
        """The recommended rates [Hz]: at every delay studied, or at the delay with this label."""
        if delay is None:
            return [r["rate_hz"] for r in self.recommendation if r["recommended"]]
        return [r["rate_hz"] for r in self.recommendation if r["per_delay"][delay]["recommended"]]

    def worse_than_passive(self, delay: str) -> list[tuple[float, float]]:
        """The ranges of rates whose lines are clear and that are within the continuous loop's ratio at ``delay``,
        but lose the 0-20 Hz benefit or do worse than passive in 20-50 or 50-500 Hz."""
        rates = [r["rate_hz"] for r in self.recommendation]
        flags = [
            r["lines_clear"]
            and r["per_delay"][delay]["within_continuous"]
            and not r["per_delay"][delay]["beats_passive"]
            for r in self.recommendation
        ]
        return rate_ranges(rates, flags)

    def best_against_passive(self, delay: str) -> dict:
        """At ``delay``, the rate with the least excess over passive (the larger of its 20-50 and 50-500 Hz ratios,
        the worst actuator's): ``{"rate_hz", "against_passive": {band: ratio}}``."""
        row = min(
            self.recommendation,
            key=lambda r: max(r["per_delay"][delay]["against_passive"][b] for b in ("20-50", "50-500")),
        )
        return {"rate_hz": row["rate_hz"], "against_passive": row["per_delay"][delay]["against_passive"]}

    def ranges(self, delay: str | None = None) -> list[tuple[float, float]]:
        """The recommended rates as ranges ``(lowest, highest)`` [Hz] (of the rates studied)."""
        rates = [r["rate_hz"] for r in self.recommendation]
        flags = [
            r["recommended"] if delay is None else r["per_delay"][delay]["recommended"] for r in self.recommendation
        ]
        return rate_ranges(rates, flags)

    def delays(self) -> list[str]:
        return list(dict.fromkeys(c.delay for c in self.cases))

    def figure_cases(self) -> list:
        return [c for c in self.cases if c.spectrum is not None]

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
            for c in self.figure_cases()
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
            "method": "exact sampled-data analysis (no simulation)",
            "cases": [
                {
                    "actuator": c.actuator,
                    "rate_hz": c.rate_hz,
                    "delay": c.delay,
                    "delay_s": c.delay_s,
                    "statistics": c.statistics.to_dict(),
                    **({"peaks": c.matches, "predicted_lines": c.lines} if c.spectrum is not None else {}),
                }
                for c in self.cases
            ],
            "recommendation": self.recommendation,
            "recommended_ranges_hz": {d: [list(r) for r in self.ranges(d)] for d in self.delays()},
            "output": self.output,
            f"continuous_loop_{self.output}": self.continuous,
        }


def _exact_statistics(cases: list) -> list:
    """The exact band statistics of a block of cases (top level, picklable, for process pools): a corner's lifted
    loop, the car's harmonic form (:meth:`Case.bands <quartercar.Case.bands>`, ``"sampled"``)."""
    return [case.bands("sampled") if case.is_car else case.sampled().statistics(coherence=False) for case in cases]


def exact_spectrum(case: Case, f_max_hz: float, resolution_hz: float) -> Spectrum:
    """The exact PSD of the body's acceleration (the car's: the seat's) on a uniform grid (the figures, the peaks)."""
    import numpy as np

    f = np.arange(0.0, f_max_hz + resolution_hz / 2, resolution_hz)
    output = case.default_output
    return Spectrum(f, {output: case.psd(output, f, method="sampled")}, 1.0 / resolution_hz)


def run_control_rate_study(
    parameters: ParameterSet | str | None = None,
    settings: ControlRateSettings | None = None,
    executor=None,
    progress: bool | None = False,
) -> ControlRateResult:
    """Run the study; blocks of cases go to ``executor`` (e.g. :func:`quartercar.execution.local_executor`)."""
    s = settings or ControlRateSettings()
    if parameters is None or s.base.is_car:  # the car's parameters are its base case's (a car, not a corner set)
        p = s.base.parameters
    else:
        p = resolve_parameters(parameters)
    output = s.base.default_output
    rates = s.rate_list()
    combos = [(actuator, rate, delay) for actuator in s.actuators for rate in rates for delay in s.delays]
    cases = [s.case(p, actuator, rate, s.delay_s(delay, rate)) for actuator, rate, delay in combos]  # all checked first
    passive_case = s.base.replace(parameters=p, controller=PassiveSpec())
    modal = passive_case.modal() if s.base.is_car else Case(s.model, p).modal()
    modes = {m.label: (m.damped_frequency_hz, m.damping_ratio) for m in modal.modes}
    blocks = [cases[i : i + 25] for i in range(0, len(cases), 25)]
    statistics = [st for block in map_cases(_exact_statistics, blocks, executor, progress, "rates") for st in block]
    results = []
    freqs = {label: f for label, (f, _) in modes.items()}
    figure = {float(r) for r in s.figure_rates}
    for (actuator, rate, delay), case, stats in zip(combos, cases, statistics):
        row = RateCase(actuator, rate, case.loop.delay_s, s.delay_label(delay), stats)
        if any(abs(rate - r) <= 1e-9 * r for r in figure):
            row.spectrum = exact_spectrum(case, s.f_max_hz, s.resolution_hz)
            row.peaks = find_peaks(row.spectrum, output, f_min=20.0, f_max=s.f_max_hz, prominence_db=s.prominence_db)
            row.lines = predicted_lines(rate, freqs, s.f_max_hz)
            row.matches = match_peaks(row.peaks, row.lines, tolerance_hz=max(2.0, 2 * s.resolution_hz))
        results.append(row)
    continuous = {}
    for actuator in s.actuators:  # the references of the exact check: the continuous loop, and the passive car
        bands = s.case(p, actuator).bands("continuous").bands
        continuous[actuator] = {band: bands[band][output] for band in ("20-50", "50-500")}
    passive_bands = passive_case.bands().bands
    passive = {band: passive_bands[band][output] for band in ("0-20", "20-50", "50-500")}
    lines = recommend_rates(rates, modes, s.f_max_hz)
    recommendation = check_measured(lines, results, continuous, s.max_excess, passive, output)
    return ControlRateResult(
        p,
        s,
        {k: {"frequency_hz": f, "damping_ratio": z} for k, (f, z) in modes.items()},
        results,
        recommendation,
        continuous,
        passive,
        output,
    )
