"""Measured-data loaders, resampling and PSD confidence bounds; every bad file explained."""

import numpy as np
import pytest
import scipy.io

from quartercar import InputError, ParameterWarning
from quartercar.metrics.measurements import G, load_measurement, psd_with_confidence, resample

COLUMNS = {"wheel": "w", "body": "b"}


def _csv(tmp_path, rows, header="t,w,b", name="m.csv"):
    path = tmp_path / name
    path.write_text(header + "\n" + "\n".join(rows) + "\n")
    return path


def test_csv_with_time_and_units(tmp_path):
    t = np.arange(200) / 100.0
    path = _csv(tmp_path, [f"{a},{0.5 * np.sin(a)},{0.1}" for a in t])
    m = load_measurement(path, COLUMNS, time_column="t", units="g")
    assert m.sample_rate_hz == pytest.approx(100.0)
    np.testing.assert_allclose(m.channels["wheel"], 0.5 * np.sin(t) * G)
    m2 = load_measurement(path, COLUMNS, sample_rate_hz=100.0, units="m/s2")
    np.testing.assert_allclose(m2.channels["body"], 0.1)


def test_semicolon_csv_and_comment_lines(tmp_path):
    path = tmp_path / "m.csv"
    path.write_text("# exported by a logger\nt;w;b\n0;1;2\n0.01;1;2\n0.02;1;2\n")
    assert load_measurement(path, COLUMNS, time_column="t", units="m/s2").sample_rate_hz == pytest.approx(100.0)


@pytest.mark.parametrize(
    "rows, message",
    [
        (["0,1,2", "0.01,x,2"], r"line 3, column 'w': 'x' is not a number"),
        (["0,1,2", "0.01,nan,2"], r"line 3, column 'w': nan \(NaN and inf"),
        (["0,1,2", "0.01,1,inf"], r"line 3, column 'b': inf"),
        (["0,1,2", "0.01,1,2", "0.01,1,2"], "time is duplicated at line 4"),
        (["0,1,2", "0.02,1,2", "0.01,1,2"], "time is decreasing at line 4"),
        (["0,1,2", "0.01,1,2", "0.02,1,2", "0.05,1,2"], "irregular sampling at line 5"),
        (["0,1,2"], "fewer than 2 data lines"),
    ],
)
def test_bad_csv_files_name_file_line_and_column(tmp_path, rows, message):
    path = _csv(tmp_path, rows)
    with pytest.raises(InputError, match=message) as info:
        load_measurement(path, COLUMNS, time_column="t", units="m/s2")
    assert str(path) in str(info.value)


def test_missing_column_suggests(tmp_path):
    path = _csv(tmp_path, ["0,1,2", "0.01,1,2"], header="time,wheel_acc,body_acc")
    with pytest.raises(InputError, match="unknown column 'wheel_ac'.*did you mean 'wheel_acc'"):
        load_measurement(path, {"wheel": "wheel_ac", "body": "body_acc"}, time_column="time", units="m/s2")


def test_other_errors(tmp_path):
    with pytest.raises(InputError, match="does not exist"):
        load_measurement(tmp_path / "none.csv", COLUMNS, time_column="t", units="m/s2")
    path = _csv(tmp_path, ["0,1,2", "0.01,1,2"])
    with pytest.raises(InputError, match="exactly one of a time column and a sample rate"):
        load_measurement(path, COLUMNS, units="m/s2")
    with pytest.raises(InputError, match="did you mean 'g'"):
        load_measurement(path, COLUMNS, time_column="t", units="gs")
    (tmp_path / "empty.csv").write_text("")
    with pytest.raises(InputError, match="empty"):
        load_measurement(tmp_path / "empty.csv", COLUMNS, sample_rate_hz=10.0, units="m/s2")
    (tmp_path / "bin.csv").write_bytes(b"\xff\xfe\x00\x01")
    with pytest.raises(InputError, match="not a text"):
        load_measurement(tmp_path / "bin.csv", COLUMNS, sample_rate_hz=10.0, units="m/s2")


