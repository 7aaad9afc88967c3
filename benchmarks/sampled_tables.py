"""The tables of ``docs/model.md``, "Exact sampled-data analysis": every number exact (no simulation, no seed).

1. The gap between the digital loop and its continuous counterpart as the control rate rises (LQR emulated,
   A-HFM-RB-AD1, no delay): body acceleration RMS per band, sampled over continuous.
2. Which design is best on the loop that runs: the exact unified objective and the band values of the emulated
   continuous LQR, the discrete LQR (with and without the actuator state) and the LQG, A-HFM-RB-AD1 at 1 kHz.

Run: python benchmarks/sampled_tables.py
"""

from __future__ import annotations

from quartercar import Case
from quartercar.specs import ActuatorSpec, LqgSpec, LqrSpec
from quartercar.specs.controllers import DEFAULT_WEIGHTS

AD1 = ActuatorSpec("first-order")
WEIGHTS = list(DEFAULT_WEIGHTS.output_weights())
DESIGNS = {
    "LQR, continuous design emulated (the published one)": LqrSpec(),
    "LQR, discrete design at the control period": LqrSpec(design="discrete"),
    "LQR, discrete design with the actuator state": LqrSpec(design="discrete", include_actuator=True),
    "LQG, accelerometers + deflection (with noise)": LqgSpec(),
    "LQG, accelerometers only (with noise)": LqgSpec(sensors=("body_acc", "wheel_acc")),
    "LQG, accelerometers + deflection, rho_hf = 10": LqgSpec(hf_weight=10.0),
}


def gap_table() -> None:
    base = Case("hfm-rb", controller=LqrSpec(), actuator=AD1)
    continuous = base.bands("continuous")
    print("| control rate [Hz] | 0-20 Hz | 20-50 Hz | 50-500 Hz |")
    print("|---|---|---|---|")
    for rate in (250.0, 500.0, 1000.0, 2500.0, 5000.0, 10000.0):
        sampled = base.with_value("loop.control_rate_hz", rate).bands("sampled")
        gaps = [sampled.value(b, "body_acc") / continuous.value(b, "body_acc") - 1 for b in ("0-20", "20-50", "50-500")]
        print(f"| {rate:g} | " + " | ".join(f"{100 * g:+.1f} %" for g in gaps) + " |")
    values = " / ".join(f"{continuous.value(b, 'body_acc'):.4g}" for b in ("0-20", "20-50", "50-500"))
    print(f"\ncontinuous counterpart: {values} m/s^2")


def design_table() -> None:
    print("| design | J exact [(m/s^2)^2] | 0-20 Hz | 20-50 Hz | 50-500 Hz | force RMS [N] |")
    print("|---|---|---|---|---|---|")
    for label, spec in DESIGNS.items():
        case = Case("hfm-rb", controller=spec, actuator=AD1)
        loop = case.sampled(outputs=WEIGHTS)
        stats = case.bands("sampled")
        bands = " | ".join(f"{stats.value(b, 'body_acc'):.4g}" for b in ("0-20", "20-50", "50-500"))
        print(f"| {label} | {loop.objective():.5f} | {bands} | {stats.force_rms:.1f} |")


if __name__ == "__main__":
    gap_table()
    print()
    design_table()
