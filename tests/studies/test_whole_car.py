"""The study's section "The whole car": its numbers are the car's own exact band tables, the default coherence
is the isotropic one, the wheelbase's nulls are k v / (2 L), and the report writes the section."""

import warnings

import pytest

from quartercar import Case
from quartercar.errors import RoadModelWarning
from quartercar.specs import ActuatorSpec, LqrSpec
from quartercar.studies.whole_car import COHERENCES, run_whole_car


@pytest.fixture(scope="module")
def result():
    variants = {
        "P-HFM-RB": Case("hfm-rb"),
        "A-HFM-RB-AD1": Case("hfm-rb", controller=LqrSpec(), actuator=ActuatorSpec("first-order")),
    }
    return run_whole_car(variants)


@pytest.mark.numerics  # an oracle cross-check or exact identity: rerun under other BLAS kernels (.ci/run)
def test_the_section_s_car_is_the_built_in_car_with_the_study_s_corners(result):
    """On the C-class set the section's car is c-class-car itself (its corners are the C-class set's values), so
    its numbers are that car's band tables, exactly."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RoadModelWarning)
        passive = Case("hfm-rb", vehicle="car").bands()
        lqr = Case("hfm-rb", vehicle="car", controller=LqrSpec(), actuator=ActuatorSpec("first-order")).bands()
        corner = Case("hfm-rb").bands()
    for band in ("0-20", "20-50", "50-500"):
        assert result.seat["passive"]["car"][band] == passive.value(band, "seat_acc")
        assert result.seat["LQR"]["car"][band] == lqr.value(band, "seat_acc")
        assert result.seat["passive"]["quarter car"][band] == corner.value(band, "body_acc")
        assert result.ecs["LQR"]["bands"][band]["seat_acc"] == result.seat["LQR"]["car"][band]
    assert result.coherence["isotropic"]["seat_acc"] == result.seat["passive"]["car"]  # the default model
    assert list(result.coherence) == list(COHERENCES)


def test_the_wheelbase_filter_s_nulls(result):
    wb = result.wheelbase
    assert wb["delay_s"] == pytest.approx(wb["wheelbase_m"] / wb["speed_mps"], rel=1e-15)
    step = wb["speed_mps"] / (2 * wb["wheelbase_m"])
    assert wb["nulls_hz"] == pytest.approx([k * step for k in range(1, len(wb["nulls_hz"]) + 1)], rel=1e-12)
    assert wb["nulls_hz"][-1] <= 30.0 < wb["nulls_hz"][-1] + step


def test_the_report_writes_the_section(result, tmp_path):
    from quartercar.report.document import Document
    from quartercar.report.output import OutputDirectory
    from quartercar.report.whole_car import add_whole_car, whole_car_sentence

    out = OutputDirectory(tmp_path / "out", command="test")
    doc = Document(out, "test")
    add_whole_car(doc, result)
    doc.write()
    out.finish()
    text = (tmp_path / "out" / "report.md").read_text()
    assert "## The whole car" in text and whole_car_sentence(result) in text
    for name in ("whole_car_seat.csv", "whole_car_coherence.csv", "whole_car_ecs.csv", "whole_car_seat.png"):
        assert (tmp_path / "out" / name).is_file(), name
