r"""Road inputs (``docs/model.md``, "Road inputs"): ISO 8608 roughness levels, seeded random synthesis,
deterministic events and measured profiles, all as road velocity held per plant step.

Displacement PSD ``G_d(n) = G_d(n0) (n / n0)^-2`` with ``n0 = 0.1`` cycles/m. At a
constant speed ``v`` the road vertical velocity is white with one-sided PSD

.. math:: G_w = (2 \pi n_0)^2 G_d(n_0) v \quad [m^2/s^2/Hz].
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from ..errors import InputError, check_finite_number, unknown_name_error

__all__ = [
    "REFERENCE_WAVENUMBER",
    "ISO8608_CLASSES",
    "class_gd_n0",
    "nearest_class",
    "class_limits",
    "RoadRoughness",
]


#: Default lowest spatial frequency of the road [cycles/m] (longest wavelength ~91 m), the
#: cut-off of the usual filtered-white-noise road model.
DEFAULT_N_MIN = 0.011

#: The spatial frequencies [cycles/m] on which ISO 8608 defines and classifies a road's displacement PSD (ISO
#: 8608:2016, the fitted range 0.011 <= n <= 2.83 cycles/m: wavelengths 91 m to 35 cm).
ISO_8608_RANGE = (0.011, 2.83)

#: Reference spatial frequency n0 [cycles/m].
REFERENCE_WAVENUMBER = 0.1


#: Geometric-mean G_d(n0) [m^3] of the ISO 8608 classes.
ISO8608_CLASSES = {c: 16e-6 * 4.0**i for i, c in enumerate("ABCDEFGH")}


def class_gd_n0(road_class: str) -> float:
    """Geometric-mean ``G_d(n0)`` [m^3] of an ISO 8608 class (``"A"`` ... ``"H"``).

    Examples
    --------
    >>> class_gd_n0("C")
    0.000256
    """
    key = str(road_class).upper()
    if key not in ISO8608_CLASSES:
        raise unknown_name_error("ISO 8608 road class", road_class, ISO8608_CLASSES)
    return ISO8608_CLASSES[key]


def nearest_class(gd_n0: float) -> str:
    """The ISO 8608 class whose geometric-mean level is nearest ``gd_n0`` [m^3] (in log: within its limits)."""
    return min(ISO8608_CLASSES, key=lambda c: abs(math.log(ISO8608_CLASSES[c] / gd_n0)))


def class_limits(road_class: str) -> tuple[float, float]:
    """Lower and upper ``G_d(n0)`` [m^3] of a class: the geometric means with its neighbours."""
    mean = class_gd_n0(road_class)
    return mean / 2.0, mean * 2.0


@dataclass(frozen=True)
class RoadRoughness:
    """A stationary random road at constant speed.

    Parameters
    ----------
    gd_n0 : float
        Displacement PSD at ``n0 = 0.1`` cycles/m [m^3].
    speed_mps : float
        Vehicle speed [m/s].
    label : str
        How the level was given (class letter or "G_d(n0) = ...").
    n_min : float
        Low-frequency cut-off [cycles/m]: the road velocity is white above ``f_0 = n_min v`` and
        falls as a first-order high-pass below (``G_w f^2 / (f^2 + f_0^2)``); 0 for white velocity.
    envelope : RoadEnvelope, optional
        The tire's enveloping as a gain ``|H(n)|^2`` on the road's spatial spectrum
        (:class:`~quartercar.road.RoadEnvelope`); None: the point contact.
    """

    gd_n0: float
    speed_mps: float
    label: str = ""
    n_min: float = DEFAULT_N_MIN
    envelope: Any = None

    def __post_init__(self) -> None:
        check_finite_number(self.gd_n0, "gd_n0 [m^3]", strictly_positive=True)
        check_finite_number(self.speed_mps, "speed [m/s]", strictly_positive=True)
        check_finite_number(self.n_min, "n_min [cycles/m]", minimum=0.0)

    @classmethod
    def from_class(cls, road_class: str, speed_mps: float, n_min: float = DEFAULT_N_MIN) -> RoadRoughness:
        """The geometric-mean level of an ISO 8608 class."""
        return cls(class_gd_n0(road_class), speed_mps, f"ISO 8608 class {str(road_class).upper()}", n_min)

    @classmethod
    def from_settings(
        cls, road_class: str | None, gd_n0: float | None, speed_mps: float, n_min: float = DEFAULT_N_MIN
    ) -> RoadRoughness:
        """From a class letter or a ``G_d(n0)`` value (exactly one of them)."""
        if (road_class is None) == (gd_n0 is None):
            raise InputError("give exactly one of road class (e.g. 'C') and gd_n0 [m^3]")
        if road_class is not None:
            return cls.from_class(road_class, speed_mps, n_min)
        assert gd_n0 is not None
        return cls(gd_n0, speed_mps, f"G_d(n0) = {gd_n0:.4g} m^3", n_min)

    @property
    def cutoff_rad_s(self) -> float:
        """``w_0 = 2 pi n_min v`` [rad/s] of the velocity high-pass."""
        return 2.0 * math.pi * self.n_min * self.speed_mps

    @property
    def velocity_psd(self) -> float:
        """One-sided road-velocity PSD ``G_w = (2 pi n0)^2 G_d(n0) v`` [m^2/s^2/Hz]."""
        return (2.0 * math.pi * REFERENCE_WAVENUMBER) ** 2 * self.gd_n0 * self.speed_mps

    def envelope_gain2(self, frequency_hz):
        """The enveloping's gain ``|H|^2`` at temporal frequencies [Hz] (1 for the point contact)."""
        import numpy as np

        f = np.abs(np.asarray(frequency_hz, dtype=float))
        return np.ones_like(f) if self.envelope is None else self.envelope.gain2(f / self.speed_mps)

    def to_dict(self) -> dict:
        out = {
            "gd_n0_m3": self.gd_n0,
            "speed_mps": self.speed_mps,
            "label": self.label,
            "n_min_cycles_per_m": self.n_min,
            "velocity_psd_m2_s2_hz": self.velocity_psd,
        }
        if self.envelope is not None:
            out["envelope"] = self.envelope.describe()
        return out
