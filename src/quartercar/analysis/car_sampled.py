"""The car's digital loop, exactly: time-averaged spectra of four held forces on four partly coherent roads.

``docs/model.md``, "The whole car" and "ECS on the whole car". The plant at its step ``h`` (``x_(n+1) = Phi x_n +
G_u u~_n + G_w w_n``, the four road velocities ``w`` held per step as the engine holds them) is under a digital law
at the control period ``T = N h`` (:class:`~quartercar.control.car_law.CarLaw`: ``c_k = K(z) m_k`` on the samples
``m_k = M_x x(t_k) + M_u u_held + sigma nu_k``; state feedback ``K = -K_x``, ``M_x = I``); each force holds its
command for the ``N`` steps from ``k N + d`` (the loop delay ``d = q N + r`` in steps). The harmonic form of the
corner's loop (:mod:`quartercar.analysis.harmonic`) carries over with matrices: at ``w`` [rad/step], its images
``w_m = w + 2 pi m / N`` and ``z = e^{j N w}``,

.. math:: \\bar G = \\frac{1}{N} \\sum_m G_{xu}(w_m) \\mathrm{Hold}(w_m), \\quad
          \\Delta = I - K M_x \\bar G - K M_u z^{-(q+1)}, \\quad
          Q_m = \\Delta^{-1} K (M_x G_{xw}(w_m) + M_w \\bar A(w_m)) / N,

``bar A(w) = (1/N) sum_(i=1..N) e^{-j w i}`` the mean over the period before the sample of the roads the law
reads; the command is ``C = sum_m Q_m W(w_m) + Delta^-1 K sigma nu`` and an output ``Y(w) = G_yw W(w) + P C`` with ``P =
G_yu Hold``. The road's images and the samples' noise are uncorrelated, so the time-averaged spectral matrix (``S =
E[Y Y^H]``, per step) is

.. math:: S_y = G_{yw} S_0 G_{yw}^H + G_{yw} S_0 Q_0^H P^H + P Q_0 S_0 G_{yw}^H
          + P \\Big(\\sum_m Q_m S_m Q_m^H + \\Delta^{-1} K \\Sigma K^H \\Delta^{-H} / N\\Big) P^H,

``Sigma = diag(sigma^2)`` and ``S_m`` the roads' 4 x 4 spectrum at ``w_m``: one track's (the engine's high-pass, the
enveloping) times the tracks' coherence and the wheelbase's delay at the image's signed frequency
(:func:`~quartercar.road.tracks.track_structure`). The delay is exact: it is a phase, not a state. Reported in
quartercar's convention ``G = S^T``, one-sided per Hz. With one corner, one road and its scalar law it is the
corner's harmonic form (tested against the corner's lifted loop on the decoupled car, and under the corner's LQG
against its own harmonic form).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..control.car_law import CarLaw, as_law
from ..errors import InputError
from ..model.statespace import Model
from ..road.tracks import per_wheel, track_structure
from .harmonic import hold_transfer

__all__ = ["CarSampledLoop", "car_sampled_loop", "lifted_feedback_poles"]


def lifted_feedback_poles(phi: np.ndarray, g_u: np.ndarray, law, steps: int, shift: int) -> np.ndarray:
    """The eigenvalues of the loop under ``law`` (a :class:`~quartercar.control.car_law.CarLaw`, or a gain ``K`` for
    ``c_k = -K x(t_k)``) lifted to the control period: its state ``[x(t_k), xi_k, c_(k-1), ..., c_(k-q-1), p_(k-1),
    ..., p_(k-L)]`` (the law's own state, the commands the delay still holds, ``d = q N + r``, and the preview's
    delay line).

    A delay line outside the loop, whose signal the commands never reach (the roads alone, or their estimate from
    a filter's innovation), adds only its eigenvalues 0, a Jordan block as long as the line; an eigenvalue solver
    scatters those over a circle of radius ``eps^(1/L)`` (0.77 for 141 lags). So the line is left out when it is
    outside: its signal's Markov parameters from the line's own output, ``P A^i B``, vanish (to 1e-9)."""
    law = as_law(law)
    lifted, start = _lifted_loop(phi, g_u, law, steps, shift)
    if start == lifted.shape[0]:
        return np.linalg.eigvals(lifted)
    loop, feed = lifted[:start, :start], lifted[:start, start:]  # the loop, and how the line's taps enter it
    signal = lifted[start : start + len(law.preview[0]), :start]  # what enters the line
    response = feed
    for _ in range(start):  # P A^i B for i < the loop's order (Cayley-Hamilton: then all of them)
        if np.linalg.norm(signal @ response) > 1e-9 * np.linalg.norm(signal) * np.linalg.norm(response):
            return np.linalg.eigvals(lifted)  # inside the loop
        response = loop @ response
    return np.linalg.eigvals(loop)


def _lifted_loop(phi: np.ndarray, g_u: np.ndarray, law: CarLaw, steps: int, shift: int) -> tuple[np.ndarray, int]:
    """The lifted loop's matrix (:func:`lifted_feedback_poles`) and where its delay line starts (its size without
    one; a delay line on the roads alone is left out)."""
    n, m = g_u.shape
    q, r = divmod(shift, steps)
    powers = [np.eye(n)]
    for _ in range(steps):
        powers.append(powers[-1] @ phi)
    old = sum((powers[steps - 1 - i] @ g_u for i in range(r)), np.zeros((n, m)))
    new = sum((powers[steps - 1 - i] @ g_u for i in range(r, steps)), np.zeros((n, m)))
    n_c = law.n_states
    c_p, d_p, taps = np.zeros((0, n_c)), np.zeros((0, 0)), np.zeros((0,))
    if law.preview is not None and not law.open_preview:
        c_p, d_p, taps = law.preview
    n_p, lags = len(c_p), len(taps)
    start = n + n_c + m * (q + 1)
    size = start + n_p * lags
    lifted = np.zeros((size, size))
    own = slice(n, n + n_c)
    slot = [slice(n + n_c + m * j, n + n_c + m * (j + 1)) for j in range(q + 1)]  # slot j: c_(k-1-j)
    line = [slice(start + n_p * i, start + n_p * (i + 1)) for i in range(lags)]  # line i: p_(k-1-i)
    measured = np.zeros((law.measured_states.shape[0], size))  # m_k on the lifted state
    measured[:, :n] = law.measured_states
    measured[:, slot[q]] = law.measured_command
    command = law.D @ measured  # c_k on the lifted state
    command[:, own] += law.C
    for i in range(lags):
        command[:, line[i]] += taps[i]
    lifted[:n, :n] = powers[steps]
    lifted[:n, slot[q]] += old
    lifted[:n] += new @ (command if q == 0 else np.eye(size)[slot[q - 1]])
    lifted[own] = law.B @ measured
    lifted[own, own] += law.A
    if law.remembered is not None:
        lifted[own] += law.remembered @ command
    lifted[slot[0]] = command
    for j in range(1, q + 1):
        lifted[slot[j], slot[j - 1]] = np.eye(m)
    if lags:
        lifted[line[0]] = d_p @ measured
        lifted[line[0], own] += c_p
        for i in range(1, lags):
            lifted[line[i], line[i - 1]] = np.eye(n_p)
    return lifted, start


@dataclass
class CarSampledLoop:
    """The pieces of the car's harmonic form (the module docstring).

    Attributes
    ----------
    phi, g_u, g_w : ndarray
        The plant's exact step and its input columns (four held forces [N], four road velocities [m/s]).
    outputs : dict
        Output name -> ``(c, d_u, d_w)``.
    law : CarLaw or None
        The digital law (:class:`~quartercar.control.car_law.CarLaw`: state feedback, the LQG); None: no force
        (the passive car).
    steps, shift : int
        ``N`` steps per control period; the delay ``d`` in steps.
    step_s : float
        ``h`` [s].
    road_gain2, positions, speed_mps, coherence
        Each wheel's ``|F(w)|^2`` per step (:func:`quartercar.analysis.sampled.sampled_loop`'s road, through its
        tire's enveloping; a tuple of functions), the wheels' ``(x, y)`` [m], the speed [m/s] and the tracks'
        coherence model.
    """

    phi: np.ndarray
    g_u: np.ndarray
    g_w: np.ndarray
    outputs: dict
    law: CarLaw | None
    steps: int
    shift: int
    step_s: float
    road_gain2: tuple
    positions: tuple
    speed_mps: float
    coherence: object

    def __post_init__(self) -> None:
        values, V = np.linalg.eig(self.phi)
        inverse = np.linalg.inv(V)
        self._modal = (values, V, inverse @ self.g_u, inverse @ self.g_w)
        self.poles = values
        if self.law is not None:
            self.poles = lifted_feedback_poles(self.phi, self.g_u, self.law, self.steps, self.shift)
            radius = float(np.abs(self.poles).max())
            if radius >= 1.0:
                raise InputError(
                    f"the car's sampled loop is unstable: spectral radius {radius:.6f} >= 1 at the control rate; "
                    "raise the control rate, reduce the delay or the gains"
                )

    @property
    def nyquist_hz(self) -> float:
        return 0.5 / self.step_s

    def _roads(self, omega: np.ndarray) -> np.ndarray:
        """``S_w`` (``E[W W^H]`` per step) at ``omega`` [rad/step], ``(..., W, W)``: each wheel's road gain (its
        tire's enveloping: ``sqrt(g_i g_j)``) times the tracks' structure."""
        signed = np.angle(np.exp(1j * omega)) / (2 * math.pi * self.step_s)  # the image's frequency in (-f_s/2, f_s/2]
        structure = np.conj(track_structure(signed, self.positions, self.speed_mps, self.coherence))
        gains = self.road_gain2
        if all(g is gains[0] for g in gains):
            return gains[0](omega)[..., None, None] * structure
        amplitude = np.sqrt(np.stack([g(omega) for g in gains], axis=-1))  # (..., W)
        return amplitude[..., :, None] * amplitude[..., None, :] * structure

    def _parts(self, names: Sequence[str], omega: np.ndarray) -> tuple:
        """``(G_yw, S_0, P Q_0, P, sum_m Q_m S_m Q_m^H)`` at ``omega`` [rad/step] (the module docstring); the last
        three None without forces."""
        values, V, ru, rw = self._modal
        rows = np.array([self.outputs[name][0] for name in names]) @ V  # (K, n)
        d_u = np.array([self.outputs[name][1] for name in names])  # (K, m)
        d_w = np.array([self.outputs[name][2] for name in names])  # (K, W)
        pole0 = 1.0 / (np.exp(1j * omega)[:, None] - values[None, :])  # (F, n)
        on_rows = rows[None] * pole0[:, None, :]  # (F, K, n)
        g_yw = on_rows @ rw + d_w[None]
        s0 = self._roads(omega)
        law = self.law
        if law is None:
            return g_yw, s0, None, None, None
        N = self.steps
        images = omega[:, None] + 2 * math.pi * np.arange(N)[None, :] / N  # (F, N)
        pole = 1.0 / (np.exp(1j * images)[:, :, None] - values[None, None, :])  # (F, N, n)
        hold = hold_transfer(images, N, self.shift)  # (F, N)
        gain = law.gain(np.exp(1j * N * omega))  # K(Omega), (F, m, p)
        on_v = gain @ (law.measured_states @ V)  # K M_x V, (F, m, n)
        k_gbar = (on_v * np.einsum("fmn,fm->fn", pole, hold)[:, None, :]) @ ru / N  # K M_x Gbar, (F, m, m)
        again = np.exp(-1j * (self.shift // N + 1) * N * omega)[:, None, None]  # the held command's z^-(q+1)
        delta = np.eye(k_gbar.shape[1])[None] - k_gbar - again * (gain @ law.measured_command)
        road = (on_v[:, None] * pole[:, :, None, :]) @ rw  # K M_x G_xw(w_m), (F, N, m, W)
        if law.measured_roads is not None:  # the roads' means over the period before the sample: K M_w Mean(w_m)
            mean = hold_transfer(images, N, 1) / N  # (1/N) sum_(i=1..N) e^{-j w i}
            road = road + (gain @ law.measured_roads)[:, None] * mean[:, :, None, None]
        q = np.linalg.solve(delta[:, None], road / N)  # (F, N, m, W)
        command = np.sum(q @ self._roads(images) @ np.conj(np.swapaxes(q, 2, 3)), axis=1)  # (F, m, m)
        if np.any(law.noise_rms):  # the samples' noise: Delta^-1 K diag(sigma^2) K^H Delta^-H / N
            noise = np.linalg.solve(delta, gain * law.noise_rms[None, None, :])
            command = command + noise @ np.conj(np.swapaxes(noise, 1, 2)) / N
        p = (on_rows @ ru + d_u[None]) * hold[:, 0, None, None]  # (F, K, m)
        return g_yw, s0, p @ q[:, 0], p, command

    def spectral_matrix(self, names: Sequence[str], frequency_hz) -> np.ndarray:
        """``G_ij = E[conj(Y_i) Y_j]`` of the outputs ``names``, one-sided [unit_i unit_j/Hz], ``(F, K, K)``."""
        omega = 2 * math.pi * np.asarray(frequency_hz, dtype=float) * self.step_s
        g_yw, s0, pq0, p, command = self._parts(names, omega)
        out = g_yw @ s0 @ np.conj(np.swapaxes(g_yw, 1, 2))
        if p is not None:
            cross = g_yw @ s0 @ np.conj(np.swapaxes(pq0, 1, 2))
            out = out + cross + np.conj(np.swapaxes(cross, 1, 2)) + p @ command @ np.conj(np.swapaxes(p, 1, 2))
        return 2.0 * self.step_s * np.conj(out)

    def psd(self, names: Sequence[str], frequency_hz) -> np.ndarray:
        """One-sided time-averaged PSDs [unit^2/Hz], ``(K, F)``: the spectral matrix's diagonal alone."""
        omega = 2 * math.pi * np.asarray(frequency_hz, dtype=float) * self.step_s
        g_yw, s0, pq0, p, command = self._parts(names, omega)
        out = np.einsum("fkw,fkw->kf", g_yw @ s0, np.conj(g_yw)).real
        if p is not None:
            out += 2 * np.einsum("fkw,fkw->kf", g_yw @ s0, np.conj(pq0)).real
            out += np.einsum("fku,fku->kf", p @ command, np.conj(p)).real
        return 2.0 * self.step_s * out

    def lines_hz(self, f_low: float, f_high: float) -> np.ndarray:
        """Where the spectra change fast in ``[f_low, f_high]`` [Hz]: the plant-rate images of the lifted loop's poles
        and the nulls of its roads' delay (the wheelbase filter's ``k v / (2 L)``)."""
        from .car import wheelbase_nulls
        from .sampled import pole_lines_hz

        lines = pole_lines_hz(self.poles, self.steps if self.law is not None else 1, self.step_s, f_low, f_high)
        span = max(x for x, _ in self.positions) - min(x for x, _ in self.positions)
        nulls = np.array(wheelbase_nulls(self.speed_mps, span, f_high))
        return np.concatenate([lines, nulls[(nulls > f_low) & (nulls < f_high)]])


