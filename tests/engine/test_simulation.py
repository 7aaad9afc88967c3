"""The sampled-data engine against brute force, ODE integration, the discrete Lyapunov variance
and the analytic spectra; timing rules and errors."""

import numpy as np
import pytest
import scipy.integrate
import scipy.linalg

from quartercar import InputError, build_model, closed_loop
from quartercar.analysis import analytic_band_statistics
from quartercar.analysis.bands import with_road_shape
from quartercar.control import PassiveController, StateFeedbackController, design_lqr
from quartercar.engine.lifted import LiftedPlant, discretize
from quartercar.engine.limits import ActuatorLimits
from quartercar.engine.loop import simulate_loop
from quartercar.model.actuators import with_first_order_lag
from quartercar.model.parameter_files import get_parameter_set
from quartercar.road.record import RoadInput
from quartercar.road.roughness import RoadRoughness
from quartercar.road.synthesis import white_velocity_road
from quartercar.specs.run import LoopSettings, RunSpec

ALL_OUTPUTS = ["body_acc", "susp_defl", "tire_load", "force", "ring_acc", "hub_vel"]


def brute_force(plant, gain, w, loop, limits=ActuatorLimits()):
    """Per-plant-step reference: x_{j+1} = Phi x_j + Gamma_u u_j + Gamma_w w_j with the delayed, held command."""
    phi, gamma = discretize(plant.A, np.column_stack([plant.B_u, plant.B_w]), loop.plant_step_s)
    N, D = loop.steps_per_period, loop.delay_steps
    x = np.zeros(plant.n_states)
    commands, active, previous = [], 0.0, 0.0
    ys = []
    idx = [plant.output_names.index(o) for o in ALL_OUTPUTS if o in plant.output_names]
    for j in range(w.size):
        if j % N == 0:
            u = limits.apply(-gain @ x, previous, loop.control_period_s)
            commands.append(u)
            previous = u
        k_applied = (j - D) // N  # the latest command whose application time has come
        active = commands[k_applied] if j - D >= 0 else 0.0
        ys.append(plant.C[idx] @ x + plant.D_u[idx] * active + plant.D_w[idx] * w[j])
        x = phi @ x + gamma[:, 0] * active + gamma[:, 1] * w[j]
    return np.array(ys).T, np.array(commands)


@pytest.mark.parametrize(
    "rate, delay",
    # the last three need another plant step: 1/12000 s, 1/30000 s and 0.05 ms (any rate and delay run)
    [
        (1000, 0.0),
        (1000, 3e-4),
        (1000, 1e-3),
        (250, 2.7e-3),
        (10000, 0.0),
        (10000, 2e-4),
        (3000, 0.0),
        (3000, 1e-4),
        (1000, 1.5e-4),
    ],
)
def test_engine_equals_per_step_brute_force(rate, delay, rng):
    model = build_model("hfm-rb")
    plant = with_first_order_lag(model)
    gain = design_lqr(model).feedback.aligned(plant.state_names)
    loop = LoopSettings(rate, delay)
    w = rng.standard_normal(3003) * 0.3
    road = RoadInput(w, loop.plant_step_s, {})
    outputs = [o for o in ALL_OUTPUTS if o in plant.output_names]
    result = simulate_loop(plant, StateFeedbackController(design_lqr(model).feedback), road, loop, outputs)
    expected, commands = brute_force(plant, gain, w, loop)
    for i, name in enumerate(outputs):
        scale = np.abs(expected[i]).max()
        np.testing.assert_allclose(result.signals[name], expected[i], rtol=0, atol=1e-11 * scale, err_msg=name)
    np.testing.assert_allclose(result.commands, commands, rtol=0, atol=1e-11 * np.abs(commands).max())


