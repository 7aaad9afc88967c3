"""The reproduction: verdict rules on constructed cases, and model values equal to the library's own."""

import numpy as np
import pytest

from quartercar import Case
from quartercar.specs.controllers import LqrSpec
from quartercar.specs.run import ActuatorSpec
from quartercar.studies.reproduction import CLAIMS, Choices, continuous_evidence, measure, reproduce, verdict

CLAIM = {c.id: c for c in CLAIMS}


@pytest.mark.parametrize(
    "claim, value, expected",
    [
        ("passive-ring-20-50", 14.1 + 2.9, "reproduced"),  # within 3 points
        ("passive-ring-20-50", 14.1 + 3.1, "differs"),
        ("passive-ring-50-500", 174.4 - 26.0, "reproduced"),  # within 15 % of 174.4 = 26.2
        ("passive-ring-50-500", 174.4 - 26.5, "differs"),
        ("passive-bushing-20-50", +1.5, "contradicted"),  # opposite sign, beyond 1 point
        ("passive-bushing-20-50", +0.9, "differs"),  # opposite sign but within 1 point of zero
        ("modes-body", 1.32 * 1.029, "reproduced"),
        ("modes-body", 1.32 * 1.031, "differs"),
        ("passive-0-20", 0.99, "reproduced"),
        ("passive-0-20", 1.01, "differs"),
    ],
)
def test_verdict_rules(claim, value, expected):
    assert verdict(CLAIM[claim], value)[0] == expected


def test_range_and_qualitative_verdicts():
    inside = {"A-LFM": 312.0, "A-HFM-RT": 320.0, "A-HFM-RB": 342.0, "A-HFM-RB-AD1": 330.0}
    assert verdict(CLAIM["force-rms"], inside)[0] == "reproduced"
    assert verdict(CLAIM["force-rms"], {**inside, "A-LFM": 250.0}) == ("differs", 62.0)
    assert verdict(CLAIM["active-ad1"], {"0-20": 1.0, "20-50": 5.0, "50-500": 100.0})[0] == "reproduced"
    assert verdict(CLAIM["active-ad1"], {"0-20": -1.0, "20-50": -5.0, "50-500": -10.0})[0] == "contradicted"
    assert verdict(CLAIM["active-ad1"], {"0-20": -1.0, "20-50": 5.0, "50-500": 10.0})[0] == "differs (partly)"


@pytest.fixture(scope="module")
def result():
    return reproduce(quick=True, sensitivity=False)


def test_model_values_equal_the_library_computed_directly(result):
    values = {c.claim.id: c.value for c in result.claims}
    # passive dX from the exact band statistics of the Cases themselves
    p = {m: Case(m).bands().value("50-500", "body_acc") for m in ("lfm", "hfm-rt", "hfm-rb")}
    assert values["passive-ring-50-500"] == pytest.approx(100 * (p["hfm-rt"] - p["lfm"]) / p["lfm"], rel=1e-12)
    assert values["passive-bushing-50-500"] == pytest.approx(100 * (p["hfm-rb"] - p["hfm-rt"]) / p["lfm"], rel=1e-12)
    # the Bode peak of the LFM from road velocity to body acceleration, on an independent fine grid
    f = np.linspace(1.0, 1.6, 60001)
    h = np.abs(Case("lfm").frequency_response("body_acc", f).response["body_acc"])
    assert values["modes-body"] == pytest.approx(f[np.argmax(h)], abs=1e-3)
    assert values["actuator-bandwidth"] == pytest.approx(300 / (2 * np.pi))
    # the RMS forces of the digital loop, exact, through the 1 kHz anti-aliased record (tests/analysis checks it
    # against the decimated simulation)
    for variant, model, actuator in (("A-LFM", "lfm", "ideal"), ("A-HFM-RB-AD1", "hfm-rb", "first-order")):
        case = Case(model, actuator=ActuatorSpec(actuator), controller=LqrSpec())
        direct = np.sqrt(case.sampled().decimate(1000, True).variance("force"))
        assert values["force-rms"][variant] == pytest.approx(direct, rel=1e-12)
    assert values["force-peak"] <= 1500 and result.to_dict()["claims"][16]["beside"]["99.9th percentile"] > 0


def test_choices_change_what_they_say():
    """The damping identity choice keeps c_s; the dual-path mount has the spring on the body."""
    p = Choices(strut_damping_identity=1700.0).parameters()
    assert 1 / (1 / p.strut_damping + 1 / p.bushing_damping) == pytest.approx(p.suspension_damping)
    assert Choices(top_mount="dual-path").case("P-HFM-RB").model == "hfm-rb-dual-path"
    assert Choices(bushing_damping=0.0).parameters().top_mount_mass == 0.5  # a massless node needs a damper
    ev = continuous_evidence(Choices(speed_mps=10.0, n_min=0.0))
    base = continuous_evidence(Choices(n_min=0.0))
    # white road velocity: the force variance is proportional to G_w = (2 pi n0)^2 G_d v, exactly
    ratio = ev.continuous["A-LFM"].force_rms / base.continuous["A-LFM"].force_rms
    assert ratio == pytest.approx(np.sqrt(0.5), rel=1e-9)
    assert measure(CLAIM["passive-ring-20-50"], ev)["value"] == pytest.approx(
        measure(CLAIM["passive-ring-20-50"], base)["value"], abs=0.5
    )  # band changes hardly move with the speed


def test_force_and_road_say_whether_any_road_fits(result):
    road = result.force_road
    low, high = CLAIM["force-rms"].published
    assert road["allowed"] == (road["spread"] <= high / low)
