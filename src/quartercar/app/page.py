"""The explorer's page (Panel on a Bokeh server): the controls on the left, the answers on the right.

Data flows one way: a control's text -> :func:`~quartercar.app.controls.apply` -> a new Case (or the message the
command line gives, beside the control; the case and the answers stay as they were) -> its
:func:`~quartercar.app.answers.answer` -> the views. A linear loop answers in the page's thread (the band table and
the PSD first, the ear after); a nonlinear one in a :class:`~quartercar.app.worker.SimulationWorker`, with
"simulating…" shown meanwhile.
"""

from __future__ import annotations

import html
import math
from pathlib import Path
from typing import Any

import numpy as np
import panel as pn
from bokeh.models import ColumnDataSource, DataRange1d, Range1d
from bokeh.models.annotations import BoxAnnotation
from bokeh.plotting import figure

from ..errors import InputError
from .answers import Answer, answer, ear
from .controls import Control, apply, controls_for, shown, value_of
from .saving import command_line, save_case
from .worker import SimulationWorker

__all__ = ["Explorer"]

_BAND_COLOURS = {"0-20": "#4c72b0", "20-50": "#dd8452", "50-500": "#55a868"}
_BAND_EDGES = {"0-20": (1.0, 20.0), "20-50": (20.0, 50.0), "50-500": (50.0, 500.0)}


#: The tables' look (each pane has its own shadow root, so each gets the sheet).
_TABLE_CSS = """
table { border-collapse: collapse; font-size: 90%; margin: 4px 12px 8px 0; }
th, td { padding: 2px 8px; border-bottom: 1px solid #e4e4e4; text-align: right; }
th:first-child, td:first-child { text-align: left; }
caption { font-weight: bold; padding-bottom: 2px; }
"""


def _table_pane(name: str) -> pn.pane.HTML:
    return pn.pane.HTML("", css_classes=[name], stylesheets=[_TABLE_CSS], sizing_mode="stretch_width")


def _slug(key: str) -> str:
    return "qc-" + key.replace(".", "-").replace("_", "-")


def _error_html(text: str) -> str:
    return f"<span style='color:#b00020'>{html.escape(text)}</span>"


def _number(value: float) -> str:
    return "-" if value is None or not math.isfinite(value) else f"{value:.4g}"


