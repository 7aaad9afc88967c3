"""The control-rate study: lines in closed form, matching, recommendation, detection on simulations."""

import pytest

from quartercar import InputError
from quartercar.cli import main
from quartercar.studies.control_rate import (
    ControlRateSettings,
    match_peaks,
    predicted_lines,
    recommend_rates,
    run_control_rate_study,
)


def test_lines_closed_form():
    lines = predicted_lines(250.0, {"ring": 94.6, "wheel": 13.6}, 500.0)
    freqs = sorted(round(l["frequency_hz"], 1) for l in lines)
    expected = sorted([94.6, 13.6, 155.4, 344.6, 236.4, 263.6, 405.4, 486.4])
    assert freqs == expected
    assert all(l["frequency_hz"] <= 500 for l in lines)
    k2 = [l for l in lines if l["k"] == 2]
    assert {(l["mode"], l["sign"]) for l in k2} == {("ring", "-"), ("wheel", "-")}


def test_matching_and_tolerance():
    lines = predicted_lines(100.0, {"ring": 94.6}, 300.0)
    peaks = [
        {"frequency_hz": 106.0, "psd": 1.0, "prominence_db": 10.0},
        {"frequency_hz": 150.0, "psd": 1.0, "prominence_db": 8.0},
    ]
    rows = match_peaks(peaks, lines)
    assert (
        rows[0]["matched"]
        and rows[0]["k"] == 2
        and rows[0]["sign"] == "-"
        and rows[0]["error_hz"] == pytest.approx(0.6)
    )
    assert not rows[1]["matched"]


def test_recommendation_rules():
    modes = {"body": (1.2, 0.35), "wheel": (13.6, 0.29), "ring": (94.7, 0.055)}
    rec = {r["rate_hz"]: r for r in recommend_rates([100, 200, 250, 1000], modes)}
    assert not rec[200]["recommended"] and "105.3 Hz lies 10.6 Hz from the ring mode" in rec[200]["reason"]
    assert rec[250]["recommended"] and not rec[250]["above_band"]
    assert rec[1000]["recommended"] and rec[1000]["above_band"]
    # a rate at twice the ring frequency puts 2 f_c - ... no: f_c - f_ring right on the ring mode
    assert not recommend_rates([189.4], modes)[0]["recommended"]


@pytest.fixture(scope="module")
def study():
    settings = ControlRateSettings(
        actuators=("ideal",), rates_hz=(100.0, 250.0, 1000.0), delays=("0", "period"), figure_rates=(100.0, 1000.0)
    )
    return run_control_rate_study("c-class", settings)


def test_detected_peaks_lie_on_predicted_lines(study):
    low = [c for c in study.cases if c.rate_hz == 100.0 and c.delay == "none"][0]
    assert len(low.matches) >= 5
    matched = [m for m in low.matches if m["matched"]]
    assert len(matched) >= 0.8 * len(low.matches)
    assert any(m["k"] >= 2 for m in matched)  # images beyond the first
    high = [c for c in study.cases if c.rate_hz == 1000.0 and c.delay == "none"][0]
    assert all(m["k"] == 0 for m in high.matches if m["matched"])  # only the ring itself in band


def test_band_metrics_fall_with_rate(study):
    frame = study.metrics_frame()
    ideal = frame[(frame.actuator == "ideal") & (frame.delay == "none")].sort_values("rate_hz")
    values = ideal["body_acc 50-500"].tolist()
    assert values[0] > values[1] > values[2]
    assert set(frame["delay"]) == {"none", "1 period"}
    delayed = frame[(frame.delay == "1 period") & (frame.rate_hz == 1000.0)]["delay_s"].iloc[0]
    assert delayed == pytest.approx(1e-3)


def test_the_recommendation_agrees_with_the_measured_table_at_every_delay(study):
    """A rate with clear lines but a delay that makes it the worst of the table (250 Hz, one period) is not
    recommended at that delay; every rate recommended at a delay has less 20-50 and 50-500 Hz body
    acceleration there than every rate the measured check refused."""
    rows = {r["rate_hz"]: r for r in study.recommendation}
    assert rows[250.0]["lines_clear"] and not rows[250.0]["per_delay"]["1 period"]["recommended"]
    frame = study.metrics_frame()
    for delay in ("none", "1 period"):
        table = frame[frame.delay == delay].set_index("rate_hz")
        good = study.recommended(delay)
        refused = [r for r, row in rows.items() if row["lines_clear"] and r not in good]
        limits = {band: study.settings.max_excess * study.continuous["ideal"][band] for band in ("20-50", "50-500")}
        for r in good:
            assert all(table.loc[r, f"body_acc {band}"] <= limit for band, limit in limits.items())
        for r in refused:
            assert any(table.loc[r, f"body_acc {band}"] > limit for band, limit in limits.items())
        if good and refused:
            assert max(table.loc[r, "body_acc 50-500"] for r in good) < min(
                table.loc[r, "body_acc 50-500"] for r in refused
            )
    assert study.recommended() == [r for r in rows if all(v["recommended"] for v in rows[r]["per_delay"].values())]


