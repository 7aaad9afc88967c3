"""The settings of the studies: what each one runs, with its defaults (the CLI reads them).

Plain dataclasses that import no numpy, so that the command line's help stays fast; each builds
the :class:`~quartercar.case.Case` of one of its runs.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

from ..case import Case
from ..errors import InputError, check_finite_number
from ..model.parameters import ParameterSet
from ..road.roughness import DEFAULT_N_MIN
from ..specs.controllers import DEFAULT_FORCE_LIMIT_N, DEFAULT_WEIGHTS, ControllerSpec, LqrSpec, LqrWeights, MpcSpec
from ..specs.run import DEFAULT_BANDWIDTH_RAD_S, ActuatorSpec, LoopSettings, RoadSpec, RunSpec

__all__ = ["StudySettings", "ControlRateSettings", "ValidationSettings"]


@dataclass(frozen=True)
class StudySettings:
    """Everything that defines a study run (written into the report).

    Attributes
    ----------
    road : RoadSpec
        Default ISO 8608 class C at 20 m/s, ``n_min`` = 0.011 cycles/m.
    weights : LqrWeights
    actuator_bandwidth_rad_s : float
        Of the AD1 first-order actuator [rad/s].
    control_rate_hz, delay_s, plant_step_s : float
        The sampled-data loop.
    duration_s, transient_s : float
        Record and discarded start-up [s].
    seed : int
        Of the road (one road for all variants).
    mpc_horizon, force_limit_n
        The MPC of the controller comparison (horizon [periods], bound [N]).
    time_domain : bool
        False: analytic results only.
    """

    road: RoadSpec = field(default_factory=RoadSpec)
    weights: LqrWeights = DEFAULT_WEIGHTS
    actuator_bandwidth_rad_s: float = DEFAULT_BANDWIDTH_RAD_S
    control_rate_hz: float = 1000.0
    delay_s: float = 0.0
    plant_step_s: float = 1e-4
    duration_s: float = 100.0
    transient_s: float = 2.0
    seed: int = 1
    mpc_horizon: int = 20
    force_limit_n: float = DEFAULT_FORCE_LIMIT_N
    time_domain: bool = True

    @property
    def roughness(self):
        """The road's :class:`~quartercar.road.roughness.RoadRoughness`."""
        return self.road.roughness()

    def to_dict(self) -> dict:
        data = asdict(self)
        data["road"] = self.roughness.to_dict()
        data["weights"] = list(self.weights.as_tuple())
        return data

    def case(self, parameters: ParameterSet, model: str, controller: str = "passive", actuator: str = "ideal") -> Case:
        """The :class:`~quartercar.case.Case` of one variant: ``controller`` passive, lqr or mpc."""
        rho, extra = self.weights.as_tuple(), self.weights.command_weight
        spec: ControllerSpec = ControllerSpec()
        if controller == "lqr":
            spec = LqrSpec(weights=rho, command_weight=extra)
        elif controller == "mpc":
            spec = MpcSpec(
                weights=rho, command_weight=extra, horizon=self.mpc_horizon, force_limit_n=self.force_limit_n
            )
        return Case(
            model,
            parameters,
            road=self.road,
            actuator=ActuatorSpec(actuator, self.actuator_bandwidth_rad_s),
            controller=spec,
            loop=LoopSettings(self.control_rate_hz, self.delay_s, self.plant_step_s),
            run=RunSpec(self.duration_s, self.transient_s, self.seed),
        )


