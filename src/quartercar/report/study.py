"""Write a :class:`~quartercar.studies.StudyResult` as tables (CSV), ``study.json``, figures
(PNG and SVG) and a self-contained ``index.html`` (figures embedded)."""

from __future__ import annotations

import base64
import html
from pathlib import Path

from ..studies.published import ACTIVE, PASSIVE, StudyResult
from .output import OutputDirectory

__all__ = ["write_study"]

_CSS = """body{font-family:system-ui,sans-serif;max-width:62rem;margin:auto;padding:1rem;color:#222;line-height:1.4}
table{border-collapse:collapse;font-size:.85rem;margin:.5rem 0 1.5rem;display:block;overflow-x:auto}
th,td{border:1px solid #ccc;padding:.2rem .5rem;text-align:right}th{background:#f3f3f3}
img{max-width:100%;height:auto}h2{border-bottom:1px solid #ddd;margin-top:2rem}figure{margin:1rem 0}
figcaption{font-size:.85rem;color:#555}@media print{figure,table{page-break-inside:avoid}}"""


def _image(path: Path, caption: str) -> str:
    data = base64.b64encode(path.read_bytes()).decode("ascii")
    return (f'<figure><img alt="{html.escape(caption)}" src="data:image/png;base64,{data}">'
            f"<figcaption>{html.escape(caption)}</figcaption></figure>")


def _table(frame, digits: int = 4) -> str:
    return frame.to_html(float_format=lambda x: f"{x:.{digits}g}", border=0)


def _p(text: str) -> str:
    return f"<p>{html.escape(text)}</p>"


class _Report:
    """Collects sections and writes every figure in PNG and SVG."""

    def __init__(self, out: OutputDirectory):
        self.out = out
        self.sections: list[tuple[str, str]] = []

    def figure(self, stem: str, fig, caption: str) -> str:
        paths = self.out.save_figure(stem, fig)
        return _image(paths["png"], caption)

    def add(self, title: str, body: str) -> None:
        self.sections.append((title, body))


