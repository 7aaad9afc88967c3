"""The controller registry: a new kind is usable in a Case, on the CLI and in sweeps with no other module edited."""

import json
import os
import subprocess
import sys
import textwrap
import types

import pytest

from quartercar import Case, InputError
from quartercar.cli import main
from quartercar.control import get_kind, kind_names, register, unregister

#: A body-velocity damper ("skyhook" force), written as a plug-in author would.
PLUGIN = '''
from dataclasses import dataclass

import numpy as np

from quartercar.control import ControllerKind
from quartercar.specs import ControllerSpec, option
from quartercar.model.statespace import StateFeedback


@dataclass(frozen=True)
class BodyDamperSpec(ControllerSpec):
    kind: str = "body-damper"
    body_gain: float = option(1500.0, "N s/m", "force per body velocity", flag="--body-gain")


class BodyDamper:
    """u = -c v_body, linear: the engine runs it compiled."""

    def __init__(self, gain):
        self.gain = gain

    def reset(self, plant, control_period_s):
        self._row = np.zeros(plant.n_states)
        self._row[plant.state_names.index("body_vel")] = self.gain

    def command(self, time_s, state):
        return -float(self._row @ state)

    def linear_gain(self):
        return self._row


def feedback(spec, case):
    return StateFeedback(np.array([spec.body_gain]), ("body_vel",))


KIND = ControllerKind("body-damper", lambda spec, case: BodyDamper(spec.body_gain), BodyDamperSpec, feedback)
'''


def _plugin_module():
    """The plug-in's module, made in this process (as ``register`` in a user's script would)."""
    module = types.ModuleType("qc_body_damper_in_process")
    sys.modules[module.__name__] = module  # dataclasses look their module up
    exec(PLUGIN, module.__dict__)
    return module


PLUGIN_MODULE = _plugin_module()
BodyDamperSpec = PLUGIN_MODULE.BodyDamperSpec


@pytest.fixture
def body_damper():
    register(PLUGIN_MODULE.KIND)
    yield
    unregister("body-damper")


def test_a_registered_kind_runs_from_a_case_dict(body_damper):
    case = Case.from_dict(
        {
            "model": {"name": "lfm"},
            "controller": {"kind": "body-damper", "body_gain": 2500.0},
            "loop": {"control_rate_hz": 5000},
            "run": {"duration_s": 60.0, "seed": 2},
        }
    )
    assert case.controller == BodyDamperSpec(body_gain=2500.0) and case.is_lti
    passive = Case("lfm").bands()
    analytic, timed = case.bands(), case.bands("time")
    # a body damper lowers the 0-20 Hz body acceleration; the 5 kHz sampled loop agrees with the continuous one
    assert analytic.value("0-20", "body_acc") < 0.95 * passive.value("0-20", "body_acc")  # 0.91 here
    assert timed.value("0-20", "body_acc") == pytest.approx(analytic.value("0-20", "body_acc"), rel=0.06)
    assert timed.force_rms == pytest.approx(analytic.force_rms, rel=0.06)
    with pytest.raises(InputError, match=r"kind 'body-damper'\) 'gain'.*did you mean 'body_gain'"):
        Case.from_dict({"controller": {"kind": "body-damper", "gain": 1.0}})


def test_a_registered_kind_reaches_the_cli_with_its_flags(body_damper, capsys):
    argv = ["bands", "--model", "lfm", "--controller", "body-damper", "--body-gain", "2500", "--format", "json"]
    assert main(argv) == 0
    out = json.loads(capsys.readouterr().out)
    expected = Case("lfm", controller=BodyDamperSpec(body_gain=2500.0)).bands()
    assert out["bands"]["0-20"]["body_acc"] == pytest.approx(expected.value("0-20", "body_acc"), rel=1e-12)
    assert main(["bands", "--model", "lfm", "--controller", "lqr", "--body-gain", "1"]) == 0
    assert "--body-gain does not apply to --controller lqr (ignored)" in capsys.readouterr().err


def test_registry_errors():
    with pytest.raises(InputError, match="already registered"):
        register("lqr", lambda spec, case: None)
    with pytest.raises(InputError, match="unknown controller kind 'skyhok'.*did you mean 'skyhook'"):
        get_kind("skyhok")
    with pytest.raises(TypeError, match="ControllerSpec subclass"):
        register("broken", lambda spec, case: None, spec=dict)
    with pytest.raises(TypeError, match="must subclass DamperSpec"):
        register("broken", lambda spec, case: None, semi_active=True)
    assert {"passive", "lqr", "mpc", "skyhook", "groundhook", "hybrid", "python"} <= set(kind_names())


@pytest.fixture
def plugin(tmp_path, monkeypatch):
    """An installed distribution with an entry point in the group ``quartercar.controllers``."""
    site = tmp_path / "site"
    site.mkdir()
    (site / "qc_body_damper.py").write_text(PLUGIN)
    info = site / "qc_body_damper-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: qc-body-damper\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text("[quartercar.controllers]\nbody-damper = qc_body_damper:KIND\n")
    monkeypatch.syspath_prepend(str(site))
    yield site
    unregister("body-damper")
    sys.modules.pop("qc_body_damper", None)


def test_an_installed_kind_runs_through_the_cli_in_another_process(plugin, tmp_path):
    case_file = tmp_path / "case.toml"
    case_file.write_text(
        textwrap.dedent("""
        [model]
        name = "hfm-rb"
        [controller]
        kind = "body-damper"
        body_gain = 2000.0
        [run]
        duration_s = 4
        transient_s = 1
        """)
    )
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(plugin), os.environ.get("PYTHONPATH", "")])}
    command = [sys.executable, "-m", "quartercar.cli", "simulate", str(case_file), "--out", str(tmp_path / "run")]
    done = subprocess.run(command, capture_output=True, text=True, env=env)
    assert done.returncode == 0, done.stderr
    metrics = json.loads((tmp_path / "run" / "metrics.json").read_text())
    assert metrics["settings"]["controller"] == {"kind": "body-damper", "body_gain": 2000.0}
    assert metrics["force_rms"] > 0


def test_an_installed_kind_runs_on_a_two_case_sweep_on_the_process_pool(plugin, tmp_path):
    from quartercar.execution import local_executor
    from quartercar.studies.sweep import load_sweep, run_sweep

    sweep = load_sweep(
        {
            "base": {"model": {"name": "lfm"}, "controller": {"kind": "body-damper"}, "run": {"duration_s": 4.0}},
            "axes": {"controller.body_gain": [500.0, 3000.0]},
        }
    )
    with local_executor(2) as pool:
        table = run_sweep(sweep, tmp_path / "sweep", pool)
    assert list(table["status"]) == ["ok", "ok"], table["error"].tolist()
    low, high = table["body_acc 0-20"]
    assert high < low  # more body damping, less body acceleration
