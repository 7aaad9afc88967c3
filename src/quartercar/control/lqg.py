"""Controllers a real ECS can run: sensors with noise and a steady-state Kalman filter (LQG).

A production ECS measures, at the control rate, a body accelerometer above the top mount, a wheel
accelerometer and perhaps a deflection sensor, each with noise; it never sees the ring deflection or
the massless top-mount node. The LQG here estimates the full state from those samples with a
steady-state discrete Kalman filter designed on the ZOH plant (the road velocity as process noise at
its true intensity) and applies the discrete LQR gain of the unified objective to the estimate
(``docs/model.md``, "Sensors and LQG").

Filter (current-estimator form), with ``u_{k-1}`` the command held when the sample is taken:
``x-_k = Phi x^_{k-1} + Gamma u_{k-1}``, ``x^_k = x-_k + M (y_k - C x-_k - D u_{k-1})``,
``u_k = -K x^_k``. The estimation error evolves with ``(I - M C) Phi``, so the closed loop's poles are
those of ``Phi - Gamma K`` together with those of ``(I - M C) Phi`` (separation; tested).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg

from ..errors import InputError, check_finite_number, unknown_name_error
from ..specs import SENSORS
from ..statespace import Model

__all__ = [
    "SENSORS",
    "DEFAULT_NOISE_RMS",
    "sensor_rows",
    "road_process_noise",
    "kalman_gain",
    "check_observable",
    "LqgController",
]

G = 9.80665
#: Default white measurement noise RMS per sample [SI]: the source's test vehicle's accelerometers
#: (1.47 mg, 9.8 mg), 0.1 mm for a deflection sensor and 1 mm/s for the idealised velocity (our choices).
DEFAULT_NOISE_RMS = {
    "body_acc": 1.47e-3 * G,
    "wheel_acc": 9.8e-3 * G,
    "susp_defl": 1e-4,
    "susp_defl_body": 1e-4,
    "body_vel": 1e-3,
}


def sensor_rows(model: Model, sensors) -> tuple[np.ndarray, np.ndarray]:
    """``(C, D)`` of the named sensors on ``model``'s states and input (``y = C x + D u``)."""
    sensors = list(sensors)
    if not sensors:
        raise InputError(f"an LQG needs at least one sensor; allowed: {', '.join(SENSORS)}")
    rows, feed = [], []
    for name in sensors:
        if name not in SENSORS:
            raise unknown_name_error("sensor", name, SENSORS)
        if name == "susp_defl_body":
            c = np.zeros(model.n_states)
            c[model.state_names.index("body_rel_disp")] = 1.0
            c[model.state_names.index("hub_rel_disp")] = -1.0
            rows.append(c)
            feed.append(0.0)
            continue
        c, d_u, _ = model.output(name)
        rows.append(c)
        feed.append(d_u)
    return np.array(rows), np.array(feed)


def road_process_noise(model: Model, period_s: float, velocity_psd: float) -> np.ndarray:
    """Covariance [state units^2] over one period of the road velocity as continuous white noise of one-sided
    PSD ``velocity_psd`` [m^2/s^2/Hz] (intensity ``velocity_psd / 2``), by Van Loan's method."""
    n = model.n_states
    q = np.outer(model.B_w, model.B_w) * velocity_psd / 2.0
    block = np.zeros((2 * n, 2 * n))
    block[:n, :n] = -model.A
    block[:n, n:] = q
    block[n:, n:] = model.A.T
    e = scipy.linalg.expm(block * period_s)
    phi_t = e[n:, n:]
    W = phi_t.T @ e[:n, n:]
    return 0.5 * (W + W.T)


def check_observable(phi: np.ndarray, C: np.ndarray, state_names, tolerance: float = 1e-9) -> None:
    """PBH test: every eigenvalue ``z`` of ``phi`` must leave ``[z I - phi; C]`` of full rank, else an error
    names the mode.

    States and sensors have different units (m, m/s, N; m/s^2, m), which a rank test must not see: the
    states are first scaled by the diagonal balancing of ``phi - I`` (``scipy.linalg.matrix_balance``) and
    every sensor row to unit norm, both similarity and output scalings that leave observability unchanged.
    A mode is unobservable when the smallest singular value is below ``tolerance`` times the largest.
    """
    n = phi.shape[0]
    _, (scale, _) = scipy.linalg.matrix_balance(phi - np.eye(n), permute=False, separate=True)
    phi_s = phi * scale[None, :] / scale[:, None]
    c_s = C * scale[None, :]
    c_s = c_s / np.maximum(np.linalg.norm(c_s, axis=1, keepdims=True), np.finfo(float).tiny)
    values, vectors = np.linalg.eig(phi_s)
    for z, v in zip(values, vectors.T):
        m = np.vstack([(z * np.eye(n) - phi_s) / max(np.linalg.norm(phi_s - np.eye(n), 2), 1e-300), c_s])
        s = np.linalg.svd(m, compute_uv=False)
        if s[-1] <= tolerance * s[0]:
            dominant = state_names[int(np.argmax(np.abs(v * scale)))]
            raise InputError(
                f"the sensors leave a mode unobservable (PBH test, tolerance {tolerance:g}): discrete pole "
                f"{z.real:.6f}{z.imag:+.6f}j, mostly {dominant}; add a sensor that sees it"
            )


