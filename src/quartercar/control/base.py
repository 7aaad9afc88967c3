"""The controller interface of the sampled-data loop, and the linear controllers.

A controller is any object with

``reset(plant, control_period_s)``
    called once before a run with the plant :class:`~quartercar.model.statespace.Model`
    (its ``state_names`` tell what the measurement vector holds) and the control period [s];
``command(time_s, state) -> float``
    called at every control instant ``t_k`` with the sampled plant state ``x(t_k)``; returns
    the actuator command [N] (the force for an ideal actuator).

A controller whose law is ``u = -K x`` may also provide ``linear_gain() -> ndarray`` (after
``reset``); the engine then runs the whole loop compiled instead of calling ``command``.
Optional too: ``run_compiled(lifted, road_force, limits) -> (X, U)`` (the controller runs the whole loop
itself, as the bounded MPC and the LQG do; None falls back to ``command``), ``set_road_force(road_force)``
(road preview: the effect of each period's road samples on the state) and ``applied(u)`` (told the command
after the actuator's limits, when they are active).
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from ..model.statespace import Model, StateFeedback

__all__ = ["Controller", "PassiveController", "StateFeedbackController"]


@runtime_checkable
class Controller(Protocol):
    """What the sampled-data loop needs from a controller."""

    def reset(self, plant: Model, control_period_s: float) -> None: ...

    def command(self, time_s: float, state: np.ndarray) -> float: ...


class PassiveController:
    """No force: ``u = 0``."""

    name = "passive"

    def reset(self, plant: Model, control_period_s: float) -> None:
        self._n = plant.n_states

    def command(self, time_s: float, state: np.ndarray) -> float:
        return 0.0

    def linear_gain(self) -> np.ndarray:
        return np.zeros(self._n)


class StateFeedbackController:
    """``u = -K x`` with a gain named by state (states the gain lacks get zero gain).

    Parameters
    ----------
    feedback : StateFeedback
    name : str
    """

    def __init__(self, feedback: StateFeedback, name: str = "state-feedback"):
        self.feedback = feedback
        self.name = name
        self._gain: np.ndarray | None = None

    def reset(self, plant: Model, control_period_s: float) -> None:
        self._gain = self.feedback.aligned(plant.state_names)

    def command(self, time_s: float, state: np.ndarray) -> float:
        return -float(self._gain @ state)

    def linear_gain(self) -> np.ndarray:
        assert self._gain is not None, "reset() first"
        return self._gain
