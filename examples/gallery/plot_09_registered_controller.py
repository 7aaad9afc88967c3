"""
A controller of your own
========================

Register a kind (its spec, its factory and its linear form) and it works everywhere a built-in one does: case
files, the command line, sweeps, and the exact analysis of the digital loop.
"""

from dataclasses import dataclass

import matplotlib.pyplot as plt
import numpy as np

import quartercar as qc
from quartercar.control import ControllerKind, register, unregister
from quartercar.model.statespace import StateFeedback
from quartercar.specs import ControllerSpec, option


@dataclass(frozen=True)
class BodyDamperSpec(ControllerSpec):
    kind: str = "body-damper"
    body_gain: float = option(1500.0, "N s/m", "force per body velocity")


class BodyDamper:
    """``u = -c v_body``: a skyhook force, linear (the engine runs it compiled)."""

    def __init__(self, gain):
        self.gain = gain

    def reset(self, plant, control_period_s):
        self.row = np.zeros(plant.n_states)
        self.row[plant.state_names.index("body_vel")] = self.gain

    def command(self, time_s, state):
        return -float(self.row @ state)

    def linear_gain(self):
        return self.row


register(
    ControllerKind(
        "body-damper",
        lambda spec, case: BodyDamper(spec.body_gain),
        BodyDamperSpec,
        lambda spec, case: StateFeedback(np.array([spec.body_gain]), ("body_vel",)),
    ),
    replace=True,
)
gains = [0.0, 500.0, 1000.0, 2000.0, 4000.0]
values = [qc.Case("hfm-rb", controller=BodyDamperSpec(body_gain=g)).bands() for g in gains]
unregister("body-damper")

fig, ax = plt.subplots(figsize=(7, 4))
for band in ("0-20", "20-50", "50-500"):
    ax.plot(gains, [v.value(band, "body_acc") / values[0].value(band, "body_acc") for v in values], "o-", label=band)
ax.set_xlabel("body gain [N s/m]")
ax.set_ylabel("body_acc RMS / passive")
ax.legend(title="band [Hz]")
print(values[-1].settings)
plt.show()
