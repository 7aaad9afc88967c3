"""``[noise]``: the sound at the ear and what road-noise cancellation can take away (``docs/model.md``, "At the ear").

The NTF file carries the vehicle's acoustics from the top mount to the ear; the references are the accelerometers an
RNC system would use, each with its noise. Imports no numpy.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from ..errors import InputError, check_finite_number, unknown_name_error
from .base import Spec, option

__all__ = ["NoiseSpec", "REFERENCES"]

#: The signals an RNC reference accelerometer can measure (the body is rigid in a quarter car: ``body_acc`` is the
#: body side of the mount).
REFERENCES = ("wheel_acc", "body_acc", "ring_acc")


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
        ("wheel_acc",), "", f"the RNC's reference accelerometers: {', '.join(REFERENCES)}", flag="--references"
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
        2e-3, "s", "the RNC's latency: processing and the loudspeaker's path to the ear", flag="--rnc-latency"
    )

    def __post_init__(self) -> None:
        if self.ntf is not None and not isinstance(self.ntf, str):
            raise InputError(f"[noise] ntf must be a file name, got {self.ntf!r}")
        if not self.references:
            raise InputError(f"[noise] references needs one or more of {', '.join(REFERENCES)}")
        for name in self.references:
            if name not in REFERENCES:
                raise unknown_name_error("reference in [noise] references", str(name), REFERENCES)
        if len(set(self.references)) != len(self.references):
            raise InputError(f"[noise] references lists a reference twice: {list(self.references)}")
        if self.reference_noise and len(self.reference_noise) != len(self.references):
            raise InputError(
                f"[noise] reference_noise has {len(self.reference_noise)} values for {len(self.references)} references "
                f"({', '.join(self.references)})"
            )
        for value in self.reference_noise:
            check_finite_number(value, "[noise] reference_noise [(m/s^2)/sqrt(Hz)]", minimum=0.0)
        self._number("reference_noise_scale", positive=False)
        self._number("latency_s", positive=False)
