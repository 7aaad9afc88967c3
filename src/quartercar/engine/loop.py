r"""The sampled-data engine (``docs/model.md``, "The sampled-data engine"): continuous plant, digital controller.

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

.. math:: x_{k+1} = \Phi^N x_k + g_{old} u_{k-q-1} + g_{new} u_{k-q} + G_w w_{[k]},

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

import numpy as np

from ..errors import InputError
from ..model.outputs import DAMPER_OUTPUTS, DEFAULT_OUTPUTS
from ..model.statespace import Model
from ..road.record import RoadInput
from ..specs.base import REL
from ..specs.run import LoopSettings
from .lifted import LiftedPlant
from .limits import ActuatorLimits
from .result import SimulationResult

__all__ = ["simulate_switched_loop", "simulate_loop"]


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
    """The compiled recursion of a linear state-feedback loop
    (:func:`quartercar.engine.kernels.state_feedback_blocks`)."""
    from .kernels import state_feedback_blocks

    return state_feedback_blocks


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
    if abs(road.step_s - loop.plant_step_s) > REL * loop.plant_step_s:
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
        See :class:`~quartercar.control.Controller`.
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
    if callable(getattr(controller, "set_road_force", None)):  # controllers with road preview
        controller.set_road_force(segments @ lifted.g_road.T)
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
    noise = dict(getattr(controller, "sensor_noise", None) or {})
    return SimulationResult(
        signals, 1.0 / loop.plant_step_s, U, loop.control_rate_hz, transient_s, dict(settings or {}), noise
    )
