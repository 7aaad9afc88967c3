"""Scenarios: a model, a road, an actuator, a controller, the loop and the run, from TOML or a dict.

A scenario file::

    [model]
    name = "hfm-rb"              # lfm | hfm-rt | hfm-rb | hfm-rb-dual-path
    parameters = "c-class"       # a built-in set, a parameter TOML path, or a table
                                 # { base = "c-class", bushing_stiffness = 5e5 }
    [road]
    class = "C"                  # or gd_n0 = 2.56e-4 [m^3]
    speed_mps = 20.0
    method = "white-velocity"    # | "harmonic" | "event" | "profile"
    n_min = 0.011                # [cycles/m] low-frequency cut-off
    [actuator]
    kind = "first-order"         # or "ideal"
    bandwidth_rad_s = 300.0
    [controller]
    kind = "lqr"                 # passive | lqr | mpc | skyhook | groundhook | hybrid | python
    weights = [40, 100, 40, 16]
    design = "continuous"        # or "discrete" (lqr)
    # mpc: horizon = 20, force_limit_n = 1500, preview_s = 0, fallback = "lqr" | "hold"
    # skyhook/groundhook/hybrid: c_sky, c_ground, c_min, c_max [N s/m], levels, alpha (hybrid)
    # python: path = "my_controllers.py:make_pd", options = { gain = 1500.0 }
    [loop]
    control_rate_hz = 1000
    delay_s = 0.0
    plant_step_s = 1e-4
    [run]
    duration_s = 100
    transient_s = 2
    seed = 1

Every key is checked before anything runs; an error names the table, the key, the value
and what is allowed (with the nearest valid key name).
"""

from __future__ import annotations

import copy
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

from .actuators import ACTUATOR_KINDS, DEFAULT_BANDWIDTH_RAD_S, with_actuator
from .control.base import PassiveController, StateFeedbackController
from .control.lqr import LqrWeights, design_discrete_lqr, design_lqr
from .errors import InputError, check_finite_number, unknown_name_error
from .tomlfile import read_toml
from .models import MODEL_NAMES, build_model
from .parameters import ParameterSet, resolve_parameters
from .road import (DEFAULT_N_MIN, EVENT_KINDS, RoadInput, RoadRoughness, event_road, load_profile_csv,
                   synthesize_road)
from .simulation import (DEFAULT_OUTPUTS, ActuatorLimits, LoopSettings, SimulationResult, simulate_loop,
                         simulate_switched_loop)
from .statespace import Model

__all__ = ["Scenario", "load_scenario", "simulate", "prepare", "load_user_controller", "DEFAULTS", "CONTROLLER_KINDS"]

CONTROLLER_KINDS = ("passive", "lqr", "mpc", "skyhook", "groundhook", "hybrid", "python")
SEMI_ACTIVE = ("skyhook", "groundhook", "hybrid")
SEMI_ACTIVE_OUTPUTS = ["body_acc", "susp_defl", "tire_load", "damper_force", "damper_vel"]
ROAD_METHODS = ("white-velocity", "harmonic", "event", "profile")

#: Every table and key a scenario may have, with its default.
DEFAULTS: dict[str, dict[str, Any]] = {
    "model": {"name": "hfm-rb", "parameters": "c-class"},
    "road": {"class": "C", "gd_n0": None, "speed_mps": 20.0, "method": "white-velocity", "n_min": DEFAULT_N_MIN,
             "n_max": None, "event": "bump", "height_m": 0.05, "length_m": 0.5, "start_s": 0.5,
             "frequency_hz": 1.0, "end_frequency_hz": 100.0, "amplitude_m": 0.01, "profile": None},
    "actuator": {"kind": "ideal", "bandwidth_rad_s": DEFAULT_BANDWIDTH_RAD_S, "force_limit_n": None,
                 "rate_limit_n_per_s": None},
    "controller": {"kind": "passive", "weights": [40.0, 100.0, 40.0, 16.0], "design": "continuous",
                   "command_weight": 0.0, "include_actuator": False,
                   # mpc
                   "horizon": 20, "force_limit_n": 1500.0, "preview_s": 0.0, "fallback": "lqr",
                   # skyhook | groundhook | hybrid
                   "c_sky": 3000.0, "c_ground": 1500.0, "c_min": 300.0, "c_max": 4000.0, "levels": 16, "alpha": 0.5,
                   # python: "module:factory" or "file.py:factory", called with the options table
                   "path": None, "options": {}},
    "loop": {"control_rate_hz": 1000.0, "delay_s": 0.0, "plant_step_s": 1e-4},
    "run": {"duration_s": 100.0, "transient_s": 2.0, "seed": 1, "outputs": None},
}


