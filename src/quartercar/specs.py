"""The typed settings of one run: road, actuator, controller, loop and run (``docs/model.md``).

Each table of a case file (``[road]``, ``[actuator]``, ``[controller]``, ``[loop]``, ``[run]``)
is one frozen dataclass here. Its fields are the table's keys, its defaults the one source of
every default (the CLI's defaults and help text are read from them), and each field's metadata
gives its unit and meaning. Values are checked when a spec is made; an error names the table,
the key, the value and what is allowed.

This module imports no numpy or scipy, so that the command line starts fast.
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, ClassVar, TypeVar

from .errors import InputError, ParameterWarning, check_finite_number, unknown_name_error
from .units import Quantity, has_units, parse_quantity

__all__ = [
    "Spec",
    "option",
    "RoadSpec",
    "ActuatorSpec",
    "LoopSettings",
    "RunSpec",
    "LqrWeights",
    "ControllerSpec",
    "LqgSpec",
    "SENSORS",
    "HF_BAND_HZ",
    "AsBuiltSpec",
    "PassiveSpec",
    "WeightedSpec",
    "LqrSpec",
    "MpcSpec",
    "DamperSpec",
    "SemiActiveSpec",
    "PythonSpec",
    "DEFAULT_N_MIN",
    "DEFAULT_BANDWIDTH_RAD_S",
    "DEFAULT_FORCE_LIMIT_N",
    "DEFAULT_WEIGHTS",
    "ROAD_METHODS",
    "EVENT_KINDS",
    "ACTUATOR_KINDS",
    "ROAD_CLASSES",
    "MODEL_NAMES",
    "model_name",
]

#: Default lowest spatial frequency of the road [cycles/m] (longest wavelength ~91 m), the
#: cut-off of the usual filtered-white-noise road model.
DEFAULT_N_MIN = 0.011
#: Default first-order actuator bandwidth [rad/s] (about 10 ms response, 47 Hz).
DEFAULT_BANDWIDTH_RAD_S = 300.0
#: Default MPC force bound [N].
DEFAULT_FORCE_LIMIT_N = 1500.0

#: Names of the reference models (``docs/model.md``, "Topologies"); case-insensitive on input.
MODEL_NAMES = ("lfm", "hfm-rt", "hfm-rb", "hfm-rb-dual-path")
ROAD_CLASSES = tuple("ABCDEFGH")
#: Above this speed [m/s] (144 km/h) a speed given as a bare number gives a ParameterWarning (a value in km/h?);
#: a speed written with its unit (``"50 m/s"``) is taken as meant.
MAX_PLAUSIBLE_SPEED_MPS = 40.0
ROAD_METHODS = ("white-velocity", "harmonic", "event", "profile")
EVENT_KINDS = ("bump", "pothole", "step", "sine", "swept-sine")
ACTUATOR_KINDS = ("ideal", "first-order")
_REL = 1e-9  # tolerance for "a whole multiple of the plant step"
_S = TypeVar("_S", bound="Spec")


def model_name(name: object, where: str = "") -> str:
    """A reference model name, case-insensitive (``HFM-RB`` is ``hfm-rb``); unknown names suggest the nearest."""
    text = str(name).strip().lower().replace("_", "-")
    if text not in MODEL_NAMES:
        raise unknown_name_error("model", str(name), MODEL_NAMES, where)
    return text


def option(
    default: Any = None,
    unit: str = "",
    help: str = "",
    *,
    flag: str | None = None,
    key: str | None = None,
    factory: Any = None,
) -> Any:
    """A spec field with its unit, meaning, optional CLI flag and TOML key (when it differs from the name)."""
    metadata = {"unit": unit, "help": help, "flag": flag, "key": key}
    if factory is not None:
        return field(default_factory=factory, metadata=metadata)
    return field(default=default, metadata=metadata)


def _default(f: dataclasses.Field) -> Any:
    factory: Any = f.default_factory
    return f.default if f.default is not dataclasses.MISSING else factory()


def _is_int(value: object) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _is_number(value: object) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


@dataclass(frozen=True)
class Spec:
    """Base of the spec tables: construction from a TOML table and back, and checked values."""

    TABLE: ClassVar[str] = ""

    # -- checks used by __post_init__ -------------------------------------------------------------
    def _where(self, name: str) -> str:
        return f"[{self.TABLE}] {self.key_of(name)}"

    def _number(self, name: str, *, positive: bool = True, optional: bool = False) -> None:
        value = getattr(self, name)
        if optional and value is None:
            return
        check_finite_number(value, self._where(name), strictly_positive=positive, minimum=None if positive else 0.0)

    def _whole(self, name: str, minimum: int = 1) -> None:
        value = getattr(self, name)
        if not _is_int(value) or value < minimum:
            raise InputError(f"{self._where(name)} must be a whole number >= {minimum}, got {value!r}")

    def _choice(self, name: str, allowed) -> None:
        value = getattr(self, name)
        if value not in allowed:
            raise unknown_name_error(f"value of {self._where(name)}", str(value), allowed)

    # -- tables -------------------------------------------------------------------------------------
    @classmethod
    def key_of(cls, name: str) -> str:
        """The TOML key of a field (``road_class`` is ``class``)."""
        for f in dataclasses.fields(cls):
            if f.name == name:
                return f.metadata.get("key") or f.name
        return name

    @classmethod
    def keys(cls) -> dict[str, str]:
        """TOML key -> field name."""
        return {(f.metadata.get("key") or f.name): f.name for f in dataclasses.fields(cls)}

    @classmethod
    def from_table(cls: type[_S], table: Mapping[str, Any], where: str = "") -> _S:
        """The spec of a parsed TOML table; unknown keys are errors naming the nearest one."""
        place = f"{where}: " if where else ""
        if not isinstance(table, Mapping):
            raise InputError(f"{place}[{cls.TABLE}] must be a table, got {table!r}")
        keys = cls.keys()
        for key in table:
            if key not in keys:
                raise unknown_name_error(f"key in [{cls.TABLE}]", key, keys, where)
        try:
            values = {keys[k]: cls._typed(keys[k], tuple(v) if isinstance(v, list) else v) for k, v in table.items()}
            return cls(**values)
        except InputError as exc:
            text = str(exc)
            raise InputError(f"{place}{text if f'[{cls.TABLE}]' in text else f'[{cls.TABLE}] {text}'}") from None

    def to_table(self) -> dict[str, Any]:
        """The TOML table (``None`` values left out: TOML has no null; tuples as lists)."""
        out = {}
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if value is None:
                continue
            out[f.metadata.get("key") or f.name] = list(value) if isinstance(value, tuple) else value
        return out

    def replace(self: _S, **changes: Any) -> _S:
        """A checked copy with ``changes`` (field names; a value may be text with a unit, ``"50 km/h"``)."""
        names = {f.name for f in dataclasses.fields(self)}
        for name in changes:
            if name not in names:
                raise unknown_name_error(f"key in [{self.TABLE}]", name, sorted(names))
        return dataclasses.replace(self, **{k: self._typed(k, v) for k, v in changes.items()})

    @classmethod
    def unit_of(cls, name: str) -> str:
        """The SI unit of a field (``""`` when it has none)."""
        return next((f.metadata.get("unit", "") for f in dataclasses.fields(cls) if f.name == name), "")

    @classmethod
    def _typed(cls, name: str, value: Any) -> Any:
        """A value as typed: text with a unit (``"50 km/h"``) in a field with a unit becomes the SI number."""
        unit = cls.unit_of(name)
        if isinstance(value, str) and has_units(unit):
            return parse_quantity(value, unit, f"[{cls.TABLE}] {cls.key_of(name)}")
        return value

    @classmethod
    def flag_names(cls) -> dict[str, str]:
        """``"[table] key"`` -> its command-line flag, for every field that has one."""
        return {
            f"[{cls.TABLE}] {cls.key_of(f.name)}": f.metadata["flag"]
            for f in dataclasses.fields(cls)
            if f.metadata.get("flag")
        }

    @classmethod
    def describe(cls) -> list[dict[str, Any]]:
        """Key, default, unit and meaning of every field (for reference docs and CLI help)."""
        rows = []
        for f in dataclasses.fields(cls):
            default = _default(f)
            rows.append(
                {
                    "key": f.metadata.get("key") or f.name,
                    "name": f.name,
                    "default": default,
                    "unit": f.metadata.get("unit", ""),
                    "meaning": f.metadata.get("help", ""),
                    "flag": f.metadata.get("flag"),
                }
            )
        return rows

    @classmethod
    def default_of(cls, name: str) -> Any:
        for f in dataclasses.fields(cls):
            if f.name == name:
                return _default(f)
        raise KeyError(name)


# -- road ---------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class RoadSpec(Spec):
    """The road: an ISO 8608 random road (white velocity or harmonic synthesis), an event or a profile."""

    TABLE: ClassVar[str] = "road"

    road_class: str | None = option(
        "C", "", "ISO 8608 road class A-H (geometric-mean level)", key="class", flag="--road-class"
    )
    gd_n0: float | None = option(
        None, "m^3", "road displacement PSD G_d(n0) at n0 = 0.1 cycles/m (instead of class)", flag="--gd-n0"
    )
    speed_mps: float = option(20.0, "m/s", "vehicle speed", flag="--speed")
    method: str = option("white-velocity", "", "white-velocity | harmonic | event | profile")
    n_min: float = option(
        DEFAULT_N_MIN,
        "cycles/m",
        "road low-frequency cut-off, a first-order high-pass on the road velocity; 0 for white velocity",
        flag="--n-min",
    )
    n_max: float | None = option(
        None, "cycles/m", "highest spatial frequency of the harmonic synthesis (default 1.1 x 500 Hz / v)"
    )
    event: str = option("bump", "", "event kind: bump | pothole | step | sine | swept-sine")
    height_m: float = option(0.05, "m", "bump height / pothole depth / step height")
    length_m: float = option(0.5, "m", "bump or pothole length")
    start_s: float = option(0.5, "s", "time the event starts")
    frequency_hz: float = option(1.0, "Hz", "sine frequency (start of the swept sine)")
    end_frequency_hz: float = option(100.0, "Hz", "end frequency of the swept sine")
    amplitude_m: float = option(0.01, "m", "sine amplitude")
    profile: str | None = option(None, "", "measured profile CSV (distance_m, elevation_m), relative to the case file")

    def __post_init__(self) -> None:
        self._choice("method", ROAD_METHODS)
        self._number("speed_mps")
        if self.speed_mps > MAX_PLAUSIBLE_SPEED_MPS and not isinstance(self.speed_mps, Quantity):
            v = float(self.speed_mps)
            warnings.warn(
                f"[road] speed_mps = {v:g} is taken in m/s: {v:g} m/s = {v * 3.6:g} km/h; if you meant {v:g} km/h, "
                f"write it with its unit, '{v:g}km/h' (= {v / 3.6:.4g} m/s); a speed written with a unit "
                f"('{v:g}m/s') does not warn",
                ParameterWarning,
                stacklevel=3,
            )
        if self.method in ("white-velocity", "harmonic"):
            if self.road_class is not None and self.gd_n0 is not None:
                raise InputError("[road] has both class and gd_n0; give one")
            if self.road_class is None and self.gd_n0 is None:
                raise InputError("[road] needs class (A-H) or gd_n0 [m^3]")
            if self.road_class is not None and str(self.road_class).upper() not in ROAD_CLASSES:
                raise unknown_name_error("ISO 8608 road class", str(self.road_class), ROAD_CLASSES, "[road] class")
            self._number("gd_n0", optional=True)
            self._number("n_min", positive=False)
            self._number("n_max", optional=True)
        elif self.method == "event":
            self._choice("event", EVENT_KINDS)
        elif self.profile is None:
            raise InputError('[road] method = "profile" needs profile = "path/to/profile.csv"')
        if self.profile is not None and not isinstance(self.profile, str):
            raise InputError(f"[road] profile must be the path of a CSV file, got {self.profile!r}")

    @classmethod
    def from_table(cls: type[_S], table: Mapping[str, Any], where: str = "") -> _S:
        if isinstance(table, Mapping) and "gd_n0" in table and "class" not in table:
            table = {**table, "class": None}  # a level given as G_d(n0) replaces the default class
        return Spec.from_table.__func__(cls, table, where)  # type: ignore[attr-defined]

    @property
    def is_random(self) -> bool:
        return self.method in ("white-velocity", "harmonic")

    def roughness(self):
        """The :class:`~quartercar.road.RoadRoughness` of a random road (None for events and profiles)."""
        if not self.is_random:
            return None
        from .road import RoadRoughness

        return RoadRoughness.from_settings(self.road_class, self.gd_n0, self.speed_mps, self.n_min)


# -- actuator ---------------------------------------------------------------------------------------
@dataclass(frozen=True)
class ActuatorSpec(Spec):
    """The force actuator between the strut's nodes."""

    TABLE: ClassVar[str] = "actuator"

    kind: str = option(
        "ideal", "", "ideal actuator (force = command) or first-order lag w_a/(s+w_a)", flag="--actuator"
    )
    bandwidth_rad_s: float = option(
        DEFAULT_BANDWIDTH_RAD_S, "rad/s", "first-order actuator bandwidth w_a", flag="--actuator-bandwidth"
    )
    force_limit_n: float | None = option(None, "N", "saturation |u| <= F_max of every command")
    rate_limit_n_per_s: float | None = option(None, "N/s", "rate limit of the command")

    def __post_init__(self) -> None:
        self._choice("kind", ACTUATOR_KINDS)
        self._number("bandwidth_rad_s")
        self._number("force_limit_n", optional=True)
        self._number("rate_limit_n_per_s", optional=True)

    def limits(self):
        """The :class:`~quartercar.simulation.ActuatorLimits` applied at each control update."""
        from .simulation import ActuatorLimits

        return ActuatorLimits(self.force_limit_n, self.rate_limit_n_per_s)


