"""
The digital loop's exact spectrum and its folded lines
======================================================

A digital LQR at 250 Hz does not act like its continuous counterpart: the held force folds the wheel and ring
modes to the lines ``|k f_c +- f_m|``. quartercar computes the time-averaged spectrum of the loop that runs
exactly (the loop lifted to the control rate), without simulation.
"""

import matplotlib.pyplot as plt
import numpy as np

import quartercar as qc
from quartercar.specs import ActuatorSpec, LoopSettings, LqrSpec

case = qc.Case("hfm-rb", actuator=ActuatorSpec("first-order"), controller=LqrSpec(), loop=LoopSettings(250.0))
f = np.geomspace(1.0, 500.0, 4000)
sampled = case.psd("body_acc", f, method="sampled")
continuous = case.psd("body_acc", f, method="continuous")
lines = case.sampled().lines_hz(20.0, 500.0)

fig, ax = plt.subplots(figsize=(8, 4))
ax.loglog(f, continuous, label="continuous counterpart", lw=1)
ax.loglog(f, sampled, label="digital loop at 250 Hz (exact)", lw=1)
for line in lines:
    ax.axvline(line, color="0.8", lw=0.6, zorder=0)
ax.set_xlabel("frequency [Hz]")
ax.set_ylabel("body_acc PSD [(m/s^2)^2/Hz]")
ax.legend()
print(case.bands("sampled").value("50-500", "body_acc"), case.bands("continuous").value("50-500", "body_acc"))
plt.show()
