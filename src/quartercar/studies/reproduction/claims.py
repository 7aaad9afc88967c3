"""The published claims as data, and how the model's value of each is measured.

The claims live in ``quartercar/data/claims/published.toml`` (shipped with the package): per claim its text,
the published value and unit, its verdict rule (:mod:`.verdict`), the evidence it rests on (the exact
continuous loop or the sampled loop), a measure function of ``MEASURES`` with its options, and the
groups of open choices that can move it. One measure function per kind of claim.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ...metrics.statistics import compare_variants
from .choices import ACTIVE, PASSIVE
from .evidence import Evidence

__all__ = ["Claim", "CLAIMS", "RULES", "SOURCE", "MEASURES", "measure", "load_claims"]


@dataclass(frozen=True)
class Claim:
    """One published claim: how it is measured and judged.

    ``kind`` (its verdict rule): "signed" (a band change in %), "frequency" [Hz], "bound" (the model's value
    must be below ``published``), "range" (every value inside ``published = (low, high)``) or "qualitative".
    ``source``: "continuous" or "sampled", the evidence the verdict rests on (the continuous loop, or the digital
    loop that runs). ``measure``: a key of
    ``MEASURES``, with its ``options``; ``groups``: the choice groups
    (:data:`~quartercar.studies.reproduction.AXES`) that can move it.
    """

    id: str
    claim: str
    published: Any
    unit: str
    kind: str
    source: str
    explanation: str
    measure: str = ""
    options: dict = field(default_factory=dict)
    groups: tuple = ()


def load_claims() -> tuple[str, dict, tuple[Claim, ...]]:
    """``(source, rules, claims)`` of the claims file."""
    from importlib.resources import files

    from ...tomlfile import tomllib

    data = tomllib.loads((files("quartercar") / "data" / "claims" / "published.toml").read_text(encoding="utf-8"))
    claims = tuple(
        Claim(
            c["id"],
            c["claim"],
            tuple(c["published"]) if isinstance(c["published"], list) else c["published"],
            c["unit"],
            c["rule"],
            c["evidence"],
            c["explanation"],
            c["measure"],
            dict(c.get("options", {})),
            tuple(c["choices"]),
        )
        for c in data["claim"]
    )
    for claim in claims:
        if claim.measure not in MEASURES:
            raise KeyError(f"claim '{claim.id}': no measure '{claim.measure}'")
        if claim.source not in ("continuous", "sampled"):
            raise KeyError(f"claim '{claim.id}': evidence must be 'continuous' or 'sampled', got '{claim.source}'")
        if claim.kind not in data["rules"]:
            raise KeyError(f"claim '{claim.id}': no rule '{claim.kind}'")
    return data["source"], data["rules"], claims


# -- the measure functions ---------------------------------------------------------------------------------------
def _dx(ev: Evidence, variant: str, indicator: str, sampled: bool) -> float:
    stats = ev.sampled if sampled else ev.continuous
    names = PASSIVE if variant.startswith("P") else ACTIVE
    c = compare_variants({n: stats[n].indicators() for n in names})
    return 100.0 * float(c.changes[c.variants.index(variant) - 1, c.indicators.index(indicator)])


def _bode_peak(claim: Claim, ev: Evidence, sampled: bool) -> dict:
    mode = claim.options["mode"]
    return {"value": ev.peaks[claim.options["model"]][mode], "beside": {m: p[mode] for m, p in ev.peaks.items()}}


def _modal_deviation(claim: Claim, ev: Evidence, sampled: bool) -> dict:
    values = {
        f"{model} {label} {what}": 100.0
        * (d["deviation"] if what == "frequency" else d["damping_ratio_model"] / d["damping_ratio_reference"] - 1.0)
        for model, dev in ev.modal_deviation.items()
        for label, d in dev.items()
        for what in ("frequency", "damping ratio")
    }
    worst = max(values, key=lambda k: abs(values[k]))
    return {"value": abs(values[worst]), "beside": values, "worst": worst}


def _largest_change(claim: Claim, ev: Evidence, sampled: bool) -> dict:
    values = {f"dX {v} {ind}": _dx(ev, v, ind, sampled) for v, ind in claim.options["pairs"]}
    worst = max(values, key=lambda k: abs(values[k]))
    return {"value": abs(values[worst]), "beside": values, "worst": worst}


def _band_change(claim: Claim, ev: Evidence, sampled: bool) -> dict:
    variant, indicator = claim.options["variant"], f"body_acc {claim.options['band']}"
    other = _dx(ev, variant, indicator, not sampled) if ev.sampled else None
    return {"value": _dx(ev, variant, indicator, sampled), "beside": {"other method": other}}


def _stats(ev: Evidence, sampled: bool) -> dict:
    return ev.sampled if sampled else ev.continuous


def _lag_effect(claim: Claim, ev: Evidence, sampled: bool) -> dict:
    stats = _stats(ev, sampled)
    return {
        "value": {
            band: 100.0
            * (stats["A-HFM-RB-AD1"].value(band, "body_acc") / stats["A-HFM-RB"].value(band, "body_acc") - 1)
            for band in ("0-20", "20-50", "50-500")
        }
    }


def _force_rms(claim: Claim, ev: Evidence, sampled: bool) -> dict:
    return {"value": {v: _stats(ev, sampled)[v].force_rms for v in ACTIVE}}


def _force_peak(claim: Claim, ev: Evidence, sampled: bool) -> dict:
    return {"value": ev.force.get("peak", float("nan")), "beside": {"99.9th percentile": ev.force.get("p999")}}


def _effort_order(claim: Claim, ev: Evidence, sampled: bool) -> dict:
    stats = _stats(ev, sampled)
    return {"value": {v: stats[v].extra.get("J_u", stats[v].force_rms ** 2) for v in ACTIVE}}


def _mpc_against_lqr(claim: Claim, ev: Evidence, sampled: bool) -> dict:
    if "MPC" not in ev.sampled:
        return {"value": None}
    lqr, mpc = ev.sampled["A-HFM-RB-AD1"], ev.sampled["MPC"]
    return {
        "value": {
            k: {
                "LQR": lqr.value(*b, "body_acc") if b else lqr.force_rms,
                "MPC": mpc.value(*b, "body_acc") if b else mpc.force_rms,
            }
            for k, b in (
                ("body_acc 0-20", ("0-20",)),
                ("body_acc 20-50", ("20-50",)),
                ("body_acc 50-500", ("50-500",)),
                ("force_rms", ()),
            )
        }
    }


def _rate_lines(claim: Claim, ev: Evidence, sampled: bool) -> dict:
    return {"value": ev.rate100 or None}


def _actuator_bandwidth(claim: Claim, ev: Evidence, sampled: bool) -> dict:
    w = ev.choices.case("A-HFM-RB-AD1").actuator.bandwidth_rad_s
    return {"value": w / (2 * np.pi), "beside": {"time constant [ms]": 1e3 / w, "95 % settling [ms]": 3e3 / w}}


#: measure name -> ``measure(claim, evidence, sampled) -> {"value", "beside", ...}``
MEASURES = {
    "bode-peak": _bode_peak,
    "modal-deviation": _modal_deviation,
    "largest-change": _largest_change,
    "band-change": _band_change,
    "lag-effect": _lag_effect,
    "force-rms": _force_rms,
    "force-peak": _force_peak,
    "effort-order": _effort_order,
    "mpc-against-lqr": _mpc_against_lqr,
    "rate-lines": _rate_lines,
    "actuator-bandwidth": _actuator_bandwidth,
}


def measure(claim: Claim, ev: Evidence, sampled: bool | None = None) -> dict:
    """The model's value of ``claim`` from ``ev`` (``sampled``: the digital loop; default the claim's evidence)."""
    sampled = (claim.source == "sampled") if sampled is None else sampled
    if sampled and not ev.sampled:
        sampled = False
    return MEASURES[claim.measure](claim, ev, sampled)


@functools.cache
def _loaded() -> tuple[str, dict, tuple[Claim, ...]]:
    return load_claims()


SOURCE, RULES, CLAIMS = _loaded()
