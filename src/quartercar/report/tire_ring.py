"""The study's section "The tire above 100 Hz": rigid ring against flexible ring, its modes, the claims that hold."""

from __future__ import annotations

from ..studies.tire_ring import TIRES, TireRingResult
from .document import Document
from .road_felt import bands_table, claims_table

__all__ = ["add_tire_ring", "tire_ring_sentence"]

_LABEL = {"rigid-ring": "rigid ring (HFM-RB)", "flexible-ring": "flexible ring + cavity (HFM-FR)"}


def tire_ring_sentence(result: TireRingResult) -> str:
    """What the flexible ring changes per band, and which continuous-loop claims keep their verdict."""
    parts = []
    for variant in result.bands["rigid-ring"]:
        rigid, flexible = result.bands["rigid-ring"][variant], result.bands["flexible-ring"][variant]
        changes = ", ".join(
            f"{band} Hz {100 * (flexible.value(band, 'body_acc') / rigid.value(band, 'body_acc') - 1):+.1f} %"
            for band in ("0-20", "20-50", "50-500")
        )
        parts.append(f"{variant} body acceleration with the flexible ring: {changes}")
    if result.ranges_db:
        told = ", ".join(f"{r} Hz {db:+.1f} dB" for r, db in result.ranges_db.items())
        above = next((r for r, db in result.ranges_db.items() if db > 0), None)
        where = (
            f"it softens the tire below {above.split('-')[0]} Hz and transmits more above, most at "
            f"{max(result.ranges_db, key=lambda r: result.ranges_db[r])} Hz"
            if above
            else "it softens the tire in every range"
        )
        parts.append(f"per frequency range the passive car's body-acceleration power changes by {told}: {where}")
    held = result.held()
    changed = [c["id"] for c in result.claims if c["id"] not in held]
    text = "; ".join(parts) + (
        f". Of the {len(result.claims)} claims judged on the continuous loop, {len(held)} keep their verdict"
    )
    return text + (f"; the verdict changes for {', '.join(changed)}." if changed else ".")


def add_tire_ring(doc: Document, result: TireRingResult) -> None:
    """Section: HFM-FR's ring and cavity modes, the band table per tire, the claims per tire."""
    import pandas as pd

    doc.section("The tire above 100 Hz")
    doc.paragraph(
        "The published tire is a rigid ring: one belt mode near 90 Hz, trusted by the tire literature to about "
        "100 Hz. HFM-FR keeps HFM-RB's strut side and replaces the ring by a flexible ring on the sidewall's radial "
        "and tangential springs (its translation is HFM-RB's ring), with its flexural modes and the air cavity's "
        "first mode; each variant is evaluated exactly (the digital loop at 1 kHz) with both tires. The claims on "
        "the bushing compare HFM-RB with HFM-RT (rigid ring, no bushing): with the flexible ring only HFM-RB's side "
        "has it, so their change there mixes the tire with the bushing."
    )
    modes = pd.DataFrame(result.modes).set_index("label")
    modes.columns = ["frequency [Hz]", "damping ratio [-]"]
    doc.table(modes, "tire_ring_modes.csv")
    doc.table(bands_table(result.bands, _LABEL, "tire"), "tire_ring_bands.csv")
    doc.heading("The published conclusions with the flexible ring (claims judged on the continuous loop)")
    doc.table(claims_table(result.claims, {t: _LABEL[t] for t in TIRES}), "tire_ring_claims.csv")
    doc.paragraph(tire_ring_sentence(result))
