"""Speed of the sampled-data engine and of the time-domain band metrics (one run, ratios).

Case: 100 s of HFM-RB with the 300/(s+300) actuator and LQR at 1 kHz (1 000 000 plant steps of
0.1 ms), recording body_acc, susp_defl, tire_load and force at 10 kHz.

Baselines, measured in the same run on the same exact discrete matrices:
* a straightforward per-step Python loop (x = Phi x + Gamma_u u + Gamma_w w, outputs every step);
* scipy.signal.dlsim on the open loop (passive: dlsim cannot close a sampled loop).

The engine target is < 30 ms for the 100 s run and the whole ``Case.simulate`` (road synthesis
included, same four outputs) >= 150x the per-step loop that also draws its road.

Also: band metrics of the 1 000 000-sample record against scipy.signal.welch + band sums,
and the peak memory of a run against the size of its requested outputs.

Run: python benchmarks/bench_engine.py [--quick]
"""

from __future__ import annotations

import sys
import tracemalloc

import numpy as np
import scipy.signal
from _timing import best_of

from quartercar import build_model
from quartercar.control import PassiveController, StateFeedbackController, design_lqr
from quartercar.engine.lifted import discretize
from quartercar.engine.loop import simulate_loop
from quartercar.metrics.statistics import time_domain_statistics
from quartercar.model.actuators import with_first_order_lag
from quartercar.road.roughness import RoadRoughness
from quartercar.road.synthesis import white_velocity_road
from quartercar.specs.run import LoopSettings

OUTPUTS = ["body_acc", "susp_defl", "tire_load", "force"]


def per_step_loop(plant, gain, w, N):
    phi, gamma = discretize(plant.A, np.column_stack([plant.B_u, plant.B_w]), 1e-4)
    gu, gw = gamma[:, 0], gamma[:, 1]
    idx = [plant.output_names.index(o) for o in OUTPUTS]
    C, Du, Dw = plant.C[idx], plant.D_u[idx], plant.D_w[idx]
    x = np.zeros(plant.n_states)
    y = np.empty((len(idx), w.size))
    u = 0.0
    for j in range(w.size):
        if j % N == 0:
            u = -gain @ x
        y[:, j] = C @ x + Du * u + Dw * w[j]
        x = phi @ x + gu * u + gw * w[j]
    return y


def per_step_with_road(plant, gain, roughness, n, seed, N):
    """The plain baseline of a whole run: the road drawn by its recursion and the plant stepped, per step."""
    phi, gamma = discretize(plant.A, np.column_stack([plant.B_u, plant.B_w]), 1e-4)
    gu, gw = gamma[:, 0], gamma[:, 1]
    idx = [plant.output_names.index(o) for o in OUTPUTS]
    C, Du, Dw = plant.C[idx], plant.D_u[idx], plant.D_w[idx]
    e = np.random.default_rng(seed).standard_normal(n + 1)
    w0, beta2 = roughness.cutoff_rad_s, roughness.velocity_psd / 2.0
    a = np.exp(-w0 * 1e-4)
    s = np.sqrt(beta2 * (1 - a * a) / (2 * w0))
    z = e[0] * np.sqrt(beta2 / (2 * w0))
    x = np.zeros(plant.n_states)
    y = np.empty((len(idx), n))
    u = 0.0
    for j in range(n):
        z_next = a * z + s * e[j + 1]
        w = (z_next - z) / 1e-4
        z = z_next
        if j % N == 0:
            u = -gain @ x
        y[:, j] = C @ x + Du * u + Dw * w
        x = phi @ x + gu * u + gw * w
    return y


