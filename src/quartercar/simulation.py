"""The sampled-data engine (``docs/model.md``, "The sampled-data engine"): continuous plant, digital controller.

The plant ``x' = A x + B_u u + B_w w`` (with the actuator state when the model has one)
is discretised exactly at the plant step ``h`` with zero-order-held inputs (matrix
exponential). The road velocity is held per plant step. At ``t_k = k T`` (``T = 1/f_c = N h``)
the controller samples the state and returns a command, applied ``tau = D h`` later and held
until the next command takes over.

Notes
-----
With ``D = q N + r`` (``0 <= r < N``), the command active during period ``k`` is
``u_{k-q-1}`` for its first ``r`` plant steps and ``u_{k-q}`` for the rest. The engine steps
only at the control rate with the exact lifted maps

.. math:: x_{k+1} = \\Phi^N x_k + g_{old} u_{k-q-1} + g_{new} u_{k-q} + G_w w_{[k]},

where ``w_[k]`` are the ``N`` road samples of the period, and recovers every plant-rate output
``y_{kN+i} = C x_{kN+i} + D_u u + D_w w`` of a period as its row ``[x_k, u_old, u_new, w_[k]]``
times a precomputed map, one matrix product per output for a block of 2048 periods. Nothing is
approximated: the result equals stepping ``x_{j+1} = Phi x_j + Gamma_u u_j + Gamma_w w_j`` at
every plant step (tested), in far fewer operations. Linear controllers (``linear_gain``) run the
control-rate recursion compiled with numba, block by block between the products, so the block
stays in the cache and no array of the record's length is made but the outputs; others are
called once per control period from Python.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg

from .errors import InputError, check_finite_number, unknown_name_error
from .outputs import DAMPER_OUTPUTS, DEFAULT_OUTPUTS
from .road import RoadInput
from .specs import _REL, LoopSettings
from .statespace import Model

__all__ = [
    "LoopSettings",
    "ActuatorLimits",
    "SimulationResult",
    "discretize",
    "LiftedPlant",
    "simulate_loop",
    "simulate_switched_loop",
    "DEFAULT_OUTPUTS",
]


@dataclass(frozen=True)
class ActuatorLimits:
    """Limits applied to each command at its control update.

    Parameters
    ----------
    force_limit_n : float, optional
        ``|u| <= F_max`` [N].
    rate_limit_n_per_s : float, optional
        ``|u_k - u_{k-1}| <= rate T`` [N/s].
    """

    force_limit_n: float | None = None
    rate_limit_n_per_s: float | None = None

    def __post_init__(self) -> None:
        for name in ("force_limit_n", "rate_limit_n_per_s"):
            if getattr(self, name) is not None:
                check_finite_number(getattr(self, name), name, strictly_positive=True)

    def apply(self, command: float, previous: float, period_s: float) -> float:
        if self.rate_limit_n_per_s is not None:
            step = self.rate_limit_n_per_s * period_s
            command = min(max(command, previous - step), previous + step)
        if self.force_limit_n is not None:
            command = min(max(command, -self.force_limit_n), self.force_limit_n)
        return command

    @property
    def active(self) -> bool:
        return self.force_limit_n is not None or self.rate_limit_n_per_s is not None


def discretize(A: np.ndarray, B: np.ndarray, step_s: float) -> tuple[np.ndarray, np.ndarray]:
    """Exact zero-order-hold discretisation: ``Phi = e^{A h}``, ``Gamma = int_0^h e^{A s} ds B``.

    Uses one matrix exponential of ``[[A, B], [0, 0]] h`` (valid for singular ``A``).
    """
    n, m = A.shape[0], B.shape[1]
    block = np.zeros((n + m, n + m))
    block[:n, :n] = A
    block[:n, n:] = B
    e = scipy.linalg.expm(block * step_s)
    return e[:n, :n], e[:n, n:]


_LIFTED: dict = {}


class LiftedPlant:
    """The exact maps over one control period, for states and for plant-rate outputs.

    Parameters
    ----------
    plant : Model
    loop : LoopSettings
    outputs : sequence of str
        Outputs to reconstruct at the plant rate.
    """

    def __init__(self, plant: Model, loop: LoopSettings, outputs: Sequence[str]):
        n, N = plant.n_states, loop.steps_per_period
        r = loop.delay_steps % N
        idx = []
        for name in outputs:
            if name not in plant.output_names:
                raise unknown_name_error("output", name, plant.output_names, f"model '{plant.name}'")
            idx.append(plant.output_names.index(name))
        C, D_u, D_w = plant.C[idx], plant.D_u[idx], plant.D_w[idx]
        phi, gamma = discretize(plant.A, np.column_stack([plant.B_u, plant.B_w]), loop.plant_step_s)
        self.phi_step, self.gamma_u_step, self.gamma_w_step = phi, gamma[:, 0], gamma[:, 1]
        powers = [np.eye(n)]
        for _ in range(N):
            powers.append(powers[-1] @ phi)
        P = np.array([p @ self.gamma_u_step for p in powers[:N]])  # P[m] = Phi^m Gamma_u
        Q = np.array([p @ self.gamma_w_step for p in powers[:N]])
        self.phi_period = powers[N]
        self.g_old = P[N - 1 - np.arange(r)].sum(axis=0) if r else np.zeros(n)
        self.g_new = P[N - 1 - np.arange(r, N)].sum(axis=0)
        self.g_road = Q[::-1].T.copy()  # column l: Phi^(N-1-l) Gamma_w
        p = len(idx)
        # Output y_i (step i of the period) = C Phi^i x_k + (effects of the commands and road samples
        # before step i) + the feedthroughs at step i; all closed forms of cumulative sums of C P[m].
        out_state = np.einsum("pn,inm->ipm", C, np.array(powers[:N]))
        cp = np.vstack([np.zeros((1, p)), np.cumsum(P @ C.T, axis=0)])  # cp[m] = sum_{j<m} C P[j]
        i = np.arange(N)
        out_old = cp[i] - cp[i - np.minimum(i, r)] + np.outer(i < r, D_u)
        out_new = cp[np.maximum(i - r, 0)] + np.outer(i >= r, D_u)
        cq = Q @ C.T  # (N, p): C Phi^m Gamma_w
        lag = i[:, None] - 1 - i[None, :]  # step i feels road sample l < i through Phi^(i-1-l)
        out_road = np.where((lag >= 0)[:, None, :], cq[np.clip(lag, 0, None)].transpose(0, 2, 1), 0.0)
        out_road[i, :, i] = D_w
        # output_maps[j]: (n + 2 + N, N); the row [x_k, u_old_k, u_new_k, w_[k]] of period k times it gives
        # output j at the N plant steps of the period
        maps = np.concatenate([out_state, out_old[:, :, None], out_new[:, :, None], out_road], axis=2)
        self.output_maps = np.ascontiguousarray(maps.transpose(1, 2, 0))
        self.outputs = tuple(outputs)
        self.n_states, self.steps, self.delay_periods, self.delay_remainder = n, N, loop.delay_steps // N, r
        self.period_s = loop.control_period_s

    @classmethod
    def of(cls, plant: Model, loop: LoopSettings, outputs: Sequence[str]) -> LiftedPlant:
        """The lifted maps, made once per plant, loop and outputs (a small cache: sweeps and studies repeat them)."""
        key = (
            plant.state_names,
            plant.output_names,
            loop,
            tuple(outputs),
            *(np.asarray(a).tobytes() for a in (plant.A, plant.B_u, plant.B_w, plant.C, plant.D_u, plant.D_w)),
        )
        lifted = _LIFTED.pop(key, None) or cls(plant, loop, outputs)
        _LIFTED[key] = lifted  # most recent last
        while len(_LIFTED) > 16:
            del _LIFTED[next(iter(_LIFTED))]
        return lifted

    def closed_loop_matrix(self, gain: np.ndarray) -> np.ndarray:
        """Control-rate transition of ``[x_k, u_{k-1}, ..., u_{k-q-1}]`` under ``u_k = -K x_k``."""
        n, q = self.n_states, self.delay_periods
        m = n + q + 1
        M = np.zeros((m, m))
        M[:n, :n] = self.phi_period
        M[:n, n + q] += self.g_old  # u_{k-q-1}
        if q == 0:
            M[:n, :n] -= np.outer(self.g_new, gain)
        else:
            M[:n, n + q - 1] += self.g_new  # u_{k-q}
        M[n, :n] = -gain  # history shifts: newest first
        for j in range(1, q + 1):
            M[n + j, n + j - 1] = 1.0
        return M


def _recursion_python(lifted, road_force, controller, limits, period_s, progress):
    K = road_force.shape[0]
    n, q = lifted.n_states, lifted.delay_periods
    X = np.empty((K, n))
    U = np.zeros(K)
    x = np.zeros(n)
    previous = 0.0
    bar = _progress_bar(K, progress)
    applied = getattr(controller, "applied", None) if limits.active else None  # told the limited command
    limit = 1e12
    for k in range(K):
        X[k] = x
        u = float(controller.command(k * period_s, x.copy()))
        if not math.isfinite(u):
            raise InputError(f"the controller returned {u!r} at t = {k * period_s:.6g} s")
        u = limits.apply(u, previous, period_s)
        if applied is not None:
            applied(u)
        U[k] = previous = u
        u_old = U[k - q - 1] if k - q - 1 >= 0 else 0.0
        u_new = U[k - q] if k - q >= 0 else 0.0
        x = lifted.phi_period @ x + lifted.g_old * u_old + lifted.g_new * u_new + road_force[k]
        if k % 1000 == 999:
            if not np.all(np.abs(x) < limit):
                raise InputError(
                    f"the closed loop diverged: state magnitude {np.abs(x).max():.3g} at t = {(k + 1) * period_s:.6g} s"
                )
            if bar is not None:
                bar.update(1000)
    if bar is not None:
        bar.close()
    return X, U


def _progress_bar(total, progress):
    if progress is None:
        progress = sys.stderr.isatty()
    if not progress or total < 20_000:
        return None
    from tqdm import tqdm

    return tqdm(total=total, unit="period", desc="simulating", file=sys.stderr, leave=False)


def _compiled_recursion():
    """The compiled recursion of a linear state-feedback loop (:func:`quartercar._kernels.state_feedback_blocks`)."""
    from ._kernels import state_feedback_blocks

    return state_feedback_blocks


@dataclass
class SimulationResult:
    """Signals of one run, recorded at the plant rate.

    Attributes
    ----------
    signals : dict
        Output name -> array [SI units] at ``sample_rate_hz``.
    sample_rate_hz : float
    commands : ndarray
        Command computed at each control instant [N].
    control_rate_hz : float
    transient_s : float
        Start-up time to discard before metrics [s].
    settings : dict
        Everything needed to repeat the run.
    """

    signals: dict
    sample_rate_hz: float
    commands: np.ndarray
    control_rate_hz: float
    transient_s: float = 2.0
    settings: dict = field(default_factory=dict)

    @property
    def n_samples(self) -> int:
        return len(next(iter(self.signals.values())))

    @property
    def time(self) -> np.ndarray:
        """Sample times [s] (made on request; not stored)."""
        return np.arange(self.n_samples) / self.sample_rate_hz

    def steady(self, name: str) -> np.ndarray:
        """The named signal after the transient."""
        start = int(round(self.transient_s * self.sample_rate_hz))
        if start >= self.n_samples:
            raise InputError(
                f"the transient ({self.transient_s:g} s) is as long as the record "
                f"({self.n_samples / self.sample_rate_hz:g} s)"
            )
        return self.signals[name][start:]

    def decimate(self, rate_hz: float, anti_alias: bool = True) -> SimulationResult:
        """Resample to ``rate_hz`` (an integer divisor of the sample rate).

        With ``anti_alias`` a zero-phase FIR low-pass (``scipy.signal.decimate``, Hamming
        window, order 20 per stage, stages of at most 10) removes what would alias; it is flat
        in the pass band (a Chebyshev IIR would ripple by 0.1 dB, 1 % on band RMS). Without,
        every q-th sample is kept (aliasing included, as a plain sampler would).
        """
        from scipy.signal import decimate

        factor = self.sample_rate_hz / rate_hz
        q = int(round(factor))
        if q < 1 or abs(factor - q) > 1e-9 * factor:
            raise InputError(
                f"analysis rate {rate_hz:g} Hz must divide the sample rate {self.sample_rate_hz:g} Hz by a whole number"
            )
        signals = {}
        for name, x in self.signals.items():
            if q == 1:
                signals[name] = x.copy()
            elif anti_alias:
                y = x
                remaining = q
                while remaining > 1:  # scipy recommends stages of at most 13
                    stage = next(s for s in (10, 8, 5, 4, 3, 2, remaining) if remaining % s == 0)
                    y = decimate(y, stage, ftype="fir", zero_phase=True)
                    remaining //= stage
                signals[name] = y
            else:
                signals[name] = x[::q].copy()
        return SimulationResult(
            signals,
            self.sample_rate_hz / q,
            self.commands,
            self.control_rate_hz,
            self.transient_s,
            {**self.settings, "decimated_to_hz": self.sample_rate_hz / q, "anti_alias": anti_alias},
        )

    def psd(self, names=None, segment_s: float | None = None):
        """One-sided Welch PSDs of the recorded signals after the transient.

        Parameters
        ----------
        names : sequence of str, optional
            Signals to estimate; default every recorded one.
        segment_s : float, optional
            Welch segment [s]; default :data:`quartercar.spectra.DEFAULT_SEGMENT_S` (Hann, 50 % overlap).

        Returns
        -------
        Spectrum
            ``frequency_hz`` [Hz] and ``psd[name]`` [unit^2/Hz] (e.g. ``(m/s^2)^2/Hz`` for ``body_acc``,
            see :func:`quartercar.outputs.psd_unit`); integrating it over a band gives the band's mean square.
        """
        from .spectra import DEFAULT_SEGMENT_S, welch_psd

        names = list(self.signals) if names is None else [names] if isinstance(names, str) else list(names)
        for name in names:
            if name not in self.signals:
                raise unknown_name_error("recorded signal", name, self.signals)
        return welch_psd({n: self.steady(n) for n in names}, self.sample_rate_hz, segment_s or DEFAULT_SEGMENT_S)

    def to_frame(self):
        """Signals as a :class:`pandas.DataFrame` indexed by time [s]."""
        import pandas as pd

        return pd.DataFrame(self.signals, index=pd.Index(self.time, name="time_s"))

    def metrics(self, **options):
        """Band RMS values and effort (:func:`quartercar.metrics.time_domain_statistics`)."""
        from .metrics import time_domain_statistics

        return time_domain_statistics(self, **options)


def _segments(w: np.ndarray, N: int) -> np.ndarray:
    """The road as (periods, N): a view when the record holds whole periods, else zero-padded."""
    K = -(-w.size // N)
    if K * N == w.size:
        return w.reshape(K, N)
    segments = np.zeros((K, N))
    segments.reshape(-1)[: w.size] = w
    return segments


def _stored_rows(X: np.ndarray, U: np.ndarray, delay_periods: int, segments: np.ndarray):
    """``fill(a, b, rows)`` for :func:`_reconstruct` from a loop already run: the rows
    ``[x_k, u_old_k, u_new_k, w_[k]]``, with the commands held in period ``k`` ``u_(k-q-1)`` (for the delay
    remainder) and ``u_(k-q)``."""
    n, q = X.shape[1], delay_periods
    held = np.concatenate([np.zeros(q + 1), U])  # held[k] = u_(k-q-1), held[k + 1] = u_(k-q)

    def fill(a: int, b: int, rows: np.ndarray) -> None:
        rows[:, :n] = X[a:b]
        rows[:, n] = held[a:b]
        rows[:, n + 1] = held[a + 1 : b + 1]
        rows[:, n + 2 :] = segments[a:b]

    return fill


_CHUNK = 2048  # periods per block of inputs: a few hundred KiB, which stay in the cache between products


def _reconstruct(
    lifted: list, active: np.ndarray | None, fill, n_periods: int, n_samples: int, divergence: str
) -> dict:
    """Every plant-rate output, a block of periods at a time: one matrix product per output and map.

    ``fill(a, b, rows)`` writes the inputs ``[x_k, u_old_k, u_new_k, w_[k]]`` of periods ``a`` to ``b``
    into ``rows``; output ``j`` at the plant steps of period ``k`` is row ``k`` times the map
    ``lifted[active[k]].output_maps[j]`` (``active``: None for one map). Working in blocks keeps the
    inputs in the cache and makes no array of the record's length but the outputs themselves. A state
    beyond 1e12 (or not finite) raises an :class:`InputError` that starts with ``divergence``.
    """
    K, first = n_periods, lifted[0]
    n, N, p = first.n_states, first.steps, len(first.outputs)
    blocks = np.empty((p, K, N))  # the output signals, in one allocation (cheaper than p of them)
    chunk = _CHUNK if active is None else K  # switched: one block, so that each map's periods are gathered once
    buffer = np.empty((min(chunk, K), n + 2 + N))
    for a in range(0, K, chunk):
        b = min(a + chunk, K)
        rows = buffer[: b - a]
        fill(a, b, rows)
        if not np.all(np.abs(rows[:, :n]) <= 1e12):  # also catches NaN
            raise InputError(f"{divergence}: state magnitude above 1e12 by t = {b * first.period_s:.6g} s")
        if active is None:
            for j in range(p):
                np.matmul(rows, first.output_maps[j], out=blocks[j, a:b])
            continue
        for index, m in enumerate(lifted):
            chosen = np.flatnonzero(active == index)
            if chosen.size:
                inputs = rows[chosen]
                for j in range(p):
                    blocks[j, chosen] = inputs @ m.output_maps[j]
    return {name: blocks[j].reshape(-1)[:n_samples] for j, name in enumerate(first.outputs)}


def _check_road(road: RoadInput, loop: LoopSettings) -> np.ndarray:
    if abs(road.step_s - loop.plant_step_s) > _REL * loop.plant_step_s:
        raise InputError(f"the road is sampled at {road.step_s:g} s but the plant step is {loop.plant_step_s:g} s")
    w = np.asarray(road.velocity, dtype=float)
    bad = np.flatnonzero(~np.isfinite(w))
    if bad.size:
        raise InputError(f"the road velocity is not finite at sample {bad[0]} (t = {bad[0] * road.step_s:.6g} s)")
    return w


def simulate_switched_loop(
    plants: Sequence[Model],
    controller,
    road: RoadInput,
    loop: LoopSettings,
    outputs: Sequence[str] = DAMPER_OUTPUTS,
    transient_s: float = 2.0,
    progress: bool | None = False,
    settings: dict | None = None,
) -> SimulationResult:
    """The sampled-data loop for a controller that switches between linear plants (semi-active dampers).

    Parameters
    ----------
    plants : sequence of Model
        One plant per level, all with the same states (e.g. one per damper coefficient).
    controller
        ``reset(plants, control_period_s)`` and ``command(time_s, state) -> int`` (the level for the
        next period, held; the state is continuous across switches); optional ``initial_level``,
        in force until the first choice takes effect.
    road, loop, outputs, transient_s, progress, settings
        As in :func:`simulate_loop`. The delay must be a whole number of control periods.

    Returns
    -------
    SimulationResult
        ``commands`` holds the level index chosen at each control instant.
    """
    w = _check_road(road, loop)
    if loop.delay_steps % loop.steps_per_period:
        raise InputError(
            f"a switched (semi-active) loop needs a delay of whole control periods; got "
            f"{loop.delay_s:g} s with a period of {loop.control_period_s:g} s"
        )
    names = plants[0].state_names
    for plant in plants[1:]:
        if plant.state_names != names:
            raise InputError("all plants of a switched loop need the same states")
    lifted = [LiftedPlant.of(plant, loop, outputs) for plant in plants]
    N = lifted[0].steps
    segments = _segments(w, N)
    K = segments.shape[0]
    period = loop.control_period_s
    q = loop.delay_steps // N
    controller.reset(list(plants), period)
    initial = int(getattr(controller, "initial_level", 0))  # in force until the first choice arrives
    X = np.empty((K, len(names)))
    levels = np.zeros(K, dtype=int)
    active = np.zeros(K, dtype=int)
    x = np.zeros(len(names))
    bar = _progress_bar(K, progress)
    for k in range(K):
        X[k] = x
        level = int(controller.command(k * period, x.copy()))
        if not 0 <= level < len(plants):
            raise InputError(
                f"the controller chose level {level} at t = {k * period:.6g} s; there are {len(plants)} plants"
            )
        levels[k] = level
        active[k] = levels[k - q] if k >= q else initial  # a choice takes effect q periods later
        maps = lifted[active[k]]
        x = maps.phi_period @ x + maps.g_road @ segments[k]
        if bar is not None and k % 1000 == 999:
            bar.update(1000)
    if bar is not None:
        bar.close()
    fill = _stored_rows(X, np.zeros(K), 0, segments)
    signals = _reconstruct(lifted, active, fill, K, w.size, "the switched loop diverged")
    return SimulationResult(
        signals, 1.0 / loop.plant_step_s, levels.astype(float), loop.control_rate_hz, transient_s, dict(settings or {})
    )


def simulate_loop(
    plant: Model,
    controller,
    road: RoadInput,
    loop: LoopSettings,
    outputs: Sequence[str] = DEFAULT_OUTPUTS,
    limits: ActuatorLimits | None = None,
    transient_s: float = 2.0,
    progress: bool | None = False,
    settings: dict | None = None,
) -> SimulationResult:
    """Run the sampled-data loop over the whole road record.

    Parameters
    ----------
    plant : Model
        The continuous plant (with the actuator state when it has one).
    controller : Controller
        See :mod:`quartercar.control.base`.
    road : RoadInput
        Held road velocity; its step must equal ``loop.plant_step_s``.
    loop : LoopSettings
    outputs : sequence of str
        Outputs recorded at the plant rate.
    limits : ActuatorLimits, optional
    transient_s : float
        Kept with the result for the metrics [s].
    progress : bool or None
        Progress bar on stderr (None: only when stderr is a terminal; Python controllers only).

    Returns
    -------
    SimulationResult

    Raises
    ------
    InputError
        For a road with non-finite values or another step, an unstable linear closed loop
        (with its discrete poles), or a diverging nonlinear one.
    """
    limits = limits or ActuatorLimits()
    w = _check_road(road, loop)
    for name in ("reset", "command"):
        if not callable(getattr(controller, name, None)):
            raise InputError(f"the controller {controller!r} has no {name}() method; see quartercar.control.base")
    lifted = LiftedPlant.of(plant, loop, outputs)
    N = lifted.steps
    n_samples = w.size
    segments = _segments(w, N)
    K = segments.shape[0]
    period = loop.control_period_s
    controller.reset(plant, period)
    if callable(getattr(controller, "set_road", None)):
        controller.set_road(road, loop.plant_step_s)  # controllers with road preview
    gain = controller.linear_gain() if callable(getattr(controller, "linear_gain", None)) else None
    if gain is not None:
        gain = np.asarray(gain, dtype=float)
        z = np.linalg.eigvals(lifted.closed_loop_matrix(gain))
        worst = z[np.argmax(np.abs(z))]
        if abs(worst) >= 1.0 and not limits.active:
            raise InputError(
                f"the closed loop is unstable at {loop.control_rate_hz:g} Hz with delay {loop.delay_s:g} s: "
                f"discrete pole {worst.real:.4f}{worst.imag:+.4f}j has |z| = {abs(worst):.4f} >= 1 "
                f"(growth x{abs(worst) ** (1 / period):.3g} per second); raise the control rate, reduce the delay "
                "or the gains"
            )
        U, x, recursion = np.empty(K), np.zeros(lifted.n_states), _compiled_recursion()
        args = (lifted.phi_period, lifted.g_old, lifted.g_new)
        limit_args = (
            gain,
            lifted.delay_periods,
            limits.force_limit_n or 0.0,
            (limits.rate_limit_n_per_s or 0.0) * period,
        )
        g_road, road_force = np.ascontiguousarray(lifted.g_road.T), np.empty((min(_CHUNK, K), lifted.n_states))

        def fill(a: int, b: int, rows: np.ndarray) -> None:  # the loop runs block by block, as it is rebuilt
            force = road_force[: b - a]
            np.matmul(segments[a:b], g_road, out=force)
            recursion(*args, force, *limit_args, a, x, U, rows)
            rows[:, -N:] = segments[a:b]

        divergence = "the closed loop diverged (saturated loop with unstable linear part)"
    else:
        road_force = segments @ lifted.g_road.T
        compiled = getattr(controller, "run_compiled", None)
        loop_result = compiled(lifted, road_force, limits) if callable(compiled) else None
        if loop_result is not None:  # the controller ran the whole loop compiled (the bounded MPC, the LQG)
            X, U = loop_result
        else:
            X, U = _recursion_python(lifted, road_force, controller, limits, period, progress)
        del road_force  # control-rate data no longer needed: keep the peak memory near the outputs
        fill, divergence = _stored_rows(X, U, lifted.delay_periods, segments), "the closed loop diverged"
    signals = _reconstruct([lifted], None, fill, K, n_samples, divergence)
    return SimulationResult(
        signals, 1.0 / loop.plant_step_s, U, loop.control_rate_hz, transient_s, dict(settings or {})
    )
