"""The car's LQG on its production sensor set (``quartercar.control.car_lqg``) against its oracles: with one actuator
it is the corner's LQG matrix for matrix, the car's harmonic form under the corner's LQG is the corner's exact
sampled loop, its lifted poles are the LQR's and the filter's (separation), and the car in time meets its exact
bands within 3 standard errors."""

import dataclasses
import warnings

import numpy as np
import pytest

from batch_power import batch_power
from quartercar import Case, InputError
from quartercar.analysis.car_sampled import car_sampled_loop, lifted_feedback_poles
from quartercar.analysis.integrate import integrate
from quartercar.car_case import car_sampled
from quartercar.control.car_law import CarLaw, state_feedback_law
from quartercar.control.car_lqg import car_sensor_names, car_sensor_rows, lqg_law
from quartercar.control.kinds import filter_road
from quartercar.control.lqg import kalman_gain, road_process_noise
from quartercar.control.lqr import discretize_cost, dlqr, unified_objective
from quartercar.control.sensors import measured_rows, noise_rms
from quartercar.errors import RoadModelWarning
from quartercar.specs import ActuatorSpec, LqgSpec
from quartercar.specs.run import LoopSettings

#: 1 kHz with a delay of one and a half periods: the predictor's whole period and the remainder's split hold.
LOOP = LoopSettings(1000.0, 0.0015)


@pytest.fixture(autouse=True)
def _quiet_road():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RoadModelWarning)
        yield


def _corner_case():
    return Case("hfm-rb", controller=LqgSpec(), actuator=ActuatorSpec("first-order"), loop=LOOP)


def _one_corner_car(plant):
    """The corner's plant with its force and road as the car's columns (one of each)."""
    return dataclasses.replace(
        plant, B_u=plant.B_u[:, None], B_w=plant.B_w[:, None], D_u=plant.D_u[:, None], D_w=plant.D_w[:, None]
    )


@pytest.mark.numerics
@pytest.mark.parametrize(
    "options", [{}, {"hf_weight": 1.0}, {"sensors": ("state",), "hf_weight": 10.0}], ids=["lqg", "weighted", "lqr"]
)
def test_the_car_lqg_with_one_actuator_is_the_corner_s_lqg(options):
    """``lqg_law`` on the corner's plant, its unified objective and sensors is the corner's LQG as it runs
    (``from_lqg`` of ``LqgController``: two independent builds of the filter, predictor and law), matrix for matrix:
    with the production sensors, with the band weight, and on every state without noise with the band weight (the
    full-state LQR as a dynamic law). The same Riccati solutions in another order of operations: 1e-9 of each
    matrix's largest entry."""
    case = _corner_case().replace(controller=LqgSpec(**options))
    plant, spec = case.plant(), case.controller
    corner = case.kind.sampled(spec, case)
    C_x, D = measured_rows(plant, spec.sensors)
    full = spec.sensors == ("state",)
    weighting = (spec.hf_weight, spec.hf_band_hz, ("body_acc",)) if spec.hf_weight else None
    ours = lqg_law(
        plant,
        unified_objective(plant, spec.lqr_weights()),
        (C_x, D, np.zeros(plant.n_states) if full else noise_rms(spec.sensors)),
        spec.noise_scale,
        filter_road(case).velocity_psd,
        LOOP.control_period_s,
        LOOP.delay_s,
        weighting=weighting,
    )
    pairs = {
        "A": (ours.A, corner.A),
        "B": (ours.B, corner.B),
        "C": (ours.C[0], corner.C),
        "D": (ours.D[0], corner.D),
        "M_u": (ours.measured_command[:, 0], corner.measured_command),
        "sigma": (ours.noise_rms, corner.noise_rms),
    }
    for name, (mine, theirs) in pairs.items():
        assert np.shape(mine) == np.shape(theirs), name
        assert np.max(np.abs(mine - theirs)) <= 1e-9 * max(np.max(np.abs(theirs)), 1e-300), name


@pytest.mark.numerics
def test_the_car_s_harmonic_form_under_the_corner_s_lqg_is_the_corner_s_sampled_loop():
    """The car's exact sampled loop with a dynamic law (the estimate, the held command's feedthrough into the
    accelerometers, the samples' noise), on a car of one corner with the corner's LQG, gives the corner's exact
    sampled PSDs (its own harmonic form): two formulas of the same loop, 1e-8 of the largest."""
    case = _corner_case()
    plant, corner = case.plant(), case.kind.sampled(case.controller, case)
    law = CarLaw(
        corner.A,
        corner.B,
        corner.C[None],
        corner.D[None],
        corner.on(plant.state_names),
        corner.measured_command[:, None],
        corner.noise_rms,
        corner.measurements,
    )
    names = ["body_acc", "wheel_acc", "susp_defl", "force"]
    loop = car_sampled_loop(_one_corner_car(plant), law, case.loop, case.roughness, [(0.0, 0.0)], "coherent", names)
    f = np.geomspace(0.5, 500.0, 400)
    ours, theirs = loop.psd(names, f), case.sampled(names).psd(names, f)
    for k, name in enumerate(names):
        assert np.max(np.abs(ours[k] - theirs[k])) < 1e-8 * theirs[k].max(), name


