"""Noise transfer functions as data: a measured NTF [Pa/N] from a body mount to the ear, read from CSV and
interpolated (``docs/model.md``, "At the ear").

A file has one header and one line per frequency, in either form (lines starting with ``#`` are comments; a
comment containing "synthetic" marks data that was not measured)::

    frequency_hz,magnitude_pa_per_n,phase_deg          frequency_hz,real_pa_per_n,imag_pa_per_n
    20,0.012,-35                                       20,0.0098,-0.0069

Between its lines the NTF is interpolated linearly in magnitude and in unwrapped phase. Outside the file's range it
continues as a causal system would, with no brick wall: its magnitude rolls off from the edge's at 40 dB per
decade (``(f / f_low)^2`` below, ``(f_high / f)^2`` above: a second-order roll-off), its phase continues the edge's
with the file's transport delay (:attr:`NoiseTransfer.transport_delay_s`). :meth:`NoiseTransfer.coverage` says
which part of a band the file itself covered.

The transport delay is what buys a canceller time: the file's phase less the minimum phase of its magnitude (the
excess phase), fitted with a line over the file's range, ``-d(excess)/d omega``. The packaged synthetic NTF, made
with a 4 ms delay, gives 3.8 ms (its modal sum is not quite minimum phase). :meth:`NoiseTransfer.minimum_phase` is
the worst case: the same magnitude, no delay at all.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import InputError

__all__ = [
    "NoiseTransfer",
    "load_ntf",
    "EXAMPLE_NTF",
    "NTF_FORMS",
    "read_header",
    "comments_of",
    "transfer_from_columns",
]

#: The headers an NTF file may have (matched without regard to case, spaces, brackets and ``/`` for ``per``:
#: ``Frequency [Hz]``, ``magnitude_Pa/N``); the last, magnitude only, gives levels but no phase.
NTF_FORMS = (
    ("frequency_hz", "magnitude_pa_per_n", "phase_deg"),
    ("frequency_hz", "real_pa_per_n", "imag_pa_per_n"),
    ("frequency_hz", "magnitude_pa_per_n"),
)


#: The packaged example: synthetic (a modal sum, not a measurement; see its comments).
EXAMPLE_NTF = Path(__file__).resolve().parent.parent / "data" / "ntf" / "synthetic-strut-to-ear.csv"


@dataclass(frozen=True)
class NoiseTransfer:
    """A noise transfer function [Pa/N] on a frequency grid, interpolated in magnitude and phase.

    Attributes
    ----------
    frequency_hz : ndarray
        Increasing frequencies [Hz] (``>= 0``).
    magnitude : ndarray
        ``|NTF|`` [Pa/N].
    phase_rad : ndarray
        Unwrapped phase [rad].
    source : str
        The file, or a description.
    comments : tuple of str
        The file's comment lines.
    has_phase : bool
        False for a magnitude-only file (its phase is taken as zero: levels and the non-causal bound, which
        need no phase, hold; nothing that needs the phase is computed from it).
    columns : tuple of str
        The file's header cells read, in the order of the form's roles (frequency, magnitude or real part, ...).
    phase_model : {"given", "minimum"}
        The file's phase, or the minimum phase of its magnitude (:meth:`minimum_phase`).
    transport_delay_s : float
        The delay [s] in the phase beyond the minimum phase (see the module docstring); 0 without a phase.
    """

    frequency_hz: np.ndarray
    magnitude: np.ndarray
    phase_rad: np.ndarray
    source: str = "given"
    comments: tuple = field(default=())
    has_phase: bool = True
    columns: tuple = field(default=())
    phase_model: str = "given"
    transport_delay_s: float = field(default=math.nan)

    def __post_init__(self) -> None:
        if math.isnan(self.transport_delay_s):
            delay = _transport_delay_s(self) if self.has_phase and self.phase_model == "given" else 0.0
            object.__setattr__(self, "transport_delay_s", delay)

    @classmethod
    def flat(cls, magnitude_pa_per_n: float, f_low: float = 0.0, f_high: float = 1e6) -> NoiseTransfer:
        """A real, flat NTF of ``magnitude_pa_per_n`` over ``[f_low, f_high]`` [Hz] (e.g. to read a force as a
        pressure)."""
        if not (math.isfinite(magnitude_pa_per_n) and magnitude_pa_per_n >= 0):
            raise InputError(f"a flat NTF needs a finite magnitude >= 0 Pa/N, got {magnitude_pa_per_n!r}")
        f = np.array([f_low, f_high], dtype=float)
        return cls(f, np.full(2, float(magnitude_pa_per_n)), np.zeros(2), f"flat {magnitude_pa_per_n:g} Pa/N")

    @property
    def synthetic(self) -> bool:
        """True when the file says it is synthetic (a comment containing "synthetic")."""
        return any("synthetic" in c.lower() for c in self.comments) or self.source.startswith("flat")

    @property
    def range_hz(self) -> tuple[float, float]:
        return float(self.frequency_hz[0]), float(self.frequency_hz[-1])

    def magnitude_at(self, frequency_hz) -> np.ndarray:
        """``|NTF|`` [Pa/N] at ``frequency_hz``: the file's, interpolated, and its 40 dB/decade roll-off outside."""
        f = np.asarray(frequency_hz, dtype=float)
        lo, hi = self.range_hz
        inside = np.interp(f, self.frequency_hz, self.magnitude)
        with np.errstate(divide="ignore", invalid="ignore"):
            below = self.magnitude[0] * (f / lo) ** 2 if lo > 0 else inside
            above = self.magnitude[-1] * (hi / np.where(f > 0, f, 1.0)) ** 2
        return np.where(f < lo, below, np.where(f > hi, above, inside))

    def __call__(self, frequency_hz) -> np.ndarray:
        """The complex NTF at ``frequency_hz`` [Pa/N], continued outside the file's range (module docstring)."""
        f = np.asarray(frequency_hz, dtype=float)
        lo, hi = self.range_hz
        phase = np.interp(f, self.frequency_hz, self.phase_rad)
        delay = 2 * math.pi * self.transport_delay_s
        phase = np.where(f < lo, self.phase_rad[0] - delay * (f - lo), phase)
        phase = np.where(f > hi, self.phase_rad[-1] - delay * (f - hi), phase)
        return self.magnitude_at(f) * np.exp(1j * phase)

    def gain2(self, frequency_hz) -> np.ndarray:
        """``|NTF|^2`` [(Pa/N)^2] at ``frequency_hz`` (continued outside the file's range)."""
        return self.magnitude_at(frequency_hz) ** 2

    def minimum_phase(self) -> NoiseTransfer:
        """The same magnitude with its minimum phase: no transport delay, the worst case for a canceller."""
        f, n = _phase_grid(self)
        phase = np.unwrap(np.angle(_minimum_phase_on(self, f, n)))
        return dataclasses.replace(
            self,
            phase_rad=np.interp(self.frequency_hz, f, phase),
            phase_model="minimum",
            transport_delay_s=0.0,
        )

    def coverage(self, f_low: float, f_high: float) -> float:
        """The fraction of ``[f_low, f_high]`` that the file's range covers (0 to 1)."""
        lo, hi = self.range_hz
        return max(0.0, min(hi, f_high) - max(lo, f_low)) / (f_high - f_low)

    def knots(self, f_low: float, f_high: float) -> np.ndarray:
        """The file's frequencies inside ``(f_low, f_high)``: where the interpolated NTF bends."""
        f = self.frequency_hz
        return f[(f > f_low) & (f < f_high)]

    def to_dict(self) -> dict:
        """``source`` (the file's name), ``ntf_path`` (where it was read), ``synthetic``, ``range_hz``, ``points``."""
        lo, hi = self.range_hz
        return {
            "source": Path(self.source).name,
            "ntf_path": self.source,
            "synthetic": self.synthetic,
            "range_hz": [lo, hi],
            "points": len(self.frequency_hz),
            "columns": list(self.columns),
            "phase": (
                ("given" if self.phase_model == "given" else "minimum (from the magnitude: no transport delay)")
                if self.has_phase
                else "missing (magnitude only: levels and the non-causal bound)"
            ),
            "transport_delay_ms": 1e3 * self.transport_delay_s,
            "outside_range": "rolls off at 40 dB/decade, the phase continued with the transport delay",
        }


