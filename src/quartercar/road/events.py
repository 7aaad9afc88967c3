"""Deterministic road events: bump, pothole, step, sine and swept sine, as road velocity held per plant step."""

from __future__ import annotations

import numpy as np

from ..errors import check_finite_number, unknown_name_error
from ..specs.run import EVENT_KINDS
from .record import RoadInput, check_steps, from_displacement

__all__ = ["event_road"]


def event_road(
    kind: str,
    n_steps: int,
    step_s: float,
    speed_mps: float,
    *,
    height_m: float = 0.05,
    length_m: float = 0.5,
    start_s: float = 0.5,
    frequency_hz: float = 1.0,
    end_frequency_hz: float = 100.0,
    amplitude_m: float = 0.01,
) -> RoadInput:
    """A deterministic road event as held velocity.

    Parameters
    ----------
    kind : {"bump", "pothole", "step", "sine", "swept-sine"}
        ``bump``/``pothole``: a (1 - cos) profile of ``height_m`` (up/down) over ``length_m``;
        ``step``: a rise of ``height_m`` within one plant step; ``sine``: ``amplitude_m`` at
        ``frequency_hz``; ``swept-sine``: logarithmic sweep of displacement amplitude
        ``amplitude_m`` from ``frequency_hz`` to ``end_frequency_hz`` over the record.
    start_s : float
        When the bump, pothole or step begins [s].
    """
    if kind not in EVENT_KINDS:
        raise unknown_name_error("road event", kind, EVENT_KINDS)
    check_steps(n_steps, step_s)
    v = check_finite_number(speed_mps, "speed [m/s]", strictly_positive=True)
    t = np.arange(n_steps + 1) * step_s
    if kind in ("bump", "pothole"):
        duration = check_finite_number(length_m, "length_m", strictly_positive=True) / v
        phase = np.clip((t - start_s) / duration, 0.0, 1.0)
        z = (0.5 * height_m) * (1 - np.cos(2 * np.pi * phase)) * (1 if kind == "bump" else -1)
    elif kind == "step":
        z = np.where(t > start_s, height_m, 0.0)
    elif kind == "sine":
        z = amplitude_m * np.sin(2 * np.pi * frequency_hz * t)
    else:
        f1 = check_finite_number(frequency_hz, "frequency_hz", strictly_positive=True)
        f2 = check_finite_number(end_frequency_hz, "end_frequency_hz", strictly_positive=True)
        total = t[-1]
        rate = np.log(f2 / f1) / total
        z = amplitude_m * np.sin(2 * np.pi * f1 * (np.expm1(rate * t) / rate if rate else t))
    return from_displacement(
        z,
        step_s,
        {
            "method": kind,
            "speed_mps": v,
            "height_m": height_m,
            "length_m": length_m,
            "start_s": start_s,
            "frequency_hz": frequency_hz,
            "end_frequency_hz": end_frequency_hz,
            "amplitude_m": amplitude_m,
        },
    )
