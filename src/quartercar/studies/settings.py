"""The settings of the studies: what each one runs, with its defaults (the CLI reads them).

Plain dataclasses that import no numpy, so that the command line's help stays fast; each builds
the :class:`~quartercar.case.Case` of one of its runs.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..case import Case
from ..errors import InputError, check_finite_number, unknown_name_error
from ..model.parameters import ParameterSet
from ..road.roughness import DEFAULT_N_MIN
from ..specs.controllers import LqrSpec, LqrWeights, MpcSpec
from ..specs.run import RoadSpec, RunSpec
from ..units import parse_quantity

__all__ = ["StudySettings", "ControlRateSettings", "ValidationSettings"]


def _lqr_base(**run) -> Case:
    """The base of the studies' runs: LQR of the unified objective on HFM-RB, defaults of every table."""
    return Case(controller=LqrSpec(), run=RunSpec(**run))


class _HoldsACase:
    """Settings that hold a base :class:`~quartercar.case.Case` and read what it says of the run."""

    base: Case

    def with_value(self, key: str, value):
        """A copy whose base case has one dotted key set (:meth:`Case.with_value`)."""
        import dataclasses
        from typing import Any, cast

        return dataclasses.replace(cast(Any, self), base=self.base.with_value(key, value))

    @property
    def road(self) -> RoadSpec:
        return self.base.road

    @property
    def roughness(self):
        """The road's :class:`~quartercar.road.roughness.RoadRoughness`."""
        return self.base.roughness

    @property
    def weights(self) -> LqrWeights:
        return self.base.controller.lqr_weights()  # type: ignore[attr-defined]

    @property
    def actuator_bandwidth_rad_s(self) -> float:
        return self.base.actuator.bandwidth_rad_s

    @property
    def duration_s(self) -> float:
        return self.base.run.duration_s

    @property
    def transient_s(self) -> float:
        return self.base.run.transient_s

    @property
    def seed(self) -> int:
        return self.base.run.seed

    def _run_dict(self) -> dict:
        return {
            "road": self.roughness.to_dict(),
            "weights": list(self.weights.as_tuple()),
            "actuator_bandwidth_rad_s": self.actuator_bandwidth_rad_s,
        }


@dataclass(frozen=True)
class StudySettings(_HoldsACase):
    """Everything that defines a study run (written into the report).

    Attributes
    ----------
    base : Case
        The run the variants are made from: its road (default ISO 8608 class C at 20 m/s, ``n_min`` = 0.011
        cycles/m), LQR weights, actuator bandwidth (of the AD1 variant), loop (1 kHz, 0.1 ms plant step) and record
        (100 s, 2 s start-up, one road seed for all variants). Variants: :meth:`case`; other settings:
        :meth:`~quartercar.Case.with_value` (``"run.duration_s"``, ``"loop.control_rate_hz"``, ...).
    mpc : MpcSpec
        The MPC of the controller comparison (horizon [periods], bound [N]); its weights are the base's.
    time_domain : bool
        False: analytic results only.
    """

    base: Case = field(default_factory=_lqr_base)
    mpc: MpcSpec = field(default_factory=MpcSpec)
    time_domain: bool = True

    @property
    def control_rate_hz(self) -> float:
        return self.base.loop.control_rate_hz

    @property
    def mpc_horizon(self) -> int:
        return self.mpc.horizon

    @property
    def force_limit_n(self) -> float:
        return self.mpc.force_limit_n

    def to_dict(self) -> dict:
        loop = self.base.loop
        return {
            **self._run_dict(),
            "control_rate_hz": loop.control_rate_hz,
            "delay_s": loop.delay_s,
            "plant_step_s": loop.plant_step_s,
            "duration_s": self.duration_s,
            "transient_s": self.transient_s,
            "seed": self.seed,
            "mpc_horizon": self.mpc_horizon,
            "force_limit_n": self.force_limit_n,
            "time_domain": self.time_domain,
        }

    def case(self, parameters: ParameterSet, model: str, controller: str = "passive", actuator: str = "ideal") -> Case:
        """The :class:`~quartercar.case.Case` of one variant: ``controller`` passive, lqr or mpc."""
        case = self.base.replace(model=model, parameters=parameters, actuator=self.base.actuator.replace(kind=actuator))
        if controller == "mpc":
            lqr = self.base.controller
            return case.replace(controller=self.mpc.replace(weights=lqr.weights, command_weight=lqr.command_weight))  # type: ignore[attr-defined]
        return case if controller == "lqr" else case.with_value("controller.kind", controller)


