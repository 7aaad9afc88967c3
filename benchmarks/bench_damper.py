"""The semi-active damper as built: speed, and convergence against an ODE solver.

Case: HFM-RB with a skyhook damper of 16 levels (300-4000 N s/m), asymmetric tables that blow off above
0.3 m/s, a 10 ms valve, continuous commands and end stops at 20 / 30 mm, class C at 20 m/s, 1 kHz.

* Speed: 100 s in the compiled loop (target < 1 s), against a per-step Python loop of the same algorithm
  on 5 s (the ratio per simulated second).
* Convergence: 2 s against ``scipy.integrate.solve_ivp`` (DOP853, rtol 1e-9) integrating the same
  continuous dynamics (the level-0 plant with the whole damper force as input, the massless node's
  equation solved at every right-hand side, the valve a state), period by period with the law applied at
  the control instants; band RMS of the body acceleration at plant steps of 0.1 and 0.05 ms (target:
  within 0.5 %).

Run: python benchmarks/bench_damper.py
"""

from __future__ import annotations

import time

import numpy as np
import scipy.integrate
from _timing import best_of

from quartercar import Case
from quartercar.control.damper import DamperTables, EndStops
from quartercar.engine.damper import DamperSetup, simulate_damper_loop
from quartercar.metrics.spectra import band_rms_filtered
from quartercar.specs.controllers import SemiActiveSpec
from quartercar.specs.run import LoopSettings, RunSpec

V = np.array([-1.0, -0.3, -0.05, 0.0, 0.05, 0.3, 1.0])
STOPS = EndStops(0.02, 0.03, 2e5, 2e5)


def asymmetric(c: float) -> list[float]:
    def f(v):
        side, a = (1.0 if v >= 0 else 0.4), abs(v)
        return np.sign(v) * side * (c * a if a <= 0.3 else c * 0.3 + c / 3 * (a - 0.3))

    return [f(v) for v in V]


def setup_for(coefficients) -> DamperSetup:
    tables = DamperTables(V, np.array([asymmetric(c) for c in coefficients]), "benchmark")
    return DamperSetup(tables, 0.01, "continuous", STOPS)


def case_for(duration: float, plant_step_s: float = 1e-4) -> Case:
    spec = SemiActiveSpec(kind="skyhook", command="continuous")
    return Case("hfm-rb", controller=spec, loop=LoopSettings(1000.0, 0.0, plant_step_s), run=RunSpec(duration, 0.5))


def compiled_run(case: Case):
    plants, controller = case.prepare()
    setup = setup_for(controller.coefficients)
    road = case.road_input()
    return simulate_damper_loop(plants, controller.coefficients, controller.law, setup, road, case.loop, ["body_acc"])


def python_loop(case: Case) -> None:
    """The same algorithm per plant step in Python (the obvious baseline)."""
    from quartercar.engine.lifted import discretize

    plants, controller = case.prepare()
    setup, law, coef = setup_for(controller.coefficients), controller.law, controller.coefficients
    w, h = case.road_input().velocity, case.loop.plant_step_s
    maps = [discretize(p.A, np.column_stack([p.B_u, p.B_w]), h) for p in plants]
    rows = [p.output("damper_vel") for p in plants]
    defl = plants[0].output("susp_defl")[0]
    body = plants[0].state_names.index("body_vel")
    x, s, target, decay = np.zeros(plants[0].n_states), 8.0, 8.0, np.exp(-h / 0.01)
    for j in range(w.size):
        lvl = int(round(s))
        c_v, d_v, _ = rows[lvl]
        stop = float(STOPS.force(defl @ x))
        v = setup.tables.node_velocity(c_v @ x + d_v * stop, d_v, coef[lvl], s)
        if j % 10 == 0 and v != 0:
            c = np.clip((law.c_sky * x[body]) / v, coef[0], coef[-1])
            target = (c - coef[0]) / (coef[1] - coef[0])
        u = coef[lvl] * v - float(setup.tables.force(v, s)) + stop
        phi, gamma = maps[lvl]
        x = phi @ x + gamma[:, 0] * u + gamma[:, 1] * w[j]
        s = target + (s - target) * decay


