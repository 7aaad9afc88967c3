"""Make the SYNTHETIC "measured" record shipped in examples/data/synthetic_measurement.csv.

No public measurement of wheel-centre and body acceleration at this bandwidth exists, so the
validation workflow is exercised on a record made here from a deliberately DIFFERENT model variant
than the one it is compared with, so that model-form error shows:

* vehicle: the "test-vehicle-front" set, but with tire damping 300 N s/m and a 2.5 kg top-mount
  mass (the compared model has neither);
* road: G_d(n0) = 8.0e-5 m^3 (between ISO classes A and B, a coarse asphalt), n_min 0.011, at
  30 km/h, seed 2026;
* sensors: white noise of 0.01 m/s^2 RMS on each channel, 1 000 Hz sampling (so the workflow's
  resampling to 1 024 Hz is exercised), values in g, 40 s, a time column.

Run: python examples/make_synthetic_measurement.py  (rewrites the CSV only with --overwrite)
"""

import sys
from pathlib import Path

import numpy as np

from quartercar import build_model, get_parameter_set
from quartercar.control import PassiveController
from quartercar.engine.loop import simulate_loop
from quartercar.metrics.measurements import G
from quartercar.road.roughness import RoadRoughness
from quartercar.road.synthesis import white_velocity_road
from quartercar.specs.run import LoopSettings

TRUE_GD_N0 = 8.0e-5
SPEED_KMH = 30.0
TARGET = Path(__file__).parent / "data" / "synthetic_measurement.csv"


def make(duration_s: float = 40.0, seed: int = 2026) -> np.ndarray:
    parameters = get_parameter_set("test-vehicle-front").replace(tire_damping=300.0, top_mount_mass=2.5)
    model = build_model("hfm-rb", parameters)
    road = white_velocity_road(
        RoadRoughness(TRUE_GD_N0, SPEED_KMH / 3.6, "synthetic"), int((duration_s + 2) / 1e-4), 1e-4, seed
    )
    run = simulate_loop(model, PassiveController(), road, LoopSettings(1000.0), outputs=["wheel_acc", "body_acc"])
    from scipy.signal import decimate

    rng = np.random.default_rng(seed + 1)
    columns = []
    for name in ("wheel_acc", "body_acc"):
        x = decimate(run.signals[name], 10, ftype="fir", zero_phase=True)[2000 : 2000 + int(duration_s * 1000)]
        columns.append((x + 0.01 * rng.standard_normal(x.size)) / G)
    t = np.arange(columns[0].size) / 1000.0
    return np.column_stack([t, *columns])


if __name__ == "__main__":
    if TARGET.exists() and "--overwrite" not in sys.argv:
        sys.exit(f"{TARGET} exists; pass --overwrite to make it again")
    TARGET.parent.mkdir(parents=True, exist_ok=True)
    data = make()
    header = (
        "# SYNTHETIC record made by examples/make_synthetic_measurement.py (not a measurement)\ntime_s,wheel_g,body_g"
    )
    np.savetxt(TARGET, data, delimiter=",", header=header, comments="", fmt=["%.4f", "%.6e", "%.6e"])
    print(f"wrote {TARGET} ({data.shape[0]} rows)")
