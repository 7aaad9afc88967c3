"""Validation: the roughness fit recovers a known road, and the comparison shows model-form error."""

import json
from pathlib import Path

import pytest

from quartercar import build_model, get_parameter_set
from quartercar.cli import main
from quartercar.control import PassiveController
from quartercar.engine.loop import simulate_loop
from quartercar.metrics.measurements import Measurement, load_measurement
from quartercar.road.roughness import RoadRoughness
from quartercar.road.synthesis import white_velocity_road
from quartercar.specs.run import LoopSettings
from quartercar.studies.validation import ValidationSettings, validate

DATA = Path(__file__).parents[2] / "examples" / "data" / "synthetic_measurement.csv"
TRUE_GD_N0 = 8.0e-5  # examples/make_synthetic_measurement.py


def test_fit_recovers_the_roughness_of_the_same_model():
    """No model-form error: a record simulated by the compared model itself. The fit averages 180 log bins
    (5-50 Hz at 0.25 Hz) of a Welch estimate with ~36 degrees of freedom: per bin a log-scatter of
    sqrt(2/36) = 0.24, over ~90 independent bins (Hann overlap) 0.025; 8 % is about 3 sigma. The
    log-chi-square bias (-2.8 %) is removed by the fit."""
    p = get_parameter_set("test-vehicle-front")
    level = RoadRoughness(3.0e-4, 30 / 3.6, "known")
    road = white_velocity_road(level, 420_000, 1e-4, seed=5)
    run = simulate_loop(
        build_model("hfm-rb", p), PassiveController(), road, LoopSettings(1000.0), outputs=["wheel_acc", "body_acc"]
    )
    record = Measurement(
        {"wheel": run.signals["wheel_acc"][20_000:], "body": run.signals["body_acc"][20_000:]}, 10_000.0, "simulated"
    )
    result = validate(record, p, ValidationSettings(speed_mps=30 / 3.6, seed=9))
    assert result.fitted_gd_n0 == pytest.approx(3.0e-4, rel=0.08)
    for channel in ("wheel", "body"):
        for band in ("0-20", "20-50", "50-100"):
            assert abs(result.band_errors_db[channel][band]) < 0.6, (channel, band)


def test_synthetic_record_fit_and_honest_model_form_error():
    m = load_measurement(DATA, {"wheel": "wheel_g", "body": "body_g"}, time_column="time_s", units="g")
    result = validate(m, "test-vehicle-front", ValidationSettings(speed_mps=30 / 3.6))
    # The record's vehicle has tire damping and a top-mount mass the model lacks: the fit carries that
    # model-form error (measured 3 %); 10 % is the stated tolerance.
    assert result.fitted_gd_n0 == pytest.approx(TRUE_GD_N0, rel=0.10)
    assert result.equivalent_class == "B"
    # The sensor noise floor (0.01 m/s^2) dominates the measured body acceleration above 100 Hz: the model,
    # which has no noise, is tens of dB lower there, and the report says so rather than hiding it.
    assert result.band_errors_db["body"]["100-500"] < -20
    assert abs(result.band_errors_db["body"]["0-20"]) < 1.0
    assert result.peaks["wheel"]["measured_hz"] == pytest.approx(result.peaks["wheel"]["simulated_hz"], abs=1.0)


def test_cli_validate(tmp_path, capsys):
    out = tmp_path / "val"
    code = main(
        [
            "validate",
            "--measured",
            str(DATA),
            "--wheel-column",
            "wheel_g",
            "--body-column",
            "body_g",
            "--time-column",
            "time_s",
            "--units",
            "g",
            "--speed-kmh",
            "30",
            "--out",
            str(out),
        ]
    )
    assert code == 0 and "fitted G_d(n0)" in capsys.readouterr().out
    data = json.loads((out / "validation.json").read_text())
    assert data["fitted_gd_n0"] == pytest.approx(TRUE_GD_N0, rel=0.1) and data["fitted_gd_n0_unit"] == "m^3"
    assert set(data["band_errors_db"]["wheel"]) == {"0-20", "20-50", "50-100", "100-500"}
    for name in ("report.html", "report.md", "validation_metrics.csv", "validation_wheel.png", "validation_body.png"):
        assert (out / name).is_file()
    code = main(
        [
            "validate",
            "--measured",
            str(DATA),
            "--wheel-column",
            "wheel",
            "--body-column",
            "body_g",
            "--time-column",
            "time_s",
            "--out",
            str(tmp_path / "x"),
        ]
    )
    assert code == 2 and "did you mean 'wheel_g'" in capsys.readouterr().err
    code = main(
        [
            "validate",
            "--measured",
            str(DATA),
            "--wheel-column",
            "wheel_g",
            "--body-column",
            "body_g",
            "--time-column",
            "time_s",
            "--fit-band",
            "50,5",
            "--out",
            str(tmp_path / "y"),
        ]
    )
    assert code == 2 and "f_low < f_high" in capsys.readouterr().err


