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

from quartercar import build_model
from quartercar.actuators import with_first_order_lag
from quartercar.control import StateFeedbackController, design_lqr
from quartercar.control.mpc import MpcController
from quartercar.road import RoadRoughness, white_velocity_road
from quartercar.simulation import LoopSettings, simulate_loop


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
    print(
        f"{'case':24s} {'run [s]':>8s} {'vs LQR':>8s} {'QPs':>7s} {'p50 [us]':>9s} {'p99 [us]':>9s} "
        f"{'max [us]':>9s} {'iter p50':>8s} {'fail':>5s}"
    )
    for label, options in (
        ("default (1500 N)", {}),
        ("bound active (200 N)", {"force_limit_n": 200.0}),
        ("OSQP every period", {"shortcut": False}),
    ):
        mpc = MpcController(**options)
        start = time.perf_counter()
        simulate_loop(plant, mpc, road, loop)
        elapsed = time.perf_counter() - start
        s = mpc.stats.summary(1e-3)
        solves = s["qp_solves"]
        fmt = (lambda key: f"{s[key] * 1e6:9.0f}") if solves else (lambda key: f"{'-':>9s}")
        print(
            f"{label:24s} {elapsed:8.2f} {elapsed / t_lqr:7.0f}x {solves:7d} {fmt('solve_time_p50_s')} "
            f"{fmt('solve_time_p99_s')} {fmt('solve_time_max_s')} "
            f"{s.get('iterations_p50', 0):8.0f} {s['failures']:5d}"
        )


if __name__ == "__main__":
    main("--quick" in sys.argv)
