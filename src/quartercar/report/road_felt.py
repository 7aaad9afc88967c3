"""The study's section "The road the tire feels": band values with and without enveloping, the claims that hold."""

from __future__ import annotations

from ..studies.road_felt import CONTACTS, RoadFeltResult
from .document import Document

__all__ = ["add_road_felt", "road_felt_sentence", "bands_table", "claims_table"]

_LABEL = {"none": "point contact", "moving-mean": "moving mean", "tandem-cam": "tandem cam"}


def road_felt_sentence(result: RoadFeltResult) -> str:
    """What the enveloping changes in 50-500 Hz and 0-20 Hz, and which continuous-loop claims still hold."""

    def high(contact: str, variant: str) -> float:
        return result.bands[contact][variant].value("50-500", "body_acc")

    parts = []
    for variant in result.bands["none"]:
        changes = ", ".join(
            f"{_LABEL[c]} {100 * (high(c, variant) / high('none', variant) - 1):+.0f} %" for c in CONTACTS[1:]
        )
        parts.append(f"{variant} 50-500 Hz body acceleration: {changes}")
    held = {c: result.held(c) for c in CONTACTS[1:]}
    changed = sorted({c["id"] for c in result.claims} - set(held["tandem-cam"]))
    total = len(result.claims)
    text = "; ".join(parts) + (
        f". Of the {total} claims judged on the continuous loop, {len(held['tandem-cam'])} keep their verdict with the "
        f"tandem cam and {len(held['moving-mean'])} with the moving mean"
    )
    return text + (f"; with the tandem cam the verdict changes for {', '.join(changed)}." if changed else ".")


def bands_table(bands: dict, labels: dict, level: str):
    """The band values of ``{choice: {variant: BandStatistics}}`` as a frame indexed by variant and ``level``."""
    import pandas as pd

    rows = {}
    for choice, per in bands.items():
        for variant, stats in per.items():
            rows[(variant, labels[choice])] = {
                "body_acc 0-20 [m/s^2]": stats.value("0-20", "body_acc"),
                "tire_load 0-20 [N]": stats.value("0-20", "tire_load"),
                "body_acc 20-50 [m/s^2]": stats.value("20-50", "body_acc"),
                "body_acc 50-500 [m/s^2]": stats.value("50-500", "body_acc"),
            }
    table = pd.DataFrame(rows).T
    table.index.names = ["variant", level]
    return table


def claims_table(claims: list, labels: dict):
    """The claims judged per choice (:func:`~quartercar.studies.reproduction.verdict.judge_continuous`) as a frame."""
    import pandas as pd

    table = pd.DataFrame(
        {
            row["id"]: {"text": row["claim"], **{labels[c]: f"{row[c]['value']} ({row[c]['verdict']})" for c in labels}}
            for row in claims
        }
    ).T
    table.index.name = "claim"
    return table


def add_road_felt(doc: Document, result: RoadFeltResult) -> None:
    """Section: the band table per contact, the claims per contact, where the road model stops."""

    doc.section("The road the tire feels")
    doc.paragraph(
        "The published comparison feeds the random road into the tire at one point. A tire envelops wavelengths "
        "shorter than its contact patch: at 20 m/s, 50-500 Hz means 2.5-25 cycles/m, wavelengths of 40 to 4 cm. "
        "Each variant again, exactly, with the tire's enveloping as a gain on the road's spectrum: "
        + "; ".join(result.contacts[c] for c in CONTACTS)
        + "."
    )
    doc.table(bands_table(result.bands, _LABEL, "tire contact"), "road_felt_bands.csv")
    if result.cam_gain:
        import matplotlib.pyplot as plt

        g = result.cam_gain
        fig, ax = plt.subplots(figsize=(7, 4), constrained_layout=True)
        keep = g["n"] >= 0.1
        ax.loglog(g["n"][keep], g["estimate"][keep], ".", ms=2, color="0.6", label="one cam on the road (Welch)")
        ax.loglog(g["n"][keep], g["fitted"][keep], "-", color="C0", label="one cam, fitted 1 / (1 + (n / n_c)^p)")
        ax.loglog(g["n"][keep], g["tandem"][keep], "-", color="C1", lw=0.8, label="tandem: cos^2(pi n l_s) x fit")
        ax.set(xlabel="spatial frequency n [cycles/m]", ylabel="|H(n)|^2", ylim=(1e-4, 2.0))
        ax.set_title("Tandem-cam gain on the random road: fit vs time-domain response", fontsize=10)
        ax.legend(fontsize=8)
        ax.grid(True, which="both", alpha=0.3)
        doc.figure(fig, "road_felt_cam_gain", "One cam's gain on 400 m of the road, its fit, and the tandem's gain")
        plt.close(fig)
    if result.lengths:
        doc.heading("The contact length: MF-Tyre 6.1's, a footprint's and the geometric chord")
        doc.paragraph(
            "The enveloping's scale is the contact length ([tire] contact_length). MF-Tyre 6.1's relation is the "
            "default; 110 mm stands for a length a footprint test could give (an example, not this tire's "
            "measurement); the geometric chord 2 sqrt(2 r_0 delta) of a rigid circle, the earlier default, is about "
            "1.7 times what tires have and so filters 50-500 Hz far more: "
            + "; ".join(f"{label}: {model}" for label, model in result.length_models.items())
            + "."
        )
        frames = {
            (label, _LABEL[c]): per for label, by_contact in result.lengths.items() for c, per in by_contact.items()
        }
        doc.table(
            bands_table(frames, {k: f"{k[1]}, {k[0]}" for k in frames}, "contact, length"),
            "road_felt_lengths.csv",
        )
    doc.heading("The published conclusions with the enveloping (claims judged on the continuous loop)")
    doc.table(claims_table(result.claims, {c: _LABEL[c] for c in CONTACTS}), "road_felt_claims.csv")
    doc.paragraph(road_felt_sentence(result))
    for note in result.notes:
        doc.paragraph(f"Where the road model stops: {note}.")
