"""The ``quartercar`` command line: it parses, builds Cases and settings, calls the library and prints.

Defaults and help text come from the spec dataclasses (:mod:`quartercar.specs`), controller
kinds and their flags from the registry (:mod:`quartercar.control.registry`). Exit codes: 0
success, 2 bad usage or bad input (a message, never a traceback).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import sys
import warnings
from pathlib import Path
from typing import Any, Sequence

from .control.registry import _REGISTRY, get_kind, kind_names
from .errors import InputError, ParameterWarning
from .parameters import resolve_parameters
from .specs import ActuatorSpec, LoopSettings, LqrSpec, RoadSpec, RunSpec, Spec, model_name
from .outputs import describe as describe_outputs

__all__ = ["main", "build_parser"]


# -- argument types: every flag is checked by argparse before any work starts ---------------------------------
def _typed(convert):
    def parse(text: str):
        try:
            return convert(text)
        except InputError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None
    parse.__name__ = convert.__name__
    return parse


def _numbers(flag: str, count: int | None = None, what: str = "numbers"):
    def numbers(text: str) -> tuple:
        try:
            values = tuple(float(v) for v in text.split(","))
        except ValueError:
            raise InputError(f"{flag} needs {count or ''} comma-separated {what}, got '{text}'".replace("  ", " ")) from None
        if count is not None and len(values) != count:
            raise InputError(f"{flag} needs {count} values, got {len(values)}: '{text}'")
        return values
    return _typed(numbers)


def _models(many: bool):
    def models(text: str) -> list[str]:
        names = [n.strip() for n in text.split(",") if n.strip()]
        if not names or (len(names) > 1 and not many):
            raise InputError(f"--model needs {'one or more comma-separated' if many else 'one'} of lfm, hfm-rt, "
                             f"hfm-rb, hfm-rb-dual-path, got '{text}'")
        return [model_name(n, "--model") for n in names]
    return _typed(models)


def _kind(text: str) -> str:
    return get_kind(text, "--controller").name


_parameters = _typed(lambda text: resolve_parameters(text, "--parameters"))


def _flag_type(spec: type, f: dataclasses.Field):
    default = spec.default_of(f.name)
    if isinstance(default, tuple):
        return _numbers(f.metadata["flag"], len(default))
    if isinstance(default, bool):
        return None
    if isinstance(default, int):
        return int
    if isinstance(default, str) or f.name == "road_class":
        return str
    return float


def _metavar(f: dataclasses.Field, default: Any) -> str:
    if isinstance(default, tuple):
        return ",".join(f"R{i + 1}" for i in range(len(default)))
    if f.name == "road_class":
        return "A-H"
    unit = f.metadata.get("unit") or f.name
    return "".join(c if c.isalnum() else "_" for c in unit.replace("^", "")).strip("_").upper()


def _flag_help(spec: type, f: dataclasses.Field, default: Any, extra: str = "") -> str:
    unit = f" [{f.metadata['unit']}]" if f.metadata.get("unit") not in ("", "-", None) else ""
    shown = ",".join(f"{v:g}" for v in default) if isinstance(default, tuple) else default
    return f"{f.metadata.get('help', '')}{unit}{extra} (default: {shown})"


def _add_spec(p, spec: type[Spec], names: Sequence[str] | None = None, **defaults) -> None:
    """The flags of ``spec``'s fields that declare one (only ``names`` when given), defaults from the spec."""
    for f in dataclasses.fields(spec):
        flag = f.metadata.get("flag")
        if not flag or (names is not None and f.name not in names):
            continue
        default = defaults.get(f.name, spec.default_of(f.name))
        p.add_argument(flag, dest=f"{spec.TABLE}_{f.name}", type=_flag_type(spec, f), default=default,
                       metavar=_metavar(f, default), help=_flag_help(spec, f, default))


