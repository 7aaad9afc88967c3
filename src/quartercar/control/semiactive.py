"""Semi-active (ECS) damper control: skyhook, groundhook and hybrid (``SPEC.md`` section 7).

A controllable damper replaces the model's damper (:data:`quartercar.models.DAMPERS`); its
coefficient takes one of ``levels`` values evenly spaced in ``[c_min, c_max]`` (a real
current-controlled damper has a finite set of currents) and is held between control updates,
while the damper force ``c v_rel`` follows the damper's relative velocity continuously. The
plant is linear for each level, so the engine discretises each level exactly once and switches
between them (:func:`quartercar.simulation.simulate_switched_loop`). The force is dissipative by
construction: ``c >= 0`` gives ``F v_rel = c v_rel^2 >= 0`` at every instant.

At each control instant, with body velocity ``v_s``, hub velocity ``v_h`` and damper extension
rate ``v_rel``, the requested coefficient is

.. math:: c^* = \\frac{\\alpha c_{sky} v_s - (1 - \\alpha) c_{ground} v_h}{v_{rel}},

clipped to ``[c_min, c_max]`` (a negative request, a force the damper cannot give, becomes
``c_min``) and rounded to the nearest level: skyhook ``alpha = 1`` (the damper imitates a damper
to the sky on the body), groundhook ``alpha = 0`` (to the ground on the wheel), hybrid in between.
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError, check_finite_number, unknown_name_error
from ..models import build_model
from ..parameters import ParameterSet
from ..statespace import Model

__all__ = ["SEMI_ACTIVE_KINDS", "SemiActiveDamperController"]

SEMI_ACTIVE_KINDS = {"skyhook": 1.0, "groundhook": 0.0, "hybrid": None}


class SemiActiveDamperController:
    """Skyhook / groundhook / hybrid control of a damper with quantised coefficients.

    Parameters
    ----------
    kind : {"skyhook", "groundhook", "hybrid"}
    c_sky, c_ground : float
        Reference damping to the sky and to the ground [N s/m].
    c_min, c_max : float
        Coefficient range of the damper [N s/m], ``0 <= c_min <= c_max``.
    levels : int
        Number of coefficients evenly spaced in ``[c_min, c_max]`` (1 when ``c_min == c_max``).
    alpha : float
        Skyhook share of the hybrid law (``kind = "hybrid"`` only).
    """

    def __init__(self, kind: str = "skyhook", c_sky: float = 3000.0, c_ground: float = 1500.0,
                 c_min: float = 300.0, c_max: float = 4000.0, levels: int = 16, alpha: float = 0.5):
        if kind not in SEMI_ACTIVE_KINDS:
            raise unknown_name_error("semi-active law", kind, SEMI_ACTIVE_KINDS)
        self.kind = self.name = kind
        self.alpha = SEMI_ACTIVE_KINDS[kind] if SEMI_ACTIVE_KINDS[kind] is not None else \
            check_finite_number(alpha, "alpha", minimum=0.0)
        if not 0.0 <= self.alpha <= 1.0:
            raise InputError(f"alpha must lie in [0, 1], got {alpha!r}")
        self.c_sky = check_finite_number(c_sky, "c_sky [N s/m]", minimum=0.0)
        self.c_ground = check_finite_number(c_ground, "c_ground [N s/m]", minimum=0.0)
        c_min = check_finite_number(c_min, "c_min [N s/m]", minimum=0.0)
        c_max = check_finite_number(c_max, "c_max [N s/m]", minimum=0.0)
        if c_max < c_min:
            raise InputError(f"c_max = {c_max:g} must be >= c_min = {c_min:g} N s/m")
        if isinstance(levels, bool) or not isinstance(levels, (int, np.integer)) or levels < 1:
            raise InputError(f"levels must be a whole number >= 1, got {levels!r}")
        self.coefficients = np.array([c_min]) if c_max == c_min else np.linspace(c_min, c_max, int(levels))

    def plants(self, model_name: str, parameters: ParameterSet, actuator=None) -> list[Model]:
        """One plant per damper level (``actuator``: an optional function applied to each model)."""
        models = [build_model(model_name, parameters, damper_damping=c) for c in self.coefficients]
        return [actuator(m) for m in models] if actuator else models

    def reset(self, plants: list[Model], control_period_s: float) -> None:
        names = plants[0].state_names
        self._body = names.index("body_vel")
        self._hub = names.index("hub_vel")
        self._rel = [p.output("damper_vel")[0] for p in plants]  # the row depends on c via a massless node
        self.level = self.initial_level = len(self.coefficients) // 2

    def command(self, time_s: float, state: np.ndarray) -> int:
        """Index of the damper level for the next period."""
        v_rel = float(self._rel[self.level] @ state)
        request = self.alpha * self.c_sky * state[self._body] - (1 - self.alpha) * self.c_ground * state[self._hub]
        if v_rel == 0.0:
            c = self.coefficients[0]
        else:
            c = np.clip(request / v_rel, self.coefficients[0], self.coefficients[-1])
        self.level = int(np.argmin(np.abs(self.coefficients - c)))
        return self.level
