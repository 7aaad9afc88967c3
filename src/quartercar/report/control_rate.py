"""The control-rate study in a report (its own command, and a section of the published study)."""

from __future__ import annotations

from pathlib import Path

from ..model.outputs import metric_unit
from ..studies.control_rate import ControlRateResult
from .document import Document, write_report

__all__ = ["add_control_rate", "write_control_rate", "recommendation_sentence"]


def _rates(rates) -> str:
    return ", ".join(f"{r:g}" for r in rates) + " Hz" if rates else "none of the rates studied"


def recommendation_sentence(result: ControlRateResult) -> str:
    """Which rates are recommended, for every delay and per delay, in one sentence."""
    delays = list(dict.fromkeys(c.delay for c in result.cases))
    text = f"Recommended for every delay studied: {_rates(result.recommended())}"
    if len(delays) > 1:
        text += "; per delay: " + "; ".join(f"delay {d}: {_rates(result.recommended(d))}" for d in delays)
    return text + (
        ". Rates whose images k f_c +- f_m land on a structural mode (integer relations between f_c and the "
        "modal frequencies) are avoided, and so are rates whose measured vibration the delay raises."
    )


def add_control_rate(doc: Document, result: ControlRateResult, prefix: str = "control_rate") -> None:
    """Sections: PSD per rate with predicted lines, detected-vs-predicted table, metrics vs rate, recommendation."""
    import matplotlib.pyplot as plt
    import pandas as pd

    from ..plotting import control_rate_psd_plot, metrics_vs_rate_plot

    s = result.settings
    doc.section("Control-rate study")
    modes = ", ".join(
        f"{k} {v['frequency_hz']:.2f} Hz (zeta {v['damping_ratio']:.3f})" for k, v in result.modes.items()
    )
    doc.paragraph(
        f"{s.model.upper()} with LQR (continuous design, emulated) at each control rate on the same road "
        f"({s.roughness.label}, {s.roughness.speed_mps:g} m/s, {s.duration_s:g} s, seed {s.seed}). Structural modes "
        f"(passive): {modes}. A sampled, held command returns what the structure does at f_m at the images "
        "|k f_c +- f_m|; dotted lines mark them (k >= 1), circles the detected PSD peaks above 20 Hz "
        f"(prominence >= {s.prominence_db:g} dB, {s.peak_segment_s:g} s Welch segments)."
    )
    for actuator in s.actuators:
        for delay in dict.fromkeys(c.delay for c in result.cases):
            cases = [c for c in result.cases if c.actuator == actuator and c.delay == delay]
            if not cases:
                continue
            axes = control_rate_psd_plot(
                cases, s.f_max_hz, title=f"Body acceleration PSD per control rate: {actuator} actuator, delay {delay}"
            )
            tag = f"{prefix}_psd_{actuator}_{delay.replace(' ', '')}".replace("-", "_")
            doc.figure(
                axes[0].figure,
                tag,
                f"Body acceleration PSD per control rate, {actuator} actuator, delay "
                f"{delay}; predicted lines dotted, detected peaks circled",
            )
    peaks = result.peaks_frame()
    doc.heading("Detected against predicted peaks (above 20 Hz)")
    matched = int(peaks["matched"].sum()) if len(peaks) else 0
    result.peaks_frame().to_csv(doc.out.file(f"{prefix}_peaks.csv"), index=False, float_format="%.10g")
    doc.paragraph(
        f"{matched} of {len(peaks)} detected peaks lie on a predicted line |k f_c +- f_m| (tolerance "
        f"max(2 Hz, 3 %, 2 bins)); every peak with its line: {prefix}_peaks.csv."
    )
    metrics = result.metrics_frame().drop(columns="delay_s")
    metrics = metrics.rename(
        columns={c: f"{c} [{metric_unit(c)}]" for c in metrics.columns if " " in c or c == "force_rms"}
    )
    doc.heading("Band metrics against control rate")
    doc.table(
        metrics.rename(columns={"rate_hz": "rate [Hz]"}).set_index(["actuator", "rate [Hz]", "delay"]),
        f"{prefix}_metrics.csv",
    )
    axes = metrics_vs_rate_plot(
        result.metrics_frame(), title="Body acceleration in the structure-borne bands against control rate"
    )
    doc.figure(axes[0].figure, f"{prefix}_metrics", "Body acceleration RMS in 20-50 and 50-500 Hz against control rate")
    doc.heading("Recommended control rates")
    reference = ", ".join(
        f"{a} actuator {v['20-50']:.3g} and {v['50-500']:.3g} m/s^2" for a, v in result.continuous.items()
    )
    doc.paragraph(
        "A rate is recommended at a delay when its modulation lines k f_c +- f_m (k >= 1) stay clear of the "
        f"structural modes (three half-power half-widths) and its measured 20-50 and 50-500 Hz body acceleration "
        f"is at most x{s.max_excess:g} the continuous loop's ({reference} in 20-50 and 50-500 Hz) with every "
        "actuator studied. The table gives, per delay, the worst ratio to the continuous loop."
    )
    rows = {}
    for r in result.recommendation:
        row = {"lines clear": r["lines_clear"]}
        for delay, v in r["per_delay"].items():
            row[f"delay {delay}"] = f"{'yes' if v['recommended'] else 'no'} (x{v['worst_ratio']:.2f})"
        rows[r["rate_hz"]] = {**row, "every delay": r["recommended"], "reason": r["reason"]}
    table = pd.DataFrame(rows).T
    table.index.name = "rate [Hz]"
    doc.table(table.drop(columns="reason"), f"{prefix}_recommendation.csv")
    table[["reason"]].to_csv(doc.out.file(f"{prefix}_recommendation_reasons.csv"))
    doc.paragraph(recommendation_sentence(result))
    plt.close("all")


def write_control_rate(
    result: ControlRateResult, out: str | Path, overwrite: bool = False, command: str = "", figures=("png",)
) -> Path:
    """The control-rate study as its own report folder."""
    return write_report(
        out,
        overwrite,
        command,
        figures,
        f"Control-rate study: {result.settings.model.upper()} ({result.parameters.name})",
        "Modulation lines of the sampled-data loop and the rates that keep them off the structure.",
        lambda doc: add_control_rate(doc, result),
        {"control_rate.json": result.to_dict()},
        {**result.settings.to_dict(), "parameter set": result.parameters.name},
    )