def test_study_links_the_validation(tmp_path):
    assert main(["study", "--analytic-only", "--out", str(tmp_path / "s"), "--validation", "../val/report.html"]) == 0
    assert "../val/report.html" in (tmp_path / "s" / "report.html").read_text()


def test_units_from_the_column_names_give_the_same_fit_and_are_recorded(tmp_path, capsys):
    """The shipped record's columns are wheel_g and body_g: without --units the suffix gives g, and the
    fit is the one of the test with --units g (within its 10 % tolerance of the true roughness)."""
    argv = ["validate", "--measured", str(DATA), "--wheel-column", "wheel_g", "--body-column", "body_g"]
    argv += ["--time-column", "time_s", "--speed", "30km/h"]
    assert main([*argv, "--out", str(tmp_path / "a")]) == 0
    data = json.loads((tmp_path / "a" / "validation.json").read_text())
    assert data["units"] == {"wheel": "g", "body": "g"}
    assert data["fitted_gd_n0"] == pytest.approx(TRUE_GD_N0, rel=0.1)
    assert data["synthetic_record"] is True
    assert data["sensor_noise_floor_psd"]["body"]["unit"] == "(m/s^2)^2/Hz"
    report = (tmp_path / "a" / "report.md").read_text()
    assert "This record is SYNTHETIC" in report and "sensor-noise floor" in report
    metrics = (tmp_path / "a" / "validation_metrics.csv").read_text().splitlines()
    assert any(line.startswith("body,100-500") and line.endswith("True") for line in metrics)  # noise, not model
    renamed = tmp_path / "plain.csv"
    renamed.write_text(DATA.read_text().replace("wheel_g,body_g", "wheel,body"))
    argv = ["validate", "--measured", str(renamed), "--wheel-column", "wheel", "--body-column", "body"]
    assert main([*argv, "--time-column", "time_s", "--speed", "30km/h", "--out", str(tmp_path / "b")]) == 2
    assert "pass --units g or --units m/s2" in capsys.readouterr().err


def test_the_measured_speed_is_required_and_takes_units(tmp_path, capsys):
    argv = ["validate", "--measured", str(DATA), "--wheel-column", "wheel_g", "--body-column", "body_g"]
    argv += ["--time-column", "time_s", "--figures", "none"]
    assert main([*argv, "--out", str(tmp_path / "none")]) == 2
    err = capsys.readouterr().err
    assert "speed is not given: pass --speed" in err and not (tmp_path / "none").exists()
    missing = ["validate", "--measured", str(tmp_path / "nope.csv"), "--wheel-column", "w", "--body-column", "b"]
    assert main([*missing, "--out", str(tmp_path / "n")]) == 2  # the file's error comes first
    assert "nope.csv" in capsys.readouterr().err
    fits = {}
    for name, speed in (
        ("kmh", ["--speed", "30km/h"]),
        ("ms", ["--speed", "8.3333333"]),
        ("alias", ["--speed-kmh", "30"]),
    ):
        assert main([*argv, *speed, "--out", str(tmp_path / name)]) == 0
        fits[name] = json.loads((tmp_path / name / "validation.json").read_text())["fitted_gd_n0"]
    assert fits["kmh"] == pytest.approx(fits["alias"], rel=1e-12) and fits["kmh"] == pytest.approx(fits["ms"], rel=1e-6)


