"""
The sound at the ear and what road-noise cancellation can take away
===================================================================

The mount force through a noise transfer function (here the packaged SYNTHETIC one) to the driver's ear: A-weighted
1/3-octave levels, and the attainable attenuation of an ideal canceller on the wheel accelerometer. The digital
loop's folded lines and the semi-active damper's switching are what the reference cannot see coherently.
"""

import matplotlib.pyplot as plt

import quartercar as qc
from quartercar.acoustics import EXAMPLE_NTF
from quartercar.plotting import ear_plot
from quartercar.specs import ActuatorSpec, LoopSettings, LqrSpec, RunSpec, SemiActiveSpec

ad1 = ActuatorSpec("first-order")
cases = {
    "passive": qc.Case("hfm-rb"),
    "LQR at 1 kHz": qc.Case("hfm-rb", actuator=ad1, controller=LqrSpec()),
    "LQR at 200 Hz": qc.Case("hfm-rb", actuator=ad1, controller=LqrSpec(), loop=LoopSettings(200.0)),
    "skyhook as built": qc.Case("hfm-rb", controller=SemiActiveSpec(), run=RunSpec(duration_s=30.0)),
}
results = {name: qc.interior_noise(case, ntf=EXAMPLE_NTF) for name, case in cases.items()}
for name, r in results.items():
    print(f"{name}: {r.bands['0-500']['LA_dBA']:.1f} dB(A), RNC {r.bands['0-500']['rnc_dBA']:.1f} dB(A)")
ear_plot(results)
plt.show()
