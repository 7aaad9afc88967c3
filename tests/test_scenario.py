"""Scenario files: defaults, validation naming table, key and value, and running them."""

import numpy as np
import pytest

from quartercar import InputError, load_scenario, simulate

SHORT = {"run": {"duration_s": 3.0, "transient_s": 1.0}}


def test_defaults_and_issue_example(tmp_path):
    path = tmp_path / "case.toml"
    path.write_text("""
[model]
name = "hfm-rb"
parameters = "c-class"
[road]
class = "C"
speed_mps = 20.0
method = "white-velocity"
[actuator]
kind = "first-order"
bandwidth_rad_s = 300.0
[controller]
kind = "lqr"
weights = [40, 100, 40, 16]
design = "continuous"
[loop]
control_rate_hz = 1000
delay_s = 0.0
plant_step_s = 1e-4
[run]
duration_s = 4
transient_s = 2
seed = 1
""")
    scenario = load_scenario(path)
    assert scenario.loop.steps_per_period == 10 and scenario.roughness.gd_n0 == pytest.approx(256e-6)
    result = simulate(scenario)
    assert result.n_samples == 40_000 and set(result.signals) == {
        "body_acc",
        "susp_defl",
        "tire_load",
        "force",
        "wheel_acc",
    }
    again = simulate(path)
    assert np.array_equal(result.signals["force"], again.signals["force"])
    assert result.settings["model"]["parameters"]["name"] == "c-class"


def test_parameter_table_with_base_and_relative_file(tmp_path):
    scenario = load_scenario(
        {
            "model": {
                "name": "hfm-rb",
                "parameters": {"base": "c-class", "bushing_stiffness": 5e5, "strut_stiffness": 20_833.33},
            },
            **SHORT,
        }
    )
    assert scenario.parameters.bushing_stiffness == 5e5
    (tmp_path / "car.toml").write_text('base = "c-class"\n[parameters]\nsprung_mass = 350.0\n')
    (tmp_path / "case.toml").write_text('[model]\nparameters = "car.toml"\n[run]\nduration_s = 3.0\n')
    assert load_scenario(tmp_path / "case.toml").parameters.sprung_mass == 350.0


def test_discrete_design_and_limits():
    result = simulate(
        {
            "controller": {"kind": "lqr", "design": "discrete"},
            "loop": {"control_rate_hz": 200},
            "actuator": {"force_limit_n": 100.0},
            **SHORT,
        }
    )
    assert np.abs(result.signals["force"]).max() <= 100.0 + 1e-9


def test_event_and_gd_n0_roads():
    result = simulate({"road": {"method": "event", "event": "bump", "height_m": 0.03}, **SHORT})
    assert np.abs(result.signals["body_acc"]).max() > 0.5
    scenario = load_scenario({"road": {"gd_n0": 1e-4, "speed_mps": 8.0, "method": "harmonic"}, **SHORT})
    assert scenario.roughness.gd_n0 == 1e-4


@pytest.mark.parametrize(
    "data, message",
    [
        ({"modle": {}}, "unknown table 'modle'.*did you mean 'model'"),
        ({"model": {"nmae": "lfm"}}, r"unknown key in \[model\] 'nmae'.*did you mean 'name'"),
        ({"model": {"name": "hfm-rbb"}}, r"unknown model 'hfm-rbb' in case \[model\] name.*did you mean 'hfm-rb'"),
        ({"road": {"method": "white"}}, "did you mean 'white-velocity'"),
        ({"road": {"class": "C", "gd_n0": 1e-4}}, "both class and gd_n0"),
        ({"road": {"speed_mps": -2}}, r"case: \[road\] speed_mps must be > 0"),
        ({"road": {"method": "profile"}}, "needs profile"),
        ({"actuator": {"kind": "hydraulic"}}, r"\[actuator\] kind 'hydraulic'"),
        ({"controller": {"kind": "lqr", "weights": [1, 2]}}, "list of 4 values"),
        ({"controller": {"kind": "lqr", "design": "discret"}}, "did you mean .discrete."),
        (
            {"controller": {"kind": "mpc", "horizonn": 3}},
            r"unknown key in \[controller\] \(kind 'mpc'\) 'horizonn'.*'horizon'",
        ),
        ({"controller": {"kind": "lqx"}}, r"unknown controller kind 'lqx'.*did you mean 'lq[rg]'"),
        ({"loop": {"control_rate_hz": 30000}}, r"\[loop\] control_rate_hz = 30000 Hz is above the plant rate"),
        ({"loop": {"delay_s": 1.2345678901e-4}}, r"\[loop\] the control period .* no common plant step"),
        ({"run": {"duration_s": 1.0, "transient_s": 2.0}}, "transient_s = 2 must be shorter"),
        ({"run": {"seed": 1.5}}, "seed must be a non-negative integer"),
        ({"run": {"outputs": ["body_acc", "rign_acc"]}}, "did you mean 'ring_acc'"),
        ({"model": {"parameters": {"base": "c-class", "sprung_mass": float("nan")}}}, "must be finite"),
        ({"road": "C"}, r"\[road\] must be a table"),
    ],
)
def test_bad_scenarios_are_explained(data, message):
    with pytest.raises(InputError, match=message):
        load_scenario(data)


def test_bad_files(tmp_path):
    with pytest.raises(InputError, match="does not exist"):
        load_scenario(tmp_path / "none.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("[model\nname=")
    with pytest.raises(InputError, match="not valid TOML"):
        load_scenario(bad)
    bad.write_text("[loop]\ncontrol_rate_hz = 'fast'\n")
    with pytest.raises(
        InputError, match=r"bad.toml: \[loop\] control_rate_hz: 'fast' is not a number with a unit \(Hz, kHz\)"
    ):
        load_scenario(bad)


def test_shipped_example_is_valid():
    from pathlib import Path

    scenario = load_scenario(Path(__file__).parents[1] / "examples" / "hfm_rb_lqr.toml")
    assert scenario.controller.kind == "lqr" and scenario.run.duration_s == 100


def test_flat_controller_keys_of_another_kind_warn_and_are_ignored():
    from quartercar import ParameterWarning

    with pytest.warns(ParameterWarning, match=r"\[controller\] horizon does not apply to kind 'lqr' \(ignored\)"):
        case = load_scenario({"controller": {"kind": "lqr", "horizon": 5}, **SHORT})
    assert case.controller == load_scenario({"controller": {"kind": "lqr"}, **SHORT}).controller
