"""The road the tire feels: an effective road height from the surface under the contact patch.

``docs/model.md``, "The road the tire feels". A tire does not follow road wavelengths shorter than its contact
patch; it envelops them. Two effective-road models act on a surface sampled along the wheel's track, before it
enters the tire model:

* ``"moving-mean"``: the mean height over the contact length ``L`` centred on the wheel, the simple reference
  (|H(n)|^2 = sinc^2(pi n L));
* ``"tandem-cam"``: the tire industry's effective road (Schmeitz 2004, TU Delft; Pacejka, *Tire and Vehicle
  Dynamics*, 3rd ed. 2012, section 10.2; MF-Swift's ``ELLIPS_*``): two cams, a distance ``l_s = p_ls a`` apart
  (``a = L / 2``), each a super-ellipse ``|x / a_e|^c_e + |z / b_e|^c_e = 1`` resting on the surface (its
  lowest point at the largest height that keeps the contour above the surface), the effective height their mean.

``"none"`` is the point contact. The contact length follows by default from the static tire deflection,
``L = 2 sqrt(2 r_0 delta)``, ``delta`` = static wheel load / tire stiffness. Near a record's ends the window
holds the end values.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError, check_finite_number, unknown_name_error
from ..model.tire import static_contact_length

__all__ = [
    "ENVELOPING",
    "Enveloping",
    "RoadEnvelope",
    "static_contact_length",  # re-exported from quartercar.model.tire, the tire's geometry
    "road_envelope",
    "fit_cam_gain",
    "cam_gain_estimate",
]

#: The effective-road models.
ENVELOPING = ("none", "moving-mean", "tandem-cam")


@dataclass(frozen=True)
class Enveloping:
    """An effective-road model and its dimensions.

    Attributes
    ----------
    kind : {"none", "moving-mean", "tandem-cam"}
    contact_length_m : float
        ``L`` [m]: the moving mean's window and the tandem's scale (``a = L / 2``).
    cam_length_m, cam_height_m : float
        The cams' semi-axes ``a_e``, ``b_e`` [m] (MF-Swift's estimate: the unloaded radius).
    cam_order : float
        ``c_e`` (MF-Swift's ``ELLIPS_ORDER`` default 1.8; 2 is an ellipse).
    cam_shift : float
        ``p_ls``: the cams are ``p_ls a`` apart, ``a = L / 2`` the contact half-length (MF-Swift's ``ELLIPS_SHIFT``,
        default 0.8: Schmeitz, *A semi-empirical three-dimensional model of the pneumatic tyre rolling over
        arbitrarily uneven road surfaces*, PhD thesis, TU Delft 2004, ch. 4; the MF-Swift 6.2 manual's
        enveloping parameters; the cams' semi-axes and exponent are ``ELLIPS_LENGTH`` ``a_e``, ``ELLIPS_HEIGHT``
        ``b_e`` (multiples of ``r_0``, 1 by default) and ``ELLIPS_ORDER`` ``c_e``).
    contact_model : str
        Where the contact length comes from (``"MF-Tyre 6.1"``, ``"geometric chord"``, ``"measured"``), for headers.
    """

    kind: str = "none"
    contact_length_m: float = 0.15
    cam_length_m: float = 0.316
    cam_height_m: float = 0.316
    cam_order: float = 1.8
    cam_shift: float = 0.8
    contact_model: str = ""

    def __post_init__(self) -> None:
        if self.kind not in ENVELOPING:
            raise unknown_name_error("[road] enveloping", str(self.kind), ENVELOPING)
        for name in ("contact_length_m", "cam_length_m", "cam_height_m", "cam_order", "cam_shift"):
            check_finite_number(getattr(self, name), f"[road] {name}", strictly_positive=True)
        if self.cam_order < 1.0:
            raise InputError(f"[road] cam_order must be at least 1 (1: a diamond, 2: an ellipse), got {self.cam_order}")

    @property
    def reach_m(self) -> float:
        """How far from the wheel the surface matters [m]: the window's half-length."""
        if self.kind == "moving-mean":
            return self.contact_length_m / 2.0
        return self.cam_length_m + self.cam_distance_m / 2.0 if self.kind == "tandem-cam" else 0.0

    @property
    def cam_distance_m(self) -> float:
        """``l_s = p_ls L / 2`` [m], the distance between the cams."""
        return self.cam_shift * self.contact_length_m / 2.0

    def describe(self) -> str:
        """The tire contact in words, with its dimensions (for headers)."""
        if self.kind == "none":
            return "point contact"
        model = f" ({self.contact_model})" if self.contact_model else ""
        length = f"contact length {self.contact_length_m * 100:.3g} cm{model}"
        if self.kind == "moving-mean":
            return f"moving mean over the {length}"
        return (
            f"tandem cam ({length}, cams {self.cam_distance_m * 100:.3g} cm apart, a_e {self.cam_length_m * 100:.3g} "
            f"cm, b_e {self.cam_height_m * 100:.3g} cm, c_e {self.cam_order:g})"
        )

    def to_dict(self) -> dict:
        out: dict = {"kind": self.kind, "description": self.describe()}
        if self.kind != "none":
            out["contact_length_m"] = self.contact_length_m
            out["contact_model"] = self.contact_model
        if self.kind == "tandem-cam":
            out.update(
                cam_length_m=self.cam_length_m,
                cam_height_m=self.cam_height_m,
                cam_order=self.cam_order,
                cam_shift=self.cam_shift,
                cam_distance_m=self.cam_distance_m,
            )
        return out

    # -- on a surface ------------------------------------------------------------------------------------------
    def apply(self, height_m: np.ndarray, spacing_m: float) -> np.ndarray:
        """The effective height on a uniform grid of ``spacing_m`` [m] (the same grid), ends held."""
        z = np.asarray(height_m, dtype=float)
        if self.kind == "none":
            return z.copy()
        if self.kind == "moving-mean":
            return _moving_mean(z, self.contact_length_m, spacing_m)
        cam = self._cam(z, spacing_m)
        half = int(round(self.cam_distance_m / 2.0 / spacing_m))
        padded = np.pad(cam, half, mode="edge")
        return 0.5 * (padded[2 * half :] + padded[: padded.size - 2 * half])

    def cam_contour(self, x_m: np.ndarray) -> np.ndarray:
        """The cam's height above its lowest point at ``x_m`` from it [m] (``b_e`` beyond ``a_e``)."""
        a, b, c = self.cam_length_m, self.cam_height_m, self.cam_order
        r = np.minimum(np.abs(np.asarray(x_m, dtype=float)) / a, 1.0)
        return b - b * (1.0 - r**c) ** (1.0 / c)

    def _cam(self, z: np.ndarray, dx: float) -> np.ndarray:
        """One cam resting on the surface at every grid point: ``max_x [z(X + x) - contour(x)]`` over
        ``|x| <= a_e`` (compiled: each point stops at the offset where the contour has risen above the highest
        surface point within ``a_e``, which no farther point can then lift)."""
        from scipy.ndimage import maximum_filter1d

        k_max = int(math.ceil(self.cam_length_m / dx))
        padded = np.pad(np.asarray(z, dtype=float), k_max, mode="edge")
        highest = maximum_filter1d(padded, 2 * k_max + 1, mode="nearest")
        lift = self.cam_contour(np.arange(k_max + 1) * dx)
        return _cam_kernel()(padded, highest, lift, k_max)[k_max : k_max + np.size(z)]


_CAM = None


def _cam_kernel():
    """The compiled cam (numba, cached on disk)."""
    global _CAM
    if _CAM is None:
        from numba import njit

        @njit(cache=True)
        def cam(padded, highest, lift, k_max):
            out = padded.copy()
            n = padded.size
            for i in range(k_max, n - k_max):
                best = padded[i]
                top = highest[i]
                for k in range(1, k_max + 1):
                    rise = lift[k]
                    if rise > top - best:
                        break
                    a = padded[i + k] - rise
                    b = padded[i - k] - rise
                    if a > best:
                        best = a
                    if b > best:
                        best = b
                out[i] = best
            return out

        _CAM = cam
    return _CAM


def _moving_mean(z: np.ndarray, length_m: float, dx: float) -> np.ndarray:
    """The mean of the piecewise-linear surface over ``[X - L/2, X + L/2]`` at every grid point, exactly."""
    half = length_m / 2.0 / dx  # in samples
    whole = int(math.floor(half))
    padded = np.pad(z, whole + 2, mode="edge")
    integral = np.concatenate([[0.0], np.cumsum(0.5 * (padded[1:] + padded[:-1]))])  # of the linear interpolant

    def primitive(position: np.ndarray) -> np.ndarray:  # int from the padded start to a fractional sample
        i = np.clip(np.floor(position).astype(int), 0, padded.size - 2)
        t = position - i
        return integral[i] + padded[i] * t + 0.5 * (padded[i + 1] - padded[i]) * t * t

    centre = np.arange(z.size) + whole + 2.0
    return (primitive(centre + half) - primitive(centre - half)) / (2.0 * half)


# -- on the ISO 8608 random road: the same filtering in spatial frequency ------------------------------------------
@dataclass(frozen=True)
class RoadEnvelope:
    """The enveloping of a random road as a gain on its spatial spectrum, ``|H(n)|^2`` (n in cycles/m).

    A road has one input, so its statistics through any linear loop depend on ``|H|^2`` alone; every method uses
    this same gain (the continuous loop as a weight in its band integrals, the exact sampled loop in its harmonic
    form, the time domain as a zero-phase filter of the synthesised road).

    * moving mean: ``sinc^2(n L)``, exact;
    * tandem cam: ``cos^2(pi n l_s) / (1 + (n / n_c)^p)``: the two cams' mean, exact, times one cam's effective gain,
      fitted (``fit_cam_gain``) to the gain the nonlinear cam has on this road (its level and cut-off).
    """

    kind: str
    contact_length_m: float
    cam_distance_m: float = 0.0
    cam_corner: float = math.inf  # n_c [cycles/m]
    cam_slope: float = 2.0  # p

    def gain2(self, n) -> np.ndarray:
        """``|H(n)|^2`` at spatial frequencies ``n`` [cycles/m] (any sign)."""
        n = np.abs(np.asarray(n, dtype=float))
        if self.kind == "moving-mean":
            return np.sinc(n * self.contact_length_m) ** 2
        pair = np.cos(math.pi * n * self.cam_distance_m) ** 2
        return pair / (1.0 + (n / self.cam_corner) ** self.cam_slope)

    def nulls(self, n_low: float, n_high: float) -> np.ndarray:
        """The spatial frequencies [cycles/m] in ``[n_low, n_high]`` where the gain is 0 (panel breakpoints)."""
        if self.kind == "moving-mean":
            first, spacing = 1.0 / self.contact_length_m, 1.0 / self.contact_length_m
        else:
            first, spacing = 0.5 / self.cam_distance_m, 1.0 / self.cam_distance_m
        count = int(max(0.0, (n_high - first) // spacing)) + 1
        points = first + spacing * np.arange(min(count, 100_000))
        return points[(points >= n_low) & (points <= n_high)]

    def describe(self) -> str:
        if self.kind == "moving-mean":
            return f"moving mean over {self.contact_length_m * 100:.3g} cm: |H|^2 = sinc^2(n L)"
        return (
            f"tandem cam: |H|^2 = cos^2(pi n {self.cam_distance_m * 100:.3g} cm) / (1 + (n / {self.cam_corner:.3g} "
            f"cycles/m)^{self.cam_slope:.3g}), one cam's gain fitted on this road"
        )


def road_envelope(enveloping: Enveloping, gd_n0: float, n_min: float) -> RoadEnvelope | None:
    """The :class:`RoadEnvelope` of ``enveloping`` on an ISO 8608 road of level ``gd_n0`` [m^3] and cut-off
    ``n_min`` [cycles/m]; None for the point contact."""
    if enveloping.kind == "none":
        return None
    if enveloping.kind == "moving-mean":
        return RoadEnvelope("moving-mean", enveloping.contact_length_m)
    corner, slope = fit_cam_gain(enveloping, gd_n0, n_min)
    return RoadEnvelope("tandem-cam", enveloping.contact_length_m, enveloping.cam_distance_m, corner, slope)


@functools.lru_cache(maxsize=64)
def fit_cam_gain(enveloping: Enveloping, gd_n0: float, n_min: float) -> tuple[float, float]:
    """``(n_c, p)`` of one cam's effective gain ``1 / (1 + (n / n_c)^p)`` on a random road: the nonlinear cam
    (:meth:`Enveloping._cam`) run over 400 m of a synthesised road of this level (seed 0, 1 mm grid), its
    Welch spectrum over the road's, fitted in log between 0.2 cycles/m and a quarter of the grid's Nyquist
    frequency (:func:`cam_gain_estimate` gives the estimate itself)."""
    from scipy.optimize import least_squares

    n, ratio = cam_gain_estimate(enveloping, gd_n0, n_min)
    keep = (n >= 0.2) & (n <= 125.0) & (ratio > 0)

    def residual(params):
        corner, slope = np.exp(params)
        return np.log(ratio[keep]) + np.log1p((n[keep] / corner) ** slope)

    fit = least_squares(residual, np.log([20.0, 2.0]))
    corner, slope = np.exp(fit.x)
    return float(corner), float(slope)


def cam_gain_estimate(enveloping: Enveloping, gd_n0: float, n_min: float) -> tuple[np.ndarray, np.ndarray]:
    """``(n [cycles/m], S_cam / S_road)``: one cam's gain on 400 m of a synthesised road (seed 0, 1 mm grid, Welch
    segments of 16 m): the estimate ``fit_cam_gain`` fits."""
    from scipy.signal import welch

    from .roughness import REFERENCE_WAVENUMBER

    dx, count = 1e-3, 400_000
    rng = np.random.default_rng(0)
    slope_psd = (2 * math.pi * REFERENCE_WAVENUMBER) ** 2 * gd_n0  # white slope [1/(cycles/m)], one-sided
    slope = rng.standard_normal(count) * math.sqrt(slope_psd / 2.0 / dx)
    if n_min > 0:  # the road's high-pass, as the synthesis makes it
        a = math.exp(-2 * math.pi * n_min * dx)
        from scipy.signal import lfilter

        slope = lfilter([1.0, -1.0], [1.0, -a], slope)
    z = np.cumsum(slope) * dx
    cam = enveloping._cam(z, dx)
    n, road = welch(np.diff(z) / dx, fs=1.0 / dx, nperseg=2**14)
    _, felt = welch(np.diff(cam) / dx, fs=1.0 / dx, nperseg=2**14)
    return n[1:], felt[1:] / road[1:]
