"""Vehicle parameter sets: data with provenance, validated, loadable from and savable to TOML.

A :class:`ParameterSet` holds the per-corner values of one vehicle in SI units,
named in full (``sprung_mass``, ``bushing_stiffness``, ...). The symbols of the
published tables (``m_s``, ``k_sb``, ...) are mapped once, in :data:`SYMBOLS`.

Two sets are built in (``docs/model.md``, "Parameter sets"), as TOML files in
``quartercar/data/`` read by the same loader as a user's file:

* ``"c-class"``: the C-class passenger car of Zhu et al.;
* ``"test-vehicle-front"``: the measured test vehicle's front corner, whose
  unpublished values were derived from the C-class set by keeping its
  dimensionless ratios (every derived value is listed in ``provenance.assumed``,
  the ratios in its notes).
"""

from __future__ import annotations

import functools
import math
import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .errors import InputError, ParameterWarning, check_finite_number, unknown_name_error
from .tomlfile import read_toml, tomllib

__all__ = [
    "ParameterSet",
    "Provenance",
    "SYMBOLS",
    "BUILT_IN",
    "get_parameter_set",
    "load_parameters",
    "save_parameters",
    "resolve_parameters",
    "IDENTITY_TOLERANCE",
]

#: Relative tolerance of the consistency identities. The published C-class set
#: satisfies them to ~1.4e-5 (the values are rounded), so 1e-3 flags only real
#: inconsistencies.
IDENTITY_TOLERANCE = 1e-3

#: Full name -> (symbol, unit, meaning).
SYMBOLS: dict[str, tuple[str, str, str]] = {
    "sprung_mass": ("m_s", "kg", "sprung (body) mass per corner"),
    "unsprung_mass": ("m_u", "kg", "unsprung mass of the LFM (= hub_mass + ring_mass)"),
    "hub_mass": ("m_ta", "kg", "hub / residual unsprung mass (HFM)"),
    "ring_mass": ("m_tb", "kg", "rigid-ring (tire belt) mass (HFM)"),
    "suspension_stiffness": ("k_s", "N/m", "suspension spring (LFM, HFM-RT)"),
    "suspension_damping": ("c_s", "N s/m", "suspension damper (LFM, HFM-RT)"),
    "tire_stiffness": ("k_t", "N/m", "static tire vertical stiffness (LFM)"),
    "tire_damping": ("c_t", "N s/m", "tire-to-road damping (LFM tire, HFM contact); 0 by default"),
    "sidewall_stiffness": ("k_b", "N/m", "ring-to-hub sidewall stiffness"),
    "sidewall_damping": ("c_b", "N s/m", "ring-to-hub sidewall damping"),
    "contact_stiffness": ("k_ct", "N/m", "ring-to-road contact stiffness"),
    "bushing_stiffness": ("k_sb", "N/m", "top-mount bushing stiffness"),
    "bushing_damping": ("c_sb", "N s/m", "top-mount bushing damping"),
    "strut_stiffness": ("k_sr", "N/m", "residual strut stiffness (HFM-RB)"),
    "strut_damping": ("c_sr", "N s/m", "residual strut damping (HFM-RB)"),
    "top_mount_mass": ("m_0", "kg", "mass of the top-mount node z_0 (0: massless node)"),
}

_POSITIVE = (
    "sprung_mass",
    "unsprung_mass",
    "hub_mass",
    "ring_mass",
    "suspension_stiffness",
    "tire_stiffness",
    "sidewall_stiffness",
    "contact_stiffness",
    "bushing_stiffness",
    "strut_stiffness",
)
_OPTIONAL_DEFAULTS = {"tire_damping": 0.0, "top_mount_mass": 0.0}


def _check_value(key: str, value: object, where: str) -> float:
    """Masses and stiffnesses > 0, damping and optional masses >= 0, all finite numbers."""
    return check_finite_number(value, key, where=where, strictly_positive=key in _POSITIVE, minimum=0.0)


