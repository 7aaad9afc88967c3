"""Parameter sets as files: the built-in sets (the TOML files of ``quartercar/data/parameters/``, found by
scanning it), a user's TOML file with an optional base, and the resolution of a name, path or table into a set.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from importlib.resources import files
from pathlib import Path
from typing import Any

from ..errors import InputError, unknown_name_error
from ..tomlfile import read_toml, tomllib
from .identities import derive_values
from .parameters import SYMBOLS, ParameterSet, Provenance, check_value

__all__ = [
    "DEFAULT_PARAMETERS",
    "BUILT_IN",
    "get_parameter_set",
    "parameters_from_dict",
    "load_parameters",
    "save_parameters",
    "resolve_parameters",
]


# -- built-in sets ------------------------------------------------------------------------------
#: The set a case uses when none is named: the source's C-class passenger car.
DEFAULT_PARAMETERS = "c-class"

#: The built-in sets: the TOML files of ``quartercar/data/parameters/`` (found by scanning it), read by the same
#: loader as a user's file.
BUILT_IN = tuple(
    sorted(
        entry.name[: -len(".toml")]
        for entry in (files("quartercar") / "data" / "parameters").iterdir()
        if entry.name.endswith(".toml")
    )
)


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
    text = (files("quartercar") / "data" / "parameters" / f"{name}.toml").read_text(encoding="utf-8")
    return parameters_from_dict(tomllib.loads(text), where=f"built-in set '{name}'")


# -- TOML ---------------------------------------------------------------------------------------
_TOP_KEYS = {"name", "base", "provenance", "parameters"}


_PROVENANCE_KEYS = {"source", "assumed", "notes", "base", "given", "derived"}


_LOADING: set[Path] = set()  # the parameter files being read (a base that names one of them is a cycle)


def _base_set(base: str, where: str) -> ParameterSet:
    """A file's ``base``: a built-in set's name, or a parameter file (relative to the folder of ``where``)."""
    if base.lower() in BUILT_IN:
        return get_parameter_set(base)
    folder = Path(where).parent if where.endswith(".toml") else None
    path = Path(base) if folder is None or Path(base).is_absolute() else folder / base
    if not (base.endswith(".toml") or path.is_file()):
        raise InputError(f"{where}: base: {unknown_name_error('parameter set', base, BUILT_IN)}")
    if path.resolve() in _LOADING:
        raise InputError(f"{where}: base '{base}' is itself, or a file based on it: a cycle")
    try:
        return load_parameters(path)
    except InputError as exc:
        raise InputError(f"{where}: base: {exc}") from None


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
            raise InputError(f"base in {where} must be a built-in set's name or a parameter file, got {base!r}")
        base_set = _base_set(base, where)
        clean = {k: check_value(k, v, where) for k, v in values.items()}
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
    assumed = lists["assumed"]
    if base is not None and "assumed" not in prov_data:  # what the base assumed and this file keeps stays assumed
        kept = [n for n in base_set.provenance.assumed if n not in given and n not in derived]
        assumed = tuple(dict.fromkeys((*assumed, *kept)))
    provenance = Provenance(
        source=str(prov_data.get("source", default_source)),
        assumed=assumed,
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
    _LOADING.add(Path(path).resolve())
    try:
        return parameters_from_dict(read_toml(path, "parameter file"), where=str(path))
    finally:
        _LOADING.discard(Path(path).resolve())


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
