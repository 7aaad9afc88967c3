"""LQG: the Kalman gain against the Riccati recursion, the process noise against quadrature, the closed
loop's poles against the separation principle, white innovations of the predicted covariance, noiseless
LQG close to the discrete LQR, and clear errors."""

import numpy as np
import pytest
import scipy.integrate
import scipy.optimize

from quartercar import Case, InputError, build_model
from quartercar.control.lqg import LqgController, check_observable, kalman_gain, road_process_noise, sensor_rows
from quartercar.engine.limits import ActuatorLimits
from quartercar.engine.loop import simulate_loop
from quartercar.model.actuators import with_first_order_lag
from quartercar.road.roughness import RoadRoughness
from quartercar.road.synthesis import white_velocity_road
from quartercar.specs.controllers import DEFAULT_WEIGHTS, LqgSpec
from quartercar.specs.run import LoopSettings, RunSpec

ROAD_PSD = RoadRoughness.from_class("C", 20.0).velocity_psd
SENSORS = ("body_acc", "wheel_acc", "susp_defl")


def test_kalman_gain_is_the_best_stationary_gain(rng):
    """The error covariance of a gain G solves a Lyapunov equation (no Riccati): at the DARE gain it equals
    the DARE's covariance, and every other gain gives a larger posterior error (the filter is optimal).

    (The plain Riccati recursion is no practical oracle: its slowest mode, the whole car heaving on the
    tire, which accelerometers and a deflection sensor see only through the tire spring, needs ~10^6 steps.)
    """
    plant = build_model("lfm")
    c = LqgController(SENSORS, ROAD_PSD, DEFAULT_WEIGHTS)
    c.reset(plant, 1e-3)
    W = road_process_noise(plant, 1e-3, ROAD_PSD)
    V = np.diag(c.sigma**2)
    eye = np.eye(plant.n_states)

    def posterior(G):
        A = c.phi @ (eye - G @ c.C)
        prior = scipy.linalg.solve_discrete_lyapunov(A, c.phi @ G @ V @ G.T @ c.phi.T + W)
        return prior, (eye - G @ c.C) @ prior @ (eye - G @ c.C).T + G @ V @ G.T

    prior, best = posterior(c.M)
    dare = scipy.linalg.solve_discrete_are(c.phi.T, c.C.T, W, V)
    np.testing.assert_allclose(prior, dare, rtol=1e-6, atol=1e-9 * np.abs(dare).max())
    for _ in range(5):
        other = c.M * (1.0 + 1e-3 * rng.standard_normal(c.M.shape))
        assert np.abs(np.linalg.eigvals(c.phi @ (eye - other @ c.C))).max() < 1.0  # small enough to stay stable
        assert np.trace(posterior(other)[1]) > np.trace(best)


def test_process_noise_equals_the_covariance_integral():
    plant = build_model("lfm")
    period = 2e-3
    q = np.outer(plant.B_w, plant.B_w) * ROAD_PSD / 2.0

    def integrand(s):
        e = scipy.linalg.expm(plant.A * s)
        return e @ q @ e.T

    reference, _ = scipy.integrate.quad_vec(integrand, 0.0, period, epsabs=1e-16, epsrel=1e-12)
    np.testing.assert_allclose(road_process_noise(plant, period, ROAD_PSD), reference, rtol=1e-9, atol=1e-16)


@pytest.mark.parametrize("model_name, delay_s", [("lfm", 0.0), ("hfm-rb", 0.0), ("hfm-rb", 1.5e-3)])
def test_separation_of_controller_and_estimator(model_name, delay_s, rng):
    """Two samples of the controller's own update: the error ``e = x - x^`` obeys ``e+ = (I - M C) Phi e``
    whatever the state and the commands (also with a delay), and without delay the state obeys
    ``x+ = (Phi - Gamma K) x + Gamma K e``, so the closed loop's poles are those of the LQR and of the
    filter (both inside the unit circle)."""
    plant = build_model(model_name)
    c = LqgController(SENSORS, ROAD_PSD, DEFAULT_WEIGHTS, 0.0, 2, delay_s)
    c.reset(plant, 1e-3)
    n, q = plant.n_states, c.q
    gamma_k = np.outer(c.gamma, c.K)
    estimator = (np.eye(n) - c.M @ c.C) @ c.phi
    for _ in range(5):
        x = rng.standard_normal(n)
        c.estimate, c.history = rng.standard_normal(n), rng.standard_normal(q + 2)
        u = c.command(0.0, x)
        e = x - c.estimate
        x_next = c.phi @ x + c.g_old * c.history[q + 1] + c.g_new * c.history[q]  # the plant over period k
        if q == 0 and delay_s == 0.0:
            expected = (c.phi - gamma_k) @ x + gamma_k @ e
            np.testing.assert_allclose(c.history[0], u)
            np.testing.assert_allclose(x_next, expected, rtol=1e-10, atol=1e-12 * np.abs(x_next).max())
        c.command(1e-3, x_next)
        e_next = x_next - c.estimate
        np.testing.assert_allclose(e_next, estimator @ e, rtol=1e-9, atol=1e-10 * np.abs(e).max())
    assert np.abs(np.linalg.eigvals(c.phi - gamma_k)).max() < 1.0
    assert np.abs(np.linalg.eigvals(estimator)).max() < 1.0


