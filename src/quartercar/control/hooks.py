"""The hooks of the controller kinds (:mod:`quartercar.control.kind`): how each kind assembles its run.

Each hook takes the kind's ``spec`` and the :class:`~quartercar.case.Case` (runners: the case, its plant and
a fresh controller) and uses the case's methods for what the case owns (its model, road, loop, caches).
Imports no numpy at module level (the command line's help stays fast).
"""

from __future__ import annotations

import warnings
from typing import Any

from ..errors import InputError, ParameterWarning

__all__ = [
    "always",
    "feedback_loop",
    "standard_plant",
    "filtered_plant",
    "damper_plants",
    "run_force_loop",
    "run_semi_active",
    "run_passive",
    "force_outputs",
    "damper_outputs",
    "passive_outputs",
    "model_outputs",
    "damper_signals",
    "passive_signals",
    "check_damper",
    "no_check",
    "not_as_built",
    "damper_controller",
    "checked_controller",
    "damper_setup",
    "lqr_design",
    "state_feedback_law",
    "lqg_law",
]


class always:  # noqa: N801  (reads as a function: always(True))
    """A ``linear(spec)`` hook with a fixed answer."""

    def __init__(self, value: bool):
        self.value = bool(value)

    def __call__(self, spec: Any) -> bool:
        return self.value

    def __repr__(self) -> str:
        return f"always({self.value})"


def not_as_built(spec) -> bool:
    """Linear unless the damper is as built (tables, end stops)."""
    return not spec.as_built


# -- continuous loops -----------------------------------------------------------------------------------------
def feedback_loop(spec, case):
    """The closed loop of the kind's state feedback around the case's plant, with no further inputs."""
    from ..model.statespace import closed_loop

    return closed_loop(case.plant(), case.feedback()), []


# -- plants ---------------------------------------------------------------------------------------------------
def standard_plant(spec, case):
    """The model with its actuator (``[actuator]``)."""
    from ..model.actuators import with_actuator

    return with_actuator(case.build_model(), case.actuator.kind, case.actuator.bandwidth_rad_s)


def filtered_plant(spec, case):
    """The model with its actuator and, when the spec asks, the analog anti-alias filters of the sensors."""
    plant = standard_plant(spec, case)
    corner = spec.anti_alias_hz
    if corner is None:
        return plant
    from .sensors import with_anti_alias_filters

    if corner > case.loop.control_rate_hz / 2:
        warnings.warn(
            f"the anti-alias corner {corner:g} Hz lies above the Nyquist frequency "
            f"{case.loop.control_rate_hz / 2:g} Hz of the control rate: it does not keep aliases out",
            ParameterWarning,
            stacklevel=4,
        )
    return with_anti_alias_filters(plant, list(spec.sensors), corner)


def _levels(spec):
    from .semiactive import SwitchedDamper

    return SwitchedDamper(spec.c_min, spec.c_max, spec.levels)


def damper_plants(spec, case):
    """One plant per damper level: the model with the level's coefficient in place of its damper."""
    return [case.build_model(damper_damping=float(c)) for c in _levels(spec).coefficients]


# -- runners --------------------------------------------------------------------------------------------------
def run_force_loop(case, plant, controller, progress):
    """The engine's loop of a force controller (compiled for linear and compiled controllers)."""
    from ..engine.runners import force_loop

    return force_loop(case, plant, controller, progress)


def run_semi_active(case, plants, controller, progress):
    """The switched loop of a damper at its levels, or the loop of the damper as built (valve, tables, stops)."""
    from ..engine import runners

    if case.controller.as_built:
        setup = damper_setup(case.controller, case, controller.coefficients)
        return runners.damper_loop(case, plants, controller.coefficients, controller.law, setup)
    return runners.switched_loop(case, plants, controller, progress)


def run_passive(case, plant, controller, progress):
    """The model's own damper: linear, or as built (its table and end stops) in the damper loop."""
    if not case.controller.as_built:
        return run_force_loop(case, plant, controller, progress)
    from ..engine.runners import damper_loop
    from ..model.models import DAMPERS

    coefficient = [getattr(case.parameters, DAMPERS[case.model][1])]
    return damper_loop(case, [plant], coefficient, None, damper_setup(case.controller, case, coefficient))


# -- signals --------------------------------------------------------------------------------------------------
def force_outputs(spec) -> tuple:
    from ..model.outputs import DEFAULT_OUTPUTS

    return DEFAULT_OUTPUTS


def damper_outputs(spec) -> tuple:
    from ..model.outputs import DAMPER_OUTPUTS

    return DAMPER_OUTPUTS


def passive_outputs(spec) -> tuple:
    return damper_outputs(spec) if spec.as_built else force_outputs(spec)


def model_outputs(spec, case) -> tuple:
    return case.build_model().output_names


def damper_signals(spec, case) -> tuple:
    from ..model.outputs import DAMPER_LOOP_SIGNALS

    return case.build_model().output_names + DAMPER_LOOP_SIGNALS


