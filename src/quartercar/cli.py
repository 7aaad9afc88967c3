"""The ``quartercar`` command line: it parses, calls the library and prints; nothing else.

Exit codes: 0 success, 2 bad usage or bad input (a message, never a traceback).
"""

from __future__ import annotations

import argparse
import json
import sys
import warnings
from pathlib import Path
from typing import Sequence

from .errors import InputError, ParameterWarning, unknown_name_error

__all__ = ["main", "build_parser"]

CONTROLLERS = ("passive", "lqr", "mpc", "skyhook", "groundhook", "hybrid")
_LTI = ("passive", "lqr")
_OUTPUTS_HELP = "body_acc, body_vel, hub_vel, susp_defl, tire_defl, tire_load, hub_acc, wheel_acc, ring_acc, force"


def _model_names(text: str, allow_many: bool) -> list[str]:
    from .models import MODEL_NAMES

    names = [n.strip() for n in text.split(",") if n.strip()]
    if not names or (len(names) > 1 and not allow_many):
        raise InputError(f"--model needs {'one or more comma-separated' if allow_many else 'one'} of "
                         f"{', '.join(MODEL_NAMES)}, got '{text}'")
    for name in names:
        if name not in MODEL_NAMES:
            raise unknown_name_error("model", name, MODEL_NAMES, "--model")
    return names


def _weights(text: str):
    from .control.lqr import LqrWeights

    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        raise InputError(f"--weights needs 4 comma-separated numbers (rho1..rho4), got '{text}'") from None
    return LqrWeights.from_sequence(values)


def _system(model_name: str, args):
    """The (open or closed) loop that the flags describe, and its label (LTI controllers only)."""
    from .actuators import with_actuator
    from .control.lqr import design_lqr
    from .models import build_model
    from .parameters import resolve_parameters
    from .statespace import closed_loop

    if args.controller not in _LTI:
        raise InputError(f"--controller {args.controller} is not a linear time-invariant loop: it has no "
                         "analytic frequency response or modes; use 'quartercar bands --method time'")
    parameters = resolve_parameters(args.parameters, "--parameters")
    model = build_model(model_name, parameters)
    plant = with_actuator(model, getattr(args, "actuator", "ideal"), getattr(args, "actuator_bandwidth", 300.0))
    if args.controller == "passive":
        return plant.open_loop(), f"P-{model_name}"
    design = design_lqr(model, _weights(args.weights))
    suffix = "-AD1" if plant is not model else ""
    return closed_loop(plant, design.feedback), f"A-{model_name}{suffix}"


def _print_frame(frame, fmt: str) -> None:
    if fmt == "csv":
        sys.stdout.write(frame.to_csv(float_format="%.10g"))
    else:
        print(frame.to_string(float_format=lambda x: f"{x:.6g}"))


def _print_json(data) -> None:
    from .report.output import to_jsonable

    print(json.dumps(to_jsonable(data), indent=2))


def _refuse_existing(path: Path, overwrite: bool) -> None:
    if path.exists() and not overwrite:
        raise InputError(f"'{path}' exists; pass --overwrite to replace it")


# -- commands -------------------------------------------------------------------------------------
def _cmd_modal(args) -> None:
    from .analysis.modal import modal_analysis

    system, label = _system(_model_names(args.model, False)[0], args)
    result = modal_analysis(system)
    if args.format == "json":
        _print_json({"model": label, "modes": [m.to_dict() for m in result.modes],
                     "real_poles": [p.to_dict() for p in result.real_poles]})
    else:
        _print_frame(result.to_frame().drop(columns="model"), args.format)


def _cmd_bode(args) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .analysis.frequency import frequency_response, log_frequency_grid
    from .plotting import bode_plot

    out = Path(args.out)
    if out.suffix.lower() not in (".png", ".svg", ".pdf"):
        raise InputError(f"--out must end in .png, .svg or .pdf, got '{out}'")
    _refuse_existing(out, args.overwrite)
    grid = log_frequency_grid(args.f_min, args.f_max)
    responses = []
    for name in _model_names(args.model, True):
        system, label = _system(name, args)
        if args.output not in system.output_names:
            raise unknown_name_error("output", args.output, system.output_names, f"model '{name}'")
        responses.append(frequency_response(system, grid, outputs=args.output, name=label))
    axes = bode_plot(responses, args.output)
    axes[0].figure.savefig(out, dpi=130)
    plt.close(axes[0].figure)
    print(out)


