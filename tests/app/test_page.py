"""The explorer's page without a browser: a control's change redraws the answers, a bad value is said beside its
control and loses nothing, a reference is pinned, a case saved; a nonlinear loop is simulated in a child process
that a newer change stops."""

import re
import threading
import time

import pytest

pn = pytest.importorskip("panel", reason="the explorer's extra: pip install 'quartercar[app]'")

from quartercar import Case, InputError  # noqa: E402
from quartercar.acoustics.ntf import load_ntf  # noqa: E402
from quartercar.app.controls import controls_for  # noqa: E402
from quartercar.app.page import Explorer  # noqa: E402
from quartercar.app.worker import SimulationWorker  # noqa: E402
from quartercar.specs import LqrSpec, RunSpec  # noqa: E402


def _control(explorer, key):
    return next(c for c in controls_for(explorer.case) if c.key == key)


def _cell(explorer, metric="body_acc 50-500") -> float:
    found = re.search(rf"data-metric='{metric}' data-value='([^']+)'", explorer.band_table.object)
    return float(found.group(1))


def test_a_change_redraws_the_band_table_with_the_case_s_numbers(tmp_path):
    explorer = Explorer(Case("hfm-rb", controller=LqrSpec()), folder=tmp_path)
    before = _cell(explorer)
    explorer.change(_control(explorer, "model.parameters.suspension_damping"), "1.8 Ns/mm")
    expected = Case("hfm-rb", controller=LqrSpec()).with_value(
        "model.parameters.suspension_damping", 1800.0, keep_identities=True
    )
    assert _cell(explorer) == expected.bands().value("50-500", "body_acc") != before
    assert explorer._psd_sources[0].data["psd"].size > 100
    assert explorer._line_source.data["f"].size > 0  # the digital loop's folded lines


def test_a_bad_value_is_said_beside_its_control_and_nothing_is_lost(tmp_path):
    explorer = Explorer(Case("hfm-rb"), folder=tmp_path)
    before, case = explorer.band_table.object, explorer.case
    explorer.change(_control(explorer, "road.speed_mps"), "5 kg")
    message = explorer._messages["road.speed_mps"]
    assert message.visible and "unknown unit of a speed in &#x27;5 kg&#x27;" in message.object
    assert explorer.case is case and explorer.band_table.object == before
    explorer.change(_control(explorer, "road.speed_mps"), "90 km/h")  # corrected: the message goes
    assert not explorer._messages["road.speed_mps"].visible and explorer.case.road.speed_mps == 25.0


def test_an_unstable_loop_is_refused_beside_the_control_that_made_it(tmp_path):
    explorer = Explorer(Case("hfm-rb", controller=LqrSpec()), folder=tmp_path)
    explorer.change(_control(explorer, "loop.delay_s"), "300 ms")
    assert "unstable" in explorer._messages["loop.delay_s"].object and explorer.case.loop.delay_s == 0.0


def test_a_reference_is_pinned_and_the_change_shown(tmp_path):
    explorer = Explorer(Case("hfm-rb"), folder=tmp_path)
    explorer.pin()
    explorer.change(_control(explorer, "model.parameters.bushing_stiffness"), "375 N/mm")
    table = explorer.band_table.object
    assert "<th>reference</th>" in table and re.search(r"[+-]\d+\.\d %", table)
    assert explorer._psd_sources[1].data["psd"].size > 0
    explorer.pin(clear=True)
    assert "<th>reference</th>" not in explorer.band_table.object


def test_save_writes_the_case_and_the_command_names_its_vehicle(tmp_path):
    explorer = Explorer(Case("hfm-rb"), folder=tmp_path)
    explorer.change(_control(explorer, "model.parameters.suspension_stiffness"), "25 N/mm")
    explorer.save_name.value = "found.toml"
    explorer.save()
    assert (tmp_path / "found.toml").is_file() and "saved" in explorer.saved.object
    assert str(tmp_path / "found-vehicle.toml") in explorer.command.value
    assert Case.from_toml(tmp_path / "found.toml").to_dict() == explorer.case.to_dict()
    explorer.save()  # again: refused, not overwritten
    assert "exists: tick" in explorer.saved.object


def test_a_superseded_simulation_is_stopped_and_only_the_newest_is_shown():
    """The worker terminates the child of the run a newer one supersedes; only the newest answer arrives."""
    slow = Case("hfm-rb", run=RunSpec(duration_s=600.0)).with_value("controller.kind", "skyhook")
    quick = slow.with_value("run.duration_s", 4.0)
    delivered, done = [], threading.Event()
    worker = SimulationWorker()
    worker.submit(slow, None, lambda found: (delivered.append(found), done.set()))
    first = worker._process
    worker.submit(quick, None, lambda found: (delivered.append(found), done.set()))
    first.join(timeout=10.0)
    assert not first.is_alive() and first.exitcode != 0  # terminated, not finished
    assert done.wait(timeout=120.0)
    time.sleep(0.2)
    assert len(delivered) == 1 and delivered[0].label == quick.label and delivered[0].method == "time"


def test_a_simulation_s_error_arrives_as_its_message(tmp_path):
    """What the child meets (here an NTF file that is not there) comes back as the message the command line
    gives, not a traceback."""
    case = Case("hfm-rb", run=RunSpec(duration_s=4.0)).with_value("controller.kind", "skyhook")
    missing = tmp_path / "no-such-ntf.csv"
    got, done = [], threading.Event()
    SimulationWorker().submit(case, str(missing), lambda found: (got.append(found), done.set()))
    assert done.wait(timeout=120.0)
    with pytest.raises(InputError) as expected:
        load_ntf(missing)
    assert got == [str(expected.value)]


def test_case_explore_is_the_same_page_inline():
    """``Case.explore()`` (the notebook's way in, through the ``quartercar.viewers`` entry point) gives the page
    with the case's own band table."""
    case = Case("hfm-rb", controller=LqrSpec())
    page = case.explore()
    tables = [obj.object for obj in page.select(pn.pane.HTML) if "qc-band-table" in str(obj.object)]
    expected = case.bands().value("50-500", "body_acc")
    assert len(tables) == 1 and f"data-value='{expected!r}'" in tables[0]