def ode_reference(case: Case) -> np.ndarray:
    """Body acceleration at the plant steps from solve_ivp (DOP853, rtol 1e-9) on the continuous dynamics."""
    plants, controller = case.prepare()
    setup, law, coef = setup_for(controller.coefficients), controller.law, controller.coefficients
    plant = plants[0]  # c_min inside; the whole rest of the damper force is the input
    c_v, d_v, _ = plant.output("damper_vel")
    c_a, d_a, _ = plant.output("body_acc")
    defl = plant.output("susp_defl")[0]
    body = plant.state_names.index("body_vel")
    w, h, N, tau = case.road_input().velocity, case.loop.plant_step_s, case.loop.steps_per_period, 0.01
    n = plant.n_states

    def force_input(x, s):
        stop = float(STOPS.force(defl @ x))
        v = setup.tables.node_velocity(c_v @ x + d_v * stop, d_v, coef[0], s)
        return coef[0] * v - float(setup.tables.force(v, s)) + stop

    x, s = np.zeros(n), float(len(coef) // 2)
    out = np.empty(w.size)
    for k in range(w.size // N):
        stop = float(STOPS.force(defl @ x))
        v = setup.tables.node_velocity(c_v @ x + d_v * stop, d_v, coef[0], s)
        request = law.c_sky * x[body] / v if v != 0 else 0.0
        target = (np.clip(request, coef[0], coef[-1]) - coef[0]) / (coef[1] - coef[0])
        for i in range(N):
            j = k * N + i
            out[j] = c_a @ x + d_a * force_input(x, s)

            def rhs(t, z, j=j, target=target):
                u = force_input(z[:n], z[n])
                return np.concatenate([plant.A @ z[:n] + plant.B_u * u + plant.B_w * w[j], [(target - z[n]) / tau]])

            z = scipy.integrate.solve_ivp(rhs, (0.0, h), np.append(x, s), method="DOP853", rtol=1e-9, atol=1e-12).y[
                :, -1
            ]
            x, s = z[:n], z[n]
    return out


def main() -> None:
    long = case_for(100.0)
    compiled_run(long)  # compile (cached on disk afterwards)
    t_compiled = best_of(lambda: compiled_run(long), 3)
    start = time.perf_counter()
    python_loop(case_for(5.0))
    t_python = (time.perf_counter() - start) / 5.0 * 100.0
    print("HFM-RB, skyhook 16 levels, asymmetric blow-off tables, 10 ms valve, continuous command, end stops")
    print(
        f"100 s compiled: {t_compiled:.3f} s (target < 1 s); per-step Python loop {t_python:.1f} s per 100 s "
        f"(from 5 s): ratio {t_python / t_compiled:.0f}x"
    )
    print("\nconvergence on 2 s against solve_ivp (DOP853, rtol 1e-9): body_acc band RMS, relative difference")
    for step in (1e-4, 5e-5):
        case = case_for(2.0, step)
        engine = compiled_run(case).signals["body_acc"]
        ode = ode_reference(case)
        keep = slice(int(0.5 / step), None)
        gaps = []
        for f1, f2 in ((0.5, 20.0), (20.0, 50.0), (50.0, 500.0)):
            a = band_rms_filtered(engine[keep], 1 / step, f1, f2)
            b = band_rms_filtered(ode[keep], 1 / step, f1, f2)
            gaps.append(a / b - 1)
        print(
            f"plant step {step * 1e3:g} ms: 0-20 {gaps[0]:+.2%}, 20-50 {gaps[1]:+.2%}, 50-500 {gaps[2]:+.2%} "
            "(target within 0.5 %)"
        )


if __name__ == "__main__":
    main()