def _spec(args, spec: type[Spec], **values):
    """The spec from the flags that ``_add_spec`` added (and ``values``)."""
    prefix = f"{spec.TABLE}_"
    given = {k[len(prefix):]: v for k, v in vars(args).items() if k.startswith(prefix)}
    if spec is RoadSpec and given.get("gd_n0") is not None:
        given["road_class"] = None  # --gd-n0 overrides --road-class
    return spec(**{**given, **values})


def _controller_flags() -> dict[str, tuple[type, dataclasses.Field, list[str]]]:
    """Flag -> (spec, field, kinds) of every registered kind's options that declare a flag."""
    for name in kind_names():  # installed plug-ins too
        try:
            get_kind(name)
        except Exception as exc:  # a broken plug-in must not break the command line
            warnings.warn(f"controller kind '{name}' could not be loaded: {exc}", ParameterWarning, stacklevel=2)
    flags: dict[str, tuple[type, dataclasses.Field, list[str]]] = {}
    for kind in _REGISTRY.values():
        for f in dataclasses.fields(kind.spec):
            if f.metadata.get("flag") and f.name != "kind":
                flags.setdefault(f.metadata["flag"], (kind.spec, f, []))[2].append(kind.name)
    return flags


def _add_controller(p, analytic_note: bool = True) -> None:
    p.add_argument("--controller", type=_typed(_kind), default="passive", metavar="KIND",
                   help=f"controller kind: {', '.join(_REGISTRY)} or an installed plug-in"
                        + ("; only passive and lqr have an analytic (LTI) form" if analytic_note else "")
                        + " (default: passive)")
    for flag, (spec, f, kinds) in _controller_flags().items():
        default = spec.default_of(f.name)
        p.add_argument(flag, dest=f"controller_{f.name}", type=_flag_type(spec, f), default=None,
                       metavar=_metavar(f, default),
                       help=_flag_help(spec, f, default, f"; for {', '.join(kinds)}"))
    _add_spec(p, ActuatorSpec, ["kind", "bandwidth_rad_s"])


def _controller(args):
    """The controller spec: ``--controller`` with the options given as flags (a flag of another kind warns)."""
    from .case import controller_spec

    kind = get_kind(args.controller)
    table: dict[str, Any] = {"kind": kind.name}
    for dest, value in vars(args).items():
        if dest.startswith("controller_") and value is not None:
            name = dest[len("controller_"):]
            if name in kind.spec.keys():
                table[name] = list(value) if isinstance(value, tuple) else value
            else:
                warnings.warn(f"--{name.replace('_', '-')} does not apply to --controller {kind.name} (ignored)",
                              ParameterWarning, stacklevel=2)
    return controller_spec(table, "flags")


def _case(args, model: str, **specs):
    from .case import Case

    return Case(model, args.parameters, actuator=_spec(args, ActuatorSpec), controller=_controller(args), **specs)


def _emit(data, fmt: str) -> None:
    """Print a frame as a table or CSV, or data as JSON."""
    if fmt == "json":
        from .report.output import to_jsonable

        print(json.dumps(to_jsonable(data), indent=2))
    elif fmt == "csv":
        sys.stdout.write(data.to_csv(float_format="%.10g"))
    else:
        print(data.to_string(float_format=lambda x: f"{x:.6g}"))


def _figure_path(out: str, overwrite: bool) -> Path:
    path = Path(out)
    if path.suffix.lower() not in (".png", ".svg", ".pdf"):
        raise InputError(f"--out must end in .png, .svg or .pdf, got '{path}'")
    if path.exists() and not overwrite:
        raise InputError(f"'{path}' exists; pass --overwrite to replace it")
    return path


# -- commands ---------------------------------------------------------------------------------------------
def _cmd_modal(args) -> None:
    case = _case(args, args.model[0])
    result = case.modal()
    if args.format == "json":
        _emit({"model": case.label, "modes": [m.to_dict() for m in result.modes],
               "real_poles": [p.to_dict() for p in result.real_poles]}, "json")
    else:
        _emit(result.to_frame().drop(columns="model"), args.format)


