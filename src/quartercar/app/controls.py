"""What the explorer lets a user change, and how a typed value becomes a new Case (no web library here).

Every control is a key of :meth:`Case.with_value <quartercar.Case.with_value>`. Its text goes through the parsing
of a case file or a flag (:func:`quartercar.units.parse_quantity`: ``1.8 Ns/mm``, ``90 km/h``, ``2 ms``; a bare
number is the SI unit shown), so a bad value gives the message the command line gives, and what a bare number
warns (``50`` as a speed: 180 km/h?) is said beside the control. A corner's value keeps its parameter set's
identities (``keep_identities``: the HFM's strut damping follows the suspension damping, as
``quartercar parameters`` derives it).
"""

from __future__ import annotations

import dataclasses
import warnings
from dataclasses import dataclass
from typing import Any

from ..errors import InputError, ParameterWarning

__all__ = ["Control", "controls_for", "value_of", "apply", "shown"]

#: The quarter car's models the explorer offers.
MODELS = ("lfm", "hfm-rt", "hfm-rb", "hfm-fr")
#: The vehicles: one corner, or the whole car.
VEHICLES = ("corner", "car")
#: The controller kinds the explorer offers (``state-feedback`` needs its gains, ``python`` code: a case file).
KINDS = ("passive", "lqr", "lqg", "mpc", "skyhook", "groundhook", "hybrid")


@dataclass(frozen=True)
class Control:
    """One control: its :meth:`~quartercar.Case.with_value` key, label, SI unit and group; ``choices`` for a list
    (else a value typed as text)."""

    key: str
    label: str
    unit: str = ""
    group: str = "vehicle"
    choices: tuple = ()

    @property
    def is_parameter(self) -> bool:
        return self.key.startswith("model.parameters.")


def _vehicle_controls(case) -> list[Control]:
    """The five values a user knows of a corner (masses, spring, damper, tire), then the bushing's and the tire's;
    the car's body values."""
    if case.is_car:
        from ..model.car import CAR_KEYS

        names = ("sprung_mass", "pitch_inertia", "roll_inertia", "wheelbase", "front_axle_to_cg", "anti_roll_front")
        return [Control(f"model.parameters.{n}", n.replace("_", " "), CAR_KEYS[n][0]) for n in names]
    from ..model.parameters import SYMBOLS

    labels = {
        "sprung_mass": "sprung mass",
        "unsprung_mass": "unsprung mass",
        "suspension_stiffness": "spring",
        "suspension_damping": "damper",
        "tire_stiffness": "tire stiffness",
        "bushing_stiffness": "bushing stiffness",
        "bushing_damping": "bushing damping",
        "sidewall_stiffness": "sidewall stiffness",
        "contact_stiffness": "contact stiffness",
    }
    return [Control(f"model.parameters.{n}", label, SYMBOLS[n][1]) for n, label in labels.items()]


def controls_for(case) -> list[Control]:
    """The controls of ``case``, in the page's order: the vehicle, the controller and its options (those the
    command line has a flag for, scalar, and the LQR weights), the actuator and the loop, the road, and a simulated
    loop's length."""
    from ..specs.run import ACTUATOR_KINDS, ENVELOPING_KINDS, ROAD_CLASSES

    out = [
        Control("vehicle", "vehicle", "", "vehicle", VEHICLES),
        Control("model.name", "model", "", "vehicle", MODELS),
        *_vehicle_controls(case),
        Control("controller.kind", "controller", "", "controller", KINDS),
    ]
    spec = case.controller
    for f in dataclasses.fields(spec):
        value = getattr(spec, f.name)
        if f.name == "weights" or (f.metadata.get("flag") and isinstance(value, (int, float))):
            label = "LQR weights rho1..rho4" if f.name == "weights" else f.name.replace("_", " ")
            out.append(Control(f"controller.{f.name}", label, f.metadata.get("unit", ""), "controller"))
    out += [
        Control("actuator.kind", "actuator", "", "loop", ACTUATOR_KINDS),
        Control("actuator.bandwidth_rad_s", "actuator bandwidth", "rad/s", "loop"),
        Control("loop.control_rate_hz", "control rate", "Hz", "loop"),
        Control("loop.delay_s", "delay", "s", "loop"),
        Control("road.class", "road class", "", "road", ROAD_CLASSES),
        Control("road.speed_mps", "speed", "m/s", "road"),
        Control("road.enveloping", "enveloping", "", "road", ENVELOPING_KINDS),
    ]
    if case.method() == "time":  # only a simulation has a length
        out.append(Control("run.duration_s", "simulated time", "s", "run"))
    return out


