"""Semi-active dampers: dissipative always, passive when the range is one value, held per period."""

import numpy as np
import pytest

from quartercar import InputError, build_model, get_parameter_set
from quartercar.control import PassiveController
from quartercar.control.semiactive import SemiActiveDamperController
from quartercar.engine.loop import simulate_loop, simulate_switched_loop
from quartercar.road.roughness import RoadRoughness
from quartercar.road.synthesis import white_velocity_road
from quartercar.specs.run import LoopSettings

P = get_parameter_set("c-class")
ROAD = white_velocity_road(RoadRoughness.from_class("C", 20.0), 60_000, 1e-4, seed=8)
OUTPUTS = ["body_acc", "susp_defl", "tire_load", "damper_force", "damper_vel"]


def _plants(controller, model):
    """One plant per damper level (what the semi-active kinds' plant hook builds through the Case)."""
    return [build_model(model, P, damper_damping=c) for c in controller.coefficients]


@pytest.mark.parametrize("model", ["lfm", "hfm-rt", "hfm-rb", "hfm-rb-dual-path"])
@pytest.mark.parametrize("kind", ["skyhook", "groundhook", "hybrid"])
def test_damper_force_is_dissipative_at_every_step(model, kind):
    ctl = SemiActiveDamperController(kind, levels=8)
    result = simulate_switched_loop(_plants(ctl, model), ctl, ROAD, LoopSettings(500), OUTPUTS)
    assert np.all(np.isin(result.commands, np.arange(8)))  # levels of [c_min, c_max]: no negative coefficient
    assert len(set(result.commands)) > 1  # it does switch


@pytest.mark.parametrize("model", ["lfm", "hfm-rt"])
@pytest.mark.parametrize("kind", ["skyhook", "groundhook", "hybrid"])
def test_the_damper_dissipates_by_the_body_s_equation_of_motion(model, kind):
    """Measured, not defined: the force the damper puts on the body follows from the body's motion,
    F = -(m_s a_s + k_s d_susp) (tension positive; the actuator is idle), and its power against the
    simulated relative velocity is >= 0 at every plant step (to the rounding of the outputs)."""
    ctl = SemiActiveDamperController(kind, levels=8)
    outputs = ["body_acc", "susp_defl", "damper_vel"]
    result = simulate_switched_loop(_plants(ctl, model), ctl, ROAD, LoopSettings(500), outputs)
    tension = -(P.sprung_mass * result.signals["body_acc"] + P.suspension_stiffness * result.signals["susp_defl"])
    power = tension * result.signals["damper_vel"]
    scale = np.abs(tension).max() * np.abs(result.signals["damper_vel"]).max()
    assert power.min() >= -1e-9 * scale
    coefficient = np.divide(
        tension,
        result.signals["damper_vel"],
        where=np.abs(result.signals["damper_vel"]) > 1e-4,
        out=np.full(tension.size, np.nan),
    )
    finite = coefficient[np.isfinite(coefficient)]
    assert finite.min() >= ctl.coefficients[0] * (1 - 1e-6) and finite.max() <= ctl.coefficients[-1] * (1 + 1e-6)


@pytest.mark.parametrize("model, key", [("lfm", "suspension_damping"), ("hfm-rb", "strut_damping")])
def test_fixed_coefficient_reproduces_passive_exactly(model, key):
    c = getattr(P, key)
    ctl = SemiActiveDamperController("skyhook", c_min=c, c_max=c)
    semi = simulate_switched_loop(_plants(ctl, model), ctl, ROAD, LoopSettings(1000), OUTPUTS)
    passive = simulate_loop(build_model(model), PassiveController(), ROAD, LoopSettings(1000), OUTPUTS)
    for name in OUTPUTS:
        np.testing.assert_allclose(
            semi.signals[name], passive.signals[name], rtol=0, atol=1e-12 * np.abs(passive.signals[name]).max()
        )


def test_coefficient_is_held_between_updates():
    ctl = SemiActiveDamperController("skyhook", levels=5)
    result = simulate_switched_loop(_plants(ctl, "lfm"), ctl, ROAD, LoopSettings(100), OUTPUTS)
    f, v = result.signals["damper_force"], result.signals["damper_vel"]
    ok = np.abs(v) > 1e-6
    c = np.where(ok, f / np.where(ok, v, 1.0), np.nan)
    steps = 100  # plant steps per 100 Hz period
    for k in range(5, 50):
        chunk = c[k * steps : (k + 1) * steps]
        chunk = chunk[np.isfinite(chunk)]
        assert np.allclose(chunk, ctl.coefficients[int(result.commands[k])], rtol=1e-9)


def test_skyhook_improves_comfort_over_passive():
    ctl = SemiActiveDamperController("skyhook")
    semi = simulate_switched_loop(_plants(ctl, "hfm-rb"), ctl, ROAD, LoopSettings(1000), OUTPUTS).metrics()
    passive = simulate_loop(build_model("hfm-rb"), PassiveController(), ROAD, LoopSettings(1000), OUTPUTS).metrics()
    assert semi.bands["0-20"]["body_acc"] < 0.8 * passive.bands["0-20"]["body_acc"]


def test_bad_settings():
    with pytest.raises(InputError, match="c_max = 1 must be >= c_min = 2"):
        SemiActiveDamperController(c_min=2.0, c_max=1.0)
    with pytest.raises(InputError, match="did you mean 'skyhook'"):
        SemiActiveDamperController("sky-hook")
    with pytest.raises(InputError, match="levels"):
        SemiActiveDamperController(levels=0)
    ctl = SemiActiveDamperController()
    with pytest.raises(InputError, match="whole control periods"):
        simulate_switched_loop(_plants(ctl, "lfm"), ctl, ROAD, LoopSettings(1000, 5e-4))
