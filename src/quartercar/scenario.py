"""Scenario files are case files: :func:`load_scenario` and :func:`simulate` build a :class:`~quartercar.case.Case`.

Kept for scripts written against earlier versions; new code uses :class:`quartercar.Case`
(``Case.from_toml(path)``, ``case.simulate()``). The keys are listed in ``docs/scenario.md``.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from .case import Case

__all__ = ["Scenario", "load_scenario", "simulate"]

#: A scenario is a :class:`Case`.
Scenario = Case


def load_scenario(source: str | Path | Mapping[str, Any] | Case) -> Case:
    """A :class:`Case` from a TOML file, a dict of tables, or a Case (returned as is).

    Raises
    ------
    InputError
        Naming the file, table, key and value, and what is allowed.
    """
    if isinstance(source, Case):
        return source
    if isinstance(source, Mapping):
        return Case.from_dict(source)
    return Case.from_toml(source)


def simulate(
    scenario: Case | str | Path | Mapping[str, Any], progress: bool | None = False, prepared: tuple | None = None
):
    """Run a case (a :class:`Case`, a TOML path or a dict) and return its signals.

    Examples
    --------
    >>> result = simulate({"model": {"name": "lfm"}, "run": {"duration_s": 4.0, "transient_s": 1.0}})
    >>> result.sample_rate_hz, result.n_samples
    (10000.0, 40000)
    """
    return load_scenario(scenario).simulate(progress=progress, prepared=prepared)
