"""One registry of controller kinds: what ``[controller] kind = "..."`` and ``--controller`` accept.

A kind is a name, a spec dataclass (its options: the keys of the ``[controller]`` table, their
defaults, units and which of them the CLI exposes as flags) and a factory that makes a fresh
controller for a :class:`~quartercar.case.Case`::

    from quartercar.control import register
    from quartercar.specs import ControllerSpec, option

    @dataclass(frozen=True)
    class BodyDamperSpec(ControllerSpec):
        kind: str = "body-damper"
        gain: float = option(1500.0, "N s/m", "force per body velocity")

    register("body-damper", lambda spec, case: BodyDamper(spec.gain), spec=BodyDamperSpec)

A registered kind is usable in a case file, on the CLI and as a sweep axis value, with no other
module edited. In-process, :func:`register` is enough. Another process (the CLI, pool and Dask
workers) finds a kind through the entry-point group ``quartercar.controllers`` of an installed
package: the entry point's name is the kind, its object a :class:`ControllerKind` (or a factory,
registered with the plain :class:`~quartercar.specs.controllers.ControllerSpec`).

Three roles a kind may play:

* a force controller (``reset(plant, period)``, ``command(t, x) -> u``; see
  :class:`~quartercar.control.Controller`);
* with ``feedback``: a linear time-invariant law ``u = -K x`` whose continuous loop has modes,
  frequency responses and exact analytic band statistics;
* with ``semi_active=True``: a damper law that requests a damper coefficient; the engine owns the
  damper's physics (the spec subclasses :class:`~quartercar.specs.controllers.DamperSpec`, whose range and
  levels define the damper; see :mod:`quartercar.control.semiactive`).

Everything else a kind decides (its plant, its runner, whether it is linear, its continuous counterpart, its
checks) is a hook of its entry (:mod:`quartercar.control.kind`), so that a registered kind gets every method of
:class:`~quartercar.case.Case` the built-in ones get. The built-in kinds are :mod:`quartercar.control.kinds`.

This module imports no numpy: the built-in factories import what they need when called.
"""

from __future__ import annotations

import dataclasses
import warnings
from collections.abc import Callable, Mapping
from typing import Any

from ..errors import InputError, ParameterWarning, unknown_name_error
from ..specs.controllers import ControllerSpec, LqrSpec, MpcSpec, PythonSpec, SemiActiveSpec
from .kind import ControllerKind
from .kinds import BUILT_IN

__all__ = [
    "ControllerKind",
    "register",
    "unregister",
    "get_kind",
    "kind_names",
    "controller_spec",
    "ENTRY_POINT_GROUP",
]

ENTRY_POINT_GROUP = "quartercar.controllers"

_REGISTRY: dict[str, ControllerKind] = {kind.name: kind for kind in BUILT_IN}


def register(
    kind: str | ControllerKind,
    factory: Callable | None = None,
    *,
    spec: type[ControllerSpec] = ControllerSpec,
    replace: bool = False,
    **hooks: Any,
) -> ControllerKind:
    """Register a controller kind (see the module docstring); returns it.

    Parameters
    ----------
    kind : str or ControllerKind
        The name, or a whole entry.
    factory : callable
        ``factory(spec, case)`` -> a fresh controller.
    spec : type
        Its spec (the keys of ``[controller]``).
    replace : bool
        Replace a kind of the same name.
    **hooks
        ``feedback``, ``continuous``, ``plant``, ``runner``, ``linear``, ``outputs``, ``recordable``,
        ``check``, ``design``, ``semi_active``, ``force_actuator``, ``label``, ``description``
        (:class:`~quartercar.control.kind.ControllerKind`).

    Raises
    ------
    InputError
        When the name is taken and ``replace`` is false.
    """
    if isinstance(kind, ControllerKind):
        entry = kind
    elif factory is None:
        raise TypeError(f"register('{kind}', factory): the factory is missing")
    else:
        names = {f.name for f in dataclasses.fields(ControllerKind)} - {"name", "factory", "spec"}
        for name in hooks:
            if name not in names:
                raise TypeError(f"register('{kind}'): unknown hook '{name}'; allowed: {', '.join(sorted(names))}")
        entry = ControllerKind(kind, factory, spec, **hooks)
    if entry.name in _REGISTRY and not replace:
        raise InputError(f"controller kind '{entry.name}' is already registered; pass replace=True to replace it")
    _REGISTRY[entry.name] = entry
    return entry


def unregister(kind: str) -> None:
    """Remove a registered kind (tests, plug-in reloads)."""
    _REGISTRY.pop(kind, None)


def _entry_points():
    from importlib.metadata import entry_points

    return {ep.name: ep for ep in entry_points(group=ENTRY_POINT_GROUP)}


def kind_names() -> list[str]:
    """Every kind: registered ones, then those of installed packages' entry points."""
    names = list(_REGISTRY)
    return names + [name for name in _entry_points() if name not in _REGISTRY]


def get_kind(kind: str, where: str = "") -> ControllerKind:
    """The kind registered as ``kind`` (or installed through an entry point), else an error naming the nearest."""
    if kind in _REGISTRY:
        return _REGISTRY[kind]
    if str(kind).lower() in _REGISTRY:  # names are case-insensitive: "LQR" is "lqr"
        return _REGISTRY[str(kind).lower()]
    points = _entry_points()
    if kind in points:
        loaded = points[kind].load()
        entry = loaded if isinstance(loaded, ControllerKind) else ControllerKind(kind, loaded)
        if entry.name != kind:
            entry = dataclasses.replace(entry, name=kind)
        return register(entry, replace=True)
    raise unknown_name_error("controller kind", str(kind), list(_REGISTRY) + list(points), where)


#: Keys of the flat ``[controller]`` table of earlier versions: accepted for any built-in kind (a key that
#: belongs to another kind is ignored with a warning), so that every earlier scenario file still runs.
_FLAT_CONTROLLER_KEYS = {k for spec in (LqrSpec, MpcSpec, SemiActiveSpec, PythonSpec) for k in spec.keys()}
_BUILT_IN_NAMES = {kind.name for kind in BUILT_IN}


def controller_spec(table: Mapping[str, Any], where: str = "", *, lenient: bool = False) -> ControllerSpec:
    """The typed spec of a ``[controller]`` table (its ``kind`` picks the spec class from the registry).

    ``lenient``: drop keys the kind does not have (used when a sweep or :meth:`Case.with_value`
    switches the kind of an existing controller). Otherwise keys of the earlier flat table that
    belong to another built-in kind are ignored with a warning, and any other key is an error.
    """
    place = f"{where}: " if where else ""
    if not isinstance(table, Mapping):
        raise InputError(f"{place}[controller] must be a table, got {table!r}")
    kind_name = table.get("kind", "passive")
    kind = get_kind(str(kind_name), f"{where} [controller] kind" if where else "[controller] kind")
    keys = kind.spec.keys()
    values = {}
    for key, value in table.items():
        if key in keys:
            values[key] = value
        elif lenient:
            continue
        elif kind.name in _BUILT_IN_NAMES and key in _FLAT_CONTROLLER_KEYS:
            warnings.warn(
                f"{place}[controller] {key} does not apply to kind '{kind.name}' (ignored)",
                ParameterWarning,
                stacklevel=3,
            )
        else:
            raise unknown_name_error(f"key in [controller] (kind '{kind.name}')", key, keys, where)
    values["kind"] = kind.name
    return kind.spec.from_table(values, where)
