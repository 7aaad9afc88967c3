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
from typing import Any

from .control.registry import _REGISTRY, get_kind, kind_names
from .errors import InputError, ParameterWarning
from .model.outputs import describe as describe_outputs
from .model.parameter_files import resolve_parameters
from .specs.base import Spec, model_name
from .specs.controllers import MpcSpec
from .specs.run import ActuatorSpec, LoopSettings, RoadSpec, RunSpec
from .studies.settings import ControlRateSettings, StudySettings, ValidationSettings
from .units import has_units, parse_quantity

__all__ = [
    "typed",
    "numbers",
    "models",
    "parameter_set",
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


def numbers(flag: str, count: int | None = None, what: str = "numbers"):
    def numbers(text: str) -> tuple:
        try:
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
                f"--model needs {'one or more comma-separated' if many else 'one'} of lfm, hfm-rt, "
                f"hfm-rb, hfm-rb-dual-path, got '{text}'"
            )
        return [model_name(n, "--model") for n in names]

    return typed(models)


def _kind(text: str) -> str:
    return get_kind(text, "--controller").name


parameter_set = typed(lambda text: resolve_parameters(text, "--parameters"))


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


def _flag_type(spec: type[Spec], f: dataclasses.Field):
    default = spec.default_of(f.name)
    if isinstance(default, tuple):
        if all(isinstance(v, str) for v in default):
            return _names_of(f.metadata["flag"])
        return numbers(f.metadata["flag"], len(default))
    if isinstance(default, bool):
        return None
    if isinstance(default, int):
        return int
    if isinstance(default, str) or f.name == "road_class":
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
    if f.name == "road_class":
        return "A-H"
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
    specs = specs or (RoadSpec, ActuatorSpec, LoopSettings, RunSpec, *(kind.spec for kind in _REGISTRY.values()))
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
    names = "lfm, hfm-rt, hfm-rb or hfm-rb-dual-path (case-insensitive)"
    what = f"comma-separated models: {names}" if many else f"model: {names}"
    shown = f" (default: {','.join(default)})" if default else ""
    p.add_argument("--model", type=models(many), default=default, required=default is None, help=what + shown)


def parameters(p, default: str = "c-class") -> None:
    p.add_argument(
        "--parameters",
        type=parameter_set,
        default=default,
        metavar="NAME|FILE",
        help="built-in parameter set (c-class, test-vehicle-front) or a parameter TOML file (start one "
        f"with 'quartercar parameters show c-class --format toml'; default: {default})",
    )


