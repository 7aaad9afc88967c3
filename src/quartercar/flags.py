"""Command-line flags from the spec dataclasses and the controller registry.

Each spec field that declares a ``flag`` (:func:`quartercar.specs.base.option`) becomes an argparse
option whose default, unit and help come from the field; each registered controller kind's
flagged options become options of ``--controller`` commands. Every value is checked by argparse
(``type=``) or by the spec, before any work starts. Imports no numpy.
"""

from __future__ import annotations

import argparse
import dataclasses
import warnings
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from .case_keys import VEHICLES
from .control.registry import _REGISTRY, get_kind, kind_names
from .errors import InputError, ParameterWarning
from .model.parameter_files import DEFAULT_PARAMETERS, resolve_parameters
from .specs.base import MODEL_NAMES, Spec, model_name
from .specs.run import ActuatorSpec, LoopSettings, RoadSpec, RunSpec
from .specs.tire import TireSpec
from .studies.settings import ControlRateSettings
from .units import UNITS, has_units, parse_quantity

__all__ = [
    "typed",
    "numbers",
    "models",
    "parameter_set",
    "parameter_set_or_car",
    "vehicle",
    "add_spec",
    "spec_from",
    "add_controller",
    "controller_from",
    "model",
    "parameters",
    "out",
    "output_format",
    "weights",
    "workers",
    "rate_study",
    "figures",
    "allow_code",
    "percent",
    "names",
    "as_flags",
    "in_flags",
    "quantity",
]


# -- argument types: every flag is checked by argparse before any work starts ---------------------------------
def typed(convert):
    def parse(text: str):
        try:
            return convert(text)
        except InputError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    parse.__name__ = convert.__name__
    return parse


def mode_frequencies(text: str) -> dict[int, float]:
    """``--frequencies 1:81,2:109Hz``: modal frequencies [Hz] by circumferential order."""
    out: dict[int, float] = {}
    for item in (t.strip() for t in text.split(",") if t.strip()):
        order, _, value = item.partition(":")
        if not order.strip().isdigit() or not value.strip():
            raise InputError(f"--frequencies needs N:HZ pairs (order : frequency), e.g. 1:81,2:109; got '{item}'")
        out[int(order)] = parse_quantity(value, "Hz", f"--frequencies {order.strip()}")
    if not out:
        raise InputError("--frequencies needs N:HZ pairs, e.g. 1:81,2:109,3:131")
    return out


def numbers(flag: str, count: int | None = None, what: str = "numbers", unit: str = ""):
    """Comma-separated numbers; with an SI ``unit`` of :data:`~quartercar.units.UNITS`, each may carry its own
    (``--fit-band 5Hz,0.05kHz``)."""

    def numbers(text: str) -> tuple:
        try:
            if unit in UNITS:
                values = tuple(parse_quantity(v.strip(), unit, where=flag) for v in text.split(","))
            else:
                values = tuple(float(v) for v in text.split(","))
        except ValueError:
            raise InputError(
                f"{flag} needs {count or ''} comma-separated {what}, got '{text}'".replace("  ", " ")
            ) from None
        if count is not None and len(values) != count:
            raise InputError(f"{flag} needs {count} values, got {len(values)}: '{text}'")
        return values

    return typed(numbers)


def models(many: bool):
    def models(text: str) -> list[str]:
        names = [n.strip() for n in text.split(",") if n.strip()]
        if not names or (len(names) > 1 and not many):
            raise InputError(
                f"--model needs {'one or more comma-separated' if many else 'one'} of {', '.join(MODEL_NAMES)}, "
                f"got '{text}'"
            )
        return [model_name(n, "--model") for n in names]

    return typed(models)


def _kind(text: str) -> str:
    return get_kind(text, "--controller").name


parameter_set = typed(lambda text: resolve_parameters(text, "--parameters"))


def _set_or_car(text: str):
    """A corner set, or a car (``c-class-car`` or a file with a ``[car]`` table)."""
    from .model.car import BUILT_IN_CARS, load_car

    if text.lower() in BUILT_IN_CARS or (text.endswith(".toml") and "[car]" in _text_of(text)):
        return load_car(text)
    return resolve_parameters(text, "--parameters")


def _text_of(path: str) -> str:
    try:
        return Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        return ""


parameter_set_or_car = typed(_set_or_car)


def quantity(flag: str, unit: str):
    """An argparse type: a number in ``unit`` [SI], or text with a unit (``50km/h``, ``19N/mm``)."""

    def quantity(text: str) -> float:
        return parse_quantity(text, unit, flag)

    return typed(quantity)


def _names_of(flag: str):
    def names(text: str) -> tuple:
        values = tuple(n.strip() for n in text.split(",") if n.strip())
        if not values:
            raise InputError(f"{flag} needs one or more comma-separated names, got '{text}'")
        return values

    return typed(names)