def _innovations(delay_s, assumed_delay_s):
    period = 1e-3
    plant = build_model("hfm-rb")
    c = LqgController(SENSORS, ROAD_PSD, DEFAULT_WEIGHTS, 1.0, 2, assumed_delay_s)
    road = white_velocity_road(RoadRoughness.from_class("C", 20.0), 300_000, 1e-4, seed=3)
    simulate_loop(plant, c, road, LoopSettings(1.0 / period, delay_s))
    W = road_process_noise(plant, period, ROAD_PSD)
    P = scipy.linalg.solve_discrete_are(c.phi.T, c.C.T, W, np.diag(c.sigma**2))
    predicted = np.diag(c.C @ P @ c.C.T + np.diag(c.sigma**2))
    return np.array(c.innovations)[2000:], predicted  # after the filter's transient


@pytest.mark.parametrize("delay_s", [0.0, 1e-3, 1.5e-3])
def test_innovations_are_white_with_the_predicted_covariance(delay_s):
    """Also under a delay of one and of one and a half periods: the filter's exact delayed map."""
    nu, predicted = _innovations(delay_s, delay_s)
    # The sample variance of ~28 000 samples is within a few per cent of the prediction.
    np.testing.assert_allclose(nu.var(axis=0), predicted, rtol=0.06)
    bound = 4.0 / np.sqrt(len(nu))  # 4 sigma of a white sequence's sample autocorrelation
    for k in range(nu.shape[1]):
        x = nu[:, k] - nu[:, k].mean()
        rho = [x[:-lag] @ x[lag:] / (x @ x) for lag in range(1, 6)]
        assert max(abs(r) for r in rho) < bound, (SENSORS[k], rho)


def test_a_filter_that_ignores_the_delay_has_coloured_innovations():
    """The negative control of the test above: the delay left out of the filter's model shows."""
    nu, predicted = _innovations(1e-3, 0.0)
    assert nu[:, 0].var() > 3.0 * predicted[0]
    x = nu[:, 0] - nu[:, 0].mean()
    assert x[:-1] @ x[1:] / (x @ x) > 0.5


def test_noiseless_lqg_is_close_to_the_discrete_lqr():
    def bands(controller):
        case = Case.from_dict({"model": {"name": "hfm-rb"}, "controller": controller, "run": {"duration_s": 12.0}})
        return case.simulate().metrics().bands

    lqg = bands({"kind": "lqg", "noise_scale": 0.0})
    lqr = bands({"kind": "lqr", "design": "discrete"})
    for band in ("0-20", "20-50", "50-500"):
        assert lqg[band]["body_acc"] == pytest.approx(lqr[band]["body_acc"], rel=0.02)
    noisy = bands({"kind": "lqg", "sensors": ["body_acc"]})
    assert noisy["50-500"]["body_acc"] > lqg["50-500"]["body_acc"]  # one noisy sensor costs full-band


def test_sensor_rows_of_body_side_deflection():
    plant = build_model("hfm-rb")
    C, D = sensor_rows(plant, ["susp_defl_body"])
    x = np.arange(1.0, plant.n_states + 1)
    expected = x[plant.state_names.index("body_rel_disp")] - x[plant.state_names.index("hub_rel_disp")]
    assert C @ x == pytest.approx([expected]) and D == pytest.approx([0.0])


