"""Limits applied to each command at its control update (saturation and rate). Imports no numpy."""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import check_finite_number

__all__ = ["ActuatorLimits"]


@dataclass(frozen=True)
class ActuatorLimits:
    """Limits applied to each command at its control update.

    Parameters
    ----------
    force_limit_n : float, optional
        ``|u| <= F_max`` [N].
    rate_limit_n_per_s : float, optional
        ``|u_k - u_{k-1}| <= rate T`` [N/s].
    """

    force_limit_n: float | None = None
    rate_limit_n_per_s: float | None = None

    def __post_init__(self) -> None:
        for name in ("force_limit_n", "rate_limit_n_per_s"):
            if getattr(self, name) is not None:
                check_finite_number(getattr(self, name), name, strictly_positive=True)

    def apply(self, command: float, previous: float, period_s: float) -> float:
        if self.rate_limit_n_per_s is not None:
            step = self.rate_limit_n_per_s * period_s
            command = min(max(command, previous - step), previous + step)
        if self.force_limit_n is not None:
            command = min(max(command, -self.force_limit_n), self.force_limit_n)
        return command

    @property
    def active(self) -> bool:
        return self.force_limit_n is not None or self.rate_limit_n_per_s is not None