def kalman_gain(phi: np.ndarray, C: np.ndarray, W: np.ndarray, V: np.ndarray) -> np.ndarray:
    """Steady-state current-estimator gain ``M = P C' (C P C' + V)^-1``, ``P`` the prior covariance (DARE)."""
    try:
        P = scipy.linalg.solve_discrete_are(phi.T, C.T, W, V)
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise InputError(f"the Kalman filter's Riccati equation has no stabilising solution ({exc})") from None
    return P @ C.T @ np.linalg.inv(C @ P @ C.T + V)


class LqgController:
    """Discrete LQR on a steady-state Kalman estimate from noisy sampled sensors.

    Parameters
    ----------
    sensors : sequence of str
        Names of :data:`SENSORS`.
    velocity_psd : float
        One-sided road-velocity PSD [m^2/s^2/Hz] the filter assumes as process noise.
    weights : LqrWeights
        The unified objective of the LQR gain.
    noise_scale : float
        Multiplies every :data:`DEFAULT_NOISE_RMS` (0: noiseless samples).
    seed : int
        Of the measurement noise (independent of the road's).

    Notes
    -----
    The filter assumes the command it computed at the previous sample is the one held since (no loop
    delay); with a delay the estimate is biased by the unmodelled lag.
    """

    name = "lqg"

    def __init__(self, sensors, velocity_psd: float, weights, noise_scale: float = 1.0, seed: int = 2):
        self.sensors = list(sensors)
        for name in self.sensors:
            if name not in SENSORS:
                raise unknown_name_error("sensor", name, SENSORS)
        check_finite_number(velocity_psd, "road-velocity PSD of the Kalman filter [m^2/s^2/Hz]", strictly_positive=True)
        check_finite_number(noise_scale, "sensor noise scale", minimum=0.0)
        self.velocity_psd, self.weights, self.seed = velocity_psd, weights, seed
        self.sigma = noise_scale * np.array([DEFAULT_NOISE_RMS[s] for s in self.sensors])

    def reset(self, plant: Model, control_period_s: float) -> None:
        from dataclasses import replace

        from .lqr import design_discrete_lqr, discretize_cost, unified_objective

        Q, R, N = unified_objective(plant, self.weights)
        self.phi, gamma, *_ = discretize_cost(plant.A, plant.B_u[:, None], Q, R, N, control_period_s)
        self.gamma = gamma[:, 0]
        self.C, self.D = sensor_rows(plant, self.sensors)
        check_observable(self.phi, self.C, plant.state_names)
        # The Riccati equation of a (nearly) noiseless sensor is singular: the filter is designed for at least
        # 1e-3 of each sensor's default noise, whatever noise the samples carry.
        floor = 1e-3 * np.array([DEFAULT_NOISE_RMS[s] for s in self.sensors])
        V = np.diag(np.maximum(self.sigma, floor) ** 2)
        W = road_process_noise(plant, control_period_s, self.velocity_psd)
        self.M = kalman_gain(self.phi, self.C, W, V)
        weights = self.weights
        if R[0, 0] == 0 and weights.command_weight == 0:
            weights = replace(weights, command_weight=1e-9)  # the force reaches the cost only through a state
        self.K = design_discrete_lqr(plant, control_period_s, weights).feedback.aligned(plant.state_names)
        self.rng = np.random.default_rng(self.seed)
        self.estimate = np.zeros(plant.n_states)
        self.previous = 0.0
        self.innovations: list[np.ndarray] = []

    def command(self, time_s: float, state: np.ndarray) -> float:
        """One sample: measure ``state`` with noise, update the estimate, return ``-K x^`` [N]."""
        y = self.C @ state + self.D * self.previous + self.sigma * self.rng.standard_normal(self.sigma.size)
        prior = self.phi @ self.estimate + self.gamma * self.previous
        innovation = y - self.C @ prior - self.D * self.previous
        self.estimate = prior + self.M @ innovation
        self.innovations.append(innovation)
        self.previous = float(-self.K @ self.estimate)
        return self.previous