# -- loop -------------------------------------------------------------------------------------------------
#: The smallest plant step quartercar chooses to fit a control period and a delay [s].
MIN_PLANT_STEP_S = 1e-6


def _is_whole(ratio: float) -> bool:
    return abs(ratio - round(ratio)) <= _REL * max(1.0, ratio)


def fitting_plant_step(period_s: float, delay_s: float, largest_step_s: float) -> float:
    """The largest plant step ``h <= largest_step_s`` [s] of which ``period_s`` and ``delay_s`` are whole multiples.

    ``h = period_s / N`` for the smallest ``N >= period_s / largest_step_s`` that makes ``delay_s / h`` whole;
    ``largest_step_s`` itself when it fits.

    Raises
    ------
    InputError
        When the period is shorter than ``largest_step_s`` (a control rate above the plant rate), or no step
        of at least :data:`MIN_PLANT_STEP_S` fits both.
    """
    if _is_whole(period_s / largest_step_s) and _is_whole(delay_s / largest_step_s):
        return largest_step_s
    first = math.ceil(period_s / largest_step_s * (1 - _REL))
    for n in range(max(first, 1), int(period_s / MIN_PLANT_STEP_S * (1 + _REL)) + 1):
        if _is_whole(delay_s * n / period_s):
            return period_s / n
    raise InputError(
        f"the control period {period_s:.6g} s and the delay {delay_s:.6g} s have no common plant step of at least "
        f"{MIN_PLANT_STEP_S * 1e6:g} microsecond (the largest step that divides both would be shorter); "
        "round the delay or the control rate"
    )


