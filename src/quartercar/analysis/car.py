"""Exact spectra and band values of the whole car on its two tracks (``docs/model.md``, "The whole car").

The car's outputs answer four road velocities at once: ``G_y(f) = conj(H) G_w H^T`` with ``H(f) = C (j w I - A)^-1
B_w + D_w`` (outputs x wheels) and ``G_w`` the roads' cross-spectral matrix with the tracks' coherence and the
wheelbase's delay (:func:`quartercar.road.tracks.road_velocity_matrix`). The delay is exact in the frequency
domain, and not rational, so the band values are quadratures of the exact PSD (adaptive Gauss-Kronrod, panels at
the car's modes and at the wheelbase filter's nulls ``k v / (2 L)``), not Lyapunov variances.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

from ..errors import InputError
from ..model.statespace import Model
from ..road.tracks import per_wheel, road_velocity_matrix

__all__ = [
    "car_transfer",
    "car_spectral_matrix",
    "car_psd",
    "car_band_rms",
    "band_table",
    "wheelbase_nulls",
    "car_modes",
]


def car_transfer(model: Model, outputs: Sequence[str], frequency_hz) -> np.ndarray:
    """``H(f)``, ``(F, outputs, wheels)``: each output's response to each wheel's road velocity."""
    f = np.asarray(frequency_hz, dtype=float)
    index = [model.output_names.index(name) for name in outputs]
    C, D = model.C[index], np.atleast_2d(model.D_w.T).T[index]
    eigenvalues, vectors = np.linalg.eig(model.A)
    left = C @ vectors
    right = np.linalg.solve(vectors, model.B_w.reshape(model.A.shape[0], -1))
    s = 2j * math.pi * f
    residues = np.einsum("pk,kw->kpw", left, right).reshape(eigenvalues.size, -1)  # each mode's outputs x wheels
    h = (1.0 / (s[:, None] - eigenvalues[None, :])) @ residues  # one product, no (F, outputs, modes) temporary
    return h.reshape(f.size, len(index), -1) + D[None]


def car_spectral_matrix(
    model: Model, roughness, positions, outputs: Sequence[str], frequency_hz, coherence="isotropic"
) -> np.ndarray:
    """``G_ij(f) = E[conj(Y_i) Y_j]`` of ``outputs`` of the car on its tracks, ``(F, K, K)``; ``positions`` are
    the wheels' ``(x, y)`` in the order of ``model``'s roads."""
    f = np.asarray(frequency_hz, dtype=float)
    h = car_transfer(model, outputs, f)
    g_w = road_velocity_matrix(roughness, f, positions, coherence)
    return (np.conj(h) @ g_w) @ np.swapaxes(h, 1, 2)


def car_psd(model: Model, roughness, positions, output: str, frequency_hz, coherence="isotropic"):
    """One output's one-sided PSD [unit^2/Hz] on the tracks."""
    return car_spectral_matrix(model, roughness, positions, [output], frequency_hz, coherence)[:, 0, 0].real


def wheelbase_nulls(speed_mps: float, wheelbase_m: float | None, f_high: float) -> list[float]:
    """The wheelbase filter's nulls ``k v / (2 L)`` up to ``f_high`` [Hz] (none without a wheelbase)."""
    if not wheelbase_m:
        return []
    step = speed_mps / (2 * wheelbase_m)
    return list(np.arange(step, f_high + step, step))


def band_table(psd, bands: Mapping[str, tuple[float, float]], indicators, points, rtol: float = 1e-8):
    """``{band: {output: RMS}}``: ``psd(names, f)`` (``(K, F)`` [unit^2/Hz]) integrated over each band for its
    ``indicators[band]`` (relative ``rtol``), the panels seeded at ``points(f_low, f_high)`` [Hz]."""
    from .integrate import integrate

    out: dict[str, dict[str, float]] = {}
    for band, names in indicators.items():
        f1, f2 = bands[band]
        values = integrate(lambda f, names=list(names): psd(names, f).T, max(f1, 1e-9), f2, points(f1, f2), rtol)
        out[band] = {name: math.sqrt(max(float(v), 0.0)) for name, v in zip(names, values)}
    return out


def car_spectra(model: Model, roughness, positions, coherence="isotropic", wheelbase_m: float | None = None):
    """``(psd, points)`` of the car's continuous loop for :func:`band_table`: ``psd(names, f)`` the outputs' PSDs
    ``(K, F)`` [unit^2/Hz], ``points(f_low, f_high)`` its modes and the wheelbase filter's nulls [Hz].

    Raises
    ------
    InputError
        For an unstable loop (it has no stationary spectrum).
    """
    from ..road.tracks import resolve_coherence

    coherence = resolve_coherence(coherence)  # a file read once, not per panel
    eigenvalues = np.linalg.eigvals(model.A)
    if np.any(eigenvalues.real >= 0):
        raise InputError(f"the car '{model.name}' is not stable: it has no stationary spectrum")
    modes = list(np.abs(eigenvalues) / (2 * math.pi))
    speed = per_wheel(roughness, len(positions))[0].speed_mps

    def psd(names, f):
        return np.einsum("fii->if", car_spectral_matrix(model, roughness, positions, names, f, coherence)).real

    def points(f1, f2):
        return modes + wheelbase_nulls(speed, wheelbase_m, f2)

    return psd, points


def car_band_rms(
    model: Model,
    roughness,
    positions,
    bands: Mapping[str, tuple[float, float]],
    outputs: Sequence[str] | Mapping[str, Sequence[str]],
    coherence="isotropic",
    wheelbase_m: float | None = None,
    rtol: float = 1e-8,
) -> dict[str, dict[str, float]]:
    """``{band: {output: RMS}}``: each output's PSD integrated over each band (``outputs`` for every band, or per
    band; relative ``rtol``; an output that is nearly 0, the roll of a symmetric car on equal tracks, to ``rtol`` of
    the largest: give it a partner)."""
    psd, points = car_spectra(model, roughness, positions, coherence, wheelbase_m)
    indicators = outputs if isinstance(outputs, Mapping) else {band: tuple(outputs) for band in bands}
    return band_table(psd, bands, indicators, points, rtol)


def car_modes(model: Model):
    """The car's :func:`~quartercar.analysis.modal.modal_analysis`, its wheels' modes named as a car's are: an axle's
    two wheels in phase "hop", in opposition "tramp" (the axle whose wheels move most), the body's "heave",
    "pitch" and "roll" as the assembler labels them."""
    from dataclasses import replace

    from .modal import modal_analysis

    result = modal_analysis(model)
    modes = []
    for mode in result.modes:
        if mode.label.endswith(" wheel"):
            pairs = {axle: (mode.shape.get(f"{axle}l_hub", 0j), mode.shape.get(f"{axle}r_hub", 0j)) for axle in "fr"}
            axle = max(pairs, key=lambda k: abs(pairs[k][0]) ** 2 + abs(pairs[k][1]) ** 2)
            left, right = pairs[axle]
            motion = "hop" if (np.conj(left) * right).real >= 0 else "tramp"
            mode = replace(mode, label=f"{'front' if axle == 'f' else 'rear'} {motion}")
        modes.append(mode)
    return replace(result, modes=tuple(modes))
