"""The whole car in time (``docs/model.md``, "The whole car"): four wheels on two synthesised tracks, the rear a
wheelbase behind, through the car's continuous loop (passive or its LQR) or its digital loop (four held forces),
discretised exactly per plant step.

The tracks come from :func:`~quartercar.road.tracks.two_tracks` (the coherence model's ``gamma`` per frequency);
the rear wheels read their side's track ``L / v`` later (a spectral delay over the record, exact for any delay,
the record taken as periodic: its first ``L / v`` is start-up and is dropped with the transient). The road
velocities are held over each step, as the corner's engine holds them, and the loop is advanced exactly,
``x_(k+1) = Phi x_k + Gamma w_k`` (``[[Phi, Gamma], [0, I]] = expm([[A, B_w], [0, 0]] h)``), in a compiled loop
that records the states, the outputs following per block of steps as one matrix product.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import scipy.fft
import scipy.linalg
from numba import njit

from ..control.car_law import as_law
from ..errors import InputError
from ..model.car import CORNERS
from ..model.statespace import Model
from ..road.synthesis import enveloped
from ..road.tracks import lateral_tracks, per_wheel, resolve_coherence, two_tracks

__all__ = ["CarRun", "car_tracks", "run_car", "simulate_car", "read_later"]


@njit(cache=True)
def _affine(a, x, b, u, out):  # pragma: no cover - compiled
    """``out = a x + b u`` without allocating."""
    for i in range(a.shape[0]):
        total = 0.0
        for j in range(a.shape[1]):
            total += a[i, j] * x[j]
        for j in range(b.shape[1]):
            total += b[i, j] * u[j]
        out[i] = total


@njit(cache=True)
def _advance(  # pragma: no cover - compiled
    phi, gamma, law, taps, line, steps, shift, start, w, x, xi, last, mean, held, states, inputs
):
    """Plant steps ``start ..`` of the loop: every ``steps`` the law samples ``m = M_x x + M_u u_held + M_w w_mean +
    noise`` (the forces ``last`` in force just before, the roads' ``mean`` over the period), commands ``C_c xi + D_c
    m + sum_i F_i p_(k-i)`` into ``held``, puts its preview signal ``p = C_p xi + D_p m`` into the delay line
    ``line`` (a ring, ``line[k % L] = p_k``) and updates ``xi <- A_c xi + B_c m + E_c c``; each command applies from
    ``shift`` steps later (none without forces: ``D_c`` has no rows); each step's state and inputs ``[u, w]`` are
    recorded (the outputs follow from them in one product), ``x <- Phi x + Gamma [u, w]``."""
    a_c, b_c, c_c, d_c, e_c, m_x, m_u, m_w, c_p, d_p, noise = law
    m, lags = d_c.shape[0], taps.shape[0]
    new = np.empty(phi.shape[0])
    measured, own, signal = np.empty(m_x.shape[0]), np.empty(xi.shape[0]), np.empty(d_p.shape[0])
    for k in range(w.shape[0]):
        step = start + k
        if m and step % steps == 0:
            period = step // steps
            _affine(m_x, x, m_u, last, measured)
            for i in range(measured.size):
                total = noise[period, i]
                for j in range(m_w.shape[1]):
                    total += m_w[i, j] * mean[j]
                measured[i] += total
            mean[:] = 0.0
            _affine(c_c, xi, d_c, measured, held[period])
            for lag in range(1, min(lags, period) + 1):
                past = line[(period - lag) % lags]
                for i in range(m):
                    total = 0.0
                    for j in range(past.size):
                        total += taps[lag - 1, i, j] * past[j]
                    held[period, i] += total
            if lags:
                _affine(c_p, xi, d_p, measured, signal)
                line[period % lags] = signal
            _affine(a_c, xi, b_c, measured, own)
            for i in range(own.size):
                for j in range(m):
                    own[i] += e_c[i, j] * held[period, j]
            xi[:] = own
        if m and step >= shift:
            inputs[k, :m] = held[(step - shift) // steps]
        else:
            inputs[k, :m] = 0.0
        inputs[k, m:] = w[k]
        mean += w[k] / steps  # the roads' mean over the period, read at its end
        last[:] = inputs[k, :m]
        states[k] = x
        _affine(phi, x, gamma, inputs[k], new)
        x[:] = new
    return x


#: Plant steps per block of recorded states (the outputs of a block are one matrix product).
BLOCK = 1 << 16


class CarRun:
    """A time-domain run of the car: ``signals[name]`` per plant step after the start-up, ``step_s`` [s], the
    roads ``roads`` (wheel -> velocity [m/s])."""

    def __init__(self, signals: dict[str, np.ndarray], roads: dict[str, np.ndarray], step_s: float):
        self.signals, self.roads, self.step_s = signals, roads, step_s

    @property
    def sample_rate_hz(self) -> float:
        return 1.0 / self.step_s


def read_later(velocity: np.ndarray, delay_s: float, step_s: float) -> np.ndarray:
    """A held road velocity record read ``delay_s`` later, at rest before it starts: the displacement (piecewise
    linear between the steps) interpolated at ``t - delay``, exact for a surface or an event (not periodic)."""
    z = np.concatenate([[0.0], np.cumsum(velocity) * step_s])
    t = np.arange(z.size) * step_s
    return np.diff(np.interp(t - delay_s, t, z, left=0.0)) / step_s


def delayed(velocity: np.ndarray, delay_s: float, step_s: float) -> np.ndarray:
    """The record ``delay_s`` later, ``w(t - delay)``: a spectral delay of the periodic record (any delay)."""
    spectrum = np.fft.rfft(velocity)
    f = np.fft.rfftfreq(velocity.size, step_s)
    return np.fft.irfft(spectrum * np.exp(-2j * math.pi * f * delay_s), velocity.size)


def run_car(
    model: Model,
    roads: np.ndarray,
    step_s: float,
    outputs,
    law=None,
    steps_per_period: int = 1,
    delay_steps: int = 0,
    noise_seed: int = 2,
) -> dict[str, np.ndarray]:
    """``outputs`` of ``model`` (the car's plant or a continuous loop) per plant step ``step_s`` [s] from rest, under
    the road velocities ``roads`` ``(steps, 4)`` [m/s] (fl, fr, rl, rr, held per step); with ``law`` (a
    :class:`~quartercar.control.car_law.CarLaw`, or a gain ``K`` for ``c_k = -K x(t_k)``) the digital law every
    ``steps_per_period`` steps, each force holding its command from ``delay_steps`` later (the loop of
    :mod:`quartercar.analysis.car_sampled`), its samples' noise drawn from ``noise_seed``."""
    law = as_law(law)
    inputs = model.B_w if law is None else np.column_stack([model.B_u, model.B_w])
    n, m = model.A.shape[0], inputs.shape[1]
    block = np.zeros((n + m, n + m))
    block[:n, :n], block[:n, n:] = model.A, inputs
    exponential = scipy.linalg.expm(block * step_s)
    index = [model.output_names.index(name) for name in outputs]
    c = model.C[index]
    d = model.D_w[index] if law is None else np.column_stack([model.D_u, model.D_w])[index]
    phi, gamma = np.ascontiguousarray(exponential[:n, :n]), np.ascontiguousarray(exponential[:n, n:])
    total, x = roads.shape[0], np.zeros(n)
    periods = total // steps_per_period + 1
    n_roads = roads.shape[1]
    if law is None:
        empty = np.zeros((0, 0))
        given: tuple = (empty,) * 5 + (np.zeros((0, n)), empty, np.zeros((0, n_roads)), empty, empty)
        given += (np.zeros((periods, 0)),)
        taps = np.zeros((0, 0, 0))
    else:
        n_m = law.noise_rms.size
        noise = np.random.default_rng(noise_seed).standard_normal((periods, n_m)) * law.noise_rms
        m_w = law.measured_roads if law.measured_roads is not None else np.zeros((n_m, n_roads))
        no_preview = (np.zeros((0, law.n_states)), np.zeros((0, n_m)), np.zeros((0, law.n_commands, 0)))
        c_p, d_p, taps = law.preview if law.preview is not None else no_preview
        e_c = law.remembered if law.remembered is not None else np.zeros((law.n_states, law.n_commands))
        given = (law.A, law.B, law.C, law.D, e_c, law.measured_states, law.measured_command, m_w, c_p, d_p, noise)
    matrices = tuple(np.ascontiguousarray(a, dtype=float) for a in given)
    taps = np.ascontiguousarray(taps, dtype=float)
    forces = matrices[3].shape[0]
    xi, last, mean = np.zeros(matrices[0].shape[0]), np.zeros(forces), np.zeros(n_roads)
    held = np.zeros((periods, forces))
    line = np.zeros((max(taps.shape[0], 1), matrices[9].shape[0]))
    states, inputs = np.empty((min(BLOCK, total), n)), np.empty((min(BLOCK, total), m))
    out = np.empty((len(index), total))
    for start in range(0, total, BLOCK):
        w = np.ascontiguousarray(roads[start : start + BLOCK])
        k = w.shape[0]
        loop = (steps_per_period, delay_steps, start)
        _advance(phi, gamma, matrices, taps, line, *loop, w, x, xi, last, mean, held, states[:k], inputs[:k])
        if not np.all(np.abs(x) < 1e12):  # the corner's engine's bound (engine.loop)
            raise InputError(
                f"the car's loop diverged: state magnitude above 1e12 by t = {(start + k) * step_s:.6g} s (an unstable "
                "loop: raise the control rate, reduce the delay or the gains)"
            )
        out[:, start : start + k] = c @ states[:k].T + d @ inputs[:k].T
    return dict(zip(outputs, out))


def car_tracks(wheels, coherence, car, n_steps: int, step_s: float, seed: int) -> dict[str, np.ndarray]:
    """The four wheels' road velocities [m/s] per plant step (periodic records of ``n_steps``): the tracks of the
    front wheels (:func:`~quartercar.road.tracks.two_tracks`), or with a rear track of another width and a
    coherence of the distance (isotropic, Ammon) four tracks at their own lateral places
    (:func:`~quartercar.road.tracks.lateral_tracks`); the rear ones read ``L / v`` later, each wheel through its own
    tire's enveloping (``wheels``: one roughness per wheel)."""
    coherence = resolve_coherence(coherence)
    delay = car.wheelbase / wheels[0].speed_mps
    same = all(r is wheels[0] for r in wheels)
    road = wheels[0] if same else dataclasses.replace(wheels[0], envelope=None)  # enveloped per wheel after
    if car.track_rear != car.track_front and coherence in ("isotropic", "ammon"):
        places = [car.position(c)[1] for c in CORNERS]
        tracks = dict(zip(CORNERS, lateral_tracks(road, coherence, places, n_steps, step_s, seed)))
    else:
        left, right = two_tracks(road, coherence, car.track_front, n_steps, step_s, seed)
        tracks = {"fl": left, "fr": right, "rl": left, "rr": right}
    roads = {c: delayed(tracks[c], delay, step_s) if c[0] == "r" else tracks[c] for c in CORNERS}
    return roads if same else {c: enveloped(roads[c], r, step_s) for c, r in zip(CORNERS, wheels)}


def simulate_car(
    model: Model,
    car,
    roughness,
    coherence,
    duration_s: float,
    step_s: float,
    seed: int,
    outputs,
    start_up_s: float = 2.0,
    law=None,
    steps_per_period: int = 1,
    delay_steps: int = 0,
    noise_seed: int = 2,
) -> CarRun:
    """:func:`run_car` on two synthesised tracks of the random road ``roughness`` (or one per wheel: each tire's
    enveloping of the same tracks), the rear a wheelbase behind: ``duration_s`` [s] after ``start_up_s`` plus the
    wheelbase's delay."""
    wheels = per_wheel(roughness, 4)
    delay = car.wheelbase / wheels[0].speed_mps
    skip = int(math.ceil((start_up_s + delay) / step_s))
    n_steps = int(round(duration_s / step_s)) + skip
    periodic = scipy.fft.next_fast_len(n_steps, real=True)  # the tracks' FFTs at a length that factors well
    roads = car_tracks(wheels, coherence, car, periodic, step_s, seed)
    roads = {wheel: velocity[:n_steps] for wheel, velocity in roads.items()}
    w = np.column_stack([roads[c] for c in ("fl", "fr", "rl", "rr")])
    run = run_car(model, w, step_s, outputs, law, steps_per_period, delay_steps, noise_seed)
    signals = {name: signal[skip:] for name, signal in run.items()}
    return CarRun(signals, {k: v[skip:] for k, v in roads.items()}, step_s)