@dataclass(frozen=True)
class LoopSettings(Spec):
    """Timing of the sampled-data loop (``docs/model.md``, "The sampled-data engine").

    Parameters
    ----------
    control_rate_hz : float
        Controller rate ``f_c`` [Hz], at most the plant rate ``1 / plant_step_s``.
    delay_s : float
        Delay ``tau`` [s] from sampling to applying a command.
    plant_step_s : float
        Largest plant step ``h`` [s]. The loop steps the plant at the largest step not above it of which the
        control period and the delay are whole multiples (:func:`fitting_plant_step`): 1 kHz keeps 0.1 ms,
        3 kHz steps at 1/12000 s; :attr:`step_note` says so.

    Examples
    --------
    >>> LoopSettings(1000.0).steps_per_period
    10
    >>> loop = LoopSettings(3000.0)
    >>> loop.steps_per_period, round(loop.plant_step_s * 1e6, 3)
    (4, 83.333)
    >>> LoopSettings(20000.0)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    quartercar.errors.InputError: [loop] control_rate_hz = 20000 Hz is above the plant rate 10000 Hz ...
    """

    TABLE: ClassVar[str] = "loop"

    control_rate_hz: float = option(
        1000.0, "Hz", "controller rate f_c, at most the plant rate 1/h", flag="--control-rate"
    )
    delay_s: float = option(0.0, "s", "delay tau from sampling to applying a command", flag="--delay")
    plant_step_s: float = option(
        1e-4,
        "s",
        "largest plant step h (exact zero-order-hold discretisation); the step used is the largest not above it "
        "that divides the control period and the delay",
    )

    def __post_init__(self) -> None:
        self._number("control_rate_hz")
        self._number("delay_s", positive=False)
        self._number("plant_step_s")
        requested = float(self.__dict__.get("_requested_step_s", self.plant_step_s))
        if self.control_rate_hz * requested > 1.0 + _REL:
            raise InputError(
                f"{self._where('control_rate_hz')} = {self.control_rate_hz:g} Hz is above the plant rate "
                f"{1 / requested:g} Hz (plant step {requested:g} s): a controller cannot sample faster than the plant "
                f"is stepped; the highest control rate is {1 / requested:g} Hz"
            )
        step = fitting_plant_step(1.0 / self.control_rate_hz, float(self.delay_s), requested)
        object.__setattr__(self, "_requested_step_s", requested)
        object.__setattr__(self, "plant_step_s", step)

    def replace(self, **changes: Any) -> LoopSettings:
        """A checked copy; the plant step is chosen again from the largest one asked for, not the one chosen."""
        changes.setdefault("plant_step_s", self.__dict__["_requested_step_s"])
        return super().replace(**changes)

    @property
    def steps_per_period(self) -> int:
        """``N = 1 / (f_c h)``."""
        return int(round(1.0 / (self.control_rate_hz * self.plant_step_s)))

    @property
    def delay_steps(self) -> int:
        """``D = tau / h``."""
        return int(round(self.delay_s / self.plant_step_s))

    @property
    def control_period_s(self) -> float:
        return self.steps_per_period * self.plant_step_s

    @property
    def step_note(self) -> str:
        """A sentence when the plant step is not the one asked for (else ``""``)."""
        requested = self.__dict__["_requested_step_s"]
        if abs(self.plant_step_s - requested) <= _REL * requested:
            return ""
        return (
            f"plant step {self.plant_step_s * 1e3:.6g} ms ({1 / self.plant_step_s:.6g} Hz), the largest not above "
            f"{requested * 1e3:g} ms of which the control period {self.control_period_s * 1e3:.6g} ms and the delay "
            f"{self.delay_s * 1e3:.6g} ms are whole multiples"
        )