def test_band_rms_measured_against_model_with_the_records_interval():
    """Issue 32: validation.json's band_rms per band and channel; the model value is the exact band RMS at the
    fitted roughness; the 95 % interval narrows as 1 / sqrt(T) (chi-square with 2 B_e T degrees of freedom: four
    times the record, half the half-width to first order); the synthetic record's wheel lies inside in 0-20 Hz."""
    from quartercar import Case
    from quartercar.analysis.bands import analytic_band_statistics
    from quartercar.specs import RoadSpec
    from quartercar.studies.validation import band_rms

    m = load_measurement(DATA, {"wheel": "wheel_g", "body": "body_g"}, time_column="time_s", units="g")
    result = validate(m, "test-vehicle-front", ValidationSettings(speed_mps=30 / 3.6))
    rms = result.to_dict()["band_rms"]
    assert set(rms) == {"0-20", "20-50", "50-500"} and set(rms["0-20"]) == {"wheel", "body"}
    for band, channels in rms.items():
        for values in channels.values():
            assert values["model_low"] < values["model"] < values["model_high"]
    wheel = rms["0-20"]["wheel"]
    assert wheel["model_low"] <= wheel["measured"] <= wheel["model_high"]
    case = Case(
        "hfm-rb", "test-vehicle-front", road=RoadSpec(road_class=None, gd_n0=result.fitted_gd_n0, speed_mps=30 / 3.6)
    )
    exact = analytic_band_statistics(case.system(), case.roughness, {"0-20": ("wheel_acc",)}, {"0-20": (0.0, 20.0)})
    assert wheel["model"] == pytest.approx(exact.value("0-20", "wheel_acc"), rel=1e-9)
    f, spectrum = result.measured.frequency_hz, result.measured
    names = {"wheel": "wheel_acc", "body": "body_acc"}
    short, long = (band_rms(case, names, f, spectrum, T)["20-50"]["body"] for T in (60.0, 240.0))
    half = [(r["model_high"] - r["model_low"]) / 2 for r in (short, long)]
    assert half[1] / half[0] == pytest.approx(0.5, rel=0.02)  # the second-order term of chi^2's quantiles: < 2 %


@pytest.mark.numerics  # an oracle cross-check or exact identity: rerun under other BLAS kernels (.ci/run)
def test_a_corner_of_the_whole_car_is_validated_against_that_corner_of_the_car(tmp_path, capsys):
    """A record simulated by the car itself at its front-left corner (class-C-like G_d = 3e-4 m^3 at 30 km/h, 38 s
    after the start-up): validated against that corner of the car, the fit recovers the road within 8 % (the
    corner test's statistics: ~90 independent log bins of a 36-degree Welch estimate, 3 sigma), the band errors
    stay within the corner test's 0.6 dB, and the model's band RMS is the car's own exact value at the fitted road.
    Through the command line: --vehicle car --corner fl, said in the report's title."""
    import warnings

    import numpy as np

    from quartercar import Case
    from quartercar.errors import RoadModelWarning
    from quartercar.specs import RoadSpec, RunSpec

    speed = 30 / 3.6
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RoadModelWarning)
        car = Case(
            "hfm-rb",
            vehicle="car",
            road=RoadSpec(road_class=None, gd_n0=3.0e-4, speed_mps=speed),
            run=RunSpec(40.0, 0.0, 5, ("fl_wheel_acc", "fl_body_acc")),
        )
        run = car.simulate()
        skip = 20_000  # 2 s of start-up
        record = Measurement(
            {"wheel": run.signals["fl_wheel_acc"][skip:], "body": run.signals["fl_body_acc"][skip:]},
            run.sample_rate_hz,
            "simulated",
        )
        settings = ValidationSettings(speed_mps=speed, seed=9, vehicle="car", corner="fl")
        result = validate(record, "c-class-car", settings)
        assert result.fitted_gd_n0 == pytest.approx(3.0e-4, rel=0.08)
        for channel in ("wheel", "body"):
            for band in ("0-20", "20-50", "50-100"):
                assert abs(result.band_errors_db[channel][band]) < 0.6, (channel, band)
        fitted = car.replace(road=car.road.replace(gd_n0=result.fitted_gd_n0))
        exact = fitted.bands().value("50-500", "fl_body_acc")
    assert result.to_dict()["band_rms"]["50-500"]["body"]["model"] == pytest.approx(exact, rel=1e-12)

    csv = tmp_path / "corner.csv"
    t = np.arange(record.channels["wheel"].size) / record.sample_rate_hz
    columns = np.column_stack([t, record.channels["wheel"], record.channels["body"]])
    np.savetxt(csv, columns, delimiter=",", header="time,wheel_ms2,body_ms2", comments="")
    out = tmp_path / "validation"
    argv = ["validate", "--measured", str(csv), "--wheel-column", "wheel_ms2", "--body-column", "body_ms2"]
    argv += ["--speed", "30km/h", "--vehicle", "car", "--corner", "fl", "--seed", "9", "--out", str(out)]
    assert main(argv) == 0
    data = json.loads((out / "validation.json").read_text())
    assert data["settings"]["vehicle"] == "car" and data["settings"]["corner"] == "fl"
    assert data["fitted_gd_n0"] == pytest.approx(result.fitted_gd_n0, rel=1e-9)
    assert "the fl corner of the whole car" in (out / "report.md").read_text()
    capsys.readouterr()
    assert main([*argv[:-2], "--parameters", "c-class", "--out", str(tmp_path / "bad")]) == 2
    assert "a corner's parameter set; a car needs a car" in capsys.readouterr().err
