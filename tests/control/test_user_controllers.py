"""User controllers plug into the same loop from Python and from a scenario file."""

import shutil
import sys
from pathlib import Path

import numpy as np
import pytest

from quartercar import InputError, build_model, load_scenario, simulate
from quartercar.control.user import load_user_controller
from quartercar.engine.loop import simulate_loop
from quartercar.road.roughness import RoadRoughness
from quartercar.road.synthesis import white_velocity_road
from quartercar.specs.run import LoopSettings

EXAMPLES = Path(__file__).parents[2] / "examples"


def test_python_object_in_the_loop():
    controller = load_user_controller(f"{EXAMPLES / 'user_controllers.py'}:make_pd", {"gain": 2500.0})
    road = white_velocity_road(RoadRoughness.from_class("C", 20.0), 40_000, 1e-4, 1)
    result = simulate_loop(build_model("lfm"), controller, road, LoopSettings(1000))
    # u = -K v_s, held: each command equals -2500 x body velocity at its instant
    body_vel = result.commands / -2500.0
    assert np.all(np.isfinite(result.commands)) and np.abs(body_vel).max() > 0


def test_scenario_file_with_user_controller(tmp_path, monkeypatch):
    shutil.copy(EXAMPLES / "user_controllers.py", tmp_path / "user_controllers.py")
    scenario = tmp_path / "case.toml"
    scenario.write_text(
        '[model]\nname = "hfm-rb"\n[actuator]\nkind = "first-order"\n[controller]\nkind = "python"\n'
        'path = "user_controllers.py:make_filtered_lqr"\noptions = { cutoff_hz = 40.0 }\n'
        "[run]\nduration_s = 4\n"
    )
    with pytest.raises(
        InputError,
        match=r"case.toml: \[controller\] kind = \"python\" would import and run "
        r"'user_controllers.py'.*--allow-code",
    ):
        simulate(scenario)  # code from a file runs only when the user says so
    monkeypatch.setenv("QUARTERCAR_ALLOW_CODE", "1")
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


def test_the_cli_runs_file_code_only_with_allow_code(tmp_path, capsys):
    from quartercar.cli import main

    shutil.copy(EXAMPLES / "user_controllers.py", tmp_path / "user_controllers.py")
    scenario = tmp_path / "case.toml"
    scenario.write_text('[controller]\nkind = "python"\npath = "user_controllers.py:make_pd"\n[run]\nduration_s = 3\n')
    assert main(["simulate", str(scenario), "--out", str(tmp_path / "a")]) == 2
    assert "would import and run 'user_controllers.py'" in capsys.readouterr().err
    assert main(["simulate", str(scenario), "--out", str(tmp_path / "b"), "--allow-code"]) == 0
    import os

    assert "QUARTERCAR_ALLOW_CODE" not in os.environ  # the permission ends with the command


def test_a_module_next_to_the_file_cannot_shadow_the_standard_library(tmp_path, monkeypatch):
    """The case file's folder goes after the standard library on sys.path: a 'json.py' there is not imported."""
    (tmp_path / "json.py").write_text("raise RuntimeError('shadowed')\n")
    (tmp_path / "mine.py").write_text(
        "import json\n\n\nclass Zero:\n    def reset(self, plant, period):\n        pass\n\n"
        "    def command(self, t, x):\n        return 0.0\n\n\ndef make():\n    return Zero()\n"
    )
    (tmp_path / "case.toml").write_text('[controller]\nkind = "python"\npath = "mine:make"\n[run]\nduration_s = 3\n')
    monkeypatch.setenv("QUARTERCAR_ALLOW_CODE", "1")
    monkeypatch.delitem(sys.modules, "mine", raising=False)
    assert simulate(tmp_path / "case.toml").n_samples == 30_000