class Explorer:
    """One session's page: the current case, its answer, the pinned reference, and the widgets.

    Parameters
    ----------
    case : Case
        The starting case (its values are the ones marked beside each control).
    ntf : NoiseTransfer, optional
        With it, the sound at the ear per band and 1/3-octave and the RNC bound.
    folder : path, optional
        Where "Save case" writes a relative file name (default: the working folder).
    """

    def __init__(self, case, ntf=None, folder: str | Path | None = None):
        self.base, self.case, self.ntf = case, case, ntf
        self.folder = Path(folder) if folder is not None else Path.cwd()
        self.reference: Answer | None = None
        self.current: Answer | None = None
        self.worker = SimulationWorker()
        self._document = pn.state.curdoc
        self._messages: dict[str, pn.pane.HTML] = {}
        self._build()
        self._refresh()

    # -- layout ---------------------------------------------------------------------------------------------------
    def _build(self) -> None:
        self.controls = pn.Column(width=330, css_classes=["qc-controls"])
        self.status = pn.pane.HTML("", css_classes=["qc-status"], sizing_mode="stretch_width")
        self.band_table, self.mode_table, self.noise_table = map(_table_pane, ("qc-bands", "qc-modes", "qc-noise"))
        self._psd_sources = [ColumnDataSource({"f": [], "psd": []}) for _ in range(2)]
        self._line_source = ColumnDataSource({"f": [], "low": [], "high": []})
        self.psd_figure = self._psd_plot()
        self._third_sources = [ColumnDataSource({"f": [], "la": []}) for _ in range(2)]
        self.third_figure = self._third_plot()
        pin = pn.widgets.Button(label="Pin as reference", css_classes=["qc-pin"])
        pin.on_click(lambda event: self._later(self.pin))
        unpin = pn.widgets.Button(label="Clear reference", css_classes=["qc-unpin"])
        unpin.on_click(lambda event: self._later(lambda: self.pin(clear=True)))
        self.save_name = pn.widgets.TextInput(
            label="case file", value="quartercar-case.toml", css_classes=["qc-save-name"]
        )
        self.overwrite = pn.widgets.Checkbox(label="overwrite", css_classes=["qc-overwrite"])
        save = pn.widgets.Button(label="Save case", color="primary", css_classes=["qc-save"])
        save.on_click(lambda event: self._later(self.save))
        self.saved = pn.pane.HTML("", css_classes=["qc-saved"], sizing_mode="stretch_width")
        self.command = pn.widgets.TextAreaInput(label="command line", value="", height=90, css_classes=["qc-command"])
        copy = pn.widgets.Button(label="Copy command", css_classes=["qc-copy"])
        copy.js_on_click(args={"area": self.command}, code="navigator.clipboard.writeText(area.value)")
        answers = pn.Column(
            self.status,
            pn.Row(pin, unpin),
            self.band_table,
            pn.pane.Bokeh(self.psd_figure, sizing_mode="stretch_width"),
            pn.Row(self.mode_table, self.noise_table, sizing_mode="stretch_width"),
            *([pn.pane.Bokeh(self.third_figure, sizing_mode="stretch_width")] if self.ntf is not None else []),
            pn.Row(self.save_name, self.overwrite, save, align="end"),
            self.saved,
            pn.Row(self.command, copy, sizing_mode="stretch_width"),
            sizing_mode="stretch_width",
        )
        self.layout = pn.Row(self.controls, answers, sizing_mode="stretch_width")
        self._fill_controls()

    def _psd_plot(self):
        scale = DataRange1d()  # set by the PSD lines only
        plot = figure(
            x_axis_type="log",
            y_axis_type="log",
            height=320,
            sizing_mode="stretch_width",
            x_range=Range1d(start=1.0, end=500.0),
            y_range=scale,
            x_axis_label="frequency [Hz]",
            y_axis_label="PSD [(m/s^2)^2/Hz]",
            title="body acceleration (the car: the seat's); lines: the digital loop's folded lines",
        )
        for band, (f1, f2) in _BAND_EDGES.items():
            plot.add_layout(BoxAnnotation(left=f1, right=f2, fill_color=_BAND_COLOURS[band], fill_alpha=0.07))
        plot.segment("f", "low", "f", "high", source=self._line_source, line_color="#999999", line_dash="dotted")
        current = plot.line("f", "psd", source=self._psd_sources[0], line_width=2, legend_label="current")
        reference = plot.line(
            "f", "psd", source=self._psd_sources[1], line_color="#c44e52", line_dash="dashed", legend_label="reference"
        )
        scale.renderers = [current, reference]  # the folded lines' segments do not set the scale
        plot.legend.location = "bottom_left"
        return plot

    def _third_plot(self):
        plot = figure(
            x_axis_type="log",
            height=260,
            sizing_mode="stretch_width",
            x_axis_label="1/3-octave [Hz]",
            y_axis_label="L_A [dB(A)]",
            title="sound at the ear per 1/3-octave",
        )
        for source, colour, name in zip(self._third_sources, ("#4c72b0", "#c44e52"), ("current", "reference")):
            plot.line("f", "la", source=source, line_color=colour, legend_label=name)
            plot.scatter("f", "la", source=source, color=colour)
        plot.legend.location = "bottom_right"
        return plot

    def _fill_controls(self) -> None:
        """The controls of the current case (the controller's options and the vehicle's values follow it)."""
        widgets: list = [pn.pane.HTML("<b>quartercar explore</b>")]
        self._messages = {}
        group = None
        for control in controls_for(self.case):
            if control.group != group:
                group = control.group
                widgets.append(pn.pane.HTML(f"<h4 style='margin:8px 0 0 0'>{group}</h4>"))
            widgets += [self._widget(control), self._message_pane(control)]
        self.controls.objects = widgets

    def _widget(self, control: Control):
        value = value_of(self.case, control.key)
        unit = f" [{control.unit}]" if control.unit and control.unit != "-" else ""
        marked = self._marked(control)
        label = f"{control.label}{unit}{marked}"
        widget: Any
        if control.choices:
            options = list(dict.fromkeys([*control.choices, str(value)]))
            widget = pn.widgets.Select(label=label, options=options, value=str(value), css_classes=[_slug(control.key)])
        else:
            widget = pn.widgets.TextInput(label=label, value=shown(value), css_classes=[_slug(control.key)])
        widget.param.watch(lambda event, c=control: self._later(lambda: self.change(c, event.new)), "value")
        return widget

    def _marked(self, control: Control) -> str:
        """The parameter set's own value beside a vehicle control (what the user moved away from)."""
        if not control.is_parameter or self.base.vehicle != self.case.vehicle:
            return ""
        return f" ({self.base.parameters.name}: {shown(value_of(self.base, control.key))})"

    def _message_pane(self, control: Control) -> pn.pane.HTML:
        pane = pn.pane.HTML("", visible=False, css_classes=["qc-message", f"{_slug(control.key)}-message"])
        self._messages[control.key] = pane
        return pane

    def _say(self, key: str, text: str, error: bool = False) -> None:
        pane = self._messages.get(key)
        if pane is None:
            return
        colour = "#b00020" if error else "#8a6d00"
        pane.object = (
            f"<div class='qc-said' style='color:{colour};font-size:85%;max-width:320px'>{html.escape(text)}</div>"
        )
        pane.visible = bool(text)

    # -- actions --------------------------------------------------------------------------------------------------
    def change(self, control: Control, text) -> None:
        """A control's new text: the new case and its answer, or the message beside the control."""
        try:
            case, said = apply(self.case, control, str(text))
            fresh = None if case.method() == "time" else answer(case)  # the exact answer, or its error now
        except InputError as exc:
            self._say(control.key, str(exc), error=True)
            return
        self._say(control.key, "\n".join(said))
        rebuild = control.key in ("vehicle", "model.name", "controller.kind")
        self.case = case
        if rebuild:
            self._fill_controls()
        self._refresh(fresh)

    def _refresh(self, fresh: Answer | None = None) -> None:
        """Show the current case's answer: computed here (linear), or simulated in the worker."""
        self.command.value = self._command()
        if self.case.method() == "time":
            self.status.object = f"<i>simulating… {self.case.label}, {self.case.run.duration_s:g} s of road</i>"
            self.worker.submit(self.case, self.ntf, self._delivered)
            return
        self.worker.cancel()
        try:
            self._show(fresh or answer(self.case))
        except InputError as exc:
            self.status.object = _error_html(str(exc))
            return
        if self.ntf is not None:
            self._later(self._show_ear)

    def _delivered(self, found) -> None:
        """A simulation's answer (or its error), from the worker's thread."""
        if isinstance(found, str):
            self._later(lambda: setattr(self.status, "object", _error_html(found)))
        else:
            self._later(lambda: self._show(found))

    def _later(self, callback) -> None:
        """``callback`` on the session's event loop, which holds the document's lock that changing the plots' data
        needs (the served page; a widget's watcher runs without it), or now (a notebook, a test)."""
        document = self._document
        if document is not None and getattr(document, "session_context", None) is not None:
            document.add_next_tick_callback(callback)
        else:
            callback()

    def _show_ear(self) -> None:
        if self.current is None or self.current.noise is not None:  # a newer change's ear already shown
            return
        try:
            self.current.noise = ear(self.case, self.ntf)
        except InputError as exc:
            self.noise_table.object = _error_html(str(exc))
            return
        self._draw()

    def pin(self, clear: bool = False) -> None:
        """Keep the current answer as the reference (or drop it)."""
        self.reference = None if clear else self.current
        self._draw()

    def save(self) -> None:
        """Write the case and its vehicle file (never over a file unless 'overwrite' is ticked)."""
        name = Path((self.save_name.value or "").strip() or "quartercar-case.toml").expanduser()
        path = name if name.is_absolute() else self.folder / name
        try:
            case_file, vehicle_file = save_case(self.case, path, overwrite=self.overwrite.value)
        except InputError as exc:
            self.saved.object = _error_html(str(exc))
            return
        files = " and ".join(f"<code>{html.escape(str(f))}</code>" for f in (case_file, vehicle_file))
        self.saved.object = f"saved {files}"
        self.command.value = self._command(vehicle_file)

    def _command(self, vehicle_file=None) -> str:
        line, unexpressed = command_line(self.case, vehicle_file)
        if not unexpressed:
            return line
        return f"{line}\n# not expressible as flags (the case file keeps them): {', '.join(unexpressed)}"

    # -- views ----------------------------------------------------------------------------------------------------
    def _show(self, found: Answer) -> None:
        self.current = found
        self._draw()

    def _draw(self) -> None:
        now, then = self.current, self.reference
        if now is None:
            return
        notes = "".join(f"<div style='color:#8a6d00;font-size:85%'>{html.escape(n)}</div>" for n in now.notes)
        self.status.object = (
            f"<b>{html.escape(now.label)}</b>: {html.escape(now.method_text)} "
            f"<span class='qc-seconds' style='color:#777'>({1e3 * now.seconds:.0f} ms)</span>{notes}"
        )
        self.band_table.object = _band_html(now, then)
        self.mode_table.object = _mode_html(now)
        self.noise_table.object = _noise_html(now, then) if now.noise is not None else ""
        keep = now.psd > 0
        self._psd_sources[0].data = {"f": now.frequency_hz[keep], "psd": now.psd[keep]}
        if then is not None:
            kept = then.psd > 0
            self._psd_sources[1].data = {"f": then.frequency_hz[kept], "psd": then.psd[kept]}
        else:
            self._psd_sources[1].data = {"f": [], "psd": []}
        low, high = (float(now.psd[keep].min()), float(now.psd[keep].max())) if keep.any() else (1e-12, 1.0)
        lines = now.lines_hz
        self._line_source.data = {"f": lines, "low": np.full(lines.size, low), "high": np.full(lines.size, high)}
        for source, found in zip(self._third_sources, (now, then)):
            thirds = found.noise["thirds"] if found is not None and found.noise else []
            source.data = {"f": [t[0] for t in thirds], "la": [t[1] for t in thirds]}

    def panel(self):
        """The page as a Panel object (served, or shown in a notebook)."""
        return self.layout


