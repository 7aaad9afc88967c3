"""Wheelbase preview on the car (``quartercar.control.car_preview``) against its oracles: no preview time is the
discrete LQR, the ideal preview never worsens the cost it optimises, its delay line leaves the loop's poles alone,
and the exact sampled loop meets the car in time within 3 standard errors."""

import math
import warnings

import numpy as np
import pytest

from batch_power import batch_power
from quartercar import Case, InputError
from quartercar.analysis.integrate import integrate
from quartercar.car_case import car_sampled
from quartercar.control.car_preview import preview_periods
from quartercar.errors import RoadModelWarning
from quartercar.model.car import CORNERS
from quartercar.specs import ActuatorSpec, LqrPreviewSpec, LqrSpec
from quartercar.specs.controllers import DEFAULT_WEIGHTS
from quartercar.specs.run import LoopSettings, RoadSpec


@pytest.fixture(autouse=True)
def _quiet_road():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RoadModelWarning)
        yield


#: The same LQR without preview: the discrete design on the plant with its actuators.
WITHOUT = LqrSpec(design="discrete", include_actuator=True)


def _case(spec, **specs):
    return Case("hfm-rb", vehicle="car", controller=spec, actuator=ActuatorSpec("first-order"), **specs)


def _objective(case) -> float:
    """The time average of the four corners' unified objectives (each corner's body acceleration, travel, tire
    deflection and velocities with the LQR's weights) in the exact sampled loop: what the discrete LQR and its
    preview minimise (their cost is its exact sampling over a period). Integrated to the plant step's Nyquist
    frequency, relative 1e-8."""
    weights = DEFAULT_WEIGHTS.output_weights()
    names = [f"{c}_{name}" for c in CORNERS for name in weights]
    loop = car_sampled(case, names)
    top = 0.5 / case.loop.plant_step_s
    power = integrate(lambda f: loop.psd(names, f).T, 1e-9, top, loop.lines_hz(0.0, top), 1e-8)
    return float(sum(weights[name[3:]] * p for name, p in zip(names, power)))


@pytest.mark.numerics
def test_no_preview_time_is_the_discrete_lqr():
    """``horizon_s = 0``: the law is the discrete LQR on the same design (its spectra to 1e-12 of the largest: the
    same Riccati solution, the preview's columns zero)."""
    f = np.geomspace(0.5, 500.0, 200)
    names = ["seat_acc", "rl_body_acc", "rr_force"]
    ours = car_sampled(_case(LqrPreviewSpec(horizon_s=0.0)), names).psd(names, f)
    theirs = car_sampled(_case(WITHOUT), names).psd(names, f)
    for k, name in enumerate(names):
        assert np.max(np.abs(ours[k] - theirs[k])) <= 1e-12 * theirs[k].max(), name


@pytest.mark.numerics
@pytest.mark.parametrize(
    ("speed", "rate", "delay"), [(20.0, 1000.0, 0.0), (10.0, 500.0, 0.002), (30.0, 1000.0, 0.0013)]
)
def test_the_ideal_preview_never_worsens_the_cost_it_optimises(speed, rate, delay):
    """The objective falls as the preview time grows, none, half the wheelbase's, all of it, at several speeds,
    rates and delays, on the road the design assumes (coherent tracks: the rear wheels on the front's, ``L / v``
    later). The integrals' tolerance (1e-8) is far below the differences (percent)."""
    road = RoadSpec(speed_mps=speed, coherence="coherent")
    loop = LoopSettings(rate, delay)
    ell, count = preview_periods(2.84, speed, 1.0 / rate, delay, None)
    assert count == ell + 1 > 0
    half = 0.5 * count / rate
    costs = [_objective(_case(LqrPreviewSpec(horizon_s=h), road=road, loop=loop)) for h in (0.0, half, None)]
    assert costs[2] < costs[1] < costs[0], costs


@pytest.mark.numerics
def test_the_ideal_preview_s_delay_line_leaves_the_loop_s_poles_alone():
    """The preview reads the roads only: its delay line is outside the loop, whose lifted poles are the LQR's (and,
    the zeros of the commands the loop and the law remember, without a delay). Rounding: 1e-12."""
    ours = car_sampled(_case(LqrPreviewSpec()), ["seat_acc"]).poles
    theirs = car_sampled(_case(WITHOUT), ["seat_acc"]).poles
    ours, theirs = ours[np.abs(ours) > 1e-9], theirs[np.abs(theirs) > 1e-9]
    assert np.allclose(np.sort_complex(ours), np.sort_complex(theirs), rtol=0, atol=1e-12)


