"""The ``quartercar`` command line: it parses, builds Cases and settings, calls the library and prints.

Defaults and help text come from the spec dataclasses (:mod:`quartercar.specs`), controller
kinds and their flags from the registry (:mod:`quartercar.control.registry`). Exit codes: 0
success, 2 bad usage or bad input (a message, never a traceback).
"""

from __future__ import annotations

import argparse
import os
import re
import signal
import sys
import threading
import time
import warnings
from collections.abc import Sequence
from contextlib import contextmanager
from pathlib import Path

from . import commands, flags
from .errors import InputError, ParameterWarning
from .printing import emit as _emit
from .specs.controllers import LqrSpec
from .specs.noise import NoiseSpec
from .specs.run import ActuatorSpec, LoopSettings, RoadSpec, RunSpec
from .specs.tire import TireSpec

__all__ = ["main", "build_parser"]


def _case(args, model: str, **specs):
    """The Case of the flags for ``model`` (``specs`` replace what the flags give)."""
    from .case import Case

    if "actuator" not in specs:
        specs["actuator"] = flags.spec_from(args, ActuatorSpec)
    if "controller" not in specs:
        specs["controller"] = flags.controller_from(args)
    specs.setdefault("tire", flags.spec_from(args, TireSpec))
    vehicle = getattr(args, "vehicle", "corner")
    return flags.as_flags(lambda: Case(model, args.parameters, vehicle=vehicle, **specs))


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
        _emit(
            {
                "model": case.label,
                "modes": [m.to_dict() for m in result.modes],
                "real_poles": [p.to_dict() for p in result.real_poles],
            },
            "json",
        )
    else:
        if args.format == "table":
            print(f"quartercar modal: {case.label}, parameters {case.parameters.name} (frequencies [Hz])")
        _emit(result.to_frame().drop(columns="model"), args.format)


def _cmd_bode(args) -> None:
    from .analysis.frequency import log_frequency_grid
    from .plotting import bode_plot, save_figure

    out = _figure_path(args.out, args.overwrite)
    grid = log_frequency_grid(args.f_min, args.f_max)
    road = flags.spec_from(args, RoadSpec)
    cases = [_case(args, name, road=road) for name in args.model]
    output = args.output or cases[0].default_output
    responses = [case.frequency_response(output, grid, args.wheel) for case in cases]  # checks --output
    axes = bode_plot(responses, output)
    save_figure(axes[0].figure, out)
    print(out)


def _cmd_lqr(args) -> None:
    from .case import Case

    designs = [
        Case(name, args.parameters, controller=LqrSpec(weights=args.controller_weights)).lqr_design()
        for name in args.model
    ]
    if args.format == "json":
        _emit({"weights": list(designs[0].weights.as_tuple()), "designs": [d.to_dict() for d in designs]}, "json")
    else:
        import pandas as pd

        frame = pd.concat([d.to_frame() for d in designs], axis=1)
        frame.insert(
            0, "unit", ["N s/m" if s.endswith("_vel") else "N/m" if s.endswith("_disp") else "-" for s in frame.index]
        )
        if args.format == "table":
            weights = ",".join(f"{w:g}" for w in args.controller_weights)
            print(f"quartercar lqr: u = -K x, gains by state; parameters {args.parameters.name}, weights {weights}")
        _emit(frame, args.format)


def _side_by_side(args, **specs) -> list:
    """One Case per ``--controller`` kind with the flags' tables; the actuator goes to the kinds that drive one (a
    passive car and a semi-active damper do not)."""
    actuator = flags.spec_from(args, ActuatorSpec)
    cases = []
    for spec in flags.controllers_from(args):
        own = actuator if flags.get_kind(spec.kind).force_actuator else ActuatorSpec()
        cases.append(_case(args, args.model[0], controller=spec, actuator=own, **specs))
    return cases