def out(p, what: str = "DIR", report: bool = True) -> None:
    """``--out`` and ``--overwrite``; ``report``: a report folder, checked before the command computes."""
    p.add_argument("--out", required=True, metavar=what, help="output folder" if what == "DIR" else "figure file")
    p.set_defaults(report_folder=what == "DIR" and report)
    p.add_argument(
        "--overwrite", action="store_true", help="replace or write into an output that quartercar did not write"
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


def rate_study(p) -> None:
    """The flags of the control-rate study (``control-rate`` and ``study``)."""
    from .specs.run import RunSpec

    s = ControlRateSettings()
    p.add_argument(
        "--rates",
        type=numbers("--rates", what="rates in Hz"),
        metavar="HZ,HZ,...",
        default=s.rates_hz,
        help=f"control rates of the control-rate study [Hz] (default: {','.join(f'{r:g}' for r in s.rates_hz)})",
    )
    p.add_argument(
        "--delays",
        type=lambda t: tuple(d.strip() for d in t.split(",")),
        default=s.delays,
        metavar="D,D,...",
        help=f"delays: 0, period (one control period) or seconds (default: {','.join(s.delays)})",
    )
    p.add_argument(
        "--rate-duration",
        type=float,
        default=s.duration_s,
        metavar="S",
        help=f"record per control-rate case [s] (default: {s.duration_s:g})",
    )
    workers(p)
    add_spec(p, RoadSpec)
    add_spec(p, RunSpec, ["seed"])
    weights(p)
    add_spec(p, ActuatorSpec, ["bandwidth_rad_s"])


# -- the commands' flags --------------------------------------------------------------------------------
def _modal_flags(p) -> None:
    model(p)
    parameters(p)
    add_controller(p)
    output_format(p)


def _lqr_flags(p) -> None:
    model(p, many=True)
    parameters(p)
    weights(p)
    output_format(p)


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


def _simulate_flags(p) -> None:
    p.add_argument("scenario", metavar="SCENARIO.toml", help="case file (keys: docs/scenario.md)")
    out(p)
    allow_code(p)
    figures(p)


def _bode_flags(p) -> None:
    model(p, many=True, default=["lfm", "hfm-rt", "hfm-rb"])
    p.add_argument("--output", default="body_acc", help=f"output: {describe_outputs()} (default: body_acc)")
    parameters(p)
    out(p, "FILE")
    add_controller(p)
    p.add_argument("--f-min", type=float, default=0.1, help="lowest frequency [Hz] (default: 0.1)")
    p.add_argument("--f-max", type=float, default=500.0, help="highest frequency [Hz] (default: 500)")


def _bands_flags(p) -> None:
    model(p)
    parameters(p)
    add_controller(p, many=True)
    add_spec(p, RoadSpec)
    p.add_argument(
        "--method",
        choices=("auto", "analytic", "time"),
        default="auto",
        help="analytic: exact integrals of the continuous loop; time: the sampled-data simulation; auto (default): "
        "analytic when every controller has an LTI form, else the whole table from the time domain",
    )
    add_spec(p, LoopSettings, ["control_rate_hz", "delay_s"])
    add_spec(p, RunSpec, ["duration_s", "transient_s", "seed"], duration_s=200.0)
    output_format(p)


def _study_flags(p) -> None:
    figures(p)
    out(p)
    parameters(p)
    rate_study(p)
    add_spec(p, LoopSettings, ["control_rate_hz"])
    add_spec(p, RunSpec, ["duration_s"])
    p.add_argument(
        "--force-limit",
        dest="controller_force_limit_n",
        type=float,
        default=MpcSpec.default_of("force_limit_n"),
        metavar="N",
        help="force bound of the MPC in the controller comparison [N] (default: "
        + f"{MpcSpec.default_of('force_limit_n'):g})",
    )
    p.add_argument(
        "--quick",
        action="store_true",
        help="short records (12 s) and two control rates (100, 1000 Hz): a smoke test in seconds",
    )
    p.add_argument("--analytic-only", action="store_true", help="skip the time-domain simulations")
    p.add_argument(
        "--validation",
        metavar="PATH",
        default=None,
        help="link a validation report (quartercar validate) from the study",
    )


def _sweep_flags(p) -> None:
    p.add_argument("sweep", metavar="SWEEP.toml", help="sweep file (keys: docs/sweep.md)")
    out(p, report=False)  # a sweep folder holds its cases and checks itself (--resume)
    allow_code(p)
    p.add_argument(
        "--executor",
        choices=("local", "dask"),
        default="local",
        help="local process pool (default) or Dask distributed",
    )
    p.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        default=None,
        help="Dask scheduler address (with --executor dask; without: a local Dask cluster)",
    )
    workers(p)
    p.add_argument("--resume", action="store_true", help="run only the cases not yet recorded in --out")
    p.add_argument(
        "--plot",
        action="append",
        metavar="METRIC",
        help="metric to plot against the first one or two axes (repeatable; default body_acc 0-20 and body_acc 50-500)",
    )


