"""
The ear in the car: four paths to each seat and the reference sets of road-noise cancellation
=============================================================================================

Each seat of ``c-class-car`` hears the four strut tops through its own noise transfer functions (here the packaged
SYNTHETIC matrix, ``quartercar.acoustics.EXAMPLE_CAR_NTF``; use your car's measured ones). Below: which corner makes
which 1/3-octave at the driver's and the rear-left seat, and what a canceller attains with the best 1 to 4 of the
eight candidate accelerometers (four wheels, four strut tops), chosen per seat, with and without the 2 ms it needs
to act.
"""

import matplotlib.pyplot as plt

import quartercar as qc
from quartercar.acoustics import EXAMPLE_CAR_NTF
from quartercar.plotting import contribution_plot, selection_plot
from quartercar.specs.noise import NoiseSpec

case = qc.Case("hfm-rb", vehicle="car", noise=NoiseSpec(seats=("driver", "rear-left")))
ear = qc.interior_noise(case, ntf=EXAMPLE_CAR_NTF)

contribution_plot(ear)
selection_plot(ear)
plt.show()

for seat, rows in ear.selection.items():
    for row in rows:
        print(
            f"{seat:>9}, {row['n']} reference(s) {'+'.join(row['references'])}: {row['rnc_dBA']:.1f} dB(A) ideal, "
            f"{row['rnc_causal_dBA']:.1f} dB(A) causal at 2 ms"
        )
