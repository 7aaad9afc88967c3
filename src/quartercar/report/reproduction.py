"""The reproduction report: the claims table first, then one section per claim that is not reproduced."""

from __future__ import annotations

from pathlib import Path

from ..studies.reproduction import AXES, ReproductionResult, published_text
from .document import Document
from .output import OutputDirectory

__all__ = ["write_reproduction"]


def _figure(doc: Document, claim_result, stem: str) -> None:
    """The claim's value against each numeric choice, the published value as a horizontal line."""
    import matplotlib.pyplot as plt

    c = claim_result.claim
    rows = {axis: r for axis, r in claim_result.sensitivity.items() if any(isinstance(v[1], float) for v in r)}
    if not rows or c.kind not in ("signed", "frequency", "bound", "range"):
        return
    columns = 3
    lines = -(-len(rows) // columns)
    fig, axes = plt.subplots(lines, columns, figsize=(12, 2.8 * lines), constrained_layout=True, squeeze=False)
    published = c.published[1] if c.kind == "range" else c.published
    for ax, (axis, values) in zip(axes.ravel(), rows.items()):
        labels = [str(v[0]) for v in values]
        numbers = [v[1] if isinstance(v[1], float) else float("nan") for v in values]
        ax.plot(range(len(labels)), numbers, "o-", color="#1f77b4")
        ax.axhline(published, color="#d62728", lw=1.0, ls="--", label="published")
        if c.kind == "range":
            ax.axhline(c.published[0], color="#d62728", lw=1.0, ls="--")
        ax.set_xticks(range(len(labels)), labels, fontsize=7)
        ax.set_title(axis, fontsize=8)
        ax.set_ylabel(f"model [{c.unit}]" if c.unit else "model", fontsize=8)
        ax.grid(True, color="#dddddd", lw=0.5)
    for ax in axes.ravel()[len(rows) :]:
        ax.set_visible(False)
    axes[0, 0].legend(fontsize=7)
    fig.suptitle(f"{c.id}: the model's value against each open choice (others at the published settings)")
    doc.figure(fig, stem, f"{c.id}: sensitivity to the choices the source leaves open")


def write_reproduction(
    result: ReproductionResult, out: str | Path, overwrite: bool | str = False, command: str = "", figures=("png",)
) -> Path:
    """Write ``report.html`` / ``report.md``, ``reproduction.json`` and ``reproduction.csv``."""
    import matplotlib

    matplotlib.use("Agg")
    import pandas as pd

    folder = OutputDirectory(out, overwrite=overwrite, command=command)
    doc = Document(folder, "Reproduction of Zhu, Zhang, Meng and Chen, claim by claim", figures)
    counts = pd.Series([c.verdict for c in result.claims]).value_counts()
    doc.section("Claims")
    doc.paragraph(
        f"{len(result.claims)} claims; " + ", ".join(f"{n} {v}" for v, n in counts.items()) + ". Band changes are "
        "dX as the source defines them: each variant's change from the previous one, relative to the LFM (P-LFM for "
        "passive, A-LFM for LQR), body acceleration RMS, ISO 8608 class C. Verdicts: signed values reproduced within "
        "max(3 points, 15 % of the published value), contradicted when the signs differ and the model is beyond 1 "
        "point from zero; frequencies within 3 %; bounds and ranges inside; qualitative claims by the numbers shown."
    )
    table = result.frame()
    doc.table(table, "reproduction.csv")
    road = result.force_road
    forces = ", ".join(f"{v} {f:.0f} N" for v, f in road["forces_n"].items())
    doc.paragraph(
        f"Force and road: at a fixed speed the RMS force is proportional to sqrt(G_d(n0)). The exact continuous "
        f"loop gives {forces} at G_d(n0) = {road['gd_n0_now_m3']:.3g} m^3 and {road['speed_mps']:g} m/s; their spread "
        f"is x{road['spread']:.2f} against the published range's x{road['published_spread']:.2f}, so "
        + (
            f"a roughness G_d(n0) in {road['gd_n0_range_m3'][0]:.3g}-{road['gd_n0_range_m3'][1]:.3g} m^3 puts all "
            "four forces in 312-342 N."
            if road["allowed"]
            else "no roughness puts all four forces in 312-342 N: the spread between the models is a property of "
            "the models, not of the road (the speed moves the road's cut-off n_min v and the spread a little: see "
            "the speed axis)."
        )
    )
    for i, c in enumerate(result.not_reproduced()):
        doc.section(f"{c.claim.id}: {c.verdict}")
        doc.paragraph(
            f"{c.claim.claim}. Published {published_text(c.claim)}; the model gives {table.loc[c.claim.id, 'model']} "
            f"({table.loc[c.claim.id, 'source']}). {c.claim.explanation}"
        )
        beside = {k: v for k, v in c.beside.items() if v is not None}
        if beside:
            doc.paragraph(
                "Beside: "
                + "; ".join(f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}" for k, v in beside.items())
            )
        if c.closest:
            text = (
                f"Nearest single choice: {c.closest['choice']} gives {c.closest['model']:.4g} {c.claim.unit} "
                f"({c.closest['verdict']})."
                if isinstance(c.closest["model"], float)
                else f"Nearest single choice: {c.closest['choice']} ({c.closest['verdict']})."
            )
            if "combination" in c.closest:
                text += (
                    f" Nearest combination (exact continuous loop): {c.closest['combination']} gives "
                    f"{c.closest['combination_model']} ({c.closest['combination_verdict']})."
                )
            doc.paragraph(text)
        elif c.sensitivity:
            doc.paragraph("No open choice brings the model nearer the published value.")
        if c.sensitivity:
            rows = [
                {
                    "choice": axis,
                    "value": str(v[0]),
                    "model": v[1] if isinstance(v[1], float) else str(v[1]),
                    "verdict": v[2],
                }
                for axis, values in c.sensitivity.items()
                for v in values
            ]
            frame = pd.DataFrame(rows).set_index(["choice", "value"])
            frame.to_csv(folder.file(f"sensitivity_{c.claim.id}.csv"), float_format="%.10g")
            doc.paragraph(f"Every choice and value: sensitivity_{c.claim.id}.csv.")
            _figure(doc, c, f"sensitivity_{i:02d}_{c.claim.id.replace('-', '_')}")
    doc.section("Settings")
    doc.key_values({**result.settings, "choices varied": ", ".join(AXES), "command": command})
    folder.write_json("reproduction.json", result.to_dict())
    report = doc.write(
        "Each published claim, the model's value under the published settings, the verdict, and for every claim "
        f"not reproduced how the value moves with the choices the source leaves open. Computed in "
        f"{result.runtime_s:.1f} s."
    )
    folder.finish()
    return folder.path / report.name
