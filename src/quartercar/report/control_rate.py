"""The control-rate study in a report (its own command, and a section of the published study)."""

from __future__ import annotations

from pathlib import Path

from ..model.outputs import metric_unit
from ..studies.control_rate import ControlRateResult
from .document import Document, write_report

__all__ = ["add_control_rate", "write_control_rate", "recommendation_sentence"]


def _ranges(ranges) -> str:
    if not ranges:
        return "none of the rates studied"
    return ", ".join(f"{low:.4g} Hz" if low == high else f"{low:.4g}-{high:.4g} Hz" for low, high in ranges)


def recommendation_sentence(result: ControlRateResult) -> str:
    """Which rates are recommended, as ranges, for every delay and per delay, in one sentence."""
    delays = result.delays()
    rates = result.settings.rate_list()
    text = (
        f"Recommended (of {len(rates)} rates from {min(rates):.4g} to {max(rates):.4g} Hz, exact): for every delay "
        f"studied {_ranges(result.ranges())}"
    )
    if len(delays) > 1:
        text += "; per delay: " + "; ".join(f"delay {d}: {_ranges(result.ranges(d))}" for d in delays)
    text += (
        f". A rate is recommended when its images k f_c +- f_m stay clear of the structural modes, its 20-50 and "
        f"50-500 Hz {result.output_words} is within x{result.settings.max_excess:g} of the continuous loop's, and it "
        "keeps the active car's benefit over passive: below passive in 0-20 Hz, no worse in 20-50 and 50-500 Hz"
    )
    if not result.passive:
        return text + "."
    for d in delays:
        worse = result.worse_than_passive(d)
        if worse:
            text += f". Delay {d}: {_ranges(worse)} meet the continuous-loop ratio but are worse than passive"
        if not result.ranges(d):
            best = result.best_against_passive(d)
            excess = ", ".join(f"{band} Hz x{r:.3g}" for band, r in best["against_passive"].items())
            text += (
                f". Delay {d}: no rate qualifies; the best against passive is {best['rate_hz']:.4g} Hz "
                f"({result.output_words} over passive: {excess})"
            )
    return text + "."


