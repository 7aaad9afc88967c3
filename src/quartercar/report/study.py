"""Write a :class:`~quartercar.studies.StudyResult` as tables, figures and ``index.html``."""

from __future__ import annotations

import base64
import html
from pathlib import Path

from ..studies.published import StudyResult
from .output import OutputDirectory

__all__ = ["write_study"]

_CSS = """body{font-family:system-ui,sans-serif;max-width:60rem;margin:auto;padding:1rem;color:#222}
table{border-collapse:collapse;font-size:.85rem;margin:.5rem 0 1.5rem;display:block;overflow-x:auto}
th,td{border:1px solid #ccc;padding:.2rem .5rem;text-align:right}th{background:#f3f3f3}
img{max-width:100%;height:auto}h2{border-bottom:1px solid #ddd;margin-top:2rem}
code{background:#f5f5f5;padding:0 .2rem}@media print{h2{page-break-before:auto}}"""


def _image(path: Path, alt: str) -> str:
    data = base64.b64encode(path.read_bytes()).decode("ascii")
    return f'<figure><img alt="{html.escape(alt)}" src="data:image/png;base64,{data}"><figcaption>{html.escape(alt)}</figcaption></figure>'


def _table(frame, digits: int = 4) -> str:
    return frame.to_html(float_format=lambda x: f"{x:.{digits}g}", border=0)


def write_study(result: StudyResult, out: str | Path, overwrite: bool = False, command: str = "") -> Path:
    """Write every table (CSV), the whole result (``study.json``), figures (PNG/SVG) and ``index.html``.

    Returns
    -------
    Path
        The ``index.html`` file.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import pandas as pd

    from ..parameters import save_parameters
    from ..plotting import bode_plot, radar_chart

    out = OutputDirectory(out, overwrite=overwrite, command=command)
    sections = []

    modal_frame = pd.concat([m.to_frame() for m in result.modal.values()], ignore_index=True)
    out.write_csv("modal.csv", modal_frame)
    deviation_rows = [{"model": model, "mode": label, **values}
                      for model, dev in result.modal_deviation.items() for label, values in dev.items()]
    deviation_frame = pd.DataFrame(deviation_rows)
    out.write_csv("modal_deviation.csv", deviation_frame)
    sections.append(("Complex modal analysis", _table(modal_frame.set_index(["model", "kind"]))
                     + "<p>Deviation of the body and wheel modes (damped frequency) from the LFM:</p>"
                     + _table(deviation_frame.set_index(["model", "mode"]))))

    figures = {}
    fig, _ = plt.subplots(2, 1, sharex=True, figsize=(8, 6), constrained_layout=True,
                          gridspec_kw={"height_ratios": [2, 1]})
    bode_plot(result.bode, "body_acc", axes=fig.axes, title="Passive body acceleration per road velocity")
    figures["bode_passive"] = out.save_figure("bode_passive", fig)
    fig, _ = plt.subplots(2, 1, sharex=True, figsize=(8, 6), constrained_layout=True,
                          gridspec_kw={"height_ratios": [2, 1]})
    bode_plot(result.bode_active, "body_acc", axes=fig.axes, title="LQR-controlled body acceleration per road velocity")
    figures["bode_active"] = out.save_figure("bode_active", fig)
    sections.append(("Frequency response", _image(figures["bode_passive"]["png"], "Bode plot, passive models")
                     + _image(figures["bode_active"]["png"], "Bode plot, LQR (continuous, analytic)")))

    gains = pd.concat([d.to_frame() for d in result.lqr.values()], axis=1)
    out.write_csv("lqr_gains.csv", gains)
    sections.append(("LQR gains", f"<p>Weights rho = {list(result.weights.as_tuple())}; u = -K x, "
                     "K in N/m on relative displacements, N s/m on velocities.</p>" + _table(gains, 6)))

    for key, comparison, title in (("passive", result.passive, "Passive comparison (analytic)"),
                                   ("active", result.active, "LQR comparison (analytic)")):
        frame = comparison.to_frame()
        out.write_csv(f"bands_{key}_analytic.csv", frame)
        fig = plt.figure(figsize=(6.5, 6), constrained_layout=True)
        radar_chart(comparison, ax=fig.add_subplot(projection="polar"), title=title)
        figures[f"radar_{key}"] = out.save_figure(f"radar_{key}", fig)
        body = _table(frame)
        if key == "active":
            effort = pd.DataFrame({"force_rms_N": {n: result.statistics[n].force_rms for n in comparison.variants}})
            out.write_csv("force_rms_analytic.csv", effort)
            body += "<p>RMS actuator force (0-inf):</p>" + _table(effort)
        sections.append((title, "<p>Band RMS: body_acc [m/s^2], susp_defl [m], tire_load [N]; "
                         "dX relative to the first variant; C in % of the summed |dX|.</p>"
                         + body + _image(figures[f"radar_{key}"]["png"], f"Radar chart, {title}")))

    save_parameters(result.parameters, out.file("parameters.toml"), overwrite=True)
    out.write_json("study.json", result.to_dict())
    provenance = result.parameters.provenance
    settings = "".join(f"<tr><th>{html.escape(str(k))}</th><td style='text-align:left'>{html.escape(str(v))}</td></tr>"
                       for k, v in {**result.settings, "source": provenance.source,
                                    "assumed values": ", ".join(provenance.assumed) or "none",
                                    "notes": provenance.notes, "runtime [s]": f"{result.runtime_s:.3f}"}.items())
    sections.append(("Settings and provenance", f"<table>{settings}</table>"))
    body = "".join(f"<h2>{html.escape(title)}</h2>{content}" for title, content in sections)
    page = (f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>"
            f"<meta name='viewport' content='width=device-width, initial-scale=1'>"
            f"<title>quartercar study: {html.escape(result.parameters.name)}</title><style>{_CSS}</style></head>"
            f"<body><h1>Full-band quarter-vehicle study: {html.escape(result.parameters.name)}</h1>"
            f"<p>Road: {html.escape(result.road.label)} at {result.road.speed_mps:g} m/s "
            f"(G_d(n0) = {result.road.gd_n0:.4g} m^3). All values from the exact analytic band integrals.</p>"
            f"{body}</body></html>")
    index = out.file("index.html")
    index.write_text(page, encoding="utf-8")
    out.finish()
    return index
