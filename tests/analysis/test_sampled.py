"""The exact sampled-data analysis against its identity, long simulations, the continuous limit and the LQG it
stands for; its errors."""

import numpy as np
import pytest

from quartercar import Case, InputError
from quartercar.analysis.integrate import integrate
from quartercar.control import register, unregister
from quartercar.control.discrete import DiscreteController, from_lqg
from quartercar.metrics.spectra import band_power, welch_psd
from quartercar.specs import ActuatorSpec, ControllerSpec, LoopSettings, LqgSpec, LqrSpec, MpcSpec, RunSpec

AD1 = ActuatorSpec("first-order")


def _identity_cases():
    return {
        "passive": Case("hfm-rb"),
        "lqr, 250 Hz, 2.7 ms delay": Case("hfm-rb", controller=LqrSpec(), actuator=AD1, loop=LoopSettings(250, 0.0027)),
        "lqg, weighted, low-pass, anti-alias, 1.5 ms": Case(
            "hfm-rb",
            controller=LqgSpec(hf_weight=10.0, command_lowpass_hz=200.0, anti_alias_hz=400.0),
            actuator=AD1,
            loop=LoopSettings(1000, 0.0015),
        ),
    }


@pytest.mark.numerics  # an exact-analysis identity: rerun under other BLAS kernels (.ci/run)
@pytest.mark.parametrize("name", list(_identity_cases()))
def test_the_psd_integrates_to_the_periodic_lyapunov_variance(name):
    """The integral of the time-averaged PSD from 0 to the plant's Nyquist frequency is the phase-averaged variance
    of the lifted loop's Lyapunov solution, to 1e-8 (the PSD and the variance are computed independently: a
    Schur-form evaluation of H(e^{jNw}) and a doubling sum of A^k B B' A'^k)."""
    case = _identity_cases()[name]
    loop = case.sampled()
    names = ["body_acc", "tire_load", "susp_defl"] + (["force"] if case.controller.kind != "passive" else [])
    nyquist = 0.5 / loop.step_s
    integral = integrate(lambda f: loop.psd(names, f).T, 0.0, nyquist, loop.lines_hz(0.0, nyquist), 1e-11)
    variance = np.array([loop.variance(n) for n in names])
    np.testing.assert_allclose(integral, variance, rtol=1e-8)


@pytest.mark.numerics  # an exact-analysis identity: rerun under other BLAS kernels (.ci/run)
@pytest.mark.parametrize("name", list(_identity_cases()) + ["lqr at 49.75 Hz", "lqg with accelerometers"])
def test_the_plant_rate_form_equals_the_lifted_form(name):
    """Two evaluations of the same spectra: the plant-rate transfers with the held command (cost independent of N,
    what psd uses) and the lifted responses H(e^{jNw})^H v (cost proportional to N), auto- and cross-spectra, from
    0 to the plant's Nyquist frequency, agree to 1e-7 relative (measured: 3e-8 at most), or 1e-12 of the spectrum's
    peak in the notches at k f_c where the hold's zeros take the PSD 15 decades down (both forms round there)."""
    extra = {
        "lqr at 49.75 Hz": Case("hfm-rb", controller=LqrSpec(), actuator=AD1, loop=LoopSettings(10_000 / 201)),
        "lqg with accelerometers": Case("hfm-rb", controller=LqgSpec(sensors=("body_acc", "wheel_acc")), actuator=AD1),
    }
    loop = {**_identity_cases(), **extra}[name].sampled()
    f = np.linspace(0.01, 0.5 / loop.step_s - 0.01, 5001)
    names = ["body_acc", "tire_load", "wheel_acc"]
    plant_rate = (*loop.psd(names, f), *loop.cross_psd("wheel_acc", "body_acc", f))
    loop.held = None  # what psd falls back to (a decimated record)
    lifted = (*loop.psd(names, f), *loop.cross_psd("wheel_acc", "body_acc", f))
    for ours, theirs in zip(plant_rate, lifted):
        np.testing.assert_allclose(ours, theirs, rtol=1e-7, atol=1e-12 * np.abs(theirs).max())


