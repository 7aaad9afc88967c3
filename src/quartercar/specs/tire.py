"""``[tire]``: how HFM-FR models the tire above 100 Hz (``docs/model.md``, "The tire above 100 Hz").

The values of the tire (bending stiffness, pressure, cavity dimensions) are parameters of the vehicle; this table
says which of its dynamics the model keeps. It applies to ``hfm-fr`` only (other models warn that it is ignored).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from ..errors import InputError
from .base import Spec, option

__all__ = ["TireSpec", "MAX_RING_MODES", "TIRE_CONTACTS"]

#: The most flexural modes (n = 2 .. 25) HFM-FR keeps: a thin ring needs its bending wavelength 2 pi r / n well
#: above the belt's thickness (1-2 cm); n = 25 keeps it at 8 cm for r = 0.316 m.
MAX_RING_MODES = 24
TIRE_CONTACTS = ("patch", "point")


@dataclass(frozen=True)
class TireSpec(Spec):
    """The flexible ring's modes, its air cavity and where it meets the road."""

    TABLE: ClassVar[str] = "tire"

    modes: int = option(
        8,
        "",
        f"flexural modes n = 2 .. modes + 1 of the flexible ring (HFM-FR; 0 to {MAX_RING_MODES})",
        flag="--ring-modes",
    )
    cavity: bool = option(True, "", "the air cavity's first acoustic mode (HFM-FR)")
    contact: str = option(
        "patch",
        "",
        "where the ring meets the road: the mean of its mode shapes over the static contact patch, or at a point",
        flag="--tire-contact",
    )

    def __post_init__(self) -> None:
        self._whole("modes", 0)
        if self.modes > MAX_RING_MODES:
            raise InputError(
                f"[tire] modes = {self.modes}: HFM-FR keeps at most {MAX_RING_MODES} flexural modes (n = 2 .. "
                f"{MAX_RING_MODES + 1}; beyond, the bending wavelength nears the belt's thickness and the thin ring "
                "no longer holds)"
            )
        if not isinstance(self.cavity, bool):
            raise InputError(f"[tire] cavity must be true or false, got {self.cavity!r}")
        self._choice("contact", TIRE_CONTACTS)