def _merge(data: Mapping[str, Any], where: str) -> dict[str, dict[str, Any]]:
    """Defaults overlaid with ``data``; unknown tables or keys are errors."""
    if not isinstance(data, Mapping):
        raise InputError(f"{where}: a scenario is a table of tables, got {type(data).__name__}")
    merged = copy.deepcopy(DEFAULTS)
    for table, values in data.items():
        if table not in DEFAULTS:
            raise unknown_name_error("table", table, DEFAULTS, where)
        if not isinstance(values, Mapping):
            raise InputError(f"{where}: [{table}] must be a table, got {values!r}")
        for key, value in values.items():
            if key not in DEFAULTS[table]:
                raise unknown_name_error(f"key in [{table}]", key, DEFAULTS[table], where)
            merged[table][key] = value
    if "road" in data and "gd_n0" in data["road"] and "class" not in data["road"]:
        merged["road"]["class"] = None
    return merged


def _choice(value, allowed, table, key, where):
    if value not in allowed:
        raise unknown_name_error(f"value of [{table}] {key}", str(value), allowed, where)
    return value


def _number(value, table, key, where, positive=True, optional=False):
    if optional and value is None:
        return None
    return check_finite_number(value, f"[{table}] {key}", where=where, strictly_positive=positive,
                               minimum=None if positive else 0.0)


@dataclass(frozen=True)
class Scenario:
    """A validated scenario. Build with :func:`load_scenario`; run with :func:`simulate`.

    Attributes
    ----------
    data : dict
        The complete settings (defaults filled in), table -> key -> value.
    parameters : ParameterSet
    roughness : RoadRoughness or None
        For random roads.
    loop : LoopSettings
    limits : ActuatorLimits
    weights : LqrWeights
    source : str
        Where it came from (a path or "dict").
    """

    data: dict
    parameters: ParameterSet
    roughness: RoadRoughness | None
    loop: LoopSettings
    limits: ActuatorLimits
    weights: LqrWeights
    source: str = "dict"

    @property
    def duration_s(self) -> float:
        return float(self.data["run"]["duration_s"])

    @property
    def n_steps(self) -> int:
        return int(round(self.duration_s / self.loop.plant_step_s))

    def design_model(self) -> Model:
        """The model the controller is designed on (without actuator dynamics unless asked)."""
        model = build_model(self.data["model"]["name"], self.parameters)
        if self.data["controller"]["include_actuator"]:
            return self.plant(model)
        return model

    def plant(self, model: Model | None = None) -> Model:
        """The simulated plant: the model with its actuator."""
        model = model or build_model(self.data["model"]["name"], self.parameters)
        act = self.data["actuator"]
        return with_actuator(model, act["kind"], act["bandwidth_rad_s"])

    def controller(self):
        """A fresh controller object for this scenario."""
        ctl = self.data["controller"]
        kind = ctl["kind"]
        if kind == "passive":
            return PassiveController()
        if kind == "lqr":
            model = self.design_model()
            if ctl["design"] == "discrete":
                design = design_discrete_lqr(model, self.loop.control_period_s, self.weights)
            else:
                design = design_lqr(model, self.weights)
            return StateFeedbackController(design.feedback, name=f"lqr-{ctl['design']}")
        if kind == "mpc":
            from .control.mpc import MpcController

            return MpcController(self.weights, ctl["horizon"], ctl["force_limit_n"], ctl["preview_s"], ctl["fallback"])
        if kind in SEMI_ACTIVE:
            from .control.semiactive import SemiActiveDamperController

            return SemiActiveDamperController(kind, ctl["c_sky"], ctl["c_ground"], ctl["c_min"], ctl["c_max"],
                                              ctl["levels"], ctl["alpha"])
        return load_user_controller(ctl["path"], ctl["options"], self.source)

    @property
    def outputs(self) -> list[str]:
        """Recorded outputs (given, or the defaults for the controller kind filled in by :func:`load_scenario`)."""
        return list(self.data["run"]["outputs"])

    def road(self) -> RoadInput:
        """The road velocity record (seeded: the same every call)."""
        r, h, n = self.data["road"], self.loop.plant_step_s, self.n_steps
        seed = int(self.data["run"]["seed"])
        if r["method"] in ("white-velocity", "harmonic"):
            options = {"n_max": r["n_max"]} if r["method"] == "harmonic" else {}
            return synthesize_road(r["method"], self.roughness, n, h, seed, **options)
        if r["method"] == "event":
            return event_road(r["event"], n, h, r["speed_mps"], height_m=r["height_m"], length_m=r["length_m"],
                              start_s=r["start_s"], frequency_hz=r["frequency_hz"],
                              end_frequency_hz=r["end_frequency_hz"], amplitude_m=r["amplitude_m"])
        return load_profile_csv(r["profile"], n, h, r["speed_mps"])

    def to_dict(self) -> dict:
        """The complete settings, with the parameter set written out (repeatable)."""
        data = copy.deepcopy(self.data)
        data["model"]["parameters"] = self.parameters.to_dict()
        return data


