"""The ear in the car in a report (``quartercar noise --vehicle car``): per seat the levels and the bounds, the path
contributions, the reference sets against their number and the latency, and what the model leaves out."""

from __future__ import annotations

import math
from pathlib import Path

from ..studies.car_noise_result import CarInteriorNoise
from .document import Document, write_report

__all__ = ["seat_frame", "selection_frame", "contribution_frame", "car_noise_sentence", "write_car_noise"]

#: What the model has and lacks as sources of incoherence between a car's references and its seats.
INCOHERENCE = (
    "Present in the model, as what keeps references from seeing a seat's pressure: the two tracks (partly coherent), "
    "the four wheels, the rear's wheelbase delay, each reference's own noise and a digital ECS's folded lines. "
    "Absent: the fore-aft and lateral spindle forces, the paths other than the strut tops (lower-arm bushings, "
    "anti-roll bar links) and the flexible body; each would add pressure the vertical references do not see. So "
    "the bounds here stand above what production systems report (3-5 dB(A) with 4-8 accelerometers); the model is "
    "not tuned toward them."
)


def seat_frame(results: dict[str, CarInteriorNoise]):
    """One row per variant and seat: dB(A) per band and overall, the bounds beside each, the bands' references."""
    import pandas as pd

    rows = {}
    for label, result in results.items():
        for seat, data in result.seats.items():
            row: dict = {"method": result.settings["method"], "references": "+".join(data["references"])}
            for band, values in data["bands"].items():
                row[f"LA {band} [dB(A)]"] = values["LA_dBA"]
                row[f"RNC {band} [dB(A)]"] = values["rnc_dBA"]
                row[f"RNC causal {band} [dB(A)]"] = values.get("rnc_causal_dBA", math.nan)
            rows[label, seat] = row
    frame = pd.DataFrame(rows).T
    frame.index.names = ["variant", "seat"]
    return frame


def selection_frame(results: dict[str, CarInteriorNoise]):
    """One row per variant, seat and set size (and the ECS's sensors): the set, its 0-500 Hz bounds, the causal one
    per latency."""
    import pandas as pd

    rows = []
    for label, result in results.items():
        for seat, chosen in result.selection.items():
            for row in chosen:
                rows.append(
                    {
                        "variant": label,
                        "seat": seat,
                        "n": row["n"],
                        "references": "+".join(row["references"]),
                        "rnc_dBA": row["rnc_dBA"],
                        **{f"rnc_causal_dBA at {k}": v for k, v in row["rnc_causal_by_latency"].items()},
                    }
                )
            ecs = result.seats[seat].get("ecs")
            if not ecs:
                continue
            rows.append(
                {
                    "variant": label,
                    "seat": seat,
                    "n": len(ecs["references"]),
                    "references": "the ECS's sensors",
                    "rnc_dBA": ecs["0-500"]["rnc_dBA"],
                    f"rnc_causal_dBA at {result.causal['latency_ms']:g} ms": ecs["0-500"]["rnc_causal_dBA"],
                }
            )
    return pd.DataFrame(rows).set_index(["variant", "seat", "n"])


def contribution_frame(results: dict[str, CarInteriorNoise]):
    """One row per variant, seat and band: each mount's partial contribution [dB(A)], the coherent and incoherent
    sums and the ranking."""
    import pandas as pd

    rows = []
    for label, result in results.items():
        for seat, data in result.seats.items():
            for band, paths in data["paths"].items():
                rows.append(
                    {
                        "variant": label,
                        "seat": seat,
                        "band": band,
                        **{f"{m} [dB(A)]": c[band] for m, c in data["contributions"].items()},
                        "coherent [dB(A)]": paths["coherent_LA_dBA"],
                        "incoherent [dB(A)]": paths["incoherent_LA_dBA"],
                        "cross terms [dB]": paths["cross_terms_dB"],
                        "ranking": ">".join(paths["ranking"]),
                    }
                )
    return pd.DataFrame(rows).set_index(["variant", "seat", "band"])


