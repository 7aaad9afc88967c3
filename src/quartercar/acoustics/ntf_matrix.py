"""The car's noise transfer functions as data: one path [Pa/N] from each strut-top mount to each seat
(``docs/model.md``, "The ear in the car").

Two forms on disk. One long CSV, a line per seat, mount and frequency (lines starting with ``#`` are comments; a
comment containing "synthetic" marks data that was not measured)::

    seat,mount,frequency_hz,magnitude_pa_per_n,phase_deg       seat,mount,frequency_hz,real_pa_per_n,imag_pa_per_n
    driver,fl,20,0.0012,-35                                    driver,fl,20,0.00098,-0.00069

or a folder of single-path files (:func:`~quartercar.acoustics.load_ntf`'s form) named ``<mount>-<seat>.csv``
(``fl-driver.csv``). Mounts are ``fl``, ``fr``, ``rl`` and ``rr``; seats are named as the user names them. Each
path is read, interpolated and continued outside its range as a single NTF is. Every seat needs the same mounts,
and with more than one mount every path needs its phase: the seat's pressure ``p = sum_i h_i F_i`` adds the
mounts' contributions with their relative phases. A single path file is the front-left mount to one seat, ``ear``.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import InputError, unknown_name_error
from .ntf import NTF_FORMS, NoiseTransfer, comments_of, load_ntf, read_header, transfer_from_columns

__all__ = ["MOUNTS", "LONG_FORMS", "EXAMPLE_CAR_NTF", "NtfMatrix", "load_ntf_matrix"]

#: The car's strut-top mounts, in the order of its corners.
MOUNTS = ("fl", "fr", "rl", "rr")
#: The long CSV's headers: a seat and a mount before a single NTF's columns.
LONG_FORMS = tuple(("seat", "mount", *form) for form in NTF_FORMS)
#: The packaged example for ``c-class-car``: synthetic (a modal sum, not a measurement; see its comments).
EXAMPLE_CAR_NTF = Path(__file__).resolve().parent.parent / "data" / "ntf" / "synthetic-c-class-car.csv"
#: The seat a single path reaches.
SINGLE_SEAT = "ear"


@dataclass(frozen=True)
class NtfMatrix:
    """The paths from the car's mounts to its seats.

    Attributes
    ----------
    seats : tuple of str
        The seats, in the file's order.
    mounts : tuple of str
        The mounts every seat has, in the order of ``MOUNTS`` (fl, fr, rl, rr).
    paths : dict
        ``(seat, mount) -> NoiseTransfer`` [Pa/N].
    source : str
        The file or folder.
    comments : tuple of str
        The long file's comment lines (a folder's: its files').
    """

    seats: tuple
    mounts: tuple
    paths: dict
    source: str = "given"
    comments: tuple = field(default=())

    @classmethod
    def single(cls, ntf: NoiseTransfer, mount: str = "fl", seat: str = SINGLE_SEAT) -> NtfMatrix:
        """One path, from ``mount`` to ``seat``."""
        return cls((seat,), (mount,), {(seat, mount): ntf}, ntf.source, ntf.comments)

    def __call__(self, frequency_hz) -> np.ndarray:
        """``(F, seats, mounts)``: every path's complex NTF [Pa/N] at ``frequency_hz``."""
        f = np.asarray(frequency_hz, dtype=float)
        out = np.empty((f.size, len(self.seats), len(self.mounts)), dtype=complex)
        for s, seat in enumerate(self.seats):
            for m, mount in enumerate(self.mounts):
                out[:, s, m] = self.paths[seat, mount](f)
        return out

    @property
    def has_phase(self) -> bool:
        return all(p.has_phase for p in self.paths.values())

    @property
    def synthetic(self) -> bool:
        return any("synthetic" in c.lower() for c in self.comments) or any(p.synthetic for p in self.paths.values())

    def select(self, seats) -> NtfMatrix:
        """The paths to ``seats`` only (all when empty), in the order given."""
        if not seats:
            return self
        for seat in seats:
            if seat not in self.seats:
                raise unknown_name_error("seat", str(seat), self.seats, f"NTF {self.source}")
        keep = {(s, m): p for (s, m), p in self.paths.items() if s in seats}
        return dataclasses.replace(self, seats=tuple(seats), paths=keep)

    def minimum_phase(self) -> NtfMatrix:
        """Every path with the minimum phase of its magnitude (no transport delay: the canceller's worst case)."""
        return dataclasses.replace(self, paths={k: p.minimum_phase() for k, p in self.paths.items()})

    def coverage(self, f_low: float, f_high: float) -> float:
        """The least fraction of ``[f_low, f_high]`` a path's file covers."""
        return min(p.coverage(f_low, f_high) for p in self.paths.values())

    def knots(self, f_low: float, f_high: float) -> np.ndarray:
        """Every path's frequencies inside ``(f_low, f_high)``."""
        return np.unique(np.concatenate([p.knots(f_low, f_high) for p in self.paths.values()]))

    def to_dict(self) -> dict:
        """``source``, ``synthetic``, ``seats``, ``mounts`` and per path its range, points and transport delay."""
        return {
            "source": Path(self.source).name,
            "ntf_path": self.source,
            "synthetic": self.synthetic,
            "seats": list(self.seats),
            "mounts": list(self.mounts),
            "phase": "given" if all(p.phase_model == "given" for p in self.paths.values()) else "minimum",
            "paths": {
                f"{mount}-{seat}": {
                    "range_hz": list(p.range_hz),
                    "points": len(p.frequency_hz),
                    "transport_delay_ms": 1e3 * p.transport_delay_s,
                }
                for (seat, mount), p in self.paths.items()
            },
            "outside_range": "rolls off at 40 dB/decade, the phase continued with the transport delay",
        }


