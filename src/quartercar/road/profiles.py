"""Measured road profiles (distance, elevation): resampled in distance, enveloped by the tire, converted by speed."""

from __future__ import annotations

import warnings

import numpy as np

from ..errors import InputError, ParameterWarning, check_finite_number
from .enveloping import Enveloping
from .record import RoadInput, from_displacement

__all__ = ["profile_road", "load_profile_csv", "surface_spectrum"]


def surface_spectrum(distance_m: np.ndarray, elevation_m: np.ndarray) -> dict:
    """The surface's own displacement PSD along the track and its ISO 8608 class estimate.

    The elevation resampled on its median step and detrended (a grade is no roughness), its Welch PSD (Hann,
    segments of a quarter of the track, 50 % overlap: 7 segments, ``nu = 2 K / (1 + 2 x 0.167^2)`` degrees of
    freedom), and ``G_d(n0)`` fitted with the standard's slope ``(n / n0)^-2`` in log over the part of ISO 8608's
    range (0.011-2.83 cycles/m) the surface resolves (from 4 / its length to a quarter of its grid's Nyquist
    frequency), less the log's bias ``psi(nu/2) - log(nu/2)`` (as the validation's fit).

    Returns
    -------
    dict
        ``n_cycles_per_m``, ``psd_m3`` (arrays), ``gd_n0_m3``, ``iso8608_class``, ``fit_range_cycles_per_m``.
    """
    from scipy.signal import welch

    from .roughness import ISO_8608_RANGE, REFERENCE_WAVENUMBER, nearest_class

    x, z = np.asarray(distance_m, dtype=float), np.asarray(elevation_m, dtype=float)
    step = float(np.median(np.diff(x)))
    grid = np.arange(x[0], x[-1], step)
    height = np.interp(grid, x, z)
    height = height - np.polyval(np.polyfit(grid, height, 1), grid)
    n, psd = welch(height, fs=1.0 / step, nperseg=max(16, grid.size // 4))
    low, high = max(ISO_8608_RANGE[0], 4.0 / (x[-1] - x[0])), min(ISO_8608_RANGE[1], 0.125 / step)
    band = (n >= low) & (n <= high) & (psd > 0)
    if not band.any():
        raise InputError(f"the surface ({x[-1] - x[0]:g} m, step {step:g} m) resolves no part of ISO 8608's range")
    from scipy.special import digamma

    segments = 2 * (grid.size // max(16, grid.size // 4)) - 1
    dof = 2 * segments / (1 + 2 * 0.167**2)
    log_gd = np.mean(np.log(psd[band] * (n[band] / REFERENCE_WAVENUMBER) ** 2)) - (digamma(dof / 2) - np.log(dof / 2))
    gd_n0 = float(np.exp(log_gd))
    return {
        "n_cycles_per_m": n,
        "psd_m3": psd,
        "gd_n0_m3": gd_n0,
        "iso8608_class": nearest_class(gd_n0),
        "fit_range_cycles_per_m": (float(n[band][0]), float(n[band][-1])),
    }


def profile_road(
    distance_m: np.ndarray,
    elevation_m: np.ndarray,
    n_steps: int,
    step_s: float,
    speed_mps: float,
    source: str = "profile",
    enveloping: Enveloping | None = None,
    repeat: bool = False,
) -> RoadInput:
    """A measured profile (distance, elevation) resampled in distance at ``v h``, enveloped, driven at ``v``.

    The surface is sampled at the engine's spacing ``v h`` (linear interpolation) over the run and the enveloping's
    reach on both sides (where the surface has them; beyond its ends the end values hold), the effective height
    taken there (:class:`~quartercar.road.Enveloping`; default the point contact), and its change per
    step is the road velocity. A profile shorter than the run stops it at its end with a
    :class:`~quartercar.errors.ParameterWarning`, or with ``repeat`` is repeated, each copy starting where the
    last ended (no step at the joint).

    Raises
    ------
    InputError
        If the distances are not strictly increasing, values are not finite, or the profile leaves no road (fewer
        than two steps at this speed).
    """
    x = np.asarray(distance_m, dtype=float)
    z = np.asarray(elevation_m, dtype=float)
    v = check_finite_number(speed_mps, "speed [m/s]", strictly_positive=True)
    if x.ndim != 1 or x.shape != z.shape or x.size < 2:
        raise InputError(f"{source}: distance and elevation must be 1-D columns of equal length >= 2")
    bad = np.flatnonzero(~(np.isfinite(x) & np.isfinite(z)))
    if bad.size:
        raise InputError(f"{source}: non-finite value in data row {bad[0] + 1}")
    steps = np.flatnonzero(np.diff(x) <= 0)
    if steps.size:
        raise InputError(
            f"{source}: distance must increase strictly; data row {steps[0] + 2} ({x[steps[0] + 1]:g} m) does not"
        )
    spacing = v * step_s
    length = x[-1] - x[0]
    description = {"method": "profile", "source": source, "speed_mps": v}
    if v * n_steps * step_s > length + 1e-9 * spacing:
        if repeat:
            copies = int(np.ceil(v * n_steps * step_s / length)) + 1
            shifts = np.arange(copies)
            x = np.concatenate([x[:-1] + k * length for k in shifts] + [[x[-1] + (copies - 1) * length]])
            rise = z[-1] - z[0]
            z = np.concatenate([z[:-1] + k * rise for k in shifts] + [[z[-1] + (copies - 1) * rise]])
            description["repeated"] = copies
        else:
            available = int(np.floor(length / spacing + 1e-9))
            if available < 2:
                raise InputError(
                    f"{source}: a profile of {length:g} m leaves no road at {v:g} m/s (step {spacing:g} m)"
                )
            warnings.warn(
                f"{source}: the surface ends after {length:g} m: the run stops at {available * step_s:g} s of the "
                f"{n_steps * step_s:g} s asked ([road] repeat = true repeats it)",
                ParameterWarning,
                stacklevel=2,
            )
            description["stopped_at_s"] = available * step_s
            n_steps = available
    enveloping = enveloping or Enveloping()
    margin = int(np.ceil(enveloping.reach_m / spacing)) if enveloping.kind != "none" else 0
    xs = x[0] + spacing * np.arange(-margin, n_steps + 1 + margin)
    height = enveloping.apply(np.interp(xs, x, z), spacing)[margin : margin + n_steps + 1]
    description["enveloping"] = enveloping.describe()
    return from_displacement(height, step_s, description)


def load_profile_csv(path) -> tuple[np.ndarray, np.ndarray]:
    """``(distance [m], elevation [m])`` of a CSV of two columns (a header line is allowed)."""
    from pathlib import Path

    path = Path(path)
    if not path.is_file():
        raise InputError(f"road profile '{path}' does not exist")
    rows: list[tuple[float, float]] = []
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise InputError(f"road profile '{path}' is not a text (UTF-8) CSV file") from None
    for number, line in enumerate(text.splitlines(), start=1):
        cells = [c.strip() for c in line.replace(";", ",").split(",") if c.strip()]
        if not cells or line.lstrip().startswith("#"):
            continue
        try:
            values = [float(c) for c in cells]
        except ValueError:
            if not rows:
                continue  # header
            raise InputError(f"{path}, line {number}: non-numeric cell in {line!r}") from None
        if len(values) != 2:
            raise InputError(f"{path}, line {number}: expected 2 columns (distance, elevation), got {len(values)}")
        rows.append((values[0], values[1]))
    if len(rows) < 2:
        raise InputError(f"{path}: fewer than 2 data rows")
    data = np.array(rows)
    return data[:, 0], data[:, 1]
