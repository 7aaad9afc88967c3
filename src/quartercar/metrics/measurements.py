"""Measured accelerations: loading (CSV, MATLAB .mat), checks, resampling and PSDs with
confidence intervals (``docs/model.md``, "Validation against measurements").

A bad file never crashes with a traceback and never yields numbers silently: every problem is an
:class:`~quartercar.errors.InputError` naming the file, the column and (for CSV) the line.
"""

from __future__ import annotations

import csv
import math
import re
import warnings
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path

import numpy as np

from ..errors import InputError, ParameterWarning, check_finite_number, unknown_name_error
from .spectra import Spectrum, welch_psd

__all__ = [
    "G",
    "Measurement",
    "load_measurement",
    "resample",
    "psd_with_confidence",
    "UNITS",
    "UNIT_SUFFIXES",
    "column_units",
    "read_csv_columns",
]

#: Standard gravity [m/s^2].
G = 9.80665
UNITS = {"m/s2": 1.0, "m/s^2": 1.0, "g": G}
#: Column-name suffixes that state a unit (``wheel_g``, ``body_ms2``).
UNIT_SUFFIXES = {"_g": "g", "_ms2": "m/s2", "_mps2": "m/s2"}
#: Sampling is "regular" when every time step is within this fraction of the median step.
IRREGULAR_TOLERANCE = 0.01


@dataclass(frozen=True)
class Measurement:
    """Measured channels on a regular time base, in m/s^2.

    Attributes
    ----------
    channels : dict
        Name -> acceleration [m/s^2].
    sample_rate_hz : float
    source : str
    units : dict
        Name -> the unit the file gave the channel in (``"g"`` or ``"m/s2"``), before conversion.
    comments : tuple of str
        The file's comment lines (``#`` in CSV), e.g. a note that a record is synthetic.
    """

    channels: dict
    sample_rate_hz: float
    source: str
    units: dict = field(default_factory=dict)
    comments: tuple = ()

    @property
    def is_synthetic(self) -> bool:
        """True when the file says it is a synthetic record (a comment with the word SYNTHETIC)."""
        return any("SYNTHETIC" in c for c in self.comments)

    @property
    def duration_s(self) -> float:
        return len(next(iter(self.channels.values()))) / self.sample_rate_hz


def _check_time(time: np.ndarray, where: str, lines: list[int], unit: str = "line") -> float:
    """Sample rate of a time column; errors name the first offending line (or element)."""
    step = np.diff(time)
    bad = np.flatnonzero(step <= 0)
    if bad.size:
        kind = "duplicated" if step[bad[0]] == 0 else "decreasing"
        raise InputError(
            f"{where}: time is {kind} at {unit} {lines[bad[0] + 1]} "
            f"({time[bad[0]]!r} then {time[bad[0] + 1]!r}); it must increase strictly"
        )
    median = float(np.median(step))
    off = np.flatnonzero(np.abs(step - median) > IRREGULAR_TOLERANCE * median)
    if off.size:
        i = off[0]
        raise InputError(
            f"{where}: irregular sampling at {unit} {lines[i + 1]}: step {step[i]:.6g} s against "
            f"the median {median:.6g} s (tolerance {IRREGULAR_TOLERANCE:.0%}); resample the file first"
        )
    return 1.0 / median


def column_units(columns: dict[str, str], units: str | None, where: str) -> dict[str, str]:
    """The unit of each channel: ``units`` when given, else the column's unit suffix (``_g``, ``_ms2``).

    An explicit unit wins over a suffix that says otherwise, with a :class:`~quartercar.ParameterWarning`; a column
    without a suffix and no ``units`` is an :class:`~quartercar.InputError` (a record in g read as m/s^2 fits a road
    96 times too smooth).
    """
    if units is not None and units not in UNITS:
        raise unknown_name_error("units", units, UNITS, where)
    out: dict[str, str] = {}
    for channel, column in columns.items():
        suffix = next((u for s, u in UNIT_SUFFIXES.items() if column.lower().endswith(s)), None)
        if units is None and suffix is None:
            raise InputError(
                f"{where}: the unit of column '{column}' is not known: pass --units g or --units m/s2 "
                f"(or name the column with a unit suffix: {', '.join(UNIT_SUFFIXES)})"
            )
        if units is not None and suffix is not None and UNITS[units] != UNITS[suffix]:
            warnings.warn(
                f"{where}: column '{column}' says {suffix} by its name, but --units {units} was given: using {units}",
                ParameterWarning,
                stacklevel=3,
            )
        chosen = units if units is not None else str(suffix)
        out[channel] = "m/s2" if chosen == "m/s^2" else chosen
    return out