def test_python_and_compiled_paths_agree(rng):
    model = build_model("hfm-rt")
    design = design_lqr(model)

    class PlainFeedback:  # the same law without linear_gain: runs the Python loop
        def reset(self, plant, period):
            self.k = design.feedback.aligned(plant.state_names)

        def command(self, t, x):
            return -float(self.k @ x)

    road = RoadInput(rng.standard_normal(5000) * 0.2, 1e-4, {})
    loop = LoopSettings(500, 1e-3)
    limits = ActuatorLimits(force_limit_n=20.0, rate_limit_n_per_s=5e3)
    fast = simulate_loop(model, StateFeedbackController(design.feedback), road, loop, limits=limits)
    slow = simulate_loop(model, PlainFeedback(), road, loop, limits=limits)
    np.testing.assert_allclose(fast.signals["body_acc"], slow.signals["body_acc"], rtol=1e-12, atol=1e-12)
    assert np.abs(fast.commands).max() == pytest.approx(20.0)  # saturated
    assert np.abs(np.diff(fast.commands)).max() <= 5e3 * 2e-3 + 1e-9  # rate-limited


@pytest.mark.parametrize("rate", [1000, 10000])  # at 10 kHz 4500 periods: three blocks of the compiled loop
def test_limits_match_brute_force(rate, rng):
    model = build_model("lfm")
    gain = design_lqr(model).feedback.aligned(model.state_names)
    limits = ActuatorLimits(force_limit_n=40.0, rate_limit_n_per_s=1e4)
    w = rng.standard_normal(4500) * 0.5
    loop = LoopSettings(rate, 2e-4)
    result = simulate_loop(
        model, StateFeedbackController(design_lqr(model).feedback), RoadInput(w, 1e-4, {}), loop, limits=limits
    )
    expected, commands = brute_force(model, gain, w, loop, limits)
    np.testing.assert_allclose(result.commands, commands, atol=1e-10)
    np.testing.assert_allclose(result.signals["body_acc"], expected[0], atol=1e-10)


def test_lifted_maps_are_made_once_per_plant_loop_and_outputs():
    model = build_model("hfm-rb")
    loop = LoopSettings(1000)
    first = LiftedPlant.of(model, loop, ["body_acc"])
    assert LiftedPlant.of(build_model("hfm-rb"), loop, ["body_acc"]) is first  # equal plant: reused
    assert LiftedPlant.of(model, LoopSettings(500), ["body_acc"]) is not first
    assert LiftedPlant.of(model, loop, ["susp_defl"]) is not first
    base = get_parameter_set("c-class")
    stiffer = build_model("hfm-rb", base.replace(sprung_mass=400.0))
    other = LiftedPlant.of(stiffer, loop, ["body_acc"])
    assert other is not first and not np.allclose(other.phi_period, first.phi_period)


def test_engine_equals_ode_integration():
    """Independent integration (DOP853, rtol 1e-12) of the continuous ODE, input held per step."""
    model = build_model("hfm-rb")
    plant = with_first_order_lag(model)
    design = design_lqr(model)
    loop = LoopSettings(1000, 5e-4)
    h, n = 1e-4, 400
    t = np.arange(n) * h
    w = 0.2 * np.sin(2 * np.pi * 37 * t) + 0.1 * np.sign(np.sin(2 * np.pi * 3 * t))
    result = simulate_loop(
        plant, StateFeedbackController(design.feedback), RoadInput(w, h, {}), loop, outputs=["body_acc", "susp_defl"]
    )
    gain = design.feedback.aligned(plant.state_names)
    x = np.zeros(plant.n_states)
    commands = []
    for j in range(n):
        if j % loop.steps_per_period == 0:
            commands.append(-gain @ x)
        k = (j - loop.delay_steps) // loop.steps_per_period
        u = commands[k] if j >= loop.delay_steps else 0.0
        if j % 50 == 0:
            c, d_u, d_w = plant.output("susp_defl")
            assert result.signals["susp_defl"][j] == pytest.approx(c @ x + d_u * u + d_w * w[j], rel=1e-9, abs=1e-14)
        sol = scipy.integrate.solve_ivp(
            lambda _, y: plant.A @ y + plant.B_u * u + plant.B_w * w[j],
            (0, h),
            x,
            method="DOP853",
            rtol=1e-12,
            atol=1e-15,
        )
        x = sol.y[:, -1]


