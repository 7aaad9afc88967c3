"""The "Key findings" of the published study: sentences generated from its own numbers.

Each finding is a :class:`Finding`: the sentence and the numbers it states, taken from the study's
tables (a test checks that they are the tables' numbers), so that a reader who stops after the first
screen has the answer with the evidence. Each says what it found in plain words first ("the rigid-ring tire
adds 193 % of body acceleration in 50-500 Hz"), the variant codes and methods after, in parentheses.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..studies.published import StudyResult

__all__ = ["Finding", "key_findings"]


@dataclass(frozen=True)
class Finding:
    """A sentence and the numbers it states (name -> value, in the units of the sentence)."""

    text: str
    numbers: dict = field(default_factory=dict)


def _value(comparison, variant: str, indicator: str) -> float:
    return float(comparison.values[comparison.variants.index(variant), comparison.indicators.index(indicator)])


def _change(comparison, variant: str, indicator: str) -> float:
    """dX of ``variant`` [%]."""
    return 100.0 * float(
        comparison.changes[comparison.variants.index(variant) - 1, comparison.indicators.index(indicator)]
    )


def _modes(result: StudyResult) -> Finding:
    """The modal claim as the reproduction judges it: frequencies and damping ratios of the body and wheel modes."""
    lfm = {m.label: m.damped_frequency_hz for m in result.modal["lfm"].modes}
    deviations = {
        (model, label, what): 100.0
        * (d["deviation"] if what == "frequency" else d["damping_ratio_model"] / d["damping_ratio_reference"] - 1.0)
        for model, dev in result.modal_deviation.items()
        for label, d in dev.items()
        if label in ("body", "wheel")
        for what in ("frequency", "damping ratio")
    }

    def worst(what: str) -> tuple:
        key = max((k for k in deviations if k[2] == what), key=lambda k: abs(deviations[k]))
        return key, deviations[key]

    (f_key, f_dev), (z_key, z_dev) = worst("frequency"), worst("damping ratio")
    broken = [
        f"the {label} {what} of {model.upper()} ({value:+.1f} %)"
        for (model, label, what), value in (((f_key), f_dev), ((z_key), z_dev))
        if abs(value) >= 3.0
    ]
    verdict = (
        "the published 'below 3 %' holds"
        if not broken
        else "the published 'below 3 %' does not hold for " + " and ".join(broken)
    )
    text = (
        f"The body bounces at {lfm['body']:.3g} Hz and the wheel hops at {lfm['wheel']:.3g} Hz; the rigid-ring tire "
        f"and the top-mount bushing move these by at most {f_dev:+.1f} % in frequency (the {f_key[1]} mode) and "
        f"{z_dev:+.1f} % in damping (the {z_key[1]} mode): {verdict} (the LFM's modes; the deviations of "
        f"{' and '.join(dict.fromkeys(k[0].upper() for k in (f_key, z_key)))})."
    )
    return Finding(
        text,
        {
            "body_hz": lfm["body"],
            "wheel_hz": lfm["wheel"],
            "frequency_deviation_percent": f_dev,
            "damping_ratio_deviation_percent": z_dev,
        },
    )


def _more_or_less(change: float) -> str:
    """``+193.0`` [%] as "adds 193.0 %", ``-12.0`` as "removes 12.0 %"."""
    return f"{'adds' if change >= 0 else 'removes'} {abs(change):.1f} %"


def _structure(result: StudyResult, variant: str, what: str, against: str) -> Finding:
    c = result.passive
    mid, high = _change(c, variant, "body_acc 20-50"), _change(c, variant, "body_acc 50-500")
    worst = max((i for i in c.indicators if i.endswith("0-20")), key=lambda i: abs(_change(c, variant, i)))
    low = abs(_change(c, variant, worst))
    text = (
        f"{what} {_more_or_less(high)} of body acceleration in 50-500 Hz and {_more_or_less(mid)} in 20-50 Hz, "
        f"and changes ride and road holding (0-20 Hz) by at most {low:.1f} % ({worst.split()[0]}) "
        f"(passive car, exact; {variant} against {against}, dX relative to P-LFM)."
    )
    return Finding(text, {"dX 20-50 [%]": mid, "dX 50-500 [%]": high, "max |dX| 0-20 [%]": low})


def _percent(new: float, old: float) -> float:
    return 100.0 * (new - old) / old


def _control(result: StudyResult) -> Finding:
    p, a = result.exact["P-HFM-RB"], result.exact["A-HFM-RB"]
    low = (p.value("0-20", "body_acc"), a.value("0-20", "body_acc"))
    high = (p.value("50-500", "body_acc"), a.value("50-500", "body_acc"))
    text = (
        f"Active control with an ideal actuator takes the 0-20 Hz body acceleration from {low[0]:.3g} to "
        f"{low[1]:.3g} m/s^2 ({_percent(low[1], low[0]):+.0f} %) and the 50-500 Hz from {high[0]:.3g} to "
        f"{high[1]:.3g} m/s^2 ({_percent(high[1], high[0]):+.0f} %) (LQR, exact; A-HFM-RB against P-HFM-RB)."
    )
    return Finding(text, {"passive 0-20": low[0], "lqr 0-20": low[1], "passive 50-500": high[0], "lqr 50-500": high[1]})


def _lag(result: StudyResult) -> Finding:
    a, d = result.exact["A-HFM-RB"], result.exact["A-HFM-RB-AD1"]
    mid = (a.value("20-50", "body_acc"), d.value("20-50", "body_acc"))
    high = (a.value("50-500", "body_acc"), d.value("50-500", "body_acc"))
    bandwidth = result.settings.actuator_bandwidth_rad_s
    text = (
        f"A real actuator, which lags ({bandwidth:g} rad/s), takes the body acceleration from {mid[0]:.3g} to "
        f"{mid[1]:.3g} m/s^2 in 20-50 Hz and from {high[0]:.3g} to {high[1]:.3g} m/s^2 in 50-500 Hz "
        f"({_percent(high[1], high[0]):+.0f} %), at an RMS force of {d.force_rms:.0f} N (exact; A-HFM-RB-AD1 "
        "against A-HFM-RB)."
    )
    return Finding(
        text,
        {
            "lqr 20-50": mid[0],
            "ad1 20-50": mid[1],
            "lqr 50-500": high[0],
            "ad1 50-500": high[1],
            "ad1 force_rms": d.force_rms,
        },
    )


def _sampled(result: StudyResult) -> Finding:
    """The digital loop against its continuous counterpart, exact both (and the simulation's estimate)."""
    exact, continuous = result.exact["A-HFM-RB-AD1"], result.continuous["A-HFM-RB-AD1"]
    values = (continuous.value("50-500", "body_acc"), exact.value("50-500", "body_acc"))
    s = result.settings
    text = (
        f"The digital controller at {s.control_rate_hz:g} Hz with held commands gives {values[1]:.3g} m/s^2 of "
        f"50-500 Hz body acceleration against {values[0]:.3g} m/s^2 for the same law run continuously "
        f"({_percent(values[1], values[0]):+.0f} %; exact, A-HFM-RB-AD1)"
        + (
            f"; the {s.duration_s:g} s simulation (seed {s.seed}) gives "
            f"{result.time_domain['A-HFM-RB-AD1'].value('50-500', 'body_acc'):.3g} m/s^2."
            if result.time_domain
            else "."
        )
    )
    return Finding(text, {"continuous 50-500": values[0], "sampled 50-500": values[1]})


def _mpc(result: StudyResult) -> Finding:
    lqr, mpc = result.controllers["LQR"], result.controllers["MPC"]
    text = (
        f"Model predictive control gives {mpc.value('0-20', 'body_acc'):.3g} m/s^2 in 0-20 Hz and "
        f"{mpc.value('50-500', 'body_acc'):.3g} m/s^2 in 50-500 Hz against {lqr.value('0-20', 'body_acc'):.3g} and "
        f"{lqr.value('50-500', 'body_acc'):.3g} m/s^2 for LQR, at an RMS force of {mpc.force_rms:.0f} N against "
        f"{lqr.force_rms:.0f} N (time domain; MPC and the emulated LQR on HFM-RB-AD1)."
    )
    return Finding(
        text,
        {
            "mpc 0-20": mpc.value("0-20", "body_acc"),
            "mpc 50-500": mpc.value("50-500", "body_acc"),
            "lqr 0-20": lqr.value("0-20", "body_acc"),
            "lqr 50-500": lqr.value("50-500", "body_acc"),
            "mpc force_rms": mpc.force_rms,
            "lqr force_rms": lqr.force_rms,
        },
    )


def _rates(result: StudyResult) -> Finding:
    from .control_rate import recommendation_sentence

    rate = result.control_rate
    text = recommendation_sentence(rate).split(". ")[0] + (
        f" (modulation lines clear of the modes, at most x{rate.settings.max_excess:g} the continuous loop's "
        "20-50 and 50-500 Hz body acceleration, and better than the passive car)."
    )
    return Finding(text, {"recommended_ranges_hz": rate.ranges()})


def key_findings(result: StudyResult) -> list[Finding]:
    """5-8 findings of the study, each with the numbers it states."""
    findings = [
        _modes(result),
        _structure(result, "P-HFM-RT", "The rigid-ring tire", "P-LFM"),
        _structure(result, "P-HFM-RB", "The top-mount bushing", "P-HFM-RT"),
        _control(result),
        _lag(result),
    ]
    findings.append(_sampled(result))
    if result.time_domain:
        findings.append(_mpc(result))
    if result.control_rate is not None:
        findings.append(_rates(result))
    if result.reproduction is not None:
        findings.append(_reproduction(result))
    if len(findings) > 8:  # at most 8: the sampled-loop figure is in the tables, and in the lag finding's terms
        findings.remove(next(f for f in findings if f.text.startswith("The digital controller at")))
    return findings


def _reproduction(result: StudyResult) -> Finding:
    rows = [c.to_dict() for c in result.reproduction.claims]
    missed = [r for r in rows if r["verdict"] != "reproduced"]
    text = (
        f"Of {len(rows)} published claims, {len(rows) - len(missed)} are reproduced at the published settings "
        f"(the reproduction's own verdicts, as 'quartercar reproduce' gives them); "
        + "; ".join(
            f"{r['id']} {r['verdict']} (published {r['published']}, model {r['model']})"
            for r in missed
            if r["verdict"] == "contradicted"
        )
        + (f"; {sum(r['verdict'] != 'contradicted' for r in missed)} more differ" if missed else "")
        + " (Reproduction section; 'quartercar reproduce' adds the sensitivity of each)."
    )
    return Finding(text, {"claims": len(rows), "reproduced": len(rows) - len(missed)})
