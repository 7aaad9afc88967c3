"""Controllers a real ECS can run: sensors with noise and a steady-state Kalman filter (LQG).

A production ECS measures, at the control rate, a body accelerometer above the top mount, a wheel
accelerometer and perhaps a deflection sensor, each with noise; it never sees the ring deflection or
the massless top-mount node. The LQG here estimates the full state from those samples with a
steady-state discrete Kalman filter designed on the ZOH plant (the road velocity as process noise at
its true intensity) and applies the discrete LQR gain of the unified objective to the estimate
(``docs/model.md``, "Sensors and LQG").

Filter (current-estimator form). With a loop delay of ``q`` whole periods and a remainder ``delta``, the
command ``u_j`` computed at sample ``j`` is held from ``t_(j+q) + delta``; over period ``k`` the plant
sees ``u_(k-q-1)`` for ``delta`` and then ``u_(k-q)``, so ``x_(k+1) = Phi x_k + G_old u_(k-q-1) + G_new
u_(k-q)`` exactly (``G_new = Gamma(T - delta)``, ``G_old = Gamma(T) - G_new``). The filter uses that map
with the commands it remembers: ``x-_k = Phi x^_(k-1) + G_old u_(k-q-2) + G_new u_(k-q-1)``,
``x^_k = x-_k + M (y_k - C x-_k - D u_(k-q-1))`` (``u_(k-q-1)`` is the command held when the sample is
taken). The control is the LQR gain on the prediction of the state at ``t_(k+q)`` from the pending
commands, ``u_k = -K x^_(k+q|k)`` (the optimal certainty-equivalent law for whole-period delays; for a
remainder ``delta`` an approximation). The estimation error evolves with ``(I - M C) Phi`` whatever the
commands, so the closed loop's poles are the controller's together with those of ``(I - M C) Phi``
(separation; tested).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg

from ..errors import InputError, check_finite_number, unknown_name_error
from ..model.statespace import Model
from ..specs.controllers import HF_BAND_HZ, SENSORS
from .lqr import van_loan_halvings
from .sensors import DEFAULT_NOISE_RMS, measured_rows, sensor_rows, with_anti_alias_filters
from .sensors import noise_rms as scaled_noise_rms

__all__ = [
    "SENSORS",
    "DEFAULT_NOISE_RMS",
    "sensor_rows",
    "road_process_noise",
    "kalman_gain",
    "kalman_prior",
    "check_observable",
    "with_anti_alias_filters",
    "measured_rows",
    "kalman_bucy_gain",
    "continuous_lqg",
    "LqgController",
]


def road_process_noise(model: Model, period_s: float, velocity_psd: float) -> np.ndarray:
    """Covariance [state units^2] over one period of the road velocity as continuous white noise of one-sided
    PSD ``velocity_psd`` [m^2/s^2/Hz] (intensity ``velocity_psd / 2``), by Van Loan's method; on the car each
    wheel's road independently so."""
    return _process_noise(model.A, model.B_w, period_s, velocity_psd)


def _process_noise(A: np.ndarray, B_w: np.ndarray, period_s: float, velocity_psd: float) -> np.ndarray:
    """Van Loan's block exponential holds ``e^{-A T}``, which overflows for a stiff mode: then it is taken over
    ``T / 2^k`` and the period assembled by doubling, ``W(2t) = W(t) + e^{A t} W(t) e^{A' t}``."""
    n = A.shape[0]
    B = np.reshape(B_w, (n, -1))  # a column per road, each white at the same intensity and independent
    q = B @ B.T * velocity_psd / 2.0
    block = np.zeros((2 * n, 2 * n))
    block[:n, :n] = -A
    block[:n, n:] = q
    block[n:, n:] = A.T
    halvings = van_loan_halvings(A, period_s)
    e = scipy.linalg.expm(block * (period_s / 2**halvings))
    phi = e[n:, n:].T  # e^{A t}
    W = phi @ e[:n, n:]
    for _ in range(halvings):
        W = W + phi @ W @ phi.T
        phi = phi @ phi
    return 0.5 * (W + W.T)


