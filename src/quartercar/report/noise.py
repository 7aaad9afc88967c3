"""The sound at the ear in a report: its own command (``quartercar noise``) and the study's section "At the ear"."""

from __future__ import annotations

import math
from pathlib import Path

from ..studies.noise import InteriorNoise
from .document import Document, write_report

__all__ = ["noise_frame", "noise_sentence", "latency_frame", "add_noise", "write_noise"]


def noise_frame(results: dict[str, InteriorNoise]):
    """One row per variant: dB(A) per band and overall, the RNC's attainable reduction beside each, the NTF's cover."""
    import pandas as pd

    rows = {}
    for label, result in results.items():
        row: dict = {"method": result.settings["method"]}
        for band, values in result.bands.items():
            row[f"LA {band} [dB(A)]"] = values["LA_dBA"]
            row[f"RNC {band} [dB(A)]"] = values["rnc_dBA"]  # an A-weighted reduction
            if "rnc_causal_dBA" in values:
                row[f"RNC causal {band} [dB(A)]"] = values["rnc_causal_dBA"]
        overall = result.bands["0-500"]
        row["LZ 0-500 [dB]"] = overall["LZ_dB"]
        row["mount_force_rms 0-500 [N]"] = overall["mount_force_rms_N"]
        row["NTF coverage 0-500"] = overall["ntf_coverage"]
        rows[label] = row
    frame = pd.DataFrame(rows).T
    frame.index.name = "variant"
    return frame.replace([math.inf, -math.inf], float("nan"))


def noise_sentence(results: dict[str, InteriorNoise]) -> str:
    """Level and attainable reduction per variant, in words: the non-causal bound and the causal one."""
    parts = []
    for label, r in results.items():
        overall = r.bands["0-500"]
        text = (
            f"{label}: {overall['LA_dBA']:.1f} dB(A) at the ear over 0-500 Hz, an ideal RNC on "
            f"{'+'.join(r.settings['references'])} takes {overall['rnc_dBA']:.1f} dB(A) away"
        )
        if "rnc_causal_dBA" in overall:
            text += (
                f", a causal one acting {r.causal['latency_ms']:g} ms early at {r.causal['rate_hz'] / 1e3:g} kHz "
                f"{overall['rnc_causal_dBA']:.1f} dB(A)"
            )
        parts.append(text)
    return "; ".join(parts) + "."


def latency_frame(results: dict[str, InteriorNoise]):
    """Per variant and latency: the 0-500 Hz causal bound in dB(A) and dB beside the non-causal one."""
    import pandas as pd

    rows = [{"variant": label, **row} for label, r in results.items() for row in r.causal.get("latency_table", ())]
    if not rows:
        return None
    frame = pd.DataFrame(rows).set_index(["variant", "latency_ms"])
    frame.columns = [
        "RNC 0-500 [dB(A)]",
        "RNC causal 0-500 [dB(A)]",
        "RNC causal 0-500, unweighted [dB]",
        "RNC causal, the canceller's band [dB(A)]",
    ]
    return frame


def _coverage_note(result: InteriorNoise) -> str:
    ntf = result.settings["ntf"]
    low, high = ntf["range_hz"]
    uncovered = [band for band, row in result.bands.items() if row["ntf_coverage"] < 1.0]
    return (
        f"NTF: {ntf['source']} ({'SYNTHETIC, not measured' if ntf['synthetic'] else 'measured'}), "
        f"{low:g}-{high:g} Hz, rolling off at 40 dB/decade outside"
        + (f"; columns read: {', '.join(ntf['columns'])}" if ntf.get("columns") else "")
        + ("" if ntf.get("phase", "given") == "given" else f"; phase {ntf['phase']}")
        + (f"; it covers only part of {', '.join(uncovered)} (coverage in the tables)" if uncovered else "")
        + "."
    )


