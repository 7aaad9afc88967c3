"""The study's section "The road the tire feels": band values with and without enveloping, the claims that hold."""

from __future__ import annotations

from ..studies.road_felt import CONTACTS, RoadFeltResult
from .document import Document

__all__ = ["add_road_felt", "road_felt_sentence"]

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


def add_road_felt(doc: Document, result: RoadFeltResult) -> None:
    """Section: the band table per contact, the claims per contact, where the road model stops."""
    import pandas as pd

    doc.section("The road the tire feels")
    doc.paragraph(
        "The published comparison feeds the random road into the tire at one point. A tire envelops wavelengths "
        "shorter than its contact patch: at 20 m/s, 50-500 Hz means 2.5-25 cycles/m, wavelengths of 40 to 4 cm. "
        "Each variant again, exactly, with the tire's enveloping as a gain on the road's spectrum: "
        + "; ".join(result.contacts[c] for c in CONTACTS)
        + "."
    )
    rows = {}
    for contact, per in result.bands.items():
        for variant, stats in per.items():
            rows[(variant, _LABEL[contact])] = {
                "body_acc 0-20 [m/s^2]": stats.value("0-20", "body_acc"),
                "tire_load 0-20 [N]": stats.value("0-20", "tire_load"),
                "body_acc 20-50 [m/s^2]": stats.value("20-50", "body_acc"),
                "body_acc 50-500 [m/s^2]": stats.value("50-500", "body_acc"),
            }
    table = pd.DataFrame(rows).T
    table.index.names = ["variant", "tire contact"]
    doc.table(table, "road_felt_bands.csv")
    doc.heading("The published conclusions with the enveloping (claims judged on the continuous loop)")
    claims = pd.DataFrame(
        {
            row["id"]: {
                "text": row["claim"],
                **{f"{_LABEL[c]}": f"{row[c]['value']} ({row[c]['verdict']})" for c in CONTACTS},
            }
            for row in result.claims
        }
    ).T
    claims.index.name = "claim"
    doc.table(claims, "road_felt_claims.csv")
    doc.paragraph(road_felt_sentence(result))
    for note in result.notes:
        doc.paragraph(f"Where the road model stops: {note}.")