def check_observable(phi: np.ndarray, C: np.ndarray, state_names, tolerance: float = 1e-9) -> None:
    """PBH test: every eigenvalue ``z`` of ``phi`` must leave ``[z I - phi; C]`` of full rank, else an error
    names the mode.

    States and sensors have different units (m, m/s, N; m/s^2, m), which a rank test must not see: the
    states are first scaled by the diagonal balancing of ``phi - I`` (``scipy.linalg.matrix_balance``) and
    every sensor row to unit norm, both similarity and output scalings that leave observability unchanged.
    A mode is unobservable when the smallest singular value is below ``tolerance`` times the largest; modes
    with ``|z| < 1e-6`` (gone within one period) are not tested.
    """
    n = phi.shape[0]
    _, (scale, _) = scipy.linalg.matrix_balance(phi - np.eye(n), permute=False, separate=True)
    phi_s = phi * scale[None, :] / scale[:, None]
    c_s = C * scale[None, :]
    c_s = c_s / np.maximum(np.linalg.norm(c_s, axis=1, keepdims=True), np.finfo(float).tiny)
    values, vectors = np.linalg.eig(phi_s)
    for z, v in zip(values, vectors.T):
        if abs(z) < 1e-6:  # dies within a period (a fast anti-alias filter): detectable whatever the sensors
            continue
        m = np.vstack([(z * np.eye(n) - phi_s) / max(np.linalg.norm(phi_s - np.eye(n), 2), 1e-300), c_s])
        s = np.linalg.svd(m, compute_uv=False)
        if s[-1] <= tolerance * s[0]:
            dominant = state_names[int(np.argmax(np.abs(v * scale)))]
            raise InputError(
                f"the sensors leave a mode unobservable (PBH test, tolerance {tolerance:g}): discrete pole "
                f"{z.real:.6f}{z.imag:+.6f}j, mostly {dominant}; add a sensor that sees it"
            )


def kalman_prior(phi: np.ndarray, C: np.ndarray, W: np.ndarray, V: np.ndarray) -> np.ndarray:
    """The steady-state prior covariance ``P`` of the discrete Kalman filter (DARE; ``V`` diagonal, the sensors
    whitened for the solve so that their units do not condition it)."""
    root = np.sqrt(np.diag(V))
    try:
        return scipy.linalg.solve_discrete_are(phi.T, (C / root[:, None]).T, W, np.eye(C.shape[0]))
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise InputError(f"the Kalman filter's Riccati equation has no stabilising solution ({exc})") from None


def kalman_gain(phi: np.ndarray, C: np.ndarray, W: np.ndarray, V: np.ndarray) -> np.ndarray:
    """Steady-state current-estimator gain ``M = P C' (C P C' + V)^-1``, ``P`` the prior covariance
    (:func:`kalman_prior`)."""
    P = kalman_prior(phi, C, W, V)
    return P @ C.T @ np.linalg.inv(C @ P @ C.T + V)


def kalman_bucy_gain(A: np.ndarray, C: np.ndarray, W: np.ndarray, V: np.ndarray) -> np.ndarray:
    """Continuous steady-state Kalman gain ``L = P C' V^-1``, ``A P + P A' - P C' V^-1 C P + W = 0`` (CARE);
    ``W``, ``V`` (diagonal) the two-sided intensities of the process and measurement noise."""
    # Whitened sensors (unit intensity) keep the equation well scaled when a sensor is nearly noiseless.
    root = np.sqrt(np.diag(V))
    try:
        P = scipy.linalg.solve_continuous_are(A.T, (C / root[:, None]).T, W, np.eye(C.shape[0]))
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise InputError(f"the Kalman-Bucy filter's Riccati equation has no stabilising solution ({exc})") from None
    return np.linalg.solve(V, C @ P).T