def _boolean(text: str) -> bool:
    """A flag's true or false (``true``, ``false``, ``yes``, ``no``, ``1``, ``0``; any case)."""
    value = {"true": True, "yes": True, "1": True, "false": False, "no": False, "0": False}.get(text.strip().lower())
    if value is None:
        raise argparse.ArgumentTypeError(f"'{text}' is neither true nor false (true, false, yes, no, 1, 0)")
    return value


def _flag_type(spec: type[Spec], f: dataclasses.Field):
    default = spec.default_of(f.name)
    if isinstance(default, tuple):
        if all(isinstance(v, str) for v in default):
            return _names_of(f.metadata["flag"])
        return numbers(f.metadata["flag"], len(default), unit=f.metadata["unit"])
    if isinstance(default, bool):
        return _boolean
    if isinstance(default, int):
        return int
    if isinstance(default, str) or f.name == "road_class" or str(f.type).startswith("str"):
        return str
    if has_units(f.metadata.get("unit", "")):
        return quantity(f.metadata["flag"], f.metadata["unit"])
    return float


def _metavar(f: dataclasses.Field, default: Any) -> str:
    """The value placeholder of a flag: its unit (``M/S``, ``HZ``), its values, or its name."""
    if isinstance(default, tuple):
        if all(isinstance(v, str) for v in default):
            return "NAME,NAME,..."
        return ",".join(f"R{i + 1}" for i in range(len(default)))
    if isinstance(default, bool):
        return "true|false"
    if f.name == "road_class":
        return "A-H"
    if default is None and str(f.type).startswith("str"):
        return "FILE"
    unit = f.metadata.get("unit", "")
    if unit in ("", "-"):
        return f.metadata["flag"].lstrip("-").replace("-", "_").upper()
    return unit.replace(" ", "").upper()


def _flag_help(spec: type[Spec], f: dataclasses.Field, default: Any, extra: str = "") -> str:
    unit = f" [{f.metadata['unit']}]" if f.metadata.get("unit") not in ("", "-", None) else ""
    if has_units(f.metadata.get("unit", "")) and not isinstance(default, tuple):
        unit = f" [{f.metadata['unit']}; or with a unit, e.g. {_EXAMPLE_UNITS.get(f.metadata['unit'], '')}]"
    shown = (
        ",".join(f"{v:g}" if isinstance(v, float) else str(v) for v in default)
        if isinstance(default, tuple)
        else default
    )
    return f"{f.metadata.get('help', '')}{unit}{extra} (default: {shown})"


def _field_flag(p, spec: type[Spec], f: dataclasses.Field, default: Any, shown: Any, extra: str = "") -> None:
    """One flag for a spec field: dest ``<table>_<field>``, type, metavar and help from the field."""
    p.add_argument(
        f.metadata["flag"],
        dest=f"{spec.TABLE}_{f.name}",
        type=_flag_type(spec, f),
        default=default,
        metavar=_metavar(f, shown),
        help=_flag_help(spec, f, shown, extra),
    )


#: A value with a unit per SI unit, shown in the help of flags that take one.
_EXAMPLE_UNITS = {
    "m/s": "50km/h",
    "Hz": "2kHz",
    "s": "10ms",
    "rad/s": "47Hz",
    "N": "1.5kN",
    "N/m": "19N/mm",
    "N s/m": "2.5kNs/m",
    "m": "50mm",
    "N/s": "10kN/s",
    "m^3": "2.56e-4m^3",
    "cycles/m": "0.011cycles/m",
}


def add_spec(p, spec: type[Spec], names: Sequence[str] | None = None, **defaults) -> None:
    """The flags of ``spec``'s fields that declare one (only ``names`` when given), defaults from the spec."""
    for f in dataclasses.fields(spec):
        if f.metadata.get("flag") and (names is None or f.name in names):
            default = defaults.get(f.name, spec.default_of(f.name))
            _field_flag(p, spec, f, default, default)


def in_flags(text: str, *specs: type[Spec]) -> str:
    """A spec's message with its ``[table] key`` names replaced by the flags that set them (CLI errors speak of
    flags, case-file errors of tables)."""
    for spec in specs:
        for name, flag in sorted(spec.flag_names().items(), key=lambda item: -len(item[0])):
            text = text.replace(f"{name} = ", f"{flag} ").replace(name, flag)
    return text


def as_flags(make, *specs: type[Spec]):
    """``make()``, its errors and warnings speaking of flags (:func:`in_flags`; by default of every table's and
    every registered controller kind's flags)."""
    specs = specs or (
        RoadSpec,
        ActuatorSpec,
        LoopSettings,
        RunSpec,
        TireSpec,
        *(kind.spec for kind in _REGISTRY.values()),
    )
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            made = make()
        except InputError as exc:
            raise InputError(in_flags(str(exc), *specs)) from None
    for warning in caught:
        warnings.warn_explicit(
            in_flags(str(warning.message), *specs), warning.category, warning.filename, warning.lineno
        )
    return made