def car_sampled_loop(
    plant: Model, law, loop, roughness, positions, coherence, outputs: Sequence[str]
) -> CarSampledLoop:
    """The car ``plant`` (four forces, four roads) under the digital ``law`` (a :class:`~quartercar.control.car_law.
    CarLaw`, a gain ``K`` on the plant's states for ``u = -K x(t_k)``, or None) at ``loop``'s rates and delay on the
    random road ``roughness`` (or one per wheel, :func:`~quartercar.road.tracks.per_wheel`) with the tracks'
    ``coherence``, for ``outputs``."""
    from ..engine.lifted import discretize_cached
    from ..road.tracks import resolve_coherence
    from .plant_road import road_gain2

    h = loop.plant_step_s
    m = plant.B_u.shape[1]
    wheels = per_wheel(roughness, len(positions))
    gains: dict = {}
    for road in wheels:  # one function per tire's road
        gains.setdefault(id(road), road_gain2(road, h))
    phi, gamma = discretize_cached(plant.A, np.column_stack([plant.B_u, plant.B_w]), h)
    rows = {}
    for name in outputs:
        k = plant.output_names.index(name)
        rows[name] = (plant.C[k], plant.D_u[k], plant.D_w[k])
    return CarSampledLoop(
        phi,
        gamma[:, :m],
        gamma[:, m:],
        rows,
        as_law(law),
        loop.steps_per_period,
        loop.delay_steps,
        h,
        tuple(gains[id(road)] for road in wheels),
        tuple(positions),
        wheels[0].speed_mps,
        resolve_coherence(coherence),
    )