# -- run --------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class RunSpec(Spec):
    """Length, start-up and seed of a simulation, and what it records."""

    TABLE: ClassVar[str] = "run"

    duration_s: float = option(100.0, "s", "simulated time", flag="--duration")
    transient_s: float = option(2.0, "s", "start-up time discarded before metrics", flag="--transient")
    seed: int = option(1, "", "road seed (same seed, same road, bit for bit)", flag="--seed")
    outputs: tuple | None = option(
        None,
        "",
        "outputs recorded at the plant rate (default: body_acc, susp_defl, tire_load, force and wheel_acc; "
        "the damper's force and velocity instead of force for semi-active kinds)",
    )

    def __post_init__(self) -> None:
        self._number("duration_s")
        self._number("transient_s", positive=False)
        if self.transient_s >= self.duration_s:
            raise InputError(
                f"[run] transient_s = {self.transient_s:g} must be shorter than duration_s = {self.duration_s:g}"
            )
        if not _is_int(self.seed) or self.seed < 0:
            raise InputError(f"[run] seed must be a non-negative integer, got {self.seed!r}")
        if self.outputs is not None and (
            not isinstance(self.outputs, tuple) or not self.outputs or not all(isinstance(o, str) for o in self.outputs)
        ):
            raise InputError(f"[run] outputs must be a non-empty list of output names, got {self.outputs!r}")


