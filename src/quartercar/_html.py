"""Notebook tables: the ``_repr_html_`` of quartercar's results, as pandas objects show themselves in Jupyter.

Each object gives a pandas frame (or rows of ``name -> value``) and a caption; pandas is imported only when a
notebook asks for the HTML.
"""

from __future__ import annotations

import html

__all__ = ["frame_html", "rows_html", "case_html"]


def frame_html(frame, caption: str = "", digits: int = 4) -> str:
    """A frame as an HTML table with a caption (numbers to ``digits`` significant digits)."""
    table = frame.to_html(float_format=lambda x: f"{x:.{digits}g}", border=0, na_rep="")
    head = f"<p><b>{html.escape(caption)}</b></p>" if caption else ""
    return f"<div class='quartercar'>{head}{table}</div>"


def rows_html(rows: dict, caption: str = "", header: tuple[str, str] = ("", "value")) -> str:
    """``name -> value`` rows as a two-column HTML table."""
    import pandas as pd

    frame = pd.DataFrame({header[1]: [str(v) for v in rows.values()]}, index=pd.Index(list(rows), name=header[0]))
    return frame_html(frame, caption)


def case_html(case) -> str:
    """A :class:`~quartercar.Case` as a notebook table: model and parameters, then each table's settings that differ
    from the defaults (the controller's kind always)."""
    rows = {"model": case.model, "parameters": case.parameters.name}
    defaults = type(case)().to_dict()
    for table, values in case.to_dict().items():
        if table == "model":
            continue
        default = defaults[table] if table != "controller" else {}
        changed = {k: v for k, v in values.items() if default.get(k) != v or k == "kind"}
        rows[table] = ", ".join(f"{k} = {v}" for k, v in changed.items()) or "defaults"
    return rows_html(rows, f"Case {case.label}", ("table", "settings"))