def test_mat_files(tmp_path):
    t = np.arange(500) / 250.0
    path = tmp_path / "m.mat"
    scipy.io.savemat(path, {"t": t, "w": np.sin(t), "b": np.cos(t)})
    m = load_measurement(path, COLUMNS, time_column="t", units="m/s2")
    assert m.sample_rate_hz == pytest.approx(250.0) and m.channels["wheel"].size == 500
    scipy.io.savemat(path, {"t": t, "w": np.r_[np.sin(t[:-1]), np.nan], "b": np.cos(t)})
    with pytest.raises(InputError, match="variable 'w', element 500"):
        load_measurement(path, COLUMNS, time_column="t", units="m/s2")
    scipy.io.savemat(path, {"t": t, "wheel": np.sin(t), "b": np.cos(t)})
    with pytest.raises(InputError, match="unknown variable 'w' in .*allowed: b, t, wheel"):
        load_measurement(path, COLUMNS, time_column="t", units="m/s2")
    (tmp_path / "bad.mat").write_text("not matlab")
    with pytest.raises(InputError, match="not a readable MATLAB file"):
        load_measurement(tmp_path / "bad.mat", COLUMNS, sample_rate_hz=10.0, units="m/s2")


def test_resampling_keeps_a_sine(rng):
    from quartercar.metrics.measurements import Measurement

    fs = 1000.0
    t = np.arange(20_000) / fs
    m = Measurement({"x": 2.0 * np.sin(2 * np.pi * 37.0 * t) + 0.3 * t}, fs, "test")
    r = resample(m, 1024.0)
    assert r.sample_rate_hz == 1024.0 and r.channels["x"].size == 20_480
    core = r.channels["x"][500:-500]  # away from the filter's edges; the linear trend is removed
    assert np.sqrt(np.mean(core**2)) == pytest.approx(2.0 / np.sqrt(2), rel=2e-3)


def test_confidence_bounds_cover_the_truth(rng):
    """White noise of variance s2 at fs has PSD 2 s2 / fs; ~90 % of the bins' bounds contain it."""
    fs, s2 = 1024.0, 0.7
    x = rng.standard_normal(int(60 * fs)) * np.sqrt(s2)
    spectrum, bounds = psd_with_confidence({"x": x}, fs, resolution_hz=0.5, confidence=0.9)
    truth = 2 * s2 / fs
    inside = (bounds["lower"]["x"][1:-1] <= truth) & (truth <= bounds["upper"]["x"][1:-1])
    assert np.mean(inside) == pytest.approx(0.9, abs=0.04)
    assert spectrum.resolution_hz == pytest.approx(0.5)
    with pytest.raises(InputError, match="only .* Welch segments"):
        psd_with_confidence({"x": x[:2048]}, fs, resolution_hz=0.25)


def test_units_come_from_the_column_suffix_or_the_flag(tmp_path):
    path = tmp_path / "m.csv"
    path.write_text("t,wheel_g,body_ms2\n0,1,1\n0.01,1,1\n0.02,1,1\n")
    m = load_measurement(path, {"wheel": "wheel_g", "body": "body_ms2"}, time_column="t")
    assert m.units == {"wheel": "g", "body": "m/s2"}
    assert m.channels["wheel"][0] == pytest.approx(9.80665) and m.channels["body"][0] == 1.0
    with pytest.warns(ParameterWarning, match="column 'body_ms2' says m/s2 by its name, but --units g was given"):
        explicit = load_measurement(path, {"wheel": "wheel_g", "body": "body_ms2"}, time_column="t", units="g")
    assert explicit.channels["body"][0] == pytest.approx(9.80665)
    path.write_text("t,wheel,body\n0,1,1\n0.01,1,1\n0.02,1,1\n")
    with pytest.raises(InputError, match=r"m.csv: the unit of column 'wheel' is not known: pass --units g"):
        load_measurement(path, {"wheel": "wheel", "body": "body"}, time_column="t")