def _cmd_lqr(args) -> None:
    import pandas as pd

    from .control.lqr import design_lqr
    from .models import build_model
    from .parameters import resolve_parameters

    parameters = resolve_parameters(args.parameters, "--parameters")
    designs = [design_lqr(build_model(name, parameters), _weights(args.weights))
               for name in _model_names(args.model, True)]
    if args.format == "json":
        _print_json({"weights": list(designs[0].weights.as_tuple()), "designs": [d.to_dict() for d in designs]})
    else:
        _print_frame(pd.concat([d.to_frame() for d in designs], axis=1), args.format)


def _road(args):
    from .road import RoadRoughness

    return RoadRoughness.from_settings(args.road_class if args.gd_n0 is None else None, args.gd_n0, args.speed,
                                       args.n_min)


def _check_loop(rate_hz: float, delay_s: float = 0.0) -> None:
    from .simulation import LoopSettings

    LoopSettings(rate_hz, delay_s)


def _cmd_bands(args) -> None:
    import pandas as pd

    from .analysis.bands import analytic_band_statistics

    road = _road(args)
    settings = {"model": args.model, "parameters": str(args.parameters), "controller": args.controller,
                "actuator": args.actuator, "method": args.method, "road": road.to_dict()}
    if args.controller == "lqr":
        settings["lqr_weights"] = list(_weights(args.weights).as_tuple())
    if args.method == "analytic":
        system, label = _system(_model_names(args.model, False)[0], args)
        stats = analytic_band_statistics(system, road)
    else:
        from .scenario import load_scenario, simulate

        scenario = load_scenario({
            "model": {"name": _model_names(args.model, False)[0], "parameters": args.parameters},
            "road": {"class": args.road_class if args.gd_n0 is None else None, "gd_n0": args.gd_n0,
                     "speed_mps": args.speed, "n_min": args.n_min},
            "actuator": {"kind": args.actuator, "bandwidth_rad_s": args.actuator_bandwidth},
            "controller": {"kind": args.controller, "weights": list(_weights(args.weights).as_tuple()),
                           "force_limit_n": args.force_limit},
            "loop": {"control_rate_hz": args.control_rate, "delay_s": args.delay},
            "run": {"duration_s": args.duration, "transient_s": args.transient, "seed": args.seed},
        })
        stats = simulate(scenario, progress=None).metrics()
        settings.update({"control_rate_hz": args.control_rate, "delay_s": args.delay, "duration_s": args.duration,
                         "transient_s": args.transient, "seed": args.seed, "welch_segment_s": stats.extra["segment_s"]})
    extra = {k: v for k, v in stats.extra.items() if k in ("J_u", "force_peak", "body_acc_wk_rms", "damper_force_rms")}
    if args.format == "json":
        _print_json({"bands": stats.bands, "force_rms": stats.force_rms, **extra, "settings": settings})
    else:
        frame = pd.DataFrame({"value": stats.indicators()})
        frame.loc["force_rms"] = stats.force_rms
        for key, value in extra.items():
            frame.loc[key] = value
        _print_frame(frame, args.format)


def _cmd_simulate(args) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from .plotting import psd_band_panels
    from .report.output import OutputDirectory
    from .scenario import load_scenario, simulate
    from .spectra import welch_psd

    scenario = load_scenario(args.scenario)
    out = OutputDirectory(args.out, overwrite=args.overwrite, command=" ".join(["quartercar", *sys.argv[1:]]))
    result = simulate(scenario, progress=None)
    stats = result.metrics()
    np.savez(out.file("signals.npz"), time_s=result.time, **result.signals)
    out.write_json("metrics.json", {"bands": stats.bands, "force_rms": stats.force_rms,
                                    **{k: v for k, v in stats.extra.items()}, "settings": scenario.to_dict()})
    spectrum = welch_psd({n: result.steady(n) for n in result.signals}, result.sample_rate_hz)
    out.write_csv("psd.csv", spectrum.to_frame())
    if "body_acc" in result.signals:
        fig, axes = plt.subplots(1, 3, figsize=(12, 4), constrained_layout=True)
        psd_band_panels({scenario.data["model"]["name"]: spectrum}, "body_acc", axes=axes,
                        title=f"Body acceleration PSD: {scenario.source}")
        out.save_figure("psd_body_acc", fig)
    out.finish()
    print(f"simulated {result.n_samples / result.sample_rate_hz:g} s; results in {out.path}")