class BodyDamper:
    """A user's linear digital law: u_k = -c y_k, y a first-order low-pass of the sampled body velocity (state)."""

    def __init__(self, gain=1200.0, pole=0.6):
        self.gain, self.pole = gain, pole

    def law(self, state_names) -> DiscreteController:
        row = np.zeros((1, len(state_names)))
        row[0, state_names.index("body_vel")] = 1.0
        a = self.pole
        return DiscreteController(
            np.array([[a]]),
            np.array([[1 - a]]),
            np.array([-self.gain * a]),
            np.array([-self.gain * (1 - a)]),
            row,
            np.zeros(1),
            np.zeros(1),
            tuple(state_names),
            ("body_vel",),
        )


@pytest.fixture
def body_damper_kind():
    register(
        "filtered-body-damper",
        lambda spec, case: BodyDamper().law(case.plant().state_names).as_controller(),
        spec=ControllerSpec,
        sampled=lambda spec, case: BodyDamper().law(case.plant().state_names),
        description="a test's linear digital law",
    )
    yield
    unregister("filtered-body-damper")


#: name -> the case (made when the test runs: the registered kind exists only then)
SIMULATED = {
    "passive HFM-RB": lambda: Case("hfm-rb"),
    "LQR, A-HFM-RB-AD1, 1 kHz": lambda: Case("hfm-rb", controller=LqrSpec(), actuator=AD1),
    "LQR, 250 Hz, one period of delay": lambda: Case(
        "hfm-rb", controller=LqrSpec(), actuator=AD1, loop=LoopSettings(250, 0.004)
    ),
    "discrete LQR": lambda: Case("hfm-rb", controller=LqrSpec(design="discrete"), actuator=AD1),
    "LQG, accelerometers with noise": lambda: Case(
        "hfm-rb", controller=LqgSpec(sensors=("body_acc", "wheel_acc")), actuator=AD1
    ),
    "band-weighted LQG": lambda: Case("hfm-rb", controller=LqgSpec(hf_weight=10.0), actuator=AD1),
    "LQG with anti-alias filters": lambda: Case("hfm-rb", controller=LqgSpec(anti_alias_hz=300.0), actuator=AD1),
    "a registered linear controller": lambda: Case("hfm-rb", controller=ControllerSpec("filtered-body-damper")),
}


def _block_estimates(signal, rate_hz, f1, f2, blocks=16, segment_s=5.0):
    return np.array(
        [
            band_power(*(lambda s: (s.frequency_hz, s.psd["x"]))(welch_psd({"x": b}, rate_hz, segment_s)), f1, f2)
            for b in np.array_split(signal, blocks)
        ]
    )


@pytest.mark.parametrize("name", list(SIMULATED))
def test_the_exact_values_are_what_a_long_simulation_estimates(name, body_damper_kind):
    """Per band and indicator, the exact mean square against a 400 s simulation (seed 11, 5 s discarded): within 3
    standard errors of the simulation's estimate and 3 % in RMS. The estimate: the Welch band power (5 s segments)
    of the record; its standard error the spread of the same estimate over 16 blocks (~25 s each) divided by
    sqrt(16). The 0-20 Hz band starts at 0.05 Hz here: below, a finite record cannot estimate what the exact value
    holds (the LQG's estimator has a mode of 160 s that reaches the deflection and the force there)."""
    case = SIMULATED[name]()
    loop = case.sampled()
    run = case.replace(run=RunSpec(400.0, 5.0, 11)).simulate()
    for band, (f1, f2) in {"0-20": (0.05, 20.0), "20-50": (20.0, 50.0), "50-500": (50.0, 500.0)}.items():
        outputs = ["body_acc", "susp_defl", "tire_load"] if band == "0-20" else ["body_acc"]
        for output, value in zip(outputs, loop.band_power(outputs, f1, f2)):
            blocks = _block_estimates(run.steady(output), run.sample_rate_hz, f1, f2)
            spectrum = welch_psd({"x": run.steady(output)}, run.sample_rate_hz, 5.0)
            estimate = band_power(spectrum.frequency_hz, spectrum.psd["x"], f1, f2)
            error = np.std(blocks, ddof=1) / np.sqrt(blocks.size)
            assert abs(estimate - value) <= 3 * error, (band, output, (estimate - value) / error)
            assert np.sqrt(estimate) == pytest.approx(np.sqrt(value), rel=0.03), (band, output)


