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

pytestmark = pytest.mark.numerics  # oracle cross-checks: rerun under other BLAS kernels (.ci/run)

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
    return _controller(*_our_gains())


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


def _our_gains():
    C_y, V, W, Q, R, N, k = _pieces()
    return k, kalman_bucy_gain(PLANT.A, C_y, W, V)


def _controller(k, L):
    C_y = _pieces()[0]
    return control.ss(PLANT.A - np.outer(PLANT.B_u, k) - L @ C_y, L, -k[None, :], np.zeros((1, len(SENSORS))))


def _relative_residual(terms) -> float:
    """``|sum of terms|`` relative to the largest term: what a backward-stable Riccati solver leaves is a few
    unit roundoffs times the problem's conditioning, on any machine."""
    return float(np.abs(sum(terms)).max() / max(np.abs(t).max() for t in terms))


def test_the_continuous_lqg_has_h2syns_optimal_cost():
    """Same generalized plant: our controller's H2 cost equals that of python-control's h2syn (slycot's
    SB10HD) to 1e-9 relative. The cost is stationary at the optimum, so it is insensitive to SB10HD's own
    Riccati errors (which move its controller's slow pole from -6.47 to -6.53 between BLAS kernel sets: its
    frequency response is no oracle, issue 30); the controller itself is checked by its optimality below."""
    plant, parts = _generalized_plant()
    theirs = control.h2syn(plant, len(SENSORS), 1)
    assert _h2_cost(_our_controller(), parts) == pytest.approx(_h2_cost(theirs, parts), rel=1e-9)


def _regulator_cost_matrix(K):
    """X of the loop ``u = -K x``: ``(A - B K)' X + X (A - B K) + Q - N K - K' N' + K' R K = 0``."""
    A, B = PLANT.A, PLANT.B_u[:, None]
    _, _, _, Q, R, N, _ = _pieces()
    return scipy.linalg.solve_continuous_lyapunov((A - B @ K).T, -(Q - N @ K - K.T @ N.T + K.T @ R @ K))


def _gain_mismatch(K) -> float:
    """``K`` against the gain its own cost matrix implies, ``R^-1 (B' X + N')``: zero only at the optimum."""
    _, _, _, _, R, N, _ = _pieces()
    X = _regulator_cost_matrix(K)
    return float(np.abs(np.linalg.solve(R, PLANT.B_u[None, :] @ X + N.T) - K).max() / np.abs(K).max())


def test_the_continuous_lqg_solves_both_riccati_equations():
    """The regulator's X and the filter's P, each rebuilt from our gain by a Lyapunov solve (so the gain, not
    the solver's matrix, is checked), satisfy their algebraic Riccati equations to 1e-9 of their largest term
    and give back the gains (``K = R^-1 (B' X + N')``, ``L = P C' V^-1``) to 1e-9 relative. The Schur solvers'
    residuals are ~1e-13 here (n = 4, conditions < 1e4 after the filter's whitening). The Riccati residual is
    quadratic in a gain's error, the gain's mismatch linear: a gain 1e-6 off the optimum shows ~1e-6."""
    A, B = PLANT.A, PLANT.B_u[:, None]
    C_y, V, W, Q, R, N, k = _pieces()
    K, L = k[None, :], _our_gains()[1]
    X = _regulator_cost_matrix(K)
    G = X @ B + N
    assert _relative_residual([A.T @ X, X @ A, -G @ np.linalg.solve(R, G.T), Q]) < 1e-9
    assert _gain_mismatch(K) < 1e-9
    P = scipy.linalg.solve_continuous_lyapunov(A - L @ C_y, -(W + L @ V @ L.T))
    H = P @ C_y.T
    assert _relative_residual([A @ P, P @ A.T, -H @ np.linalg.solve(V, H.T), W]) < 1e-9
    assert np.abs(np.linalg.solve(V, H.T).T - L).max() < 1e-9 * np.abs(L).max()
    assert _gain_mismatch(K * (1 + 1e-6 * np.array([1.0, -1.0, 1.0, -1.0]))) > 1e-7  # the check can fail


def test_the_continuous_lqgs_cost_is_stationary_at_its_gains(rng):
    """The H2 cost of the loop is stationary in the regulator and filter gains together: along random
    directions of relative size eps = 1e-4, the cost's first-order change |J(+) - J(-)| / 2 is below 1 % of its
    second-order change (J(+) + J(-) - 2 J) / 2 (both rise). The cost's rounding (~1e-13 relative, a Lyapunov
    solve on 8 states) is ~1e-5 of that second-order change (~eps^2 J), the third-order terms ~eps of it. A
    regulator 1 % off the optimum fails it."""
    parts = _generalized_plant()[1]
    k, L = _our_gains()

    def cost(scale_k, scale_L):
        return _h2_cost(_controller(k * scale_k, L * scale_L), parts)

    eps = 1e-4
    for k0 in (1.0, 1.01):  # the optimum, then a regulator 1 % off it
        J = cost(k0, 1.0)
        ratios = []
        for _ in range(4):
            dk, dL = rng.standard_normal(k.shape), rng.standard_normal(L.shape)
            plus, minus = cost(k0 * (1 + eps * dk), 1 + eps * dL), cost(k0 * (1 - eps * dk), 1 - eps * dL)
            ratios.append(abs(plus - minus) / (plus + minus - 2 * J))
        if k0 == 1.0:
            assert max(ratios) < 0.01
        else:
            assert max(ratios) > 1.0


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
