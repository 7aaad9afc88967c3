"""The switching study in a report (``quartercar semiactive-study``, and a compact section of the study)."""

from __future__ import annotations

from pathlib import Path

from ..model.outputs import metric_unit
from ..studies.switching import SwitchingResult
from .document import Document, write_report

__all__ = ["add_switching", "write_switching", "switching_sentence"]

COLUMNS = (
    "body_acc 0-20",
    "tire_load 0-20",
    "body_acc 20-50",
    "body_acc 50-500",
    "damper_force 50-500",
    "coherence 20-50",
    "coherence 50-500",
)


def switching_sentence(result: SwitchingResult) -> str:
    """What the switching adds in 50-500 Hz (the valve at once against passive) and what the slowest valve removes."""
    frame = result.frame()
    s = result.settings
    passive = frame.loc["passive", "damper_force 50-500"]
    fast, slow = s.valve_ms[0], s.valve_ms[-1]
    parts = []
    for law in s.laws:
        for command in s.commands:
            a = frame.loc[f"{law} {command} {fast:g} ms", "damper_force 50-500"]
            b = frame.loc[f"{law} {command} {slow:g} ms", "damper_force 50-500"]
            parts.append(f"{law} {command} {a / passive:.2f} -> {b / passive:.2f}")
    return (
        f"Damper force 50-500 Hz against the passive damper's ({passive:.1f} N), valve {fast:g} ms -> {slow:g} ms: "
        + "; ".join(parts)
        + "."
    )


def add_switching(doc: Document, result: SwitchingResult, prefix: str = "switching") -> None:
    """Section: the table of every run, the spectra figure, and what the switching adds and the valve removes."""
    import matplotlib.pyplot as plt

    from ..plotting import switching_plot

    s, frame = result.settings, result.frame()
    case = s.base
    doc.section("Semi-active switching and the valve")
    road = case.roughness.label if case.roughness else case.road.method
    vehicle = case.model.upper()
    if case.is_car:
        name = case.parameters.name
        vehicle = f"The whole car ({name}, {vehicle} corners, a damper at every corner), read at its front-left corner"
    doc.paragraph(
        f"{vehicle}, {case.run.duration_s:g} s on {road} at {case.road.speed_mps:g} m/s, control at "
        f"{case.loop.control_rate_hz:g} Hz. Laws: {', '.join(s.laws)}; "
        f"commands: {', '.join(s.commands)} (on-off: c_min or c_max; stepped: the nearest of 16 levels; continuous: "
        f"any value); valve time constants {', '.join(f'{t:g}' for t in s.valve_ms)} ms (first-order lag; 0: at "
        "once). Linear damper, no end stops; the damper loop as built, beside the passive damper and the LQR. "
        "coherence: magnitude-squared wheel-to-body coherence averaged over the band (Welch, 1 s Hann segments; "
        f"bias floor {frame['coherence_bias_floor'].iloc[0]:.3f} for independent signals), what "
        "road-noise cancellation relies on."
    )
    axes = switching_plot(result)
    doc.figure(axes[0].figure, f"{prefix}_spectra", "Body acceleration and damper force PSDs; damper force 50-500 Hz")
    shown = frame[[c for c in COLUMNS if c in frame.columns]]
    doc.table(shown.rename(columns={c: f"{c} [{metric_unit(c)}]" for c in shown.columns}), f"{prefix}.csv")
    doc.paragraph(switching_sentence(result))
    plt.close("all")


def write_switching(
    result: SwitchingResult, out: str | Path, overwrite: bool | str = False, command: str = "", figures=("png",)
) -> Path:
    """The switching study as its own report folder: report.html/.md, switching.csv, switching.json, figure."""
    return write_report(
        out,
        overwrite,
        command,
        figures,
        f"Semi-active switching study: {result.settings.base.model.upper()}",
        "What semi-active switching adds in 50-500 Hz and how much the valve takes out.",
        lambda doc: add_switching(doc, result),
        {"switching.json": result.to_dict()},
        {"elapsed": f"{result.elapsed_s:.1f} s", **{k: str(v) for k, v in result.settings.to_dict().items()}},
    )