def test_errors_name_the_sensor_and_the_mode():
    with pytest.raises(InputError, match="did you mean 'body_acc'"):
        LqgSpec(sensors=("body_ac",))
    with pytest.raises(InputError, match="twice"):
        LqgSpec(sensors=("body_acc", "body_acc"))
    with pytest.raises(InputError, match="noise_scale"):
        LqgSpec(noise_scale=-1.0)
    with pytest.raises(InputError, match="Riccati"):
        kalman_gain(np.eye(2) * 1.5, np.zeros((1, 2)), np.eye(2), np.eye(1))  # unstable and unseen
    with pytest.raises(InputError, match="list of sensor names"):
        LqgSpec(sensors=())
    with pytest.raises(InputError, match="at least one sensor"):
        sensor_rows(build_model("lfm"), [])
    phi = np.diag([0.5, 0.9])
    with pytest.raises(InputError, match="unobservable.*mostly b"):
        check_observable(phi, np.array([[1.0, 0.0]]), ["a", "b"])
    check_observable(phi, np.array([[1.0, 1.0]]), ["a", "b"])
    with pytest.raises(InputError, match="noise"):
        LqgController(SENSORS, ROAD_PSD, DEFAULT_WEIGHTS, noise_scale=float("nan"))
    with pytest.raises(InputError, match=r"\[controller\] sensors"):
        Case.from_dict({"controller": {"kind": "lqg", "sensors": ["wheel_accel"]}})


def test_observability_does_not_depend_on_state_units():
    """The actuator force [N] beside displacements [m] once fooled an unscaled PBH test: accelerometers see it."""
    plant = with_first_order_lag(build_model("hfm-rb"))
    phi = scipy.linalg.expm(plant.A * 1e-3)
    C, _ = sensor_rows(plant, ["body_acc", "wheel_acc"])
    check_observable(phi, C, plant.state_names)
    units = np.diag([1e6, 1.0])  # an unobservable mode stays unobservable in other units
    phi2, c2 = np.diag([0.5, 0.9]), np.array([[1.0, 0.0]])
    with pytest.raises(InputError, match="mostly b"):
        check_observable(np.linalg.inv(units) @ phi2 @ units, c2 @ units, ["a", "b"])


@pytest.mark.parametrize(
    "delay_s, limits, options",
    [
        (0.0, ActuatorLimits(), {}),
        (1.5e-3, ActuatorLimits(), {}),
        (1e-3, ActuatorLimits(150.0, 2e5), {}),
        (1e-3, ActuatorLimits(), {"hf_weight": 10.0, "command_lowpass_hz": 100.0}),  # filter states, low-pass
        (0.0, ActuatorLimits(), {"anti_alias_hz": 200.0}),
    ],
)
def test_the_compiled_loop_equals_the_per_period_python_loop(delay_s, limits, options):
    from quartercar.control.lqg import with_anti_alias_filters

    plant = with_first_order_lag(build_model("hfm-rb"))
    options = dict(options)
    if "anti_alias_hz" in options:
        plant = with_anti_alias_filters(plant, list(SENSORS), options.pop("anti_alias_hz"))
    road = white_velocity_road(RoadRoughness.from_class("C", 20.0), 40_000, 1e-4, seed=4)
    runs = []
    for compiled in (True, False):
        c = LqgController(SENSORS, ROAD_PSD, DEFAULT_WEIGHTS, 1.0, 2, delay_s, compiled=compiled, **options)
        result = simulate_loop(plant, c, road, LoopSettings(1000.0, delay_s), limits=limits)
        runs.append((result, np.array(c.innovations)))
    (fast, nu_fast), (slow, nu_slow) = runs
    scale = np.abs(slow.commands).max()
    np.testing.assert_allclose(fast.commands, slow.commands, rtol=0, atol=1e-9 * scale)
    spread = np.abs(nu_slow).max(axis=0)
    np.testing.assert_allclose(nu_fast / spread, nu_slow / spread, rtol=0, atol=1e-9)
    np.testing.assert_allclose(fast.signals["body_acc"], slow.signals["body_acc"], rtol=0, atol=1e-9)
    if limits.active:
        assert np.abs(fast.commands).max() <= 150.0 + 1e-9 and np.mean(np.abs(fast.commands) > 149.0) > 0.1


