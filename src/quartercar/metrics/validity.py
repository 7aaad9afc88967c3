"""Where the linear tire stops holding: a tire that lifts off the road pulls, which a linear spring cannot say.

The models' tire is a linear spring (and ring) that pushes and pulls alike; a real tire only pushes. Its dynamic
load ``tire_load`` is a deviation from the static load ``F_0`` (every mass of the corner times g), so the wheel
lifts off where ``tire_load < -F_0``. On a Gaussian random road, a dynamic load whose RMS exceeds ``F_0 / 3``
puts lift-off within three standard deviations (0.13 % of the time and more): the linear answers are then in
doubt.

* exact methods: the RMS over 0-500 Hz (the bands' range) of the loop's exact PSD; the full-band variance (a
  Lyapunov solve, an upper bound) is tried first, so only a case near the limit pays for the integral;
* time domain: the RMS over the whole record after the start-up, and the share of its samples in lift-off.
"""

from __future__ import annotations

import math
import warnings

import numpy as np

from ..errors import ParameterWarning
from ..model.tire import corner_mass
from .measurements import G

__all__ = ["LinearTireWarning", "LIMIT", "static_tire_load", "check_exact", "check_record"]

#: The dynamic load's RMS, as a share of the static load, beyond which lift-off lies within 3 sigma.
LIMIT = 1.0 / 3.0


class LinearTireWarning(ParameterWarning):
    """The dynamic tire load is large enough that the wheel would lift off, where the linear tire does not hold."""


def static_tire_load(parameters) -> float:
    """The corner's static wheel load [N]: every mass of the quarter car (:func:`~quartercar.model.tire.corner_mass`)
    times standard gravity."""
    return corner_mass(parameters) * G


def _say(case, rms: float, where: str, share: float | None = None) -> dict:
    static = static_tire_load(case.parameters)
    found = {"tire_load_rms_N": rms, "static_load_N": static, "ratio": rms / static}
    if share is not None:
        found["lift_off_share"] = share
    if rms > LIMIT * static:
        seen = f"; {100 * share:.2g} % of the record's samples lift off" if share is not None else ""
        warnings.warn(
            f"{case.label}: the dynamic tire load's RMS {rms / 1e3:.3g} kN ({where}) exceeds a third of the static "
            f"load {static / 1e3:.3g} kN: the wheel lifts off within 3 sigma{seen}, where the linear tire (which "
            "also pulls) does not hold",
            LinearTireWarning,
            stacklevel=3,
        )
    return found


def check_exact(case, method: str) -> dict | None:
    """The exact dynamic tire load against the static one (None when the loop has no ``tire_load`` output)."""
    if method == "sampled":
        loop = case.sampled()
        if "tire_load" not in loop.C:
            return None
        if math.sqrt(max(loop.variance("tire_load"), 0.0)) <= LIMIT * static_tire_load(case.parameters):
            return None  # the full band is below the limit: 0-500 Hz is too
        rms = math.sqrt(max(float(loop.band_power(["tire_load"], 0.0, 500.0)[0]), 0.0))
        return _say(case, rms, "exact, 0-500 Hz")
    from ..analysis.bands import analytic_band_statistics, total_variance

    system, noise = case.continuous()
    if "tire_load" not in system.output_names:
        return None
    full = total_variance(system.select("tire_load"), case.roughness.velocity_psd)[0]
    full += sum(total_variance(s.select("tire_load"), psd)[0] for s, psd in noise)
    if case.roughness.envelope is None and math.sqrt(max(full, 0.0)) <= LIMIT * static_tire_load(case.parameters):
        return None
    band: dict[str, tuple[str, ...]] = {"0-500": ("tire_load",)}
    stats = analytic_band_statistics(system, case.roughness, band, {"0-500": (0.0, 500.0)}, noise=noise)
    return _say(case, stats.value("0-500", "tire_load"), "exact, 0-500 Hz")


def check_record(case, result) -> dict | None:
    """A simulated record's dynamic tire load (after the start-up) against the static one, and its lift-off share."""
    if "tire_load" not in result.signals:
        return None
    load = np.asarray(result.steady("tire_load"))
    if load.size == 0:
        return None
    static = static_tire_load(case.parameters)
    rms = float(np.sqrt(np.mean(load**2)))
    return _say(case, rms, "time domain, whole record", float(np.mean(load < -static)))