def write_study(result: StudyResult, out: str | Path, overwrite: bool = False, command: str = "") -> Path:
    """Write the study; returns the path of ``index.html``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import pandas as pd

    from ..parameters import save_parameters
    from ..plotting import bode_plot, psd_band_panels, radar_chart, time_history_plot

    out_dir = OutputDirectory(out, overwrite=overwrite, command=command)
    report = _Report(out_dir)
    s = result.settings

    modal = pd.concat([m.to_frame() for m in result.modal.values()], ignore_index=True)
    out_dir.write_csv("modal.csv", modal)
    deviation = pd.DataFrame([{"model": model, "mode": label, **values}
                              for model, dev in result.modal_deviation.items() for label, values in dev.items()])
    out_dir.write_csv("modal_deviation.csv", deviation)
    report.add("Complex modal analysis", _table(modal.set_index(["model", "kind"]))
               + _p("Deviation of the body and wheel modes (damped frequency) from the LFM "
                    "(published claim: below 3 %):") + _table(deviation.set_index(["model", "mode"])))

    body = ""
    for stem, responses, title in (("bode_passive", result.bode, "Passive models"),
                                   ("bode_active", result.bode_active, "LQR (continuous loop)")):
        fig, axes = plt.subplots(2, 1, sharex=True, figsize=(8, 6), constrained_layout=True,
                                 gridspec_kw={"height_ratios": [2, 1]})
        bode_plot(responses, "body_acc", axes=axes, title=f"Body acceleration per road velocity: {title}")
        body += report.figure(stem, fig, f"Bode plot of body_acc / road velocity, {title.lower()} (analytic)")
    report.add("Frequency response", body)

    gains = pd.concat([d.to_frame() for d in result.lqr.values()], axis=1)
    out_dir.write_csv("lqr_gains.csv", gains)
    report.add("LQR gains", _p(f"Unified objective, weights rho = {list(s.weights.as_tuple())}; u = -K x with K "
                               "in N/m on relative displacements and N s/m on velocities (empty: the model has "
                               "no such state).") + _table(gains.fillna(float("nan")), 6))

    for key, names, analytic, timed, title in (
            ("passive", PASSIVE, result.passive, result.passive_time, "Passive comparison"),
            ("active", ACTIVE, result.active, result.active_time, "Active (LQR) comparison")):
        body = _p("Band RMS: body_acc [m/s^2], susp_defl [m], tire_load [N]; dX relative to the first variant, "
                  "each step against the previous one; C in % of the summed |dX|.")
        out_dir.write_csv(f"bands_{key}_analytic.csv", analytic.to_frame())
        body += "<h3>Analytic (continuous loop, exact)</h3>" + _table(analytic.to_frame())
        fig = plt.figure(figsize=(6.5, 6), constrained_layout=True)
        radar_chart(analytic, ax=fig.add_subplot(projection="polar"), title=f"{title}, analytic")
        body += report.figure(f"radar_{key}_analytic", fig, f"Radar chart, {title.lower()}, analytic")
        if timed is not None:
            out_dir.write_csv(f"bands_{key}_time.csv", timed.to_frame())
            body += (f"<h3>Time domain (sampled loop at {s.control_rate_hz:g} Hz, {s.duration_s:g} s, seed {s.seed})</h3>"
                     + _table(timed.to_frame()))
            fig = plt.figure(figsize=(6.5, 6), constrained_layout=True)
            radar_chart(timed, ax=fig.add_subplot(projection="polar"), title=f"{title}, time domain")
            body += report.figure(f"radar_{key}_time", fig, f"Radar chart, {title.lower()}, time domain")
            fig, axes = plt.subplots(1, 3, figsize=(12, 4), constrained_layout=True)
            psd_band_panels({n: result.spectra[n] for n in names}, "body_acc",
                            {n: result.analytic_spectra[n] for n in names}, axes=axes,
                            title=f"Body acceleration PSD: {title}")
            body += report.figure(f"psd_{key}", fig, f"Body acceleration PSD per band, {title.lower()} "
                                                     "(solid: simulation, dashed: analytic)")
        if key == "active":
            effort = {n: {"force_rms_analytic_N": result.analytic[n].force_rms} for n in names}
            for n in names:
                if n in result.time_domain:
                    t = result.time_domain[n]
                    effort[n].update({"force_rms_time_N": t.force_rms, "force_peak_N": t.extra["force_peak"],
                                      "J_u_N2s": t.extra["J_u"]})
            effort_frame = pd.DataFrame(effort).T
            out_dir.write_csv("control_effort.csv", effort_frame)
            body += "<h3>Control effort</h3>" + _table(effort_frame)
            if result.force_window:
                fig, ax = plt.subplots(figsize=(9, 3.5), constrained_layout=True)
                time_history_plot(result.force_window, "force", ax=ax, title="Actuator force (local window)")
                body += report.figure("force_history", fig, "Actuator force, 0.1 s window (zero-order-held "
                                                            "commands; AD1 through the 300/(s+300) lag)")
        report.add(title, body)

    if result.controllers:
        rows = {}
        for name, stats in result.controllers.items():
            rows[name] = {**stats.indicators(), "force_rms_N": stats.force_rms,
                          "force_peak_N": stats.extra.get("force_peak", 0.0), "J_u_N2s": stats.extra.get("J_u", 0.0)}
        frame = pd.DataFrame(rows).T
        out_dir.write_csv("controllers_hfm_rb_ad1.csv", frame)
        m = result.mpc_solves
        solves = (f"MPC: horizon {s.mpc_horizon}, |u| <= {s.force_limit_n:g} N; {m['qp_solves']} QP solves and "
                  f"{m['shortcut_periods']} periods whose unconstrained optimum met the bound (exact, no solve "
                  f"needed); {m['failures']} solver failures.")
        if m["qp_solves"]:
            solves += (f" Solve time p50 {m['solve_time_p50_s'] * 1e6:.0f} us, p99 {m['solve_time_p99_s'] * 1e6:.0f} us, "
                       f"max {m['solve_time_max_s'] * 1e6:.0f} us against the {m['control_period_s'] * 1e3:g} ms period.")
        report.add("LQR vs MPC vs passive on HFM-RB with actuator lag",
                   _p("Time domain, same road; passive = P-HFM-RB, LQR = A-HFM-RB-AD1 (continuous design, emulated), "
                      "MPC on the ZOH model with the actuator state.") + _table(frame) + _p(solves))

    save_parameters(result.parameters, out_dir.file("parameters.toml"), overwrite=True)
    out_dir.write_json("study.json", result.to_dict())
    provenance = result.parameters.provenance
    rows = {**{k: v for k, v in s.to_dict().items() if k != "road"}, **{f"road {k}": v for k, v in s.road.to_dict().items()},
            "parameter set": result.parameters.name, "source": provenance.source,
            "assumed values": ", ".join(provenance.assumed) or "none", "notes": provenance.notes,
            **result.environment, "runtime [s]": f"{result.runtime_s:.2f}"}
    settings = "".join(f"<tr><th>{html.escape(str(k))}</th><td style='text-align:left'>{html.escape(str(v))}</td></tr>"
                       for k, v in rows.items())
    report.add("Settings and provenance", f"<table>{settings}</table>")
    body = "".join(f"<h2>{html.escape(title)}</h2>{content}" for title, content in report.sections)
    page = (f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>"
            f"<meta name='viewport' content='width=device-width, initial-scale=1'>"
            f"<title>quartercar study: {html.escape(result.parameters.name)}</title><style>{_CSS}</style></head>"
            f"<body><h1>Full-band quarter-vehicle study: {html.escape(result.parameters.name)}</h1>"
            + _p(f"Road: {s.road.label} at {s.road.speed_mps:g} m/s (G_d(n0) = {s.road.gd_n0:.4g} m^3, "
                 f"n_min = {s.road.n_min:g} cycles/m). Computed in {result.runtime_s:.1f} s.")
            + f"{body}</body></html>")
    index = out_dir.file("index.html")
    index.write_text(page, encoding="utf-8")
    out_dir.finish()
    return index
