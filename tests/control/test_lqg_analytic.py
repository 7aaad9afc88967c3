"""The continuous counterpart of the LQG (Kalman-Bucy): optimal filter gain, the H2-optimal controller of
python-control's h2syn (slycot) on the same generalized plant, the analytic statistics with the sensor noise
as further inputs against the H2 cost, the noiseless limit (the continuous LQR) and analytic against time."""

import numpy as np
import pytest
import scipy.linalg

import control
from quartercar import Case, InputError, build_model
from quartercar.analysis.bands import total_variance
from quartercar.control.lqg import DEFAULT_NOISE_RMS, continuous_lqg, kalman_bucy_gain, sensor_rows
from quartercar.control.lqr import lqr_gain, unified_objective
from quartercar.road.roughness import RoadRoughness
from quartercar.specs.controllers import DEFAULT_WEIGHTS, LqgSpec, LqrSpec
from quartercar.specs.run import RunSpec

ROAD_PSD = RoadRoughness.from_class("C", 20.0).velocity_psd
T = 1e-3
PLANT = build_model("lfm")
SENSORS = ["susp_defl", "body_vel"]  # no force feedthrough (h2syn's D22 = 0)


def _pieces():
    C_y, _ = sensor_rows(PLANT, SENSORS)
    V = np.diag([DEFAULT_NOISE_RMS[s] ** 2 * T for s in SENSORS])
    W = np.outer(PLANT.B_w, PLANT.B_w) * ROAD_PSD / 2
    Q, R, N = unified_objective(PLANT, DEFAULT_WEIGHTS)
    K, _ = lqr_gain(PLANT.A, PLANT.B_u[:, None], Q, R, N)
    return C_y, V, W, Q, R, N, K[0]


def _generalized_plant():
    """Inputs [road (unit intensity), sensor noises (unit), u]; outputs [z (cost factor), y]."""
    C_y, V, _, Q, R, N, _ = _pieces()
    n, p = PLANT.n_states, len(SENSORS)
    vals, vecs = np.linalg.eigh(np.block([[Q, N], [N.T, R]]))
    F = (vecs * np.sqrt(np.clip(vals, 0, None))).T  # F' F = [[Q, N], [N', R]]
    C1, D12 = F[:, :n], F[:, n:]
    B1 = np.hstack([np.sqrt(ROAD_PSD / 2) * PLANT.B_w[:, None], np.zeros((n, p))])
    D21 = np.hstack([np.zeros((p, 1)), np.sqrt(V)])
    B = np.hstack([B1, PLANT.B_u[:, None]])
    C = np.vstack([C1, C_y])
    D = np.block([[np.zeros((C1.shape[0], 1 + p)), D12], [D21, np.zeros((p, 1))]])
    return control.ss(PLANT.A, B, C, D), (B1, C1, D12, D21, C_y)


def _h2_cost(controller, parts) -> float:
    """The closed loop's H2 norm squared (= the expected unified objective) with ``u = controller(y)``."""
    B1, C1, D12, D21, C_y = parts
    A, B = PLANT.A, PLANT.B_u
    Ak, Bk, Ck = controller.A, controller.B, controller.C
    A_cl = np.block([[A, np.outer(B, Ck[0])], [Bk @ C_y, Ak]])
    B_cl = np.vstack([B1, Bk @ D21])
    C_cl = np.hstack([C1, D12 @ Ck])
    X = scipy.linalg.solve_continuous_lyapunov(A_cl, -B_cl @ B_cl.T)
    return float(np.trace(C_cl @ X @ C_cl.T))


def _our_controller():
    C_y, V, W, *_, k = _pieces()
    L = kalman_bucy_gain(PLANT.A, C_y, W, V)
    return control.ss(PLANT.A - np.outer(PLANT.B_u, k) - L @ C_y, L, -k[None, :], np.zeros((1, len(SENSORS))))