#: (control rate, record rate) [Hz]: a record at the control rate, above it, and below it (two images fold)
RECORDS = [(1000.0, 1000.0), (1000.0, 2000.0), (1000.0, 500.0), (2000.0, 1000.0)]


@pytest.mark.numerics  # an exact-analysis identity: rerun under other BLAS kernels (.ci/run)
@pytest.mark.parametrize("rates", RECORDS)
def test_a_decimated_record_without_filter_integrates_to_its_kept_phases_variance(rates):
    """A record that keeps every q-th plant step sees only some phases of the period: the integral of its PSD to
    its Nyquist frequency is the mean of the Lyapunov variances of the kept phases, to 1e-8."""
    control, record = rates
    loop = Case("hfm-rb", controller=LqrSpec(), actuator=AD1, loop=LoopSettings(control, 0.0003)).sampled()
    kept = loop.decimate(record, anti_alias=False)
    top = kept.nyquist_hz
    for name in ("body_acc", "force"):
        integral = integrate(lambda f: kept.psd([name], f).T, 0.0, top, kept.lines_hz(0.0, top), 1e-11)[0]
        assert integral == pytest.approx(kept.variance(name), rel=1e-8)
    assert abs(kept.variance("body_acc") / loop.variance("body_acc") - 1) > 1e-4  # not the time average (by 0.04 %)


def test_the_exact_decimated_records_are_what_a_simulations_decimation_gives():
    """What the reproduction analyses (the signals decimated to 1 kHz, with and without the anti-alias FIR), and
    a record slower than the control rate: exact against the decimated 400 s simulation, within 3 standard errors
    and 3 % per band (estimated as above), and the RMS force within 3 %."""
    case = Case("hfm-rb", controller=LqrSpec(), actuator=AD1, loop=LoopSettings(1000.0, 0.0005))
    loop = case.sampled()
    run = case.replace(run=RunSpec(400.0, 5.0, 11)).simulate()
    for rate, anti_alias in ((1000.0, True), (1000.0, False), (500.0, False)):
        record, exact = run.decimate(rate, anti_alias), loop.decimate(rate, anti_alias)
        x = record.steady("body_acc")
        for f1, f2 in ((0.05, 20.0), (20.0, 50.0), (50.0, exact.nyquist_hz)):
            value = exact.band_power(["body_acc"], f1, f2)[0]
            blocks = _block_estimates(x, record.sample_rate_hz, f1, f2)
            spectrum = welch_psd({"x": x}, record.sample_rate_hz, 5.0)
            estimate = band_power(spectrum.frequency_hz, spectrum.psd["x"], f1, f2)
            error = np.std(blocks, ddof=1) / np.sqrt(blocks.size)
            assert abs(estimate - value) <= 3 * error, (rate, anti_alias, f1, (estimate - value) / error)
            assert np.sqrt(estimate) == pytest.approx(np.sqrt(value), rel=0.03)
        force = np.sqrt(np.mean(record.steady("force") ** 2))
        assert np.sqrt(exact.variance("force")) == pytest.approx(force, rel=0.03)
    with pytest.raises(InputError, match="exact record at 3000 Hz needs a rate that divides the plant rate"):
        loop.decimate(3000.0)
    with pytest.raises(InputError, match="divides, or is a multiple of, the control rate 1000 Hz"):
        loop.decimate(400.0)


