"""
Validation against a measured record
====================================

Fit the ISO 8608 roughness on the measured wheel-acceleration PSD and compare measured and simulated spectra per
band. The record here is SYNTHETIC (``examples/data/synthetic_measurement.csv``, made by
``examples/make_synthetic_measurement.py``); the speed is the measurement's and is always given.
"""

from pathlib import Path

import matplotlib.pyplot as plt

from quartercar.metrics import load_measurement
from quartercar.studies import ValidationSettings, validate

here = Path(__file__).resolve().parent if "__file__" in globals() else Path.cwd()
record = load_measurement(
    here.parent / "data" / "synthetic_measurement.csv", {"wheel": "wheel_g", "body": "body_g"}, "time_s"
)
result = validate(record, "test-vehicle-front", ValidationSettings(speed_mps=30 / 3.6))
print(result.metrics_frame())
fig, ax = plt.subplots(figsize=(8, 4))
for channel in ("wheel", "body"):
    ax.loglog(result.measured.frequency_hz, result.measured.psd[channel], label=f"{channel} measured", lw=0.8)
    ax.loglog(result.simulated.frequency_hz, result.simulated.psd[channel], "--", label=f"{channel} model", lw=0.8)
ax.set_xlabel("frequency [Hz]")
ax.set_ylabel("PSD [(m/s^2)^2/Hz]")
ax.legend()
plt.show()
