"""Measured road profiles (distance, elevation), resampled in distance and converted by speed."""

from __future__ import annotations

import numpy as np

from ..errors import InputError, check_finite_number
from .record import RoadInput, from_displacement

__all__ = ["profile_road", "load_profile_csv"]


def profile_road(
    distance_m: np.ndarray,
    elevation_m: np.ndarray,
    n_steps: int,
    step_s: float,
    speed_mps: float,
    source: str = "profile",
) -> RoadInput:
    """A measured profile (distance, elevation) resampled in distance at ``v h`` and driven at ``v``.

    Raises
    ------
    InputError
        If the distances are not strictly increasing, values are not finite, or the profile is
        shorter than ``v n h``.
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
    needed = v * n_steps * step_s
    if x[-1] - x[0] < needed:
        raise InputError(
            f"{source}: profile covers {x[-1] - x[0]:g} m but {needed:g} m are needed "
            f"({n_steps * step_s:g} s at {v:g} m/s)"
        )
    xs = x[0] + v * step_s * np.arange(n_steps + 1)
    return from_displacement(np.interp(xs, x, z), step_s, {"method": "profile", "source": source, "speed_mps": v})


def load_profile_csv(path, n_steps: int, step_s: float, speed_mps: float) -> RoadInput:
    """Load a CSV of two columns, distance [m] and elevation [m] (a header line is allowed)."""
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
    return profile_road(data[:, 0], data[:, 1], n_steps, step_s, speed_mps, source=str(path))