def _band_html(now: Answer, then: Answer | None) -> str:
    head = "<tr><th>metric</th><th>unit</th><th>current</th>"
    head += "<th>reference</th><th>change</th></tr>" if then is not None else "</tr>"
    rows = []
    for metric, (value, unit) in now.bands.items():
        cells = f"<td>{metric}</td><td>{html.escape(unit)}</td>"
        cells += f"<td class='qc-value' data-metric='{metric}' data-value='{value!r}'>{_number(value)}</td>"
        if then is not None:
            old = then.bands.get(metric, (math.nan, unit))[0]
            change = 100.0 * (value - old) / old if old else math.nan
            cells += f"<td>{_number(old)}</td><td>{'-' if not math.isfinite(change) else f'{change:+.1f} %'}</td>"
        rows.append(f"<tr>{cells}</tr>")
    methods = f"<caption style='text-align:left'>current: {html.escape(now.method)}"
    methods += f"; reference ({html.escape(then.label)}): {html.escape(then.method)}" if then is not None else ""
    return f"<table class='qc-band-table'>{methods}</caption>{head}{''.join(rows)}</table>"


def _mode_html(now: Answer) -> str:
    rows = "".join(
        f"<tr><td>{html.escape(m['label'])}</td><td>{m['natural_frequency_hz']:.2f}</td>"
        f"<td>{m['damping_ratio']:.3f}</td></tr>"
        for m in now.modes
    )
    head = "<tr><th>mode</th><th>f_n [Hz]</th><th>zeta [-]</th></tr>"
    return f"<table><caption style='text-align:left'>modes</caption>{head}{rows}</table>"


def _noise_html(now: Answer, then: Answer | None) -> str:
    keys = (("LA_dBA", "L_A [dB(A)]"), ("rnc_dBA", "RNC [dB(A)]"), ("rnc_causal_dBA", "RNC causal [dB(A)]"))
    head = "<tr><th>band</th>" + "".join(f"<th>{label}</th>" for _, label in keys) + "</tr>"
    rows = []
    for band in ("0-20", "20-50", "50-500", "0-500"):
        row = now.noise.get(band) if now.noise else None
        if row is None:
            continue
        cells = []
        for key, _ in keys:
            text = _number(row[key])
            if then is not None and then.noise and band in then.noise:
                delta = row[key] - then.noise[band][key]
                text += f" ({delta:+.1f} dB)" if math.isfinite(delta) else ""
            cells.append(f"<td data-band='{band}' data-key='{key}'>{text}</td>")
        rows.append(f"<tr><td>{band}</td>{''.join(cells)}</tr>")
    caption = "<caption style='text-align:left'>at the ear</caption>"
    return f"<table class='qc-noise-table'>{caption}{head}{''.join(rows)}</table>"