def _causal_paragraph(result: InteriorNoise) -> str:
    causal = result.causal
    if "latency_table" not in causal:
        return f"Causal bound: none ({causal['note']})."
    phase = (
        f"the NTF's own phase, its transport delay {causal['transport_delay_ms']:.1f} ms"
        if causal["ntf_phase"] == "given"
        else "the minimum phase of the NTF's magnitude (no transport delay: the worst case)"
    )
    return (
        f"Causal bound: the optimal causal (Wiener-Hopf) canceller at {causal['rate_hz'] / 1e3:g} kHz that must act "
        f"{causal['latency_ms']:g} ms before the ear, minimising the A-weighted residual ({phase}; the references' "
        f"spectral factor by the {causal['factor']} method, reproducing their spectra to "
        f"{causal['factor_error']:.1g}). Only the path's transport delay buys the canceller time: a latency beyond "
        "it costs attenuation, and the references' noise costs some at any latency (the non-causal optimum "
        "smooths, using the references' future). The NTF rolls off at 40 dB/decade outside its file."
    )


def _shared_note(results: dict[str, InteriorNoise]) -> str:
    """Which variants' references are one of their LQG's accelerometers, and so carry its noise."""
    shared = {label: r.settings.get("references_sharing_lqg_noise", []) for label, r in results.items()}
    said = [f"{label} ({', '.join(names)})" for label, names in shared.items() if names]
    if not said:
        return ""
    return (
        f" In {'; '.join(said)} the reference is the LQG's own accelerometer and carries its sensor noise, below "
        "the control Nyquist frequency the noise the LQG's samples hold ([noise] shared_sensors = false: an "
        "independent one)."
    )


def add_noise(doc: Document, results: dict[str, InteriorNoise], prefix: str = "noise") -> None:
    """Section "At the ear": the levels and RNC potential per variant (table, CSV), the figure, the 1/3-octaves."""
    import matplotlib.pyplot as plt
    import pandas as pd

    from ..plotting import ear_plot, latency_plot

    first = next(iter(results.values()))
    s = first.settings
    noise = ", ".join(f"{name} {value:.3g}" for name, value in s["reference_noise_density"].items())
    doc.section("At the ear")
    doc.paragraph(
        "The pressure at the driver's ear is the mount force (what the strut transmits into the body) through the "
        f"noise transfer function; levels in dB re 20 uPa, A-weighted per IEC 61672-1, 1/3-octaves per IEC 61260-1. "
        f"RNC: the multiple coherence of the references ({noise} (m/s^2)/sqrt(Hz) of noise) with the ear gives the "
        "attainable attenuation -10 log10(1 - gamma^2) of an ideal canceller; the quarter car has one road input, "
        "so what limits it is what the references do not see coherently: their noise, the LQG's sensor noise, the "
        "sampled loop's folded lines and semi-active switching. " + _coverage_note(first) + _shared_note(results)
    )
    doc.table(noise_frame(results), f"{prefix}.csv")
    axes = ear_plot(results)
    doc.figure(axes[0].figure, f"{prefix}_ear", "A-weighted 1/3-octave levels at the ear and the RNC's potential")
    thirds = pd.concat({label: r.third_octave_frame() for label, r in results.items()}, names=["variant"])
    doc.out.write_csv(f"{prefix}_third_octaves.csv", thirds)
    doc.paragraph(noise_sentence(results) + f" 1/3-octave levels: {prefix}_third_octaves.csv.")
    doc.paragraph(_causal_paragraph(first))
    latency = latency_frame(results)
    if latency is not None:
        doc.table(latency, f"{prefix}_latency.csv")
        ax = latency_plot(results)
        doc.figure(ax.figure, f"{prefix}_latency", "The RNC's causal bound against the canceller's latency")
    plt.close("all")


def write_noise(
    results: dict[str, InteriorNoise],
    out: str | Path,
    overwrite: bool | str = False,
    command: str = "",
    figures=("png",),
) -> Path:
    """``quartercar noise``'s folder: report.html/.md, noise.json, noise.csv, the spectra and 1/3-octaves as CSV."""
    first = next(iter(results.values()))

    def fill(doc: Document) -> None:
        add_noise(doc, results)
        for label, result in results.items():
            doc.out.write_csv(f"spectrum_{label}.csv", result.spectrum_frame())

    return write_report(
        out,
        overwrite,
        command,
        figures,
        f"The sound at the ear: {first.settings['model'].upper()}",
        noise_sentence(results),
        fill,
        {"noise.json": {label: r.to_dict() for label, r in results.items()}},
        {"NTF": first.settings["ntf"]["ntf_path"], "references": ", ".join(first.settings["references"])},
    )
