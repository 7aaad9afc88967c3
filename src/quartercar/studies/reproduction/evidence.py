"""The evidence the claims are judged on: the exact continuous loop of every published variant, and their sampled
loops (with the MPC and the 100 Hz control rate), for one set of :class:`~.choices.Choices`."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np

from ...case import Case
from ...execution import map_cases
from .choices import ACTIVE, PASSIVE, Choices

__all__ = ["Evidence", "analytic_evidence", "evidence", "timed_evidence"]


@dataclass
class Evidence:
    """What the claims are judged on, for one set of choices."""

    choices: Choices
    analytic: dict  # variant -> BandStatistics (continuous loop, exact)
    peaks: dict  # model -> {"body", "wheel", "ring"} Bode peak of body_acc / road velocity [Hz]
    modal_deviation: dict  # "hfm-rt" | "hfm-rb" -> the deviations of modal_deviation
    timed: dict = field(default_factory=dict)  # variant (and "MPC") -> BandStatistics of the sampled loop
    force: dict = field(default_factory=dict)  # "peak", "p999" [N] of A-HFM-RB-AD1, "seed"
    rate100: dict = field(default_factory=dict)  # the 100 Hz run: largest peak, matched share above 100 Hz


def _bode_peaks(case: Case) -> dict:
    """Peaks of |body_acc / road velocity| in 0.5-3, 5-30 and 50-200 Hz [Hz] (the source's Figure 2)."""
    out = {}
    for label, (f1, f2) in {"body": (0.5, 3.0), "wheel": (5.0, 30.0), "ring": (50.0, 200.0)}.items():
        f = np.linspace(f1, f2, 4001)
        h = np.abs(case.frequency_response("body_acc", f).response["body_acc"])
        i = int(np.argmax(h))
        out[label] = float(f[i]) if 0 < i < f.size - 1 else float("nan")  # an edge maximum is no peak
    return out


def analytic_evidence(choices: Choices) -> Evidence:
    """The exact (continuous-loop) evidence of one set of choices: milliseconds."""
    from ...analysis.modal import modal_deviation

    cases = {v: choices.case(v) for v in PASSIVE + ACTIVE}
    analytic = {v: c.bands("continuous") for v, c in cases.items()}  # the claims of the continuous model
    peaks = {c.model: _bode_peaks(c) for v, c in cases.items() if v in PASSIVE}
    modal = {v: cases[v].modal() for v in PASSIVE}
    deviation = {cases[v].model: modal_deviation(modal["P-LFM"], modal[v]) for v in ("P-HFM-RT", "P-HFM-RB")}
    return Evidence(choices, analytic, peaks, deviation)


def _timed_run(job: tuple) -> dict:
    """One sampled-loop run (top level, picklable): statistics per analysis, and the force record's figures."""
    choices, variant, duration_s, seed, controller = job
    run = choices.case(variant, duration_s, seed, controller).simulate()
    out = {
        "10 kHz": run.metrics(),
        "1 kHz anti-aliased": run.decimate(1000, True).metrics(),
        "1 kHz sampled": run.decimate(1000, False).metrics(),
    }
    force = np.abs(run.steady("force"))
    return {"statistics": out, "force_peak": float(force.max()), "force_p999": float(np.percentile(force, 99.9))}


def _rate100_run(job: tuple) -> dict:
    """A-HFM-RB-AD1 at a 100 Hz control rate: the body-acceleration peaks above 20 Hz against the lines."""
    from ...metrics.spectra import find_peaks, welch_psd
    from ..control_rate import match_peaks, predicted_lines

    choices, duration_s, seed = job
    case = dataclasses.replace(choices, control_rate_hz=100.0).case("A-HFM-RB-AD1", duration_s, seed)
    run = case.simulate()
    spectrum = welch_psd({"body_acc": run.steady("body_acc")}, run.sample_rate_hz, 1.0)
    peaks = find_peaks(spectrum, "body_acc", f_min=20.0, f_max=500.0)
    modes = {m.label: m.damped_frequency_hz for m in Case("hfm-rb", case.parameters).modal().modes}
    matches = match_peaks(peaks, predicted_lines(100.0, modes), tolerance_hz=2.0)
    largest = max(peaks, key=lambda p: p["psd"]) if peaks else None
    above = [m for m in matches if m["frequency_hz"] > 100.0]
    return {
        "largest_hz": largest["frequency_hz"] if largest else float("nan"),
        "ring_hz": modes.get("ring"),
        "matched_above_100": sum(m["matched"] for m in above),
        "peaks_above_100": len(above),
    }


def evidence(
    choices: Choices,
    duration_s: float = 100.0,
    seed: int = 1,
    executor=None,
    time_domain: bool = True,
    mpc: bool = True,
    rate100: bool = True,
) -> Evidence:
    """The full evidence: exact, and the sampled loop of every variant (and the MPC, and the 100 Hz run)."""
    ev = analytic_evidence(choices)
    if not time_domain:
        return ev
    jobs = [(choices, v, duration_s, seed, "") for v in PASSIVE + ACTIVE]
    if mpc:
        jobs.append((choices, "A-HFM-RB-AD1", duration_s, seed, "mpc"))
    runs = map_cases(_timed_run, jobs, executor)
    for (_, variant, _, _, controller), run in zip(jobs, runs):
        ev.timed["MPC" if controller else variant] = run["statistics"][choices.analysis]
        if variant == "A-HFM-RB-AD1" and not controller:
            ev.force = {"peak": run["force_peak"], "p999": run["force_p999"], "seed": seed, "duration_s": duration_s}
    if rate100:
        ev.rate100 = _rate100_run((choices, min(duration_s, 60.0), seed))
    return ev


def _or_error(function, *args):
    """``function(*args)``, or the message of the :class:`InputError` it raises (an unstable loop, say)."""
    from ...errors import InputError

    try:
        return function(*args)
    except InputError as exc:
        return f"not evaluated: {exc}"


def timed_evidence(job: tuple):
    """The sampled-loop evidence of one choice (top level, picklable); short records."""
    choices, duration = job
    return _or_error(evidence, choices, duration, 1, None, True, False, False)
