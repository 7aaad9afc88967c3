"""The sound at the ear in a report: its own command (``quartercar noise``) and the study's section "At the ear"."""

from __future__ import annotations

import math
from pathlib import Path

from ..studies.noise import InteriorNoise
from .document import Document, write_report

__all__ = ["noise_frame", "noise_sentence", "add_noise", "write_noise"]


def noise_frame(results: dict[str, InteriorNoise]):
    """One row per variant: dB(A) per band and overall, the RNC's attainable reduction beside each, the NTF's cover."""
    import pandas as pd

    rows = {}
    for label, result in results.items():
        row: dict = {"method": result.settings["method"]}
        for band, values in result.bands.items():
            row[f"LA {band} [dB(A)]"] = values["LA_dBA"]
            row[f"RNC {band} [dB(A)]"] = values["rnc_dBA"]  # an A-weighted reduction
        overall = result.bands["0-500"]
        row["LZ 0-500 [dB]"] = overall["LZ_dB"]
        row["mount_force_rms 0-500 [N]"] = overall["mount_force_rms_N"]
        row["NTF coverage 0-500"] = overall["ntf_coverage"]
        rows[label] = row
    frame = pd.DataFrame(rows).T
    frame.index.name = "variant"
    return frame.replace([math.inf, -math.inf], float("nan"))


def noise_sentence(results: dict[str, InteriorNoise]) -> str:
    """Level and attainable reduction per variant, in words."""
    parts = [
        f"{label}: {r.bands['0-500']['LA_dBA']:.1f} dB(A) at the ear over 0-500 Hz, an ideal RNC on "
        f"{'+'.join(r.settings['references'])} takes {r.bands['0-500']['rnc_dBA']:.1f} dB(A) away"
        for label, r in results.items()
    ]
    return "; ".join(parts) + "."


def _coverage_note(result: InteriorNoise) -> str:
    ntf = result.settings["ntf"]
    low, high = ntf["range_hz"]
    uncovered = [band for band, row in result.bands.items() if row["ntf_coverage"] < 1.0]
    return (
        f"NTF: {ntf['source']} ({'SYNTHETIC, not measured' if ntf['synthetic'] else 'measured'}), "
        f"{low:g}-{high:g} Hz, zero outside"
        + (f"; columns read: {', '.join(ntf['columns'])}" if ntf.get("columns") else "")
        + ("" if ntf.get("phase", "given") == "given" else f"; phase {ntf['phase']}")
        + (f"; it covers only part of {', '.join(uncovered)} (coverage in the tables)" if uncovered else "")
        + "."
    )


def add_noise(doc: Document, results: dict[str, InteriorNoise], prefix: str = "noise") -> None:
    """Section "At the ear": the levels and RNC potential per variant (table, CSV), the figure, the 1/3-octaves."""
    import matplotlib.pyplot as plt
    import pandas as pd

    from ..plotting import ear_plot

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
        "sampled loop's folded lines and semi-active switching. " + _coverage_note(first)
    )
    doc.table(noise_frame(results), f"{prefix}.csv")
    axes = ear_plot(results)
    doc.figure(axes[0].figure, f"{prefix}_ear", "A-weighted 1/3-octave levels at the ear and the RNC's potential")
    thirds = pd.concat({label: r.third_octave_frame() for label, r in results.items()}, names=["variant"])
    doc.out.write_csv(f"{prefix}_third_octaves.csv", thirds)
    doc.paragraph(noise_sentence(results) + f" 1/3-octave levels: {prefix}_third_octaves.csv.")
    delays = "; ".join(
        f"{label}: "
        + ", ".join(f"{name} leads by {v['delay_ms']:.1f} ms" for name, v in r.causality.items() if isinstance(v, dict))
        for label, r in results.items()
        if all(isinstance(v, dict) and v["delay_ms"] is not None for v in r.causality.values() if isinstance(v, dict))
    )
    notes = " ".join(
        dict.fromkeys(f"{r.causality['note'][0].upper()}{r.causality['note'][1:]}." for r in results.values())
    )
    doc.paragraph(f"Causality (RNC latency {first.causality['latency_ms']:g} ms): {delays or 'no delay'}. {notes}")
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