def _validate_flags(p) -> None:
    figures(p)
    p.add_argument("--measured", required=True, metavar="FILE", help="CSV (header line) or MATLAB .mat file")
    for channel in ("wheel", "body"):
        p.add_argument(
            f"--{channel}-column",
            required=True,
            metavar="NAME",
            help=f"column / variable of the {channel} acceleration",
        )
    p.add_argument("--time-column", metavar="NAME", default=None, help="time column [s] (default: 'time')")
    p.add_argument("--sample-rate", type=float, metavar="HZ", default=None, help="sample rate without a time column")
    p.add_argument(
        "--units",
        choices=("g", "m/s2"),
        default=None,
        help="units of the acceleration columns (default: from the column names' suffix _g or _ms2; "
        "required when a column has none; an explicit value wins over a suffix)",
    )
    s = ValidationSettings
    p.add_argument(
        "--speed",
        dest="speed_mps",
        type=quantity("--speed", "m/s"),
        default=None,
        metavar="M/S",
        help="the measured speed [m/s; or with a unit, e.g. 30km/h]; required (it is never assumed)",
    )
    p.add_argument(
        "--speed-kmh",
        type=float,
        default=None,
        metavar="KM/H",
        help="the measured speed [km/h]; the earlier name, same as --speed with km/h",
    )
    parameters(p, "test-vehicle-front")
    out(p)
    model(p, default=["hfm-rb"])
    p.add_argument(
        "--fit-band",
        type=numbers("--fit-band", 2, "frequencies in Hz, e.g. 5,50"),
        default=s.fit_band_hz,
        metavar="F1,F2",
        help=f"roughness fit band [Hz] (default: {s.fit_band_hz[0]:g},{s.fit_band_hz[1]:g})",
    )
    p.add_argument(
        "--resolution",
        type=float,
        default=s.resolution_hz,
        metavar="HZ",
        help=f"PSD resolution [Hz] (default: {s.resolution_hz:g})",
    )
    p.add_argument("--seed", type=int, default=s.seed, help=f"seed of the simulated road (default: {s.seed})")


def _control_rate_flags(p) -> None:
    figures(p)
    parameters(p)
    out(p)
    model(p, default=["hfm-rb"])
    rate_study(p)
    p.add_argument(
        "--actuator",
        choices=("ideal", "first-order", "both"),
        default="both",
        help="actuator of the loop (default: both)",
    )


def _percent(text: str) -> float:
    value = float(text.rstrip("%")) / (100.0 if text.endswith("%") else 1.0)
    if not 0 < value < 1:
        raise InputError(f"--spread must lie between 0 and 100 %, got '{text}'")
    return value


def _names(text: str) -> list[str]:
    return [n.strip() for n in text.split(",") if n.strip()]


def _sensitivity_flags(p) -> None:
    out(p)
    figures(p)
    model(p)
    parameters(p)
    add_controller(p)
    add_spec(p, RoadSpec)
    p.add_argument("--method", choices=("local", "sobol"), default="local", help="local elasticities or Sobol indices")
    p.add_argument(
        "--spread",
        type=typed(_percent),
        default=0.2,
        metavar="20%",
        help="Sobol: uniform within +-spread of each value (default: 20%%)",
    )
    p.add_argument("--samples", type=int, default=1024, metavar="N", help="Sobol base samples, a power of two")
    p.add_argument(
        "--parameters-varied",
        type=_names,
        default=None,
        metavar="A,B,...",
        help="parameters to vary (default: every one the model uses)",
    )
    p.add_argument(
        "--distributions",
        default=None,
        metavar="FILE.toml",
        help="per-parameter distributions (uniform, normal, lognormal, with bounds) for Sobol",
    )
    p.add_argument("--keep-identities", action="store_true", help="re-derive the dependent values per point")
    p.add_argument("--fixed-gains", action="store_true", help="keep the nominal LQR gains (default: redesigned)")
    p.add_argument(
        "--time-domain",
        action="store_true",
        help="local, from the sampled-loop simulation (needed for MPC and semi-active; records per run, "
        "same road seed on both sides); --resume finishes an interrupted one",
    )
    p.add_argument("--resume", action="store_true", help="with --time-domain: run only the missing runs")
    add_spec(p, LoopSettings, ["control_rate_hz"])
    add_spec(p, RunSpec, ["duration_s", "seed"], duration_s=60.0)
    workers(p)


def _reproduce_flags(p) -> None:
    figures(p)
    out(p)
    p.add_argument("--quick", action="store_true", help="20 s records (100 s otherwise) and 12 s for the sampled axes")
    workers(p)


