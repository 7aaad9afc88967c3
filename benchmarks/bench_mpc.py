"""MPC speed: 100 s of HFM-RB with the 300/(s+300) actuator at 1 kHz (100 000 periods), OSQP.

Three cases in one run:
* default: |u| <= 1500 N (rarely active on class C at 20 m/s), exact shortcut on;
* bound active: |u| <= 200 N, so most periods need a QP;
* OSQP every period: shortcut off (the solver's own speed on every QP).
Reports per-solve p50 / p99 / max against the 1 ms period, the wall time of the run, and the
ratio to the compiled LQR loop on the same road.

Run: python benchmarks/bench_mpc.py [--quick]
"""

from __future__ import annotations

import sys
import time

import numpy as np

from quartercar import build_model
from quartercar.control import StateFeedbackController, design_lqr
from quartercar.control.mpc import MpcController
from quartercar.engine.loop import simulate_loop
from quartercar.model.actuators import with_first_order_lag
from quartercar.road.roughness import RoadRoughness
from quartercar.road.synthesis import white_velocity_road
from quartercar.specs.run import LoopSettings


def main(quick: bool = False):
    duration = 10.0 if quick else 100.0
    model = build_model("hfm-rb")
    plant = with_first_order_lag(model)
    road = white_velocity_road(RoadRoughness.from_class("C", 20.0), int(duration / 1e-4), 1e-4, seed=1)
    loop = LoopSettings(1000.0)
    lqr = StateFeedbackController(design_lqr(model).feedback)
    simulate_loop(plant, lqr, road, loop)
    start = time.perf_counter()
    simulate_loop(plant, lqr, road, loop)
    t_lqr = time.perf_counter() - start
    print(f"{duration:g} s at 1 kHz ({int(duration * 1000)} periods); compiled LQR loop {t_lqr * 1e3:.0f} ms")
    print(f"{'case':34s} {'run [s]':>8s} {'vs LQR':>8s} {'QPs':>7s} {'fail':>5s}")
    runs = {}
    simulate_loop(plant, MpcController(force_limit_n=200.0), road, loop)  # compile the loop (cached on disk after)
    for label, options in (
        ("default (1500 N), compiled", {}),
        ("bound active (200 N), compiled", {"force_limit_n": 200.0}),
        ("bound active (200 N), OSQP", {"force_limit_n": 200.0, "compiled": False}),
    ):
        mpc = MpcController(**options)
        start = time.perf_counter()
        runs[label] = simulate_loop(plant, mpc, road, loop)
        elapsed = time.perf_counter() - start
        s = mpc.stats.summary(1e-3)
        runs[label + " time"] = elapsed
        print(f"{label:34s} {elapsed:8.2f} {elapsed / t_lqr:7.0f}x {s['qp_solves']:7d} {s['failures']:5d}")
    fast, slow = runs["bound active (200 N), compiled time"], runs["bound active (200 N), OSQP time"]
    force = runs["bound active (200 N), compiled"].signals["force"], runs["bound active (200 N), OSQP"].signals["force"]
    print(
        f"200 N case: compiled {fast:.2f} s against OSQP from Python {slow:.2f} s (ratio {slow / fast:.1f}x; "
        f"target < 4 s per 100 s); force RMS {np.sqrt(np.mean(force[0] ** 2)):.2f} N against "
        f"{np.sqrt(np.mean(force[1] ** 2)):.2f} N (trajectories drift apart at the solvers' tolerance)"
    )


if __name__ == "__main__":
    main("--quick" in sys.argv)