def continuous_lqg(plant: Model, gain: np.ndarray, sensors, velocity_psd: float, noise_rms, period_s: float):
    """The continuous counterpart of the sampled LQG, as linear systems for the analytic band statistics.

    The plant as the loop runs it, ``u = -K x^`` with the continuous LQR ``gain`` on its states, and the
    Kalman-Bucy filter with the road velocity at its intensity ``G_w / 2`` and each sensor's white noise at
    the intensity its samples of variance ``sigma^2`` have below the Nyquist frequency, ``sigma^2 T`` (one-sided
    PSD ``2 sigma^2 T``; floored at 1e-3 of the default as the sampled filter's design is).

    Returns
    -------
    road : LinearSystem
        From the road velocity to the plant's outputs, states ``[x; x^]``.
    noise : list of (LinearSystem, float)
        Per sensor, the system from its noise to the same outputs and that noise's one-sided PSD [unit^2/Hz].
        Empty for the sensor ``state`` (noiseless: the continuous LQR loop itself).
    """
    from ..model.statespace import LinearSystem, StateFeedback, closed_loop

    if list(sensors) == ["state"]:
        return closed_loop(plant, StateFeedback(np.asarray(gain, dtype=float), plant.state_names)), []
    C_x, _ = measured_rows(plant, sensors)
    defaults = scaled_noise_rms(sensors)
    sigma = np.maximum(np.asarray(noise_rms, dtype=float), 1e-3 * defaults)
    L = kalman_bucy_gain(
        plant.A, C_x, np.outer(plant.B_w, plant.B_w) * velocity_psd / 2.0, np.diag(sigma**2 * period_s)
    )
    n = plant.n_states
    bk = np.outer(plant.B_u, gain)
    A = np.block([[plant.A, -bk], [L @ C_x, plant.A - bk - L @ C_x]])
    C = np.hstack([plant.C, -np.outer(plant.D_u, gain)])
    names = plant.state_names + tuple(f"{s}_estimate" for s in plant.state_names)

    def system(B: np.ndarray, D: np.ndarray, name: str) -> LinearSystem:
        return LinearSystem(A, B, C, D, names, plant.output_names, plant.dofs, name)

    road = system(np.concatenate([plant.B_w, np.zeros(n)]), plant.D_w, f"{plant.name} + Kalman-Bucy LQG")
    noise = [
        (
            system(np.concatenate([np.zeros(n), L[:, j]]), np.zeros(len(plant.output_names)), f"noise of {s}"),
            2.0 * float(np.asarray(noise_rms, dtype=float)[j]) ** 2 * period_s,
        )
        for j, s in enumerate(sensors)
    ]
    return road, noise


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
    delay_s : float
        The loop delay [s] (the case's), which the filter and the predictor account for.
    compiled : bool
        Run the whole loop compiled (numba; the same numbers as the per-period Python path, tested).
        Under actuator force or rate limits the filter uses the limited command (the ECS knows what it
        sent), in both paths.
    hf_weight : float
        ``rho_hf`` of the full-band design (:mod:`quartercar.control.bandweight`); 0: the unweighted design.
    hf_band_hz : (float, float)
        Pass band of the weighting filter [Hz].
    command_lowpass_hz : float, optional
        Corner of a first-order low-pass on the designed law, ``u_k = a u_(k-1) + (1 - a) v_k``, ``v_k = -K x^``,
        ``a = exp(-2 pi f T)``: the pre-controller filter that smooths the held commands' steps. The filter knows
        the command it sent, so the estimate stays exact. (Redesigning the LQR with the filter in the plant
        and no weight on ``v`` would invert it: the law would be the unfiltered one, since ``v`` reaches every
        ``u``.) None: no filter.

    Notes
    -----
    With ``hf_weight > 0`` the design plant carries the weighting filter's state ``xi`` after the plant's;
    the filter estimates it with them (the sensors do not see it: its modes are unobservable but stable,
    so the Riccati equation is still solvable) and the gain acts on both. With the sensor ``state`` (every
    state, noiseless) the plant part of the estimate is the sampled state itself and ``xi`` is propagated by
    the model from it and the command (``M = [I; 0]``): the full-state LQR, a dynamic compensator when
    weighted; with ``hf_weight = 0`` and no delay exactly the discrete LQR's ``u = -K x`` (tested).
    """

    name = "lqg"

    def __init__(
        self,
        sensors,
        velocity_psd: float,
        weights,
        noise_scale: float = 1.0,
        seed: int = 2,
        delay_s: float = 0.0,
        compiled: bool = True,
        hf_weight: float = 0.0,
        hf_band_hz=HF_BAND_HZ,
        command_lowpass_hz: float | None = None,
    ):
        self.sensors = list(sensors)
        for name in self.sensors:
            if name not in SENSORS:
                if name[3:] in SENSORS:
                    raise InputError(
                        f"the sensor '{name}' is on a corner of the whole car ([vehicle] kind = \"car\"); a quarter "
                        f"car's sensors are {', '.join(SENSORS)}"
                    )
                raise unknown_name_error("sensor", name, SENSORS)
        check_finite_number(velocity_psd, "road-velocity PSD of the Kalman filter [m^2/s^2/Hz]", strictly_positive=True)
        check_finite_number(noise_scale, "sensor noise scale", minimum=0.0)
        check_finite_number(delay_s, "loop delay [s]", minimum=0.0)
        check_finite_number(hf_weight, "hf_weight", minimum=0.0)
        self.velocity_psd, self.weights, self.seed, self.delay_s = velocity_psd, weights, seed, delay_s
        self.compiled, self.noise_scale = compiled, noise_scale
        self.hf_weight, self.hf_band_hz = hf_weight, tuple(hf_band_hz)
        if command_lowpass_hz is not None:
            check_finite_number(command_lowpass_hz, "command low-pass corner [Hz]", strictly_positive=True)
        self.command_lowpass_hz = command_lowpass_hz
        self.full_state = self.sensors == ["state"]

    def reset(self, plant: Model, control_period_s: float) -> None:
        from ..engine.lifted import discretize
        from .bandweight import band_weighted_objective
        from .lqr import discretize_cost, dlqr, unified_objective

        T = control_period_s
        Q, R, N = unified_objective(plant, self.weights)
        if R[0, 0] == 0:
            R = R + 1e-9  # the force reaches the cost only through a state
        A, B_u, B_w, Q, R, N = band_weighted_objective(plant, Q, R, N, self.hf_weight, self.hf_band_hz)
        n, n_e = plant.n_states, A.shape[0]
        self.phi, gamma, q_d, r_d, n_d = discretize_cost(A, B_u[:, None], Q, R, N, T)
        self.gamma = gamma[:, 0]
        self.K = dlqr(self.phi, gamma, q_d, r_d, n_d)[0][0]
        # the command low-pass on the designed law: u_k = a u_(k-1) + (1 - a) (-K x^)
        a = 0.0 if self.command_lowpass_hz is None else float(np.exp(-2 * np.pi * self.command_lowpass_hz * T))
        self.K, self.c_prev = (1.0 - a) * self.K, a
        self.q = int(np.floor(self.delay_s / T + 1e-9))  # whole periods of delay
        delta = max(self.delay_s - self.q * T, 0.0)
        self.g_new = discretize(A, B_u[:, None], T - delta)[1][:, 0]
        self.g_old = self.gamma - self.g_new
        self.C_x, self.D = measured_rows(plant, self.sensors)  # on the plant's states (anti-aliased if filtered)
        self.C = np.hstack([self.C_x, np.zeros((self.C_x.shape[0], n_e - n))])  # on the estimate's
        if self.full_state:
            self.sigma = np.zeros(n)
            self.M = np.vstack([np.eye(n), np.zeros((n_e - n, n))])
        else:
            defaults = scaled_noise_rms(self.sensors)
            self.sigma = scaled_noise_rms(self.sensors, self.noise_scale)
            check_observable(self.phi[:n, :n], self.C_x, plant.state_names)
            # The Riccati equation of a (nearly) noiseless sensor is singular: the filter is designed for at
            # least 1e-3 of each sensor's default noise, whatever noise the samples carry.
            V = np.diag(np.maximum(self.sigma, 1e-3 * defaults) ** 2)
            self.M = kalman_gain(self.phi, self.C, _process_noise(A, B_w, T, self.velocity_psd), V)
        self.rng = np.random.default_rng(self.seed)
        self.period = T
        self.estimate = np.zeros(n_e)
        self.history = np.zeros(self.q + 2)  # history[i] = u_(k-1-i), the commands computed before sample k
        self.innovations: list[np.ndarray] = []
        self._noise: list[np.ndarray] = []

    @property
    def sensor_noise(self) -> dict[str, np.ndarray]:
        """Sensor name -> the noise its samples carried in the last run, one per control period [sensor unit]
        (a road-noise canceller reading the same accelerometer shares it: :mod:`quartercar.studies.noise`)."""
        if self.full_state or not self._noise:
            return {}
        noise = np.asarray(self._noise, dtype=float).reshape(-1, self.sigma.size)
        return {name: noise[:, j] for j, name in enumerate(self.sensors)}

    def _step(self, x: np.ndarray, j: int) -> np.ndarray:
        """``x`` one period on, through period ``k + j`` (``j < q`` periods after the current sample ``k``),
        with the remembered commands ``u_(k+j-q-1)`` and ``u_(k+j-q)`` (``history[i] = u_(k-i)`` here)."""
        return self.phi @ x + self.g_old * self.history[self.q - j + 1] + self.g_new * self.history[self.q - j]

    def command(self, time_s: float, state: np.ndarray) -> float:
        """One sample: measure ``state`` with noise, update the estimate, return ``-K x^(k+q|k)`` [N]."""
        held = self.history[self.q]  # u_(k-q-1), in effect when the sample is taken
        noise = self.sigma * self.rng.standard_normal(self.sigma.size)
        self._noise.append(noise)
        y = self.C_x @ state + self.D * held + noise
        prior = self.phi @ self.estimate + self.g_old * self.history[self.q + 1] + self.g_new * held
        innovation = y - self.C @ prior - self.D * held
        self.estimate = prior + self.M @ innovation
        self.innovations.append(innovation)
        predicted = self.estimate
        self.history = np.roll(self.history, 1)  # history[i] = u_(k-i); history[0] becomes u_k below
        for j in range(self.q):
            predicted = self._step(predicted, j)
        u = float(-self.K @ predicted + self.c_prev * self.history[1])
        self.history[0] = u
        return u

    def applied(self, u: float) -> None:
        """The command after the actuator's limits (the engine calls this when limits are active)."""
        self.history[0] = u

    def run_compiled(self, lifted, road_force: np.ndarray, limits):
        """The whole closed loop compiled: ``(X, U)`` as the engine's recursion gives them, or None (the
        per-period Python path runs) when not ``compiled``."""
        if not self.compiled:
            return None
        from ..engine.kernels import lqg_loop

        noise = self.rng.standard_normal((road_force.shape[0], self.sigma.size)) * self.sigma
        arrays = (lifted.phi_period, lifted.g_old, lifted.g_new, road_force)
        mine = (self.phi, self.g_old, self.g_new)
        sensing = (self.C_x, self.C, self.M, self.K, noise)
        prev = float(self.c_prev)
        X, U, innovations = lqg_loop(  # type: ignore[call-arg]  # numba types the dispatcher loosely
            *map(np.ascontiguousarray, arrays),
            lifted.delay_periods,
            *map(np.ascontiguousarray, mine),
            self.q,
            *map(np.ascontiguousarray, sensing),
            prev,
            limits.force_limit_n or 0.0,
            (limits.rate_limit_n_per_s or 0.0) * self.period,
        )
        self.innovations, self._noise = list(innovations), [noise]
        return X, U
