"""What the explorer found, kept: a case file with its vehicle file, and the command line of the same numbers.

``save_case`` writes ``NAME.toml`` (the case, its ``[model] parameters`` naming the vehicle file beside it) and
``NAME-vehicle.toml`` (the corner's parameter set, or the car), both read back by ``Case.from_toml`` and
``--parameters`` to the same numbers; it overwrites neither unless asked. ``command_line`` is the ``quartercar
bands`` line of a case: every value that differs from its default and has a flag, and the vehicle by its built-in
name or its file; what has no flag is named, not dropped silently.
"""

from __future__ import annotations

import dataclasses
import shlex
from pathlib import Path

from ..errors import InputError

__all__ = ["save_case", "command_line", "vehicle_file_of"]


def vehicle_file_of(path: str | Path) -> Path:
    """The vehicle file written beside a case file: ``my-case.toml`` -> ``my-case-vehicle.toml``."""
    path = Path(path)
    return path.with_name(f"{path.stem}-vehicle.toml")


def save_case(case, path: str | Path, *, overwrite: bool = False) -> tuple[Path, Path]:
    """Write ``case`` as a case file and its vehicle as a parameter (or car) file beside it; ``(case, vehicle)``.

    Raises
    ------
    InputError
        For a name that is not a ``.toml`` file, a folder that does not exist, or a file that exists (without
        ``overwrite``); nothing is written then.
    """
    import tomli_w

    path = Path(path)
    if path.suffix.lower() != ".toml":
        raise InputError(f"a case file ends in .toml, got '{path}'")
    if not path.parent.is_dir():
        raise InputError(f"the folder '{path.parent}' of '{path.name}' does not exist")
    vehicle = vehicle_file_of(path)
    if not overwrite:
        for target in (path, vehicle):
            if target.exists():
                raise InputError(f"'{target}' exists: tick 'overwrite' to replace it, or choose another name")
    data = case.to_dict()
    vehicle.write_text(tomli_w.dumps(data["model"]["parameters"]), encoding="utf-8")
    data["model"]["parameters"] = vehicle.name  # relative to the case file's folder
    path.write_text(tomli_w.dumps(data), encoding="utf-8")
    return path, vehicle


def _built_in_name(case) -> str | None:
    """The built-in name of the case's vehicle when it is that set unchanged."""
    if case.is_car:
        from ..car_case import car_parameters

        name = case.parameters.name
        try:
            same = car_parameters(name, "").to_dict() == case.parameters.to_dict()
        except InputError:
            return None
        return name if same else None
    from ..model.parameter_files import BUILT_IN, resolve_parameters

    name = case.parameters.name
    return name if name in BUILT_IN and resolve_parameters(name).to_dict() == case.parameters.to_dict() else None


def _flag_value(value) -> str:
    if isinstance(value, tuple):
        return ",".join(_flag_value(v) for v in value)
    if isinstance(value, bool):
        return str(value).lower()
    return repr(float(value)) if isinstance(value, float) else str(value)


def command_line(case, vehicle_file: str | Path | None = None) -> tuple[str, list[str]]:
    """``(command, unexpressed)``: the ``quartercar bands`` line that gives ``case``'s band table, and the
    ``[table] key`` of each value that differs from its default but has no flag (the case file keeps those).

    ``vehicle_file``: the saved vehicle file, for a vehicle that is not a built-in set as it is (without one the
    line names ``VEHICLE.toml`` and ``unexpressed`` says so).
    """
    from ..specs.run import RunSpec

    parts = ["quartercar", "bands", "--model", case.model]
    unexpressed: list[str] = []
    if case.is_car:
        parts += ["--vehicle", "car"]
    name = _built_in_name(case)
    if name is None:
        if vehicle_file is None:
            unexpressed.append("[model] parameters (save the case: its vehicle file)")
        name = str(vehicle_file or "VEHICLE.toml")
    parts += ["--parameters", name, "--controller", case.controller.kind]
    specs = (case.controller, case.actuator, case.loop, case.road, case.tire)
    for spec in specs:
        for f in dataclasses.fields(spec):
            value = getattr(spec, f.name)
            if f.name == "kind" and spec is case.controller:
                continue
            if value == type(spec).default_of(f.name):
                continue
            if f.metadata.get("flag"):
                parts += [f.metadata["flag"], _flag_value(value)]
            else:
                unexpressed.append(f"[{spec.TABLE}] {spec.key_of(f.name)}")
    if case.method() == "time":  # a simulation depends on its length (the command's default is 200 s) and seed
        run = case.run
        for f in dataclasses.fields(RunSpec):
            value, default = getattr(run, f.name), RunSpec.default_of(f.name)
            if f.name == "duration_s" or (value != default and f.metadata.get("flag")):
                parts += [f.metadata["flag"], _flag_value(value)]
            elif value != default and f.name != "outputs":
                unexpressed.append(f"[run] {RunSpec.key_of(f.name)}")
    return " ".join(shlex.quote(p) for p in parts), unexpressed
