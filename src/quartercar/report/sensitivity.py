"""The sensitivity report: indices per metric and parameter, a heat map, a tornado chart per band."""

from __future__ import annotations

from pathlib import Path

from ..model.outputs import metric_unit
from ..model.parameters import SYMBOLS
from ..studies.sensitivity import SensitivityResult
from .document import Document
from .output import OutputDirectory

__all__ = ["write_sensitivity", "largest_text"]

_WHAT = {"local": "elasticity d ln X / d ln p (absolute dX/dp where p = 0)", "sobol": "first-order Sobol index S1"}


def _comparable(result: SensitivityResult) -> list[str]:
    """The parameters whose indices rank side by side: elasticities (local) or Sobol indices."""
    return result.of_kind("sobol") if result.method == "sobol" else result.of_kind("elasticity")


def _heat_map(result: SensitivityResult, ax) -> None:
    import numpy as np

    names = _comparable(result)
    data = result.frame().reindex(index=names).to_numpy(dtype=float)
    limit = np.nanmax(np.abs(data)) or 1.0
    image = ax.imshow(
        data,
        cmap="RdBu_r" if result.method == "local" else "viridis",
        vmin=-limit if result.method == "local" else 0.0,
        vmax=limit,
        aspect="auto",
    )
    ax.set_yticks(range(len(names)), names, fontsize=8)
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
    ranked = result.largest(metric, len(result.parameters))[::-1]  # elasticities or Sobol indices only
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


def _unit_of(parameter: str) -> str:
    """A varied value's unit: a corner parameter's, the car's body value's, or an axle's corner value's."""
    from ..model.car import CAR_KEYS

    name = parameter.split(".", 1)[-1]
    return SYMBOLS[name][1] if name in SYMBOLS else CAR_KEYS[name][0]


def largest_text(result: SensitivityResult, metric: str, count: int = 3) -> str:
    """The parameters that drive ``metric`` most, with their index (a Sobol index without a sign)."""
    if result.method == "sobol":
        return ", ".join(f"{p} (S1 {v:.3g})" for p, v in result.largest(metric, count))
    return ", ".join(f"{p} (elasticity {v:+.3g})" for p, v in result.largest(metric, count))


def _designed(gains: str) -> bool:
    """Whether the law had gains to keep or redesign (``settings["gains"]``, studies.sensitivity.gains_setting)."""
    return gains.startswith(("fixed", "redesigned"))