def add_control_rate(doc: Document, result: ControlRateResult, prefix: str = "control_rate") -> None:
    """Sections: metrics vs rate (dense), PSD per figure rate with predicted lines, peaks, recommended ranges."""
    import matplotlib.pyplot as plt
    import pandas as pd

    from ..plotting import control_rate_psd_plot, metrics_vs_rate_plot

    s = result.settings
    rates = s.rate_list()
    words, output = result.output_words, result.output
    doc.section("Control-rate study")
    modes = ", ".join(
        f"{k} {v['frequency_hz']:.2f} Hz (zeta {v['damping_ratio']:.3f})" for k, v in result.modes.items()
    )
    doc.paragraph(
        f"{s.model.upper()}{' corners on the whole car' if s.base.is_car else ''} with LQR (continuous design, "
        f"emulated) at {len(rates)} control rates from "
        f"{min(rates):.4g} to {max(rates):.4g} Hz on {s.roughness.label} at {s.roughness.speed_mps:g} m/s, each "
        "evaluated exactly (the sampled-data loop lifted to its control rate: time-averaged spectra, no "
        f"simulation, no seed). Structural modes (passive): {modes}. A sampled, held command returns what the "
        "structure does at f_m at the images |k f_c +- f_m|."
    )
    metrics = result.metrics_frame()
    axes = metrics_vs_rate_plot(
        metrics,
        (f"{output} 20-50", f"{output} 50-500"),
        title=f"{words.capitalize()} in the structure-borne bands against control rate",
    )
    doc.figure(
        axes[0].figure, f"{prefix}_metrics", f"{words.capitalize()} RMS in 20-50 and 50-500 Hz against control rate"
    )
    table = metrics.drop(columns="delay_s").rename(
        columns={c: f"{c} [{metric_unit(c)}]" for c in metrics.columns if " " in c or c == "force_rms"}
    )
    table.to_csv(doc.out.file(f"{prefix}_metrics.csv"), index=False, float_format="%.10g")
    figure_cases = result.figure_cases()
    for actuator in s.actuators:
        for delay in result.delays():
            cases = [c for c in figure_cases if c.actuator == actuator and c.delay == delay]
            if not cases:
                continue
            axes = control_rate_psd_plot(
                cases,
                s.f_max_hz,
                title=f"Exact {words} PSD per control rate: {actuator} actuator, delay {delay}",
            )
            tag = f"{prefix}_psd_{actuator}_{delay.replace(' ', '')}".replace("-", "_")
            doc.figure(
                axes[0].figure,
                tag,
                f"Exact {words} PSD per control rate, {actuator} actuator, delay "
                f"{delay}; predicted lines dotted, detected peaks circled",
            )
    peaks = result.peaks_frame()
    if len(peaks):
        doc.heading("Detected against predicted peaks (above 20 Hz), at the figure rates")
        peaks.to_csv(doc.out.file(f"{prefix}_peaks.csv"), index=False, float_format="%.10g")
        doc.paragraph(
            f"{int(peaks['matched'].sum())} of {len(peaks)} peaks of the exact PSDs (prominence >= "
            f"{s.prominence_db:g} dB, {s.resolution_hz:g} Hz grid) lie on a predicted line |k f_c +- f_m| (tolerance "
            f"max(2 Hz, 3 %)); every peak with its line: {prefix}_peaks.csv."
        )
    doc.heading("Band metrics at the figure rates (every rate: the CSV)")
    shown = metrics[metrics["rate_hz"].isin([float(r) for r in s.figure_rates])]
    doc.table(
        shown.drop(columns="delay_s")
        .rename(columns={"rate_hz": "rate [Hz]"})
        .set_index(["actuator", "rate [Hz]", "delay"]),
        f"{prefix}_metrics_figure_rates.csv",
    )
    doc.heading("Recommended control rates")
    reference = ", ".join(
        f"{a} actuator {v['20-50']:.3g} and {v['50-500']:.3g} m/s^2" for a, v in result.continuous.items()
    )
    doc.paragraph(
        "A rate is recommended at a delay when its modulation lines k f_c +- f_m (k >= 1) stay clear of the "
        f"structural modes (three half-power half-widths) and its exact 20-50 and 50-500 Hz {words} "
        f"is at most x{s.max_excess:g} the continuous loop's ({reference} in 20-50 and 50-500 Hz) with every "
        "actuator studied."
    )
    rows = {}
    for delay in result.delays():
        rows[f"delay {delay}"] = {"recommended rates": _ranges(result.ranges(delay))}
    rows["every delay"] = {"recommended rates": _ranges(result.ranges())}
    doc.table(pd.DataFrame(rows).T, f"{prefix}_recommended_ranges.csv")
    reasons = pd.DataFrame(
        {
            r["rate_hz"]: {
                "lines clear": r["lines_clear"],
                **{f"delay {d}": v["recommended"] for d, v in r["per_delay"].items()},
                **{f"delay {d}, worst ratio": v["worst_ratio"] for d, v in r["per_delay"].items()},
                "every delay": r["recommended"],
                "reason": r["reason"],
            }
            for r in result.recommendation
        }
    ).T
    reasons.index.name = "rate [Hz]"
    reasons.to_csv(doc.out.file(f"{prefix}_recommendation.csv"))
    doc.paragraph(recommendation_sentence(result) + f" Every rate with its reason: {prefix}_recommendation.csv.")
    plt.close("all")


def write_control_rate(
    result: ControlRateResult, out: str | Path, overwrite: bool | str = False, command: str = "", figures=("png",)
) -> Path:
    """The control-rate study as its own report folder."""
    return write_report(
        out,
        overwrite,
        command,
        figures,
        f"Control-rate study: {result.settings.model.upper()} ({result.parameters.name})",
        "Modulation lines of the sampled-data loop and the rates that keep them off the structure (exact).",
        lambda doc: add_control_rate(doc, result),
        {"control_rate.json": result.to_dict()},
        {**result.settings.to_dict(), "parameter set": result.parameters.name},
    )