def _executor(workers: int | None):
    """A process pool for ``workers`` > 1 (default: every core), or None to run in this process."""
    from contextlib import nullcontext

    from .execution import available_cores, local_executor

    count = workers or available_cores()
    return local_executor(count) if count > 1 else nullcontext(None)


def _rates(text: str) -> tuple:
    try:
        rates = tuple(float(r) for r in text.split(","))
    except ValueError:
        raise InputError(f"--rates needs comma-separated rates in Hz, got '{text}'") from None
    return rates


def _control_rate_settings(args, road, quick: bool = False):
    from .studies.control_rate import ControlRateSettings

    delays = tuple(d.strip() for d in args.delays.split(","))
    actuators = tuple(a.strip() for a in args.actuators.split(","))
    for a in actuators:
        if a not in ("ideal", "first-order"):
            raise unknown_name_error("actuator", a, ("ideal", "first-order"), "--actuators")
    return ControlRateSettings(model=getattr(args, "model", "hfm-rb"), actuators=actuators, rates_hz=_rates(args.rates), delays=delays,
                               road=road, weights=_weights(args.weights), actuator_bandwidth_rad_s=args.actuator_bandwidth,
                               duration_s=args.rate_duration if not quick else min(args.rate_duration, 12.0),
                               seed=args.seed)


def _cmd_study(args) -> None:
    from .report import write_study
    from .studies import run_published_study
    from .studies.published import StudySettings

    road = _road(args)
    duration = min(args.duration, 12.0) if args.quick else args.duration
    settings = StudySettings(road=road, weights=_weights(args.weights),
                             actuator_bandwidth_rad_s=args.actuator_bandwidth, control_rate_hz=args.control_rate,
                             duration_s=duration, seed=args.seed, force_limit_n=args.force_limit,
                             time_domain=not args.analytic_only)
    _check_loop(args.control_rate)
    if args.quick:
        args.rates, args.delays, args.actuators = "100,1000", "0", "ideal,first-order"
    rate_settings = None if args.analytic_only else _control_rate_settings(args, road, args.quick)
    with _executor(args.workers) as executor:
        result = run_published_study(args.parameters, settings, rate_settings, executor, progress=None)
    report = write_study(result, args.out, overwrite=args.overwrite, command=" ".join(["quartercar", *sys.argv[1:]]),
                         validation_link=args.validation)
    print(f"study written to {report.parent} in {result.runtime_s:.1f} s (open {report})")


def _cmd_control_rate(args) -> None:
    from .report.control_rate import write_control_rate
    from .studies.control_rate import run_control_rate_study

    settings = _control_rate_settings(args, _road(args))
    if args.actuator != "both":
        settings = type(settings)(**{**settings.__dict__, "actuators": (args.actuator,)})
    with _executor(args.workers) as executor:
        result = run_control_rate_study(args.parameters, settings, executor, progress=None)
    report = write_control_rate(result, args.out, overwrite=args.overwrite,
                                command=" ".join(["quartercar", *sys.argv[1:]]))
    good = [f"{r['rate_hz']:g}" for r in result.recommendation if r["recommended"]]
    print(f"control-rate study written to {report.parent}; recommended rates [Hz]: {', '.join(good) or 'none'}")


