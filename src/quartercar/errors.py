"""Error and warning types, and the helpers that make their messages.

Every error a user can cause (a bad parameter, key, file or flag) is an
:class:`InputError`, a :class:`ValueError` whose message names the offending
item, the value given and what is allowed. The CLI prints these without a
traceback; anything else is a bug and keeps its traceback.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Iterable

__all__ = [
    "InputError",
    "ParameterWarning",
    "RoadModelWarning",
    "did_you_mean",
    "unknown_name_error",
    "check_finite_number",
]


class InputError(ValueError):
    """A value, key, file or option given by the user is not valid."""


class ParameterWarning(UserWarning):
    """A parameter set is valid but inconsistent (e.g. a series identity does not hold)."""


class RoadModelWarning(ParameterWarning):
    """A band needs the road where its model is extrapolated (ISO 8608 beyond its range, a surface beyond its grid)."""


def did_you_mean(name: str, allowed: Iterable[str]) -> str:
    """Return ``" (did you mean 'x'?)"`` for the closest allowed name, or ``""``.

    Examples
    --------
    >>> did_you_mean("hfm_rb", ["lfm", "hfm-rt", "hfm-rb"])
    " (did you mean 'hfm-rb'?)"
    """
    allowed = list(allowed)
    lowered = {str(a).lower(): a for a in allowed}
    matches = difflib.get_close_matches(str(name).lower(), list(lowered), n=1, cutoff=0.5)
    return f" (did you mean '{lowered[matches[0]]}'?)" if matches else ""


def unknown_name_error(what: str, name: str, allowed: Iterable[str], where: str = "") -> InputError:
    """Build the error for an unknown name, listing the allowed ones and the closest match."""
    allowed = sorted(allowed)
    place = f" in {where}" if where else ""
    return InputError(f"unknown {what} '{name}'{place}{did_you_mean(name, allowed)}; allowed: {', '.join(allowed)}")


def check_finite_number(
    value: object, name: str, *, minimum: float | None = None, strictly_positive: bool = False, where: str = ""
) -> float:
    """Return ``value`` as a float, or raise :class:`InputError` naming ``name``.

    Parameters
    ----------
    value : object
        The value to check; booleans and strings are rejected.
    name : str
        Name used in the message.
    minimum : float, optional
        Inclusive lower bound.
    strictly_positive : bool
        Require ``value > 0``.
    where : str
        Where the value came from (a file name, a table), for the message.
    """
    place = f" in {where}" if where else ""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(f"{name}{place} must be a number, got {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise InputError(f"{name}{place} must be finite, got {value!r}")
    if strictly_positive and value <= 0:
        raise InputError(f"{name}{place} must be > 0, got {value!r}")
    if minimum is not None and value < minimum:
        raise InputError(f"{name}{place} must be >= {minimum:g}, got {value!r}")
    return value