def _cmd_bands(args) -> None:
    from .report.bands import band_frame, bands_document, csv_comments, describe_bands

    cases = _side_by_side(
        args, **{spec.TABLE: flags.spec_from(args, spec) for spec in (RoadSpec, LoopSettings, RunSpec)}
    )
    methods = {case.controller.kind: _band_method(case, args.method) for case in cases}
    results = {case.controller.kind: case.bands(methods[case.controller.kind]) for case in cases}
    if args.format == "json":
        _emit(bands_document(cases, results, methods), "json")
        return
    if args.format == "table":
        print(f"quartercar bands: {describe_bands(cases, methods, results)}")
    else:  # csv: the same, as comment lines (the method per column)
        sys.stdout.write(csv_comments(cases, methods, results))
    _emit(band_frame(results if len(results) > 1 else {"value": next(iter(results.values()))}), args.format)


def _cmd_noise(args) -> None:
    from .acoustics.ntf import EXAMPLE_NTF
    from .acoustics.ntf_matrix import EXAMPLE_CAR_NTF
    from .studies.noise import interior_noise

    if args.noise_ntf is None:
        example = EXAMPLE_CAR_NTF if args.vehicle == "car" else EXAMPLE_NTF
        raise InputError(f"needs --ntf FILE, a noise transfer function [Pa/N] (a synthetic example: {example})")
    tables = (RoadSpec, LoopSettings, RunSpec, NoiseSpec)
    results = {
        case.label: flags.as_flags(lambda case=case: interior_noise(case, args.method), NoiseSpec)
        for case in _side_by_side(args, **{spec.TABLE: flags.spec_from(args, spec) for spec in tables})
    }
    if args.vehicle == "car":
        from .report.car_noise import car_noise_sentence, write_car_noise

        report = write_car_noise(results, args.out, args.overwrite, args.command_line, args.figures)
        print(f"quartercar noise: {car_noise_sentence(results)} Report: {report}")
        return
    from .report.noise import noise_sentence, write_noise

    report = write_noise(results, args.out, args.overwrite, args.command_line, args.figures)
    ntf = next(iter(results.values())).settings["ntf"]
    if ntf["phase"].startswith("missing"):
        print(
            f"quartercar noise: note: {ntf['source']} has no phase column ({', '.join(ntf['columns'])}): levels and "
            "the non-causal RNC bound only, no causal bound (it needs the phase)",
            file=sys.stderr,
        )
    print(f"quartercar noise: {noise_sentence(results)} Report: {report}")


def _band_method(case, method: str) -> str:
    """The method of one case's column: as asked, or with ``auto`` each kind's own (:meth:`Case.method`)."""
    return case.method(method)


def _cmd_simulate(args) -> None:
    from .case import Case
    from .report.simulation import write_simulation

    case = Case.from_toml(args.scenario)
    result = case.simulate(progress=None)
    folder = write_simulation(case, result, args.out, args.overwrite, args.command_line, args.figures)
    from .report.bands import band_frame, describe_bands

    stats = result.metrics()
    what = describe_bands([case], {case.controller.kind: "time"}, {case.controller.kind: stats})
    print(f"quartercar simulate {args.scenario}: {what}")
    _emit(band_frame({"value": stats}), "table")
    if case.road.method == "profile":
        from .road.drive import track_spectrum

        s = track_spectrum(case.road)
        low, high = s["fit_range_cycles_per_m"]
        print(
            f"surface: G_d(n0) = {s['gd_n0_m3']:.3g} m^3, ISO 8608 class {s['iso8608_class']} (estimated on "
            f"{low:.3g}-{high:.3g} cycles/m; its PSD: surface_psd.csv)"
        )
    print(f"simulated {result.n_samples / result.sample_rate_hz:g} s; results in {folder}")


def _cmd_study(args) -> None:
    from .execution import executor_for
    from .report import write_study
    from .studies import run_published_study

    settings, rates = commands.study_settings(args)

    def log(text: str) -> None:
        print(f"quartercar study: {time.perf_counter() - args.started:5.1f} s  {text}", file=sys.stderr, flush=True)

    with executor_for(args.workers) as executor:
        result = run_published_study(args.parameters, settings, rates, executor, progress=None, log=log)
    log("writing the report (tables and figures)")
    report = write_study(
        result, args.out, args.overwrite, args.command_line, args.validation, args.started, args.figures
    )
    print(f"study written to {report.parent} in {time.perf_counter() - args.started:.1f} s (open {report})")


