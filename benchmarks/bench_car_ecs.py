"""Speed of the ECS on the whole car (issue: ECS on the whole car, its speed targets), in one run:

* the exact band table of a fresh ``c-class-car`` HFM-RB case under the centralised LQG on the production sensor
  set (three body accelerometers, four wheel accelerometers, four deflection sensors; four actuators, first-order)
  at 1 kHz with a 1 ms delay: target under 2 s; against the same table from a 100 s simulation (the obvious route:
  run the loop, Welch its records), which it meets within the simulation's statistics;
* the same with the preview LQR at 20 m/s (its delay line of 141 periods per front wheel), ideal and estimated from
  the front corners' sensors: target under 5 s; against the same table from a 100 s simulation.

Run: python benchmarks/bench_car_ecs.py
"""

from __future__ import annotations

import time
import warnings

from quartercar import Case
from quartercar.control.car_lqg import car_sensor_names
from quartercar.specs import ActuatorSpec, LqgSpec, LqrPreviewSpec
from quartercar.specs.run import LoopSettings, RunSpec


def _table(spec, text: str, target_s: float) -> None:
    """A fresh case's exact band table under ``spec`` against the same table from a 100 s simulation."""
    specs = {"controller": spec, "actuator": ActuatorSpec("first-order"), "loop": LoopSettings(1000.0, 0.001)}
    start = time.perf_counter()
    case = Case("hfm-rb", vehicle="car", **specs).with_value("model.parameters.sprung_mass", 1201.0)  # nothing cached
    stats = case.bands()
    fresh = time.perf_counter() - start
    print(
        f"fresh c-class-car HFM-RB, {text} + first-order actuators, 1 kHz, 1 ms: {fresh:.2f} s (target < {target_s} s)"
    )
    start = time.perf_counter()
    timed = case.replace(run=RunSpec(duration_s=100.0)).bands("time")
    simulated = time.perf_counter() - start
    print(
        f"  the same table from a 100 s simulation at the 0.1 ms step: {simulated:.2f} s, "
        f"ratio x{simulated / fresh:.0f} "
        f"(seat_acc 50-500 Hz exact {stats.value('50-500', 'seat_acc'):.4f}, simulated "
        f"{timed.value('50-500', 'seat_acc'):.4f} m/s^2; rl_body_acc 20-50 Hz "
        f"{stats.value('20-50', 'rl_body_acc'):.4f} and {timed.value('20-50', 'rl_body_acc'):.4f})"
    )


def main() -> None:
    warnings.simplefilter("ignore")
    Case("lfm", vehicle="car", controller=LqgSpec(), actuator=ActuatorSpec("first-order")).bands()  # imports, kernels
    Case("lfm", vehicle="car", controller=LqrPreviewSpec(), actuator=ActuatorSpec("first-order")).simulate()
    sensors = len(car_sensor_names(LqgSpec().sensors))
    _table(LqgSpec(), f"LQG on {sensors} sensors", 2.0)
    _table(LqrPreviewSpec(), "preview LQR, ideal road, 20 m/s", 5.0)
    _table(LqrPreviewSpec(preview="estimated"), "preview LQR, estimated from the front sensors, 20 m/s", 5.0)


if __name__ == "__main__":
    main()
