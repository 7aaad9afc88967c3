"""
Passive, LQR, LQG and skyhook as built on one table
===================================================

The band RMS values of four controllers on HFM-RB with the lagging actuator, each by the method that describes
its loop as it runs: the passive car continuous, the LQR and the LQG (production sensors with their noise) as
the exact 1 kHz digital loop, skyhook with its 16-level valve simulated.
"""

import matplotlib.pyplot as plt
import pandas as pd

import quartercar as qc
from quartercar.specs import ActuatorSpec, LqgSpec, LqrSpec, RunSpec, SemiActiveSpec

ad1 = ActuatorSpec("first-order")
cases = {
    "passive": qc.Case("hfm-rb"),
    "LQR": qc.Case("hfm-rb", actuator=ad1, controller=LqrSpec()),
    "LQG": qc.Case("hfm-rb", actuator=ad1, controller=LqgSpec()),
    "skyhook": qc.Case("hfm-rb", controller=SemiActiveSpec(), run=RunSpec(duration_s=30.0)),
}
stats = {name: case.bands() for name, case in cases.items()}
table = pd.DataFrame({name: s.indicators() for name, s in stats.items()})
table.loc["method"] = [s.settings.get("method", "") for s in stats.values()]
print(table)

# %%
# Relative to the passive car, per band indicator:
values = table.drop(index="method").astype(float)
(values.div(values["passive"], axis=0) - 1).mul(100).plot.barh(figsize=(8, 4.5))
plt.xlabel("change against passive [%]")
plt.axvline(0, color="k", lw=0.8)
plt.tight_layout()
plt.show()