def _cmd_control_rate(args) -> None:
    from .execution import executor_for
    from .report.control_rate import write_control_rate
    from .studies.control_rate import run_control_rate_study

    with executor_for(args.workers) as executor:
        result = run_control_rate_study(args.parameters, commands.rate_settings(args), executor, progress=None)
    report = write_control_rate(result, args.out, args.overwrite, args.command_line, args.figures)
    from .report.control_rate import recommendation_sentence

    print(f"control-rate study written to {report.parent}. {recommendation_sentence(result).split('. ')[0]}.")


def _cmd_sweep(args) -> None:
    from .errors import unknown_name_error
    from .execution import dask_executor, executor_for
    from .metrics.bands import METRIC_NAMES
    from .report.sweep import save_sweep_plots
    from .studies.sweep import load_sweep, run_sweep

    if args.scheduler and args.executor != "dask":
        raise InputError("--scheduler goes with --executor dask")
    sweep = load_sweep(args.sweep)
    names, plots = METRIC_NAMES, ["body_acc 0-20", "body_acc 50-500"]
    if sweep.base.is_car:
        from .car_case import CAR_METRIC_NAMES

        names, plots = CAR_METRIC_NAMES, ["seat_acc 0-20", "seat_acc 50-500"]
    for metric in args.plot or ():
        if metric not in names:
            raise unknown_name_error("metric", metric, names, "--plot")
    args.cases_total = len(sweep.cases)  # for the line a stop prints
    out = Path(args.out)
    if out.exists() and any(out.iterdir()) and not (out / "cases").is_dir() and not args.overwrite:
        raise InputError(
            f"output folder '{out}' is not empty and holds no sweep; choose another --out or pass --overwrite"
        )
    pool = dask_executor(args.scheduler, args.workers) if args.executor == "dask" else executor_for(args.workers)
    with pool as executor:
        table = run_sweep(sweep, out, executor, resume=args.resume, progress=None)
    save_sweep_plots(table, sweep, out, args.plot or plots)
    failed = int((table["status"] != "ok").sum())
    print(f"{len(table)} cases ({failed} failed) in {out}/results.parquet and results.csv")


def _validated_vehicle(args):
    """The measured vehicle: ``--parameters``, else test-vehicle-front (a corner) or c-class-car (the car)."""
    from .car_case import car_parameters
    from .model.car import CarParameters

    if args.vehicle == "car":
        return car_parameters(args.parameters, "--parameters")
    if isinstance(args.parameters, CarParameters):
        raise InputError(f"--parameters {args.parameters.name} is a car: pass --vehicle car (and --corner)")
    return args.parameters or "test-vehicle-front"


def _cmd_validate(args) -> None:
    from .metrics.measurements import load_measurement
    from .report.validation import write_validation
    from .studies.validation import ValidationSettings, validate

    band = args.fit_band
    if len(band) != 2 or not 0 <= band[0] < band[1]:
        raise InputError(f"--fit-band needs f_low,f_high with 0 <= f_low < f_high, got {band}")
    time_column = "time" if args.time_column is None and args.sample_rate is None else args.time_column
    measurement = load_measurement(  # the file's own errors first
        args.measured,
        {"wheel": args.wheel_column, "body": args.body_column},
        time_column=time_column,
        sample_rate_hz=args.sample_rate,
        units=args.units,
    )
    if args.speed_mps is not None and args.speed_kmh is not None:
        raise InputError("give the measured speed once: --speed (or its earlier name --speed-kmh), not both")
    if args.speed_mps is None and args.speed_kmh is None:
        raise InputError(
            "the measurement's speed is not given: pass --speed with its unit, e.g. --speed 30km/h; it is never assumed"
        )
    speed = args.speed_mps if args.speed_kmh is None else args.speed_kmh / 3.6
    settings = ValidationSettings(
        model=args.model[0],
        speed_mps=speed,
        fit_band_hz=band,
        resolution_hz=args.resolution,
        seed=args.seed,
        vehicle=args.vehicle,
        corner=args.corner,
    )
    result = validate(measurement, _validated_vehicle(args), settings)
    report = write_validation(result, args.out, args.overwrite, args.command_line, args.figures)
    print(f"fitted G_d(n0) = {result.fitted_gd_n0:.4g} m^3 (ISO class {result.equivalent_class}); report: {report}")