# -- controllers ------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class LqrWeights:
    """Weights of the unified objective (body acceleration has weight 1).

    Attributes
    ----------
    susp_defl, tire_defl, body_vel, hub_vel : float
        ``rho_1 .. rho_4`` [(m/s^2)^2 per output unit^2]; defaults ``(40, 100, 40, 16)``.
    command_weight : float
        Extra penalty on ``u^2`` [(m/s^2)^2 / N^2]; 0 by default, needed only when
        ``u`` does not reach the body acceleration directly (a design model with actuator state).
    """

    susp_defl: float = 40.0
    tire_defl: float = 100.0
    body_vel: float = 40.0
    hub_vel: float = 16.0
    command_weight: float = 0.0

    def __post_init__(self) -> None:
        for name in ("susp_defl", "tire_defl", "body_vel", "hub_vel", "command_weight"):
            check_finite_number(getattr(self, name), f"LQR weight {name}", minimum=0.0)

    @classmethod
    def from_sequence(cls, rho, command_weight: float = 0.0) -> LqrWeights:
        """From ``(rho_1, rho_2, rho_3, rho_4)``."""
        rho = list(rho)
        if len(rho) != 4:
            raise InputError(
                f"LQR weights need 4 values (rho1..rho4 for susp_defl, tire_defl, body_vel, "
                f"hub_vel), got {len(rho)}: {rho}"
            )
        return cls(float(rho[0]), float(rho[1]), float(rho[2]), float(rho[3]), command_weight)

    def output_weights(self) -> dict[str, float]:
        return {
            "body_acc": 1.0,
            "susp_defl": self.susp_defl,
            "tire_defl": self.tire_defl,
            "body_vel": self.body_vel,
            "hub_vel": self.hub_vel,
        }

    def as_tuple(self) -> tuple[float, float, float, float]:
        return (self.susp_defl, self.tire_defl, self.body_vel, self.hub_vel)