def test_kalman_bucy_gain_is_the_best_stationary_gain(rng):
    C_y, V, W, *_ = _pieces()
    L = kalman_bucy_gain(PLANT.A, C_y, W, V)

    def error_covariance(gain):
        A_e = PLANT.A - gain @ C_y
        return scipy.linalg.solve_continuous_lyapunov(A_e, -(W + gain @ V @ gain.T))

    P = error_covariance(L)  # at the Kalman-Bucy gain the Lyapunov covariance solves the Riccati equation
    residual = PLANT.A @ P + P @ PLANT.A.T - P @ C_y.T @ np.linalg.solve(V, C_y @ P) + W
    assert np.abs(residual).max() < 1e-8 * np.abs(PLANT.A @ P).max()
    for _ in range(5):
        other = L * (1 + 1e-3 * rng.standard_normal(L.shape))  # small: the filter's fast poles stay stable
        assert np.all(np.linalg.eigvals(PLANT.A - other @ C_y).real < 0)
        assert np.trace(error_covariance(other)) > np.trace(P)


def test_the_continuous_lqg_is_h2syns_optimal_controller():
    """Same generalized plant: the H2 costs agree to 1e-9 (relative); the controllers' frequency responses
    to 1e-4 (slycot's SB10HD solves its Riccati equations to its own tolerance, and the cost is stationary
    at the optimum, so it agrees more tightly than the controller)."""
    plant, parts = _generalized_plant()
    theirs = control.h2syn(plant, len(SENSORS), 1)
    ours = _our_controller()
    assert _h2_cost(ours, parts) == pytest.approx(_h2_cost(theirs, parts), rel=1e-9)
    for f in (0.5, 1.5, 10.0, 100.0):
        a, b = ours(2j * np.pi * f), theirs(2j * np.pi * f)
        assert np.abs(a - b).max() < 1e-4 * np.abs(a).max()


def test_analytic_statistics_with_noise_inputs_give_the_h2_cost():
    """The unified objective from continuous_lqg's road and noise systems (Lyapunov per input, summed)
    equals the H2 cost of the same loop computed on the generalized plant."""
    *_, k = _pieces()
    noise_rms = [DEFAULT_NOISE_RMS[s] for s in SENSORS]
    road, noise = continuous_lqg(PLANT, k, SENSORS, ROAD_PSD, noise_rms, T)
    weights = DEFAULT_WEIGHTS.output_weights()
    J = 0.0
    for name, w in weights.items():
        J += w * total_variance(road.select(name), ROAD_PSD)[0]
        J += w * sum(total_variance(system.select(name), psd)[0] for system, psd in noise)
    assert J == pytest.approx(_h2_cost(_our_controller(), _generalized_plant()[1]), rel=1e-9)


def test_noiseless_continuous_lqg_tends_to_the_continuous_lqr():
    lqr = Case("hfm-rb", controller=LqrSpec()).bands("analytic")
    previous = np.inf
    for scale in (10.0, 1.0, 0.01):
        lqg = Case("hfm-rb", controller=LqgSpec(noise_scale=scale)).bands("analytic")
        gap = max(abs(lqg.bands[b]["body_acc"] / lqr.bands[b]["body_acc"] - 1) for b in lqr.bands)
        assert gap < previous
        previous = gap
    assert previous < 0.015
    state = Case("hfm-rb", controller=LqgSpec(sensors=("state",))).bands("analytic")
    assert state.bands == lqr.bands


def test_analytic_and_time_agree_below_50_hz_as_they_do_for_lqr():
    """Ideal actuator, 60 s: the continuous counterpart against the sampled discrete LQG in 0-20 and 20-50 Hz
    within the LQR's own analytic-to-time gap plus 1 % (50-500 Hz differs: the sampled design, docs)."""

    def gaps(spec):
        case = Case("hfm-rb", controller=spec, run=RunSpec(60.0))
        a, t = case.bands("analytic"), case.bands("time")
        return [abs(a.bands[b]["body_acc"] / t.bands[b]["body_acc"] - 1) for b in ("0-20", "20-50")]

    for lqg, lqr in zip(gaps(LqgSpec()), gaps(LqrSpec())):
        assert lqg < lqr + 0.01 and lqg < 0.04


def test_the_band_weighted_lqg_has_no_analytic_counterpart_yet():
    with pytest.raises(InputError, match="not built; use the time domain"):
        Case("hfm-rb", controller=LqgSpec(hf_weight=1.0)).bands("analytic")
