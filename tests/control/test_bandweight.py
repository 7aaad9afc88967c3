"""Full-band design: the weighting filter against scipy's Butterworth sections, weight 0 is the unweighted
design exactly, the design's own objective terms move monotonically with rho_hf, the largest weight lowers
the evaluated 50-500 Hz body acceleration, and the Nyquist warning."""

import numpy as np
import pytest
import scipy.linalg
import scipy.signal

from quartercar import Case, InputError, build_model
from quartercar.control import StateFeedbackController
from quartercar.control.bandweight import band_weighted_objective, weighting_filter
from quartercar.control.lqg import LqgController, road_process_noise
from quartercar.control.lqr import design_discrete_lqr, discrete_lqr_gain, discretize_cost, unified_objective
from quartercar.engine.loop import simulate_loop
from quartercar.errors import ParameterWarning
from quartercar.model.actuators import with_first_order_lag
from quartercar.road.record import RoadInput
from quartercar.road.roughness import RoadRoughness
from quartercar.specs.controllers import DEFAULT_WEIGHTS, LqgSpec
from quartercar.specs.run import ActuatorSpec, LoopSettings, RunSpec
from quartercar.specs.run import LoopSettings as Loop

ROAD_PSD = RoadRoughness.from_class("C", 20.0).velocity_psd
PLANT = with_first_order_lag(build_model("hfm-rb"))
T = 1e-3


def test_weighting_filter_is_the_two_butterworth_sections():
    A, B, C = weighting_filter((50.0, 500.0))
    f = np.array([1.0, 10.0, 50.0, 158.0, 500.0, 2000.0, 1e4])
    s = 2j * np.pi * f
    ours = np.array([C @ np.linalg.solve(z * np.eye(4) - A, B) for z in s])
    hp = scipy.signal.freqs(*scipy.signal.butter(2, 2 * np.pi * 50.0, "highpass", analog=True), worN=2 * np.pi * f)[1]
    lp = scipy.signal.freqs(*scipy.signal.butter(2, 2 * np.pi * 500.0, "lowpass", analog=True), worN=2 * np.pi * f)[1]
    # a 4x4 complex solve against a product of two rational evaluations: eps cond(zI - A) relative to the passband
    # gain; in the stopband (|H| ~ 1e-3) that is ~1e-13 of |H|'s maximum, i.e. rtol ~1e-10 (kernel-dependent)
    np.testing.assert_allclose(ours, hp * lp, rtol=1e-10, atol=1e-13 * np.abs(hp * lp).max())
    assert abs(ours[3]) == pytest.approx(1.0, abs=0.02)  # unit gain mid-band
    with pytest.raises(InputError, match="0 < f_low < f_high"):
        weighting_filter((500.0, 50.0))


def test_weight_zero_is_the_unweighted_design_exactly():
    Q, R, N = unified_objective(PLANT, DEFAULT_WEIGHTS)
    A, B_u, B_w, Q0, R0, N0 = band_weighted_objective(PLANT, Q, R, N, 0.0)
    assert A is PLANT.A and Q0 is Q and R0 is R and N0 is N
    lqg = LqgController(["state"], ROAD_PSD, DEFAULT_WEIGHTS, hf_weight=0.0)
    lqg.reset(PLANT, T)
    weights = DEFAULT_WEIGHTS.__class__.from_sequence(DEFAULT_WEIGHTS.as_tuple(), 1e-9)  # R = 0 on this plant
    np.testing.assert_array_equal(lqg.K, design_discrete_lqr(PLANT, T, weights).feedback.aligned(PLANT.state_names))


def test_full_state_sensing_unweighted_is_the_discrete_lqr_loop(rng):
    """Sensor 'state', weight 0, no delay: the estimate is the sampled state, so u = -K x exactly."""
    road = RoadInput(rng.standard_normal(30_000) * 0.3, 1e-4, {})
    loop = LoopSettings(1000.0)
    lqg = simulate_loop(PLANT, LqgController(["state"], ROAD_PSD, DEFAULT_WEIGHTS), road, loop)
    weights = DEFAULT_WEIGHTS.__class__.from_sequence(DEFAULT_WEIGHTS.as_tuple(), 1e-9)
    lqr = simulate_loop(PLANT, StateFeedbackController(design_discrete_lqr(PLANT, T, weights).feedback), road, loop)
    for name in ("body_acc", "force"):
        scale = np.abs(lqr.signals[name]).max()
        np.testing.assert_allclose(lqg.signals[name], lqr.signals[name], rtol=0, atol=1e-12 * scale)


