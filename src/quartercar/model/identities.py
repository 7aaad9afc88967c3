"""The identities between the LFM-level values a user knows and the HFM-level parts they stand for
(``docs/model.md``, "Parameter sets"), and the derivation of a set's missing values from a base set's ratios.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

from ..errors import InputError

__all__ = [
    "IDENTITY_TOLERANCE",
    "IDENTITIES",
    "PARTS",
    "TOTALS",
    "derive_values",
    "identity_text",
    "combine",
    "remainder",
]


#: Relative tolerance of the consistency identities. The published C-class set
#: satisfies them to ~1.4e-5 (the values are rounded), so 1e-3 flags only real
#: inconsistencies.
IDENTITY_TOLERANCE = 1e-3


# -- identities and derived values --------------------------------------------------------------
#: The identities between the LFM-level totals and the HFM-level parts (``docs/model.md``,
#: "Parameter sets"): (total, ratio part, dependent part, "sum" | "series"). Deriving, the ratio part
#: keeps its share of the total from the base set and the dependent part follows from the identity.
IDENTITIES = (
    ("unsprung_mass", "ring_mass", "hub_mass", "sum"),
    ("tire_stiffness", "sidewall_stiffness", "contact_stiffness", "series"),
    ("suspension_stiffness", "bushing_stiffness", "strut_stiffness", "series"),
    ("suspension_damping", "bushing_damping", "strut_damping", "series"),
)


#: The LFM-level values, which a user of any model knows, and the HFM-level parts each one stands for.
PARTS: dict[str, tuple[str, ...]] = {total: (ratio, dependent) for total, ratio, dependent, _ in IDENTITIES}


TOTALS = ("sprung_mass", "unsprung_mass", "suspension_stiffness", "suspension_damping", "tire_stiffness")


def identity_text(total: str, ratio: str, dependent: str, kind: str) -> str:
    return f"{dependent} + {ratio} = {total}" if kind == "sum" else f"{dependent} in series with {ratio} = {total}"


def combine(kind: str, a: float, b: float) -> float:
    if kind == "sum":
        return a + b
    return 1.0 / (1.0 / a + 1.0 / b) if a > 0 and b > 0 else 0.0


def remainder(kind: str, total: float, part: float) -> float | None:
    """The other part that makes ``part`` and it add up to ``total`` (None when none can)."""
    if kind == "sum":
        return total - part if total > part else None
    inverse = 1.0 / total - 1.0 / part if total > 0 and part > 0 else 0.0
    return 1.0 / inverse if inverse > 0 else None


def _damping_ratio(c: float, k: float, m: float) -> float:
    return c / (2.0 * math.sqrt(k * m))


def derive_values(base: Mapping[str, float], given: Mapping[str, float], where: str = "") -> tuple[dict, tuple]:
    """The full set of values: ``given`` on ``base``, with the dependent values derived.

    A value that is not given is derived when one of the values it depends on differs from the base
    set, keeping the base set's dimensionless ratios (the way the built-in ``test-vehicle-front`` was
    made from the C-class set): the suspension damping keeps its damping ratio
    ``c_s / (2 sqrt(k_s m_s))``; per identity (:data:`IDENTITIES`) the ring mass keeps its share of
    the unsprung mass, the sidewall and the bushing keep ``k_b / k_t``, ``k_sb / k_s`` and
    ``c_sb / c_s``, and the hub mass, contact stiffness and residual strut follow from the identity
    (when one part is given, the other follows from the identity instead);
    the sidewall damping keeps the ring's damping ratio ``c_b / (2 sqrt(k_b m_tb))``; the air cavity's mean
    radius and height (HFM-FR) keep their ratios to the tire radius (the flexible ring's own values need no
    derivation: it takes its ``n = 1`` mode from the ring mass and sidewall). A total that is
    not given but both of whose parts are is their sum (series). A given value always wins.

    Returns
    -------
    values : dict
    derived : tuple of str
        The names derived, in order.

    Raises
    ------
    InputError
        When given values leave no valid dependent value (e.g. ``suspension_damping >= bushing_damping``).
    """
    values = {**base, **given}
    changed = {k for k, v in given.items() if v != base.get(k)}
    derived: list[str] = []

    def derive(name: str, inputs: tuple[str, ...], make) -> None:
        if name in given or not changed.intersection(inputs):
            return
        value = make()
        if value is None:
            raise InputError(
                f"{where}: {name} cannot be derived from "
                + ", ".join(f"{i} = {values[i]:.6g}" for i in inputs)
                + f"; give {name} (or values that allow it)"
            )
        values[name] = value
        derived.append(name)
        changed.add(name)

    for total, ratio, dependent, kind in IDENTITIES:  # a total from two given parts
        if total not in given and ratio in given and dependent in given:
            derive(total, (ratio, dependent), lambda k=kind, a=ratio, b=dependent: combine(k, values[a], values[b]))
    zeta_s = _damping_ratio(base["suspension_damping"], base["suspension_stiffness"], base["sprung_mass"])
    derive(
        "suspension_damping",
        ("sprung_mass", "suspension_stiffness"),
        lambda: zeta_s * 2.0 * math.sqrt(values["suspension_stiffness"] * values["sprung_mass"]),
    )
    for total, ratio, dependent, kind in IDENTITIES:
        if dependent in given and ratio not in given:  # one part given: the other follows from the identity
            ratio, dependent = dependent, ratio
        elif ratio not in given:  # no part given: the ratio part keeps its share of the total
            share = base[ratio] / base[total]
            derive(ratio, (total,), lambda s=share, t=total: s * values[t])
        derive(dependent, (total, ratio), lambda k=kind, t=total, a=ratio: remainder(k, values[t], values[a]))
    zeta_b = _damping_ratio(base["sidewall_damping"], base["sidewall_stiffness"], base["ring_mass"])
    derive(
        "sidewall_damping",
        ("sidewall_stiffness", "ring_mass"),
        lambda: zeta_b * 2.0 * math.sqrt(values["sidewall_stiffness"] * values["ring_mass"]),
    )
    for name in ("cavity_mean_radius", "cavity_height"):  # the cavity scales with the tire's size
        size = base[name] / base["tire_radius"]
        derive(name, ("tire_radius",), lambda r=size: r * values["tire_radius"])
    return values, tuple(derived)