def _cmd_bode(args) -> None:
    from .analysis.frequency import log_frequency_grid
    from .errors import unknown_name_error
    from .plotting import bode_plot, save_figure

    out = _figure_path(args.out, args.overwrite)
    cases = [_case(args, name) for name in args.model]
    for case in cases:
        if args.output not in case.build_model().output_names:
            raise unknown_name_error("output", args.output, case.build_model().output_names, f"model '{case.model}'")
    grid = log_frequency_grid(args.f_min, args.f_max)
    axes = bode_plot([case.frequency_response(args.output, grid) for case in cases], args.output)
    save_figure(axes[0].figure, out)
    print(out)


def _cmd_lqr(args) -> None:
    from .case import Case

    designs = [Case(name, args.parameters, controller=LqrSpec(weights=args.controller_weights)).lqr_design()
               for name in args.model]
    if args.format == "json":
        _emit({"weights": list(designs[0].weights.as_tuple()), "designs": [d.to_dict() for d in designs]}, "json")
    else:
        import pandas as pd

        _emit(pd.concat([d.to_frame() for d in designs], axis=1), args.format)


def _cmd_bands(args) -> None:
    case = _case(args, args.model[0], road=_spec(args, RoadSpec), loop=_spec(args, LoopSettings),
                 run=_spec(args, RunSpec))
    stats = case.bands(args.method)
    settings = {"model": case.model, "parameters": case.parameters.name, "controller": case.controller.kind,
                "actuator": case.actuator.kind, "method": args.method, "road": case.roughness.to_dict()}
    if hasattr(case.controller, "weights"):
        settings["lqr_weights"] = list(case.controller.weights)
    if args.method == "time":
        settings.update({"control_rate_hz": case.loop.control_rate_hz, "delay_s": case.loop.delay_s,
                         "duration_s": case.run.duration_s, "transient_s": case.run.transient_s,
                         "seed": case.run.seed, "welch_segment_s": stats.extra["segment_s"]})
    extra = {k: v for k, v in stats.extra.items() if k in ("J_u", "force_peak", "body_acc_wk_rms", "damper_force_rms")}
    if args.format == "json":
        _emit({"bands": stats.bands, "force_rms": stats.force_rms, **extra, "settings": settings}, "json")
    else:
        import pandas as pd

        frame = pd.DataFrame({"value": {**stats.indicators(), "force_rms": stats.force_rms, **extra}})
        _emit(frame, args.format)


def _cmd_simulate(args) -> None:
    from .case import Case
    from .report.simulation import write_simulation

    case = Case.from_toml(args.scenario)
    from .report.output import OutputDirectory

    OutputDirectory(args.out, overwrite=args.overwrite)  # refuse a foreign folder before simulating
    result = case.simulate(progress=None)
    folder = write_simulation(case, result, args.out, args.overwrite, args.command_line)
    print(f"simulated {result.n_samples / result.sample_rate_hz:g} s; results in {folder}")


def _rate_settings(args, quick: bool = False):
    from .studies.control_rate import ControlRateSettings
    from .specs import LqrWeights

    actuators = (args.actuator,) if getattr(args, "actuator", "both") != "both" else ("ideal", "first-order")
    return ControlRateSettings(model=getattr(args, "model", ["hfm-rb"])[0], actuators=actuators,
                               rates_hz=(100.0, 1000.0) if quick else args.rates,
                               delays=("0",) if quick else args.delays, road=_spec(args, RoadSpec),
                               weights=LqrWeights.from_sequence(args.controller_weights),
                               actuator_bandwidth_rad_s=args.actuator_bandwidth_rad_s,
                               duration_s=min(args.rate_duration, 12.0) if quick else args.rate_duration, seed=args.run_seed)