@pytest.mark.numerics
def test_the_car_lqg_s_lifted_poles_are_the_lqr_s_and_the_filter_s():
    """Separation on the whole car with its 11 production sensors: the loop's lifted poles are those of the same
    discrete LQR on the exact state and those of the estimation error, ``(I - M C) Phi`` (and zeros: the commands
    the law remembers). Every pole above 1e-3 in modulus is matched within 1e-7 (eigenvalues of a 70-state matrix
    whose poles are simple)."""
    case = Case("hfm-rb", vehicle="car", controller=LqgSpec(), loop=LoopSettings(1000.0, 0.0))
    plant, T = case.plant(), case.loop.control_period_s
    law = car_sampled(case, ["seat_acc"]).law
    assert law.measurements == car_sensor_names(("body_acc", "wheel_acc", "susp_defl"))
    assert len(law.measurements) == 11
    from quartercar.control.car import car_unified_objective

    phi, gamma, q_d, r_d, n_d = discretize_cost(plant.A, plant.B_u, *car_unified_objective(plant), T)
    K = dlqr(phi, gamma, q_d, r_d, n_d)[0]
    C_x, _, sigma = car_sensor_rows(plant, law.measurements)
    M = kalman_gain(phi, C_x, road_process_noise(plant, T, filter_road(case).velocity_psd), np.diag(sigma**2))
    steps = case.loop.steps_per_period
    phi_h, g_h = car_sampled(case, ["seat_acc"]).phi, car_sampled(case, ["seat_acc"]).g_u
    ours = lifted_feedback_poles(phi_h, g_h, law, steps, 0)
    expected = np.concatenate(
        [
            lifted_feedback_poles(phi_h, g_h, state_feedback_law(K), steps, 0),
            np.linalg.eigvals((np.eye(plant.n_states) - M @ C_x) @ phi),
        ]
    )
    big, wanted = ours[np.abs(ours) > 1e-3], expected[np.abs(expected) > 1e-3]
    assert big.size == wanted.size
    assert max(np.min(np.abs(big - z)) for z in wanted) < 1e-7


def test_the_car_lqg_in_time_meets_its_exact_sampled_bands():
    """The production-sensor LQG at 500 Hz with a 1 ms delay and first-order actuators, 160 s at 1 kHz on isotropic
    tracks with the sensors' noise: the power of the seat (0-20 and 50-400 Hz) and of a force, from 16 batches of
    10 s, within 3 standard errors of the exact sampled loop's (the same held road, loop and noise)."""
    loop = LoopSettings(500.0, 0.001, plant_step_s=1e-3)
    case = Case("hfm-rb", vehicle="car", controller=LqgSpec(), actuator=ActuatorSpec("first-order"), loop=loop)
    case = case.replace(run=case.run.replace(duration_s=160.0, seed=3))
    run = case.simulate()
    exact = car_sampled(case, ["seat_acc", "fl_force"])
    batch = 10_000
    for name, (f1, f2) in (("seat_acc", (0.0, 20.0)), ("seat_acc", (50.0, 400.0)), ("fl_force", (0.0, 400.0))):
        lines = exact.lines_hz(f1, f2)
        exact_power = integrate(lambda f, name=name: exact.psd([name], f).T, max(f1, 1e-9), f2, lines)[0]
        mean, error = batch_power(run.signals[name][: 16 * batch], 1e-3, 16, f1, f2)
        assert abs(mean - exact_power) < 3 * error, (name, f1, mean, exact_power, error)


@pytest.mark.numerics
def test_the_sensors_noise_adds_power_in_proportion_to_its_variance():
    """For the same filter and law, the samples' noise adds to every PSD a term in proportion to ``sigma^2``
    (independent of the road): doubling every sensor's noise adds four times the power. Rounding of the
    differences of PSDs: 1e-9 of the PSD."""
    case = Case("hfm-rb", vehicle="car", controller=LqgSpec())
    loop = car_sampled(case, ["seat_acc", "rr_force"])
    f = np.geomspace(1.0, 500.0, 200)

    def psd(scale):
        law = dataclasses.replace(loop.law, noise_rms=scale * loop.law.noise_rms)
        return dataclasses.replace(loop, law=law).psd(["seat_acc", "rr_force"], f)

    quiet, noisy, twice = psd(0.0), psd(1.0), psd(2.0)
    assert np.all(noisy - quiet > 0)
    assert np.max(np.abs((twice - quiet) - 4 * (noisy - quiet)) / twice) < 1e-9


