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
