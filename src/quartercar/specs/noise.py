"""``[noise]``: the sound at the ear and what road-noise cancellation can take away (``docs/model.md``, "At the ear").

The NTF file carries the vehicle's acoustics from the top mount to the ear; the references are the accelerometers an
RNC system would use, each with its noise. Imports no numpy.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from ..errors import InputError, check_finite_number, unknown_name_error
from .base import Spec, option

__all__ = ["NoiseSpec", "REFERENCES", "NTF_PHASES", "CORNER_PREFIXES", "CAR_CANDIDATES"]

#: The signals an RNC reference accelerometer can measure (the body is rigid in a quarter car: ``body_acc`` is the
#: body side of the mount).
REFERENCES = ("wheel_acc", "body_acc", "ring_acc")
#: A car's signal names start with its corner.
CORNER_PREFIXES = ("fl_", "fr_", "rl_", "rr_")
#: The car's default candidate references, at every corner: the wheel's accelerometer and the body's at the strut top.
CAR_CANDIDATES = ("wheel_acc", "body_acc")
#: The NTF's phase: the file's (with its transport delay), or the minimum phase of its magnitude (no delay).
NTF_PHASES = ("given", "minimum")


@dataclass(frozen=True)
class NoiseSpec(Spec):
    """The noise transfer function to the ear, the RNC references, their noise and the RNC's latency."""

    TABLE: ClassVar[str] = "noise"

    ntf: str | None = option(
        None,
        "",
        "NTF file from the top mount to the ear (CSV: frequency_hz,magnitude_pa_per_n,phase_deg or "
        "frequency_hz,real_pa_per_n,imag_pa_per_n); none: no ear metrics (the study uses the packaged synthetic one)",
        flag="--ntf",
    )
    references: tuple = option(
        (),
        "",
        f"the RNC's reference accelerometers: {', '.join(REFERENCES)}; on the car a name stands for every corner's, "
        "a corner's prefix names one (fl_wheel_acc), and so any corner's output may be one (rl_susp_defl_body); the "
        "candidates of the selection; empty: wheel_acc (the car: wheel_acc and body_acc at every corner, eight)",
        flag="--references",
    )
    seats: tuple = option(
        (), "", "the car's seats to hear, as the NTF names them (empty: every seat of the NTF)", flag="--seats"
    )
    select_references: int = option(
        4,
        "",
        "the car: choose the best 1 .. this many references of the candidates per seat (exhaustive up to 8 "
        "candidates, greedy beyond) and report the bands with the best set of this many; 0: every candidate",
        flag="--select-references",
    )
    ecs_references: bool = option(
        False,
        "",
        "the car: also the bounds with the ECS's own production sensors as the reference set (three body and four "
        "wheel accelerometers, four height sensors: free, they are in the car already); their causal bound takes "
        "about 40 s (their factor needs a 64 s circle)",
        flag="--ecs-references",
    )
    reference_noise: tuple = option(
        (),
        "(m/s^2)/sqrt(Hz)",
        "each reference's noise density, in the order of references (empty: the LQG accelerometers' defaults)",
    )
    reference_noise_scale: float = option(
        1.0, "-", "multiplies every reference's noise density (0: noiseless references)", flag="--reference-noise-scale"
    )
    latency_s: float = option(
        2e-3,
        "s",
        "the RNC's latency: processing and the loudspeaker's path to the ear; the causal bound's canceller acts this "
        "much before the ear",
        flag="--rnc-latency",
    )
    shared_sensors: bool = option(
        True,
        "",
        "a reference that is one of the LQG's sensors is that accelerometer: it carries the LQG's sensor noise "
        "(in the digital loop below the control Nyquist frequency, which its samples hold), not a second, "
        "independent one; false: independent",
    )
    rnc_rate_hz: float | None = option(
        None,
        "Hz",
        "the canceller's sample rate (the causal bound's); none: 8 kHz on the corner, 2 kHz on the car (whose "
        "several references' factors need circles of 16-64 s; the bound's the same to 0.001 dB on the example)",
        flag="--rnc-rate",
    )
    ntf_phase: str = option(
        "given",
        "",
        "the NTF's phase: given (the file's, its transport delay continued outside its range) or minimum (the "
        "minimum phase of its magnitude: no transport delay, the worst case for the causal bound)",
        flag="--ntf-phase",
    )

    def __post_init__(self) -> None:
        if self.ntf is not None and not isinstance(self.ntf, str):
            raise InputError(f"[noise] ntf must be a file name, got {self.ntf!r}")
        for key in ("references", "seats"):
            if isinstance(getattr(self, key), str):
                raise InputError(
                    f'[noise] {key} must be a list of names ({key} = ["{getattr(self, key)}"]), got a string'
                )
        for name in self.references:
            if name not in REFERENCES and not str(name).startswith(CORNER_PREFIXES):
                raise unknown_name_error("reference in [noise] references", str(name), REFERENCES)
        if len(set(self.references)) != len(self.references):
            raise InputError(f"[noise] references lists a reference twice: {list(self.references)}")
        if self.references and self.reference_noise and len(self.reference_noise) != len(self.references):
            raise InputError(
                f"[noise] reference_noise has {len(self.reference_noise)} values for {len(self.references)} "
                f"references ({', '.join(self.references)})"
            )  # without references, the vehicle's default decides (checked where it is read)
        for value in self.reference_noise:
            check_finite_number(value, "[noise] reference_noise [(m/s^2)/sqrt(Hz)]", minimum=0.0)
        self._number("reference_noise_scale", positive=False)
        self._number("latency_s", positive=False)
        self._number("rnc_rate_hz", optional=True)
        if self.rnc_rate_hz is not None and self.rnc_rate_hz < 1000.0:
            raise InputError(
                f"[noise] rnc_rate_hz = {self.rnc_rate_hz:g} Hz: the canceller must sample 0-500 Hz, so at least 1 kHz "
                "(8 kHz is usual)"
            )
        self._choice("ntf_phase", NTF_PHASES)
        self._whole("select_references", 0)
        if len(set(self.seats)) != len(self.seats):
            raise InputError(f"[noise] seats lists a seat twice: {list(self.seats)}")
        if not isinstance(self.ecs_references, bool):
            raise InputError(f"[noise] ecs_references must be true or false, got {self.ecs_references!r}")
        if not isinstance(self.shared_sensors, bool):
            raise InputError(f"[noise] shared_sensors must be true or false, got {self.shared_sensors!r}")

    def reference_names(self, car: bool) -> tuple:
        """The references as given, or the vehicle's default (the quarter car: ``wheel_acc``; the car:
        ``CAR_CANDIDATES``)."""
        return self.references or (CAR_CANDIDATES if car else ("wheel_acc",))

    def canceller_rate(self, car: bool) -> float:
        """The canceller's rate [Hz]: as given, or the vehicle's default (8 kHz; the car 2 kHz)."""
        if self.rnc_rate_hz is not None:
            return float(self.rnc_rate_hz)
        return 2000.0 if car else 8000.0