def _cmd_sweep(args) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .plotting import sweep_plot
    from .studies.sweep import load_sweep, run_sweep

    sweep = load_sweep(args.sweep)
    out = Path(args.out)
    if out.exists() and any(out.iterdir()) and not (out / "cases").is_dir() and not args.overwrite:
        raise InputError(f"output folder '{out}' is not empty and holds no sweep; choose another --out or pass "
                         "--overwrite")
    with _sweep_executor(args) as executor:
        table = run_sweep(sweep, out, executor, resume=args.resume, progress=None)
    failed = int((table["status"] != "ok").sum())
    metrics = args.plot or ["body_acc 0-20", "body_acc 50-500"]
    for metric in metrics:
        if metric not in table.columns:
            raise unknown_name_error("metric", metric, [c for c in table.columns if " " in c and not c.startswith("axis")],
                                     "--plot")
        paths = [a.path for a in sweep.axes]
        ax = sweep_plot(table, metric, paths[0], paths[1] if len(paths) > 1 else None)
        stem = "sweep_" + metric.replace(" ", "_").replace("-", "_")
        for fmt in ("png", "svg"):
            ax.figure.savefig(out / f"{stem}.{fmt}", dpi=130)
        plt.close(ax.figure)
    print(f"{len(table)} cases ({failed} failed) in {out}/results.parquet and results.csv")


def _sweep_executor(args):
    from contextlib import contextmanager, nullcontext

    if args.executor == "local":
        if args.scheduler:
            raise InputError("--scheduler goes with --executor dask")
        return _executor(args.workers)

    @contextmanager
    def dask_executor():
        try:
            from dask.distributed import Client, LocalCluster
        except ImportError:
            raise InputError("--executor dask needs Dask: pip install \".[dask]\"") from None
        cluster = None
        if args.scheduler:
            client = Client(args.scheduler)
        else:
            cluster = LocalCluster(n_workers=args.workers or None, threads_per_worker=1, processes=True)
            client = Client(cluster)
            from .execution import single_threaded_worker

            client.run(single_threaded_worker)
        try:
            yield client.get_executor()
        finally:
            client.close()
            if cluster is not None:
                cluster.close()

    return dask_executor() if args.executor == "dask" else nullcontext(None)


def _cmd_validate(args) -> None:
    from .measurements import load_measurement
    from .report.validation import write_validation
    from .studies.validation import ValidationSettings, validate

    if args.time_column is None and args.sample_rate is None:
        args.time_column = "time"
    measurement = load_measurement(args.measured, {"wheel": args.wheel_column, "body": args.body_column},
                                   time_column=args.time_column, sample_rate_hz=args.sample_rate,
                                   units=args.units)
    try:
        band = tuple(float(v) for v in args.fit_band.split(","))
    except ValueError:
        raise InputError(f"--fit-band needs two frequencies in Hz, e.g. 5,50; got '{args.fit_band}'") from None
    if len(band) != 2 or not 0 <= band[0] < band[1]:
        raise InputError(f"--fit-band needs f_low,f_high with 0 <= f_low < f_high, got '{args.fit_band}'")
    settings = ValidationSettings(model=_model_names(args.model, False)[0], speed_kmh=args.speed_kmh,
                                  fit_band_hz=band, resolution_hz=args.resolution, seed=args.seed)
    result = validate(measurement, args.parameters, settings)
    report = write_validation(result, args.out, overwrite=args.overwrite,
                              command=" ".join(["quartercar", *sys.argv[1:]]))
    print(f"fitted G_d(n0) = {result.fitted_gd_n0:.4g} m^3 (ISO class {result.equivalent_class}); report: {report}")


# -- parser ---------------------------------------------------------------------------------------
def _add_out(p) -> None:
    p.add_argument("--out", required=True, metavar="DIR", help="output folder")
    p.add_argument("--overwrite", action="store_true",
                   help="write into a non-empty folder that quartercar did not write")


def _add_parameters(p) -> None:
    p.add_argument("--parameters", default="c-class", metavar="NAME|FILE",
                   help="built-in parameter set (c-class, test-vehicle-front) or a parameter TOML file "
                        "(default: c-class)")