DEFAULT_WEIGHTS = LqrWeights()


@dataclass(frozen=True)
class ControllerSpec(Spec):
    """A controller kind without options (``passive``, or a registered kind that needs none)."""

    TABLE: ClassVar[str] = "controller"

    kind: str = option("passive", "", "controller kind (see quartercar.control.registry)", flag="--controller")


@dataclass(frozen=True)
class WeightedSpec(ControllerSpec):
    """A controller with the stage cost of the unified objective."""

    weights: tuple = option(
        DEFAULT_WEIGHTS.as_tuple(),
        "-",
        "rho1..rho4 on susp_defl, tire_defl, body_vel, hub_vel (body_acc has weight 1)",
        flag="--weights",
    )
    command_weight: float = option(0.0, "(m/s^2)^2/N^2", "extra penalty on u^2")

    def __post_init__(self) -> None:
        if not isinstance(self.weights, tuple) or len(self.weights) != 4:
            raise InputError(f"[controller] weights needs a list of 4 values (rho1..rho4), got {self.weights!r}")
        for value in self.weights:
            check_finite_number(value, "[controller] weights", minimum=0.0)
        self._number("command_weight", positive=False)
        object.__setattr__(self, "weights", tuple(float(w) for w in self.weights))

    def lqr_weights(self) -> LqrWeights:
        return LqrWeights.from_sequence(self.weights, float(self.command_weight))


@dataclass(frozen=True)
class LqrSpec(WeightedSpec):
    """LQR of the unified objective (``docs/model.md``, "LQR")."""

    kind: str = "lqr"
    design: str = option("continuous", "", "continuous (emulated by the sampled loop) | discrete (dlqr at f_c)")
    include_actuator: bool = option(False, "", "design on the model with its actuator state")

    def __post_init__(self) -> None:
        super().__post_init__()
        self._choice("design", ("continuous", "discrete"))
        if not isinstance(self.include_actuator, bool):
            raise InputError("[controller] include_actuator must be true or false")


@dataclass(frozen=True)
class MpcSpec(WeightedSpec):
    """Linear MPC with a force bound, solved with OSQP (``docs/model.md``, "Controllers beyond LQR")."""

    kind: str = "mpc"
    horizon: int = option(20, "periods", "prediction horizon N")
    force_limit_n: float = option(DEFAULT_FORCE_LIMIT_N, "N", "force bound |u| <= F_max", flag="--force-limit")
    preview_s: float = option(0.0, "s", "road preview (0: none)")
    fallback: str = option("lqr", "", "command when the solver fails: lqr (clipped) | hold")

    def __post_init__(self) -> None:
        super().__post_init__()
        self._whole("horizon")
        self._number("force_limit_n")
        self._number("preview_s", positive=False)
        self._choice("fallback", ("lqr", "hold"))


