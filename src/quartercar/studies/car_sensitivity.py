"""Which value of the whole car drives which band at the seat: the car's local sensitivity.

``docs/model.md``, "The whole car". The elasticities ``d ln X / d ln p`` of the car's exact band values (its
:meth:`Case.bands <quartercar.Case.bands>`: the continuous loop of the passive car, the digital loop of an LQR in
the car's harmonic form) by central differences (:func:`~quartercar.studies.sensitivity_result.elasticity`, the step
:data:`~quartercar.studies.sensitivity_result.STEP`), for

* the body's values (:data:`~quartercar.model.car.CAR_KEYS`: mass, inertias, wheelbase, the axle's place, tracks,
  anti-roll bars, the seat's place), each as the car file names it;
* each axle's corner values a user knows (``front.suspension_damping``, ``rear.tire_stiffness``, ...), a total
  carrying its HFM parts with it (as the corner's sensitivity varies them); the corners' own ``sprung_mass`` is
  not used on the car (the body's mass is).

A value at 0 (a seat on the centre line) gets the absolute derivative ``dX/dp`` by a forward step, as a corner's.
"""

from __future__ import annotations

import dataclasses

from ..case import Case
from ..errors import InputError, unknown_name_error
from ..execution import warnings_noted
from .sensitivity_result import STEP, SensitivityResult, case_settings, elasticity, gains_setting, quiet

__all__ = ["CAR_METRICS", "CORNER_VALUES", "car_values", "with_car_value", "car_local_sensitivity"]

#: The car's metrics the sensitivity reports (``force_rms`` for a controlled car only).
CAR_METRICS = (
    "seat_acc 0-20",
    "seat_acc 20-50",
    "seat_acc 50-500",
    "fl_susp_defl 0-20",
    "fl_tire_load 0-20",
    "seat_acc_wk_rms",
    "force_rms",
)
#: The corner values varied per axle: the ones a user knows, and the top mount's.
CORNER_VALUES = ("unsprung_mass", "suspension_stiffness", "suspension_damping", "tire_stiffness", "bushing_stiffness")
#: The forward step of a value at 0 [m] (a seat's or an axle's place: 1 mm).
_ABSOLUTE_STEP_M = 1e-3


def car_values(car) -> dict[str, float]:
    """Every value the car's sensitivity may vary, by its name: the body's, then ``front.<name>``, ``rear.<name>``."""
    from ..model.car import CAR_KEYS

    out = {name: float(getattr(car, name)) for name in CAR_KEYS}
    for axle in ("front", "rear"):
        corner = getattr(car, axle)
        out.update({f"{axle}.{name}": float(getattr(corner, name)) for name in CORNER_VALUES})
    return out


def with_car_value(car, name: str, value: float):
    """``car`` with one of :func:`car_values` at ``value``: a body value as a car file sets it, an axle's corner
    value with its set's identities kept (a total with its HFM parts)."""
    from ..model.parameters import TOTALS

    if "." not in name:
        return car.with_value(name, value)
    axle, key = name.split(".", 1)
    corner = getattr(car, axle)
    changed = (
        quiet(corner.with_total, key, value)
        if key in TOTALS
        else quiet(corner.replace, keep_identities=True, **{key: value})
    )
    return dataclasses.replace(car, **{axle: changed})


def _metrics(case: Case) -> dict[str, float]:
    stats = case.bands()
    out = {k: v for k, v in stats.indicators().items() if k in CAR_METRICS}
    out["seat_acc_wk_rms"] = stats.extra["seat_acc_wk_rms"]
    if case.controller.kind != "passive":
        out["force_rms"] = stats.force_rms
    return out


def car_local_sensitivity(case: Case, varied: list[str] | None = None, step: float = STEP) -> SensitivityResult:
    """Elasticities of the car's band values to its values (see the module docstring); ``varied``: names of
    :func:`car_values` (default: every one).

    Raises
    ------
    InputError
        For a case that is not a car, a nonlinear loop, or a name the car does not have (naming the nearest).
    """
    if not case.is_car:
        raise InputError("the car's sensitivity needs a car case (vehicle='car', --vehicle car)")
    values = car_values(case.parameters)
    names = list(values) if varied is None else list(varied)
    for name in names:
        if name not in values:
            raise unknown_name_error("value of the car", name, values, "--parameters-varied")
    notes: dict = {}
    kind, rows = {}, {}
    with warnings_noted(notes):
        nominal = _metrics(case)
        for name in names:

            def evaluate(value, name=name):
                return _metrics(case.replace(parameters=with_car_value(case.parameters, name, value)))

            try:
                kind[name], rows[name] = elasticity(evaluate, values[name], nominal, step, _ABSOLUTE_STEP_M)
            except InputError as exc:  # a value whose change the car refuses (an axle behind the centre of gravity)
                kind[name], rows[name] = f"not evaluated: {exc}", {m: float("nan") for m in nominal}
    settings = {
        **case_settings(case),
        "vehicle": "car",
        "step": step,
        "gains": gains_setting(case, False),
        "how": {n: "a corner value of that axle, with its set's identities" for n in names if "." in n},
        "warnings": notes,
    }
    result_values = {m: {n: rows[n][m] for n in names} for m in nominal}
    return SensitivityResult("local", names, list(nominal), result_values, kind, nominal=nominal, settings=settings)