def test_the_exact_objective_is_what_a_long_simulation_averages():
    """The unified objective of the discrete LQR with the actuator state (the LQG's control law) on the loop that
    runs: exact against the time average of the weighted squares of a 400 s simulation, within 3 standard errors
    (the spread of 16 blocks' averages over 4) and 3 %. The full-state law beats the LQG built on it, which beats
    the emulated continuous LQR (what docs/model.md tabulates)."""
    from quartercar.specs.controllers import DEFAULT_WEIGHTS

    weights = DEFAULT_WEIGHTS.output_weights()
    case = Case("hfm-rb", controller=LqrSpec(design="discrete", include_actuator=True), actuator=AD1)
    exact = case.sampled(outputs=list(weights)).objective()
    run = case.replace(run=RunSpec(400.0, 5.0, 11, outputs=tuple(weights))).simulate()
    squares = sum(w * run.steady(name) ** 2 for name, w in weights.items())
    blocks = np.array([b.mean() for b in np.array_split(squares, 16)])
    assert abs(squares.mean() - exact) <= 3 * np.std(blocks, ddof=1) / 4
    assert squares.mean() == pytest.approx(exact, rel=0.03)
    lqg = Case("hfm-rb", controller=LqgSpec(), actuator=AD1).sampled(outputs=list(weights)).objective()
    emulated = Case("hfm-rb", controller=LqrSpec(), actuator=AD1).sampled(outputs=list(weights)).objective()
    assert exact < lqg < emulated
    with pytest.raises(InputError, match=r"lifted without \['tire_defl', 'body_vel', 'hub_vel'\]: case.sampled"):
        Case("hfm-rb", controller=LqrSpec(), actuator=AD1).sampled().objective()


def test_as_the_control_rate_rises_the_digital_loop_approaches_the_continuous_one():
    """Without delay the held commands' steps shrink with the period: the gap to the continuous counterpart falls
    as the period, O(T): 10.6 % in 50-500 Hz at 1 kHz, 1.1 % at the plant rate (docs/model.md tabulates it)."""
    base = Case("hfm-rb", controller=LqrSpec(), actuator=AD1)
    continuous = base.bands("continuous").value("50-500", "body_acc")
    gaps = {}
    for rate in (500.0, 1000.0, 2500.0, 10000.0):
        sampled = base.with_value("loop.control_rate_hz", rate).bands("sampled").value("50-500", "body_acc")
        gaps[rate] = sampled / continuous - 1
    assert list(gaps.values()) == sorted(gaps.values(), reverse=True) and gaps[10000.0] < 0.012
    assert gaps[1000.0] / gaps[10000.0] == pytest.approx(10.0, rel=0.1)  # first order in the period


def test_the_folded_lines_appear_in_the_exact_spectrum():
    """At 100 Hz the held commands fold each lightly damped mode to |k f_c +- f|: the exact PSD peaks at the
    plant-rate images of the lifted loop's poles, where the continuous loop is smooth, and a simulation's Welch
    PSD agrees there (within 20 % of the exact PSD smoothed over the Welch bin)."""
    case = Case("hfm-rb", controller=LqrSpec(), actuator=AD1, loop=LoopSettings(100.0))
    loop = case.sampled()
    f = np.linspace(150.0, 260.0, 4401)
    exact = case.psd("body_acc", f, method="sampled")
    continuous = case.psd("body_acc", f, method="continuous")
    peak = f[np.argmax(exact)]
    base = [abs(np.angle(z)) / (2 * np.pi * loop.steps * loop.step_s) for z in loop.poles if abs(z) > 0.2]
    images = np.array([abs(k * 100.0 + sign * b) for b in base for k in range(0, 4) for sign in (-1, 1)])
    assert np.min(np.abs(images - peak)) < 0.5
    assert exact.max() > 5 * continuous[np.argmax(exact)]
    run = case.replace(run=RunSpec(200.0, 2.0, 4)).simulate()
    spectrum = run.psd("body_acc", segment_s=2.0)
    welch = np.interp(peak, spectrum.frequency_hz, spectrum.psd["body_acc"])
    smoothed = np.mean(case.psd("body_acc", peak + np.linspace(-0.25, 0.25, 51), method="sampled"))
    assert welch == pytest.approx(smoothed, rel=0.2)


