"""Band tables of one or several cases side by side: a frame with units for people, a dict for scripts."""

from __future__ import annotations

from ..outputs import metric_unit

__all__ = ["band_values", "band_frame", "describe_bands", "bands_document"]

#: Figures reported beside the band indicators.
EXTRA = ("J_u", "force_peak", "body_acc_wk_rms", "damper_force_rms", "coherence 20-50", "coherence 50-500")


def band_values(stats) -> dict:
    """``{metric: value}``: the band indicators, the RMS force and the figures of :data:`EXTRA`."""
    return {**stats.indicators(), "force_rms": stats.force_rms, **{k: v for k, v in stats.extra.items() if k in EXTRA}}


def band_frame(columns: dict):
    """Metrics (rows, with a unit column) by column (a controller, or ``"value"``)."""
    import pandas as pd

    frame = pd.DataFrame({name: band_values(stats) for name, stats in columns.items()})
    frame.insert(0, "unit", [metric_unit(m) for m in frame.index])
    frame.index.name = "metric"
    return frame


def describe_bands(case, method: str, stats) -> str:
    """One line that echoes the model, parameters, road and method of a band table."""
    road = case.roughness
    text = (
        f"model {case.model}, parameters {case.parameters.name}, road {road.label} at {road.speed_mps:g} m/s "
        f"(G_d(n0) = {road.gd_n0:.4g} m^3, n_min = {road.n_min:g} cycles/m), actuator {case.actuator.kind}; "
    )
    if method == "analytic":
        return text + (
            "analytic: exact integrals of the continuous loop (an LQG: its continuous counterpart, Kalman-Bucy "
            "filter and continuous LQR, with the sensor noise as further inputs)"
        )
    return text + (
        f"time domain: the sampled loop at {case.loop.control_rate_hz:g} Hz, delay {case.loop.delay_s * 1e3:g} ms, "
        f"{case.run.duration_s:g} s record ({case.run.transient_s:g} s discarded), seed {case.run.seed}, "
        f"Welch segment {stats.extra['segment_s']:.3g} s"
    )


def bands_document(cases: list, results: dict, method: str) -> dict:
    """The JSON of ``quartercar bands``: one case's figures (or ``controllers``), ``units`` and ``settings``."""
    first, stats = cases[0], results[cases[0].controller.kind]
    settings = {
        "model": first.model,
        "parameters": first.parameters.name,
        "controller": first.controller.kind if len(cases) == 1 else [c.controller.kind for c in cases],
        "actuator": first.actuator.kind,
        "method": method,
        "road": first.roughness.to_dict(),
    }
    weighted = [c for c in cases if hasattr(c.controller, "weights")]
    if weighted:
        settings["lqr_weights"] = list(weighted[0].controller.weights)
    if method == "time":
        loop, run = first.loop, first.run
        settings.update(
            {
                "control_rate_hz": loop.control_rate_hz,
                "delay_s": loop.delay_s,
                "duration_s": run.duration_s,
                "transient_s": run.transient_s,
                "seed": run.seed,
                "welch_segment_s": stats.extra["segment_s"],
            }
        )
    per_kind = {
        kind: {"bands": s.bands, "force_rms": s.force_rms, **{k: v for k, v in s.extra.items() if k in EXTRA}}
        for kind, s in results.items()
    }
    data = per_kind[first.controller.kind] if len(cases) == 1 else {"controllers": per_kind}
    return {**data, "units": {m: metric_unit(m) for m in band_values(stats)}, "settings": settings}
