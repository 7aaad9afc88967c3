"""Where a claim not reproduced comes closer: every open choice one at a time, then the nearest combination."""

from __future__ import annotations

import dataclasses

import numpy as np

from ...execution import map_cases
from .choices import AXES, Choices
from .claims import measure
from .evidence import _or_error, continuous_evidence, sampled_evidence
from .result import ClaimResult
from .verdict import scalar, shown, verdict

__all__ = ["sensitivity"]


def sensitivity(open_claims: list, quick: bool, executor) -> None:
    """Each claim not reproduced against every open choice of its groups, one at a time (the continuous loop, or
    the digital loop where the choice acts only there: exact, simulated on short records where the road is not the
    one the exact analysis lifts), and the nearest combination of the continuous-loop choices."""
    if not open_claims:
        return
    duration = 12.0 if quick else 30.0
    continuous: dict = {}
    digital: dict = {}
    for axis, (values, name, on_loop, _) in AXES.items():
        for value in values:
            choices = dataclasses.replace(Choices(), **{name: value})
            if not on_loop:
                continuous[(axis, value)] = _or_error(continuous_evidence, choices)
    groups = {g for r in open_claims for g in r.claim.groups}
    digital_jobs = [
        (axis, value)
        for axis, (values, _, on_loop, group) in AXES.items()
        if on_loop and group in groups
        for value in values
    ]
    if digital_jobs:
        evs = map_cases(
            sampled_evidence,
            [(dataclasses.replace(Choices(), **{AXES[a][1]: v}), duration) for a, v in digital_jobs],
            executor,
        )
        digital = dict(zip(digital_jobs, evs))
    for r in open_claims:
        for axis, (values, _, on_loop, group) in AXES.items():
            if group not in r.claim.groups:
                continue
            rows: list[tuple] = []
            for value in values:
                ev = digital[(axis, value)] if on_loop else continuous[(axis, value)]
                if isinstance(ev, str):  # e.g. the loop is unstable with this choice
                    rows.append((value, ev, "not evaluated", float("inf")))
                    continue
                m = measure(r.claim, ev, sampled=on_loop)["value"]
                vd, dist = verdict(r.claim, m)
                rows.append(
                    (value, scalar(r.claim, m) if scalar(r.claim, m) is not None else shown(r.claim, m), vd, dist)
                )
            r.sensitivity[axis] = rows
        best = [(axis, min(rows, key=lambda row: row[3])) for axis, rows in r.sensitivity.items() if rows]
        best = [(axis, row) for axis, row in best if np.isfinite(row[3])]
        if best:
            axis, row = min(best, key=lambda item: item[1][3])
            r.closest = {
                "choice": f"{axis} = {row[0]}",
                "model": row[1],
                "verdict": row[2],
                "distance_from_published": row[3],
            }
            r.closest.update(_combined(r, best))


def _combined(r: ClaimResult, best: list) -> dict:
    """A greedy search over the LTI axes: add each axis's best value, nearest first, while it brings the
    claim nearer the published value (the nearest combination of choices found)."""
    candidates = sorted(
        ((row[3], AXES[axis][1], row[0]) for axis, row in best if not AXES[axis][2]), key=lambda c: c[0]
    )
    current, distance, shown_value = Choices(), r.distance, shown(r.claim, r.value)
    for _, name, value in candidates:
        trial = dataclasses.replace(current, **{name: value})
        if trial.strut_damping is not None and trial.strut_damping_identity is not None:
            continue  # two readings of the same damper
        ev = _or_error(continuous_evidence, trial)
        if isinstance(ev, str):
            continue
        m = measure(r.claim, ev, sampled=False)["value"]
        vd, dist = verdict(r.claim, m)
        if dist < distance:
            current, distance, shown_value = trial, dist, shown(r.claim, m)
    if current == Choices():
        return {}
    return {
        "combination": current.describe(),
        "combination_model": shown_value,
        "combination_verdict": verdict(r.claim, measure(r.claim, continuous_evidence(current), sampled=False)["value"])[
            0
        ],
        "combination_distance": distance,
    }