def test_the_lqgs_discrete_form_gives_its_commands():
    """The LQG's discrete state-space form (:func:`from_lqg`) returns the commands of the LQG itself for the same
    samples (noiseless sensors; a delay of 1.4 periods, the band weight and the command low-pass included)."""
    case = Case("hfm-rb", controller=LqgSpec(noise_scale=0.0, hf_weight=5.0, command_lowpass_hz=100.0), actuator=AD1)
    case = case.with_value("loop.delay_s", 0.0014)
    plant = case.plant()
    lqg = case.make_controller()
    lqg.compiled = False
    lqg.reset(plant, case.loop.control_period_s)
    law = from_lqg(lqg, plant).as_controller(delay_periods=case.loop.delay_steps // case.loop.steps_per_period)
    law.reset(plant, case.loop.control_period_s)
    states = np.random.default_rng(3).standard_normal((50, plant.n_states)) * 1e-2
    ours = [law.command(0.0, x) for x in states]
    theirs = [lqg.command(0.0, x) for x in states]
    np.testing.assert_allclose(ours, theirs, rtol=1e-9, atol=1e-9 * np.abs(theirs).max())


def test_an_unstable_sampled_loop_is_named_with_its_spectral_radius_and_mode():
    case = Case("lfm", controller=LqrSpec(weights=(40, 100, 4000, 16)), loop=LoopSettings(100, 0.02))
    with pytest.raises(InputError, match=r"unstable: spectral radius 1\.01\d+ >= 1 .* the mode mostly in"):
        case.bands("sampled")


def test_a_nonlinear_loop_asked_for_the_exact_method_is_sent_to_the_time_domain(capsys):
    from quartercar.cli import main

    with pytest.raises(InputError, match=r"not a linear loop.*--method time"):
        Case("hfm-rb", controller=MpcSpec(), actuator=AD1).bands("sampled")
    limited = Case("hfm-rb", controller=LqrSpec(), actuator=ActuatorSpec(force_limit_n=500.0))
    assert limited.method() == "time"
    assert main(["bands", "--model", "hfm-rb", "--controller", "mpc", "--method", "sampled"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--method time" in err[0]


def test_the_cli_prints_by_default_what_the_loop_produces(capsys):
    from quartercar.cli import main

    argv = ["bands", "--model", "hfm-rb", "--actuator", "first-order", "--controller", "lqg", "--format", "json"]
    assert main(argv) == 0
    data = __import__("json").loads(capsys.readouterr().out)
    exact = Case("hfm-rb", controller=LqgSpec(), actuator=AD1).bands("sampled")
    assert data["bands"]["50-500"]["body_acc"] == pytest.approx(exact.value("50-500", "body_acc"), rel=1e-12)
    assert data["settings"]["method"] == "sampled"
    assert main(argv[:-2]) == 0
    assert "exact, sampled-data loop at 1000 Hz" in capsys.readouterr().out.splitlines()[0]


def test_a_discrete_law_runs_compiled_with_the_numbers_of_its_per_period_path(body_damper_kind):
    case = Case("hfm-rb", controller=ControllerSpec("filtered-body-damper"), run=RunSpec(6.0, 1.0, 2))
    compiled = case.simulate()
    python = case.make_controller()
    python.run_compiled = lambda *args: None  # the engine then calls command() once per period
    per_period = case.simulate(prepared=(case.plant(), python))
    for name, signal in compiled.signals.items():
        np.testing.assert_allclose(signal, per_period.signals[name], rtol=0, atol=1e-12 * np.abs(signal).max())