def spec_from(args, spec: type[Spec], **values):
    """The spec from the flags that ``add_spec`` added (and ``values``); its messages name the flags."""
    prefix = f"{spec.TABLE}_"
    given = {k[len(prefix) :]: v for k, v in vars(args).items() if k.startswith(prefix)}
    if spec is RoadSpec and given.get("gd_n0") is not None:
        given["road_class"] = None  # --gd-n0 overrides --road-class
    return as_flags(lambda: spec(**{**given, **values}), spec)


def _controller_flags() -> dict[str, tuple[type[Spec], dataclasses.Field, list[str]]]:
    """Flag -> (spec, field, kinds) of every registered kind's options that declare a flag."""
    for name in kind_names():  # installed plug-ins too
        try:
            get_kind(name)
        except Exception as exc:  # a broken plug-in must not break the command line
            warnings.warn(f"controller kind '{name}' could not be loaded: {exc}", ParameterWarning, stacklevel=2)
    flags: dict[str, tuple[type[Spec], dataclasses.Field, list[str]]] = {}
    for kind in _REGISTRY.values():
        for f in dataclasses.fields(kind.spec):
            if f.metadata.get("flag") and f.name != "kind":
                flags.setdefault(f.metadata["flag"], (kind.spec, f, []))[2].append(kind.name)
    return flags


def _kinds(text: str) -> list[str]:
    kinds = [get_kind(t.strip(), "--controller").name for t in text.split(",") if t.strip()]
    if not kinds:
        raise InputError(f"--controller needs one or more comma-separated kinds, got '{text}'")
    return kinds


def add_controller(p, many: bool = False) -> None:
    """``--controller`` (one kind, or with ``many`` a comma-separated list) and every kind's flagged options."""
    what = "controller kinds, comma-separated, side by side" if many else "controller kind"
    p.add_argument(
        "--controller",
        type=typed(_kinds) if many else typed(_kind),
        default=["passive"] if many else "passive",
        metavar="KIND,KIND,..." if many else "KIND",
        help=f"{what}: {', '.join(_REGISTRY)} or an installed plug-in; passive and lqr have an analytic "
        "(LTI) form (default: passive)",
    )
    for spec, f, kinds in _controller_flags().values():
        _field_flag(p, spec, f, None, spec.default_of(f.name), f"; for {', '.join(kinds)}")  # None: not given
    add_spec(p, ActuatorSpec, ["kind", "bandwidth_rad_s"])


def controllers_from(args) -> list:
    """The controller specs of ``--controller`` with the options given as flags; each option goes to the
    kinds that have it, and an option that none of them has warns."""
    from .case import controller_spec

    names = args.controller if isinstance(args.controller, list) else [args.controller]
    kinds = [get_kind(name) for name in names]
    given = {
        dest[len("controller_") :]: list(value) if isinstance(value, tuple) else value
        for dest, value in vars(args).items()
        if dest.startswith("controller_") and value is not None
    }
    for name in given:
        if not any(name in kind.spec.keys() for kind in kinds):
            warnings.warn(
                f"--{name.replace('_', '-')} does not apply to --controller {','.join(names)} (ignored)",
                ParameterWarning,
                stacklevel=2,
            )
    return [
        as_flags(
            lambda kind=kind: controller_spec(
                {"kind": kind.name, **{k: v for k, v in given.items() if k in kind.spec.keys()}}
            ),
            kind.spec,
        )
        for kind in kinds
    ]


def controller_from(args):
    """The one controller spec of ``--controller`` (see :func:`controllers_from`)."""
    return controllers_from(args)[0]


# -- flag groups shared by the commands ---------------------------------------------------------------------------
def model(p, many: bool = False, default: list[str] | None = None) -> None:
    names = f"{', '.join(MODEL_NAMES[:-1])} or {MODEL_NAMES[-1]} (case-insensitive)"
    what = f"comma-separated models: {names}" if many else f"model: {names}"
    shown = f" (default: {','.join(default)})" if default else ""
    p.add_argument("--model", type=models(many), default=default, required=default is None, help=what + shown)
    add_spec(p, TireSpec)


def parameters(p, default: str | None = DEFAULT_PARAMETERS, car: bool = False) -> None:
    """``--parameters``: a corner set or file; with ``car`` also a car (default None: the Case's, c-class or
    c-class-car)."""
    shown = f"{DEFAULT_PARAMETERS}, with --vehicle car the car c-class-car" if car else default
    p.add_argument(
        "--parameters",
        type=parameter_set_or_car if car else parameter_set,
        default=None if car else default,
        metavar="NAME|FILE",
        help="built-in parameter set (c-class, test-vehicle-front) or a parameter TOML file (start one "
        "with 'quartercar parameters show c-class --format toml'"
        + ("; with --vehicle car a car: c-class-car or a car file" if car else "")
        + f"; default: {shown})",
    )