def test_invalid_rates_fail_before_running():
    with pytest.raises(InputError, match="above the plant rate"):
        run_control_rate_study("c-class", ControlRateSettings(rates_hz=(1000.0, 30000.0)))


def test_cli_control_rate(tmp_path, capsys):
    out = tmp_path / "rates"
    code = main(
        [
            "control-rate",
            "--model",
            "hfm-rb",
            "--actuator",
            "first-order",
            "--rates",
            "100,500",
            "--delays",
            "0",
            "--workers",
            "1",
            "--out",
            str(out),
        ]
    )
    assert code == 0
    assert "Recommended (of 2 rates from 100 to 500 Hz, exact): for every delay studied" in capsys.readouterr().out
    for name in (
        "report.html",
        "report.md",
        "control_rate.json",
        "control_rate_peaks.csv",
        "control_rate_metrics.csv",
        "control_rate_recommendation.csv",
        "control_rate_metrics.png",
        "control_rate_psd_first_order_none.png",
    ):
        assert (out / name).is_file(), name
    assert main(["control-rate", "--rates", "100,abc", "--out", str(tmp_path / "x")]) == 2
    assert main(["control-rate", "--rates", "30000", "--out", str(tmp_path / "y")]) == 2
    assert "above the plant rate" in capsys.readouterr().err


def test_the_dense_default_recommends_ranges_of_rates_per_delay():
    """The 200 rates 10 kHz / N (N = 2 ... 201), exact, at one actuator and delay: the recommendation is the runs of
    consecutive recommended rates, and every rate inside a range is recommended."""
    from quartercar.studies.control_rate import rate_ranges

    settings = ControlRateSettings(actuators=("first-order",), delays=("0",), figure_rates=(1000.0,))
    rates = settings.rate_list()
    assert len(rates) == 200 and rates[0] == pytest.approx(10000.0 / 201) and rates[-1] == pytest.approx(5000.0)
    study = run_control_rate_study(None, settings)
    ranges = study.ranges("none")
    assert ranges and ranges == rate_ranges(rates, [r["recommended"] for r in study.recommendation])
    flags = {r["rate_hz"]: r["recommended"] for r in study.recommendation}
    for low, high in ranges:
        assert all(flags[r] for r in rates if low <= r <= high)
    assert study.to_dict()["recommended_ranges_hz"]["none"] == [list(r) for r in ranges]


@pytest.mark.numerics  # an oracle cross-check or exact identity: rerun under other BLAS kernels (.ci/run)
def test_the_car_s_control_rate_study_weighs_the_seat_with_its_own_exact_tables(tmp_path, capsys):
    """``control-rate --vehicle car``: every rate's table is the car's own exact digital loop (the harmonic form),
    the references its continuous loop and the passive car, all at the seat; the report says so."""
    import json
    import warnings

    from quartercar import Case
    from quartercar.errors import RoadModelWarning
    from quartercar.specs import LqrSpec

    out = tmp_path / "car-rates"
    argv = ["control-rate", "--vehicle", "car", "--actuator", "ideal", "--rates", "250,1000", "--delays", "0"]
    assert main([*argv, "--workers", "1", "--out", str(out)]) == 0
    assert "Recommended (of 2 rates from 250 to 1000 Hz, exact)" in capsys.readouterr().out
    data = json.loads((out / "control_rate.json").read_text())
    assert data["output"] == "seat_acc" and "continuous_loop_seat_acc" in data
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RoadModelWarning)
        car = Case("hfm-rb", vehicle="car", controller=LqrSpec())
        for row in data["cases"]:
            exact = car.with_value("loop.control_rate_hz", row["rate_hz"]).bands("sampled")
            assert row["statistics"]["bands"]["50-500"]["seat_acc"] == exact.value("50-500", "seat_acc")
        continuous = car.bands("continuous").value("50-500", "seat_acc")
    assert data["continuous_loop_seat_acc"]["ideal"]["50-500"] == continuous
    assert "corners on the whole car" in (out / "report.md").read_text()
    assert "seat acceleration" in (out / "report.md").read_text()
