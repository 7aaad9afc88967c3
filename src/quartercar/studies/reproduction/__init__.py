"""Reproduce the published results claim by claim, with the sensitivity that explains each difference.

Every claim of the source (Zhu, Zhang, Meng, Chen), listed as data in ``quartercar/data/claims/published.toml``
(``claims``), is evaluated under the published settings
(:func:`~quartercar.studies.reproduction.published_case`: plant step 1e-4 s,
LQR at 1 kHz with ZOH, the 300/(s+300) actuator, weights 40, 100, 40, 16, the C-class set, analysis signals
sampled at 1000 Hz), given a verdict by its rule (``verdict``), and, when it is not reproduced, re-evaluated
under every modelling choice the source leaves open (:class:`.choices.Choices`), one at a time and then
combined, to find the nearest (``search``; ``docs/model.md``, "Reproduction"). The source states no speed and
no low-frequency road cut-off: the defaults (20 m/s, n_min = 0.011 cycles/m) are used and shown as choices.

The flow: choices -> evidence (``evidence``) -> a measure per claim (``claims``) -> verdict.
"""

from __future__ import annotations

from .choices import ACTIVE, AXES, PASSIVE, Choices, published_case
from .claims import CLAIMS, Claim, measure
from .evidence import Evidence, continuous_evidence, evidence
from .result import ClaimResult, ReproductionResult, force_road
from .search import sensitivity as _sensitivity
from .verdict import published_text, shown, verdict

__all__ = [
    "Choices",
    "Claim",
    "CLAIMS",
    "AXES",
    "PASSIVE",
    "ACTIVE",
    "Evidence",
    "ClaimResult",
    "ReproductionResult",
    "continuous_evidence",
    "evidence",
    "measure",
    "verdict",
    "shown",
    "published_text",
    "published_case",
    "reproduce",
]


def reproduce(
    quick: bool = False,
    executor=None,
    sensitivity: bool = True,
    log=None,
    duration_s: float | None = None,
) -> ReproductionResult:
    """Every claim under the published settings, and the sensitivity of each one not reproduced.

    The digital loops are exact; what is simulated (the MPC, the force record whose peak is claimed, a choice of
    another road synthesis) lasts 20 s with ``quick`` (100 s otherwise; 12 s and 30 s for the choices);
    ``duration_s`` sets the published settings' records instead (the study passes its own).
    """
    import time

    start = time.perf_counter()
    note = log or (lambda text: None)
    published = published_case()
    duration = duration_s if duration_s is not None else 20.0 if quick else published.run.duration_s
    seed = published.run.seed
    note(f"published settings: exact, and 2 simulated runs of {duration:g} s (the MPC, the LQR's force record)")
    base = evidence(Choices(), duration, seed, executor)
    results = []
    for claim in CLAIMS:
        m = measure(claim, base)
        v, d = verdict(claim, m["value"])
        results.append(ClaimResult(claim, m["value"], v, d, m.get("beside", {})))
    if sensitivity:
        note("sensitivity: every open choice, exact where the loop is linear, simulated otherwise")
        _sensitivity([r for r in results if r.verdict != "reproduced"], quick, executor)
    force_claim = next(c for c in CLAIMS if c.measure == "force-rms")
    w, road = published.actuator.bandwidth_rad_s, published.roughness
    settings = {
        "plant_step_s": published.loop.plant_step_s,
        "control_rate_hz": published.loop.control_rate_hz,
        "actuator": f"{w:g}/(s+{w:g})",
        "lqr_weights": list(published.controller.weights),  # type: ignore[attr-defined]
        "parameters": published.parameters.name,
        "road": road.label,
        "speed_mps": road.speed_mps,
        "n_min_cycles_per_m": road.n_min,
        "analysis": Choices().analysis,
        "seed": seed,
        "duration_s": duration,
        "tire_contact": "point contact, as in the source ([road] enveloping = none)",
        "note": "speed and n_min are not stated by the source: the study's defaults",
    }
    return ReproductionResult(results, settings, force_road(base, force_claim), time.perf_counter() - start)