def passive_signals(spec, case) -> tuple:
    return damper_signals(spec, case) if spec.as_built else model_outputs(spec, case)


# -- checks ---------------------------------------------------------------------------------------------------
def no_check(spec, case) -> None:
    return None


def check_damper(spec, case) -> None:
    """A controllable damper should reach the passive damper it replaces (its lack of a force actuator is the
    kind's ``force_actuator``, which :class:`~quartercar.Case` applies)."""
    from ..model.models import DAMPERS

    where = case.source if case.source != "dict" else "case"
    key = DAMPERS[case.model][1]
    passive = getattr(case.parameters, key)
    if spec.c_max < passive:
        warnings.warn(
            f"{where}: [controller] c_max = {spec.c_max:g} N s/m lies below the passive {key} = {passive:g} N s/m "
            f"of parameter set '{case.parameters.name}': the {spec.kind} damper is always softer than the passive "
            "one; raise [controller] c_max",
            ParameterWarning,
            stacklevel=5,
        )


# -- controllers ----------------------------------------------------------------------------------------------
def damper_controller(law, spec):
    """A damper law joined to the damper of the spec (its range and levels)."""
    from .semiactive import SemiActiveDamperController

    return SemiActiveDamperController.of(law, _levels(spec))


def checked_controller(made, kind: str):
    """``made`` when it has the controller interface, else an error naming the kind."""
    for method in ("reset", "command"):
        if not callable(getattr(made, method, None)):
            raise InputError(
                f"controller kind '{kind}' made {made!r}, which has no {method}() method; see quartercar.control.base"
            )
    return made


def damper_setup(spec, case, coefficients):
    """The damper as built (:class:`~quartercar.engine.damper.DamperSetup`): tables, valve, command, stops."""
    from pathlib import Path

    from ..engine.damper import DamperSetup
    from .damper import DamperTables, EndStops, load_damper_tables

    table = spec.force_table
    if table is None:
        tables = DamperTables.linear(coefficients)
    elif isinstance(table, dict):
        tables = DamperTables(table["velocity_m_s"], table["force_n"], "[controller] force_table")
        if tables.levels != len(coefficients):
            raise InputError(
                f"[controller] force_table has {tables.levels} force rows; the damper has {len(coefficients)} levels"
            )
    else:
        path = Path(table)
        if not path.is_absolute() and case.base_dir is not None:
            path = Path(case.base_dir) / path
        try:
            tables = load_damper_tables(path, levels=len(coefficients))
        except InputError as exc:  # the file's own error, and which case and key named it
            where = case.source if case.source != "dict" else "case"
            raise InputError(f"{where}: [controller] force_table: {exc}") from None
    stops = None
    if spec.bump_clearance_m is not None or spec.rebound_clearance_m is not None:
        k = spec.stop_stiffness_n_per_m
        stops = EndStops(
            spec.bump_clearance_m or 0.0,
            spec.rebound_clearance_m or 0.0,
            k if spec.bump_clearance_m is not None else 0.0,
            k if spec.rebound_clearance_m is not None else 0.0,
        )
    return DamperSetup(tables, getattr(spec, "valve_time_constant_s", 0.0), getattr(spec, "command", "stepped"), stops)


# -- digital laws ---------------------------------------------------------------------------------------------
def state_feedback_law(spec, case):
    """The kind's state feedback sampled at the control rate: ``u_k = -K x(t_k)`` (no force: ``K = 0``)."""
    import numpy as np

    from .discrete import state_feedback

    plant, feedback = case.plant(), case.feedback()
    gain = feedback.aligned(plant.state_names) if feedback is not None else np.zeros(plant.n_states)
    return state_feedback(gain, plant.state_names)


def lqg_law(spec, case):
    """The LQG as it runs (:class:`~quartercar.control.lqg.LqgController` after its reset) as a discrete system."""
    from .discrete import from_lqg

    controller, plant = case.make_controller(), case.plant()
    controller.reset(plant, case.loop.control_period_s)
    return from_lqg(controller, plant)


# -- designs --------------------------------------------------------------------------------------------------
def lqr_design(spec, case):
    """The :class:`~quartercar.control.lqr.LqrDesign` of the spec's weights (continuous or discrete, on the model
    or, with ``include_actuator``, on the plant with its actuator state)."""
    from .lqr import design_discrete_lqr, design_lqr

    discrete = getattr(spec, "design", "continuous") == "discrete"

    def design():
        model = case.plant() if getattr(spec, "include_actuator", False) else case.build_model()
        if discrete:
            return design_discrete_lqr(model, case.loop.control_period_s, spec.lqr_weights())
        return design_lqr(model, spec.lqr_weights())

    # a continuous design does not depend on the loop: control-rate sweeps design it once
    tables = ("model", "actuator", "controller", "loop") if discrete else ("model", "actuator", "controller")
    return case.cached("lqr-design", design, tables=tables)