def test_discrete_lyapunov_variance_at_the_plant_rate():
    """f_c = plant rate: the loop is the LTI discrete system (Phi - Gamma_u K, Gamma_w); its exact
    stationary variance (discrete Lyapunov) must match the long-run sample variance."""
    model = build_model("hfm-rt")
    design = design_lqr(model)
    loop = LoopSettings(10000)
    phi, gamma = discretize(model.A, np.column_stack([model.B_u, model.B_w]), 1e-4)
    k = design.feedback.aligned(model.state_names)
    acl = phi - np.outer(gamma[:, 0], k)
    sigma2 = 1.3  # white w_j of this variance
    P = scipy.linalg.solve_discrete_lyapunov(acl, sigma2 * np.outer(gamma[:, 1], gamma[:, 1]))
    c, d_u, _ = model.output("susp_defl")
    c_cl = c - d_u * k
    exact = c_cl @ P @ c_cl
    w = np.random.default_rng(7).standard_normal(600_000) * np.sqrt(sigma2)
    result = simulate_loop(model, StateFeedbackController(design.feedback), RoadInput(w, 1e-4, {}), loop)
    sample = np.var(result.signals["susp_defl"][20_000:])
    # susp_defl decorrelates in ~1 s (closed-loop poles down to 1 rad/s): ~58 independent seconds;
    # a variance estimate then scatters ~sqrt(2/58) = 19 %... use the whole record's effective
    # number of samples from the autocorrelation instead of a guess:
    x = result.signals["susp_defl"][20_000:] - np.mean(result.signals["susp_defl"][20_000:])
    spectrum = np.abs(np.fft.rfft(x)) ** 2
    acf = np.fft.irfft(spectrum)[:50_000] / x.size
    n_eff = x.size / (1 + 2 * np.sum((acf[1:] / acf[0]) ** 2))
    tolerance = 4 * np.sqrt(2 / n_eff)
    assert sample == pytest.approx(exact, rel=tolerance)


def _statistical_tolerance(system, band, record_s, sigmas=4.0):
    """Relative standard error of a band RMS from a record: 1 / (2 sqrt(B_s T)), with the statistical
    bandwidth B_s = (int G)^2 / int G^2 of the analytic PSD in the band."""
    f = np.linspace(*band, 40_001)
    from quartercar.analysis import frequency_response

    g = np.abs(frequency_response(system, f).response[system.output_names[0]]) ** 2
    b_s = np.trapezoid(g, f) ** 2 / np.trapezoid(g**2, f)
    return sigmas / (2 * np.sqrt(b_s * record_s))


CASES = [("lfm", False), ("hfm-rt", False), ("hfm-rb", False), ("hfm-rb", True), ("lfm", True)]


@pytest.mark.parametrize("name, controlled", CASES)
def test_time_domain_bands_agree_with_analytic(name, controlled):
    model = build_model(name)
    design = design_lqr(model) if controlled else None
    plant = with_first_order_lag(model) if controlled else model
    # LQR at 10 kHz (= plant rate): the sampled loop is as close to the continuous one as it gets
    loop = LoopSettings(10000 if controlled else 1000)
    road_level = RoadRoughness.from_class("C", 20.0)
    duration = 120.0
    road = white_velocity_road(road_level, int(duration / 1e-4), 1e-4, seed=11)
    controller = StateFeedbackController(design.feedback) if controlled else PassiveController()
    result = simulate_loop(plant, controller, road, loop, transient_s=2.0)
    stats = result.metrics()
    system = closed_loop(plant, design.feedback if controlled else None)
    analytic = analytic_band_statistics(system, road_level)
    shaped = with_road_shape(system, road_level)
    for band, outputs in stats.bands.items():
        edges = tuple(float(e) for e in band.split("-"))
        for out, value in outputs.items():
            tol = _statistical_tolerance(shaped.select(out), edges, duration - 2.0)
            # held-velocity synthesis and the ZOH shape the PSD by sinc^2(f h): -0.8 % at 500 Hz
            assert value == pytest.approx(analytic.bands[band][out], rel=tol + 0.005), (band, out, tol)
    if controlled:
        assert stats.force_rms == pytest.approx(analytic.force_rms, rel=0.05)