def write_sensitivity(
    result: SensitivityResult, out: str | Path, overwrite: bool | str = False, command: str = "", figures=("png",)
) -> Path:
    """Write ``report.html`` / ``.md``, ``sensitivity.json``, CSVs, the heat map and the tornado charts."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    folder = OutputDirectory(out, overwrite=overwrite, command=command)
    s = result.settings
    doc = Document(folder, f"Sensitivity ({result.method}): {s['model'].upper()}, {s['controller']}", figures)
    doc.section("Indices")
    road = s["road"]
    doc.paragraph(
        f"{_WHAT[result.method].capitalize()} of each metric (columns) with respect to each parameter (rows); "
        + (f"{s['controller'].upper()} gains {s['gains']}. " if _designed(s["gains"]) else "")
        + f"Road {road['label']} at {road['speed_mps']:g} m/s; "
        + (
            f"{s['method']}, {s['runs']} runs of {s['duration_s']:g} s on the road of seed {s['seed']} "
            f"(common random numbers), step {s['step']:g}."
            if "method" in s
            else "exact analytic statistics."
        )
    )
    doc.heading("What was varied, and how")
    doc.bullets([f"{name}: {how}" for name, how in s.get("how", {}).items()])
    if s.get("left_out"):
        doc.paragraph("Left out of the default set: " + "; ".join(f"{n} ({why})" for n, why in s["left_out"].items()))
    if result.method == "local":
        elastic, absolute = result.of_kind("elasticity"), result.of_kind("absolute")
        doc.heading("Elasticities d ln X / d ln p [-] (dimensionless; they rank against each other)")
        doc.table(result.frame().reindex(index=elastic), "sensitivity_local.csv")
        if absolute:
            import pandas as pd

            units = {p: _unit_of(p) for p in absolute}
            frame = result.frame().reindex(index=absolute)
            frame.columns = [f"{m} [{metric_unit(m)} per parameter unit]" for m in frame.columns]
            frame.insert(0, "parameter unit", pd.Series(units))
            doc.heading("Absolute derivatives dX/dp at p = 0 (with units: they do not rank beside the elasticities)")
            doc.table(frame, "sensitivity_absolute.csv")
        failed = [p for p in result.parameters if str(result.kind.get(p, "")).startswith("not evaluated")]
        if failed:
            doc.bullets([f"{p}: {result.kind[p]}" for p in failed])
    else:
        import pandas as pd

        def interval(table, half, metric, name):
            value, width = table[metric][name], half[metric][name]
            return f"{value:.3f} [{max(value - width, 0.0):.3f}, {value + width:.3f}]"

        def intervals(table, half):
            return pd.DataFrame(
                {m: {p: interval(table, half, m, p) for p in result.parameters} for m in result.metrics}
            ).reindex(index=result.parameters)

        doc.heading("First-order indices S1 with 95 % bootstrap confidence intervals")
        doc.paragraph(
            "A Sobol index is a share of the metric's variance, between 0 and 1; "
            + (
                f"{len(s['clipped'])} negative estimates (sampling error around 0) are shown as 0: "
                + ", ".join(
                    f"{c['index']} of {c['parameter']} for {c['metric']} ({c['estimate']:+.3g})" for c in s["clipped"]
                )
                + "."
                if s.get("clipped")
                else "no estimate was negative."
            )
        )
        doc.table(intervals(result.values, result.confidence), "sensitivity_sobol.csv")
        doc.heading("Total indices ST with 95 % bootstrap confidence intervals")
        doc.table(intervals(result.total, result.total_confidence), "sensitivity_total.csv")
        doc.heading("Uncertainty of each metric over the sample")
        doc.table(pd.DataFrame(result.uncertainty).T, "uncertainty.csv")
        doc.paragraph(f"{s['evaluations']} evaluations of {s['samples']} base samples, seed {s['seed']}.")
    fig, ax = plt.subplots(figsize=(9, 0.45 * len(result.parameters) + 2.5), constrained_layout=True)
    _heat_map(result, ax)
    doc.figure(fig, "sensitivity_heat_map", "Parameter x metric")
    fig, axes = plt.subplots(1, 3, figsize=(13, 0.3 * len(result.parameters) + 2.5), constrained_layout=True)
    output = "seat_acc" if s.get("vehicle") == "car" else "body_acc"
    for ax, metric in zip(axes, (f"{output} 0-20", f"{output} 20-50", f"{output} 50-500")):
        _tornado(result, metric, ax)
    what = "Seat" if output == "seat_acc" else "Body"
    doc.figure(fig, "sensitivity_tornado", f"{what} acceleration per band: the parameters ranked")
    doc.section("Largest per metric")
    doc.bullets([f"{m}: {largest_text(result, m)}" for m in result.metrics])
    doc.section("Settings")
    doc.key_values(
        {
            **{k: v for k, v in s.items() if k not in ("road", "how", "clipped", "left_out")},
            "parameters varied": ", ".join(result.parameters),
            "kinds": ", ".join(f"{p}: {k}" for p, k in result.kind.items()),
            "how": "; ".join(f"{p}: {h}" for p, h in s.get("how", {}).items()),
            "command": command,
        }
    )
    folder.write_json("sensitivity.json", result.to_dict())
    report = doc.write("Which parameter drives which band, from the exact analytic band statistics.")
    folder.finish()
    return folder.path / report.name