def _cmd_study(args) -> None:
    from .execution import executor_for
    from .report import write_study
    from .specs import LqrWeights
    from .studies import run_published_study
    from .studies.published import StudySettings

    _spec(args, LoopSettings)  # checked before any work
    settings = StudySettings(road=_spec(args, RoadSpec), weights=LqrWeights.from_sequence(args.controller_weights),
                             actuator_bandwidth_rad_s=args.actuator_bandwidth_rad_s,
                             control_rate_hz=args.loop_control_rate_hz,
                             duration_s=min(args.run_duration_s, 12.0) if args.quick else args.run_duration_s,
                             seed=args.run_seed, force_limit_n=args.controller_force_limit_n,
                             time_domain=not args.analytic_only)
    rates = None if args.analytic_only else _rate_settings(args, args.quick)
    with executor_for(args.workers) as executor:
        result = run_published_study(args.parameters, settings, rates, executor, progress=None)
    report = write_study(result, args.out, overwrite=args.overwrite, command=args.command_line,
                         validation_link=args.validation)
    print(f"study written to {report.parent} in {result.runtime_s:.1f} s (open {report})")


def _cmd_control_rate(args) -> None:
    from .execution import executor_for
    from .report.control_rate import write_control_rate
    from .studies.control_rate import run_control_rate_study

    with executor_for(args.workers) as executor:
        result = run_control_rate_study(args.parameters, _rate_settings(args), executor, progress=None)
    report = write_control_rate(result, args.out, overwrite=args.overwrite, command=args.command_line)
    good = [f"{r['rate_hz']:g}" for r in result.recommendation if r["recommended"]]
    print(f"control-rate study written to {report.parent}; recommended rates [Hz]: {', '.join(good) or 'none'}")


def _cmd_sweep(args) -> None:
    from .errors import unknown_name_error
    from .execution import dask_executor, executor_for
    from .evaluation import METRIC_NAMES
    from .report.sweep import save_sweep_plots
    from .studies.sweep import load_sweep, run_sweep

    for metric in args.plot or ():
        if metric not in METRIC_NAMES:
            raise unknown_name_error("metric", metric, METRIC_NAMES, "--plot")
    if args.scheduler and args.executor != "dask":
        raise InputError("--scheduler goes with --executor dask")
    sweep = load_sweep(args.sweep)
    out = Path(args.out)
    if out.exists() and any(out.iterdir()) and not (out / "cases").is_dir() and not args.overwrite:
        raise InputError(f"output folder '{out}' is not empty and holds no sweep; choose another --out or pass "
                         "--overwrite")
    pool = dask_executor(args.scheduler, args.workers) if args.executor == "dask" else executor_for(args.workers)
    with pool as executor:
        table = run_sweep(sweep, out, executor, resume=args.resume, progress=None)
    save_sweep_plots(table, sweep, out, args.plot or ["body_acc 0-20", "body_acc 50-500"])
    failed = int((table["status"] != "ok").sum())
    print(f"{len(table)} cases ({failed} failed) in {out}/results.parquet and results.csv")


def _cmd_validate(args) -> None:
    from .measurements import load_measurement
    from .report.validation import write_validation
    from .studies.validation import ValidationSettings, validate

    band = args.fit_band
    if len(band) != 2 or not 0 <= band[0] < band[1]:
        raise InputError(f"--fit-band needs f_low,f_high with 0 <= f_low < f_high, got {band}")
    settings = ValidationSettings(model=args.model[0], speed_kmh=args.speed_kmh, fit_band_hz=band,
                                  resolution_hz=args.resolution, seed=args.seed)
    time_column = "time" if args.time_column is None and args.sample_rate is None else args.time_column
    measurement = load_measurement(args.measured, {"wheel": args.wheel_column, "body": args.body_column},
                                   time_column=time_column, sample_rate_hz=args.sample_rate, units=args.units)
    result = validate(measurement, args.parameters, settings)
    report = write_validation(result, args.out, overwrite=args.overwrite, command=args.command_line)
    print(f"fitted G_d(n0) = {result.fitted_gd_n0:.4g} m^3 (ISO class {result.equivalent_class}); report: {report}")


def _cmd_parameters(args) -> None:
    p = args.name
    if args.format == "toml":
        import tomli_w

        sys.stdout.write(tomli_w.dumps(p.to_dict()))
    elif args.format == "json":
        _emit(p.to_dict(), "json")
    else:
        print(f"{p.name}: {p.provenance.source}")
        _emit(p.to_frame(), "table")


