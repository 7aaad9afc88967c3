"""The ear in the car: which corner makes which 1/3-octave at each seat, and what a canceller attains against the
number of its references and its latency."""

from __future__ import annotations

import math

import numpy as np

from .figures import _light_grid
from .noise import _TICKS_HZ

__all__ = ["contribution_plot", "selection_plot"]

_MOUNT_STYLE = {"fl": ("C0", "-"), "fr": ("C1", "-"), "rl": ("C0", "--"), "rr": ("C1", "--")}


def contribution_plot(result, axes=None, title: str | None = None):
    """One panel per seat of a :class:`~quartercar.studies.CarInteriorNoise`: each mount's partial
    contribution per 1/3-octave [dB(A)] (front solid, rear dashed; left C0, right C1) under the seat's total
    (black), the coherent sum of the four."""
    import matplotlib.pyplot as plt
    from matplotlib.ticker import NullFormatter

    seats = list(result.seats)
    columns = min(2, len(seats))
    rows = math.ceil(len(seats) / columns)
    if axes is None:
        _, axes = plt.subplots(rows, columns, figsize=(5.6 * columns, 3.8 * rows), squeeze=False, sharey=True)
    flat = np.asarray(axes).ravel()
    for ax, seat in zip(flat, seats):
        data = result.seats[seat]
        thirds = data["contributions_third_octaves"]
        centres = [row["nominal_hz"] for row in thirds]
        for mount in data["contributions"]:
            colour, style = _MOUNT_STYLE.get(mount, ("C2", "-"))
            ax.plot(
                centres, [row[mount] for row in thirds], style, color=colour, lw=1.1, marker="o", ms=2.5, label=mount
            )
        ax.plot(centres, [row["LA_dBA"] for row in data["third_octaves"]], "k-", lw=1.8, label="total (coherent)")
        ax.set_xscale("log")
        ax.set_xticks(_TICKS_HZ, [f"{t:g}" for t in _TICKS_HZ])
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.set_title(seat, fontsize=10)
        ax.set_xlabel("1/3-octave band [Hz]")
        _light_grid(ax)
    for ax in flat[len(seats) :]:
        ax.set_visible(False)
    flat[0].set_ylabel("L_A [dB(A)]")
    flat[0].legend(fontsize=8, ncol=2)
    flat[0].figure.suptitle(title or "Path contributions: each mount's force through its NTF", fontsize=11)
    flat[0].figure.tight_layout()
    return axes


def selection_plot(result, axes=None, title: str | None = None):
    """Two panels: per seat, the attainable 0-500 Hz reduction [dB(A)] of its best set of ``n`` references against
    ``n`` (causal at the case's latency solid, non-causal dotted; the ECS's sensors as a cross); and the bands' set's
    causal bound against the canceller's latency [ms]."""
    import matplotlib.pyplot as plt

    if axes is None:
        _, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    by_n, by_latency = axes
    for i, (seat, rows) in enumerate(result.selection.items()):
        colour = f"C{i}"
        n = [row["n"] for row in rows]
        by_n.plot(n, [row["rnc_causal_dBA"] for row in rows], "o-", color=colour, ms=4, lw=1.2, label=seat)
        by_n.plot(n, [row["rnc_dBA"] for row in rows], ":", color=colour, lw=1.0)
        ecs = result.seats[seat].get("ecs")
        if ecs:
            by_n.plot([len(ecs["references"])], [ecs["0-500"]["rnc_causal_dBA"]], "x", color=colour, ms=7)
        table = result.seats[seat]["latency_table"]
        by_latency.plot(
            [row["latency_ms"] for row in table], [row["rnc_causal_dBA"] for row in table], "o-", color=colour, ms=4
        )
    by_n.set_xlabel("references (x: the ECS's sensors)")
    by_n.set_ylabel("attainable reduction, 0-500 Hz [dB(A)]")
    by_n.set_title(
        f"Best set of n (causal at {result.causal['latency_ms']:g} ms solid, non-causal dotted)", fontsize=10
    )
    by_n.legend(fontsize=8)
    by_latency.set_xlabel("canceller latency [ms]")
    by_latency.set_ylabel("causal bound, 0-500 Hz [dB(A)]")
    by_latency.set_title("The bands' set against the latency", fontsize=10)
    for ax in axes:
        _light_grid(ax)
    if title:
        by_n.figure.suptitle(title)
    by_n.figure.tight_layout()
    return axes