@dataclass(frozen=True)
class Provenance:
    """Where a parameter set comes from.

    Attributes
    ----------
    source : str
        Citation or origin of the values.
    assumed : tuple of str
        Names of the values that are not from the source but derived or assumed.
    notes : str
        How the assumed values were obtained.
    """

    source: str = "user"
    assumed: tuple[str, ...] = ()
    notes: str = ""


@dataclass(frozen=True)
class ParameterSet:
    """Per-corner parameters of one vehicle, SI units (see :data:`SYMBOLS`).

    Construct from a mapping with :meth:`from_mapping` (validates) or take a
    built-in set with :func:`get_parameter_set`. Instances are immutable;
    :meth:`replace` returns a validated copy with some values changed.
    """

    sprung_mass: float
    unsprung_mass: float
    hub_mass: float
    ring_mass: float
    suspension_stiffness: float
    suspension_damping: float
    tire_stiffness: float
    sidewall_stiffness: float
    sidewall_damping: float
    contact_stiffness: float
    bushing_stiffness: float
    bushing_damping: float
    strut_stiffness: float
    strut_damping: float
    tire_damping: float = 0.0
    top_mount_mass: float = 0.0
    name: str = "user"
    provenance: Provenance = field(default_factory=Provenance)

    def __post_init__(self) -> None:
        for key in SYMBOLS:
            _check_value(key, getattr(self, key), f"parameter set '{self.name}'")

    # -- construction ---------------------------------------------------------------------
    @classmethod
    def from_mapping(
        cls, values: Mapping[str, Any], *, name: str = "user", provenance: Provenance | None = None, where: str = ""
    ) -> ParameterSet:
        """Validate ``values`` (full names, SI units) and build a set.

        Unknown keys are rejected with the closest valid name; missing keys are
        listed; identity violations are reported as :class:`ParameterWarning`.
        """
        where = where or f"parameter set '{name}'"
        for key in values:
            if key not in SYMBOLS:
                raise unknown_name_error("parameter", key, SYMBOLS, where)
        missing = [k for k in SYMBOLS if k not in values and k not in _OPTIONAL_DEFAULTS]
        if missing:
            raise InputError(
                f'{where} is missing {", ".join(missing)} (or give base = "c-class" '
                "to take the missing values from a built-in set)"
            )
        clean = {k: _check_value(k, v, where) for k, v in values.items()}
        result = cls(**clean, name=name, provenance=provenance or Provenance())
        result.check_identities()
        return result

    def replace(self, **changes: float) -> ParameterSet:
        """Return a validated copy with ``changes`` applied (full names).

        The copy's provenance records the changed keys.
        """
        values = self.values()
        for key in changes:
            if key not in SYMBOLS:
                raise unknown_name_error("parameter", key, SYMBOLS, f"overrides of '{self.name}'")
        values.update(changes)
        notes = self.provenance.notes
        changed = ", ".join(f"{k}={v}" for k, v in changes.items())
        prov = Provenance(
            source=self.provenance.source,
            assumed=self.provenance.assumed,
            notes=(notes + "; " if notes else "") + f"overridden: {changed}",
        )
        return ParameterSet.from_mapping(values, name=f"{self.name} (modified)", provenance=prov)

    # -- views -----------------------------------------------------------------------------
    def values(self) -> dict[str, float]:
        """The numeric values as a ``{full name: value}`` dict."""
        return {k: float(getattr(self, k)) for k in SYMBOLS}

    def identity_errors(self) -> dict[str, tuple[float, float]]:
        """Relative errors of the consistency identities.

        Returns
        -------
        dict
            ``{identity: (left-hand side, right-hand side)}`` for the identities of
            ``docs/model.md`` ("Parameter sets"): ``m_ta + m_tb = m_u``, ``1/k_b + 1/k_ct = 1/k_t``,
            ``1/k_sr + 1/k_sb = 1/k_s``, ``1/c_sr + 1/c_sb = 1/c_s``, each side as
            the equivalent mass [kg], stiffness [N/m] or damping [N s/m].
        """

        def series(a: float, b: float) -> float:
            return 1.0 / (1.0 / a + 1.0 / b) if a > 0 and b > 0 else 0.0

        return {
            "hub_mass + ring_mass = unsprung_mass": (self.hub_mass + self.ring_mass, self.unsprung_mass),
            "sidewall_stiffness in series with contact_stiffness = tire_stiffness": (
                series(self.sidewall_stiffness, self.contact_stiffness),
                self.tire_stiffness,
            ),
            "strut_stiffness in series with bushing_stiffness = suspension_stiffness": (
                series(self.strut_stiffness, self.bushing_stiffness),
                self.suspension_stiffness,
            ),
            "strut_damping in series with bushing_damping = suspension_damping": (
                series(self.strut_damping, self.bushing_damping),
                self.suspension_damping,
            ),
        }

    def check_identities(self, tolerance: float = IDENTITY_TOLERANCE) -> list[str]:
        """Warn (:class:`ParameterWarning`) for every identity violated by more than ``tolerance``.

        Returns the list of messages (empty when all hold).
        """
        messages = []
        for identity, (lhs, rhs) in self.identity_errors().items():
            rel = abs(lhs - rhs) / rhs if rhs else math.inf
            if rel > tolerance:
                messages.append(
                    f"parameter set '{self.name}': {identity} does not hold: "
                    f"{lhs:.6g} vs {rhs:.6g} ({rel:.2%} off, tolerance {tolerance:.1%})"
                )
        for message in messages:
            warnings.warn(message, ParameterWarning, stacklevel=3)
        return messages

    def to_dict(self) -> dict[str, Any]:
        """A TOML/JSON-ready dict: name, provenance and values."""
        return {
            "name": self.name,
            "provenance": {
                "source": self.provenance.source,
                "assumed": list(self.provenance.assumed),
                "notes": self.provenance.notes,
            },
            "parameters": self.values(),
        }

    def to_frame(self):
        """The values as a :class:`pandas.DataFrame` with symbol, unit, meaning and provenance."""
        import pandas as pd

        rows = [
            {
                "name": k,
                "symbol": s,
                "value": getattr(self, k),
                "unit": u,
                "meaning": m,
                "assumed": k in self.provenance.assumed,
            }
            for k, (s, u, m) in SYMBOLS.items()
        ]
        return pd.DataFrame(rows).set_index("name")


