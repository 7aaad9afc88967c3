"""Figures of a sweep: each metric against the first one or two axes."""

from __future__ import annotations

from pathlib import Path

from ..errors import InputError, unknown_name_error

__all__ = ["save_sweep_plots"]


def save_sweep_plots(table, sweep, out: str | Path, metrics) -> list[Path]:
    """``sweep_<metric>.png/.svg`` in ``out`` for each metric column of ``table``; returns the files."""
    from ..plotting import save_figure, sweep_plot

    out = Path(out)
    paths = [a.path for a in sweep.axes]
    files = []
    for metric in metrics:
        if metric not in table.columns:
            recorded = [c for c in table.columns if " " in c and not c.startswith("axis")]
            if not recorded:
                raise InputError(f"no case of the sweep finished; see the error column of {out / 'results.csv'}")
            raise unknown_name_error("metric", metric, recorded, "--plot (not recorded by this sweep)")
        stem = "sweep_" + metric.replace(" ", "_").replace("-", "_")
        for fmt in ("png", "svg"):
            ax = sweep_plot(table, metric, paths[0], paths[1] if len(paths) > 1 else None)
            save_figure(ax.figure, out / f"{stem}.{fmt}")
            files.append(out / f"{stem}.{fmt}")
    return files
