"""The sensitivity report: indices per metric and parameter, a heat map, a tornado chart per band."""

from __future__ import annotations

from pathlib import Path

from ..outputs import metric_unit
from ..studies.sensitivity import SensitivityResult
from .document import Document
from .output import OutputDirectory

__all__ = ["write_sensitivity"]

_WHAT = {"local": "elasticity d ln X / d ln p (absolute dX/dp where p = 0)", "sobol": "first-order Sobol index S1"}


def _heat_map(result: SensitivityResult, ax) -> None:
    import numpy as np

    data = result.frame().to_numpy(dtype=float)
    limit = np.nanmax(np.abs(data)) or 1.0
    image = ax.imshow(
        data,
        cmap="RdBu_r" if result.method == "local" else "viridis",
        vmin=-limit if result.method == "local" else 0.0,
        vmax=limit,
        aspect="auto",
    )
    ax.set_yticks(range(len(result.parameters)), result.parameters, fontsize=8)
    ax.set_xticks(range(len(result.metrics)), result.metrics, rotation=35, ha="right", fontsize=8)
    for i in range(data.shape[0]):
        for j in range(data.shape[1]):
            if np.isfinite(data[i, j]):
                ax.text(
                    j,
                    i,
                    f"{data[i, j]:.2f}",
                    ha="center",
                    va="center",
                    fontsize=6.5,
                    color="white" if abs(data[i, j]) > 0.6 * limit else "black",
                )
    ax.figure.colorbar(image, ax=ax, label=_WHAT[result.method])


def _tornado(result: SensitivityResult, metric: str, ax) -> None:
    ranked = result.largest(metric, len(result.parameters))[::-1]
    names, values = [p for p, _ in ranked], [v for _, v in ranked]
    ax.barh(names, values, color=["#d62728" if v > 0 else "#1f77b4" for v in values])
    if result.method == "sobol":
        ax.errorbar(
            values, names, xerr=[result.confidence[metric][p] for p in names], fmt="none", ecolor="black", lw=0.8
        )
    ax.axvline(0.0, color="black", lw=0.6)
    ax.set_xlabel(_WHAT[result.method], fontsize=8)
    ax.set_title(f"{metric} [{metric_unit(metric)}]", fontsize=9)
    ax.tick_params(labelsize=7)


def write_sensitivity(
    result: SensitivityResult, out: str | Path, overwrite: bool = False, command: str = "", figures=("png",)
) -> Path:
    """Write ``report.html`` / ``.md``, ``sensitivity.json``, CSVs, the heat map and the tornado charts."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    folder = OutputDirectory(out, overwrite=overwrite, command=command)
    s = result.settings
    doc = Document(folder, f"Sensitivity ({result.method}): {s['model'].upper()}, {s['controller']}", figures)
    doc.section("Indices")
    moves = (
        "the dependent values re-derived by the identities" if s["keep_identities"] else "each parameter moves alone"
    )
    road = s["road"]
    doc.paragraph(
        f"{_WHAT[result.method].capitalize()} of each metric (columns) with respect to each parameter (rows); {moves}; "
        f"LQR gains {s['gains']}. Road {road['label']} at {road['speed_mps']:g} m/s; "
        + (
            f"{s['method']}, {s['runs']} runs of {s['duration_s']:g} s on the road of seed {s['seed']} "
            f"(common random numbers), step {s['step']:g}."
            if "method" in s
            else "exact analytic statistics."
        )
    )
    doc.table(result.frame(), f"sensitivity_{result.method}.csv")
    if result.method == "sobol":
        doc.heading("Total indices ST")
        doc.table(result.frame("total"), "sensitivity_total.csv")
        doc.heading("Uncertainty of each metric over the sample")
        import pandas as pd

        doc.table(pd.DataFrame(result.uncertainty).T, "uncertainty.csv")
        doc.paragraph(f"{s['evaluations']} evaluations of {s['samples']} base samples, seed {s['seed']}.")
    fig, ax = plt.subplots(figsize=(9, 0.45 * len(result.parameters) + 2.5), constrained_layout=True)
    _heat_map(result, ax)
    doc.figure(fig, "sensitivity_heat_map", "Parameter x metric")
    fig, axes = plt.subplots(1, 3, figsize=(13, 0.3 * len(result.parameters) + 2.5), constrained_layout=True)
    for ax, metric in zip(axes, ("body_acc 0-20", "body_acc 20-50", "body_acc 50-500")):
        _tornado(result, metric, ax)
    doc.figure(fig, "sensitivity_tornado", "Body acceleration per band: the parameters ranked")
    doc.section("Largest per metric")
    doc.bullets([f"{m}: " + ", ".join(f"{p} {v:+.3g}" for p, v in result.largest(m)) for m in result.metrics])
    doc.section("Settings")
    doc.key_values(
        {
            **{k: v for k, v in s.items() if k != "road"},
            "parameters varied": ", ".join(result.parameters),
            "kinds": ", ".join(f"{p}: {k}" for p, k in result.kind.items()),
            "command": command,
        }
    )
    folder.write_json("sensitivity.json", result.to_dict())
    report = doc.write("Which parameter drives which band, from the exact analytic band statistics.")
    folder.finish()
    return folder.path / report.name
