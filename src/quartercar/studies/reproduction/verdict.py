"""The verdict on a claim: its rule (from the claims file's ``[rules]``) applied to the model's value, and how
both are shown.

Signed band changes are *reproduced* within max(3 percentage points, 15 % of the published value),
*contradicted* when the signs differ and the model is more than 1 point from zero, else *differ*; frequencies
are reproduced within 3 %; bounds and ranges inside; a qualitative claim when every part of it holds in the
numbers that decide it (one rule per measure).
"""

from __future__ import annotations

import numpy as np

from .claims import RULES, Claim

__all__ = ["verdict", "shown", "published_text", "scalar"]


def _by_checks(checks: list) -> tuple[str, float]:
    """All the claim's parts hold: reproduced; none: contradicted; some: differs (partly)."""
    if all(checks):
        return "reproduced", 0.0
    if not any(checks):
        return "contradicted", float(len(checks))
    return "differs (partly)", float(len(checks) - sum(checks))


def _lag_effect(value) -> tuple[str, float]:
    raised = [b for b, c in value.items() if c > 0]
    most = max(value, key=lambda b: value[b])
    if len(raised) == 3 and most == "50-500":
        return "reproduced", 0.0
    return ("contradicted", 2.0) if not raised else ("differs (partly)", 1.0)


def _effort_order(j) -> tuple[str, float]:
    return _by_checks([j["A-HFM-RT"] > j["A-LFM"], j["A-HFM-RB"] > j["A-HFM-RT"], j["A-HFM-RB-AD1"] < j["A-HFM-RB"]])


def _mpc_against_lqr(v) -> tuple[str, float]:
    better = v["body_acc 0-20"]["MPC"] < v["body_acc 0-20"]["LQR"]
    stronger = v["force_rms"]["MPC"] > v["force_rms"]["LQR"]
    similar = all(abs(v[k]["MPC"] / v[k]["LQR"] - 1) <= 0.2 for k in ("body_acc 20-50", "body_acc 50-500"))
    return _by_checks([better, stronger, similar])


def _rate_lines(value) -> tuple[str, float]:
    near = abs(value["largest_hz"] - value["ring_hz"]) <= 0.1 * value["ring_hz"]
    lines = value["peaks_above_100"] > 0 and value["matched_above_100"] >= 0.8 * value["peaks_above_100"]
    return ("reproduced", 0.0) if near and lines else ("differs (partly)", 1.0) if near or lines else ("differs", 2.0)


#: The rule of each qualitative claim, by its measure.
_QUALITATIVE = {
    "lag-effect": _lag_effect,
    "effort-order": _effort_order,
    "mpc-against-lqr": _mpc_against_lqr,
    "rate-lines": _rate_lines,
}


def verdict(claim: Claim, value) -> tuple[str, float]:
    """``(verdict, distance)``: the claim's rule; the distance ranks choices (0 inside)."""
    pub, rule = claim.published, RULES[claim.kind]
    if value is None or (isinstance(value, float) and not np.isfinite(value)):
        return "not evaluated", float("inf")
    if claim.kind == "signed":
        distance = abs(value - pub)
        if distance <= max(rule["points"], rule["relative"] * abs(pub)):
            return "reproduced", distance
        if np.sign(value) != np.sign(pub) and abs(value) > rule["contradicted_beyond_points"]:
            return "contradicted", distance
        return "differs", distance
    if claim.kind == "frequency":
        distance = abs(value - pub) / pub
        return ("reproduced" if distance <= rule["relative"] else "differs"), distance
    if claim.kind == "bound":
        return ("reproduced" if value < pub else "differs"), max(0.0, value - pub)
    if claim.kind == "range":
        low, high = pub
        distance = max(max(low - v, v - high, 0.0) for v in value.values())
        return ("reproduced" if distance == 0 else "differs"), distance
    return _QUALITATIVE[claim.measure](value)


def shown(claim: Claim, value) -> str:
    """The model's value as the table shows it."""
    if value is None:
        return "-"
    if claim.kind == "signed":
        return f"{value:+.1f} %"
    if claim.kind == "frequency":
        return f"{value:.3g} Hz"
    if claim.kind == "bound":
        return f"{value:.3g} {claim.unit}"
    if claim.kind == "range":
        return f"{min(value.values()):.0f} to {max(value.values()):.0f} N"
    if claim.measure == "lag-effect":
        return ", ".join(f"{b} Hz {c:+.0f} %" for b, c in value.items())
    if claim.measure == "effort-order":
        return ", ".join(f"{k} {v:.3g}" for k, v in value.items()) + " N^2 s"
    if claim.measure == "mpc-against-lqr":
        return "; ".join(f"{k}: MPC {v['MPC']:.3g}, LQR {v['LQR']:.3g}" for k, v in value.items())
    if claim.measure == "rate-lines":
        return (
            f"largest peak {value['largest_hz']:.1f} Hz (ring {value['ring_hz']:.1f} Hz); "
            f"{value['matched_above_100']} of {value['peaks_above_100']} peaks above 100 Hz on |k f_c +- f_m|"
        )
    return str(value)


def published_text(claim: Claim) -> str:
    if claim.kind == "signed":
        return f"{claim.published:+.1f} %"
    if claim.kind == "frequency":
        return f"{claim.published:g} Hz"
    if claim.kind == "bound":
        return f"< {claim.published:g} {claim.unit}"
    if claim.kind == "range":
        return f"{claim.published[0]:g} to {claim.published[1]:g} {claim.unit}"
    return "qualitative"


def scalar(claim: Claim, value) -> float | None:
    """A number to plot against a choice (None for qualitative claims)."""
    if claim.kind in ("signed", "frequency", "bound"):
        return float(value) if value is not None else None
    if claim.kind == "range" and value:
        return float(max(value.values()))
    return None


def judge_continuous(evidence: dict) -> list[dict]:
    """Every claim judged on the continuous loop under each of several choices: ``evidence`` is ``{label: Evidence}``;
    per claim ``{"id", "claim", label: {"value", "verdict"}, ...}`` (the study's sections on the road and the tire)."""
    from .claims import CLAIMS, measure

    rows = []
    for claim in CLAIMS:
        if claim.source != "continuous":
            continue
        row: dict = {"id": claim.id, "claim": claim.claim}
        for label, ev in evidence.items():
            value = measure(claim, ev)["value"]
            row[label] = {"value": shown(claim, value), "verdict": verdict(claim, value)[0]}
        rows.append(row)
    return rows
