"""Road surfaces in ASAM OpenCRG (``.crg``): the elevation along a wheel's track, read with ``pyopencrg``.

``docs/model.md``, "The road the tire feels". A CRG file is a grid of elevations over a reference line (``u``
along it, ``v`` to the left). quartercar reads it with the OpenCRG default modifiers applied, as simulators do
(NaN values at a cross section's borders take its last valid value; the reference line starts at x = y = z =
0), and takes the elevation along the line at the lateral position ``v`` from ``u = start`` for ``length``.
Every format reads (binary KRBI / KDBI, text LRFI / LDFI); a hole the modifiers leave, a track outside the
surface or a span that leaves no road is a one-line error.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import InputError, check_finite_number

__all__ = ["load_crg_track"]


def load_crg_track(
    path: str | Path, v_m: float = 0.0, start_m: float | None = None, length_m: float | None = None
) -> tuple[np.ndarray, np.ndarray, dict]:
    """``(u [m], elevation [m], info)`` along the track ``v = v_m`` of a CRG file, at the file's own ``u`` step.

    Raises
    ------
    InputError
        For a missing, unreadable or corrupt file (naming it and what is wrong), a track outside the surface, a
        start or length outside it, or a hole in the elevation along the track (naming where).
    """
    path = Path(path)
    if not path.is_file():
        raise InputError(f"road surface '{path}' does not exist")
    import warnings

    import pyopencrg

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # pyopencrg's notes on a file; its errors are raised
            road = pyopencrg.read(str(path), apply_mods=True)
    except (ValueError, OSError, KeyError, IndexError) as exc:  # CrgFormatError, CrgCheckError are ValueErrors
        lines = [line.strip(" -") for line in str(exc).strip().splitlines() if line.strip()]
        detail = "; ".join([lines[0].replace(f"{path}: ", ""), *lines[1:3]]) if lines else type(exc).__name__
        raise InputError(f"road surface '{path}' is not a readable OpenCRG file: {detail}") from None
    v = check_finite_number(v_m, "[road] track_v_m", minimum=None)
    if not road.v_min - 1e-12 <= v <= road.v_max + 1e-12:
        raise InputError(
            f"'{path}': track_v_m = {v:g} m lies outside the surface, which spans v = {road.v_min:g} to "
            f"{road.v_max:g} m (0: the reference line; positive: to the left)"
        )
    u0, u1, du = float(road.u_start), float(road.u_end), float(road.u_inc)
    start = u0 if start_m is None else check_finite_number(start_m, "[road] track_start_m", minimum=None)
    if not u0 - 1e-12 <= start < u1:
        raise InputError(f"'{path}': track_start_m = {start:g} m lies outside the surface (u = {u0:g} to {u1:g} m)")
    end = (
        u1
        if length_m is None
        else start + check_finite_number(length_m, "[road] track_length_m", strictly_positive=True)
    )
    if end > u1 + 1e-9:
        raise InputError(
            f"'{path}': track_start_m + track_length_m = {end:g} m runs past the surface's end at u = {u1:g} m"
        )
    u = start + du * np.arange(int(np.floor((end - start) / du + 1e-9)) + 1)
    if u.size < 2:
        raise InputError(
            f"'{path}': track_length_m = {end - start:g} m leaves no road (the surface's step is {du:g} m)"
        )
    z = np.asarray(road.uv_to_z(u, v), dtype=float)
    holes = np.flatnonzero(~np.isfinite(z))
    if holes.size:
        raise InputError(
            f"'{path}': no elevation at u = {u[holes[0]]:g} m on the track v = {v:g} m ({holes.size} of {u.size} "
            "points: a hole the file's modifiers do not fill); choose another track_v_m or track_start_m"
        )
    info = {"file": str(path), "track_v_m": v, "u_start_m": float(u[0]), "u_end_m": float(u[-1]), "u_step_m": du}
    return u, z, info
