"""What the explorer keeps: the case file and its vehicle file load back to the same numbers, nothing is
overwritten unasked, and the command line it gives prints the same band table."""

import contextlib
import io
import json
import shlex

import pytest

from quartercar import Case, InputError
from quartercar.app.saving import command_line, save_case, vehicle_file_of
from quartercar.cli import main
from quartercar.specs import LqrSpec


@pytest.fixture
def moved():
    """A case moved away from its defaults on every table the explorer controls."""
    case = Case("hfm-rb", controller=LqrSpec())
    for key, value in (
        ("model.parameters.suspension_damping", 1800.0),
        ("loop.control_rate_hz", 500.0),
        ("loop.delay_s", 0.002),
        ("road.speed_mps", 25.0),
        ("road.class", "D"),
        ("actuator.kind", "first-order"),
    ):
        case = case.with_value(key, value, keep_identities=key.startswith("model."))
    return case


def _bands(argv) -> dict:
    out = io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(io.StringIO()):
        assert main(argv) == 0
    return json.loads(out.getvalue())


def test_a_saved_case_loads_back_to_the_same_numbers(moved, tmp_path):
    case_file, vehicle = save_case(moved, tmp_path / "mine.toml")
    assert vehicle == vehicle_file_of(case_file) == tmp_path / "mine-vehicle.toml"
    back = Case.from_toml(case_file)
    assert back.to_dict() == moved.to_dict()
    assert back.bands().value("50-500", "body_acc") == moved.bands().value("50-500", "body_acc")  # the same floats


def test_the_command_line_prints_the_same_band_table(moved, tmp_path):
    _, vehicle = save_case(moved, tmp_path / "mine.toml")
    line, unexpressed = command_line(moved, vehicle)
    assert unexpressed == []
    printed = _bands([*shlex.split(line)[1:], "--format", "json"])
    stats = moved.bands()
    for band, values in printed["bands"].items():
        for name, value in values.items():
            assert value == stats.value(band, name)
    assert printed["force_rms"] == stats.force_rms


def test_a_built_in_vehicle_is_named_and_what_has_no_flag_is_said(tmp_path):
    line, unexpressed = command_line(Case("hfm-rb"))
    assert "--parameters c-class" in line and unexpressed == []
    changed = Case("hfm-rb", controller=LqrSpec(command_weight=1e-6))
    line, unexpressed = command_line(changed)
    assert unexpressed == ["[controller] command_weight"]
    edited = Case("hfm-rb").with_value("model.parameters.tire_stiffness", 2.5e5, keep_identities=True)
    line, unexpressed = command_line(edited)
    assert "--parameters VEHICLE.toml" in line and unexpressed[0].startswith("[model] parameters")


def test_a_simulated_case_s_line_carries_its_length():
    line, _ = command_line(Case("hfm-rb").with_value("controller.kind", "skyhook"))
    assert "--duration 100.0" in line  # the command's own default is 200 s


def test_nothing_is_overwritten_unasked(moved, tmp_path):
    case_file = tmp_path / "mine.toml"
    vehicle = vehicle_file_of(case_file)
    vehicle.write_text("# the user's own file\n")
    with pytest.raises(InputError, match="mine-vehicle.toml' exists: tick 'overwrite'"):
        save_case(moved, case_file)
    assert not case_file.exists() and vehicle.read_text() == "# the user's own file\n"  # neither written
    save_case(moved, case_file, overwrite=True)
    assert Case.from_toml(case_file).to_dict() == moved.to_dict()
    with pytest.raises(InputError, match="ends in .toml"):
        save_case(moved, tmp_path / "mine.txt")
    with pytest.raises(InputError, match="does not exist"):
        save_case(moved, tmp_path / "nowhere" / "mine.toml")
