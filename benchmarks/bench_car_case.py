"""Speed of the whole car as a case (issue: the whole car, its speed targets), in one run:

* the exact band table of a fresh ``c-class-car`` HFM-RB case with the LQR and first-order actuators at 1 kHz
  (the car's harmonic form of the digital loop): target under 1 s; against the same table from a 100 s simulation;
* ``quartercar bands --vehicle car --model hfm-rb --controller passive,lqr --actuator first-order``, the whole
  command in a new process: target under 4 s, beside ``quartercar --help`` (the interpreter and imports alone);
* 100 s at 10 kHz of that digital loop in time: target under 2 s; its loop against a compiled per-step loop of the
  same car that does what a first implementation would (numba, numpy's products per step for the state and the
  outputs), the same signals to rounding.

Run: python benchmarks/bench_car_case.py
"""

from __future__ import annotations

import subprocess
import sys
import time
import warnings

import numpy as np
from _timing import best_of
from numba import njit

from quartercar import Case
from quartercar.specs import ActuatorSpec, LqrSpec
from quartercar.specs.run import RunSpec


@njit(cache=True)
def _naive(phi, gamma, c, d, law, steps, w):  # pragma: no cover - compiled
    """The obvious compiled loop: ``u`` from ``law @ x`` at each control instant, ``y = c @ x + d @ [u, w]``,
    ``x = phi @ x + gamma @ [u, w]`` with numpy's products (a new array per step)."""
    x = np.zeros(phi.shape[0])
    out = np.empty((w.shape[0], c.shape[0]))
    u = np.zeros(law.shape[0])
    for k in range(w.shape[0]):
        if k % steps == 0:
            u = law @ x
        inputs = np.concatenate((u, w[k]))
        out[k] = c @ x + d @ inputs
        x = phi @ x + gamma @ inputs
    return out


def main() -> None:
    warnings.simplefilter("ignore")
    specs = {"controller": LqrSpec(), "actuator": ActuatorSpec("first-order")}
    Case("lfm", vehicle="car", **specs).bands()  # imports and compiled kernels, once
    start = time.perf_counter()
    case = Case("hfm-rb", vehicle="car", **specs).with_value("model.parameters.sprung_mass", 1201.0)  # nothing cached
    stats = case.bands()
    fresh = time.perf_counter() - start
    print(f"fresh c-class-car HFM-RB, LQR + first-order, exact sampled band table: {fresh:.2f} s (target < 1 s)")
    start = time.perf_counter()
    timed = case.replace(run=RunSpec(duration_s=100.0)).bands("time")  # the obvious route: simulate and Welch
    simulated = time.perf_counter() - start
    print(
        f"  the same table from a 100 s simulation at the 0.1 ms step: {simulated:.2f} s, "
        f"ratio x{simulated / fresh:.0f}"
        f" (seat_acc 50-500 Hz exact {stats.value('50-500', 'seat_acc'):.4f}, simulated "
        f"{timed.value('50-500', 'seat_acc'):.4f} m/s^2)"
    )

    command = [sys.executable, "-m", "quartercar.cli", "bands", "--vehicle", "car", "--model", "hfm-rb"]
    command += ["--controller", "passive,lqr", "--actuator", "first-order"]
    cli = best_of(lambda: subprocess.run(command, check=True, capture_output=True), repeat=3)
    bare = best_of(lambda: subprocess.run([sys.executable, "-m", "quartercar.cli", "--help"], capture_output=True), 3)
    print(f"quartercar bands --vehicle car ... passive,lqr: {cli:.2f} s (target < 4 s; --help alone {bare:.2f} s)")

    run = case.replace(run=RunSpec(duration_s=100.0), loop=case.loop.replace(plant_step_s=1e-4))
    run.simulate()  # the tracks' FFT plans and the compiled loop, once
    ours = best_of(run.simulate, repeat=3)
    print(f"100 s at 10 kHz in time (tracks, wheelbase delay, digital LQR, actuators): {ours:.2f} s (target < 2 s)")

    from quartercar.car_case import car_gain
    from quartercar.car_run import car_outputs
    from quartercar.engine.car import run_car

    plant, names = run.plant(), car_outputs(run)
    n = plant.n_states
    block = np.zeros((n + 8, n + 8))
    block[:n, :n], block[:n, n:] = plant.A, np.column_stack([plant.B_u, plant.B_w])
    import scipy.linalg

    e = scipy.linalg.expm(block * 1e-4)
    index = [plant.output_names.index(o) for o in names]
    phi, gamma, c = e[:n, :n].copy(), e[:n, n:].copy(), plant.C[index].copy()
    d = np.column_stack([plant.D_u, plant.D_w])[index].copy()
    gain, steps = car_gain(run), run.loop.steps_per_period
    w = np.random.default_rng(1).standard_normal((1_000_000, 4)) * 1e-3
    _naive(phi, gamma, c, d, -gain, steps, w[:10])  # compile
    engine = best_of(lambda: run_car(plant, w, 1e-4, names, gain, steps), repeat=3)
    naive = best_of(lambda: _naive(phi, gamma, c, d, -gain, steps, w), repeat=3)
    ours = np.array(list(run_car(plant, w, 1e-4, names, gain, steps).values())).T
    agree = np.max(np.abs(_naive(phi, gamma, c, d, -gain, steps, w) - ours)) / np.max(np.abs(ours))
    print(
        f"  the loop on 1e6 steps with {len(names)} outputs: ours {engine:.2f} s (states per step, outputs per block "
        f"as one product), the obvious compiled loop {naive:.2f} s, ratio x{naive / engine:.1f} (the same signals "
        f"to {agree:.1e} of their largest)"
    )


if __name__ == "__main__":
    main()