@dataclass(frozen=True)
class ControlRateSettings(_HoldsACase):
    """What the control-rate study sweeps.

    Attributes
    ----------
    base : Case
        The LQR loop of every rate: its model (default HFM-RB), road, weights, actuator bandwidth and plant step;
        each case sets the actuator, the rate and the delay (:meth:`case`).
    actuators : tuple of str
        ``"ideal"`` and/or ``"first-order"``.
    rates_hz : tuple of float or "dense"
        The rates [Hz]; ``"dense"``: every rate ``1 / (N h)`` of the plant step ``h`` for ``N = 2 ... 201``
        (0.1 ms: 5 kHz down to 49.75 Hz), 200 rates.
    delays : tuple of str or float
        Each ``"0"``, ``"period"`` (one control period) or a delay in seconds.
    figure_rates : tuple of float
        Rates whose exact PSD is shown with its predicted lines and detected peaks (those among ``rates_hz``).
    f_max_hz : float
        Analysis limit for lines and peaks [Hz].
    resolution_hz : float
        Frequency step of the exact PSDs of the figure rates [Hz].
    prominence_db : float
        Peak prominence threshold [dB].
    max_excess : float
        A rate is recommended at a delay when the sampled loop's 20-50 and 50-500 Hz body acceleration
        is at most this many times the continuous loop's (with every actuator studied).
    """

    base: Case = field(default_factory=_lqr_base)
    actuators: tuple = ("ideal", "first-order")
    rates_hz: tuple | str = "dense"
    delays: tuple = ("0", "period")
    figure_rates: tuple = (100.0, 250.0, 1000.0, 2000.0)
    f_max_hz: float = 500.0
    resolution_hz: float = 0.25
    prominence_db: float = 6.0
    max_excess: float = 1.5

    def rate_list(self) -> list[float]:
        """The rates studied [Hz], increasing; with ``"dense"`` also the figure rates."""
        if self.rates_hz == "dense":
            h = self.base.loop.plant_step_s
            dense = {1.0 / (n * h) for n in range(2, 202)}
            return sorted(dense | {float(r) for r in self.figure_rates if r * h <= 0.5})
        if isinstance(self.rates_hz, str):
            raise InputError(f"rates must be numbers [Hz] or 'dense', got {self.rates_hz!r}")
        return sorted(float(r) for r in self.rates_hz)

    @property
    def model(self) -> str:
        return self.base.model

    def case(
        self, parameters: ParameterSet, actuator: str = "ideal", rate_hz: float = 1000.0, delay_s: float = 0.0
    ) -> Case:
        """The LQR :class:`~quartercar.case.Case` of one rate, delay and actuator."""
        return self.base.replace(
            parameters=parameters,
            actuator=self.base.actuator.replace(kind=actuator),
            loop=self.base.loop.replace(control_rate_hz=rate_hz, delay_s=delay_s),
        )

    def to_dict(self) -> dict:
        return {
            "model": self.model,
            "actuators": list(self.actuators),
            "rates_hz": self.rates_hz if isinstance(self.rates_hz, str) else list(self.rates_hz),
            "rates_studied": len(self.rate_list()),
            "delays": list(self.delays),
            "figure_rates_hz": list(self.figure_rates),
            **self._run_dict(),
            "method": "exact sampled-data analysis",
            "f_max_hz": self.f_max_hz,
            "resolution_hz": self.resolution_hz,
            "prominence_db": self.prominence_db,
            "max_excess": self.max_excess,
        }

    @staticmethod
    def delay_label(delay) -> str:
        if delay == "period":
            return "1 period"
        seconds = ControlRateSettings.delay_s(delay, 1.0)
        return "none" if seconds == 0 else f"{seconds * 1e3:g} ms"

    @staticmethod
    def delay_s(delay, rate_hz: float) -> float:
        """A delay as typed (``0``, ``period``, ``0.002``, ``"2ms"``) in seconds at the control rate ``rate_hz``."""
        if delay == "period":
            return 1.0 / rate_hz
        try:
            seconds = parse_quantity(delay, "s")
        except InputError as exc:
            raise InputError(f"a delay is 0, 'period' or a time (2ms, 0.002), got {delay!r}: {exc}") from None
        if not seconds >= 0:
            raise InputError(f"a delay is 0, 'period' or a time (2ms, 0.002), got {delay!r}: it must not be negative")
        return seconds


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
    vehicle : {"corner", "car"}
        The model compared: the quarter car, or the whole car (its parameters a car).
    corner : {"fl", "fr", "rl", "rr"}
        On the car, the corner the record was measured at.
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
    vehicle: str = "corner"
    corner: str = "fl"

    def __post_init__(self) -> None:
        check_finite_number(self.speed_mps, "the measured speed [m/s]", strictly_positive=True)
        if self.vehicle not in ("corner", "car"):
            raise unknown_name_error("vehicle of the validation", str(self.vehicle), ("corner", "car"))
        if self.corner not in ("fl", "fr", "rl", "rr"):
            raise unknown_name_error("corner of the validation", str(self.corner), ("fl", "fr", "rl", "rr"))
