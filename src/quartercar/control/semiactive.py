"""Semi-active (ECS) damper control: skyhook, groundhook and hybrid (``docs/model.md``, "Controllers beyond LQR").

Two parts with one job each:

* a **damper law** (:class:`DamperLaw`, or any object with the same two methods) requests a damper
  coefficient at each control instant: ``reset(state_names, control_period_s)`` once, then
  ``coefficient(time_s, state, damper_velocity) -> c [N s/m]``;
* the **damper** (:class:`SwitchedDamper`) owns the physics: it replaces the model's damper
  (:data:`quartercar.model.models.DAMPERS`), its coefficient takes one of ``levels`` values evenly spaced
  in ``[c_min, c_max]`` (a real current-controlled damper has a finite set of currents) and is held
  between control updates, while the damper force ``c v_rel`` follows the damper's relative velocity
  continuously. A request outside the range is clipped to it and rounded to the nearest level.

The plant is linear for each level (the kind's plant hook builds one per level,
:func:`quartercar.control.hooks.damper_plants`), so the engine discretises each level exactly once and switches
between them (:func:`quartercar.engine.loop.simulate_switched_loop`); :class:`SemiActiveDamperController`
joins a law and a damper into the controller that loop runs. The force is dissipative by
construction: ``c >= 0`` gives ``F v_rel = c v_rel^2 >= 0`` at every instant.

At each control instant, with body velocity ``v_s``, hub velocity ``v_h`` and damper extension
rate ``v_rel``, the built-in law requests

.. math:: c^* = \\frac{\\alpha c_{sky} v_s - (1 - \\alpha) c_{ground} v_h}{v_{rel}}

(a negative request, a force the damper cannot give, becomes ``c_min``): skyhook ``alpha = 1``
(the damper imitates a damper to the sky on the body), groundhook ``alpha = 0`` (to the ground on
the wheel), hybrid in between.
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError, check_finite_number, unknown_name_error
from ..model.statespace import Model

__all__ = ["SEMI_ACTIVE_KINDS", "DamperLaw", "SwitchedDamper", "SemiActiveDamperController"]

SEMI_ACTIVE_KINDS = {"skyhook": 1.0, "groundhook": 0.0, "hybrid": None}


class DamperLaw:
    """Skyhook / groundhook / hybrid request of a damper coefficient.

    Parameters
    ----------
    kind : {"skyhook", "groundhook", "hybrid"}
    c_sky, c_ground : float
        Reference damping to the sky and to the ground [N s/m].
    alpha : float
        Skyhook share of the hybrid law (``kind = "hybrid"`` only).
    """

    def __init__(self, kind: str = "skyhook", c_sky: float = 3000.0, c_ground: float = 1500.0, alpha: float = 0.5):
        if kind not in SEMI_ACTIVE_KINDS:
            raise unknown_name_error("semi-active law", kind, SEMI_ACTIVE_KINDS)
        self.kind = self.name = kind
        share = SEMI_ACTIVE_KINDS[kind]
        self.alpha = share if share is not None else check_finite_number(alpha, "alpha", minimum=0.0)
        if not 0.0 <= self.alpha <= 1.0:
            raise InputError(f"alpha must lie in [0, 1], got {alpha!r}")
        self.c_sky = check_finite_number(c_sky, "c_sky [N s/m]", minimum=0.0)
        self.c_ground = check_finite_number(c_ground, "c_ground [N s/m]", minimum=0.0)

    def reset(self, state_names, control_period_s: float) -> None:
        self._body = state_names.index("body_vel")
        self._hub = state_names.index("hub_vel")

    def coefficient(self, time_s: float, state: np.ndarray, damper_velocity: float) -> float:
        """The requested coefficient [N s/m] (the damper clips it to its range)."""
        if damper_velocity == 0.0:
            return 0.0
        request = self.alpha * self.c_sky * state[self._body] - (1 - self.alpha) * self.c_ground * state[self._hub]
        return float(request / damper_velocity)


class SwitchedDamper:
    """A damper with ``levels`` coefficients evenly spaced in ``[c_min, c_max]`` [N s/m] (1 when equal)."""

    def __init__(self, c_min: float = 300.0, c_max: float = 4000.0, levels: int = 16):
        c_min = check_finite_number(c_min, "c_min [N s/m]", minimum=0.0)
        c_max = check_finite_number(c_max, "c_max [N s/m]", minimum=0.0)
        if c_max < c_min:
            raise InputError(f"c_max = {c_max:g} must be >= c_min = {c_min:g} N s/m")
        if isinstance(levels, bool) or not isinstance(levels, (int, np.integer)) or levels < 1:
            raise InputError(f"levels must be a whole number >= 1, got {levels!r}")
        self.coefficients = np.array([c_min]) if c_max == c_min else np.linspace(c_min, c_max, int(levels))

    def level(self, coefficient: float) -> int:
        """The level nearest to ``coefficient`` clipped to the range."""
        c = np.clip(coefficient, self.coefficients[0], self.coefficients[-1])
        return int(np.argmin(np.abs(self.coefficients - c)))


class SemiActiveDamperController:
    """A damper law driving a switched damper: the controller of the switched loop.

    ``SemiActiveDamperController(kind, c_sky, c_ground, c_min, c_max, levels, alpha)`` builds the
    built-in law; ``SemiActiveDamperController.of(law, damper)`` joins any law to a damper.
    """

    def __init__(
        self,
        kind: str = "skyhook",
        c_sky: float = 3000.0,
        c_ground: float = 1500.0,
        c_min: float = 300.0,
        c_max: float = 4000.0,
        levels: int = 16,
        alpha: float = 0.5,
    ):
        self.law = DamperLaw(kind, c_sky, c_ground, alpha)
        self.damper = SwitchedDamper(c_min, c_max, levels)
        self.name = getattr(self.law, "name", "semi-active")

    @classmethod
    def of(cls, law, damper: SwitchedDamper) -> SemiActiveDamperController:
        for method in ("reset", "coefficient"):
            if not callable(getattr(law, method, None)):
                raise InputError(f"the damper law {law!r} has no {method}() method; see quartercar.control.semiactive")
        self = cls.__new__(cls)
        self.law, self.damper, self.name = law, damper, getattr(law, "name", "semi-active")
        return self

    @property
    def coefficients(self) -> np.ndarray:
        return self.damper.coefficients

    def reset(self, plants: list[Model], control_period_s: float) -> None:
        self.law.reset(plants[0].state_names, control_period_s)
        self._rel = [p.output("damper_vel")[0] for p in plants]  # the row depends on c via a massless node
        self.level = self.initial_level = len(self.coefficients) // 2

    def command(self, time_s: float, state: np.ndarray) -> int:
        """Index of the damper level for the next period."""
        v_rel = float(self._rel[self.level] @ state)
        self.level = self.damper.level(self.law.coefficient(time_s, state, v_rel))
        return self.level
