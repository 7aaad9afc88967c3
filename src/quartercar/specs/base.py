"""The base of the typed settings: a spec table's fields with units, meanings, flags and TOML keys, built from a
TOML table and checked (``docs/model.md``, "A run: the Case").

Imports no numpy or scipy, so that the command line starts fast.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, ClassVar, TypeVar

from ..errors import InputError, check_finite_number, unknown_name_error
from ..units import has_units, parse_quantity

__all__ = ["MODEL_NAMES", "model_name", "option", "Spec"]


#: Names of the reference models (``docs/model.md``, "Topologies"); case-insensitive on input.
MODEL_NAMES = ("lfm", "hfm-rt", "hfm-rb", "hfm-rb-dual-path", "hfm-fr")


REL = 1e-9  # tolerance for "a whole multiple of the plant step"


SpecType = TypeVar("SpecType", bound="Spec")


def model_name(name: object, where: str = "") -> str:
    """A reference model name, case-insensitive (``HFM-RB`` is ``hfm-rb``); unknown names suggest the nearest."""
    text = str(name).strip().lower().replace("_", "-")
    if text not in MODEL_NAMES:
        raise unknown_name_error("model", str(name), MODEL_NAMES, where)
    return text


def option(
    default: Any = None,
    unit: str = "",
    help: str = "",
    *,
    flag: str | None = None,
    key: str | None = None,
    factory: Any = None,
) -> Any:
    """A spec field with its unit, meaning, optional CLI flag and TOML key (when it differs from the name)."""
    metadata = {"unit": unit, "help": help, "flag": flag, "key": key}
    if factory is not None:
        return field(default_factory=factory, metadata=metadata)
    return field(default=default, metadata=metadata)


def _default(f: dataclasses.Field) -> Any:
    factory: Any = f.default_factory
    return f.default if f.default is not dataclasses.MISSING else factory()


def is_int(value: object) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def is_number(value: object) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


@dataclass(frozen=True)
class Spec:
    """Base of the spec tables: construction from a TOML table and back, and checked values."""

    TABLE: ClassVar[str] = ""

    # -- checks used by __post_init__ -------------------------------------------------------------
    def _where(self, name: str) -> str:
        return f"[{self.TABLE}] {self.key_of(name)}"

    def _number(self, name: str, *, positive: bool = True, optional: bool = False) -> None:
        """Check a number; text with a unit (``RoadSpec(speed_mps="90 km/h")``) becomes the SI number, as in files."""
        value = getattr(self, name)
        if optional and value is None:
            return
        if isinstance(value, str) and has_units(self.unit_of(name)):
            value = parse_quantity(value, self.unit_of(name), self._where(name))
            object.__setattr__(self, name, value)
        check_finite_number(value, self._where(name), strictly_positive=positive, minimum=None if positive else 0.0)

    def _whole(self, name: str, minimum: int = 1) -> None:
        value = getattr(self, name)
        if not is_int(value) or value < minimum:
            raise InputError(f"{self._where(name)} must be a whole number >= {minimum}, got {value!r}")

    def _choice(self, name: str, allowed) -> None:
        value = getattr(self, name)
        if value not in allowed:
            raise unknown_name_error(f"value of {self._where(name)}", str(value), allowed)

    # -- tables -------------------------------------------------------------------------------------
    @classmethod
    def key_of(cls, name: str) -> str:
        """The TOML key of a field (``road_class`` is ``class``)."""
        for f in dataclasses.fields(cls):
            if f.name == name:
                return f.metadata.get("key") or f.name
        return name

    @classmethod
    def keys(cls) -> dict[str, str]:
        """TOML key -> field name."""
        return {(f.metadata.get("key") or f.name): f.name for f in dataclasses.fields(cls)}

    @classmethod
    def from_table(cls: type[SpecType], table: Mapping[str, Any], where: str = "") -> SpecType:
        """The spec of a parsed TOML table; unknown keys are errors naming the nearest one."""
        place = f"{where}: " if where else ""
        if not isinstance(table, Mapping):
            raise InputError(f"{place}[{cls.TABLE}] must be a table, got {table!r}")
        keys = cls.keys()
        for key in table:
            if key not in keys:
                raise unknown_name_error(f"key in [{cls.TABLE}]", key, keys, where)
        try:
            values = {keys[k]: cls._typed(keys[k], tuple(v) if isinstance(v, list) else v) for k, v in table.items()}
            return cls(**values)
        except InputError as exc:
            text = str(exc)
            raise InputError(f"{place}{text if f'[{cls.TABLE}]' in text else f'[{cls.TABLE}] {text}'}") from None

    def to_table(self) -> dict[str, Any]:
        """The TOML table (``None`` values left out: TOML has no null; tuples as lists)."""
        out = {}
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if value is None:
                continue
            out[f.metadata.get("key") or f.name] = list(value) if isinstance(value, tuple) else value
        return out

    def replace(self: SpecType, **changes: Any) -> SpecType:
        """A checked copy with ``changes`` (field names; a value may be text with a unit, ``"50 km/h"``)."""
        names = {f.name for f in dataclasses.fields(self)}
        for name in changes:
            if name not in names:
                raise unknown_name_error(f"key in [{self.TABLE}]", name, sorted(names))
        return dataclasses.replace(self, **{k: self._typed(k, v) for k, v in changes.items()})

    @classmethod
    def unit_of(cls, name: str) -> str:
        """The SI unit of a field (``""`` when it has none)."""
        return next((f.metadata.get("unit", "") for f in dataclasses.fields(cls) if f.name == name), "")

    @classmethod
    def _typed(cls, name: str, value: Any) -> Any:
        """A value as typed: text with a unit (``"50 km/h"``) in a field with a unit becomes the SI number."""
        unit = cls.unit_of(name)
        if isinstance(value, str) and has_units(unit):
            return parse_quantity(value, unit, f"[{cls.TABLE}] {cls.key_of(name)}")
        return value

    @classmethod
    def flag_names(cls) -> dict[str, str]:
        """``"[table] key"`` -> its command-line flag, for every field that has one."""
        return {
            f"[{cls.TABLE}] {cls.key_of(f.name)}": f.metadata["flag"]
            for f in dataclasses.fields(cls)
            if f.metadata.get("flag")
        }

    @classmethod
    def describe(cls) -> list[dict[str, Any]]:
        """Key, default, unit and meaning of every field (for reference docs and CLI help)."""
        rows = []
        for f in dataclasses.fields(cls):
            default = _default(f)
            rows.append(
                {
                    "key": f.metadata.get("key") or f.name,
                    "name": f.name,
                    "default": default,
                    "unit": f.metadata.get("unit", ""),
                    "meaning": f.metadata.get("help", ""),
                    "flag": f.metadata.get("flag"),
                }
            )
        return rows

    @classmethod
    def default_of(cls, name: str) -> Any:
        for f in dataclasses.fields(cls):
            if f.name == name:
                return _default(f)
        raise KeyError(name)
