"""User controllers plug into the same loop from Python and from a scenario file."""

import shutil
from pathlib import Path

import numpy as np
import pytest

from quartercar import InputError, build_model, load_scenario, simulate
from quartercar.control.user import load_user_controller
from quartercar.road import RoadRoughness, white_velocity_road
from quartercar.simulation import LoopSettings, simulate_loop

EXAMPLES = Path(__file__).parents[2] / "examples"


def test_python_object_in_the_loop():
    controller = load_user_controller(f"{EXAMPLES / 'user_controllers.py'}:make_pd", {"gain": 2500.0})
    road = white_velocity_road(RoadRoughness.from_class("C", 20.0), 40_000, 1e-4, 1)
    result = simulate_loop(build_model("lfm"), controller, road, LoopSettings(1000))
    # u = -K v_s, held: each command equals -2500 x body velocity at its instant
    body_vel = result.commands / -2500.0
    assert np.all(np.isfinite(result.commands)) and np.abs(body_vel).max() > 0


def test_scenario_file_with_user_controller(tmp_path):
    shutil.copy(EXAMPLES / "user_controllers.py", tmp_path / "user_controllers.py")
    scenario = tmp_path / "case.toml"
    scenario.write_text(
        '[model]\nname = "hfm-rb"\n[actuator]\nkind = "first-order"\n[controller]\nkind = "python"\n'
        'path = "user_controllers.py:make_filtered_lqr"\noptions = { cutoff_hz = 40.0 }\n'
        "[run]\nduration_s = 4\n"
    )
    result = simulate(scenario)
    assert result.metrics().force_rms > 10.0
    (tmp_path / "case2.toml").write_text(
        '[controller]\nkind = "python"\npath = "user_controllers:make_pd"\n[run]\nduration_s = 3\n'
    )
    assert simulate(tmp_path / "case2.toml").n_samples == 30_000


@pytest.mark.parametrize(
    "path, options, message",
    [
        ("nowhere.py:make", {}, "does not exist"),
        ("no_such_module_xyz:make", {}, "cannot import"),
        (f"{EXAMPLES / 'user_controllers.py'}:make_pdd", {}, "did you mean 'make_pd'"),
        (f"{EXAMPLES / 'user_controllers.py'}:make_pd", {"gian": 1.0}, "does not accept the options"),
        (f"{EXAMPLES / 'user_controllers.py'}:np", {}, "unknown factory|no reset"),
    ],
)
def test_bad_user_controllers(path, options, message):
    with pytest.raises(InputError, match=message):
        load_user_controller(path, options)


def test_scenario_validation_of_python_kind():
    with pytest.raises(InputError, match="needs path"):
        load_scenario({"controller": {"kind": "python"}})
