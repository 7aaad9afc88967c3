"""Speed of the ECS on the whole car (issue: ECS on the whole car, its speed targets), in one run:

* the exact band table of a fresh ``c-class-car`` HFM-RB case under the centralised LQG on the production sensor
  set (three body accelerometers, four wheel accelerometers, four deflection sensors; four actuators, first-order)
  at 1 kHz with a 1 ms delay: target under 2 s; against the same table from a 100 s simulation (the obvious route:
  run the loop, Welch its records), which it meets within the simulation's statistics.

Run: python benchmarks/bench_car_ecs.py
"""

from __future__ import annotations

import time
import warnings

from quartercar import Case
from quartercar.control.car_lqg import car_sensor_names
from quartercar.specs import ActuatorSpec, LqgSpec
from quartercar.specs.run import LoopSettings, RunSpec


def main() -> None:
    warnings.simplefilter("ignore")
    specs = {"controller": LqgSpec(), "actuator": ActuatorSpec("first-order"), "loop": LoopSettings(1000.0, 0.001)}
    Case("lfm", vehicle="car", **specs).bands()  # imports and compiled kernels, once
    start = time.perf_counter()
    case = Case("hfm-rb", vehicle="car", **specs).with_value("model.parameters.sprung_mass", 1201.0)  # nothing cached
    stats = case.bands()
    fresh = time.perf_counter() - start
    sensors = len(car_sensor_names(case.controller.sensors))
    print(
        f"fresh c-class-car HFM-RB, LQG on {sensors} sensors + first-order actuators, 1 kHz, 1 ms: exact sampled band "
        f"table {fresh:.2f} s (target < 2 s)"
    )
    start = time.perf_counter()
    timed = case.replace(run=RunSpec(duration_s=100.0)).bands("time")
    simulated = time.perf_counter() - start
    print(
        f"  the same table from a 100 s simulation at the 0.1 ms step: {simulated:.2f} s, "
        f"ratio x{simulated / fresh:.0f} "
        f"(seat_acc 50-500 Hz exact {stats.value('50-500', 'seat_acc'):.4f}, simulated "
        f"{timed.value('50-500', 'seat_acc'):.4f} m/s^2; 0-20 Hz {stats.value('0-20', 'seat_acc'):.4f} and "
        f"{timed.value('0-20', 'seat_acc'):.4f})"
    )


if __name__ == "__main__":
    main()
