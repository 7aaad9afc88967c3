"""
Which parameter drives which band
=================================

Local elasticities ``d ln X / d ln p`` of every band metric, from the exact statistics (no sampling noise): here
the passive HFM-RB and the parameters with the largest effect on its 50-500 Hz body acceleration.
"""

import matplotlib.pyplot as plt
import pandas as pd

import quartercar as qc
from quartercar.studies import local_sensitivity

result = local_sensitivity(qc.Case("hfm-rb"))
print(result.largest("body_acc 50-500", 5))
frame = pd.DataFrame(result.values).T  # metric x parameter
top = frame.loc["body_acc 50-500"].abs().sort_values().index[-8:]
frame.loc[["body_acc 0-20", "body_acc 20-50", "body_acc 50-500"], top].T.plot.barh(figsize=(8, 4.5))
plt.xlabel("elasticity d ln X / d ln p")
plt.tight_layout()
plt.show()
