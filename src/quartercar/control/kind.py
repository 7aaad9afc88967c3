"""A controller kind and the hooks through which it owns the assembly of its run.

A :class:`~quartercar.Case` never asks which kind it holds: everything that differs between kinds is
a hook of the kind's registry entry, resolved once, when the entry is made (like pvlib's ``ModelChain``
resolves each of its steps into a bound method). A user's kind gets every method the built-in kinds get
by supplying the same hooks (:func:`quartercar.control.register`); the ones it leaves out take the defaults
below.

Hooks (each a function; ``spec`` is the kind's spec, ``case`` the :class:`~quartercar.Case`):

``factory(spec, case)``
    A fresh controller for one run (:class:`~quartercar.control.Controller`); for a semi-active kind a damper law
    (:mod:`quartercar.control.semiactive`).
``feedback(spec, case) -> StateFeedback | None``
    The law as continuous state feedback ``u = -K x`` (None: no force): the continuous loop then has modes,
    frequency responses and exact band statistics.
``continuous(spec, case) -> (LinearSystem, [(LinearSystem, psd), ...])``
    The continuous counterpart for the exact band statistics, with further white inputs (the LQG's sensor
    noise). Default: the closed loop of ``feedback``, without further inputs.
``plant(spec, case)``
    The plant the loop simulates (a list of plants, one per damper level, for a semi-active kind). Default:
    the model with its actuator.
``runner(case, plant, controller, progress) -> SimulationResult``
    The loop that simulates it (:mod:`quartercar.engine.runners`). Default: the engine's loop of a force
    controller, or the switched loop of a damper.
``linear(spec) -> bool``
    Whether the loop is linear (a damper as built, an MPC with its bound, a Python controller are not).
    Default: a kind with ``feedback`` or ``continuous`` is.
``outputs(spec)``, ``recordable(spec, case)``
    The signals recorded by default, and every signal the loop can record.
``check(spec, case)``
    Checks when a Case is made (a semi-active damper has no force actuator; code from files needs
    permission).
``design(spec, case) -> LqrDesign``
    The LQR design behind the law (LQR, MPC, LQG), when it has one.
``sampled(spec, case) -> DiscreteController``
    A linear kind's digital law as a discrete state-space system on named measurements
    (:mod:`quartercar.control.discrete`), for the exact sampled-data analysis. Default: the state feedback of
    ``feedback`` sampled at the control rate.

This module imports no numpy.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from ..specs.controllers import ControllerSpec, DamperSpec
from . import hooks

__all__ = ["ControllerKind"]


@dataclass(frozen=True)
class ControllerKind:
    """A controller kind: a name, its spec, a factory and the hooks of the module docstring.

    Attributes
    ----------
    name : str
    factory : callable
        ``factory(spec, case)`` -> a fresh controller (a damper law for semi-active kinds).
    spec : type
        A frozen dataclass subclass of :class:`~quartercar.specs.ControllerSpec`.
    feedback, continuous, plant, runner, linear, outputs, recordable, check, design, sampled : callable, optional
        The hooks; None takes the default.
    semi_active : bool
        The factory makes a damper law (its spec subclasses :class:`~quartercar.specs.DamperSpec`); the
        defaults then build one plant per damper level and run the switched loop.
    force_actuator : bool
        The kind drives a force actuator (``[actuator]`` applies); a semi-active damper does not.
    label : str
        The prefix of :attr:`quartercar.Case.label` (``P``, ``A``); default the name in capitals.
    description : str
    """

    name: str
    factory: Callable[[Any, Any], Any]
    spec: type[ControllerSpec] = ControllerSpec
    feedback: Callable[[Any, Any], Any] | None = None
    semi_active: bool = False
    description: str = ""
    continuous: Callable[[Any, Any], Any] | None = None
    plant: Callable[[Any, Any], Any] = None  # type: ignore[assignment]  # resolved in __post_init__
    runner: Callable[..., Any] = None  # type: ignore[assignment]
    linear: Callable[[Any], bool] = None  # type: ignore[assignment]
    outputs: Callable[[Any], tuple] = None  # type: ignore[assignment]
    recordable: Callable[[Any, Any], tuple] = None  # type: ignore[assignment]
    check: Callable[[Any, Any], None] = None  # type: ignore[assignment]
    design: Callable[[Any, Any], Any] | None = None
    sampled: Callable[[Any, Any], Any] | None = None
    force_actuator: bool = True
    label: str = ""

    def __post_init__(self) -> None:
        if not (isinstance(self.spec, type) and issubclass(self.spec, ControllerSpec)):
            raise TypeError(
                f"the spec of controller kind '{self.name}' must be a ControllerSpec subclass, got {self.spec!r}"
            )
        if self.semi_active and not issubclass(self.spec, DamperSpec):
            raise TypeError(f"the spec of semi-active kind '{self.name}' must subclass DamperSpec")
        if not callable(self.factory):
            raise TypeError(f"the factory of controller kind '{self.name}' must be callable")
        damper = self.semi_active
        defaults = {
            "continuous": hooks.feedback_loop if self.feedback is not None else None,
            "sampled": hooks.state_feedback_law if self.feedback is not None else None,
            "plant": hooks.damper_plants if damper else hooks.standard_plant,
            "runner": hooks.run_semi_active if damper else hooks.run_force_loop,
            "linear": hooks.always(
                self.feedback is not None or self.continuous is not None or self.sampled is not None
            ),
            "outputs": hooks.damper_outputs if damper else hooks.force_outputs,
            "recordable": hooks.damper_signals if damper else hooks.model_outputs,
            "check": hooks.check_damper if damper else hooks.no_check,
            "force_actuator": self.force_actuator and not damper,
            "label": self.label or self.name.upper(),
        }
        for name, value in defaults.items():
            if getattr(self, name) is None or name in ("force_actuator", "label"):
                object.__setattr__(self, name, value)

    @property
    def is_lti(self) -> bool:
        """The kind has a continuous state-feedback form (modes, frequency responses)."""
        return self.feedback is not None

    def make(self, spec: ControllerSpec, case: Any):
        """A fresh controller for one run of ``case`` (a damper law joined to its damper for semi-active kinds)."""
        made = self.factory(spec, case)
        if self.semi_active:
            return hooks.damper_controller(made, spec)
        return hooks.checked_controller(made, self.name)
