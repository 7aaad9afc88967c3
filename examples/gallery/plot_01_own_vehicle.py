"""
Your own vehicle from five values
=================================

Give the values you know (sprung and unsprung mass, suspension stiffness and damping, tire stiffness) on a built-in
base; quartercar derives the rest of the high-frequency model by the identities and says where each value came
from. Then compare the 2-mass model with HFM-RB's body acceleration per road velocity.
"""

import matplotlib.pyplot as plt

import quartercar as qc
from quartercar.model import parameters_from_dict
from quartercar.plotting import bode_plot

suv = parameters_from_dict(
    {
        "name": "suv-corner",
        "base": "c-class",
        "parameters": {
            "sprung_mass": 450.0,  # kg
            "unsprung_mass": 50.0,  # kg
            "suspension_stiffness": "35 N/mm",
            "suspension_damping": 2500.0,  # N s/m
            "tire_stiffness": 280000.0,  # N/m
        },
    },
    "an SUV corner",
)
print({name: suv.provenance.origin(name) for name in ("sprung_mass", "ring_mass", "bushing_stiffness")})

# %%
# The modes of both models and their body-acceleration responses:
for model in ("lfm", "hfm-rb"):
    case = qc.Case(model, suv)
    print(model, [f"{m.label} {m.damped_frequency_hz:.2f} Hz" for m in case.modal().modes[:3]])

responses = [qc.Case(m, suv).frequency_response("body_acc") for m in ("lfm", "hfm-rb")]
bode_plot(responses, title="SUV corner: body acceleration per road velocity")
plt.show()
