"""Frequency responses from road velocity to named outputs (``docs/model.md``, "Analytic band statistics")."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..model.statespace import LinearSystem, Model, as_linear_system

__all__ = ["FrequencyResponse", "frequency_response", "log_frequency_grid"]


def log_frequency_grid(f_min: float = 0.1, f_max: float = 500.0, points_per_decade: int = 400) -> np.ndarray:
    """Logarithmic frequency grid [Hz] from ``f_min`` to ``f_max`` inclusive.

    400 points per decade keep the ring resonance (damping ratio ~5 %, half-power
    width ~10 % of its frequency) resolved by ~17 points.
    """
    if not (0 < f_min < f_max):
        raise InputError(f"frequency grid needs 0 < f_min < f_max, got {f_min}, {f_max}")
    n = max(2, int(np.ceil(np.log10(f_max / f_min) * points_per_decade)) + 1)
    return np.logspace(np.log10(f_min), np.log10(f_max), n)


@dataclass(frozen=True)
class FrequencyResponse:
    """Complex frequency responses of one system.

    Attributes
    ----------
    frequency_hz : ndarray, shape (m,)
    response : dict
        Output name -> complex ``H(j 2 pi f)`` [output unit per (m/s) of road velocity].
    system : str
        Name of the system (model and controller).
    """

    frequency_hz: np.ndarray
    response: dict
    system: str = ""

    def magnitude(self, output: str) -> np.ndarray:
        return np.abs(self.response[output])

    def phase_deg(self, output: str) -> np.ndarray:
        return np.degrees(np.unwrap(np.angle(self.response[output])))

    def to_frame(self):
        """Magnitude and phase per output as a :class:`pandas.DataFrame` indexed by frequency."""
        import pandas as pd

        data = {}
        for name in self.response:
            data[f"{name}_magnitude"] = self.magnitude(name)
            data[f"{name}_phase_deg"] = self.phase_deg(name)
        return pd.DataFrame(data, index=pd.Index(self.frequency_hz, name="frequency_hz"))


def frequency_response(
    system: Model | LinearSystem,
    frequency_hz: Sequence[float] | np.ndarray | None = None,
    outputs: Sequence[str] | str | None = None,
    name: str | None = None,
) -> FrequencyResponse:
    """``H(j 2 pi f) = C (j 2 pi f I - A)^-1 B + D`` from road velocity to each output.

    Parameters
    ----------
    system : Model or LinearSystem
        A :class:`~quartercar.model.Model` is taken passive; use :func:`quartercar.closed_loop` for a controlled one.
    frequency_hz : array_like, optional
        [Hz]; default :func:`log_frequency_grid` (0.1-500 Hz).
    outputs : str or sequence of str, optional
        Output names; default all.

    Examples
    --------
    >>> from quartercar import build_model
    >>> fr = frequency_response(build_model("lfm"), [0.01], outputs="body_vel")
    >>> round(float(abs(fr.response["body_vel"][0])), 3)  # quasi-static: the body follows the road
    1.0
    """
    system = as_linear_system(system, "frequency_response: system").select(outputs)
    f = log_frequency_grid() if frequency_hz is None else np.asarray(frequency_hz, dtype=float)
    if f.ndim != 1 or not np.all(np.isfinite(f)) or np.any(f < 0):
        raise InputError("frequency_hz must be a 1-D array of finite frequencies >= 0 [Hz]")
    s = 2j * np.pi * f
    n = system.A.shape[0]
    pencil = s[:, None, None] * np.eye(n)[None] - system.A[None]
    x = np.linalg.solve(pencil, np.broadcast_to(system.B[:, None], (f.size, n, 1)).astype(complex))[..., 0]
    h = x @ system.C.T + system.D[None, :]
    return FrequencyResponse(
        f, {k: h[:, i] for i, k in enumerate(system.output_names)}, name if name is not None else system.name
    )
