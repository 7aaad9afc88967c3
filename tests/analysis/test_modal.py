"""Complex modal analysis: closed forms, labels, real poles, deviations."""

import numpy as np
import pytest

from quartercar import build_model, closed_loop
from quartercar.analysis import modal_analysis, modal_deviation
from quartercar.control import design_lqr
from quartercar.model.actuators import with_first_order_lag
from quartercar.model.network import ROAD, Network, Node, kelvin_voigt, spring


def test_one_dof_mode_is_closed_form():
    m, k, c = 250.0, 2.5e4, 800.0
    net = Network([Node("body", m)], [kelvin_voigt("mount", "body", ROAD, k, c)])
    (mode,) = modal_analysis(net.model({"body_vel": net.velocity("body")})).modes
    wn, zeta = np.sqrt(k / m), c / (2 * np.sqrt(k * m))
    assert mode.natural_frequency_hz == pytest.approx(wn / (2 * np.pi), rel=1e-12)
    assert mode.damping_ratio == pytest.approx(zeta, rel=1e-12)
    assert mode.damped_frequency_hz == pytest.approx(wn * np.sqrt(1 - zeta**2) / (2 * np.pi), rel=1e-12)
    assert mode.label == "body" and mode.energy_share == {"body": pytest.approx(1.0)}


@pytest.mark.parametrize(
    "name, labels",
    [("lfm", ["body", "wheel"]), ("hfm-rt", ["body", "wheel", "ring"]), ("hfm-rb", ["body", "wheel", "ring"])],
)
def test_reference_models_have_labelled_modes(name, labels):
    result = modal_analysis(build_model(name))
    assert [m.label for m in result.modes] == labels
    # published shape: body ~1.2-1.3 Hz, wheel ~12.7-13.6 Hz, ring ~94.6 Hz
    assert 1.1 < result.mode("body").damped_frequency_hz < 1.35
    assert 12.0 < result.mode("wheel").damped_frequency_hz < 14.0
    if "ring" in labels:
        assert result.mode("ring").damped_frequency_hz == pytest.approx(94.6, abs=0.5)
    assert [p.label for p in result.real_poles] == (["top-mount"] if name == "hfm-rb" else [])


def test_massless_node_real_pole_is_minus_k_over_c():
    k, c = 4e4, 200.0
    net = Network(
        [Node("body", 10.0), Node("node")], [spring("s", "body", ROAD, 1e3), kelvin_voigt("kc", "node", ROAD, k, c)]
    )
    (pole,) = modal_analysis(net.model({"body_vel": net.velocity("body")})).real_poles
    assert pole.pole == pytest.approx(-k / c) and pole.label == "node"
    assert pole.time_constant_s == pytest.approx(c / k)


def test_deviation_from_lfm():
    lfm, rb = modal_analysis(build_model("lfm")), modal_analysis(build_model("hfm-rb"))
    dev = modal_deviation(lfm, rb)
    for label in ("body", "wheel"):
        expected = rb.mode(label).damped_frequency_hz / lfm.mode(label).damped_frequency_hz - 1
        assert dev[label]["deviation"] == pytest.approx(expected)
    assert abs(dev["body"]["deviation"]) < 0.03  # published claim holds for the body mode...
    assert dev["wheel"]["deviation"] > 0.03  # ...not for the wheel mode of this HFM-RB (5.6 %, see docs/model.md)


def test_closed_loop_with_actuator_lists_all_poles():
    model = build_model("hfm-rb")
    system = closed_loop(with_first_order_lag(model), design_lqr(model).feedback)
    result = modal_analysis(system)
    assert 2 * len(result.modes) + len(result.real_poles) == system.A.shape[0]
    assert all(m.damping_ratio > 0 for m in result.modes)
    assert result.to_frame().shape[0] == len(result.modes) + len(result.real_poles)


def test_mode_shape_normalised():
    mode = modal_analysis(build_model("hfm-rt")).mode("ring")
    assert max(abs(v) for v in mode.shape.values()) == pytest.approx(1.0)
    assert abs(mode.shape["ring"]) == pytest.approx(1.0)
    assert sum(mode.energy_share.values()) == pytest.approx(1.0)


SUV = {"sprung_mass": 520.0, "unsprung_mass": 62.0, "suspension_stiffness": 34e3, "suspension_damping": 3100.0}


@pytest.mark.parametrize(
    "parameters",
    ["c-class", "test-vehicle-front", {"base": "c-class", **SUV, "tire_stiffness": 290e3}, "examples/suv_corner.toml"],
)
def test_the_same_labels_on_every_vehicle(parameters):
    """Labels from the participation factors (issue 32): HFM-RB's real pole is the massless top mount's on every
    vehicle (the kinetic-energy rule gave it to the wheel on the SUV and the test vehicle), the modes keep their
    names."""
    from pathlib import Path

    from quartercar.model.parameter_files import resolve_parameters

    if isinstance(parameters, str) and parameters.endswith(".toml"):
        parameters = str(Path(__file__).parents[2] / parameters)
    p = resolve_parameters(parameters)
    result = modal_analysis(build_model("hfm-rb", p))
    assert [m.label for m in result.modes] == ["body", "wheel", "ring"]
    assert [r.label for r in result.real_poles] == ["top-mount"]
    assert [m.label for m in modal_analysis(build_model("lfm", p)).modes] == ["body", "wheel"]


def test_a_pole_of_the_actuator_is_named_by_its_state():
    from quartercar import Case
    from quartercar.specs import ActuatorSpec
    from quartercar.specs.controllers import LqrSpec

    modes = Case("hfm-rb", controller=LqrSpec(), actuator=ActuatorSpec("first-order")).modal()
    assert "actuator_force" in [r.label for r in modes.real_poles]