def car_noise_sentence(results: dict[str, CarInteriorNoise]) -> str:
    """Per variant and seat, the level and the bounds of its bands' set, in words."""
    parts = []
    for label, r in results.items():
        for seat, data in r.seats.items():
            overall = data["bands"]["0-500"]
            parts.append(
                f"{label}, {seat}: {overall['LA_dBA']:.1f} dB(A) over 0-500 Hz; RNC on {'+'.join(data['references'])} "
                f"{overall['rnc_dBA']:.1f} dB(A) ideal, {overall.get('rnc_causal_dBA', math.nan):.1f} causal at "
                f"{r.causal['latency_ms']:g} ms"
            )
    return "; ".join(parts) + "."


def add_car_noise(doc: Document, results: dict[str, CarInteriorNoise]) -> None:
    """The section "In the car": tables (CSV), the contribution and selection figures, the model's limits."""
    import matplotlib.pyplot as plt

    from ..plotting import contribution_plot, selection_plot

    first = next(iter(results.values()))
    s = first.settings
    doc.section("In the car")
    doc.paragraph(
        f"{s['car']} with {s['corner_model'].upper()} corners, road {s['road']}, tire contact: {s['tire_contact']}; "
        "method per variant in the table. Each seat's pressure is the four strut-top forces through their noise "
        "transfer functions, p = sum h_i F_i, "
        "its spectrum h^H G h from the forces' exact cross-spectral matrix (G_ij = E[conj(F_i) F_j]). Levels in dB "
        "re 20 uPa, A-weighted per IEC 61672-1. The RNC's reference sets are chosen per seat from "
        f"{len(s['candidates'])} candidates ({s['selection']}) on the non-causal bound; each chosen set's causal "
        f"bound is that of a canceller at {first.causal['rate_hz'] / 1e3:g} kHz acting "
        f"{first.causal['latency_ms']:g} ms early (Wilson's multichannel spectral factor)."
    )
    doc.table(seat_frame(results), "seats.csv")
    for label, result in results.items():
        doc.out.write_csv(f"third_octaves_{label}.csv", result.third_octave_frame())
        spectra = result.spectrum_frame()
        if spectra is not None:
            doc.out.write_csv(f"spectrum_{label}.csv", spectra)
    doc.paragraph(
        car_noise_sentence(results) + " Per seat and 1/3-octave: third_octaves_<variant>.csv; the spectra: "
        "spectrum_<variant>.csv."
    )
    doc.heading("Which corner makes which band")
    doc.table(contribution_frame(results), "contributions.csv")
    for label, result in results.items():
        axes = contribution_plot(result)
        doc.figure(axes.ravel()[0].figure, f"contributions_{label}", f"{label}: path contributions per 1/3-octave")
    doc.heading("Reference sets")
    doc.table(selection_frame(results), "selection.csv")
    for label, result in results.items():
        axes = selection_plot(result)
        doc.figure(axes[0].figure, f"selection_{label}", f"{label}: the attainable reduction against n and latency")
    doc.paragraph(INCOHERENCE)
    for label, result in results.items():
        if result.causal.get("note"):
            doc.paragraph(f"Note ({label}): {result.causal['note']}.")
    plt.close("all")


def write_car_noise(
    results: dict[str, CarInteriorNoise],
    out: str | Path,
    overwrite: bool | str = False,
    command: str = "",
    figures=("png",),
) -> Path:
    """``quartercar noise --vehicle car``'s folder: report.html/.md, noise.json, seats.csv, contributions.csv,
    selection.csv, the figures."""
    first = next(iter(results.values()))
    return write_report(
        out,
        overwrite,
        command,
        figures,
        f"The sound in the car: {first.settings['case']}",
        car_noise_sentence(results),
        lambda doc: add_car_noise(doc, results),
        {"noise.json": {label: r.to_dict() for label, r in results.items()}},
        {"NTF": first.settings["ntf"]["ntf_path"], "candidates": ", ".join(first.settings["candidates"])},
    )
