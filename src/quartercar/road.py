"""Road inputs (``docs/model.md``, "Road inputs"): ISO 8608 roughness levels, seeded random synthesis,
deterministic events and measured profiles, all as road velocity held per plant step.

Displacement PSD ``G_d(n) = G_d(n0) (n / n0)^-2`` with ``n0 = 0.1`` cycles/m. At a
constant speed ``v`` the road vertical velocity is white with one-sided PSD

.. math:: G_w = (2 \\pi n_0)^2 G_d(n_0) v \\quad [m^2/s^2/Hz].
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .errors import InputError, check_finite_number, unknown_name_error
from .specs import DEFAULT_N_MIN, EVENT_KINDS

__all__ = [
    "REFERENCE_WAVENUMBER",
    "ISO8608_CLASSES",
    "class_gd_n0",
    "class_limits",
    "RoadRoughness",
    "RoadInput",
    "DEFAULT_N_MIN",
    "SYNTHESIS_METHODS",
    "white_velocity_road",
    "harmonic_road",
    "synthesize_road",
    "EVENT_KINDS",
    "event_road",
    "profile_road",
    "load_profile_csv",
]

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
    """

    gd_n0: float
    speed_mps: float
    label: str = ""
    n_min: float = DEFAULT_N_MIN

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

    def to_dict(self) -> dict:
        return {
            "gd_n0_m3": self.gd_n0,
            "speed_mps": self.speed_mps,
            "label": self.label,
            "n_min_cycles_per_m": self.n_min,
            "velocity_psd_m2_s2_hz": self.velocity_psd,
        }


# -- time-domain synthesis ------------------------------------------------------------------------
SYNTHESIS_METHODS = ("white-velocity", "harmonic")


@dataclass(frozen=True)
class RoadInput:
    """A road velocity record held per plant step (the engine's disturbance input).

    Attributes
    ----------
    velocity : ndarray, shape (n,)
        Road vertical velocity ``w_j`` [m/s], held over ``[j h, (j + 1) h)``.
    step_s : float
        Plant step ``h`` [s].
    description : dict
        How it was made (method, level, speed, seed, band).
    """

    velocity: np.ndarray
    step_s: float
    description: dict

    def displacement(self) -> np.ndarray:
        """Road displacement ``z_r`` at the step boundaries [m], starting at 0 (length n + 1)."""
        return np.concatenate([[0.0], np.cumsum(self.velocity) * self.step_s])


def _from_displacement(z: np.ndarray, step_s: float, description: dict) -> RoadInput:
    """Held velocity ``w_j = (z_{j+1} - z_j) / h``: the displacement is exact at every step boundary."""
    velocity = np.diff(z)
    velocity /= step_s
    return _checked(velocity, step_s, description)


def _checked(velocity: np.ndarray, step_s: float, description: dict) -> RoadInput:
    if not (math.isfinite(velocity.sum()) or np.all(np.isfinite(velocity))):  # the sum: one pass, no temporary
        raise InputError(f"road {description.get('method', '')} produced non-finite values; check its settings")
    return RoadInput(velocity, step_s, description)


def white_velocity_road(roughness: RoadRoughness, n_steps: int, step_s: float, seed: int) -> RoadInput:
    """White road velocity of level ``G_w``, high-passed at ``f_0 = n_min v`` (``roughness.n_min``).

    Parameters
    ----------
    roughness : RoadRoughness
    n_steps : int
        Number of plant steps.
    step_s : float
        Plant step ``h`` [s].
    seed : int
        Seed of :func:`numpy.random.default_rng` (same seed, same road, bit for bit).

    Notes
    -----
    The displacement follows ``z' = -w_0 z + beta W(t)`` with ``w_0 = 2 pi n_min v``,
    ``beta^2 = G_w / 2`` and ``W`` unit white noise, so the velocity PSD is
    ``G_w f^2 / (f^2 + f_0^2)`` (a first-order high-pass on white velocity). It is sampled
    exactly (``z_{j+1} = a z_j + s e_j``, ``a = exp(-w_0 h)``, ``s^2 = beta^2 (1 - a^2) / (2 w_0)``)
    and differenced, ``w_j = (z_{j+1} - z_j) / h``. Holding the difference over the
    step shapes the PSD by ``sinc^2(f h)`` (-0.8 % at 500 Hz for h = 0.1 ms).
    """
    _check_synthesis(n_steps, step_s)
    description = {"method": "white-velocity", "seed": seed, **roughness.to_dict()}
    rng = np.random.default_rng(seed)
    beta2 = roughness.velocity_psd / 2.0
    e = rng.standard_normal(n_steps + 1)
    w0 = roughness.cutoff_rad_s
    if w0 == 0:
        z = np.concatenate([[0.0], np.cumsum(np.sqrt(beta2 * step_s) * e[1:])])
    else:
        a = np.exp(-w0 * step_s)
        s = np.sqrt(beta2 * (1 - a * a) / (2 * w0))
        e[0] *= np.sqrt(beta2 / (2 * w0)) / s  # start in the stationary distribution
        return _checked(_ar1_velocity(e, float(a), float(s), step_s), step_s, description)
    return _from_displacement(z, step_s, description)