def _cmd_reproduce(args) -> None:
    from .execution import executor_for
    from .report.reproduction import write_reproduction
    from .studies.reproduction import reproduce

    with executor_for(args.workers) as executor:
        result = reproduce(
            args.quick, executor, log=lambda text: print(f"quartercar reproduce: {text}", file=sys.stderr)
        )
    report = write_reproduction(result, args.out, args.overwrite, args.command_line, args.figures)
    counts = {v: sum(c.verdict == v for c in result.claims) for v in dict.fromkeys(c.verdict for c in result.claims)}
    print(f"{len(result.claims)} claims: {', '.join(f'{n} {v}' for v, n in counts.items())}; report: {report}")


def _cmd_sensitivity(args) -> None:
    from .execution import executor_for
    from .report.sensitivity import largest_text, write_sensitivity
    from .studies.sensitivity import run_sensitivity

    specs = {spec.TABLE: flags.spec_from(args, spec) for spec in (RoadSpec, LoopSettings, RunSpec)}
    case = _case(args, args.model[0], **specs)
    runs = Path(args.out).with_name(Path(args.out).name + "-runs")  # beside --out: the report folder is swapped in
    options = {k: getattr(args, k) for k in ("spread", "samples", "distributions", "keep_identities", "fixed_gains")}
    with executor_for(args.workers) as executor:
        result = run_sensitivity(
            case,
            args.method,
            args.time_domain,
            args.parameters_varied,
            runs=runs,
            resume=args.resume,
            seed=args.run_seed,
            executor=executor,
            **options,
        )
    report = write_sensitivity(result, args.out, args.overwrite, args.command_line, args.figures)
    left_out = result.settings.get("left_out", {})
    if left_out:
        print(f"left out (value 0; give a distribution to vary them): {', '.join(left_out)}")
    metric = "seat_acc 50-500" if case.is_car else "body_acc 50-500"
    print(f"{metric} is driven most by {largest_text(result, metric)}; report: {report}")


def _cmd_pareto(args) -> None:
    from .case import Case
    from .report.pareto import front_sentence, write_pareto
    from .studies.pareto import ParetoSettings, run_pareto

    specs = {spec.TABLE: flags.spec_from(args, spec) for spec in (RoadSpec, ActuatorSpec, LoopSettings, RunSpec)}
    base = Case(args.model[0], args.parameters, vehicle=args.vehicle, **specs)
    settings = ParetoSettings(tuple(args.controllers), tuple(args.hf_weights), base=base)
    result = run_pareto(settings, log=lambda text: print(f"quartercar pareto: {text}", file=sys.stderr))
    report = write_pareto(result, args.out, args.overwrite, args.command_line, args.figures)
    print(f"{front_sentence(result)} Report: {report}")


def _cmd_semiactive_study(args) -> None:
    from .case import Case
    from .report.switching import switching_sentence, write_switching
    from .studies.switching import SwitchingSettings, run_switching_study

    specs = {spec.TABLE: flags.spec_from(args, spec) for spec in (RoadSpec, LoopSettings, RunSpec)}
    base = Case(args.model[0], args.parameters, vehicle=args.vehicle, **specs)
    settings = SwitchingSettings(tuple(args.laws), tuple(args.commands), tuple(args.valve_ms), base=base)
    result = run_switching_study(
        settings, log=lambda text: print(f"quartercar semiactive-study: {text}", file=sys.stderr)
    )
    report = write_switching(result, args.out, args.overwrite, args.command_line, args.figures)
    print(f"{switching_sentence(result)} Report: {report}")


#: The commands that live in a module of their own: its ``run(args)``.
_OWN_MODULES = {"parameters": ".parameter_commands", "explore": ".app.command"}


