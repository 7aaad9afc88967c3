"""What full state is worth: A-HFM-RB-AD1 with full-state LQR against LQG on real sensors, per band, and
what the band weight of the full-band design buys (its last rows).

Class C at 20 m/s, 1 kHz, first-order actuator 300 rad/s, the same road for every row (seed 1). The
unified objective ``J`` (body_acc^2 + rho1 susp_defl^2 + rho2 tire_defl^2 + rho3 body_vel^2 + rho4
hub_vel^2, the default weights) is the time average of the recorded plant-rate signals after the
transient; the second table scales every sensor's noise. Prints the tables of ``docs/model.md``
("Sensors and LQG") and the speed of the compiled LQG loop against the per-period Python loop.

Run: python benchmarks/lqg_costs.py [--quick]
"""

from __future__ import annotations

import sys
import time

import numpy as np

from quartercar import Case, build_model
from quartercar.control.lqg import LqgController
from quartercar.engine.loop import simulate_loop
from quartercar.model.actuators import with_first_order_lag
from quartercar.road.roughness import RoadRoughness
from quartercar.road.synthesis import white_velocity_road
from quartercar.specs.controllers import DEFAULT_WEIGHTS
from quartercar.specs.run import LoopSettings

WEIGHTS = DEFAULT_WEIGHTS.output_weights()
ROWS = {
    "LQR, full state (emulated continuous)": {"kind": "lqr"},
    "LQR, full state (discrete, with actuator)": {"kind": "lqr", "design": "discrete", "include_actuator": True},
    "LQG, accelerometers": {"kind": "lqg", "sensors": ["body_acc", "wheel_acc"]},
    "LQG, accelerometers + deflection": {"kind": "lqg"},
    "LQG, accelerometers + body-side deflection": {
        "kind": "lqg",
        "sensors": ["body_acc", "wheel_acc", "susp_defl_body"],
    },
    "LQG, accelerometers + deflection, rho_hf = 10": {"kind": "lqg", "hf_weight": 10.0},
    "LQG, accelerometers + deflection, rho_hf = 100": {"kind": "lqg", "hf_weight": 100.0},
}


def run(controller: dict, duration_s: float) -> dict:
    case = Case.from_dict(
        {
            "model": {"name": "hfm-rb"},
            "actuator": {"kind": "first-order"},
            "controller": controller,
            "run": {"duration_s": duration_s, "outputs": [*WEIGHTS, "force", "tire_load", "wheel_acc"]},
        }
    )
    result = case.simulate()
    keep = slice(int(result.transient_s * result.sample_rate_hz), None)
    J = sum(w * np.mean(result.signals[name][keep] ** 2) for name, w in WEIGHTS.items())
    bands = result.metrics().bands
    return {
        "J": J,
        "0-20": bands["0-20"]["body_acc"],
        "20-50": bands["20-50"]["body_acc"],
        "50-500": bands["50-500"]["body_acc"],
        "force": float(np.sqrt(np.mean(result.signals["force"][keep] ** 2))),
    }


def main(quick: bool = False) -> None:
    duration = 12.0 if quick else 60.0
    print(f"A-HFM-RB-AD1, class C at 20 m/s, 1 kHz, {duration:g} s, seed 1; body_acc RMS per band [m/s^2]")
    print(f"{'controller':48s} {'0-20':>7s} {'20-50':>7s} {'50-500':>7s} {'F rms':>7s} {'J':>8s}")
    for label, controller in ROWS.items():
        r = run(controller, duration)
        print(f"{label:48s} {r['0-20']:7.3f} {r['20-50']:7.3f} {r['50-500']:7.4f} {r['force']:7.1f} {r['J']:8.5f}")
    print("\nLQG (accelerometers + deflection) as the sensor noise falls")
    print(f"{'noise scale':>12s} {'0-20':>7s} {'50-500':>7s} {'J':>8s}")
    for scale in (100.0, 10.0, 1.0, 0.1, 0.0):
        r = run({"kind": "lqg", "noise_scale": scale}, duration)
        print(f"{scale:12g} {r['0-20']:7.3f} {r['50-500']:7.4f} {r['J']:8.5f}")


def speed(duration_s: float) -> None:
    """The compiled LQG loop against the per-period Python loop, same run (best of 3 each)."""
    plant = with_first_order_lag(build_model("hfm-rb"))
    roughness = RoadRoughness.from_class("C", 20.0)
    road = white_velocity_road(roughness, int(duration_s / 1e-4), 1e-4, seed=1)
    sensors = ("body_acc", "wheel_acc", "susp_defl")
    times = {}
    for compiled in (True, False):
        best = np.inf
        for _ in range(3):
            controller = LqgController(sensors, roughness.velocity_psd, DEFAULT_WEIGHTS, compiled=compiled)
            start = time.perf_counter()
            simulate_loop(plant, controller, road, LoopSettings(1000.0), outputs=["body_acc"])
            best = min(best, time.perf_counter() - start)
        times[compiled] = best
    print(
        f"\nsimulate_loop, {duration_s:g} s at 1 kHz: compiled LQG {times[True]:.3f} s, "
        f"per-period Python {times[False]:.3f} s ({times[False] / times[True]:.1f}x)"
    )


def analytic_objective(controller: dict) -> tuple[float, dict]:
    """The unified objective and the body-acceleration bands of the continuous counterpart (exact)."""
    from quartercar.analysis.bands import total_variance, with_road_shape

    case = Case.from_dict({"model": {"name": "hfm-rb"}, "actuator": {"kind": "first-order"}, "controller": controller})
    bands = case.bands("analytic")
    if case.is_lti:
        inputs = [(with_road_shape(case.system(), case.roughness), case.roughness.velocity_psd)]
    else:
        road, noise = case.continuous()
        inputs = [(with_road_shape(road, case.roughness), case.roughness.velocity_psd), *noise]
    J = sum(w * total_variance(s.select(name), psd)[0] for name, w in WEIGHTS.items() for s, psd in inputs)
    return J, {b: bands.bands[b]["body_acc"] for b in bands.bands}


def analytic_table() -> None:
    """The continuous counterpart (Kalman-Bucy + continuous LQR) as the sensor noise falls, against the LQR."""
    print("\nContinuous counterpart (analytic, exact): LQG with accelerometers + deflection against the LQR")
    print(f"{'controller':28s} {'0-20':>7s} {'20-50':>7s} {'50-500':>7s} {'J':>8s}")
    J, b = analytic_objective({"kind": "lqr"})
    print(f"{'LQR (continuous)':28s} {b['0-20']:7.3f} {b['20-50']:7.3f} {b['50-500']:7.4f} {J:8.5f}")
    for scale in (100.0, 10.0, 1.0, 0.1, 0.0):
        J, b = analytic_objective({"kind": "lqg", "noise_scale": scale})
        label = f"LQG, noise x {scale:g}"
        print(f"{label:28s} {b['0-20']:7.3f} {b['20-50']:7.3f} {b['50-500']:7.4f} {J:8.5f}")


if __name__ == "__main__":
    main(quick="--quick" in sys.argv)
    analytic_table()
    speed(12.0 if "--quick" in sys.argv else 60.0)