def test_same_seed_same_numbers_other_seed_consistent():
    model = build_model("hfm-rb")
    level = RoadRoughness.from_class("C", 20.0)
    runs = {}
    for seed in (1, 1, 2):
        road = white_velocity_road(level, 300_000, 1e-4, seed)
        runs.setdefault(seed, []).append(simulate_loop(model, PassiveController(), road, LoopSettings()))
    a, b = runs[1]
    assert np.array_equal(a.signals["body_acc"], b.signals["body_acc"])
    c = runs[2][0]
    assert not np.array_equal(a.signals["body_acc"], c.signals["body_acc"])
    ra = a.metrics().bands["50-500"]["body_acc"]
    rc = c.metrics().bands["50-500"]["body_acc"]
    assert rc == pytest.approx(ra, rel=0.1)


def test_sampling_raises_high_frequency_content():
    """The published effect: step-like ZOH commands at 100 Hz add body vibration in 50-500 Hz that a
    10 kHz loop does not (ideal actuator: the steps reach the body unfiltered; about 4x here)."""
    model = build_model("hfm-rb")
    design = design_lqr(model)
    plant = model
    road = white_velocity_road(RoadRoughness.from_class("C", 20.0), 300_000, 1e-4, 3)
    values = {}
    for rate in (100, 10000):
        r = simulate_loop(plant, StateFeedbackController(design.feedback), road, LoopSettings(rate))
        values[rate] = r.metrics().bands["50-500"]["body_acc"]
    assert values[100] > 2.5 * values[10000]


def test_any_rate_and_delay_choose_the_largest_fitting_plant_step():
    assert LoopSettings(1000).plant_step_s == 1e-4 and LoopSettings(1000).step_note == ""
    fitted = LoopSettings(3000)
    assert fitted.steps_per_period == 4 and fitted.plant_step_s == pytest.approx(1 / 12000, rel=1e-12)
    assert "plant step 0.0833333 ms (12000 Hz)" in fitted.step_note
    assert LoopSettings(1000, 1.5e-4).plant_step_s == pytest.approx(5e-5, rel=1e-12)  # 20 steps, delay 3
    assert LoopSettings(3000, 1e-4).delay_steps == 3 and LoopSettings(3000, 1e-4).steps_per_period == 10
    assert LoopSettings(3000).replace(control_rate_hz=1000).plant_step_s == 1e-4  # chosen again, from 0.1 ms


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(control_rate_hz=20000), r"control_rate_hz = 20000 Hz is above the plant rate 10000 Hz"),
        (dict(control_rate_hz=1000, delay_s=1.2345678901e-4), r"no common plant step of at least 1 microsecond"),
        (dict(control_rate_hz=-1), "must be > 0"),
        (dict(control_rate_hz=1000, plant_step_s=float("nan")), "must be finite"),
    ],
)
def test_loop_timing_errors_say_what_is_allowed(kwargs, message):
    with pytest.raises(InputError, match=message):
        LoopSettings(**kwargs)


def test_unstable_closed_loop_is_refused():
    from quartercar import StateFeedback

    model = build_model("hfm-rb")
    negative_damping = StateFeedback(np.array([-5000.0]), ("body_vel",))  # u = +5000 v_s
    road = RoadInput(np.zeros(1000), 1e-4, {})
    with pytest.raises(InputError, match=r"unstable at 100 Hz with delay 0.01 s: .*\|z\| = "):
        simulate_loop(
            with_first_order_lag(model), StateFeedbackController(negative_damping), road, LoopSettings(100, 0.01)
        )


def test_diverging_python_controller_is_reported():
    class Destabilise:
        def reset(self, plant, period):
            self.k = -50 * design_lqr(build_model("lfm")).feedback.aligned(plant.state_names)

        def command(self, t, x):
            return -float(self.k @ x)

    road = RoadInput(np.r_[np.ones(10), np.zeros(200_000)] * 0.1, 1e-4, {})
    with pytest.raises(InputError, match="diverged"):
        simulate_loop(build_model("lfm"), Destabilise(), road, LoopSettings(1000))


