"""A road record: the road velocity held per plant step [m/s], and how it was made."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError, check_finite_number

__all__ = ["RoadInput", "from_displacement", "checked_record", "check_steps"]


@dataclass(frozen=True)
class RoadInput:
    """A road velocity record held per plant step (the engine's disturbance input).

    Attributes
    ----------
    velocity : ndarray, shape (n,)
        Road vertical velocity ``w_j`` [m/s], held over ``[j h, (j + 1) h)``.
    step_s : float
        Plant step ``h`` [s].
    description : dict
        How it was made (method, level, speed, seed, band).
    """

    velocity: np.ndarray
    step_s: float
    description: dict

    def displacement(self) -> np.ndarray:
        """Road displacement ``z_r`` at the step boundaries [m], starting at 0 (length n + 1)."""
        return np.concatenate([[0.0], np.cumsum(self.velocity) * self.step_s])


def from_displacement(z: np.ndarray, step_s: float, description: dict) -> RoadInput:
    """Held velocity ``w_j = (z_{j+1} - z_j) / h``: the displacement is exact at every step boundary."""
    velocity = np.diff(z)
    velocity /= step_s
    return checked_record(velocity, step_s, description)


def checked_record(velocity: np.ndarray, step_s: float, description: dict) -> RoadInput:
    if not (math.isfinite(velocity.sum()) or np.all(np.isfinite(velocity))):  # the sum: one pass, no temporary
        raise InputError(f"road {description.get('method', '')} produced non-finite values; check its settings")
    return RoadInput(velocity, step_s, description)


def check_steps(n_steps: int, step_s: float) -> None:
    if not isinstance(n_steps, (int, np.integer)) or n_steps < 2:
        raise InputError(f"a road needs at least 2 steps, got {n_steps!r}")
    check_finite_number(step_s, "plant step [s]", strictly_positive=True)