def load_measurement(
    path: str | Path,
    columns: dict[str, str],
    time_column: str | None = None,
    sample_rate_hz: float | None = None,
    units: str | None = None,
) -> Measurement:
    """Load measured accelerations from a CSV or a MATLAB ``.mat`` file.

    Parameters
    ----------
    path : str or Path
    columns : dict
        Channel name (e.g. ``"wheel"``, ``"body"``) -> column (CSV header) or variable (.mat) name.
    time_column : str, optional
        Column / variable with the time [s]; or give ``sample_rate_hz``.
    sample_rate_hz : float, optional
    units : {"m/s2", "g"}, optional
        Units of the acceleration columns; default: from each column's unit suffix
        (:func:`column_units`), an error when a column has none.

    Raises
    ------
    InputError
        Naming the file, the column and the line: missing columns, non-numeric cells, NaN or inf,
        non-monotonic, duplicated or irregular time, no time base.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError(f"measured file '{path}' does not exist")
    if units is not None and units not in UNITS:
        raise unknown_name_error("units", units, UNITS, f"'{path}'")
    if (time_column is None) == (sample_rate_hz is None):
        raise InputError(f"{path}: give exactly one of a time column and a sample rate")
    if sample_rate_hz is not None:
        check_finite_number(sample_rate_hz, "sample rate [Hz]", strictly_positive=True)
    wanted = list(columns.values()) + ([time_column] if time_column else [])
    comments: tuple = ()
    if path.suffix.lower() == ".mat":
        data = _read_mat(path, wanted)
        lines, unit = list(range(1, len(data[wanted[0]]) + 1)), "element"
    else:
        (data, lines), unit = read_csv_columns(path, wanted), "line"
        comments = _comments(path)
    rate = _check_time(data[time_column], str(path), lines, unit) if time_column else float(sample_rate_hz or 0.0)
    channel_units = column_units(columns, units, str(path))  # after the columns are found: a typo is named first
    channels = {name: data[col] * UNITS[channel_units[name]] for name, col in columns.items()}
    return Measurement(channels, rate, str(path), channel_units, comments)


def _comments(path: Path) -> tuple:
    text = path.read_text(encoding="utf-8-sig")
    return tuple(line.strip().lstrip("#").strip() for line in text.splitlines() if line.lstrip().startswith("#"))


def header_key(name: str) -> str:
    """A header cell without case, spaces, brackets and with ``/`` read as ``per``: ``"Frequency [Hz]"`` ->
    ``"frequency_hz"``, ``"magnitude_Pa/N"`` -> ``"magnitude_pa_per_n"`` (how columns are matched)."""
    text = name.strip().lower().replace("/", "_per_")
    return re.sub(r"_+", "_", re.sub(r"[\s\[\]()]+", "_", text)).strip("_")


def read_csv_columns(path: Path, wanted: list[str], text_columns=()) -> tuple[dict[str, np.ndarray], list[int]]:
    """Columns by header name (``,``, ``;`` or tab); lines starting with '#' are comments. Also returns each row's
    line number. Every error names the file, line and column. The columns named in ``text_columns`` are read as they are
    (stripped strings, none empty), the others as finite numbers."""
    try:
        text = path.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError:
        raise InputError(f"{path}: not a text (UTF-8) CSV file") from None
    lines = [
        (number, line)
        for number, line in enumerate(text.splitlines(), start=1)
        if line.strip() and not line.lstrip().startswith("#")
    ]
    if not lines:
        raise InputError(f"{path}: the file is empty")
    try:
        dialect = csv.Sniffer().sniff(lines[0][1], delimiters=",;\t")
    except csv.Error:
        dialect = csv.excel
    header_line, header_text = lines[0]
    header = [h.strip() for h in next(csv.reader([header_text], dialect))]
    keys = [header_key(h) for h in header]
    index = {}
    wanted = [*wanted, *text_columns]
    for w in wanted:  # the exact name, else the same name in another case, spacing or unit spelling
        if w in header:
            index[w] = header.index(w)
        elif header_key(w) in keys:
            index[w] = keys.index(header_key(w))
        else:
            raise unknown_name_error("column", w, header, f"{path} (header line {header_line})")
    values = {w: np.empty(len(lines) - 1, dtype=object if w in text_columns else float) for w in wanted}
    numbers = []
    for row_index, (line, row_text) in enumerate(lines[1:]):
        row = next(csv.reader([row_text], dialect))
        for name, i in index.items():
            cell = row[i].strip() if i < len(row) else ""
            if name in text_columns:
                if not cell:
                    raise InputError(f"{path}, line {line}, column '{name}': empty")
                values[name][row_index] = cell
                continue
            try:
                value = float(cell)
            except ValueError:
                raise InputError(f"{path}, line {line}, column '{name}': {cell!r} is not a number") from None
            if not math.isfinite(value):
                raise InputError(f"{path}, line {line}, column '{name}': {cell} (NaN and inf are not allowed)")
            values[name][row_index] = value
        numbers.append(line)
    if len(numbers) < 2:
        raise InputError(f"{path}: fewer than 2 data lines")
    return values, numbers


def _read_mat(path: Path, wanted: list[str]) -> dict[str, np.ndarray]:
    import scipy.io

    try:
        content = scipy.io.loadmat(path, squeeze_me=True)
    except Exception as exc:  # the MAT reader fails in many ways on a corrupt file (IndexError, struct.error, ...)
        raise InputError(
            f"{path}: not a readable MATLAB file ({type(exc).__name__}: {exc}); v7.3 files are HDF5: save with -v7"
        ) from None
    names = [k for k in content if not k.startswith("__")]
    data = {}
    for w in wanted:
        if w not in content:
            raise unknown_name_error("variable", w, names, str(path))
        try:
            array = np.asarray(content[w], dtype=float).ravel()
        except (TypeError, ValueError):
            raise InputError(f"{path}: variable '{w}' is not numeric") from None
        bad = np.flatnonzero(~np.isfinite(array))
        if bad.size:
            raise InputError(
                f"{path}, variable '{w}', element {bad[0] + 1}: {array[bad[0]]} (NaN and inf are not allowed)"
            )
        data[w] = array
    lengths = {w: a.size for w, a in data.items()}
    if len(set(lengths.values())) > 1:
        raise InputError(f"{path}: variables have different lengths {lengths}")
    return data


def resample(measurement: Measurement, rate_hz: float = 1024.0) -> Measurement:
    """Anti-aliased resampling to ``rate_hz`` (polyphase FIR, :func:`scipy.signal.resample_poly`) after
    removing each channel's linear trend."""
    from scipy import signal as sps  # here, not at import: scipy.signal takes a second to import

    ratio = Fraction(rate_hz / measurement.sample_rate_hz).limit_denominator(10_000)
    channels = {}
    for name, x in measurement.channels.items():
        x = sps.detrend(x, type="linear")
        channels[name] = x if ratio == 1 else sps.resample_poly(x, ratio.numerator, ratio.denominator)
    return Measurement(channels, float(rate_hz), measurement.source, measurement.units, measurement.comments)