#: The grid of the minimum phase: this many points from 0 to :data:`_PHASE_SPAN` times the file's top frequency,
#: and a floor under the magnitude for its logarithm (relative to the largest).
_PHASE_POINTS, _PHASE_SPAN, _LOG_FLOOR = 2**15, 16, 1e-6


def _phase_grid(ntf: NoiseTransfer) -> tuple[np.ndarray, int]:
    top = _PHASE_SPAN * max(ntf.range_hz[1], 1.0)
    return np.linspace(0.0, top, _PHASE_POINTS // 2 + 1), _PHASE_POINTS


def _minimum_phase_on(ntf: NoiseTransfer, f: np.ndarray, n: int) -> np.ndarray:
    from .causal import minimum_phase

    magnitude = ntf.magnitude_at(f)
    return minimum_phase(np.maximum(magnitude, _LOG_FLOOR * max(float(magnitude.max()), 1e-300)), n)


def _transport_delay_s(ntf: NoiseTransfer) -> float:
    """The slope of the excess phase (the file's less the minimum phase), fitted over the file's range [s]."""
    f, n = _phase_grid(ntf)
    lo, hi = ntf.range_hz
    inside = (f >= lo) & (f <= hi)
    if inside.sum() < 2:
        return 0.0
    excess = np.unwrap(
        np.interp(f[inside], ntf.frequency_hz, ntf.phase_rad) - np.angle(_minimum_phase_on(ntf, f, n)[inside])
    )
    slope = np.polyfit(2 * math.pi * f[inside], excess, 1)[0]
    return float(max(-slope, 0.0))


def read_header(path: Path, forms=NTF_FORMS) -> tuple[str, dict[str, str], tuple]:
    """``(text, cells, form)``: the file's text, its header cells by :func:`header_key` and the first of ``forms``
    the header holds (its roles without the leading ones of ``forms``'s entries the caller adds, e.g. ``seat``).

    Raises
    ------
    InputError
        Naming the file: it is missing or a folder, not UTF-8 text, or its header holds none of ``forms``.
    """
    from ..metrics.measurements import header_key

    if not path.is_file():
        raise InputError(f"NTF file '{path}' does not exist" + (" (it is a folder)" if path.is_dir() else ""))
    try:
        text = path.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError:
        raise InputError(f"{path}: not a text (UTF-8) CSV file") from None
    header = next((line for line in text.splitlines() if line.strip() and not line.lstrip().startswith("#")), "")
    cells = {header_key(h): h.strip() for h in header.replace(";", ",").replace("\t", ",").split(",")}
    form = next((f for f in forms if set(f) <= set(cells)), None)
    if form is None:
        allowed = " or ".join(",".join(f) for f in forms)
        raise InputError(
            f"{path}: the header must be {allowed} (any case, units as Hz, Pa/N, deg); got {header.strip()[:80]!r}"
        )
    return text, cells, form


def comments_of(text: str) -> tuple[str, ...]:
    """A file's comment lines (``#`` removed)."""
    return tuple(line.strip().lstrip("#").strip() for line in text.splitlines() if line.lstrip().startswith("#"))


def transfer_from_columns(
    where: str, columns: dict, lines, form: tuple, header: tuple = (), comments: tuple = ()
) -> NoiseTransfer:
    """A :class:`NoiseTransfer` from its columns by role (``columns["frequency_hz"]``, ...; the roles of ``form``),
    each row's line number in ``lines`` for the errors, which name ``where``.

    Raises
    ------
    InputError
        Naming ``where`` and the line: too few points, a negative or non-increasing frequency, a negative magnitude.
    """
    f = np.asarray(columns["frequency_hz"], dtype=float)
    if f.size < 2:
        raise InputError(f"{where}: fewer than 2 frequencies")
    for i, value in enumerate(f):
        if value < 0:
            raise InputError(f"{where}, line {lines[i]}: frequency {value:g} Hz is negative")
        if i and value <= f[i - 1]:
            raise InputError(
                f"{where}, line {lines[i]}: frequency {value:g} Hz does not increase "
                f"(the line before has {f[i - 1]:g} Hz)"
            )
    if "magnitude_pa_per_n" in form:
        magnitude = np.asarray(columns["magnitude_pa_per_n"], dtype=float)
        phase = np.unwrap(np.radians(columns["phase_deg"])) if "phase_deg" in form else np.zeros_like(magnitude)
        bad = np.flatnonzero(magnitude < 0)
        if bad.size:
            raise InputError(f"{where}, line {lines[bad[0]]}: magnitude {magnitude[bad[0]]:g} Pa/N is negative")
    else:
        value = np.asarray(columns["real_pa_per_n"], dtype=float) + 1j * np.asarray(columns["imag_pa_per_n"], float)
        magnitude, phase = np.abs(value), np.unwrap(np.angle(value))
    if not np.any(magnitude > 0):
        raise InputError(f"{where}: the NTF is zero at every frequency (a path that carries nothing: leave it out)")
    has_phase = "phase_deg" in form or "real_pa_per_n" in form
    return NoiseTransfer(f, magnitude, phase, where, comments, has_phase=has_phase, columns=header)


def load_ntf(path: str | Path) -> NoiseTransfer:
    """Read an NTF file (see the module docstring).

    Raises
    ------
    InputError
        Naming the file and line: a missing header, a text cell, too few points, a negative or non-increasing
        frequency, a negative magnitude.
    """
    from ..metrics.measurements import read_csv_columns

    path = Path(path)
    text, cells, form = read_header(path)
    read, lines = read_csv_columns(path, [cells[role] for role in form])
    columns = {role: read[cells[role]] for role in form}
    header = tuple(cells[r] for r in form)
    return transfer_from_columns(str(path), columns, lines, form, header, comments_of(text))