def test_the_car_sensor_names_expand_per_corner_and_the_body_s_three():
    """``body_acc`` is the ECS's three body accelerometers, other names one per corner, a prefixed name itself."""
    assert car_sensor_names(("body_acc", "wheel_acc", "rr_susp_defl_body")) == (
        "fl_body_acc",
        "fr_body_acc",
        "rl_body_acc",
        "fl_wheel_acc",
        "fr_wheel_acc",
        "rl_wheel_acc",
        "rr_wheel_acc",
        "rr_susp_defl_body",
    )


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"sensors": ("fl_whel_acc",)}, "did you mean 'fl_wheel_acc'"),
        ({"command_lowpass_hz": 50.0}, "command_lowpass_hz does not run on the car"),
        ({"anti_alias_hz": 400.0}, "anti_alias_hz does not run on the car"),
    ],
)
def test_the_car_lqg_s_errors_say_what_to_do(options, message):
    """Each names the key and what the car takes; a car corner's sensor on the quarter car says where it belongs."""
    with pytest.raises(InputError, match=message):
        Case("hfm-rb", vehicle="car", controller=LqgSpec(**options)).bands()
    with pytest.raises(InputError, match="on a corner of the whole car"):
        Case("hfm-rb", controller=LqgSpec(sensors=("rr_wheel_acc",))).bands()


@pytest.mark.numerics
def test_the_car_lqg_on_every_state_is_the_discrete_lqr():
    """The sensor ``state`` on the car, no delay and no band weight: the law is the discrete LQR on the plant with its
    actuators (``u = -K x(t_k)``) with the LQG's regularisation of a cost that does not weigh the forces themselves,
    ``R = 1e-9`` (the corner's; its spectra to 1e-10 of the largest: the same Riccati solution through the estimate's
    identity gain)."""
    from quartercar.specs import LqrSpec

    f = np.geomspace(0.5, 500.0, 200)
    names = ["seat_acc", "fl_body_acc", "rr_force"]
    specs = {"actuator": ActuatorSpec("first-order"), "loop": LoopSettings(1000.0, 0.0)}
    ours = car_sampled(Case("hfm-rb", vehicle="car", controller=LqgSpec(sensors=("state",)), **specs), names)
    lqr = LqrSpec(design="discrete", include_actuator=True, command_weight=1e-9)
    theirs = car_sampled(Case("hfm-rb", vehicle="car", controller=lqr, **specs), names)
    for k, (a, b) in enumerate(zip(ours.psd(names, f), theirs.psd(names, f))):
        assert np.max(np.abs(a - b)) < 1e-10 * b.max(), names[k]


def test_the_car_lqg_has_no_continuous_counterpart_yet():
    with pytest.raises(InputError, match="continuous counterpart is not built"):
        Case("hfm-rb", vehicle="car", controller=LqgSpec()).bands("continuous")


@pytest.mark.numerics
def test_a_warp_of_forces_held_in_actuator_states_is_weighed_as_their_heave():
    """With first-order actuators the forces are states, and the body's heave, pitch and roll accelerations do not
    see one direction of them (the warp: + - - +, scaled by the tracks). The objective weighs it as it weighs the
    forces' heave (the continuous design's rule for forces that are inputs), so the LQG's force stays near the
    corner's instead of chasing the wheels (388 against 941 N on the C-class car on isotropic tracks). The warp is
    found here independently, as the null space of the body's three accelerations; an eigenvector to rounding: 1e-9."""
    from quartercar.control.car import car_unified_objective

    plant = Case("hfm-rb", vehicle="car", controller=LqgSpec(), actuator=ActuatorSpec("first-order")).plant()
    Q, _, _ = car_unified_objective(plant)
    rows = np.array([plant.C[plant.output_names.index(f"{c}_force")] for c in ("fl", "fr", "rl", "rr")])
    body = np.array([plant.C[plant.output_names.index(name)] for name in ("heave_acc", "pitch_acc", "roll_acc")])
    warp = np.linalg.svd(body @ rows.T)[2][-1]  # the forces' direction the body does not feel
    assert np.max(np.abs(body @ rows.T @ warp)) < 1e-9 * np.max(np.abs(body @ rows.T))
    weight, heave = rows @ Q @ rows.T, np.full(4, 0.5)
    assert warp @ weight @ warp == pytest.approx(heave @ weight @ heave, rel=1e-9)