_AR1 = None


def _ar1_velocity(x: np.ndarray, a: float, s: float, step_s: float) -> np.ndarray:
    """``(z_(k+1) - z_k) / h`` of ``z_k = s x_k + a z_(k-1)`` (``z_-1 = 0``), written over ``x``.

    The same operations in the same order as ``np.diff(scipy.signal.lfilter([s], [1, -a], x)) / h``
    (tested equal bit for bit), compiled with numba (cached on disk) so that a run neither imports
    scipy.signal (0.3-0.6 s of start-up) nor makes a displacement or difference array: sample ``k - 1``
    of the result goes where ``x[k - 1]``, already used, was.
    """
    global _AR1
    if _AR1 is None:
        from numba import njit

        @njit(cache=True)
        def ar1_velocity(x, a, s, step_s):
            previous = s * x[0]
            for k in range(1, x.size):
                z = s * x[k] + a * previous
                x[k - 1] = (z - previous) / step_s
                previous = z

        _AR1 = ar1_velocity
    _AR1(x, a, s, step_s)  # x: a C-contiguous float64 array of ours (the generator's draws)
    return x[:-1]


def harmonic_road(
    roughness: RoadRoughness,
    n_steps: int,
    step_s: float,
    seed: int,
    n_max: float | None = None,
    f_max_hz: float = 500.0,
) -> RoadInput:
    """Random-phase harmonic (inverse-FFT) displacement profile of PSD ``G_d(n0) (n/n0)^-2``.

    Parameters
    ----------
    roughness : RoadRoughness
        Its ``n_min`` [cycles/m] is the lowest spatial frequency of the profile.
    n_steps, step_s, seed
        As in :func:`white_velocity_road`.
    n_max : float, optional
        Highest spatial frequency [cycles/m]; default ``1.1 f_max_hz / v`` so that the
        temporal band reaches the analysis limit (``n_max >= 500 / v``).
    f_max_hz : float
        Analysis limit [Hz] used for the default ``n_max``.

    Notes
    -----
    ``z(x) = sum_k sqrt(2 G_d(n_k) dn) cos(2 pi n_k x + phi_k)`` with ``n_k = k / L`` on the
    profile length ``L = v n h`` and uniform random phases; evaluated at ``x_j = v j h`` by
    one inverse real FFT (the profile is periodic in ``L``).
    """
    _check_synthesis(n_steps, step_s)
    v, n_min = roughness.speed_mps, roughness.n_min
    n_max = (
        1.1 * f_max_hz / v if n_max is None else check_finite_number(n_max, "n_max [cycles/m]", strictly_positive=True)
    )
    if n_max * v * step_s >= 0.5:
        raise InputError(
            f"n_max = {n_max:g} cycles/m at {v:g} m/s is {n_max * v:g} Hz, above the plant Nyquist "
            f"frequency {0.5 / step_s:g} Hz; lower n_max or the plant step"
        )
    length = v * n_steps * step_s
    dn = 1.0 / length
    k = np.arange(n_steps // 2 + 1)
    n = k * dn
    band = (n >= n_min) & (n <= n_max) & (k > 0)
    if not np.any(band):
        raise InputError(f"the record ({length:g} m) is too short for the band {n_min:g}-{n_max:g} cycles/m")
    rng = np.random.default_rng(seed)
    phase = rng.uniform(0.0, 2 * np.pi, k.size)
    amplitude = np.zeros(k.size)
    amplitude[band] = np.sqrt(2 * roughness.gd_n0 * (n[band] / REFERENCE_WAVENUMBER) ** -2 * dn)
    spectrum = amplitude * np.exp(1j * phase) * (n_steps / 2.0)
    z = np.fft.irfft(spectrum, n_steps)
    z = np.append(z, z[0])  # periodic: the step after the last sample returns to the start
    return _from_displacement(z, step_s, {"method": "harmonic", "seed": seed, "n_max": n_max, **roughness.to_dict()})


def _check_synthesis(n_steps: int, step_s: float) -> None:
    if not isinstance(n_steps, (int, np.integer)) or n_steps < 2:
        raise InputError(f"a road needs at least 2 steps, got {n_steps!r}")
    check_finite_number(step_s, "plant step [s]", strictly_positive=True)


def synthesize_road(
    method: str, roughness: RoadRoughness, n_steps: int, step_s: float, seed: int, **options
) -> RoadInput:
    """Dispatch to :func:`white_velocity_road` (``"white-velocity"``) or :func:`harmonic_road` (``"harmonic"``)."""
    if method == "white-velocity":
        return white_velocity_road(roughness, n_steps, step_s, seed, **options)
    if method == "harmonic":
        return harmonic_road(roughness, n_steps, step_s, seed, **options)
    raise unknown_name_error("road method", method, SYNTHESIS_METHODS)


# -- deterministic events and measured profiles ----------------------------------------------------


def event_road(
    kind: str,
    n_steps: int,
    step_s: float,
    speed_mps: float,
    *,
    height_m: float = 0.05,
    length_m: float = 0.5,
    start_s: float = 0.5,
    frequency_hz: float = 1.0,
    end_frequency_hz: float = 100.0,
    amplitude_m: float = 0.01,
) -> RoadInput:
    """A deterministic road event as held velocity.

    Parameters
    ----------
    kind : {"bump", "pothole", "step", "sine", "swept-sine"}
        ``bump``/``pothole``: a (1 - cos) profile of ``height_m`` (up/down) over ``length_m``;
        ``step``: a rise of ``height_m`` within one plant step; ``sine``: ``amplitude_m`` at
        ``frequency_hz``; ``swept-sine``: logarithmic sweep of displacement amplitude
        ``amplitude_m`` from ``frequency_hz`` to ``end_frequency_hz`` over the record.
    start_s : float
        When the bump, pothole or step begins [s].
    """
    if kind not in EVENT_KINDS:
        raise unknown_name_error("road event", kind, EVENT_KINDS)
    _check_synthesis(n_steps, step_s)
    v = check_finite_number(speed_mps, "speed [m/s]", strictly_positive=True)
    t = np.arange(n_steps + 1) * step_s
    if kind in ("bump", "pothole"):
        duration = check_finite_number(length_m, "length_m", strictly_positive=True) / v
        phase = np.clip((t - start_s) / duration, 0.0, 1.0)
        z = (0.5 * height_m) * (1 - np.cos(2 * np.pi * phase)) * (1 if kind == "bump" else -1)
    elif kind == "step":
        z = np.where(t > start_s, height_m, 0.0)
    elif kind == "sine":
        z = amplitude_m * np.sin(2 * np.pi * frequency_hz * t)
    else:
        f1 = check_finite_number(frequency_hz, "frequency_hz", strictly_positive=True)
        f2 = check_finite_number(end_frequency_hz, "end_frequency_hz", strictly_positive=True)
        total = t[-1]
        rate = np.log(f2 / f1) / total
        z = amplitude_m * np.sin(2 * np.pi * f1 * (np.expm1(rate * t) / rate if rate else t))
    return _from_displacement(
        z,
        step_s,
        {
            "method": kind,
            "speed_mps": v,
            "height_m": height_m,
            "length_m": length_m,
            "start_s": start_s,
            "frequency_hz": frequency_hz,
            "end_frequency_hz": end_frequency_hz,
            "amplitude_m": amplitude_m,
        },
    )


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
    return _from_displacement(np.interp(xs, x, z), step_s, {"method": "profile", "source": source, "speed_mps": v})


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
