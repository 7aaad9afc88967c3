"""The full-band front in a report (its own command, ``quartercar pareto``, and a section of the study)."""

from __future__ import annotations

from pathlib import Path

from ..model.outputs import metric_unit
from ..studies.pareto import PARETO_CONTROLLERS, ParetoResult
from .document import Document, write_report

__all__ = ["add_pareto", "write_pareto", "front_sentence"]


def front_sentence(result: ParetoResult) -> str:
    """What the largest band weight buys and costs against the unweighted design, per controller."""
    frame = result.frame()
    comfort, _, travel, tire, _, high = list(frame.columns)[:6]  # the roles of the points' metrics
    parts = []
    for controller, group in frame.groupby(level="controller", sort=False):
        first, last = group.iloc[0], group.iloc[-1]
        weight = group.index[-1][1]

        def change(column, first=first, last=last):
            return f"{100 * (last[column] / first[column] - 1):+.0f} %"

        parts.append(
            f"{controller} at rho_hf = {weight:g} against {group.index[0][1]:g}: {high} {change(high)}, {comfort} "
            f"{change(comfort)}, {tire} {change(tire)}, {travel} {change(travel)}, force {change('force_rms')}"
        )
    return "; ".join(parts) + "."


def add_pareto(doc: Document, result: ParetoResult, prefix: str = "pareto") -> None:
    """Section: the front's figure, its table (CSV) and what the band weight buys and costs."""
    import matplotlib.pyplot as plt

    from ..plotting import pareto_plot

    s = result.settings
    case = s.base
    doc.section("Full-band design: the front of comfort against structure-borne vibration")
    vehicle = (
        f"the whole car ({case.parameters.name}) of {case.model.upper()} corners" if case.is_car else case.model.upper()
    )
    weighed = "each corner's body acceleration" if case.is_car else "the body acceleration"
    doc.paragraph(
        f"{vehicle} with the {case.actuator.kind} actuator at {case.loop.control_rate_hz:g} Hz on "
        f"{case.roughness.label if case.roughness else case.road.method}. "
        f"Each controller minimises the unified objective plus rho_hf times {weighed} through a "
        f"{s.hf_band_hz[0]:g}-{s.hf_band_hz[1]:g} Hz Butterworth band-pass (a shaping-filter state appended to the "
        "design plant; discrete design at the control rate). lqr: every state, noiseless; lqg: the Kalman filter on "
        f"{', '.join(PARETO_CONTROLLERS['lqg'])} with the source's sensor noise. rho_hf = 0 is the unweighted design. "
        + (
            "Values exact: the sampled-data loop as it runs, without simulation."
            if result.to_dict()["method"] == "sampled"
            else f"Values from the sampled-loop simulation ({case.run.duration_s:g} s, the same road for every point)."
        )
    )
    frame = result.frame()
    axes = pareto_plot(frame)
    doc.figure(axes[0].figure, f"{prefix}_front", "The full-band front; numbers are rho_hf")
    shown = frame.rename(columns={c: f"{c} [{metric_unit(c)}]" for c in frame.columns})
    doc.table(shown, f"{prefix}.csv")
    doc.paragraph(front_sentence(result))
    plt.close("all")


def write_pareto(
    result: ParetoResult, out: str | Path, overwrite: bool | str = False, command: str = "", figures=("png",)
) -> Path:
    """The front as its own report folder: report.html/.md, pareto.csv, pareto.json and the figure."""
    s = result.settings
    return write_report(
        out,
        overwrite,
        command,
        figures,
        f"Full-band front: {s.base.model.upper()}",
        "0-20 Hz comfort against 50-500 Hz body acceleration as the band weight grows.",
        lambda doc: add_pareto(doc, result),
        {"pareto.json": result.to_dict()},
        {"controllers": ", ".join(s.controllers), "hf weights": str(s.hf_weights)},
    )