def main(quick: bool = False):
    duration = 10.0 if quick else 100.0
    n = int(duration / 1e-4)
    model = build_model("hfm-rb")
    plant = with_first_order_lag(model)
    design = design_lqr(model)
    road = white_velocity_road(RoadRoughness.from_class("C", 20.0), n, 1e-4, seed=1)
    loop = LoopSettings(1000.0)
    controller = StateFeedbackController(design.feedback)
    simulate_loop(plant, controller, road, loop, OUTPUTS)  # compile (cached on disk afterwards)

    t_engine = best_of(lambda: simulate_loop(plant, controller, road, loop, OUTPUTS), 5)
    t_passive = best_of(lambda: simulate_loop(plant, PassiveController(), road, loop, OUTPUTS), 5)
    gain = design.feedback.aligned(plant.state_names)
    t_loop = best_of(lambda: per_step_loop(plant, gain, road.velocity, loop.steps_per_period), 1)
    phi, gamma = discretize(plant.A, plant.B_w[:, None], 1e-4)
    idx = [plant.output_names.index(o) for o in OUTPUTS]
    dsys = (phi, gamma, plant.C[idx], plant.D_w[idx][:, None], 1e-4)
    t_dlsim = best_of(lambda: scipy.signal.dlsim(dsys, road.velocity), 1)

    reference = per_step_loop(plant, gain, road.velocity[:20_000], loop.steps_per_period)
    check = simulate_loop(plant, controller, type(road)(road.velocity[:20_000], 1e-4, {}), loop, OUTPUTS)
    err = max(np.abs(check.signals[o] - reference[i]).max() / np.abs(reference[i]).max() for i, o in enumerate(OUTPUTS))

    from quartercar import Case
    from quartercar.specs.controllers import LqrSpec
    from quartercar.specs.run import ActuatorSpec, RunSpec

    run = RunSpec(duration, 2.0, 1, outputs=tuple(OUTPUTS))  # the baseline's outputs: the same work
    case = Case("hfm-rb", actuator=ActuatorSpec("first-order"), controller=LqrSpec(), run=run)
    case.simulate()
    t_case = best_of(lambda: case.simulate(), 5)
    t_road = best_of(case.road_input, 5)
    t_road_loop = best_of(lambda: per_step_with_road(plant, gain, case.roughness, n, 1, loop.steps_per_period), 1)

    result = simulate_loop(plant, controller, road, loop, OUTPUTS)
    t_metrics = best_of(lambda: time_domain_statistics(result), 5)

    def scipy_metrics():
        steady = {o: result.steady(o) for o in ("body_acc", "susp_defl", "tire_load")}
        data = np.vstack(list(steady.values()))
        f, p = scipy.signal.welch(data, fs=1e4, nperseg=min(2**17, 2 ** int(np.log2(data.shape[1] / 4))))
        return [np.sum(p[:, (f >= a) & (f <= b)], axis=1) for a, b in ((0, 20), (20, 50), (50, 500))]

    t_scipy_metrics = best_of(scipy_metrics, 3)

    tracemalloc.start()
    simulate_loop(plant, controller, road, loop, OUTPUTS)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    output_bytes = len(OUTPUTS) * n * 8

    print(f"case: {duration:g} s HFM-RB + actuator lag, LQR at 1 kHz, {n} plant steps, 4 outputs at 10 kHz")
    print(f"engine (LQR, compiled)        {t_engine * 1e3:9.1f} ms   (target < 30 ms; road synthesis apart)")
    print(f"engine (passive)              {t_passive * 1e3:9.1f} ms")
    print(f"per-step Python loop          {t_loop * 1e3:9.1f} ms   ratio {t_loop / t_engine:7.0f}x")
    print(
        f"scipy.signal.dlsim (open loop){t_dlsim * 1e3:9.1f} ms   ratio {t_dlsim / t_engine:7.1f}x (vs LQR engine), "
        f"{t_dlsim / t_passive:.1f}x (vs passive engine)"
    )
    print(f"engine vs per-step loop: max relative difference {err:.1e} (first 2 s)")
    print(
        f"whole case.simulate(), road included   {t_case * 1e3:9.1f} ms (road synthesis {t_road * 1e3:.1f} ms); "
        f"per-step loop drawing its road {t_road_loop * 1e3:9.1f} ms: "
        f"ratio {t_road_loop / t_case:5.0f}x (target >= 150x)"
    )
    print(
        f"band metrics of {result.steady('body_acc').size} samples x 3 signals: {t_metrics * 1e3:.1f} ms "
        f"({t_metrics / 3 * 1e3:.1f} ms per signal); scipy.signal.welch baseline {t_scipy_metrics * 1e3:.1f} ms "
        f"(ratio {t_scipy_metrics / t_metrics:.1f}x)"
    )
    print(
        f"peak memory of a run {peak / 2**20:.0f} MiB for {output_bytes / 2**20:.0f} MiB of requested outputs "
        f"(+ road input {n * 8 / 2**20:.0f} MiB held by the caller)"
    )


if __name__ == "__main__":
    main("--quick" in sys.argv)
