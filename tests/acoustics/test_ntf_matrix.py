"""The car's NTF matrix from disk (``quartercar.acoustics.ntf_matrix``): the packaged synthetic example against the
formula that made it, the long CSV, real/imag and folder forms alike, and every refusal naming what is wrong."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

from quartercar import InputError
from quartercar.acoustics.ntf import load_ntf
from quartercar.acoustics.ntf_matrix import EXAMPLE_CAR_NTF, NtfMatrix, load_ntf_matrix

ROOT = Path(__file__).resolve().parents[2]


def _example_formula():
    sys.path.insert(0, str(ROOT / "tools"))
    try:
        import make_example_car_ntf
    finally:
        sys.path.pop(0)
    return make_example_car_ntf


def test_the_example_is_labelled_synthetic_and_is_its_formula():
    """The four seats and four mounts, labelled synthetic, each path the modal sum that
    tools/make_example_car_ntf.py writes: at the file's own points to its 6 significant digits (magnitude, 5e-6
    relative) and 4 decimals of a degree (phase), between them within linear interpolation's error of a resonance
    2 Hz apart (a few per cent near the sharpest peak)."""
    matrix = load_ntf_matrix(EXAMPLE_CAR_NTF)
    assert matrix.synthetic and matrix.has_phase
    assert matrix.seats == ("driver", "front-passenger", "rear-left", "rear-right")
    assert matrix.mounts == ("fl", "fr", "rl", "rr")
    formula = _example_formula()
    points = np.arange(20.0, 501.0, 2.0)
    for (seat, mount), path in matrix.paths.items():
        exact = formula.path(seat, mount, points)
        assert path.magnitude_at(points) == pytest.approx(np.abs(exact), rel=5e-6, abs=1e-12)
        angle = np.angle(path(points) / exact)
        assert np.max(np.abs(angle)) < np.radians(1e-4) * 1.01


def _long(tmp_path: Path, rows, header="seat,mount,frequency_hz,magnitude_pa_per_n,phase_deg") -> Path:
    file = tmp_path / "car.csv"
    file.write_text("# a test\n" + header + "\n" + "\n".join(rows) + "\n")
    return file


def _rows(seats=("driver", "rear-left"), mounts=("fl", "rr")):
    return [
        f"{s},{m},{f},{0.01 * (1 + i)},{-10 * f / 100}"
        for i, (s, m) in enumerate((s, m) for s in seats for m in mounts)
        for f in (20, 100, 500)
    ]


def test_long_real_imag_and_folder_forms_read_alike(tmp_path):
    """The same paths as magnitude and phase, as real and imaginary parts, and as a folder of ``<mount>-<seat>.csv``
    give the same complex NTFs (1e-12: the same numbers through cos/sin and back)."""
    long = load_ntf_matrix(_long(tmp_path, _rows()))
    assert long.seats == ("driver", "rear-left") and long.mounts == ("fl", "rr")
    f = np.array([20.0, 60.0, 300.0])
    complex_rows = []
    folder = tmp_path / "paths"
    folder.mkdir()
    for (seat, mount), path in long.paths.items():
        values = path(path.frequency_hz)
        complex_rows += [
            f"{seat},{mount},{fk:g},{float(v.real)!r},{float(v.imag)!r}" for fk, v in zip(path.frequency_hz, values)
        ]
        lines = [f"{fk:g},{float(v.real)!r},{float(v.imag)!r}" for fk, v in zip(path.frequency_hz, values)]
        (folder / f"{mount}-{seat}.csv").write_text("frequency_hz,real_pa_per_n,imag_pa_per_n\n" + "\n".join(lines))
    other = tmp_path / "other"
    other.mkdir()
    parts = load_ntf_matrix(_long(other, complex_rows, "seat,mount,frequency_hz,real_pa_per_n,imag_pa_per_n"))
    files = load_ntf_matrix(folder)
    for matrix in (parts, files):
        assert set(matrix.seats) == set(long.seats) and matrix.mounts == long.mounts
        assert matrix.select(long.seats)(f) == pytest.approx(long(f), rel=1e-12)


def test_one_path_file_is_the_front_left_mount_to_one_seat():
    single = load_ntf_matrix(ROOT / "src" / "quartercar" / "data" / "ntf" / "synthetic-strut-to-ear.csv")
    assert single.seats == ("ear",) and single.mounts == ("fl",)
    assert isinstance(NtfMatrix.single(load_ntf(single.source)), NtfMatrix)


@pytest.mark.parametrize(
    ("rows", "header", "message"),
    [
        (_rows(), "seat,mount,frequency_hz,magnitude_pa_per_n", "rr-driver.*magnitude only.*relative phases"),
        ([r.replace(",rr,", ",rx,") for r in _rows()], None, "unknown mount 'rx'.*line 6 .did you mean 'rr'"),
        (_rows()[:-3], None, "seat 'rear-left' has no path from mount rr"),
        (
            [r.replace(",500,", ",50,") if r.startswith("driver,fl,") else r for r in _rows()],
            None,
            r"seat driver, mount fl\), line 5: frequency 50 Hz does not increase",
        ),
        (
            [r.replace("driver,fl,100,", "driver,fl,100x,") for r in _rows()],
            None,
            "line 4, column 'frequency_hz': '100x' is not a number",
        ),
    ],
    ids=["magnitude-only", "unknown-mount", "missing-mount", "non-increasing", "text-cell"],
)
def test_bad_ntf_matrices_say_what_is_wrong(tmp_path, rows, header, message):
    file = _long(tmp_path, rows, header) if header else _long(tmp_path, rows)
    with pytest.raises(InputError, match=message):
        load_ntf_matrix(file)


def test_bad_folders_and_seats_say_what_is_wrong(tmp_path):
    with pytest.raises(InputError, match="holds no .csv file"):
        load_ntf_matrix(tmp_path)
    (tmp_path / "driver.csv").write_text("frequency_hz,magnitude_pa_per_n,phase_deg\n20,1,0\n30,1,0\n")
    with pytest.raises(InputError, match=r"named <mount>-<seat>.csv \(fl-driver.csv\), got 'driver.csv'"):
        load_ntf_matrix(tmp_path)
    with pytest.raises(InputError, match="does not exist"):
        load_ntf_matrix(tmp_path / "missing.csv")
    with pytest.raises(InputError, match="unknown seat 'drivr'.*did you mean 'driver'"):
        load_ntf_matrix(EXAMPLE_CAR_NTF).select(("drivr",))
