"""Four controllable dampers on the car (``quartercar.engine.car_dampers``): the loop converges to the exact linear
car at a fixed coefficient, the modal skyhook with the corners' gains on the body's own velocities is the corners'
skyhook, a heave-only modal skyhook damps roll less than the whole law, and the errors say what runs."""

import math
import warnings

import numpy as np
import pytest

from quartercar import Case, InputError
from quartercar.car_case import positions
from quartercar.car_run import damper_law
from quartercar.engine.car import run_car
from quartercar.engine.car_dampers import run_car_dampers
from quartercar.errors import RoadModelWarning
from quartercar.model.car import build_car_model, load_car
from quartercar.specs import ModalSkyhookSpec, SemiActiveSpec
from quartercar.specs.run import LoopSettings, RunSpec

CAR = load_car("c-class-car")
OUTPUTS = ["seat_acc", "fl_body_acc", "rr_wheel_acc", "rl_damper_vel"]


@pytest.fixture(autouse=True)
def _quiet_road():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RoadModelWarning)
        yield


def _roads(steps: int, step: float) -> np.ndarray:
    """Four independent band-limited road velocities [m/s], the same record at every step size."""
    t = np.arange(steps) * step
    rng = np.random.default_rng(7)
    f = rng.uniform(0.5, 40.0, (4, 12))
    phase = rng.uniform(0, 2 * math.pi, (4, 12))
    return 0.02 * np.sin(2 * math.pi * f[None] * t[:, None, None] + phase[None]).sum(axis=2)


@pytest.mark.numerics
def test_a_fixed_coefficient_converges_to_the_exact_linear_car():
    """Every damper at 2500 N s/m (c_min = c_max): the loop, its plant's dampers at 500 and the rest a residual force
    held over each step, against the car built at 2500 and advanced exactly, on the same road. The held
    residual is first order in the step: the error halves as the step halves (0.4-0.6 of it), and at 0.1 ms it is
    below 1 % of each signal's RMS."""
    spec = SemiActiveSpec(c_min=2500.0, c_max=2500.0, valve_time_constant_s=0.0)
    case = Case("hfm-rb", CAR, vehicle="car", controller=spec)
    plant = build_car_model(CAR, "hfm-rb", damper_damping=500.0)
    exact_model = build_car_model(CAR, "hfm-rb", damper_damping=2500.0)
    errors = []
    for step in (2e-4, 1e-4):
        roads = _roads(int(round(2.0 / step)), step)
        loop = LoopSettings(1000.0, 0.0, plant_step_s=step)
        law, places = damper_law(case), positions(case)
        ours = run_car_dampers(plant, roads, step, OUTPUTS, law, spec, loop, places, reference=500.0)
        exact = run_car(exact_model, roads, step, OUTPUTS)
        errors.append(max(np.sqrt(np.mean((ours[k] - exact[k]) ** 2) / np.mean(exact[k] ** 2)) for k in OUTPUTS))
    assert 0.4 < errors[1] / errors[0] < 0.6, errors
    assert errors[1] < 0.01, errors


@pytest.mark.numerics
def test_the_modal_skyhook_with_the_corners_gains_is_the_corners_skyhook():
    """On the body's own velocities, the modal skyhook's forces of least norm with ``c_heave = 4 c_sky``, ``c_pitch =
    c_sky sum x^2``, ``c_roll = c_sky sum y^2`` are each corner's ``c_sky`` times its body point's velocity (the
    C-class car: ``sum x = sum y = sum x y = 0``): the same requests, so the same runs (continuous commands, which no
    rounding moves across a level: 1e-9 of each signal's RMS)."""
    places = [CAR.position(c) for c in ("fl", "fr", "rl", "rr")]
    c_sky = 3000.0
    gains = {
        "c_heave": 4 * c_sky,
        "c_pitch": c_sky * sum(x * x for x, _ in places),
        "c_roll": c_sky * sum(y * y for _, y in places),
    }
    common = {"command": "continuous", "valve_time_constant_s": 0.005}
    run = RunSpec(4.0, seed=3)
    modal = Case("hfm-rb", vehicle="car", controller=ModalSkyhookSpec(velocities="ideal", **gains, **common), run=run)
    corner = Case("hfm-rb", vehicle="car", controller=SemiActiveSpec(c_sky=c_sky, **common), run=run)
    ours, theirs = modal.simulate().signals, corner.simulate().signals
    for name in ("seat_acc", "fl_body_acc", "rr_susp_defl", "roll_acc"):
        scale = np.sqrt(np.mean(theirs[name] ** 2))
        assert np.max(np.abs(ours[name] - theirs[name])) < 1e-9 * scale, name