def _design_terms(rho: float) -> tuple[float, float]:
    """The two parts of the design's objective (unified, band-passed body acceleration) per period, from the
    stationary covariance of the full-state discrete loop on the augmented plant (discrete Lyapunov), less the
    part that no gain changes (the road within the period). The unweighted gain acts on no filter state."""
    from dataclasses import replace

    Q, R, N = unified_objective(PLANT, DEFAULT_WEIGHTS)
    R = R + 1e-9  # as the controller does: the force reaches the cost only through a state
    A, B_u, B_w, *_ = band_weighted_objective(PLANT, Q, R, N, 1.0)  # the plant to evaluate on
    n, n_a = PLANT.n_states, A.shape[0]
    if rho == 0:
        K = np.concatenate([discrete_lqr_gain(PLANT.A, PLANT.B_u, Q, R, N, T)[0], np.zeros(n_a - n)])
    else:
        weighted = band_weighted_objective(PLANT, Q, R, N, rho)
        K = discrete_lqr_gain(weighted[0], weighted[1], *weighted[3:], T)[0]
    h = np.concatenate([np.zeros(n), weighting_filter()[2]])
    Q_pad = np.zeros((n_a, n_a))
    Q_pad[:n, :n] = Q
    parts = ((Q_pad, R, np.vstack([N, np.zeros((n_a - n, 1))])), (np.outer(h, h), np.zeros((1, 1)), np.zeros((n_a, 1))))
    W = road_process_noise(replace(PLANT, A=A, B_w=B_w), T, ROAD_PSD)
    lift = np.vstack([np.eye(n_a), -K[None, :]])
    terms = []
    for q, r, cross in parts:
        phi, gamma, q_d, r_d, n_d = discretize_cost(A, B_u[:, None], q, r, cross, T)
        sigma = scipy.linalg.solve_discrete_lyapunov(phi - gamma @ K[None, :], W)
        terms.append(float(np.trace(lift.T @ np.block([[q_d, n_d], [n_d.T, r_d]]) @ lift @ sigma)) / T)
    return terms[0], terms[1]


def test_the_band_weight_moves_the_design_objective_monotonically():
    """For the optimum of J1 + rho J2 the band term J2 cannot rise and J1 cannot fall as rho grows."""
    terms = [_design_terms(rho) for rho in (0.0, 0.1, 1.0, 10.0, 100.0, 1000.0)]
    unified, hf = np.array(terms).T
    assert np.all(np.diff(hf) < 0) and np.all(np.diff(unified) > 0)


def test_the_largest_weight_lowers_the_evaluated_high_band():
    """On the sampled, lagged plant with the Kalman filter's sensors (time domain, 20 s)."""

    def high_band(rho):
        spec = LqgSpec(hf_weight=rho)
        case = Case("hfm-rb", actuator=ActuatorSpec("first-order"), controller=spec, run=RunSpec(20.0, 2.0, 3))
        return case.simulate().metrics().bands["50-500"]["body_acc"]

    assert high_band(100.0) < 0.7 * high_band(0.0)


def test_a_band_beyond_nyquist_is_a_warning_and_bad_bands_errors():
    spec = LqgSpec(hf_weight=1.0)
    with pytest.warns(ParameterWarning, match="beyond the Nyquist frequency 250 Hz"):
        Case("hfm-rb", controller=spec, loop=Loop(500.0)).make_controller()
    Case("hfm-rb", controller=spec, loop=Loop(1000.0)).make_controller()  # 500 Hz: within (warnings are errors)
    for bad, match in (
        ({"hf_weight": -1.0}, "hf_weight must be >= 0"),
        ({"hf_band_hz": (500.0, 50.0)}, "hf_band_hz needs"),
        ({"sensors": ("state", "body_acc")}, "'state' .* stands alone"),
    ):
        with pytest.raises(InputError, match=match):
            LqgSpec(**bad)