def load_scenario(source: str | Path | Mapping[str, Any]) -> Scenario:
    """Validate a scenario from a TOML file or a dict (see the module docstring for the keys).

    Raises
    ------
    InputError
        Naming the file, table, key and value, and what is allowed.
    """
    if isinstance(source, Mapping):
        where, data = "scenario", source
    else:
        path = Path(source)
        where = str(path)
        data = read_toml(path, "scenario file")
    d = _merge(data, where)
    _choice(d["model"]["name"], MODEL_NAMES, "model", "name", where)
    parameters = d["model"]["parameters"]
    if isinstance(parameters, str) and not Path(parameters).is_absolute() and not isinstance(source, Mapping):
        candidate = Path(source).parent / parameters
        if candidate.suffix == ".toml" and candidate.exists():
            parameters = str(candidate)
    parameters = resolve_parameters(parameters, f"{where} [model] parameters")

    road = d["road"]
    _choice(road["method"], ROAD_METHODS, "road", "method", where)
    speed = _number(road["speed_mps"], "road", "speed_mps", where)
    roughness = None
    if road["method"] in ("white-velocity", "harmonic"):
        if road["class"] is not None and road["gd_n0"] is not None:
            raise InputError(f"{where}: [road] has both class and gd_n0; give one")
        gd = _number(road["gd_n0"], "road", "gd_n0", where, optional=True)
        n_min = _number(road["n_min"], "road", "n_min", where, positive=False)
        roughness = RoadRoughness.from_settings(road["class"], gd, speed, n_min)
        _number(road["n_max"], "road", "n_max", where, optional=True)
    elif road["method"] == "event":
        _choice(road["event"], EVENT_KINDS, "road", "event", where)
    elif road["profile"] is None:
        raise InputError(f"{where}: [road] method = \"profile\" needs profile = \"path/to/profile.csv\"")
    elif not isinstance(source, Mapping) and not Path(road["profile"]).is_absolute():
        road["profile"] = str(Path(source).parent / road["profile"])

    act = d["actuator"]
    _choice(act["kind"], ACTUATOR_KINDS, "actuator", "kind", where)
    _number(act["bandwidth_rad_s"], "actuator", "bandwidth_rad_s", where)
    limits = ActuatorLimits(_number(act["force_limit_n"], "actuator", "force_limit_n", where, optional=True),
                            _number(act["rate_limit_n_per_s"], "actuator", "rate_limit_n_per_s", where, optional=True))

    ctl = d["controller"]
    _choice(ctl["kind"], CONTROLLER_KINDS, "controller", "kind", where)
    _choice(ctl["design"], ("continuous", "discrete"), "controller", "design", where)
    weights_value = ctl["weights"]
    if not isinstance(weights_value, list) or len(weights_value) != 4:
        raise InputError(f"{where}: [controller] weights needs a list of 4 values (rho1..rho4), got {weights_value!r}")
    weights = LqrWeights(*[_number(w, "controller", "weights", where, positive=False) for w in weights_value],
                         command_weight=_number(ctl["command_weight"], "controller", "command_weight", where,
                                                positive=False))
    if not isinstance(ctl["include_actuator"], bool):
        raise InputError(f"{where}: [controller] include_actuator must be true or false")
    _validate_controller_options(ctl, act, where)
    lp = d["loop"]
    try:
        loop = LoopSettings(_number(lp["control_rate_hz"], "loop", "control_rate_hz", where),
                            _number(lp["delay_s"], "loop", "delay_s", where, positive=False),
                            _number(lp["plant_step_s"], "loop", "plant_step_s", where))
    except InputError as exc:
        raise InputError(f"{where}: [loop] {exc}") from None

    run = d["run"]
    duration = _number(run["duration_s"], "run", "duration_s", where)
    transient = _number(run["transient_s"], "run", "transient_s", where, positive=False)
    if transient >= duration:
        raise InputError(f"{where}: [run] transient_s = {transient:g} must be shorter than duration_s = {duration:g}")
    if isinstance(run["seed"], bool) or not isinstance(run["seed"], int) or run["seed"] < 0:
        raise InputError(f"{where}: [run] seed must be a non-negative integer, got {run['seed']!r}")
    outputs = run["outputs"]
    model_outputs = build_model(d["model"]["name"], parameters).output_names
    if outputs is None:
        outputs = run["outputs"] = list(SEMI_ACTIVE_OUTPUTS if ctl["kind"] in SEMI_ACTIVE else DEFAULT_OUTPUTS)
    if not isinstance(outputs, list) or not outputs:
        raise InputError(f"{where}: [run] outputs must be a non-empty list of output names")
    for name in outputs:
        if name not in model_outputs:
            raise unknown_name_error("output in [run] outputs", str(name), model_outputs, where)
    if round(duration / loop.plant_step_s) < 2:
        raise InputError(f"{where}: [run] duration_s = {duration:g} is shorter than two plant steps")
    return Scenario(d, parameters, roughness, loop, limits, weights, where)


