"""
ECS on the whole car: the production LQG, wheelbase preview and modal skyhook
=============================================================================

A production ECS controls the car, not a corner. Below, four ways of running the ``c-class-car``'s four first-order
actuators or dampers are put side by side, each by the method that describes it: the LQG on the production sensor
set (three body accelerometers, four wheel accelerometers, four deflection sensors; the car's exact sampled loop),
the same LQR with and without the front road fed forward to the rear wheels (``lqr-preview``, ideal and estimated
from the front corners' sensors; exact), and the modal skyhook of four controllable dampers from the three body
accelerometers (in time). The rear-left body's PSD shows what preview buys between 5 and 50 Hz.
"""

import matplotlib.pyplot as plt
import numpy as np

import quartercar as qc
from quartercar.specs import ActuatorSpec, LqgSpec, LqrPreviewSpec, ModalSkyhookSpec, RunSpec

actuator = ActuatorSpec("first-order")


def car(controller, **specs):
    """The c-class-car with HFM-RB corners under ``controller`` (with first-order actuators unless told)."""
    return qc.Case("hfm-rb", vehicle="car", controller=controller, **({"actuator": actuator} | specs))


cases = {
    "passive": qc.Case("hfm-rb", vehicle="car"),
    "LQG, 11 sensors": car(LqgSpec()),
    "LQR without preview": car(LqrPreviewSpec(horizon_s=0.0)),
    "LQR, ideal preview": car(LqrPreviewSpec()),
    "LQR, estimated preview": car(LqrPreviewSpec(preview="estimated")),
    "modal skyhook (dampers)": car(ModalSkyhookSpec(), actuator=ActuatorSpec(), run=RunSpec(60.0)),
}

f = np.geomspace(1.0, 100.0, 800)
fig, ax = plt.subplots(figsize=(8, 4.5))
for label in ("LQR without preview", "LQR, ideal preview", "LQR, estimated preview"):
    ax.loglog(f, cases[label].psd("rl_body_acc", f), lw=0.9, label=label)
ax.set_xlabel("frequency [Hz]")
ax.set_ylabel("rear-left body PSD [(m/s^2)^2/Hz]")
ax.set_title("Wheelbase preview at the rear (c-class-car, class C, 20 m/s, 1 kHz)")
ax.legend(fontsize=8)
plt.show()

for label, case in cases.items():
    stats = case.bands()
    print(
        f"{label:>24} ({stats.settings['method'].split(',')[0]}): seat 0-20 Hz {stats.value('0-20', 'seat_acc'):.3f}, "
        f"20-50 Hz {stats.value('20-50', 'seat_acc'):.3f}, 50-500 Hz {stats.value('50-500', 'seat_acc'):.4f} m/s^2; "
        f"rear-left body 20-50 Hz {stats.value('20-50', 'rl_body_acc'):.3f} m/s^2"
    )