def _pareto_flags(p) -> None:
    from .studies.pareto import PARETO_CONTROLLERS, ParetoSettings

    figures(p)
    out(p)
    model(p, default=["hfm-rb"])
    parameters(p)
    add_spec(p, ActuatorSpec, ["kind", "bandwidth_rad_s"], kind="first-order")
    p.add_argument(
        "--controllers",
        type=_names,
        default=list(ParetoSettings.controllers),
        metavar="A,B",
        help=f"controllers of the front, of {', '.join(PARETO_CONTROLLERS)} (lqr: every state, noiseless; lqg: "
        "the Kalman filter on body_acc, wheel_acc, susp_defl) (default: lqr,lqg)",
    )
    p.add_argument(
        "--hf-weights",
        type=numbers("--hf-weights", None, "band weights rho_hf >= 0"),
        default=ParetoSettings.hf_weights,
        metavar="W,...",
        help="band weights rho_hf of the 50-500 Hz body acceleration (default: "
        + ",".join(f"{w:g}" for w in ParetoSettings.hf_weights)
        + ")",
    )
    add_spec(p, RoadSpec)
    add_spec(p, LoopSettings, ["control_rate_hz", "delay_s"])
    add_spec(p, RunSpec, ["duration_s", "seed"], duration_s=30.0)


def _semiactive_study_flags(p) -> None:
    from .studies.switching import SwitchingSettings

    figures(p)
    out(p)
    model(p, default=["hfm-rb"])
    parameters(p)
    s = SwitchingSettings
    p.add_argument("--laws", type=_names, default=list(s.laws), metavar="A,B", help="skyhook, groundhook, hybrid")
    p.add_argument(
        "--commands", type=_names, default=list(s.commands), metavar="A,B", help="on-off, stepped, continuous"
    )
    p.add_argument(
        "--valve-ms",
        type=numbers("--valve-ms", None, "valve time constants in ms"),
        default=s.valve_ms,
        metavar="T,...",
        help="valve time constants [ms] (default: " + ",".join(f"{t:g}" for t in s.valve_ms) + ")",
    )
    add_spec(p, RoadSpec)
    add_spec(p, LoopSettings, ["control_rate_hz"])
    add_spec(p, RunSpec, ["duration_s", "seed"], duration_s=60.0)


def _parameters_flags(p) -> None:
    show = p.add_subparsers(dest="action", metavar="ACTION", required=True).add_parser(
        "show", help="print a parameter set", description="Print a parameter set (table, TOML or JSON)."
    )
    show.add_argument("name", type=parameter_set, metavar="NAME|FILE", help="built-in set or parameter TOML file")
    output_format(show, ("table", "toml", "json"))