@pytest.mark.parametrize("preview", ["ideal", "estimated"])
def test_the_preview_in_time_meets_its_exact_sampled_bands(preview):
    """The preview at 1 kHz with a 1 ms delay and first-order actuators, 160 s at 0.5 ms steps on isotropic tracks
    (its delay line of 139 periods per front wheel; estimated: with the front sensors' noise): the power of the
    rear-left body (0-20 and 20-50 Hz), the seat (50-400 Hz) and a rear force, from 16 batches of 10 s, within 3
    standard errors of the exact sampled loop's (the same held road, roads' means, noise and loop: no other
    allowance)."""
    step = 5e-4
    loop = LoopSettings(1000.0, 0.001, plant_step_s=step)
    case = _case(LqrPreviewSpec(preview=preview), loop=loop)
    case = case.replace(run=case.run.replace(duration_s=160.0, seed=4))
    run = case.simulate()
    checks = (("rl_body_acc", (0.0, 20.0)), ("rl_body_acc", (20.0, 50.0)), ("seat_acc", (50.0, 400.0)))
    checks += (("rl_force", (0.0, 400.0)),)
    exact = car_sampled(case, ["rl_body_acc", "seat_acc", "rl_force"])
    for name, (f1, f2) in checks:
        lines = exact.lines_hz(f1, f2)
        exact_power = integrate(lambda f, name=name: exact.psd([name], f).T, max(f1, 1e-9), f2, lines)[0]
        mean, error = batch_power(run.signals[name][: 16 * 20_000], step, 16, f1, f2)
        assert abs(mean - exact_power) < 3 * error, (name, f1, mean, exact_power, error)


@pytest.mark.numerics
def test_the_estimated_preview_lies_between_none_and_the_ideal_road():
    """On the road the design assumes (coherent tracks), the front sensors' estimate of the front road buys part of
    what the ideal road buys: the objective lies strictly between the ideal preview's and none's."""
    road = RoadSpec(coherence="coherent")
    costs = {
        name: _objective(_case(spec, road=road))
        for name, spec in (
            ("none", LqrPreviewSpec(horizon_s=0.0)),
            ("estimated", LqrPreviewSpec(preview="estimated")),
            ("ideal", LqrPreviewSpec()),
        )
    }
    assert costs["ideal"] < costs["estimated"] < costs["none"], costs


@pytest.mark.numerics
def test_the_estimated_preview_s_poles_are_the_lqr_s_and_its_filter_s():
    """Separation: the estimate's error evolves with ``(I - M C) Phi`` whatever the commands, so the loop's lifted
    poles (its delay line inside the law) are the LQR's and the filter's, and zeros. Every pole above 1e-3 is matched
    within 1e-7, and there are as many."""
    from quartercar.control.car_preview import _front_sensors
    from quartercar.control.kinds import filter_road

    case = _case(LqrPreviewSpec(preview="estimated"))
    ours = car_sampled(case, ["seat_acc"]).poles
    phi, _, _, C_y, _, M, _, _ = _front_sensors(
        case.plant(), case.controller, filter_road(case).velocity_psd, case.loop
    )
    expected = np.concatenate(
        [car_sampled(_case(WITHOUT), ["seat_acc"]).poles, np.linalg.eigvals((np.eye(len(phi)) - M @ C_y) @ phi)]
    )
    big, wanted = ours[np.abs(ours) > 1e-3], expected[np.abs(expected) > 1e-3]
    assert big.size == wanted.size
    assert max(np.min(np.abs(big - z)) for z in wanted) < 1e-7


def test_the_preview_lowers_the_rear_and_leaves_the_front():
    """What preview is for: the rear body's 20-50 Hz falls by more than a third against the same LQR without it, the
    front body's moves by less than the rear's."""
    ours, theirs = _case(LqrPreviewSpec()).bands(), _case(WITHOUT).bands()
    rear = ours.value("20-50", "rl_body_acc") / theirs.value("20-50", "rl_body_acc")
    front = ours.value("20-50", "fl_body_acc") / theirs.value("20-50", "fl_body_acc")
    assert rear < 2 / 3 and abs(1 - front) < abs(1 - rear)


def test_a_delay_longer_than_the_wheelbase_s_time_says_there_is_no_preview():
    """At 100 Hz with a 200 ms delay (the wheelbase takes 142 ms at 20 m/s) the law is the LQR without preview, and
    the case says so instead of answering silently."""
    from quartercar.errors import ParameterWarning

    with pytest.warns(ParameterWarning, match="leaves no control period"):
        _case(LqrPreviewSpec(), loop=LoopSettings(100.0, 0.2)).bands()


def test_preview_periods_count_the_wheelbase_less_the_delay():
    """``round((L / v - d) / T) - 1`` periods from the front road's mean to the rear command, all previewed by
    default; none when the delay is longer than the wheelbase's time."""
    assert preview_periods(2.84, 20.0, 1e-3, 0.0, None) == (141, 142)
    assert preview_periods(2.84, 20.0, 1e-3, 0.002, 0.05) == (139, 50)
    assert preview_periods(2.84, 20.0, 1e-3, 0.2, None)[1] == 0
    assert math.isclose(2.84 / 20.0, 0.142)


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: Case("hfm-rb", controller=LqrPreviewSpec()), "runs on the car"),
        (lambda: LqrPreviewSpec(design="continuous"), 'takes design = "discrete" only'),
        (lambda: LqrPreviewSpec(preview="estimate"), "estimated"),
        (lambda: _case(LqrPreviewSpec(horizon_s=-1.0)), "horizon_s"),
        (lambda: _case(LqrPreviewSpec()).bands("continuous"), "continuous counterpart is not built"),
    ],
)
def test_the_preview_s_errors_say_what_to_do(make, message):
    with pytest.raises(InputError, match=message):
        make()
