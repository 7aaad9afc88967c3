"""Every command's flags, and the studies' settings from them (:mod:`quartercar.flags` makes the flags).

:data:`COMMANDS` maps each command to its flags, its help and its description; :mod:`quartercar.cli` runs it.
Imports no numpy.
"""

from __future__ import annotations

from . import flags
from .model.outputs import describe as describe_outputs
from .specs.controllers import MpcSpec
from .specs.noise import NoiseSpec
from .specs.run import ActuatorSpec, LoopSettings, RoadSpec, RunSpec
from .studies.settings import ControlRateSettings, StudySettings, ValidationSettings
from .units import parse_quantity

__all__ = ["COMMANDS", "rate_settings", "study_settings"]


# -- the commands' flags --------------------------------------------------------------------------------
def _modal_flags(p) -> None:
    flags.model(p)
    flags.vehicle(p)
    flags.add_controller(p)
    flags.output_format(p)


def _lqr_flags(p) -> None:
    flags.model(p, many=True)
    flags.parameters(p)
    flags.weights(p)
    flags.output_format(p)


def _simulate_flags(p) -> None:
    p.add_argument("scenario", metavar="SCENARIO.toml", help="case file (keys: docs/scenario.md)")
    flags.out(p)
    flags.allow_code(p)
    flags.figures(p)


def _bode_flags(p) -> None:
    flags.model(p, many=True, default=["lfm", "hfm-rt", "hfm-rb"])
    p.add_argument(
        "--output",
        default=None,
        help=f"output: {describe_outputs()} (default: body_acc; the car's: seat_acc (its default), heave_acc, "
        "pitch_acc, roll_acc and each corner's prefixed fl_, fr_, rl_, rr_)",
    )
    flags.vehicle(p)
    p.add_argument(
        "--wheel",
        choices=("all", "fl", "fr", "rl", "rr"),
        default="all",
        help="the car's input: all, the four wheels on one road, the rear a wheelbase later at --speed (default); or "
        "one wheel's road alone",
    )
    flags.add_spec(p, RoadSpec, ["speed_mps"])
    flags.out(p, "FILE")
    flags.add_controller(p)
    p.add_argument("--f-min", type=float, default=0.1, help="lowest frequency [Hz] (default: 0.1)")
    p.add_argument("--f-max", type=float, default=500.0, help="highest frequency [Hz] (default: 500)")


def _bands_flags(p) -> None:
    flags.model(p)
    flags.vehicle(p)
    flags.add_controller(p, many=True)
    flags.add_spec(p, RoadSpec)
    _method_flag(p)
    flags.add_spec(p, LoopSettings, ["control_rate_hz", "delay_s"])
    flags.add_spec(p, RunSpec, ["duration_s", "transient_s", "seed"], duration_s=200.0)
    flags.output_format(p)


def _method_flag(p) -> None:
    p.add_argument(
        "--method",
        choices=("auto", "sampled", "continuous", "analytic", "time"),
        default="auto",
        help="sampled: exact statistics of the digital loop that runs (linear controllers); continuous (or its "
        "earlier name analytic): exact integrals of the continuous counterpart; time: the sampled-data simulation; "
        "auto (default): per controller the exact one that describes the loop as it runs (sampled for a digital "
        "law, continuous for passive), the time domain for a nonlinear one",
    )


def _noise_flags(p) -> None:
    flags.model(p)
    flags.vehicle(p)
    flags.add_controller(p, many=True)
    flags.add_spec(p, NoiseSpec)
    _method_flag(p)
    flags.add_spec(p, RoadSpec)
    flags.add_spec(p, LoopSettings, ["control_rate_hz", "delay_s"])
    flags.add_spec(p, RunSpec, ["duration_s", "transient_s", "seed"], duration_s=200.0)
    flags.out(p)
    flags.figures(p)


