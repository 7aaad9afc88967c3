"""What full state is worth: A-HFM-RB-AD1 with full-state LQR against LQG on real sensors, per band.

Class C at 20 m/s, 1 kHz, first-order actuator 300 rad/s, the same road for every row (seed 1). The
unified objective ``J`` (body_acc^2 + rho1 susp_defl^2 + rho2 tire_defl^2 + rho3 body_vel^2 + rho4
hub_vel^2, the default weights) is the time average of the recorded plant-rate signals after the
transient; the second table scales every sensor's noise. Prints the tables of ``docs/model.md``
("Sensors and LQG").

Run: python benchmarks/lqg_costs.py [--quick]
"""

from __future__ import annotations

import sys

import numpy as np

from quartercar import Case
from quartercar.specs import DEFAULT_WEIGHTS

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
    print(f"{'controller':44s} {'0-20':>7s} {'20-50':>7s} {'50-500':>7s} {'F rms':>7s} {'J':>8s}")
    for label, controller in ROWS.items():
        r = run(controller, duration)
        print(f"{label:44s} {r['0-20']:7.3f} {r['20-50']:7.3f} {r['50-500']:7.4f} {r['force']:7.1f} {r['J']:8.5f}")
    print("\nLQG (accelerometers + deflection) as the sensor noise falls")
    print(f"{'noise scale':>12s} {'0-20':>7s} {'50-500':>7s} {'J':>8s}")
    for scale in (100.0, 10.0, 1.0, 0.1, 0.0):
        r = run({"kind": "lqg", "noise_scale": scale}, duration)
        print(f"{scale:12g} {r['0-20']:7.3f} {r['50-500']:7.4f} {r['J']:8.5f}")


if __name__ == "__main__":
    main(quick="--quick" in sys.argv)
