"""Answers in the user's terms (issue 32): what the model assumes said where it matters, in the user's units."""

import pytest

from quartercar import Case
from quartercar.cli import main
from quartercar.specs.controllers import LqgSpec, LqrSpec, MpcSpec, SemiActiveSpec
from quartercar.studies.sensitivity import gains_setting


@pytest.mark.parametrize(
    "controller, expected",
    [
        (None, "none (no designed feedback)"),
        (LqrSpec(), "redesigned per point"),
        (LqgSpec(), "redesigned per point"),
        (MpcSpec(), "redesigned per point"),
        (SemiActiveSpec(kind="skyhook"), "as given (no design)"),
    ],
)
def test_the_gains_are_said_only_for_a_designed_law(controller, expected):
    case = Case("lfm") if controller is None else Case("lfm", controller=controller)
    assert gains_setting(case, False) == expected


def test_a_passive_cars_sensitivity_report_says_nothing_of_lqr_gains(tmp_path):
    out = tmp_path / "s"
    assert main(["sensitivity", "--model", "lfm", "--parameters-varied", "sprung_mass", "--out", str(out)]) == 0
    assert "LQR gains" not in (out / "report.md").read_text()
    active = tmp_path / "a"
    argv = ["sensitivity", "--model", "lfm", "--controller", "lqr", "--parameters-varied", "sprung_mass"]
    assert main([*argv, "--out", str(active)]) == 0
    assert "LQR gains redesigned per point" in (active / "report.md").read_text()


def test_the_noise_table_says_the_rnc_reduction_is_a_weighted():
    from quartercar.acoustics import EXAMPLE_NTF
    from quartercar.report.noise import noise_frame
    from quartercar.studies.noise import interior_noise

    frame = noise_frame({"P-LFM": interior_noise(Case("lfm"), ntf=EXAMPLE_NTF)})
    assert "RNC 0-500 [dB(A)]" in frame.columns and not any(c.startswith("RNC") and "[dB]" in c for c in frame)


def test_a_crg_runs_header_names_its_track(tmp_path):
    import numpy as np
    from pyopencrg import generate

    from quartercar.report.bands import _road_text
    from quartercar.specs import RoadSpec

    path = tmp_path / "block.crg"
    generate.from_function(lambda u, v: 0.002 * np.sin(u) + 0 * v, 40.0, 3.0, 0.01, 0.05).save(str(path), fmt="KDBI")
    road = RoadSpec(method="profile", profile=str(path), track_v_m=0.9, track_start_m=2.0, speed_mps="30 km/h")
    text = _road_text(Case("lfm", road=road))
    assert "profile block.crg on the track v = 0.9 m from u = 2 m" in text and "tire contact" in text


def _tire_warnings(run):
    import warnings

    from quartercar.metrics.validity import LinearTireWarning

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        value = run()
    return value, [str(w.message) for w in caught if issubclass(w.category, LinearTireWarning)]


def test_the_linear_tire_is_said_to_fail_where_the_wheel_would_lift_off():
    """Issue 32: the dynamic tire load's RMS above a third of the static load warns (exact: over 0-500 Hz, the same
    number the band integral gives; time: over the record, with the share of samples in lift-off)."""
    from quartercar.metrics.validity import static_tire_load
    from quartercar.specs import RoadSpec
    from quartercar.specs.run import RunSpec

    rough = Case("hfm-rb", road=RoadSpec(road_class="F", speed_mps=30.0))
    stats, said = _tire_warnings(rough.bands)
    found = stats.settings["linear_tire"]
    static = static_tire_load(rough.parameters)
    assert static == pytest.approx((300.0 + 36.9) * 9.80665, rel=1e-12)
    assert found["ratio"] > 1 / 3 and found["tire_load_rms_N"] > stats.value("0-20", "tire_load")
    (text,) = said
    assert "exceeds a third of the static load 3.3 kN" in text and "exact, 0-500 Hz" in text
    smooth = Case("hfm-rb", road=RoadSpec(road_class="A", speed_mps=10.0))
    stats, said = _tire_warnings(smooth.bands)
    assert said == [] and "linear_tire" not in stats.settings
    simulated = rough.replace(run=RunSpec(6.0))
    result, said = _tire_warnings(simulated.simulate)
    load = result.steady("tire_load")
    share = float((load < -static).mean())
    assert share > 0 and f"{100 * share:.2g} % of the record's samples lift off" in said[0]
