"""
A road surface from an OpenCRG file
===================================

A cobblestone surface written as an ASAM OpenCRG file (with ``pyopencrg``), driven at 30 km/h: the tire envelops
the stones' edges (tandem cam, the default on a surface), which takes most of the 50-500 Hz content a point
contact would feel.
"""

import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from pyopencrg import generate

import quartercar as qc
from quartercar.specs import RoadSpec, RunSpec

rng = np.random.default_rng(3)
heights = rng.uniform(-0.006, 0.006, 400)


def cobbles(u, v):
    """Stones 10 cm long with 1.5 cm joints [m]."""
    block = np.floor(u / 0.115).astype(int) % heights.size
    return np.where(np.mod(u, 0.115) < 0.1, heights[block], -0.008) + 0.0 * v


folder = Path(tempfile.mkdtemp())
generate.from_function(cobbles, 40.0, 2.0, 0.005, 0.1).save(str(folder / "cobbles.crg"), fmt="KRBI")
stats = {}
for contact in ("tandem-cam", "none"):
    table = {"method": "profile", "profile": str(folder / "cobbles.crg"), "speed_mps": "30 km/h", "enveloping": contact}
    road = RoadSpec.from_table(table)  # as a case file's [road]: "30 km/h" is read with its unit
    result = qc.Case("hfm-rb", road=road, run=RunSpec(duration_s=4.0, transient_s=0.5)).simulate()
    stats[contact] = result
    print(contact, {band: round(v["body_acc"], 3) for band, v in result.metrics().bands.items()})

fig, ax = plt.subplots(figsize=(8, 4))
for contact, result in stats.items():
    spectrum = result.psd("body_acc")
    ax.loglog(spectrum.frequency_hz[1:], spectrum.psd["body_acc"][1:], lw=0.8, label=f"tire contact: {contact}")
ax.set_xlabel("frequency [Hz]")
ax.set_ylabel("body_acc PSD [(m/s^2)^2/Hz]")
ax.legend()
plt.show()