#: command -> (its flags, help, description); :mod:`quartercar.cli` says what each one does
COMMANDS: dict[str, tuple] = {
    "modal": (
        _modal_flags,
        "complex modal analysis: modes, damping, real poles",
        "Complex modal analysis of a model (passive, or closed loop with --controller lqr).",
    ),
    "bode": (
        _bode_flags,
        "Bode plot from road velocity to an output",
        "Bode plot of one output per road velocity for one or more models.",
    ),
    "lqr": (
        _lqr_flags,
        "LQR gains of the unified objective",
        "Continuous LQR gains (u = -K x) of the unified objective, by state.",
    ),
    "bands": (
        _bands_flags,
        "frequency-banded RMS metrics on an ISO 8608 road",
        "Band RMS values (0-20 Hz: body_acc [m/s^2], susp_defl [m], tire_load [N]; 20-50 and 50-500 Hz: "
        "body_acc [m/s^2]) and RMS force [N], in SI units.",
    ),
    "simulate": (
        _simulate_flags,
        "run a case file through the sampled-data loop",
        "Simulate a case (scenario) TOML file and write signals.npz, metrics.json, psd.csv and a PSD figure.",
    ),
    "study": (
        _study_flags,
        "the published full-band study, written as a report",
        "Run the published study and write tables (CSV/JSON), figures (PNG/SVG) and index.html to a folder.",
    ),
    "sweep": (
        _sweep_flags,
        "parameter and control-rate sweeps on every core (or a Dask cluster)",
        "Run every case of a sweep file (a base case and axes over case keys); results go to "
        "DIR/results.parquet and results.csv, one row per case.",
    ),
    "validate": (
        _validate_flags,
        "compare measured wheel and body accelerations with the model",
        "Load measured accelerations (CSV or .mat), fit the road roughness on the wheel PSD and compare "
        "measured and simulated PSDs per band.",
    ),
    "control-rate": (
        _control_rate_flags,
        "modulation lines of the sampled loop against control rate",
        "Simulate LQR at several control rates (and delays), detect the PSD peaks above 20 Hz, match them "
        "to the predicted lines |k f_c +- f_m| and recommend rates.",
    ),
    "sensitivity": (
        _sensitivity_flags,
        "which parameter drives which band: elasticities, Sobol indices, uncertainty",
        "Local elasticities d ln X / d ln p, or Sobol indices (SALib) with the metrics' uncertainty, of every band "
        "metric with respect to the parameters the model uses, from the exact analytic statistics.",
    ),
    "reproduce": (
        _reproduce_flags,
        "the published results claim by claim, with the sensitivity that explains each difference",
        "Evaluate every published claim under the published settings, give a verdict, and vary every choice the "
        "source leaves open for each claim that is not reproduced; writes report.html, reproduction.json and .csv.",
    ),
    "pareto": (
        _pareto_flags,
        "the full-band front: 0-20 Hz comfort against 50-500 Hz vibration as a band weight grows",
        "Design LQR (full state) and LQG (production sensors) with the unified objective plus rho_hf times the "
        "50-500 Hz body acceleration, simulate each on the same road, and write the front (report.html, "
        "pareto.json, pareto.csv, figure).",
    ),
    "semiactive-study": (
        _semiactive_study_flags,
        "semi-active switching: laws x commands x valve time constants, spectra and coherence",
        "Run skyhook, groundhook and hybrid with on-off, 16-level and continuous commands and several valve time "
        "constants through the damper loop as built, beside passive and LQR; writes report.html, switching.json, "
        "switching.csv and the spectra figure.",
    ),
    "parameters": (
        _parameters_flags,
        "show a parameter set (the start of your own vehicle's file)",
        "Print a built-in or file parameter set with its provenance. Its --format toml output, saved to a "
        "file, is a valid --parameters FILE.",
    ),
}


# -- the studies' settings from the flags --------------------------------------------------------------
def rate_settings(args, quick: bool = False):
    """The control-rate study's settings from the flags of ``control-rate`` or ``study``."""
    actuators = (args.actuator,) if getattr(args, "actuator", "both") != "both" else ("ideal", "first-order")
    base = _base_case(args, getattr(args, "model", ["hfm-rb"])[0])
    base = base.replace(run=base.run.replace(duration_s=min(args.rate_duration, 12.0) if quick else args.rate_duration))
    return ControlRateSettings(
        base=base,
        actuators=actuators,
        rates_hz=(100.0, 1000.0) if quick else args.rates,
        delays=("0",) if quick else args.delays,
    )


def _base_case(args, model: str = "hfm-rb"):
    """The LQR case of the studies' flags: road, weights, actuator bandwidth, seed (and loop and record when given)."""
    from .case import Case
    from .specs.controllers import LqrSpec

    loop = spec_from(args, LoopSettings) if hasattr(args, "loop_control_rate_hz") else LoopSettings()
    run = spec_from(args, RunSpec)
    return as_flags(
        lambda: Case(
            model,
            args.parameters,
            road=spec_from(args, RoadSpec),
            actuator=ActuatorSpec(bandwidth_rad_s=args.actuator_bandwidth_rad_s),
            controller=LqrSpec(weights=tuple(args.controller_weights)),
            loop=loop,
            run=run,
        )
    )


def study_settings(args) -> tuple:
    """The published study's settings and its control-rate settings (None with ``--analytic-only``)."""
    from .specs.controllers import MpcSpec

    base = _base_case(args)  # checked before any work
    if args.quick:
        base = base.replace(run=base.run.replace(duration_s=min(base.run.duration_s, 12.0)))
    settings = StudySettings(
        base=base,
        mpc=as_flags(lambda: MpcSpec(force_limit_n=args.controller_force_limit_n)),
        time_domain=not args.analytic_only,
    )
    return settings, None if args.analytic_only else rate_settings(args, args.quick)
