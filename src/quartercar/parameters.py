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

import dataclasses
import functools
import math
import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .errors import InputError, ParameterWarning, check_finite_number, unknown_name_error
from .tomlfile import read_toml, tomllib
from .units import parse_quantity

__all__ = [
    "TOTALS",
    "PARTS",
    "derive_values",
    "IDENTITIES",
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

#: Values of road vehicles, per corner (``docs/model.md``, "Plausibility"): name -> (low, high, the unit a value
#: outside is usually written in and its factor to SI). A value outside gives a :class:`ParameterWarning`, never an
#: error (a test rig or a truck may need it); the message shows the user's own value in that unit.
PLAUSIBLE_RANGES: dict[str, tuple[float, float, str, float]] = {
    "sprung_mass": (50.0, 2500.0, "kg for the whole vehicle", 0.25),
    "unsprung_mass": (8.0, 300.0, "g", 1e-3),
    "suspension_stiffness": (5e3, 5e5, "N/mm", 1e3),
    "suspension_damping": (100.0, 3e4, "N s/mm", 1e3),
    "tire_stiffness": (5e4, 3e6, "N/mm", 1e3),
}


def _check_value(key: str, value: object, where: str) -> float:
    """Masses and stiffnesses > 0, damping and optional masses >= 0, all finite numbers (text may carry a unit,
    ``"19 N/mm"``)."""
    value = parse_quantity(value, SYMBOLS[key][1], f"{where} {key}")
    return check_finite_number(value, key, where=where, strictly_positive=key in _POSITIVE, minimum=0.0)


def _plausibility_hint(key: str, value: float) -> str:
    """What a value outside the range of road vehicles was probably meant as, in the user's own number."""
    low, high, usual, factor = PLAUSIBLE_RANGES[key]
    unit = SYMBOLS[key][1]
    meant = value * factor
    if key == "sprung_mass":
        return f"a sprung mass is per corner: {value:g} {usual} is {meant:g} kg per corner"
    if low <= meant <= high:
        return f"{value:g} {usual} written as {unit}? {value:g} {usual} = {meant:g} {unit}"
    return f"per corner, in {unit}"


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
    base : str
        The built-in set that filled in the values not given ("" when every value was given).
    given : tuple of str
        Names of the values given explicitly (in the file, table or overrides).
    derived : tuple of str
        Names of the values derived by the identities from the base set's ratios
        (:func:`derive_values`).
    """

    source: str = "user"
    assumed: tuple[str, ...] = ()
    notes: str = ""
    base: str = ""
    given: tuple[str, ...] = ()
    derived: tuple[str, ...] = ()

    def origin(self, name: str) -> str:
        """Where the value of ``name`` came from: ``given``, ``derived`` or ``base <set>``."""
        if name in self.derived:
            return "derived"
        if self.base and name not in self.given:
            return f"base {self.base}"
        return "given"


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
        result.check_plausibility()
        return result

    def replace(self, *, keep_identities: bool = False, **changes: float) -> ParameterSet:
        """Return a validated copy with ``changes`` applied (full names).

        By default each value moves alone (as in a sensitivity study). ``keep_identities`` re-derives
        the dependent values that are not in ``changes`` from this set's ratios (:func:`derive_values`):
        a stiffer bushing then keeps the static suspension stiffness. The copy's provenance records
        the changed and the derived keys.
        """
        where = f"overrides of '{self.name}'"
        for key in changes:
            if key not in SYMBOLS:
                raise unknown_name_error("parameter", key, SYMBOLS, where)
        clean = {k: _check_value(k, v, where) for k, v in changes.items()}
        values, derived = (
            derive_values(self.values(), clean, where)
            if keep_identities
            else (
                {**self.values(), **clean},
                (),
            )
        )
        notes = self.provenance.notes
        changed = ", ".join(f"{k}={v}" for k, v in changes.items())
        extra = f"; derived: {', '.join(derived)}" if derived else ""
        prov = Provenance(
            source=self.provenance.source,
            assumed=self.provenance.assumed,
            notes=(notes + "; " if notes else "") + f"overridden: {changed}{extra}",
            base=self.provenance.base,
            given=tuple(dict.fromkeys((*self.provenance.given, *changes))),
            derived=tuple(d for d in (*self.provenance.derived, *derived) if d not in changes),
        )
        return ParameterSet.from_mapping(values, name=f"{self.name} (modified)", provenance=prov)

    def with_total(self, name: str, value: float) -> ParameterSet:
        """A copy with an LFM-level value changed and the HFM-level parts it stands for re-derived.

        ``name`` is one of :data:`TOTALS` (the values a user knows: suspension stiffness and damping, tire
        stiffness, sprung and unsprung mass). Its parts by the identities (:data:`IDENTITIES`: ring and hub
        mass; sidewall and contact; bushing and residual strut) keep their shares of it, so both scale with
        the total and the identity holds as it held; the new values override given ones. A total without
        parts (the sprung mass) changes alone. The provenance records the change and the re-derived parts.

        Examples
        --------
        >>> p = get_parameter_set("c-class").with_total("tire_stiffness", 2 * 244000.0)
        >>> round(p.sidewall_stiffness / 1804000.0, 6), round(p.contact_stiffness / 282160.0, 6)
        (2.0, 2.0)
        """
        if name not in TOTALS:
            raise unknown_name_error("LFM-level value", name, TOTALS, f"with_total of '{self.name}'")
        clean = _check_value(name, value, f"with_total of '{self.name}'")
        old = getattr(self, name)
        factor = clean / old if old else 1.0
        parts = {part: getattr(self, part) * factor for part in PARTS.get(name, ())}
        changed = self.replace(**{name: clean, **parts})
        if not parts:
            return changed
        prov = changed.provenance
        derived = tuple(dict.fromkeys((*self.provenance.derived, *parts)))
        notes = f"{prov.notes}; {', '.join(parts)} re-derived from {name} (scaled with it)"
        given = tuple(g for g in prov.given if g not in parts)
        return dataclasses.replace(
            changed, provenance=dataclasses.replace(prov, notes=notes, derived=derived, given=given)
        )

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

        v = self.values()
        return {
            _identity_text(total, ratio, dependent, kind): (_combine(kind, v[ratio], v[dependent]), v[total])
            for total, ratio, dependent, kind in IDENTITIES
        }

    def check_identities(self, tolerance: float = IDENTITY_TOLERANCE) -> list[str]:
        """Warn (:class:`ParameterWarning`) for every identity violated by more than ``tolerance``.

        Each message names the value that would satisfy the identity. Returns the list of messages
        (empty when all hold).
        """
        messages = []
        v = self.values()
        for total, ratio, dependent, kind in IDENTITIES:
            lhs, rhs = _combine(kind, v[ratio], v[dependent]), v[total]
            rel = abs(lhs - rhs) / rhs if rhs else math.inf
            if rel > tolerance:
                fix = _remainder(kind, v[total], v[ratio])
                hint = (
                    f"; set {dependent} = {fix:.6g} to keep {total} = {v[total]:.6g} "
                    f"(or leave {dependent} out of a file with a base to derive it)"
                    if fix is not None
                    else f"; no {dependent} can keep {total} = {v[total]:.6g} with {ratio} = {v[ratio]:.6g}"
                )
                messages.append(
                    f"parameter set '{self.name}': {_identity_text(total, ratio, dependent, kind)} does not hold: "
                    f"{lhs:.6g} vs {rhs:.6g} ({rel:.2%} off, tolerance {tolerance:.1%}){hint}"
                )
        for message in messages:
            warnings.warn(message, ParameterWarning, stacklevel=3)
        return messages

    def check_plausibility(self) -> list[str]:
        """Warn (:class:`ParameterWarning`) for every value outside :data:`PLAUSIBLE_RANGES`; returns the messages."""
        messages = []
        for key, (low, high, _, _) in PLAUSIBLE_RANGES.items():
            value, unit = getattr(self, key), SYMBOLS[key][1]
            if not low <= value <= high and not (value == 0 and "damping" in key):  # 0: undamped on purpose
                messages.append(
                    f"parameter set '{self.name}': {key} = {value:g} {unit} is outside the range of road vehicles "
                    f"({low:g}-{high:g} {unit}); {_plausibility_hint(key, value)}"
                )
        for message in messages:
            warnings.warn(message, ParameterWarning, stacklevel=3)
        return messages

    def to_dict(self) -> dict[str, Any]:
        """A TOML/JSON-ready dict: name, provenance and values."""
        p = self.provenance
        provenance = {
            "source": p.source,
            "assumed": list(p.assumed),
            "notes": p.notes,
            "base": p.base,
            "given": list(p.given),
            "derived": list(p.derived),
        }
        return {"name": self.name, "provenance": provenance, "parameters": self.values()}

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
                "origin": self.provenance.origin(k),
                "assumed": k in self.provenance.assumed,
            }
            for k, (s, u, m) in SYMBOLS.items()
        ]
        return pd.DataFrame(rows).set_index("name")


# -- identities and derived values --------------------------------------------------------------
#: The identities between the LFM-level totals and the HFM-level parts (``docs/model.md``,
#: "Parameter sets"): (total, ratio part, dependent part, "sum" | "series"). Deriving, the ratio part
#: keeps its share of the total from the base set and the dependent part follows from the identity.
IDENTITIES = (
    ("unsprung_mass", "ring_mass", "hub_mass", "sum"),
    ("tire_stiffness", "sidewall_stiffness", "contact_stiffness", "series"),
    ("suspension_stiffness", "bushing_stiffness", "strut_stiffness", "series"),
    ("suspension_damping", "bushing_damping", "strut_damping", "series"),
)


#: The LFM-level values, which a user of any model knows, and the HFM-level parts each one stands for.
PARTS: dict[str, tuple[str, ...]] = {total: (ratio, dependent) for total, ratio, dependent, _ in IDENTITIES}
TOTALS = ("sprung_mass", "unsprung_mass", "suspension_stiffness", "suspension_damping", "tire_stiffness")


def _identity_text(total: str, ratio: str, dependent: str, kind: str) -> str:
    return f"{dependent} + {ratio} = {total}" if kind == "sum" else f"{dependent} in series with {ratio} = {total}"


def _combine(kind: str, a: float, b: float) -> float:
    if kind == "sum":
        return a + b
    return 1.0 / (1.0 / a + 1.0 / b) if a > 0 and b > 0 else 0.0


def _remainder(kind: str, total: float, part: float) -> float | None:
    """The other part that makes ``part`` and it add up to ``total`` (None when none can)."""
    if kind == "sum":
        return total - part if total > part else None
    inverse = 1.0 / total - 1.0 / part if total > 0 and part > 0 else 0.0
    return 1.0 / inverse if inverse > 0 else None


def _damping_ratio(c: float, k: float, m: float) -> float:
    return c / (2.0 * math.sqrt(k * m))


def derive_values(base: Mapping[str, float], given: Mapping[str, float], where: str = "") -> tuple[dict, tuple]:
    """The full set of values: ``given`` on ``base``, with the dependent values derived.

    A value that is not given is derived when one of the values it depends on differs from the base
    set, keeping the base set's dimensionless ratios (the way the built-in ``test-vehicle-front`` was
    made from the C-class set): the suspension damping keeps its damping ratio
    ``c_s / (2 sqrt(k_s m_s))``; per identity (:data:`IDENTITIES`) the ring mass keeps its share of
    the unsprung mass, the sidewall and the bushing keep ``k_b / k_t``, ``k_sb / k_s`` and
    ``c_sb / c_s``, and the hub mass, contact stiffness and residual strut follow from the identity
    (when one part is given, the other follows from the identity instead);
    the sidewall damping keeps the ring's damping ratio ``c_b / (2 sqrt(k_b m_tb))``. A total that is
    not given but both of whose parts are is their sum (series). A given value always wins.

    Returns
    -------
    values : dict
    derived : tuple of str
        The names derived, in order.

    Raises
    ------
    InputError
        When given values leave no valid dependent value (e.g. ``suspension_damping >= bushing_damping``).
    """
    values = {**base, **given}
    changed = {k for k, v in given.items() if v != base.get(k)}
    derived: list[str] = []

    def derive(name: str, inputs: tuple[str, ...], make) -> None:
        if name in given or not changed.intersection(inputs):
            return
        value = make()
        if value is None:
            raise InputError(
                f"{where}: {name} cannot be derived from "
                + ", ".join(f"{i} = {values[i]:.6g}" for i in inputs)
                + f"; give {name} (or values that allow it)"
            )
        values[name] = value
        derived.append(name)
        changed.add(name)

    for total, ratio, dependent, kind in IDENTITIES:  # a total from two given parts
        if total not in given and ratio in given and dependent in given:
            derive(total, (ratio, dependent), lambda k=kind, a=ratio, b=dependent: _combine(k, values[a], values[b]))
    zeta_s = _damping_ratio(base["suspension_damping"], base["suspension_stiffness"], base["sprung_mass"])
    derive(
        "suspension_damping",
        ("sprung_mass", "suspension_stiffness"),
        lambda: zeta_s * 2.0 * math.sqrt(values["suspension_stiffness"] * values["sprung_mass"]),
    )
    for total, ratio, dependent, kind in IDENTITIES:
        if dependent in given and ratio not in given:  # one part given: the other follows from the identity
            ratio, dependent = dependent, ratio
        elif ratio not in given:  # no part given: the ratio part keeps its share of the total
            share = base[ratio] / base[total]
            derive(ratio, (total,), lambda s=share, t=total: s * values[t])
        derive(dependent, (total, ratio), lambda k=kind, t=total, a=ratio: _remainder(k, values[t], values[a]))
    zeta_b = _damping_ratio(base["sidewall_damping"], base["sidewall_stiffness"], base["ring_mass"])
    derive(
        "sidewall_damping",
        ("sidewall_stiffness", "ring_mass"),
        lambda: zeta_b * 2.0 * math.sqrt(values["sidewall_stiffness"] * values["ring_mass"]),
    )
    return values, tuple(derived)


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
    name = name.lower() if name.lower() in BUILT_IN else name  # names are case-insensitive
    if name not in BUILT_IN:
        raise unknown_name_error("parameter set", name, BUILT_IN)
    from importlib.resources import files

    text = (files("quartercar") / "data" / f"{name}.toml").read_text(encoding="utf-8")
    return parameters_from_dict(tomllib.loads(text), where=f"built-in set '{name}'")


# -- TOML ---------------------------------------------------------------------------------------
_TOP_KEYS = {"name", "base", "provenance", "parameters"}
_PROVENANCE_KEYS = {"source", "assumed", "notes", "base", "given", "derived"}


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
    for key in values:
        if key not in SYMBOLS:
            raise unknown_name_error("parameter", key, SYMBOLS, where)
    lists = {}
    for key in ("assumed", "given", "derived"):
        names = prov_data.get(key, [])
        if not isinstance(names, list) or not all(isinstance(a, str) and a in SYMBOLS for a in names):
            raise InputError(f"provenance.{key} in {where} must be a list of parameter names, got {names!r}")
        lists[key] = tuple(names)
    given = tuple(k for k in SYMBOLS if k in values)
    base = data.get("base")
    derived: tuple[str, ...] = ()
    if base is not None:
        if not isinstance(base, str):
            raise InputError(f"base in {where} must be the name of a built-in set, got {base!r}")
        try:
            base_set = get_parameter_set(base)
        except InputError as exc:
            raise InputError(f"{where}: base: {exc}") from None
        clean = {k: _check_value(k, v, where) for k, v in values.items()}
        values, derived = derive_values(base_set.values(), clean, where)
        default_source = f"{base_set.provenance.source}; modified in {where}"
    else:
        default_source = where
    notes = str(prov_data.get("notes", ""))
    if derived and "derived" not in notes:
        notes = (
            (notes + "; " if notes else "")
            + "derived by the identities from the base set's ratios: "
            + ", ".join(derived)
        )
    provenance = Provenance(
        source=str(prov_data.get("source", default_source)),
        assumed=lists["assumed"],
        notes=notes,
        base=str(prov_data.get("base", base or "")),
        given=lists["given"] if "given" in prov_data else given,
        derived=lists["derived"] if "derived" in prov_data else derived,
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
    if text.lower() in BUILT_IN:
        return get_parameter_set(text)
    path = Path(text)
    if base_dir is not None and not path.is_absolute():
        path = Path(base_dir) / path
    if text.endswith(".toml") or path.is_file():
        return load_parameters(path)
    error = unknown_name_error("parameter set", text, BUILT_IN, where)
    raise InputError(f"{error}; or give the path of a parameter .toml file")
