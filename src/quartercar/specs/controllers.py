"""The typed settings of the built-in controller kinds: the keys of ``[controller]`` per kind.

Imports no numpy.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

from ..errors import InputError, check_finite_number, unknown_name_error
from .base import Spec, is_number, option

__all__ = [
    "DEFAULT_FORCE_LIMIT_N",
    "LqrWeights",
    "DEFAULT_WEIGHTS",
    "ControllerSpec",
    "WeightedSpec",
    "LqrSpec",
    "LqrPreviewSpec",
    "MpcSpec",
    "SENSORS",
    "HF_BAND_HZ",
    "LqgSpec",
    "AsBuiltSpec",
    "PassiveSpec",
    "DamperSpec",
    "SemiActiveSpec",
    "ModalSkyhookSpec",
    "PythonSpec",
    "StateFeedbackSpec",
]


#: Default MPC force bound [N].
DEFAULT_FORCE_LIMIT_N = 1500.0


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
    body_weights: tuple | None = option(
        None,
        "-, m^2, m^2",
        "the whole car's: weights on heave_acc, pitch_acc and roll_acc beside the corners' objectives (each corner's "
        "body_acc has weight 1; default none)",
    )

    def __post_init__(self) -> None:
        super().__post_init__()
        self._choice("design", ("continuous", "discrete"))
        if not isinstance(self.include_actuator, bool):
            raise InputError("[controller] include_actuator must be true or false")
        if self.body_weights is not None:
            values = tuple(self.body_weights) if isinstance(self.body_weights, (list, tuple)) else ()
            if len(values) != 3:
                raise InputError(
                    "[controller] body_weights needs 3 values (heave_acc, pitch_acc, roll_acc), got "
                    f"{self.body_weights!r}"
                )
            for value in values:
                check_finite_number(value, "[controller] body_weights", minimum=0.0)
            object.__setattr__(self, "body_weights", tuple(float(v) for v in values))


@dataclass(frozen=True)
class LqrPreviewSpec(LqrSpec):
    """The whole car's discrete LQR with wheelbase preview: the rear wheels' road read at the front
    (``docs/model.md``, "Wheelbase preview")."""

    kind: str = "lqr-preview"
    design: str = option("discrete", "", "discrete: the preview's gains are the sampled loop's (dlqr at f_c)")
    include_actuator: bool = option(
        True, "", "design on the model with its actuator state (the preview's timing needs the actuator's lag)"
    )
    preview: str = option(
        "ideal",
        "",
        "ideal (the front road as it is: an upper bound) | estimated (from the front corners' sensors, with their "
        "noise: what can be built)",
        flag="--preview",
    )
    horizon_s: float | None = option(
        None, "s", "preview time used (none: all the wheelbase gives, L / v less the loop delay)"
    )
    noise_scale: float = option(1.0, "-", "estimated: multiplies every sensor's default noise RMS")
    noise_seed: int = option(2, "", "estimated: seed of the sensors' noise (independent of the road's)")

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.design != "discrete":
            raise InputError(
                f"[controller] design = '{self.design}': the preview's gains are the sampled loop's; kind = "
                '"lqr-preview" takes design = "discrete" only'
            )
        self._choice("preview", ("ideal", "estimated"))
        self._number("horizon_s", positive=False, optional=True)
        self._number("noise_scale", positive=False)
        self._whole("noise_seed", minimum=0)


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


#: The car's corners (``quartercar.model.car.CORNERS``, which imports numpy): a sensor of one corner of the car is
#: the corner's name and the sensor's, ``rr_wheel_acc`` (``quartercar.control.car_lqg``).
CAR_CORNERS = ("fl", "fr", "rl", "rr")
#: Every sensor name an LQG spec takes: a corner's, and each of the car's corners'.
ALL_SENSORS = (*SENSORS, *(f"{c}_{s}" for c in CAR_CORNERS for s in SENSORS if s != "state"))


#: The weighting band of the full-band design [Hz] (``docs/model.md``, "Full-band design").
HF_BAND_HZ = (50.0, 500.0)


@dataclass(frozen=True)
class LqgSpec(WeightedSpec):
    """Discrete LQR on a steady-state Kalman estimate from noisy sampled sensors (``docs/model.md``, "Sensors
    and LQG")."""

    kind: str = "lqg"
    sensors: tuple = option(
        ("body_acc", "wheel_acc", "susp_defl"),
        "",
        f"measured signals, of {', '.join(SENSORS)} (on the car: at every corner, body_acc the three body "
        "accelerometers; a corner's prefix names one, rr_wheel_acc)",
        flag="--sensors",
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
        if not (isinstance(band, tuple) and len(band) == 2 and all(is_number(f) for f in band)) or not (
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
            if name not in ALL_SENSORS:
                raise InputError(f"[controller] sensors: {unknown_name_error('sensor', str(name), ALL_SENSORS)}")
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
class ModalSkyhookSpec(DamperSpec):
    """The whole car's modal skyhook: the four dampers give the body's heave, pitch and roll damping to the sky, as
    production CDC systems run it (``docs/model.md``, "Semi-active dampers on the car")."""

    kind: str = "modal-skyhook"
    c_heave: float = option(12000.0, "N s/m", "heave damping to the sky (4 corners' c_sky)")
    c_pitch: float = option(24000.0, "N m s/rad", "pitch damping to the sky (c_sky times sum x^2 on c-class-car)")
    c_roll: float = option(7500.0, "N m s/rad", "roll damping to the sky (c_sky times sum y^2 on c-class-car)")
    velocities: str = option(
        "accelerometers",
        "",
        "accelerometers (leaky integrals of the ECS's three body accelerometers, with their noise) | ideal (the "
        "body's velocities as they are)",
    )
    leak_hz: float = option(0.1, "Hz", "corner of the accelerometers' leaky integrators")
    noise_scale: float = option(1.0, "-", "multiplies the body accelerometers' default noise RMS")
    noise_seed: int = option(2, "", "seed of the accelerometers' noise (independent of the road's)")

    def __post_init__(self) -> None:
        super().__post_init__()
        for name in ("c_heave", "c_pitch", "c_roll", "noise_scale"):
            self._number(name, positive=False)
        self._number("leak_hz")
        self._choice("velocities", ("accelerometers", "ideal"))
        self._whole("noise_seed", minimum=0)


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


@dataclass(frozen=True)
class StateFeedbackSpec(ControllerSpec):
    """Fixed state feedback ``u = -K x``, the gains by state name (``docs/model.md``, "Controllers beyond LQR").

    The gains of a design kept for other vehicles (a sensitivity with fixed gains), or a design with some states'
    gains set to zero (``masked``: the controller does not see them). A state the plant has but ``gains`` does not
    name gets zero gain (so a gain designed without the actuator state applies to the plant with it).
    """

    kind: str = "state-feedback"
    gains: dict = option(None, "N per state unit", "u = -K x: the gain of each state by name", factory=dict)
    masked: tuple = option((), "", "states whose gain is set to zero (the controller does not see them)")

    def __post_init__(self) -> None:
        if not isinstance(self.gains, Mapping) or not self.gains:
            raise InputError(
                '[controller] kind = "state-feedback" needs gains = { state = gain, ... } (N per state unit), '
                f"got {self.gains!r}"
            )
        for state, gain in self.gains.items():
            check_finite_number(gain, f"[controller] gains.{state}")
        object.__setattr__(self, "gains", {str(k): float(v) for k, v in self.gains.items()})
        masked = (self.masked,) if isinstance(self.masked, str) else tuple(self.masked)
        if not all(isinstance(m, str) for m in masked):
            raise InputError(f"[controller] masked needs a list of state names, got {self.masked!r}")
        object.__setattr__(self, "masked", masked)

    def __hash__(self) -> int:
        return hash((self.kind, tuple(sorted(self.gains.items())), self.masked))

    def applied_gains(self) -> dict[str, float]:
        """The gains with the masked states at zero."""
        return {s: 0.0 if s in self.masked else g for s, g in self.gains.items()}
