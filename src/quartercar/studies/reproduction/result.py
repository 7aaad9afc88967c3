"""What the reproduction gives: per claim the model's value, the verdict and its sensitivity to the open choices."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from .choices import ACTIVE
from .claims import Claim
from .evidence import Evidence
from .verdict import published_text, shown

__all__ = ["ClaimResult", "ReproductionResult", "force_road"]


@dataclass
class ClaimResult:
    claim: Claim
    value: Any
    verdict: str
    distance: float
    beside: dict
    sensitivity: dict = field(default_factory=dict)  # axis -> [(value, model value, verdict, distance)]
    closest: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        c = self.claim
        return {
            "id": c.id,
            "claim": c.claim,
            "published": published_text(c),
            "model": shown(c, self.value),
            "unit": c.unit,
            "verdict": self.verdict,
            "explanation": c.explanation,
            "closest": self.closest,
            "source": "continuous loop (exact)" if c.source == "continuous" else "digital loop",
            "value": self.value,
            "beside": self.beside,
            "sensitivity": {
                axis: [{"choice": v, "model": m, "verdict": vd} for v, m, vd, _ in rows]
                for axis, rows in self.sensitivity.items()
            },
        }


@dataclass
class ReproductionResult:
    claims: list
    settings: dict
    force_road: dict
    runtime_s: float = 0.0

    def to_dict(self) -> dict:
        return {
            "claims": [c.to_dict() for c in self.claims],
            "settings": self.settings,
            "force_road": self.force_road,
            "runtime_s": self.runtime_s,
        }

    def frame(self):
        import pandas as pd

        rows = [
            {k: v for k, v in c.to_dict().items() if k in ("id", "claim", "published", "model", "verdict", "source")}
            for c in self.claims
        ]
        return pd.DataFrame(rows).set_index("id")

    def not_reproduced(self) -> list:
        return [c for c in self.claims if c.verdict != "reproduced"]


def force_road(ev: Evidence, claim: Claim) -> dict:
    """Which roughness puts all four RMS forces in the published range at the study's speed.

    At a fixed speed the force is exactly proportional to sqrt(G_d(n0)) (a linear loop driven by a road of
    fixed shape), so one roughness range exists or none does; the speed also moves the road's cut-off
    ``n_min v``, so speed and roughness are confounded only approximately (the speed axis shows it).
    """
    low, high = claim.published
    forces = {v: ev.continuous[v].force_rms for v in ACTIVE}
    lo = max((low / f) ** 2 for f in forces.values())
    hi = min((high / f) ** 2 for f in forces.values())
    road = ev.choices.case("A-LFM").roughness
    return {
        "forces_n": forces,
        "gd_n0_now_m3": road.gd_n0,
        "speed_mps": road.speed_mps,
        "allowed": lo <= hi,
        "gd_n0_range_m3": [lo * road.gd_n0, hi * road.gd_n0] if lo <= hi else None,
        "spread": max(forces.values()) / min(forces.values()),
        "published_spread": high / low,
    }