def _add_controller(p) -> None:
    p.add_argument("--controller", choices=CONTROLLERS, default="passive",
                   help="passive, LQR of the unified objective, MPC (OSQP), or a semi-active damper law "
                        "(skyhook, groundhook, hybrid); MPC and semi-active need --method time (default: passive)")
    p.add_argument("--force-limit", type=float, default=1500.0, metavar="N",
                   help="MPC force bound |u| <= F_max [N] (default: 1500)")
    p.add_argument("--weights", default="40,100,40,16", metavar="R1,R2,R3,R4",
                   help="LQR weights rho1..rho4 on susp_defl, tire_defl, body_vel, hub_vel (default: 40,100,40,16)")
    p.add_argument("--actuator", choices=("ideal", "first-order"), default="ideal",
                   help="ideal actuator or first-order lag w_a/(s+w_a) (default: ideal)")
    p.add_argument("--actuator-bandwidth", type=float, default=300.0, metavar="RAD_S",
                   help="first-order actuator bandwidth w_a [rad/s] (default: 300)")


def _add_road(p) -> None:
    p.add_argument("--road-class", default="C", metavar="A-H", help="ISO 8608 road class (default: C)")
    p.add_argument("--gd-n0", type=float, default=None, metavar="M3",
                   help="road displacement PSD G_d(n0) at n0 = 0.1 cycles/m [m^3]; overrides --road-class")
    p.add_argument("--speed", type=float, default=20.0, metavar="M_S", help="vehicle speed [m/s] (default: 20)")
    p.add_argument("--n-min", type=float, default=0.011, metavar="CYC_M",
                   help="road low-frequency cut-off [cycles/m], first-order high-pass on the road velocity; "
                        "0 for white velocity (default: 0.011)")


def _add_rate_study(p, with_model: bool) -> None:
    if with_model:
        p.add_argument("--model", default="hfm-rb", help="model (default: hfm-rb)")
    p.add_argument("--rates", default="100,200,250,500,1000,2000", metavar="HZ,HZ,...",
                   help="control rates of the control-rate study [Hz] (default: 100,200,250,500,1000,2000)")
    p.add_argument("--delays", default="0,period", metavar="D,D,...",
                   help="delays: 0, period (one control period) or seconds (default: 0,period)")
    p.add_argument("--actuators", default="ideal,first-order", help=argparse.SUPPRESS)
    p.add_argument("--rate-duration", type=float, default=60.0, metavar="S",
                   help="record per control-rate case [s] (default: 60)")
    p.add_argument("--workers", type=int, default=None, metavar="N",
                   help="processes for independent runs (default: every core; 1: none)")


