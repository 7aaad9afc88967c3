"""
The full-band front
===================

Weighting the 50-500 Hz body acceleration in the LQR's objective trades comfort and road holding below 20 Hz for
structure-borne vibration above 50 Hz; each point is evaluated exactly on the digital loop that runs.
"""

import matplotlib.pyplot as plt

from quartercar.plotting import pareto_plot
from quartercar.studies import ParetoSettings, run_pareto

result = run_pareto(ParetoSettings(controllers=("lqr", "lqg"), hf_weights=(0.0, 1.0, 10.0, 100.0)))
print(result.frame()[["body_acc 0-20", "body_acc 50-500", "force_rms"]])
pareto_plot(result.frame())
plt.show()