@dataclass(frozen=True)
class ControlRateSettings:
    """What the control-rate study sweeps.

    Attributes
    ----------
    model : str
    actuators : tuple of str
        ``"ideal"`` and/or ``"first-order"``.
    rates_hz : tuple of float
    delays : tuple of str or float
        Each ``"0"``, ``"period"`` (one control period) or a delay in seconds.
    road : RoadSpec
    duration_s, transient_s : float
    seed : int
    f_max_hz : float
        Analysis limit for lines and peaks [Hz].
    peak_segment_s : float
        Welch segment of the peak spectra [s] (short: many averages, smooth peaks).
    prominence_db : float
        Peak prominence threshold [dB].
    max_excess : float
        A rate is recommended at a delay when the sampled loop's 20-50 and 50-500 Hz body acceleration
        is at most this many times the continuous loop's (with every actuator studied).
    """

    model: str = "hfm-rb"
    actuators: tuple = ("ideal", "first-order")
    rates_hz: tuple = (100.0, 200.0, 250.0, 500.0, 1000.0, 2000.0)
    delays: tuple = ("0", "period")
    road: RoadSpec = field(default_factory=RoadSpec)
    weights: LqrWeights = DEFAULT_WEIGHTS
    actuator_bandwidth_rad_s: float = DEFAULT_BANDWIDTH_RAD_S
    duration_s: float = 60.0
    transient_s: float = 2.0
    seed: int = 1
    f_max_hz: float = 500.0
    peak_segment_s: float = 1.0
    prominence_db: float = 6.0
    max_excess: float = 1.5

    @property
    def roughness(self):
        """The road's :class:`~quartercar.road.roughness.RoadRoughness`."""
        return self.road.roughness()

    def case(
        self, parameters: ParameterSet, actuator: str = "ideal", rate_hz: float = 1000.0, delay_s: float = 0.0
    ) -> Case:
        """The LQR :class:`~quartercar.case.Case` of one rate, delay and actuator (passive for modes)."""
        return Case(
            self.model,
            parameters,
            road=self.road,
            actuator=ActuatorSpec(actuator, self.actuator_bandwidth_rad_s),
            controller=LqrSpec(weights=self.weights.as_tuple(), command_weight=self.weights.command_weight),
            loop=LoopSettings(rate_hz, delay_s),
            run=RunSpec(self.duration_s, self.transient_s, self.seed),
        )

    def to_dict(self) -> dict:
        data = asdict(self)
        data["road"] = self.roughness.to_dict()
        data["weights"] = list(self.weights.as_tuple())
        return data

    @staticmethod
    def delay_label(delay) -> str:
        if delay == "period":
            return "1 period"
        return "none" if delay in ("0", 0, 0.0) else f"{float(delay) * 1e3:g} ms"

    def delay_s(self, delay, rate_hz: float) -> float:
        if delay in ("0", 0, 0.0):
            return 0.0
        if delay == "period":
            return 1.0 / rate_hz
        try:
            return float(delay)
        except (TypeError, ValueError):
            raise InputError(f"a delay is '0', 'period' or seconds, got {delay!r}") from None


@dataclass(frozen=True)
class ValidationSettings:
    """How a measurement is compared with the model.

    Attributes
    ----------
    model : str
    speed_mps : float
        Measured speed [m/s] (published case: 30 km/h on coarse asphalt); required, never assumed.
    fit_band_hz : tuple
        Band of the roughness fit on the wheel PSD [Hz].
    resolution_hz : float
        Welch resolution of the compared PSDs [Hz].
    analysis_rate_hz : float
        Both records are resampled to it [Hz].
    n_min : float
        Road cut-off [cycles/m].
    seed : int
        Of the simulated road.
    wheel_noise_rms_g, body_noise_rms_g : float
        RMS noise of the wheel and body accelerometers [g] (the source's test vehicle: 9.8 mg and
        1.47 mg); white over the record's band, they set the floor below which a measured PSD is noise.
    """

    speed_mps: float = field(kw_only=True)
    model: str = "hfm-rb"
    fit_band_hz: tuple = (5.0, 50.0)
    resolution_hz: float = 0.25
    analysis_rate_hz: float = 1024.0
    n_min: float = DEFAULT_N_MIN
    seed: int = 1
    wheel_noise_rms_g: float = 9.8e-3
    body_noise_rms_g: float = 1.47e-3

    def __post_init__(self) -> None:
        check_finite_number(self.speed_mps, "the measured speed [m/s]", strictly_positive=True)
