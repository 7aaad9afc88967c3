"""Bode plots, band shading and radar charts."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..analysis.frequency import FrequencyResponse
from ..metrics.bands import BANDS
from ..metrics.statistics import Comparison
from ..model.outputs import per_road_velocity_unit, psd_unit

__all__ = [
    "BAND_COLOURS",
    "thin_spectrum",
    "shade_bands",
    "bode_plot",
    "radar_chart",
    "psd_band_panels",
    "time_history_plot",
    "control_rate_psd_plot",
    "metrics_vs_rate_plot",
    "pareto_plot",
    "switching_plot",
    "sweep_plot",
    "save_figure",
]

#: Background colours of the evaluation bands.
BAND_COLOURS = {"0-20": "#e8f1fa", "20-50": "#fdf1e1", "50-500": "#eef7ea"}


def thin_spectrum(f: np.ndarray, p: np.ndarray, points: int = 1200, log: bool = True):
    """At most ``points`` points of a PSD for drawing, keeping each bin's maximum (peaks stay visible).

    A figure cannot show 60 000 points per line; drawing them costs seconds per figure.
    """
    if f.size <= points:
        return f, p
    lo = f[f > 0][0] if log else f[0]
    edges = np.geomspace(lo, f[-1], points + 1) if log else np.linspace(lo, f[-1], points + 1)
    index = np.clip(np.searchsorted(edges, f, side="right") - 1, 0, points - 1)
    keep = np.zeros(f.size, dtype=bool)
    order = np.lexsort((-p, index))  # per bin, the largest value first
    first = np.ones(order.size, dtype=bool)
    first[1:] = index[order][1:] != index[order][:-1]
    keep[order[first]] = True
    return f[keep], p[keep]


def _light_grid(ax) -> None:
    """Major grid lines only: minor log ticks over many decades cost seconds per figure to lay out."""
    from matplotlib.ticker import NullLocator

    ax.yaxis.set_minor_locator(NullLocator())
    ax.grid(True, which="major", color="#cccccc", lw=0.5)


def shade_bands(ax, bands=BANDS, label: bool = True) -> None:
    """Shade the evaluation bands on an axis with frequency [Hz] on x."""
    low = ax.get_xlim()[0]
    for name, (f1, f2) in bands.items():
        ax.axvspan(max(f1, low), f2, color=BAND_COLOURS.get(name, "#f2f2f2"), zorder=0, lw=0)
        if label:
            ax.text(
                np.sqrt(max(f1, low) * f2) if ax.get_xscale() == "log" else (f1 + f2) / 2,
                0.98,
                f"{name} Hz",
                transform=ax.get_xaxis_transform(),
                ha="center",
                va="top",
                fontsize=8,
                color="#555555",
            )


def bode_plot(responses: Sequence[FrequencyResponse], output: str = "body_acc", axes=None, title: str | None = None):
    """Magnitude and phase of ``output`` per response against frequency, bands shaded.

    Parameters
    ----------
    responses : sequence of FrequencyResponse
    output : str
        Output name present in every response.
    axes : (ax_magnitude, ax_phase), optional

    Returns
    -------
    tuple of matplotlib Axes
    """
    import matplotlib.pyplot as plt

    if axes is None:
        fig, axes = plt.subplots(
            2, 1, sharex=True, figsize=(8, 6), constrained_layout=True, gridspec_kw={"height_ratios": [2, 1]}
        )
    ax_mag, ax_phase = axes
    for response in responses:
        f = response.frequency_hz
        ax_mag.loglog(f, response.magnitude(output), label=response.system, lw=1.4)
        ax_phase.semilogx(f, response.phase_deg(output), lw=1.2)
    for ax in axes:
        ax.set_xlim(responses[0].frequency_hz[0], responses[0].frequency_hz[-1])
        shade_bands(ax, label=ax is ax_mag)
        _light_grid(ax)
    ax_mag.set_ylabel(f"|{output} / road velocity| [{per_road_velocity_unit(output)}]")
    ax_phase.set_ylabel("phase [deg]")
    ax_phase.set_xlabel("frequency [Hz]")
    ax_mag.legend(loc="lower left", fontsize=8)
    ax_mag.set_title(title or f"Frequency response: {output} per road velocity")
    return axes


def radar_chart(comparison: Comparison, ax=None, title: str | None = None):
    """Radar chart of the indicators of each variant, normalised to the first variant (= 1).

    Returns
    -------
    matplotlib Axes (polar)
    """
    import matplotlib.pyplot as plt

    if ax is None:
        fig = plt.figure(figsize=(6, 6), constrained_layout=True)
        ax = fig.add_subplot(projection="polar")
    n = len(comparison.indicators)
    angles = np.linspace(0, 2 * np.pi, n, endpoint=False)
    closed = np.append(angles, angles[0])
    ratio = comparison.values / comparison.values[0]
    for name, row in zip(comparison.variants, ratio):
        ax.plot(closed, np.append(row, row[0]), lw=1.5, label=name)
        ax.fill(closed, np.append(row, row[0]), alpha=0.08)
    ax.set_xticks(angles)
    ax.set_xticklabels([i.replace(" ", "\n") + " Hz" for i in comparison.indicators], fontsize=8)
    ax.set_ylim(0, max(1.1, float(np.nanmax(ratio)) * 1.1))
    ax.set_title(title or f"Band indicators relative to {comparison.variants[0]}", fontsize=10)
    ax.legend(loc="upper right", bbox_to_anchor=(1.25, 1.1), fontsize=8)
    return ax


def psd_band_panels(
    spectra: dict,
    output: str = "body_acc",
    analytic: dict | None = None,
    axes=None,
    title: str | None = None,
    bands=BANDS,
):
    """PSD of ``output`` per variant in one panel per band (0-20, 20-50, 50-500 Hz).

    Parameters
    ----------
    spectra : dict
        Variant -> :class:`~quartercar.metrics.spectra.Spectrum` (time domain, solid lines).
    analytic : dict, optional
        Variant -> (frequency_hz, psd) of the analytic PSD (dashed, same colour).
    axes : sequence of 3 Axes, optional

    Returns
    -------
    list of matplotlib Axes
    """
    import matplotlib.pyplot as plt

    if axes is None:
        fig, axes = plt.subplots(1, len(bands), figsize=(12, 4), constrained_layout=True)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, (band, (f1, f2)) in zip(axes, bands.items()):
        for i, (name, spectrum) in enumerate(spectra.items()):
            f = spectrum.frequency_hz
            sel = (f >= f1) & (f <= f2) & (f > 0)
            colour = colours[i % len(colours)]
            ax.semilogy(
                *thin_spectrum(f[sel], spectrum.psd[output][sel], 800, log=False), color=colour, lw=1.0, label=name
            )
            if analytic and name in analytic:
                fa, pa = analytic[name]
                sel_a = (fa >= f1) & (fa <= f2)
                ax.semilogy(fa[sel_a], pa[sel_a], color=colour, lw=1.0, ls="--")
        ax.set_xlim(max(f1, 0.0), f2)
        ax.set_facecolor(BAND_COLOURS.get(band, "white"))
        ax.set_title(f"{band} Hz", fontsize=10)
        ax.set_xlabel("frequency [Hz]")
        _light_grid(ax)
    axes[0].set_ylabel(f"PSD of {output} [{psd_unit(output)}]")
    axes[0].legend(fontsize=8)
    if analytic:
        axes[-1].text(
            0.98,
            0.98,
            "solid: simulation\ndashed: analytic",
            transform=axes[-1].transAxes,
            ha="right",
            va="top",
            fontsize=8,
        )
    axes[0].figure.suptitle(title or f"Power spectral density of {output}")
    return list(axes)


def time_history_plot(histories: dict, output: str = "force", ax=None, title: str | None = None, unit: str = "N"):
    """Time histories ``{variant: (time_s, values)}`` of one signal on one axis."""
    import matplotlib.pyplot as plt

    if ax is None:
        fig, ax = plt.subplots(figsize=(9, 3.5), constrained_layout=True)
    for name, (t, y) in histories.items():
        ax.plot(t, y, lw=0.9, label=name, drawstyle="steps-post" if output == "force" else "default")
    ax.set_xlabel("time [s]")
    ax.set_ylabel(f"{output} [{unit}]")
    ax.grid(True, color="#cccccc", lw=0.4)
    ax.legend(fontsize=8)
    ax.set_title(title or f"{output} time history")
    return ax


_MODE_COLOURS = {"body": "#1f77b4", "wheel": "#2ca02c", "ring": "#d62728", "top-mount": "#9467bd"}


def control_rate_psd_plot(cases: list, f_max_hz: float = 500.0, axes=None, title: str | None = None):
    """Body-acceleration PSD per control rate with the predicted lines ``|k f_c +- f_m|`` marked.

    Parameters
    ----------
    cases : list of RateCase
        One panel each (same actuator and delay, several rates).

    Returns
    -------
    list of matplotlib Axes
    """
    import matplotlib.pyplot as plt

    n = len(cases)
    cols = min(3, n)
    rows = -(-n // cols)
    if axes is None:
        fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.2 * rows), constrained_layout=True, squeeze=False)
        axes = list(axes.ravel())
    for ax, case in zip(axes, cases):
        (output, p), f = next(iter(case.spectrum.psd.items())), case.spectrum.frequency_hz  # its one output
        sel = (f > 0) & (f <= f_max_hz)
        ax.semilogy(*thin_spectrum(f[sel], p[sel], 1000, log=False), color="#333333", lw=0.9)
        ax.set_xlim(0, f_max_hz)
        shade_bands(ax, label=False)
        for line in case.lines:
            if line["k"] >= 1:
                ax.axvline(line["frequency_hz"], color=_MODE_COLOURS.get(line["mode"], "grey"), ls=":", lw=0.9)
        for m in case.matches:
            ax.plot(
                m["frequency_hz"],
                m["psd"],
                "o",
                ms=5,
                mfc=_MODE_COLOURS.get(m["mode"], "white") if m["matched"] else "white",
                mec="black",
                mew=0.7,
            )
        ax.set_title(f"f_c = {case.rate_hz:g} Hz, delay {case.delay_s * 1e3:g} ms", fontsize=9)
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel(f"PSD {output} [(m/s^2)^2/Hz]", fontsize=8)
        _light_grid(ax)
    for ax in axes[n:]:
        ax.set_visible(False)
    handles = [
        plt.Line2D([], [], color=c, ls=":", label=f"|k f_c +- f_{m}|")
        for m, c in _MODE_COLOURS.items()
        if any(line["mode"] == m for case in cases for line in case.lines)
    ]
    handles.append(
        plt.Line2D([], [], marker="o", ls="", mfc="white", mec="black", label="detected peak (filled: matched)")
    )
    axes[0].legend(handles=handles, fontsize=7, loc="upper right")
    axes[0].figure.suptitle(title or "Body acceleration PSD per control rate, predicted modulation lines dotted")
    return axes[:n]


def metrics_vs_rate_plot(frame, indicators=("body_acc 20-50", "body_acc 50-500"), axes=None, title: str | None = None):
    """Band indicators against control rate, one line per actuator and delay (``frame``: the study's table)."""
    import matplotlib.pyplot as plt

    if axes is None:
        fig, axes = plt.subplots(
            1, len(indicators), figsize=(5 * len(indicators), 3.8), constrained_layout=True, squeeze=False
        )
        axes = list(axes.ravel())
    for ax, indicator in zip(axes, indicators):
        for (actuator, delay), group in frame.groupby(["actuator", "delay"], sort=False):
            group = group.sort_values("rate_hz")
            ax.semilogx(group["rate_hz"], group[indicator], "o-", ms=4, label=f"{actuator}, delay {delay}")
        ax.set_xlabel("control rate f_c [Hz]")
        ax.set_ylabel(f"RMS {indicator} Hz [m/s^2]")
        ax.grid(True, which="both", color="#dddddd", lw=0.4)
        ax.legend(fontsize=8)
    axes[0].figure.suptitle(title or "Band metrics against control rate")
    return axes


def pareto_plot(frame, axes=None, title: str | None = None):
    """The full-band front: 0-20 Hz comfort, road holding, travel and force against the 50-500 Hz body
    acceleration, one line per controller, each point labelled with its band weight (``frame``: the front's
    table, columns as ``quartercar.studies.pareto.POINT_METRICS`` or ``CAR_POINT_METRICS`` and ``force_rms``)."""
    import matplotlib.pyplot as plt

    comfort, weighted, travel, tire, _, x = list(frame.columns)[:6]  # the roles of POINT_METRICS (or the car's)
    panels = (
        ((comfort, weighted), "0-20 Hz comfort [m/s^2]"),
        ((tire,), f"RMS {tire.split()[0]} 0-20 Hz [N]"),
        ((travel,), f"RMS {travel.split()[0]} 0-20 Hz [m]"),
        (("force_rms",), "RMS actuator force [N]"),
    )
    if axes is None:
        fig, axes = plt.subplots(2, 2, figsize=(10, 7.5), constrained_layout=True)
        axes = list(axes.ravel())
    for ax, (columns, ylabel) in zip(axes, panels):
        for i, (controller, group) in enumerate(frame.groupby(level="controller", sort=False)):
            for column, style in zip(columns, ("o-", "s--")):
                label = f"{controller}" + (f", {column}" if len(columns) > 1 else "")
                ax.plot(group[x], group[column], style, color=f"C{i}", ms=4, label=label)
            for (_, weight), row in group.iterrows():
                ax.annotate(
                    f"{weight:g}", (row[x], row[columns[0]]), fontsize=7, xytext=(3, 3), textcoords="offset points"
                )
        ax.set_xlabel(f"RMS {x.split()[0]} 50-500 Hz [m/s^2]")
        ax.set_ylabel(ylabel)
        _light_grid(ax)
        ax.legend(fontsize=8)
    axes[0].figure.suptitle(title or "Full-band front: the band weight rho_hf at each point")
    return axes


def switching_plot(result, shown=None, axes=None, title: str | None = None):
    """The switching study: body-acceleration and damper-force PSDs of a few runs, and the damper force's
    50-500 Hz RMS against the valve time constant per law and command (``result``: a ``SwitchingResult``)."""
    import matplotlib.pyplot as plt

    frame = result.frame()
    s = result.settings
    law = s.laws[0]
    tau = [t for t in s.valve_ms if t > 0][:1] or [s.valve_ms[0]]
    shown = shown or ["passive"] + [f"{law} {c} {t:g} ms" for c in s.commands for t in (s.valve_ms[0], tau[0])]
    shown = list(dict.fromkeys(r for r in shown if r in result.spectra))
    if axes is None:
        fig, axes = plt.subplots(1, 3, figsize=(15, 4.2), constrained_layout=True)
    for label in shown:
        f, body, force = result.spectra[label]
        keep = (f >= 1.0) & (f <= 500.0)
        thin_f, thin_p = thin_spectrum(f[keep], body[keep])
        axes[0].loglog(thin_f, thin_p, lw=0.9, label=label)
        if force is not None:
            thin_f, thin_p = thin_spectrum(f[keep], force[keep])
            axes[1].loglog(thin_f, thin_p, lw=0.9, label=label)
    axes[0].set_ylabel("body acceleration PSD [(m/s^2)^2/Hz]")
    axes[1].set_ylabel("damper force PSD [N^2/Hz]")
    for ax in axes[:2]:
        ax.set_xlabel("frequency [Hz]")
        shade_bands(ax, label=False)
        ax.legend(fontsize=7)
    for law_name in s.laws:
        for command in s.commands:
            values = [frame.loc[f"{law_name} {command} {t:g} ms", "damper_force 50-500"] for t in s.valve_ms]
            axes[2].plot(s.valve_ms, values, "o-", ms=3, label=f"{law_name}, {command}")
    if "damper_force 50-500" in frame.columns and "passive" in frame.index:
        axes[2].axhline(frame.loc["passive", "damper_force 50-500"], color="k", ls="--", lw=0.8, label="passive")
    axes[2].set_xlabel("valve time constant [ms]")
    axes[2].set_ylabel("RMS damper force 50-500 Hz [N]")
    axes[2].legend(fontsize=7)
    for ax in axes:
        _light_grid(ax)
    axes[0].figure.suptitle(title or "Semi-active switching: what the commands add and the valve removes")
    return axes


def sweep_plot(table, metric: str, x: str, y: str | None = None, ax=None, title: str | None = None):
    """A sweep metric against one axis (mean over seeds, min-max band) or two axes (a heat map).

    Parameters
    ----------
    table : pandas.DataFrame
        The sweep's results (``axis <path>`` columns, metric columns, ``status``).
    metric : str
        A metric column, e.g. ``"body_acc 50-500"``.
    x, y : str
        Axis paths, e.g. ``"loop.control_rate_hz"``.
    """
    import matplotlib.pyplot as plt

    ok = table[table["status"] == "ok"]
    xc = f"axis {x}"
    if ax is None:
        fig, ax = plt.subplots(figsize=(7, 4.5), constrained_layout=True)
    if y is None:
        grouped = ok.groupby(xc)[metric]
        mean, low, high = grouped.mean(), grouped.min(), grouped.max()
        ax.plot(mean.index, mean.values, "o-", label="mean over seeds")
        ax.fill_between(mean.index, low.values, high.values, alpha=0.2, label="min-max over seeds")
        ax.set_xlabel(x)
        ax.set_ylabel(metric)
        values = np.asarray(mean.index, dtype=float)
        if values.size > 2 and values.min() > 0 and values.max() / values.min() > 20:
            ax.set_xscale("log")
        ax.legend(fontsize=8)
    else:
        yc = f"axis {y}"
        grid = ok.pivot_table(index=yc, columns=xc, values=metric, aggfunc="mean")
        mesh = ax.pcolormesh(np.arange(grid.shape[1] + 1), np.arange(grid.shape[0] + 1), grid.values, shading="flat")
        ax.set_xticks(np.arange(grid.shape[1]) + 0.5, [f"{v:.3g}" for v in grid.columns], rotation=45, fontsize=8)
        ax.set_yticks(np.arange(grid.shape[0]) + 0.5, [f"{v:.3g}" for v in grid.index], fontsize=8)
        ax.set_xlabel(x)
        ax.set_ylabel(y)
        ax.figure.colorbar(mesh, ax=ax, label=metric)
    ax.grid(True, color="#dddddd", lw=0.4)
    ax.set_title(title or f"{metric} across the sweep")
    return ax


def save_figure(figure, path, dpi: int = 130) -> None:
    """Save ``figure`` to ``path`` (format from the suffix) and close it."""
    import matplotlib.pyplot as plt

    figure.savefig(path, dpi=dpi)
    plt.close(figure)