# -- parser ---------------------------------------------------------------------------------------------------
def _common(p, *, parameters: str | None = "c-class", out: str | None = None) -> None:
    if parameters:
        p.add_argument("--parameters", type=_parameters, default=parameters, metavar="NAME|FILE",
                       help=f"built-in parameter set (c-class, test-vehicle-front) or a parameter TOML file "
                            f"(start one with 'quartercar parameters show c-class --format toml'; default: {parameters})")
    if out:
        p.add_argument("--out", required=True, metavar=out, help="output folder" if out == "DIR" else "figure file")
        p.add_argument("--overwrite", action="store_true", help="replace or write into an output quartercar did not write")


def _rate_flags(p, with_model: bool) -> None:
    if with_model:
        p.add_argument("--model", type=_models(False), default=["hfm-rb"], help="model (default: hfm-rb)")
    p.add_argument("--rates", type=_numbers("--rates", what="rates in Hz"), default=(100.0, 200.0, 250.0, 500.0, 1000.0,
                   2000.0), metavar="HZ,HZ,...", help="control rates of the control-rate study [Hz] "
                                                       "(default: 100,200,250,500,1000,2000)")
    p.add_argument("--delays", type=lambda t: tuple(d.strip() for d in t.split(",")), default=("0", "period"),
                   metavar="D,D,...", help="delays: 0, period (one control period) or seconds (default: 0,period)")
    p.add_argument("--rate-duration", type=float, default=60.0, metavar="S",
                   help="record per control-rate case [s] (default: 60)")
    p.add_argument("--workers", type=int, default=None, metavar="N",
                   help="processes for independent runs (default: every core; 1: none)")
    _add_spec(p, RoadSpec)
    _add_spec(p, RunSpec, ["seed"])
    p.add_argument("--weights", dest="controller_weights", type=_numbers("--weights", 4),
                   default=LqrSpec.default_of("weights"), metavar="R1,R2,R3,R4", help="LQR weights rho1..rho4 "
                   "on susp_defl, tire_defl, body_vel, hub_vel (default: 40,100,40,16)")
    _add_spec(p, ActuatorSpec, ["bandwidth_rad_s"])


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``quartercar`` command."""
    from . import __version__

    parser = argparse.ArgumentParser(prog="quartercar", description=(
        "Full-band (0-500 Hz) quarter-vehicle analysis of electronically controlled suspensions: "
        "LFM, HFM-RT (rigid-ring tire) and HFM-RB (+ top-mount bushing) models, modes, frequency "
        "responses, LQR and frequency-banded metrics (0-20, 20-50, 50-500 Hz)."))
    parser.add_argument("--version", action="version", version=f"quartercar {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    formats = dict(choices=("table", "json", "csv"), default="table", help="output format (default: table)")
    models_help = "lfm, hfm-rt, hfm-rb or hfm-rb-dual-path (case-insensitive)"

    p = sub.add_parser("modal", help="complex modal analysis: modes, damping, real poles",
                       description="Complex modal analysis of a model (passive, or closed loop with --controller lqr).")
    p.add_argument("--model", required=True, type=_models(False), help=models_help)
    _common(p)
    _add_controller(p)
    p.add_argument("--format", **formats)
    p.set_defaults(run=_cmd_modal)

    p = sub.add_parser("bode", help="Bode plot from road velocity to an output",
                       description="Bode plot of one output per road velocity for one or more models.")
    p.add_argument("--model", type=_models(True), default=["lfm", "hfm-rt", "hfm-rb"],
                   help="comma-separated models (default: lfm,hfm-rt,hfm-rb)")
    p.add_argument("--output", default="body_acc", help=f"output: {describe_outputs()} (default: body_acc)")
    _common(p, out="FILE")
    _add_controller(p)
    p.add_argument("--f-min", type=float, default=0.1, help="lowest frequency [Hz] (default: 0.1)")
    p.add_argument("--f-max", type=float, default=500.0, help="highest frequency [Hz] (default: 500)")
    p.set_defaults(run=_cmd_bode)

    p = sub.add_parser("lqr", help="LQR gains of the unified objective",
                       description="Continuous LQR gains (u = -K x) of the unified objective, by state name.")
    p.add_argument("--model", required=True, type=_models(True), help="one or more comma-separated models")
    _common(p)
    p.add_argument("--weights", dest="controller_weights", type=_numbers("--weights", 4),
                   default=LqrSpec.default_of("weights"), metavar="R1,R2,R3,R4",
                   help="rho1..rho4 on susp_defl, tire_defl, body_vel, hub_vel (default: 40,100,40,16)")
    p.add_argument("--format", **formats)
    p.set_defaults(run=_cmd_lqr)

    p = sub.add_parser("bands", help="frequency-banded RMS metrics on an ISO 8608 road",
                       description="Band RMS values (0-20 Hz: body_acc [m/s^2], susp_defl [m], tire_load [N]; 20-50 "
                                   "and 50-500 Hz: body_acc [m/s^2]) and RMS force [N], in SI units.")
    p.add_argument("--model", required=True, type=_models(False), help=models_help)
    _common(p)
    _add_controller(p)
    _add_spec(p, RoadSpec)
    p.add_argument("--method", choices=("analytic", "time"), default="analytic",
                   help="exact analytic integrals of the continuous loop (default) or a simulation of the "
                        "sampled-data loop")
    _add_spec(p, LoopSettings, ["control_rate_hz", "delay_s"])
    _add_spec(p, RunSpec, ["duration_s", "transient_s", "seed"], duration_s=200.0)
    p.add_argument("--format", **formats)
    p.set_defaults(run=_cmd_bands)

    p = sub.add_parser("simulate", help="run a case file through the sampled-data loop",
                       description="Simulate a case (scenario) TOML file and write signals.npz, metrics.json, psd.csv "
                                   "and a PSD figure to an output folder. Keys: docs/scenario.md.")
    p.add_argument("scenario", metavar="SCENARIO.toml", help="case file")
    _common(p, parameters=None, out="DIR")
    p.set_defaults(run=_cmd_simulate)

    p = sub.add_parser("study", help="the published full-band study, written as a report",
                       description="Run the published study and write tables (CSV/JSON), figures (PNG/SVG) "
                                   "and index.html to an output folder.")
    _common(p, out="DIR")
    _rate_flags(p, with_model=False)
    _add_spec(p, LoopSettings, ["control_rate_hz"])
    _add_spec(p, RunSpec, ["duration_s"])
    p.add_argument("--force-limit", dest="controller_force_limit_n", type=float, default=1500.0, metavar="N",
                   help="force bound of the MPC in the controller comparison [N] (default: 1500)")
    p.add_argument("--quick", action="store_true",
                   help="short records (12 s) and two control rates (100, 1000 Hz): a smoke test in seconds")
    p.add_argument("--analytic-only", action="store_true", help="skip the time-domain simulations")
    p.add_argument("--validation", metavar="PATH", default=None,
                   help="link a validation report (quartercar validate) from the study")
    p.set_defaults(run=_cmd_study)

    p = sub.add_parser("sweep", help="parameter and control-rate sweeps on every core (or a Dask cluster)",
                       description="Run every case of a sweep file (a base case and axes over case keys); "
                                   "results go to DIR/results.parquet and results.csv, one row per case. "
                                   "Keys: docs/sweep.md.")
    p.add_argument("sweep", metavar="SWEEP.toml", help="sweep file")
    _common(p, parameters=None, out="DIR")
    p.add_argument("--executor", choices=("local", "dask"), default="local",
                   help="local process pool (default) or Dask distributed")
    p.add_argument("--scheduler", metavar="ADDRESS", default=None,
                   help="Dask scheduler address (with --executor dask; without: a local Dask cluster)")
    p.add_argument("--workers", type=int, default=None, metavar="N", help="worker processes (default: every core)")
    p.add_argument("--resume", action="store_true", help="run only the cases not yet recorded in --out")
    p.add_argument("--plot", action="append", metavar="METRIC",
                   help="metric to plot against the first one or two axes (repeatable; default body_acc 0-20 "
                        "and body_acc 50-500)")
    p.set_defaults(run=_cmd_sweep)

    p = sub.add_parser("validate", help="compare measured wheel and body accelerations with the model",
                       description="Load measured accelerations (CSV or .mat), fit the road roughness on the wheel "
                                   "PSD and compare measured and simulated PSDs per band.")
    p.add_argument("--measured", required=True, metavar="FILE", help="CSV (header line) or MATLAB .mat file")
    p.add_argument("--wheel-column", required=True, metavar="NAME", help="column / variable of the wheel acceleration")
    p.add_argument("--body-column", required=True, metavar="NAME", help="column / variable of the body acceleration")
    p.add_argument("--time-column", metavar="NAME", default=None, help="time column [s] (default: 'time')")
    p.add_argument("--sample-rate", type=float, metavar="HZ", default=None, help="sample rate, if there is no time column")
    p.add_argument("--units", choices=("g", "m/s2"), default="m/s2", help="units of the acceleration columns")
    p.add_argument("--speed-kmh", type=float, default=30.0, help="measured speed [km/h] (default: 30)")
    _common(p, parameters="test-vehicle-front", out="DIR")
    p.add_argument("--model", type=_models(False), default=["hfm-rb"], help="model (default: hfm-rb)")
    p.add_argument("--fit-band", type=_numbers("--fit-band", 2, "frequencies in Hz, e.g. 5,50"), default=(5.0, 50.0),
                   metavar="F1,F2", help="roughness fit band [Hz] (default: 5,50)")
    p.add_argument("--resolution", type=float, default=0.25, metavar="HZ", help="PSD resolution [Hz] (default: 0.25)")
    p.add_argument("--seed", type=int, default=1, help="seed of the simulated road (default: 1)")
    p.set_defaults(run=_cmd_validate)

    p = sub.add_parser("control-rate", help="modulation lines of the sampled loop against control rate",
                       description="Simulate LQR at several control rates (and delays), detect the PSD peaks above "
                                   "20 Hz, match them to the predicted lines |k f_c +- f_m| and recommend rates.")
    _common(p, out="DIR")
    _rate_flags(p, with_model=True)
    p.add_argument("--actuator", choices=("ideal", "first-order", "both"), default="both",
                   help="actuator of the loop (default: both)")
    p.set_defaults(run=_cmd_control_rate)

    p = sub.add_parser("parameters", help="show a parameter set (the start of your own vehicle's file)",
                       description="Print a built-in or file parameter set with its provenance. Its --format toml "
                                   "output, saved to a file, is a valid --parameters FILE.")
    show = p.add_subparsers(dest="action", metavar="ACTION", required=True).add_parser(
        "show", help="print a parameter set", description="Print a parameter set (table, TOML or JSON).")
    show.add_argument("name", type=_parameters, metavar="NAME|FILE", help="built-in set or parameter TOML file")
    show.add_argument("--format", choices=("table", "toml", "json"), default="table",
                      help="output format (default: table)")
    show.set_defaults(run=_cmd_parameters)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code."""
    argv = list(sys.argv[1:] if argv is None else argv)
    os.environ.setdefault("MPLBACKEND", "Agg")  # figures go to files
    code, error = 0, ""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", ParameterWarning)
        try:
            args = build_parser().parse_args(argv)
        except SystemExit as exc:  # --help, --version, or a flag that failed its check (message printed)
            return int(exc.code or 0)
        args.command_line = " ".join(["quartercar", *argv])
        try:
            args.run(args)
        except InputError as exc:
            error, code = f"quartercar {args.command}: error: {exc}", 2
        except BrokenPipeError:  # e.g. piped into head
            return 0
    for warning in caught:
        if issubclass(warning.category, ParameterWarning):
            print(f"quartercar {args.command}: warning: {warning.message}", file=sys.stderr)
    if code:
        print(error, file=sys.stderr)
    return code


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