def test_bad_inputs():
    model = build_model("lfm")
    with pytest.raises(InputError, match="not finite at sample 3"):
        simulate_loop(model, PassiveController(), RoadInput(np.array([0, 0, 0, np.nan, 0.0]), 1e-4, {}), LoopSettings())
    with pytest.raises(InputError, match="sampled at"):
        simulate_loop(model, PassiveController(), RoadInput(np.zeros(10), 1e-3, {}), LoopSettings())
    with pytest.raises(InputError, match="did you mean 'ring_acc'"):
        simulate_loop(
            build_model("hfm-rt"),
            PassiveController(),
            RoadInput(np.zeros(10), 1e-4, {}),
            LoopSettings(),
            outputs=["rign_acc"],
        )
    with pytest.raises(InputError, match="returned nan"):

        class Bad:
            def reset(self, plant, period):
                pass

            def command(self, t, x):
                return float("nan")

        simulate_loop(model, Bad(), RoadInput(np.zeros(100), 1e-4, {}), LoopSettings())
    with pytest.raises(InputError, match="no reset"):
        simulate_loop(model, object(), RoadInput(np.zeros(100), 1e-4, {}), LoopSettings())


def test_decimation(rng):
    model = build_model("hfm-rb")
    road = white_velocity_road(RoadRoughness.from_class("C", 20.0), 400_000, 1e-4, 5)
    result = simulate_loop(model, PassiveController(), road, LoopSettings())
    low = result.decimate(1000.0)
    plain = result.decimate(1000.0, anti_alias=False)
    assert low.sample_rate_hz == 1000.0 and low.n_samples == 40_000
    np.testing.assert_array_equal(plain.signals["body_acc"], result.signals["body_acc"][::10])
    # The same record through the anti-aliasing filter: 0-20 Hz is untouched (ideal band-pass on both).
    full = result.metrics(method="filter").bands["0-20"]["body_acc"]
    assert low.metrics(method="filter").bands["0-20"]["body_acc"] == pytest.approx(full, rel=1e-3)
    with pytest.raises(InputError, match="whole number"):
        result.decimate(3000.0)


@pytest.mark.parametrize("factor", [10, 20, 100])
def test_the_anti_alias_taps_are_the_filter_the_decimation_applies(factor):
    """What the exact analysis of a decimated record assumes: ``decimate(f_s / q)`` keeps sample ``k q`` of the
    record convolved with :func:`anti_alias_taps` (centred), every stage included (away from the record's ends)."""
    from quartercar.engine.result import SimulationResult, anti_alias_taps

    x = np.random.default_rng(factor).standard_normal(200 * factor)
    record = SimulationResult({"x": x}, 10_000.0, np.zeros(1), 1000.0, 0.0)
    kept = record.decimate(10_000.0 / factor).signals["x"]
    taps = anti_alias_taps(factor)
    assert taps.size % 2 == 1 and taps.sum() == pytest.approx(1.0, rel=1e-12)
    centre = (taps.size - 1) // 2
    direct = np.convolve(x, taps)[centre::factor][: kept.size]
    inner = slice(taps.size // factor + 1, -(taps.size // factor + 1))
    np.testing.assert_allclose(kept[inner], direct[inner], rtol=0, atol=1e-12)


def test_memory_holds_only_requested_outputs():
    model = with_first_order_lag(build_model("hfm-rb"))
    road = RoadInput(np.zeros(100_000), 1e-4, {})
    result = simulate_loop(model, PassiveController(), road, LoopSettings(), outputs=["body_acc"])
    assert list(result.signals) == ["body_acc"] and result.signals["body_acc"].size == 100_000
    assert result.commands.size == 10_000


def test_result_psd_is_the_welch_spectrum_of_the_steady_signals():
    """Parseval: the PSD integrated over 0..Nyquist is the signal's variance after the transient (Welch with
    Hann windows and the mean removed per segment: within a few percent for a 20 s record)."""
    from quartercar import Case

    result = Case("lfm", run=RunSpec(duration_s=20.0, seed=4)).simulate()
    spectrum = result.psd()
    assert set(spectrum.psd) == set(result.signals)
    f, p = spectrum.frequency_hz, spectrum.psd["body_acc"]
    variance = np.var(result.steady("body_acc"))
    assert np.trapezoid(p, f) == pytest.approx(variance, rel=0.05)
    assert set(result.psd("force").psd) == {"force"}
    with pytest.raises(InputError, match="did you mean 'body_acc'"):
        result.psd(["body_ac"])