# -- built-in sets ------------------------------------------------------------------------------
#: The built-in sets: TOML files in ``quartercar/data/``, read by the same loader as a user's file.
BUILT_IN = ("c-class", "test-vehicle-front")


@functools.cache
def get_parameter_set(name: str) -> ParameterSet:
    """Return a built-in parameter set by name (``"c-class"``, ``"test-vehicle-front"``).

    Examples
    --------
    >>> get_parameter_set("c-class").sprung_mass
    300.0
    """
    if name not in BUILT_IN:
        raise unknown_name_error("parameter set", name, BUILT_IN)
    from importlib.resources import files

    text = (files("quartercar") / "data" / f"{name}.toml").read_text(encoding="utf-8")
    return parameters_from_dict(tomllib.loads(text), where=f"built-in set '{name}'")


# -- TOML ---------------------------------------------------------------------------------------
_TOP_KEYS = {"name", "base", "provenance", "parameters"}
_PROVENANCE_KEYS = {"source", "assumed", "notes"}


def parameters_from_dict(data: Mapping[str, Any], where: str) -> ParameterSet:
    """Build a set from a parsed TOML document (see :func:`load_parameters` for the layout)."""
    for key in data:
        if key not in _TOP_KEYS:
            raise unknown_name_error("key", key, _TOP_KEYS, where)
    values = data.get("parameters", {})
    if not isinstance(values, Mapping):
        raise InputError(f"[parameters] in {where} must be a table of name = value")
    prov_data = data.get("provenance", {})
    if not isinstance(prov_data, Mapping):
        raise InputError(f"[provenance] in {where} must be a table")
    for key in prov_data:
        if key not in _PROVENANCE_KEYS:
            raise unknown_name_error("provenance key", key, _PROVENANCE_KEYS, where)
    name = str(data.get("name", Path(where).stem))
    base = data.get("base")
    if base is not None:
        if not isinstance(base, str):
            raise InputError(f"base in {where} must be the name of a built-in set, got {base!r}")
        base_set = get_parameter_set(base)
        merged = base_set.values()
        for key in values:
            if key not in SYMBOLS:
                raise unknown_name_error("parameter", key, SYMBOLS, where)
        merged.update(values)
        values = merged
        default_source = f"{base_set.provenance.source}; modified in {where}"
    else:
        default_source = where
    assumed = prov_data.get("assumed", [])
    if not isinstance(assumed, list) or not all(isinstance(a, str) for a in assumed):
        raise InputError(f"provenance.assumed in {where} must be a list of parameter names")
    provenance = Provenance(
        source=str(prov_data.get("source", default_source)),
        assumed=tuple(assumed),
        notes=str(prov_data.get("notes", "")),
    )
    return ParameterSet.from_mapping(values, name=name, provenance=provenance, where=where)