def psd_with_confidence(
    channels: dict, sample_rate_hz: float, resolution_hz: float = 0.25, confidence: float = 0.9
) -> tuple[Spectrum, dict]:
    """Welch PSD (Hann, 50 % overlap) at about ``resolution_hz``, with chi-square confidence bounds.

    With ``K`` segments a Welch estimate has ``nu ~ 2 K`` degrees of freedom (a little fewer for
    overlapping Hann segments: ``nu = 2 K / (1 + 2 c^2)``, ``c = 0.167`` at 50 % overlap), so the
    true PSD lies in ``[nu P / chi2(1 - a/2, nu), nu P / chi2(a/2, nu)]`` with probability ``1 - a``.

    Raises
    ------
    InputError
        If the record is too short for the resolution (fewer than 8 segments).

    Returns
    -------
    Spectrum, dict
        The PSDs and ``{"lower": {...}, "upper": {...}, "dof": nu, "segments": K}``.
    """
    n = len(next(iter(channels.values())))
    nperseg = 2 ** int(round(np.log2(sample_rate_hz / resolution_hz)))
    segments = 2 * (n // nperseg) - 1
    if segments < 8:
        raise InputError(
            f"a {n / sample_rate_hz:.1f} s record gives only {max(segments, 0)} Welch segments at "
            f"{resolution_hz:g} Hz resolution; at least 8 are needed: record longer or ask for a coarser "
            "resolution"
        )
    spectrum = welch_psd(channels, sample_rate_hz, segment_s=nperseg / sample_rate_hz)
    from scipy import stats

    dof = 2 * segments / (1 + 2 * 0.167**2)
    alpha = 1 - confidence
    low = dof / stats.chi2.ppf(1 - alpha / 2, dof)
    high = dof / stats.chi2.ppf(alpha / 2, dof)
    bounds = {
        "lower": {k: v * low for k, v in spectrum.psd.items()},
        "upper": {k: v * high for k, v in spectrum.psd.items()},
        "dof": dof,
        "segments": segments,
        "confidence": confidence,
    }
    return spectrum, bounds