def test_a_heave_only_modal_skyhook_damps_roll_less_than_the_whole_law():
    """Only the heave channel: heave falls against the softest damper (c_min everywhere) as with the whole modal law,
    and roll falls less than with the roll channel (the dampers a heave request stiffens damp the roll they see
    too: between the softest and the full modal law)."""
    run = RunSpec(30.0, seed=2)

    def values(**gains):
        stats = Case("hfm-rb", vehicle="car", controller=ModalSkyhookSpec(**gains), run=run).bands()
        return stats.value("0-20", "heave_acc"), stats.value("0-20", "roll_acc")

    heave_only, full, soft = values(c_pitch=0.0, c_roll=0.0), values(), values(c_heave=0.0, c_pitch=0.0, c_roll=0.0)
    assert heave_only[0] < 0.8 * soft[0] and full[0] < 0.8 * soft[0]
    assert full[1] < heave_only[1] < soft[1]


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: Case("hfm-rb", controller=ModalSkyhookSpec()), "runs on the car"),
        (lambda: Case("hfm-rb", vehicle="car", controller=SemiActiveSpec()).bands("sampled"), "in time only"),
        (lambda: Case("hfm-rb", vehicle="car", controller=SemiActiveSpec(bump_clearance_m=0.05)), "end stops"),
        (lambda: ModalSkyhookSpec(velocities="estimated"), "accelerometers"),
    ],
)
def test_the_car_dampers_errors_say_what_runs(make, message):
    with pytest.raises(InputError, match=message):
        make()


def test_the_damper_force_is_its_coefficient_times_its_rate():
    """The recorded ``*_damper_force`` is the plant's damping at c_min plus the residual: with on-off commands it is
    c_min or c_max times the damper's rate at every step (rounding: 1e-9 of c_max), never a force the damper cannot
    give (dissipative: force times rate >= 0)."""
    spec = SemiActiveSpec(c_min=300.0, c_max=2500.0, valve_time_constant_s=0.0, command="on-off")
    run = RunSpec(4.0, outputs=("fl_damper_force", "fl_damper_vel", "rr_damper_force", "rr_damper_vel"))
    signals = Case("hfm-rb", vehicle="car", controller=spec, run=run).simulate().signals
    for corner in ("fl", "rr"):
        force, rate = signals[f"{corner}_damper_force"], signals[f"{corner}_damper_vel"]
        moving = np.abs(rate) > 1e-6
        ratio = force[moving] / rate[moving]
        at_a_level = np.minimum(np.abs(ratio - 300.0), np.abs(ratio - 2500.0))
        assert np.max(at_a_level) < 1e-9 * 2500.0 and np.min(force * rate) >= 0.0
        assert np.mean(np.abs(ratio - 2500.0) < 1.0) > 0.1  # the law does switch


def test_the_semiactive_study_on_the_car_reads_its_front_left_corner(tmp_path, capsys):
    """``quartercar semiactive-study --vehicle car``: every corner's damper switches; abrupt on-off switching adds
    50-500 Hz damper force at the front-left corner against the passive damper, a 10 ms valve takes most of it out."""
    import json

    from quartercar.cli import main

    out = tmp_path / "switching"
    argv = ["semiactive-study", "--vehicle", "car", "--laws", "skyhook", "--commands", "on-off", "--valve-ms", "0,10"]
    assert main([*argv, "--duration", "12", "--figures", "none", "--out", str(out)]) == 0
    assert "Damper force 50-500 Hz" in capsys.readouterr().out
    runs = json.loads((out / "switching.json").read_text())["runs"]
    force = {k: v["damper_force 50-500"] for k, v in runs.items()}
    assert force["skyhook on-off 0 ms"] > 1.5 * force["passive"]
    assert force["skyhook on-off 10 ms"] < 0.7 * force["skyhook on-off 0 ms"]