def vehicle(p) -> None:
    """``--vehicle`` and a ``--parameters`` that takes a corner set or, for the car, a car."""
    p.add_argument(
        "--vehicle",
        choices=VEHICLES,
        default="corner",
        help="corner: the quarter car (default); car: the whole car, four corners of --model on a body that heaves, "
        "pitches and rolls, on two tracks (docs/model.md, 'The whole car')",
    )
    parameters(p, car=True)


def out(p, what: str = "DIR", report: bool = True) -> None:
    """``--out`` and ``--overwrite``; ``report``: a report folder, checked before the command computes."""
    p.add_argument("--out", required=True, metavar=what, help="output folder" if what == "DIR" else "figure file")
    p.set_defaults(report_folder=what == "DIR" and report)
    p.add_argument(
        "--overwrite",
        action="store_true",
        help="write into a folder that quartercar did not write, or that another command wrote (a file of yours "
        "with the name of one of the run's is still refused)",
    )
    p.add_argument(
        "--overwrite-all", action="store_true", help="as --overwrite, and replace files of yours with the run's names"
    )


def output_format(p, choices=("table", "json", "csv")) -> None:
    p.add_argument("--format", choices=choices, default=choices[0], help=f"output format (default: {choices[0]})")


def weights(p) -> None:
    from .specs.controllers import LqrSpec

    p.add_argument(
        "--weights",
        dest="controller_weights",
        type=numbers("--weights", 4),
        default=LqrSpec.default_of("weights"),
        metavar="R1,R2,R3,R4",
        help="LQR weights rho1..rho4 on susp_defl, tire_defl, body_vel, hub_vel (default: 40,100,40,16)",
    )


def workers(p) -> None:
    p.add_argument(
        "--workers",
        type=int,
        default=None,
        metavar="N",
        help="processes for independent runs (default: every core; 1: none)",
    )


def _rates(text: str):
    if text.strip().lower() == "dense":
        return "dense"
    return numbers("--rates", what="rates in Hz, or dense", unit="Hz")(text)


def _delays(text: str) -> tuple:
    """``--delays 0,2ms,period``: each checked now, kept as typed (the study resolves ``period`` per rate)."""
    values = tuple(d.strip() for d in text.split(","))
    for value in values:
        ControlRateSettings.delay_s(value, 1000.0)
    return values


def rate_study(p) -> None:
    """The flags of the control-rate study (``control-rate`` and ``study``)."""
    from .specs.run import RunSpec

    s = ControlRateSettings()
    p.add_argument(
        "--rates",
        type=typed(_rates),
        metavar="HZ,HZ,...|dense",
        default=s.rates_hz,
        help="control rates of the control-rate study [Hz], or dense: the 200 rates 1/(N h) of the plant step h, "
        "N = 2 ... 201 (5 kHz down to 50 Hz), each evaluated exactly (default: dense)",
    )
    p.add_argument(
        "--delays",
        type=typed(_delays),
        default=s.delays,
        metavar="D,D,...",
        help=f"delays: 0, period (one control period) or a time, e.g. 2ms (bare: seconds; default: "
        f"{','.join(s.delays)})",
    )
    workers(p)
    add_spec(p, RoadSpec)
    add_spec(p, RunSpec, ["seed"])
    weights(p)
    add_spec(p, ActuatorSpec, ["bandwidth_rad_s"])


def _formats(text: str) -> tuple:
    formats = tuple(f.strip().lower() for f in text.split(",") if f.strip() and f.strip().lower() != "none")
    for fmt in formats:
        if fmt not in ("png", "svg", "pdf"):
            raise InputError(f"--figures takes png, svg, pdf or none, got '{fmt}'")
    return formats


def figures(p, default: str = "png") -> None:
    p.add_argument(
        "--figures",
        default=default,
        type=typed(_formats),
        metavar="png,svg",
        help=f"figure formats, comma-separated (png, svg, pdf) or none; reports always embed PNG (default: {default})",
    )


def allow_code(p) -> None:
    p.add_argument(
        "--allow-code",
        action="store_true",
        help='let the file run its own controller code (kind = "python"); only for files you trust',
    )


def percent(text: str) -> float:
    value = float(text.rstrip("%")) / (100.0 if text.endswith("%") else 1.0)
    if not 0 < value < 1:
        raise InputError(f"--spread must lie between 0 and 100 %, got '{text}'")
    return value


def names(text: str) -> list[str]:
    return [n.strip() for n in text.split(",") if n.strip()]
