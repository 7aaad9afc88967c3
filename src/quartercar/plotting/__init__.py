"""Figures for reports. Each function draws a result on given axes (or new ones) and returns the axes;
matplotlib is imported here only, so the numerical library runs without it."""

from .car_noise import contribution_plot, selection_plot
from .figures import (
    BAND_COLOURS,
    bode_plot,
    control_rate_psd_plot,
    metrics_vs_rate_plot,
    pareto_plot,
    psd_band_panels,
    radar_chart,
    save_figure,
    shade_bands,
    sweep_plot,
    switching_plot,
    time_history_plot,
)
from .noise import ear_plot, latency_plot

__all__ = [
    "BAND_COLOURS",
    "bode_plot",
    "contribution_plot",
    "control_rate_psd_plot",
    "ear_plot",
    "latency_plot",
    "metrics_vs_rate_plot",
    "pareto_plot",
    "psd_band_panels",
    "radar_chart",
    "save_figure",
    "selection_plot",
    "shade_bands",
    "sweep_plot",
    "switching_plot",
    "time_history_plot",
]