def simulate(scenario: Scenario | str | Path | Mapping[str, Any], progress: bool | None = False,
             prepared: tuple | None = None) -> SimulationResult:
    """Run a scenario (a :class:`Scenario`, a TOML path or a dict) and return its signals.

    ``prepared``: a ``(plant, controller)`` pair from :func:`prepare` to reuse (sweeps run many
    cases that differ only in road or seed).

    Examples
    --------
    >>> result = simulate({"model": {"name": "lfm"}, "run": {"duration_s": 4.0, "transient_s": 1.0}})
    >>> result.sample_rate_hz, result.n_samples
    (10000.0, 40000)
    """
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    plant, controller = prepared or prepare(scenario)
    common = dict(outputs=scenario.outputs, transient_s=float(scenario.data["run"]["transient_s"]),
                  progress=progress, settings=scenario.to_dict())
    if scenario.data["controller"]["kind"] in SEMI_ACTIVE:
        return simulate_switched_loop(plant, controller, scenario.road(), scenario.loop, **common)
    return simulate_loop(plant, controller, scenario.road(), scenario.loop, limits=scenario.limits, **common)


def prepare(scenario: Scenario) -> tuple:
    """The plant (a list of plants for a semi-active damper) and a fresh controller of a scenario."""
    controller = scenario.controller()
    if scenario.data["controller"]["kind"] in SEMI_ACTIVE:
        return controller.plants(scenario.data["model"]["name"], scenario.parameters), controller
    return scenario.plant(), controller


