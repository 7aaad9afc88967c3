"""Quantities as people type them: ``50km/h``, ``13.9 m/s``, ``19 N/mm``, ``10 ms``, ``47 Hz``.

Every value quartercar stores is in SI units (``docs/model.md``, "Units"). Wherever a person types
one (a flag, a string in a case or parameter file) it may carry a unit; :func:`parse_quantity`
converts it to the SI unit of the field. A bare number keeps the documented SI unit.

Why a small table and not ``pint``: importing pint costs about 0.3 s, which alone would double the
command line's start-up (``quartercar --help`` answers in about 0.13 s), and quartercar needs only the
handful of units below, by dimension, with an error that lists the ones a field accepts. This module
imports no numpy.

The value a unit came with is a :class:`Quantity` (a ``float`` that remembers it had an explicit
unit), so that a plausibility check can stay quiet about a value the user spelled out
(``200 km/h``) and speak about a bare one (``--speed 50``: 50 m/s = 180 km/h, a speed in km/h?).
"""

from __future__ import annotations

import math
import re

from .errors import InputError, unknown_name_error

__all__ = ["UNITS", "Quantity", "parse_quantity", "has_units", "format_quantity"]

#: SI unit of a field -> {accepted spelling (spaces, '*', '·' and '.' between symbols removed): factor to SI}.
UNITS: dict[str, dict[str, float]] = {
    "m/s": {
        "m/s": 1.0,
        "km/h": 1 / 3.6,
        "kmh": 1 / 3.6,
        "kph": 1 / 3.6,
        "kmph": 1 / 3.6,
        "km/hr": 1 / 3.6,
        "mph": 0.44704,
        "mi/h": 0.44704,
        "mm/s": 1e-3,
    },
    "N/m": {"N/m": 1.0, "N/mm": 1e3, "N/cm": 1e2, "kN/m": 1e3, "kN/mm": 1e6, "MN/m": 1e6},
    "N s/m": {"Ns/m": 1.0, "Ns/mm": 1e3, "kNs/m": 1e3, "kNs/mm": 1e6},
    "kg": {"kg": 1.0, "g": 1e-3, "t": 1e3, "lb": 0.45359237},
    "m": {"m": 1.0, "mm": 1e-3, "cm": 1e-2, "km": 1e3, "um": 1e-6, "µm": 1e-6},
    "s": {"s": 1.0, "ms": 1e-3, "us": 1e-6, "µs": 1e-6, "min": 60.0},
    "Hz": {"Hz": 1.0, "kHz": 1e3},
    "rad/s": {"rad/s": 1.0, "Hz": 2 * math.pi, "kHz": 2e3 * math.pi},
    "N": {"N": 1.0, "kN": 1e3},
    "N/s": {"N/s": 1.0, "kN/s": 1e3, "N/ms": 1e3},
    "m^3": {"m^3": 1.0, "m3": 1.0, "cm^3": 1e-6, "cm3": 1e-6},
    "cycles/m": {"cycles/m": 1.0, "cycle/m": 1.0, "1/m": 1.0, "cycles/km": 1e-3},
    "Pa": {"Pa": 1.0, "kPa": 1e3, "bar": 1e5, "MPa": 1e6, "psi": 6894.757293168},
}
_WHAT = {
    "m/s": "a speed",
    "N/m": "a stiffness",
    "N s/m": "a damping coefficient",
    "kg": "a mass",
    "m": "a length",
    "s": "a time",
    "Hz": "a frequency",
    "rad/s": "an angular frequency",
    "N": "a force",
    "N/s": "a force rate",
    "m^3": "a road roughness G_d(n0)",
    "cycles/m": "a spatial frequency",
    "Pa": "a pressure",
}
_NUMBER = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(.*?)\s*$")


class Quantity(float):
    """A float [SI] that was given with an explicit unit (``text`` is what the user typed)."""

    text: str

    def __new__(cls, value: float, text: str = "") -> Quantity:
        self = super().__new__(cls, value)
        self.text = text
        return self


def has_units(unit: str) -> bool:
    """True when values of a field in ``unit`` may be typed with units."""
    return unit in UNITS


def _spelling(unit: str) -> str:
    return re.sub(r"[\s*·]|(?<=[A-Za-z])\.(?=[A-Za-z])", "", unit)


def parse_quantity(value: object, unit: str, where: str = "") -> float:
    """``value`` in the SI ``unit``: a number as it is, a string with or without a unit converted.

    Parameters
    ----------
    value : float or str
        ``50``, ``"50"``, ``"50km/h"``, ``"50 km/h"``, ``"19 N/mm"``, ``"2.5e5 N/m"``.
    unit : str
        The field's SI unit, a key of :data:`UNITS` (others take bare numbers only).
    where : str
        The flag or key, for the error message.

    Returns
    -------
    float
        A :class:`Quantity` when the text carried a unit; numbers are returned unchanged.

    Raises
    ------
    InputError
        For text that is not a number with a unit of this field's dimension (the message lists the
        units it accepts and suggests the nearest).

    Examples
    --------
    >>> round(parse_quantity("50km/h", "m/s"), 4)
    13.8889
    >>> parse_quantity("19 N/mm", "N/m")
    19000.0
    >>> parse_quantity(20.0, "m/s")
    20.0
    """
    if not isinstance(value, str):
        return value  # type: ignore[return-value]  # numbers are checked by the field's own check
    place = f"{where}: " if where else ""
    match = _NUMBER.match(value)
    if match is None:
        accepted = f" with a unit ({', '.join(UNITS[unit])})" if unit in UNITS else ""
        raise InputError(f"{place}'{value}' is not a number{accepted}")
    number, written = float(match.group(1)), match.group(2)
    if not written:
        return number
    table = UNITS.get(unit)
    if table is None:
        raise InputError(f"{place}'{value}': this value takes a plain number [{unit or '-'}], without a unit")
    spelled = _spelling(written)
    factor = table.get(spelled)
    if factor is None:  # case-insensitive as a second chance, when that is not ambiguous (ms vs Ms)
        folded = [k for k in table if k.lower() == spelled.lower()]
        factor = table[folded[0]] if len(folded) == 1 else None
    if factor is None:
        raise unknown_name_error(f"unit of {_WHAT.get(unit, unit)} in '{value}'", written, table, where)
    return Quantity(number * factor, value.strip())


def format_quantity(value: float, unit: str) -> str:
    """``value`` [SI] with its unit, e.g. ``"13.89 m/s (50 km/h)"`` for a speed."""
    if unit == "m/s":
        return f"{value:.4g} m/s ({value * 3.6:.4g} km/h)"
    return f"{value:.6g} {unit}"