def _add_run(p, duration: float) -> None:
    p.add_argument("--control-rate", type=float, default=1000.0, metavar="HZ",
                   help="controller rate f_c [Hz]; 1/f_c a whole multiple of the 0.1 ms plant step (default: 1000)")
    p.add_argument("--duration", type=float, default=duration, metavar="S",
                   help=f"simulated time [s] (default: {duration:g})")
    p.add_argument("--seed", type=int, default=1, help="road seed (default: 1)")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``quartercar`` command."""
    from . import __version__

    parser = argparse.ArgumentParser(prog="quartercar", description=(
        "Full-band (0-500 Hz) quarter-vehicle analysis of electronically controlled suspensions: "
        "LFM, HFM-RT (rigid-ring tire) and HFM-RB (+ top-mount bushing) models, modes, frequency "
        "responses, LQR and frequency-banded metrics (0-20, 20-50, 50-500 Hz)."))
    parser.add_argument("--version", action="version", version=f"quartercar {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)

    p = sub.add_parser("modal", help="complex modal analysis: modes, damping, real poles",
                       description="Complex modal analysis of a model (passive, or closed loop with --controller lqr).")
    p.add_argument("--model", required=True, help="lfm, hfm-rt, hfm-rb or hfm-rb-dual-path")
    _add_parameters(p)
    _add_controller(p)
    p.add_argument("--format", choices=("table", "json", "csv"), default="table")
    p.set_defaults(run=_cmd_modal)

    p = sub.add_parser("bode", help="Bode plot from road velocity to an output",
                       description="Bode plot of one output per road velocity for one or more models.")
    p.add_argument("--model", default="lfm,hfm-rt,hfm-rb", help="comma-separated models (default: lfm,hfm-rt,hfm-rb)")
    p.add_argument("--output", default="body_acc", help=f"output name ({_OUTPUTS_HELP}); default body_acc")
    _add_parameters(p)
    _add_controller(p)
    p.add_argument("--f-min", type=float, default=0.1, help="lowest frequency [Hz] (default: 0.1)")
    p.add_argument("--f-max", type=float, default=500.0, help="highest frequency [Hz] (default: 500)")
    p.add_argument("--out", required=True, metavar="FILE", help="figure file (.png, .svg or .pdf)")
    p.add_argument("--overwrite", action="store_true", help="replace --out if it exists")
    p.set_defaults(run=_cmd_bode)

    p = sub.add_parser("lqr", help="LQR gains of the unified objective",
                       description="Continuous LQR gains (u = -K x) of the unified objective, by state name.")
    p.add_argument("--model", required=True, help="one or more comma-separated models")
    _add_parameters(p)
    p.add_argument("--weights", default="40,100,40,16", metavar="R1,R2,R3,R4",
                   help="rho1..rho4 on susp_defl, tire_defl, body_vel, hub_vel (default: 40,100,40,16)")
    p.add_argument("--format", choices=("table", "json", "csv"), default="table")
    p.set_defaults(run=_cmd_lqr)

    p = sub.add_parser("bands", help="frequency-banded RMS metrics on an ISO 8608 road",
                       description="Band RMS values (0-20 Hz: body_acc, susp_defl, tire_load; 20-50 and "
                                   "50-500 Hz: body_acc) and RMS force, in SI units.")
    p.add_argument("--model", required=True, help="lfm, hfm-rt, hfm-rb or hfm-rb-dual-path")
    _add_parameters(p)
    _add_controller(p)
    _add_road(p)
    p.add_argument("--method", choices=("analytic", "time"), default="analytic",
                   help="exact analytic integrals of the continuous loop (default) or a simulation of the "
                        "sampled-data loop")
    _add_run(p, 200.0)
    p.add_argument("--delay", type=float, default=0.0, metavar="S", help="control delay tau [s] (default: 0)")
    p.add_argument("--transient", type=float, default=2.0, metavar="S",
                   help="start-up time discarded before metrics [s] (default: 2)")
    p.add_argument("--format", choices=("table", "json", "csv"), default="table")
    p.set_defaults(run=_cmd_bands)

    p = sub.add_parser("simulate", help="run a scenario file through the sampled-data loop",
                       description="Simulate a scenario TOML file and write signals.npz, metrics.json, psd.csv "
                                   "and a PSD figure to an output folder.")
    p.add_argument("scenario", metavar="SCENARIO.toml", help="scenario file (see quartercar.scenario)")
    _add_out(p)
    p.set_defaults(run=_cmd_simulate)

    p = sub.add_parser("study", help="the published full-band study, written as a report",
                       description="Run the published study and write tables (CSV/JSON), figures (PNG/SVG) "
                                   "and index.html to an output folder.")
    _add_out(p)
    _add_parameters(p)
    _add_road(p)
    p.add_argument("--weights", default="40,100,40,16", metavar="R1,R2,R3,R4", help="LQR weights rho1..rho4")
    p.add_argument("--actuator-bandwidth", type=float, default=300.0, metavar="RAD_S",
                   help="bandwidth of the AD1 first-order actuator [rad/s] (default: 300)")
    _add_run(p, 100.0)
    p.add_argument("--force-limit", type=float, default=1500.0, metavar="N",
                   help="force bound of the MPC in the controller comparison [N] (default: 1500)")
    _add_rate_study(p, with_model=False)
    p.add_argument("--quick", action="store_true",
                   help="short records (12 s) and two control rates (100, 1000 Hz): a smoke test in seconds")
    p.add_argument("--analytic-only", action="store_true", help="skip the time-domain simulations")
    p.add_argument("--validation", metavar="PATH", default=None,
                   help="link a validation report (quartercar validate) from the study")
    p.set_defaults(run=_cmd_study)

    p = sub.add_parser("sweep", help="parameter and control-rate sweeps on every core (or a Dask cluster)",
                       description="Run every case of a sweep file (a base scenario and axes over scenario keys); "
                                   "results go to DIR/results.parquet and results.csv, one row per case.")
    p.add_argument("sweep", metavar="SWEEP.toml", help="sweep file (see quartercar.studies.sweep)")
    p.add_argument("--out", required=True, metavar="DIR", help="output folder")
    p.add_argument("--executor", choices=("local", "dask"), default="local",
                   help="local process pool (default) or Dask distributed")
    p.add_argument("--scheduler", metavar="ADDRESS", default=None,
                   help="Dask scheduler address (with --executor dask; without: a local Dask cluster)")
    p.add_argument("--workers", type=int, default=None, metavar="N", help="worker processes (default: every core)")
    p.add_argument("--resume", action="store_true", help="run only the cases not yet recorded in --out")
    p.add_argument("--overwrite", action="store_true", help="write into a non-empty folder that holds no sweep")
    p.add_argument("--plot", action="append", metavar="METRIC",
                   help="metric to plot against the first one or two axes (repeatable; default body_acc 0-20 "
                        "and body_acc 50-500)")
    p.set_defaults(run=_cmd_sweep)

    p = sub.add_parser("validate", help="compare measured wheel and body accelerations with the model",
                       description="Load measured accelerations (CSV or .mat), fit the road roughness on the wheel "
                                   "PSD and compare measured and simulated PSDs per band.")
    p.add_argument("--measured", required=True, metavar="FILE", help="CSV (header line) or MATLAB .mat file")
    p.add_argument("--wheel-column", required=True, metavar="NAME", help="column / variable of the wheel-centre acceleration")
    p.add_argument("--body-column", required=True, metavar="NAME", help="column / variable of the body acceleration")
    p.add_argument("--time-column", metavar="NAME", default=None, help="time column [s] (default: 'time')")
    p.add_argument("--sample-rate", type=float, metavar="HZ", default=None, help="sample rate, if there is no time column")
    p.add_argument("--units", choices=("g", "m/s2"), default="m/s2", help="units of the acceleration columns")
    p.add_argument("--speed-kmh", type=float, default=30.0, help="measured speed [km/h] (default: 30)")
    p.add_argument("--parameters", default="test-vehicle-front", metavar="NAME|FILE",
                   help="parameter set (default: test-vehicle-front)")
    p.add_argument("--model", default="hfm-rb", help="model (default: hfm-rb)")
    p.add_argument("--fit-band", default="5,50", metavar="F1,F2", help="roughness fit band [Hz] (default: 5,50)")
    p.add_argument("--resolution", type=float, default=0.25, metavar="HZ", help="PSD resolution [Hz] (default: 0.25)")
    p.add_argument("--seed", type=int, default=1, help="seed of the simulated road (default: 1)")
    p.add_argument("--out", required=True, metavar="DIR", help="output folder")
    p.add_argument("--overwrite", action="store_true", help="write into a non-empty folder that quartercar did not write")
    p.set_defaults(run=_cmd_validate)

    p = sub.add_parser("control-rate", help="modulation lines of the sampled loop against control rate",
                       description="Simulate LQR at several control rates (and delays), detect the PSD peaks above "
                                   "20 Hz, match them to the predicted lines |k f_c +- f_m| and recommend rates.")
    _add_parameters(p)
    _add_rate_study(p, with_model=True)
    p.add_argument("--actuator", choices=("ideal", "first-order", "both"), default="both",
                   help="actuator of the loop (default: both)")
    _add_road(p)
    p.add_argument("--seed", type=int, default=1, help="road seed (default: 1)")
    p.add_argument("--weights", default="40,100,40,16", metavar="R1,R2,R3,R4", help="LQR weights rho1..rho4")
    p.add_argument("--actuator-bandwidth", type=float, default=300.0, metavar="RAD_S",
                   help="first-order actuator bandwidth [rad/s] (default: 300)")
    _add_out(p)
    p.set_defaults(run=_cmd_control_rate)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    code = 0
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", ParameterWarning)
        try:
            args.run(args)
        except InputError as exc:
            error, code = f"quartercar {args.command}: error: {exc}", 2
        except BrokenPipeError:  # e.g. piped into head
            return 0
    for warning in caught:
        print(f"quartercar {args.command}: warning: {warning.message}", file=sys.stderr)
    if code:
        print(error, file=sys.stderr)
    return code


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