def value_of(case, key: str) -> Any:
    """The value of a control in ``case`` (SI)."""
    if key == "vehicle":
        return case.vehicle
    if key == "model.name":
        return case.model
    if key.startswith("model.parameters."):
        name = key.split(".", 2)[2]
        return getattr(case.parameters, name) if case.is_car else case.parameters.values()[name]
    table, name = key.split(".", 1)
    spec = getattr(case, table)
    field_name = spec.keys().get(name, name)
    return getattr(spec, field_name)


def shown(value: Any) -> str:
    """A value as the page shows it in its box (numbers exactly: what is shown is what is kept)."""
    if isinstance(value, tuple):
        return ",".join(shown(v) for v in value)
    if isinstance(value, float):
        return repr(value) if value != int(value) or abs(value) >= 1e16 else f"{value:.1f}".removesuffix(".0")
    return "" if value is None else str(value)


def _where(case, control: Control) -> str:
    """How a message names a control: its command-line flag (so the words are the command line's), else its
    case-file key."""
    table, _, name = control.key.partition(".")
    spec = getattr(case, table, None) if table in ("controller", "actuator", "loop", "road", "run") else None
    if spec is not None:
        field_name = spec.keys().get(name, name)
        flag = next((f.metadata.get("flag") for f in dataclasses.fields(spec) if f.name == field_name), None)
        return flag or f"[{table}] {name}"
    return f"{control.label} ({control.key})"


def _typed(control: Control, text: str, where: str) -> Any:
    """The text of a control as :meth:`~quartercar.Case.with_value` takes it: a number through the unit table, the
    weights as four numbers, a choice as it is."""
    from ..units import has_units, parse_quantity

    text = text.strip()
    if control.choices:
        return text
    if control.key == "controller.weights":
        parts = [p for p in text.split(",") if p.strip()]
        if len(parts) != 4:
            raise InputError(f"{where}: four comma-separated weights (rho1,rho2,rho3,rho4), got '{text}'")
        return tuple(float(parse_quantity(p, "-", where)) for p in parts)
    if not text:
        raise InputError(f"{where}: a value is needed" + (f" [{control.unit}]" if control.unit else ""))
    return parse_quantity(text, control.unit if has_units(control.unit) else "-", where)


def apply(case, control: Control, text: str) -> tuple[Any, list[str]]:
    """``(new case, messages)``: ``case`` with the control set to the typed ``text``, and what that said (the
    plausibility warnings a bare or unusual value gives).

    Raises
    ------
    InputError
        The command line's message for a bad value (an unknown unit or name, a value out of range).
    """
    value = _typed(control, text, _where(case, control))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        if control.key == "vehicle":
            new = _with_vehicle(case, str(value))
        else:
            new = case.with_value(control.key, value, keep_identities=control.is_parameter and not case.is_car)
    return new, list(dict.fromkeys(str(w.message) for w in caught if issubclass(w.category, ParameterWarning)))


def _with_vehicle(case, vehicle: str):
    """``case`` as a corner or as the car: the car takes its built-in body with ``case``'s model at each corner;
    back to a corner, the car's front corner."""
    from ..case_keys import VEHICLES as ALLOWED
    from ..errors import unknown_name_error

    if vehicle not in ALLOWED:
        raise unknown_name_error("vehicle", vehicle, ALLOWED)
    if vehicle == case.vehicle:
        return case
    parameters = None if vehicle == "car" else case.parameters.front
    return case.replace(vehicle=vehicle, parameters=parameters)