def load_ntf_matrix(path: str | Path) -> NtfMatrix:
    """Read the car's NTFs: a long CSV, a folder of ``<mount>-<seat>.csv`` or one single-path file (see the module
    docstring).

    Raises
    ------
    InputError
        Naming the file, line or path: a bad header or cell (as :func:`~quartercar.acoustics.load_ntf`), an
        unknown mount, a file in the folder not named ``<mount>-<seat>.csv``, a seat missing a mount the others
        have, paths without phase on more than one mount.
    """
    path = Path(path)
    if path.is_dir():
        matrix = _from_folder(path)
    else:
        text, cells, form = read_header(path, (*LONG_FORMS, *NTF_FORMS))
        if "seat" not in form:
            return NtfMatrix.single(load_ntf(path))
        matrix = _from_long(path, text, cells, form)
    if len(matrix.mounts) > 1 and not matrix.has_phase:
        missing = sorted(f"{m}-{s}" for (s, m), p in matrix.paths.items() if not p.has_phase)
        raise InputError(
            f"{path}: the paths {', '.join(missing)} have a magnitude only; the seat's pressure adds the mounts' "
            "contributions with their relative phases, so every path needs its phase (phase_deg, or real and imag)"
        )
    return matrix


def _check_mount(mount: str, where: str) -> str:
    if mount not in MOUNTS:
        raise unknown_name_error("mount", mount, MOUNTS, where)
    return mount


def _from_long(path: Path, text: str, cells: dict, form: tuple) -> NtfMatrix:
    from ..metrics.measurements import read_csv_columns

    numeric = form[2:]
    read, lines = read_csv_columns(path, [cells[r] for r in numeric], text_columns=[cells["seat"], cells["mount"]])
    seats, mounts = read[cells["seat"]], read[cells["mount"]]
    groups: dict[tuple[str, str], list[int]] = {}
    for row, (seat, mount) in enumerate(zip(seats, mounts)):
        _check_mount(mount, f"{path}, line {lines[row]}")
        groups.setdefault((seat, mount), []).append(row)
    header = tuple(cells[r] for r in form)
    comments = comments_of(text)
    paths = {}
    for (seat, mount), rows in groups.items():
        columns = {role: read[cells[role]][rows] for role in numeric}
        where = f"{path} (seat {seat}, mount {mount})"
        paths[seat, mount] = transfer_from_columns(where, columns, [lines[r] for r in rows], numeric, header, comments)
    return _matrix(paths, str(path), comments)


def _from_folder(folder: Path) -> NtfMatrix:
    files = sorted(folder.glob("*.csv"))
    if not files:
        raise InputError(f"NTF folder '{folder}' holds no .csv file (one per path, named <mount>-<seat>.csv)")
    paths = {}
    for file in files:
        mount, dash, seat = file.stem.partition("-")
        if not dash or not seat:
            raise InputError(f"{file}: a path's file is named <mount>-<seat>.csv (fl-driver.csv), got '{file.name}'")
        paths[seat, _check_mount(mount, str(file))] = load_ntf(file)
    return _matrix(paths, str(folder), tuple(c for p in paths.values() for c in p.comments))


def _matrix(paths: dict, source: str, comments: tuple) -> NtfMatrix:
    seats = tuple(dict.fromkeys(s for s, _ in paths))
    mounts = tuple(m for m in MOUNTS if any(k[1] == m for k in paths))
    for seat in seats:
        missing = [m for m in mounts if (seat, m) not in paths]
        if missing:
            raise InputError(
                f"{source}: seat '{seat}' has no path from mount {', '.join(missing)}, which other seats have: every "
                "seat needs the same mounts"
            )
    return NtfMatrix(seats, mounts, paths, source, comments)