def _validate_controller_options(ctl: dict, act: dict, where: str) -> None:
    kind = ctl["kind"]
    if kind == "mpc":
        if isinstance(ctl["horizon"], bool) or not isinstance(ctl["horizon"], int) or ctl["horizon"] < 1:
            raise InputError(f"{where}: [controller] horizon must be a whole number >= 1, got {ctl['horizon']!r}")
        _number(ctl["force_limit_n"], "controller", "force_limit_n", where)
        _number(ctl["preview_s"], "controller", "preview_s", where, positive=False)
        _choice(ctl["fallback"], ("lqr", "hold"), "controller", "fallback", where)
    if kind in SEMI_ACTIVE:
        for key in ("c_sky", "c_ground", "c_min", "c_max", "alpha"):
            _number(ctl[key], "controller", key, where, positive=False)
        if ctl["c_max"] < ctl["c_min"]:
            raise InputError(f"{where}: [controller] c_max = {ctl['c_max']:g} must be >= c_min = {ctl['c_min']:g}")
        if isinstance(ctl["levels"], bool) or not isinstance(ctl["levels"], int) or ctl["levels"] < 1:
            raise InputError(f"{where}: [controller] levels must be a whole number >= 1, got {ctl['levels']!r}")
        if act["kind"] != "ideal":
            raise InputError(f"{where}: a semi-active damper ({kind}) has no force actuator; "
                             "remove [actuator] or set kind = \"ideal\"")
    if kind == "python":
        if not isinstance(ctl["path"], str) or ":" not in ctl["path"]:
            raise InputError(f"{where}: [controller] kind = \"python\" needs path = \"module:factory\" "
                             f"(or \"file.py:factory\"), got {ctl['path']!r}")
        if not isinstance(ctl["options"], Mapping):
            raise InputError(f"{where}: [controller] options must be a table of keyword arguments")


def load_user_controller(path: str, options: Mapping[str, Any] | None = None, source: str = "dict"):
    """Import ``module:factory`` (or ``file.py:factory``) and call ``factory(**options)``.

    A relative file is looked up next to the scenario file. The result must have ``reset`` and
    ``command`` (see :mod:`quartercar.control.base`).
    """
    import importlib
    import importlib.util

    module_name, _, factory_name = str(path).partition(":")
    base = Path(source).parent if source not in ("dict", "scenario") else Path.cwd()
    try:
        if module_name.endswith(".py"):
            file = Path(module_name) if Path(module_name).is_absolute() else base / module_name
            if not file.is_file():
                raise InputError(f"controller file '{file}' does not exist")
            spec = importlib.util.spec_from_file_location(file.stem, file)
            module = importlib.util.module_from_spec(spec)
            spec.loader.exec_module(module)
        else:
            sys.path.insert(0, str(base))
            try:
                module = importlib.import_module(module_name)
            finally:
                sys.path.remove(str(base))
    except ImportError as exc:
        raise InputError(f"cannot import controller module '{module_name}': {exc}") from None
    factory = getattr(module, factory_name, None)
    if not callable(factory):
        names = [n for n in dir(module) if callable(getattr(module, n)) and not n.startswith("_")]
        raise unknown_name_error(f"factory in '{module_name}'", factory_name, names)
    try:
        controller = factory(**dict(options or {}))
    except TypeError as exc:
        raise InputError(f"{path}: the factory does not accept the options {dict(options or {})}: {exc}") from None
    for method in ("reset", "command"):
        if not callable(getattr(controller, method, None)):
            raise InputError(f"{path} returned {controller!r}, which has no {method}() method")
    return controller
