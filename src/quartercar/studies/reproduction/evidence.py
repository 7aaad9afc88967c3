"""The evidence the claims are judged on, for one set of :class:`~.choices.Choices`: the exact continuous loop of
every published variant, and their digital loops: exact (the lifted sampled-data loop, through the record the
analysis takes) on the engine's white-velocity road, simulated on another road, with the simulated MPC and the
force record of A-HFM-RB-AD1 (a peak is a property of a record)."""

from __future__ import annotations

import dataclasses
import warnings
from dataclasses import dataclass, field

import numpy as np

from ...case import Case
from ...errors import RoadModelWarning
from ...execution import map_cases
from .choices import _MODEL, ACTIVE, PASSIVE, Choices

__all__ = ["Evidence", "RECORDS", "continuous_evidence", "evidence", "sampled_evidence"]

#: Choices.analysis -> the record the digital loop's metrics come from: (rate [Hz], anti-alias) or the plant rate
RECORDS = {"10 kHz": None, "1 kHz anti-aliased": (1000.0, True), "1 kHz sampled": (1000.0, False)}


@dataclass
class Evidence:
    """What the claims are judged on, for one set of choices."""

    choices: Choices
    continuous: dict  # variant -> BandStatistics (continuous loop, exact)
    peaks: dict  # model -> {"body", "wheel", "ring"} Bode peak of body_acc / road velocity [Hz]
    modal_deviation: dict  # "hfm-rt" | "hfm-rb" -> the deviations of modal_deviation
    sampled: dict = field(default_factory=dict)  # variant (and "MPC") -> BandStatistics of the digital loop
    force: dict = field(default_factory=dict)  # "peak", "p999" [N] of A-HFM-RB-AD1's record, "seed"
    rate100: dict = field(default_factory=dict)  # the 100 Hz loop: largest peak, matched share above 100 Hz


def _bode_peaks(case: Case) -> dict:
    """Peaks of |body_acc / road velocity| in 0.5-3, 5-30 and 50-200 Hz [Hz] (the source's Figure 2)."""
    out = {}
    for label, (f1, f2) in {"body": (0.5, 3.0), "wheel": (5.0, 30.0), "ring": (50.0, 200.0)}.items():
        f = np.linspace(f1, f2, 4001)
        h = np.abs(case.frequency_response("body_acc", f).response["body_acc"])
        i = int(np.argmax(h))
        out[label] = float(f[i]) if 0 < i < f.size - 1 else float("nan")  # an edge maximum is no peak
    return out


def continuous_evidence(choices: Choices) -> Evidence:
    """The exact continuous-loop evidence of one set of choices: milliseconds."""
    from ...analysis.modal import modal_deviation

    cases = {v: choices.case(v) for v in PASSIVE + ACTIVE}
    continuous = {v: c.bands("continuous") for v, c in cases.items()}  # the claims of the continuous model
    peaks = {_MODEL[v[2:]]: _bode_peaks(c) for v, c in cases.items() if v in PASSIVE}  # by the published model
    modal = {v: cases[v].modal() for v in PASSIVE}
    deviation = {_MODEL[v[2:]]: modal_deviation(modal["P-LFM"], modal[v]) for v in ("P-HFM-RT", "P-HFM-RB")}
    return Evidence(choices, continuous, peaks, deviation)


def _exact(choices: Choices, variant: str):
    """The exact statistics of a variant's digital loop, through the record of ``choices.analysis``; ``J_u`` the
    expectation of ``int u^2 dt`` over the published record after its transient."""
    case = choices.case(variant)
    record = RECORDS[choices.analysis]
    loop = case.sampled().decimate(*record) if record else case.sampled()
    stats = loop.statistics(settings={"method": f"sampled (exact), {choices.analysis}"})
    stats.extra["J_u"] = stats.force_rms**2 * (case.run.duration_s - case.run.transient_s)
    return stats


def _simulated(job: tuple) -> dict:
    """One simulated digital loop (top level, picklable): its statistics through the analysis record, and the force
    record's figures."""
    choices, variant, duration_s, seed, controller = job
    with warnings.catch_warnings():  # said once by the parent (a worker would print it once per run)
        warnings.simplefilter("ignore", RoadModelWarning)
        run = choices.case(variant, duration_s, seed, controller).simulate()
    record = RECORDS[choices.analysis]
    statistics = (run.decimate(*record) if record else run).metrics()
    force = np.abs(run.steady("force"))
    return {"statistics": statistics, "force_peak": float(force.max()), "force_p999": float(np.percentile(force, 99.9))}


def _rate100(choices: Choices) -> dict:
    """A-HFM-RB-AD1 at a 100 Hz control rate: the peaks of its exact body-acceleration PSD above 20 Hz (0.25 Hz
    grid) against the predicted lines. The exact PSD has no estimation scatter: a maximum 3 dB above its
    surroundings is a resonance (the ring's stands 5.9 dB above the valley toward the wheel-hop slope)."""
    from ...metrics.spectra import find_peaks
    from ..control_rate import exact_spectrum, match_peaks, predicted_lines

    case = dataclasses.replace(choices, control_rate_hz=100.0).case("A-HFM-RB-AD1")
    peaks = find_peaks(exact_spectrum(case, 500.0, 0.25), "body_acc", f_min=20.0, f_max=500.0, prominence_db=3.0)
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
    digital: bool = True,
    mpc: bool = True,
    rate100: bool = True,
) -> Evidence:
    """The full evidence: the continuous loops, and (``digital``) the digital loop of every variant, exact on the
    white-velocity road (simulated on another), with the simulated force record of A-HFM-RB-AD1, the simulated
    MPC (``mpc``) and the exact 100 Hz loop (``rate100``). Simulations last ``duration_s`` with ``seed``."""
    ev = continuous_evidence(choices)
    if not digital:
        return ev
    exact = choices.road_method == "white-velocity"  # the road the exact analysis lifts
    if exact:
        ev.sampled = {v: _exact(choices, v) for v in PASSIVE + ACTIVE}
    jobs = [(choices, v, duration_s, seed, "") for v in (("A-HFM-RB-AD1",) if exact else PASSIVE + ACTIVE)]
    if mpc:
        jobs.append((choices, "A-HFM-RB-AD1", duration_s, seed, "mpc"))
    for (_, variant, _, _, controller), run in zip(jobs, map_cases(_simulated, jobs, executor)):
        if controller or not exact:
            ev.sampled["MPC" if controller else variant] = run["statistics"]
        if variant == "A-HFM-RB-AD1" and not controller:
            ev.force = {"peak": run["force_peak"], "p999": run["force_p999"], "seed": seed, "duration_s": duration_s}
    if rate100:
        ev.rate100 = _rate100(choices)
    return ev


def _or_error(function, *args):
    """``function(*args)``, or the message of the :class:`InputError` it raises (an unstable loop, say)."""
    from ...errors import InputError

    try:
        return function(*args)
    except InputError as exc:
        return f"not evaluated: {exc}"


def sampled_evidence(job: tuple):
    """The digital-loop evidence of one choice (top level, picklable); short simulated records."""
    choices, duration = job
    return _or_error(evidence, choices, duration, 1, None, True, False, False)