def test_saturated_commands_keep_the_innovations_white():
    """The filter knows the limited command, so its model stays exact while the actuator saturates."""
    period = 1e-3
    plant = build_model("hfm-rb")
    c = LqgController(SENSORS, ROAD_PSD, DEFAULT_WEIGHTS, 1.0, 2)
    road = white_velocity_road(RoadRoughness.from_class("C", 20.0), 300_000, 1e-4, seed=3)
    result = simulate_loop(plant, c, road, LoopSettings(1.0 / period), limits=ActuatorLimits(150.0))
    assert np.mean(np.abs(result.commands) >= 150.0 - 1e-9) > 0.2  # saturated a fifth of the time or more
    nu = np.array(c.innovations)[2000:]
    W = road_process_noise(plant, period, ROAD_PSD)
    P = scipy.linalg.solve_discrete_are(c.phi.T, c.C.T, W, np.diag(c.sigma**2))
    np.testing.assert_allclose(nu.var(axis=0), np.diag(c.C @ P @ c.C.T + np.diag(c.sigma**2)), rtol=0.06)


def test_the_command_low_pass_filters_the_designed_law():
    """u_k = a u_(k-1) + (1 - a) v_k with v_k the unfiltered law on the same estimate (the per-period path:
    the same samples through a filtered and an unfiltered controller); a corner far above the control rate
    is no filter, bit for bit."""
    plant = with_first_order_lag(build_model("hfm-rb"))
    filtered = LqgController(SENSORS, ROAD_PSD, DEFAULT_WEIGHTS, command_lowpass_hz=100.0)
    plain = LqgController(SENSORS, ROAD_PSD, DEFAULT_WEIGHTS)
    for c in (filtered, plain):
        c.reset(plant, 1e-3)
    a = np.exp(-2 * np.pi * 100.0 * 1e-3)
    states = np.random.default_rng(8).standard_normal((50, plant.n_states)) * 1e-3
    previous = 0.0
    for k, x in enumerate(states):
        plain.estimate = filtered.estimate.copy()  # the same estimate before the sample
        plain.history = filtered.history.copy()
        plain.rng = np.random.default_rng(k)
        filtered.rng = np.random.default_rng(k)
        u, v = filtered.command(k * 1e-3, x), plain.command(k * 1e-3, x)
        assert u == pytest.approx(a * previous + (1 - a) * v, rel=1e-10, abs=1e-12)  # two estimators' gemv sums
        previous = u
    far = LqgController(SENSORS, ROAD_PSD, DEFAULT_WEIGHTS, command_lowpass_hz=1e12)
    far.reset(plant, 1e-3)
    assert far.c_prev == 0.0 and np.array_equal(far.K, plain.K)
    with pytest.raises(InputError, match="command low-pass corner"):
        LqgController(SENSORS, ROAD_PSD, DEFAULT_WEIGHTS, command_lowpass_hz=-5.0)


def test_anti_alias_filters_are_butterworth_sections_between_sensor_and_sampler():
    from scipy.signal import butter, freqs

    from quartercar.control.lqg import with_anti_alias_filters

    plant = build_model("hfm-rb")
    filtered = with_anti_alias_filters(plant, list(SENSORS), 200.0)
    f = np.array([2.0, 20.0, 150.0, 200.0, 700.0])
    _, lp = freqs(*butter(2, 2 * np.pi * 200.0, "lowpass", analog=True), worN=2 * np.pi * f)

    def response(model, output):
        c, _, d_w = model.output(output)
        return np.array(
            [c @ np.linalg.solve(2j * np.pi * x * np.eye(model.n_states) - model.A, model.B_w) + d_w for x in f]
        )

    for sensor in SENSORS:
        np.testing.assert_allclose(response(filtered, f"{sensor}_aa"), lp * response(plant, sensor), rtol=1e-9)
    np.testing.assert_allclose(response(filtered, "tire_load"), response(plant, "tire_load"), rtol=1e-12)


def test_anti_alias_settings_and_errors():
    from quartercar.errors import ParameterWarning
    from quartercar.specs.run import LoopSettings as Loop

    case = Case("hfm-rb", controller=LqgSpec(anti_alias_hz=200.0), run=RunSpec(4.0))
    assert case.plant().n_states == build_model("hfm-rb").n_states + 2 * len(SENSORS)
    assert case.simulate().metrics().bands["0-20"]["body_acc"] > 0
    with pytest.warns(ParameterWarning, match="above the Nyquist frequency 250 Hz"):
        Case("hfm-rb", controller=LqgSpec(anti_alias_hz=300.0), loop=Loop(500.0)).plant()
    with pytest.raises(InputError, match="anti_alias_hz must be > 0"):
        LqgSpec(anti_alias_hz=-1.0)
    with pytest.raises(InputError, match="the sensor 'state' is the idealisation"):
        LqgSpec(sensors=("state",), anti_alias_hz=100.0)