def _run(name: str):
    """The function of a command: ``_cmd_<name>``, or its own module's ``run``."""
    if name in _OWN_MODULES:
        import importlib

        return lambda args: importlib.import_module(_OWN_MODULES[name], __package__).run(args)
    return globals()[f"_cmd_{name.replace('-', '_')}"]


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``quartercar`` command."""
    from . import __version__

    parser = argparse.ArgumentParser(
        prog="quartercar",
        description=(
            "Full-band (0-500 Hz) quarter-vehicle analysis of electronically controlled suspensions: "
            "LFM, HFM-RT (rigid-ring tire) and HFM-RB (+ top-mount bushing) models, modes, frequency "
            "responses, LQR and frequency-banded metrics (0-20, 20-50, 50-500 Hz)."
        ),
    )
    parser.add_argument("--version", action="version", version=f"quartercar {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name, (add_flags, help_text, description) in commands.COMMANDS.items():
        p = sub.add_parser(name, help=help_text, description=description)
        add_flags(p)
        p.set_defaults(run=_run(name))
    return parser


def said_once(caught) -> list[str]:
    """Each distinct quartercar warning once; those that cases gave (:func:`~quartercar.execution.imap_cases`)
    with the number of runs that gave them. Warnings that differ only in their numbers (the same note on runs of
    other seeds or values) are one: the first is said, with how many more."""
    runs: dict[str, int] = {}
    alike: dict[str, list[str]] = {}
    for w in caught:
        if issubclass(w.category, ParameterWarning):
            text = str(w.message)
            runs[text] = runs.get(text, 0) + max(getattr(w.message, "runs", 1), 1)
            texts = alike.setdefault(re.sub(r"\d+(\.\d+)?", "#", text), [])
            if text not in texts:
                texts.append(text)
    out = []
    for texts in alike.values():
        count = sum(runs[t] for t in texts)
        more = f"; {len(texts) - 1} more alike with other numbers" if len(texts) > 1 else ""
        out.append(f"{texts[0]} (in {count} runs{more})" if count > 1 else texts[0])
    return out


@contextmanager
def stop_on_signals():
    """SIGINT and SIGTERM end the command through :class:`~quartercar.execution.Stopped` (a pool or cluster then
    ends its workers, the staged outputs are discarded); the handlers before are restored after."""
    from .execution import Stopped

    if threading.current_thread() is not threading.main_thread():  # signals reach the main thread only
        yield
        return

    def stop(signum, frame):
        raise Stopped(signum)

    previous = {s: signal.signal(s, stop) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)


def stopped_line(args) -> str:
    """What a stopped command leaves: its ``--out`` as it was, or the cases a resumable sweep has kept."""
    out = getattr(args, "out", None)
    if out is None:
        return "stopped"
    cases = Path(out) / "cases"
    total = getattr(args, "cases_total", None)
    if getattr(args, "command", "") == "sweep" and cases.is_dir() and total:
        kept = len(list(cases.glob("*.json")))
        return f"stopped; {kept} of {total} cases kept in {out} for --resume"
    return f"stopped; nothing written to {out}"


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code."""
    started = time.perf_counter()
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
        if getattr(args, "overwrite_all", False):
            args.overwrite = "all"
        args.started = started
        allow = getattr(args, "allow_code", False) and "QUARTERCAR_ALLOW_CODE" not in os.environ
        if allow:  # workers (spawned processes, a local Dask cluster) inherit it
            os.environ["QUARTERCAR_ALLOW_CODE"] = "1"
        try:
            with stop_on_signals():
                if getattr(args, "report_folder", False):  # refuse a foreign --out before any work
                    from .report.output import OutputDirectory

                    OutputDirectory(args.out, overwrite=args.overwrite, command=args.command_line)
                args.run(args)
        except InputError as exc:
            error, code = f"quartercar {args.command}: error: {exc}", 2
        except KeyboardInterrupt as exc:  # Ctrl-C or SIGTERM (execution.Stopped): one line, no traceback
            from .report.output import discard_unfinished

            discard_unfinished()  # a stop while the files were staged leaves --out as it was, and nothing beside
            error, code = f"quartercar {args.command}: {stopped_line(args)}", 128 + getattr(exc, "signum", 2)
        except BrokenPipeError:  # e.g. piped into head
            return 0
        finally:
            if allow:
                os.environ.pop("QUARTERCAR_ALLOW_CODE", None)
    for message in said_once(caught):
        print(f"quartercar {args.command}: warning: {message}", file=sys.stderr)
    if code:
        print(error, file=sys.stderr)
    return code


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