#: The sensors an LQG may use, by name: what each measures (``docs/model.md``, "Sensors and LQG").
SENSORS = {
    "body_acc": "sprung-mass accelerometer above the top mount [m/s^2]",
    "wheel_acc": "hub (wheel-centre) accelerometer [m/s^2]",
    "susp_defl": "suspension deflection as the model senses it (strut side of the bushing in HFM-RB) [m]",
    "susp_defl_body": "suspension deflection between body and hub, z_s - z_hub (the body-side placement) [m]",
    "body_vel": "body velocity [m/s] (an idealisation: no car measures it directly)",
    "state": "every plant state, without noise (the full-state idealisation: the LQR; alone only)",
}
#: The weighting band of the full-band design [Hz] (``docs/model.md``, "Full-band design").
HF_BAND_HZ = (50.0, 500.0)


@dataclass(frozen=True)
class LqgSpec(WeightedSpec):
    """Discrete LQR on a steady-state Kalman estimate from noisy sampled sensors (``docs/model.md``, "Sensors
    and LQG")."""

    kind: str = "lqg"
    sensors: tuple = option(
        ("body_acc", "wheel_acc", "susp_defl"), "", f"measured signals, of {', '.join(SENSORS)}", flag="--sensors"
    )
    noise_scale: float = option(1.0, "-", "multiplies every sensor's default noise RMS (0: noiseless samples)")
    noise_seed: int = option(2, "", "seed of the measurement noise (independent of the road's)")
    hf_weight: float = option(
        0.0,
        "-",
        "rho_hf: weight of the band-passed body acceleration (hf_band_hz) in the objective",
        flag="--hf-weight",
    )
    hf_band_hz: tuple = option(HF_BAND_HZ, "Hz", "pass band [f_low, f_high] of the weighting filter")
    command_lowpass_hz: float | None = option(
        None, "Hz", "corner of the first-order low-pass on the designed law's commands (none: no filter)"
    )
    anti_alias_hz: float | None = option(
        None, "Hz", "corner of a 2nd-order Butterworth anti-alias filter on every sensor (none: no filter)"
    )

    def __post_init__(self) -> None:
        super().__post_init__()
        self._number("hf_weight", positive=False)
        self._number("command_lowpass_hz", optional=True)
        self._number("anti_alias_hz", optional=True)
        band = self.hf_band_hz
        if not (isinstance(band, tuple) and len(band) == 2 and all(_is_number(f) for f in band)) or not (
            0 < band[0] < band[1] < math.inf
        ):
            raise InputError(
                f"[controller] hf_band_hz needs [f_low, f_high] with 0 < f_low < f_high [Hz], got {band!r}"
            )
        object.__setattr__(self, "hf_band_hz", (float(band[0]), float(band[1])))
        sensors = (self.sensors,) if isinstance(self.sensors, str) else self.sensors
        if not isinstance(sensors, tuple) or not sensors:
            raise InputError(f"[controller] sensors needs a list of sensor names, of {', '.join(SENSORS)}")
        for name in sensors:
            if name not in SENSORS:
                raise InputError(f"[controller] sensors: {unknown_name_error('sensor', str(name), SENSORS)}")
        if len(set(sensors)) != len(sensors):
            raise InputError(f"[controller] sensors lists a sensor twice: {list(sensors)}")
        if "state" in sensors and len(sensors) > 1:
            raise InputError(
                f"[controller] sensors: 'state' (every state, noiseless) stands alone, got {list(sensors)}"
            )
        if "state" in sensors and self.anti_alias_hz is not None:
            raise InputError("[controller] anti_alias_hz filters real sensors; the sensor 'state' is the idealisation")
        object.__setattr__(self, "sensors", sensors)
        self._number("noise_scale", positive=False)
        self._whole("noise_seed", minimum=0)


