"""
The control-rate study
======================

Which control rates keep the 20-50 and 50-500 Hz bands within 1.5 times the continuous loop's? Every rate is
evaluated exactly (the lifted digital loop), with and without one period of delay.
"""

import matplotlib.pyplot as plt

from quartercar.plotting import metrics_vs_rate_plot
from quartercar.studies import ControlRateSettings, run_control_rate_study

settings = ControlRateSettings(
    actuators=("first-order",), rates_hz=(100.0, 200.0, 250.0, 500.0, 1000.0, 2000.0), figure_rates=(250.0, 1000.0)
)
result = run_control_rate_study("c-class", settings)
print(result.ranges())
metrics_vs_rate_plot(result.metrics_frame())
plt.show()