def _study_flags(p) -> None:
    flags.figures(p)
    flags.out(p)
    flags.parameters(p)
    flags.rate_study(p)
    flags.add_spec(p, LoopSettings, ["control_rate_hz"])
    flags.add_spec(p, RunSpec, ["duration_s"])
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
    flags.out(p, report=False)  # a sweep folder holds its cases and checks itself (--resume)
    flags.allow_code(p)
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
    flags.workers(p)
    p.add_argument("--resume", action="store_true", help="run only the cases not yet recorded in --out")
    p.add_argument(
        "--plot",
        action="append",
        metavar="METRIC",
        help="metric to plot against the first one or two axes (repeatable; default body_acc 0-20 and body_acc 50-500)",
    )


def _validate_flags(p) -> None:
    flags.figures(p)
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
        type=flags.quantity("--speed", "m/s"),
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
    p.add_argument(
        "--parameters",
        type=flags.parameter_set_or_car,
        default=None,
        metavar="NAME|FILE",
        help="the measured vehicle: a built-in set or a parameter file (default: test-vehicle-front); with "
        "--vehicle car a car (default: c-class-car)",
    )
    p.add_argument(
        "--vehicle",
        choices=("corner", "car"),
        default="corner",
        help="corner: the quarter car (default); car: the record is one corner of the whole car (--corner)",
    )
    p.add_argument(
        "--corner",
        choices=("fl", "fr", "rl", "rr"),
        default="fl",
        help="with --vehicle car, the corner the record was measured at (default: fl)",
    )
    flags.out(p)
    flags.model(p, default=["hfm-rb"])
    p.add_argument(
        "--fit-band",
        type=flags.numbers("--fit-band", 2, "frequencies in Hz, e.g. 5,50", unit="Hz"),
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
    flags.figures(p)
    flags.vehicle(p)
    flags.out(p)
    flags.model(p, default=["hfm-rb"])
    flags.rate_study(p)
    p.add_argument(
        "--actuator",
        choices=("ideal", "first-order", "both"),
        default="both",
        help="actuator of the loop (default: both)",
    )


def _sensitivity_flags(p) -> None:
    flags.out(p)
    flags.figures(p)
    flags.model(p)
    flags.vehicle(p)
    flags.add_controller(p)
    flags.add_spec(p, RoadSpec)
    p.add_argument("--method", choices=("local", "sobol"), default="local", help="local elasticities or Sobol indices")
    p.add_argument(
        "--spread",
        type=flags.typed(flags.percent),
        default=0.2,
        metavar="20%",
        help="Sobol: uniform within +-spread of each value (default: 20%%)",
    )
    p.add_argument("--samples", type=int, default=1024, metavar="N", help="Sobol base samples, a power of two")
    p.add_argument(
        "--parameters-varied",
        type=flags.names,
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
    flags.add_spec(p, LoopSettings, ["control_rate_hz"])
    flags.add_spec(p, RunSpec, ["duration_s", "seed"], duration_s=60.0)
    flags.workers(p)


def _reproduce_flags(p) -> None:
    flags.figures(p)
    flags.out(p)
    p.add_argument("--quick", action="store_true", help="20 s records (100 s otherwise) and 12 s for the sampled axes")
    flags.workers(p)


def _pareto_flags(p) -> None:
    from .studies.pareto import PARETO_CONTROLLERS, ParetoSettings

    flags.figures(p)
    flags.out(p)
    flags.model(p, default=["hfm-rb"])
    flags.vehicle(p)
    flags.add_spec(p, ActuatorSpec, ["kind", "bandwidth_rad_s"], kind="first-order")
    p.add_argument(
        "--controllers",
        type=flags.names,
        default=list(ParetoSettings.controllers),
        metavar="A,B",
        help=f"controllers of the front, of {', '.join(PARETO_CONTROLLERS)} (lqr: every state, noiseless; lqg: "
        "the Kalman filter on body_acc, wheel_acc, susp_defl; on the car its 11) (default: lqr,lqg)",
    )
    p.add_argument(
        "--hf-weights",
        type=flags.numbers("--hf-weights", None, "band weights rho_hf >= 0"),
        default=ParetoSettings.hf_weights,
        metavar="W,...",
        help="band weights rho_hf of the 50-500 Hz body acceleration (default: "
        + ",".join(f"{w:g}" for w in ParetoSettings.hf_weights)
        + ")",
    )
    flags.add_spec(p, RoadSpec)
    flags.add_spec(p, LoopSettings, ["control_rate_hz", "delay_s"])
    flags.add_spec(p, RunSpec, ["duration_s", "seed"], duration_s=30.0)


def _semiactive_study_flags(p) -> None:
    from .studies.switching import SwitchingSettings

    flags.figures(p)
    flags.out(p)
    flags.model(p, default=["hfm-rb"])
    flags.vehicle(p)
    s = SwitchingSettings
    p.add_argument("--laws", type=flags.names, default=list(s.laws), metavar="A,B", help="skyhook, groundhook, hybrid")
    p.add_argument(
        "--commands", type=flags.names, default=list(s.commands), metavar="A,B", help="on-off, stepped, continuous"
    )
    p.add_argument(
        "--valve-ms",
        type=flags.numbers("--valve-ms", None, "valve time constants in ms"),
        default=s.valve_ms,
        metavar="T,...",
        help="valve time constants [ms] (default: " + ",".join(f"{t:g}" for t in s.valve_ms) + ")",
    )
    flags.add_spec(p, RoadSpec)
    flags.add_spec(p, LoopSettings, ["control_rate_hz"])
    flags.add_spec(p, RunSpec, ["duration_s", "seed"], duration_s=60.0)


def _parameters_flags(p) -> None:
    actions = p.add_subparsers(dest="action", metavar="ACTION", required=True)
    show = actions.add_parser(
        "show", help="print a parameter set", description="Print a parameter set (table, TOML or JSON)."
    )
    show.add_argument(
        "name",
        type=flags.parameter_set_or_car,
        metavar="NAME|FILE",
        help="built-in set or car (c-class-car), or a parameter or car TOML file",
    )
    flags.output_format(show, ("table", "toml", "json"))
    fit = actions.add_parser(
        "fit-ring",
        help="fit HFM-FR's ring stiffnesses to measured tire modes",
        description="Fit the flexible ring's bending stiffness, pretension (without --pressure) and radial and "
        "tangential sidewall stiffness to the free-ring modal frequencies of a tire on a fixed rim (a hammer "
        "test), with the belt mass, radius and width of --base; shows the misfit per mode. --format toml writes "
        "a parameter file on --base with the fitted values.",
    )
    fit.add_argument(
        "--frequencies",
        required=True,
        type=flags.typed(flags.mode_frequencies),
        metavar="N:HZ,...",
        help="measured free-ring modes by circumferential order, e.g. 1:81,2:109,3:131,4:155 (n = 1: the ring's "
        "translation on the rim)",
    )
    fit.add_argument(
        "--base",
        default="c-class",
        metavar="NAME|FILE",
        help="the set whose ring mass, radius, belt width and tire stiffness the fit uses (default: c-class)",
    )
    fit.add_argument(
        "--pressure",
        type=flags.typed(lambda t: parse_quantity(t, "Pa", "--pressure")),
        default=None,
        metavar="PA",
        help="inflation pressure [Pa; or with a unit, e.g. 2.3bar]; without it the "
        "pretension is fitted too (then give 4 modes or more)",
    )
    fit.add_argument(
        "--frequency-uncertainty",
        type=flags.typed(lambda t: parse_quantity(t, "Hz", "--frequency-uncertainty")),
        default=0.5,
        metavar="HZ",
        help="standard deviation of each measured frequency [Hz] for the fitted values' 5-95 %% intervals "
        "(resampled; default: 0.5)",
    )
    flags.output_format(fit, ("table", "toml", "json"))
    fit.add_argument(
        "--out", metavar="FILE.toml", default=None, help="with --format toml: write the parameter file there"
    )
    fit.add_argument("--overwrite", action="store_true", help="replace --out if it exists")


def _explore_flags(p) -> None:
    p.add_argument(
        "--parameters",
        type=flags.parameter_set_or_car,
        default=None,
        metavar="NAME|FILE",
        help="the vehicle to start from: a built-in set (c-class), a car (c-class-car) or a parameter or car file "
        "(default: c-class on HFM-RB, or the case file's)",
    )
    p.add_argument("--case", metavar="FILE.toml", help="start from a case file (its model, controller, road, loop)")
    p.add_argument("--ntf", metavar="FILE", help="a noise transfer function (CSV): the sound at the ear and RNC")
    p.add_argument("--port", type=int, default=5006, help="the local port (default: 5006)")
    p.add_argument(
        "--host",
        default="127.0.0.1",
        help="the address to serve on (default: 127.0.0.1, this machine only; 0.0.0.0: the network, with a warning)",
    )
    p.add_argument("--no-browser", action="store_true", help="serve without opening a browser")
    flags.allow_code(p)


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
    "noise": (
        _noise_flags,
        "the sound at the ear in dB(A) and what road-noise cancellation can take away",
        "The mount force through a noise transfer function (--ntf, CSV [Pa/N]) to the driver's ear: pressure PSD, "
        "levels per 1/3-octave (IEC 61260-1) and per band, A-weighted (IEC 61672-1); the multiple coherence of the RNC "
        "references with the ear and the attainable attenuation -10 log10(1 - gamma^2). Writes report.html, "
        "noise.json, noise.csv, the 1/3-octaves and the spectra as CSV, and a figure.",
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
        "50-500 Hz body acceleration, evaluate each exactly on the digital loop that runs (the sampled-data "
        "analysis; --duration and --seed only for a nonlinear loop, which is simulated), and write the front "
        "(report.html, pareto.json, pareto.csv, figure).",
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
        "show a parameter set (the start of your own vehicle's file), or fit the tire ring to measured modes",
        "Print a built-in or file parameter set with its provenance (show), or fit HFM-FR's ring to measured "
        "modal frequencies (fit-ring). Their --format toml output, saved to a file, is a valid --parameters FILE.",
    ),
    "explore": (
        _explore_flags,
        "explore a car in the browser: move a value, see the 0-500 Hz answer at once (needs quartercar[app])",
        "Serve a local web page with the vehicle's values, the controller, the loop and the road as controls, and "
        "the band table, the PSD with its folded lines, the modes and (with --ntf) the sound at the ear as views, "
        "answered exactly for a linear loop; pin a reference, save the case, copy its command line.",
    ),
}


# -- the studies' settings from the flags --------------------------------------------------------------
def rate_settings(args, quick: bool = False):
    """The control-rate study's settings from the flags of ``control-rate`` or ``study``."""
    actuators = (args.actuator,) if getattr(args, "actuator", "both") != "both" else ("ideal", "first-order")
    base = _base_case(args, getattr(args, "model", ["hfm-rb"])[0])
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

    loop = flags.spec_from(args, LoopSettings) if hasattr(args, "loop_control_rate_hz") else LoopSettings()
    run = flags.spec_from(args, RunSpec)
    return flags.as_flags(
        lambda: Case(
            model,
            args.parameters,
            vehicle=getattr(args, "vehicle", "corner"),
            road=flags.spec_from(args, RoadSpec),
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
        mpc=flags.as_flags(lambda: MpcSpec(force_limit_n=args.controller_force_limit_n)),
        time_domain=not args.analytic_only,
    )
    return settings, None if args.analytic_only else rate_settings(args, args.quick)