@dataclass(frozen=True)
class AsBuiltSpec(ControllerSpec):
    """The damper as built: its force-velocity table and the end stops (``docs/model.md``, "Semi-active
    dampers as built")."""

    force_table: Any = option(
        None,
        "",
        "force-velocity table: a CSV path (velocity_m_s, then one force column [N] per level) or a table "
        "{velocity_m_s = [...], force_n = [[...], ...]} (none: linear)",
    )
    bump_clearance_m: float | None = option(None, "m", "compression travel before the bump stop (none: no stop)")
    rebound_clearance_m: float | None = option(None, "m", "extension travel before the rebound stop (none: no stop)")
    stop_stiffness_n_per_m: float = option(2e5, "N/m", "stiffness of the bump and rebound stops")

    def __post_init__(self) -> None:
        self._number("bump_clearance_m", positive=False, optional=True)
        self._number("rebound_clearance_m", positive=False, optional=True)
        self._number("stop_stiffness_n_per_m", positive=False)
        table = self.force_table
        if table is not None and not isinstance(table, str):
            if not (isinstance(table, dict) and set(table) == {"velocity_m_s", "force_n"}):
                raise InputError(
                    "[controller] force_table must be a CSV path or a table with the keys velocity_m_s and force_n, "
                    f"got {table!r}"
                )

    @property
    def as_built(self) -> bool:
        """True when the damper needs the loop as built (tables, stops; for semi-active also valve and command)."""
        stops = self.bump_clearance_m is not None or self.rebound_clearance_m is not None
        return self.force_table is not None or stops


@dataclass(frozen=True)
class PassiveSpec(AsBuiltSpec):
    """No force; the model's damper, linear unless a table or end stops say otherwise."""


@dataclass(frozen=True)
class DamperSpec(AsBuiltSpec):
    """A controllable damper in place of the model's damper: the range of its coefficient, its valve, its command."""

    c_min: float = option(300.0, "N s/m", "lowest damper coefficient", flag="--c-min")
    c_max: float = option(4000.0, "N s/m", "highest damper coefficient", flag="--c-max")
    levels: int = option(16, "", "coefficients evenly spaced in [c_min, c_max]")
    valve_time_constant_s: float = option(
        0.01, "s", "first-order lag of the valve behind its command (0: the level switches at once)", flag="--valve-tau"
    )
    command: str = option("stepped", "", "stepped (nearest level) | continuous (any value) | on-off (c_min, c_max)")

    def __post_init__(self) -> None:
        super().__post_init__()
        self._number("c_min", positive=False)
        self._number("c_max", positive=False)
        if self.c_max < self.c_min:
            raise InputError(f"[controller] c_max = {self.c_max:g} must be >= c_min = {self.c_min:g}")
        self._whole("levels")
        self._number("valve_time_constant_s", positive=False)
        self._choice("command", ("stepped", "continuous", "on-off"))

    @property
    def as_built(self) -> bool:
        """True when the damper needs the nonlinear loop (valve lag, commands between levels, tables, stops)."""
        return super().as_built or self.valve_time_constant_s > 0 or self.command != "stepped"


@dataclass(frozen=True)
class SemiActiveSpec(DamperSpec):
    """Skyhook, groundhook and hybrid laws (``docs/model.md``, "Controllers beyond LQR")."""

    kind: str = "skyhook"
    c_sky: float = option(3000.0, "N s/m", "reference damping to the sky (body)", flag="--c-sky")
    c_ground: float = option(1500.0, "N s/m", "reference damping to the ground (wheel)")
    alpha: float = option(0.5, "", "skyhook share of the hybrid law, in [0, 1]")

    def __post_init__(self) -> None:
        super().__post_init__()
        self._number("c_sky", positive=False)
        self._number("c_ground", positive=False)
        self._number("alpha", positive=False)
        if self.alpha > 1.0:
            raise InputError(f"[controller] alpha must lie in [0, 1], got {self.alpha!r}")


@dataclass(frozen=True)
class PythonSpec(ControllerSpec):
    """A user controller: ``factory(**options)`` from ``path = "module:factory"`` or ``"file.py:factory"``."""

    kind: str = "python"
    path: str | None = option(None, "", '"module:factory" or "file.py:factory" (relative to the case file)')
    options: dict = option(None, "", "keyword arguments of the factory", factory=dict)

    def __post_init__(self) -> None:
        if not isinstance(self.path, str) or ":" not in self.path:
            raise InputError(
                f'[controller] kind = "python" needs path = "module:factory" (or "file.py:factory"), got {self.path!r}'
            )
        if not isinstance(self.options, Mapping):
            raise InputError("[controller] options must be a table of keyword arguments")
        object.__setattr__(self, "options", dict(self.options))

    def __hash__(self) -> int:
        return hash((self.kind, self.path, tuple(sorted(self.options))))