def load_parameters(path: str | Path) -> ParameterSet:
    """Load and validate a parameter set from a TOML file.

    The file holds an optional ``name``, an optional ``base`` (a built-in set whose
    values fill in the ones not given), a ``[provenance]`` table (``source``,
    ``assumed``, ``notes``) and a ``[parameters]`` table of full names in SI units::

        name = "my-car"
        base = "c-class"
        [provenance]
        source = "supplier data sheet 2026"
        [parameters]
        bushing_stiffness = 5.0e5   # N/m

    Raises
    ------
    InputError
        If the file is missing, not TOML, or holds an unknown key or invalid value.
    """
    return parameters_from_dict(read_toml(path, "parameter file"), where=str(path))


def save_parameters(parameters: ParameterSet, path: str | Path, *, overwrite: bool = False) -> Path:
    """Write ``parameters`` to a TOML file that :func:`load_parameters` reads back exactly.

    Raises
    ------
    InputError
        If ``path`` exists and ``overwrite`` is false.
    """
    import tomli_w

    path = Path(path)
    if path.exists() and not overwrite:
        raise InputError(f"'{path}' exists; pass overwrite=True to replace it")
    path.write_text(tomli_w.dumps(parameters.to_dict()), encoding="utf-8")
    return path


def resolve_parameters(
    spec: str | Path | Mapping[str, Any] | ParameterSet, where: str = "", base_dir: str | Path | None = None
) -> ParameterSet:
    """Turn a built-in name, a TOML path, a table or a :class:`ParameterSet` into a set.

    A table is either a parameter document (``{name, provenance, parameters = {...}}``, as
    :meth:`ParameterSet.to_dict` writes it) or flat values, optionally with a base:
    ``{base = "c-class", key = value, ...}``. A relative TOML path is taken relative to
    ``base_dir`` (the folder of the file that names it) when given.
    """
    if isinstance(spec, ParameterSet):
        return spec
    if isinstance(spec, Mapping):
        if isinstance(spec.get("parameters"), Mapping):
            return parameters_from_dict(spec, where=where or "parameter table")
        spec = dict(spec)
        base = spec.pop("base", None)
        return parameters_from_dict(
            {
                "parameters": spec,
                **({"base": base} if base else {}),
                "name": str(base or "user") + (" (modified)" if base and spec else ""),
            },
            where=where or "parameter table",
        )
    if not isinstance(spec, (str, Path)):
        raise InputError(
            f"{where or 'parameters'}: a built-in name, a .toml path, a table or a ParameterSet, got {spec!r}"
        )
    text = str(spec)
    if text in BUILT_IN:
        return get_parameter_set(text)
    path = Path(text)
    if base_dir is not None and not path.is_absolute():
        path = Path(base_dir) / path
    if text.endswith(".toml") or path.exists():
        return load_parameters(path)
    error = unknown_name_error("parameter set", text, BUILT_IN, where)
    raise InputError(f"{error}; or give the path of a parameter .toml file")
