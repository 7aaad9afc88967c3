"""A report document: sections of text, tables and figures, written once as a self-contained
``report.html`` (figures embedded as PNG data, no network needed, readable on a phone, printable)
and as ``report.md`` (figures linked as PNG files beside it). Every table is also a CSV file and
every figure a PNG and an SVG file."""

from __future__ import annotations

import base64
import html
from pathlib import Path

from .output import OutputDirectory

__all__ = ["Document", "markdown_table", "write_report"]

_CSS = """body{font-family:system-ui,-apple-system,sans-serif;max-width:64rem;margin:auto;padding:1rem;color:#222;
line-height:1.45}table{border-collapse:collapse;font-size:.85rem;margin:.5rem 0 1.5rem;display:block;overflow-x:auto}
th,td{border:1px solid #ccc;padding:.2rem .5rem;text-align:right;white-space:nowrap}th{background:#f3f3f3}
img{max-width:100%;height:auto}h2{border-bottom:1px solid #ddd;margin-top:2.2rem}figure{margin:1rem 0}
figcaption{font-size:.85rem;color:#555}nav a{margin-right:.8rem}td.text{text-align:left;white-space:normal}
@media print{figure,table{page-break-inside:avoid}nav{display:none}}"""


def _format(value, digits: int = 4) -> str:
    if isinstance(value, float):
        return f"{value:.{digits}g}"
    return "" if value is None else str(value)


def markdown_table(frame, digits: int = 4) -> str:
    """A pandas frame as a GitHub-flavoured Markdown table (index included)."""
    columns = [str(frame.index.name or "")] + [str(c) for c in frame.columns]
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    for index, row in frame.iterrows():
        cells = [_format(index if not isinstance(index, tuple) else " / ".join(map(str, index)))]
        cells += [_format(v, digits) for v in row.tolist()]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


class Document:
    """Collects sections; :meth:`write` produces ``report.html`` and ``report.md``."""

    def __init__(self, out: OutputDirectory, title: str, figures=("png",)):
        self.out = out
        self.title = title
        self.figures = tuple(dict.fromkeys(("png", *figures)))  # PNG always: the page embeds it
        self.sections: list[tuple[str, list[tuple[str, str]]]] = []  # (title, [(html, markdown)])
        self.figure_count = 0

    def section(self, title: str) -> None:
        self.sections.append((title, []))

    def _add(self, html_text: str, md_text: str) -> None:
        if not self.sections:
            self.section("")
        self.sections[-1][1].append((html_text, md_text))

    def paragraph(self, text: str) -> None:
        self._add(f"<p>{html.escape(text)}</p>", text)

    def bullets(self, items) -> None:
        """A bulleted list of sentences."""
        self._add(
            "<ul>" + "".join(f"<li>{html.escape(t)}</li>" for t in items) + "</ul>", "\n".join(f"- {t}" for t in items)
        )

    def heading(self, text: str) -> None:
        self._add(f"<h3>{html.escape(text)}</h3>", f"### {text}")

    def table(self, frame, csv_name: str | None = None, digits: int = 4) -> None:
        """A table (and its CSV file when ``csv_name`` is given)."""
        if csv_name:
            self.out.write_csv(csv_name, frame)
        note = f'<p class="small">CSV: <code>{html.escape(csv_name)}</code></p>' if csv_name else ""
        self._add(
            frame.to_html(float_format=lambda x: f"{x:.{digits}g}", border=0, na_rep="") + note,
            markdown_table(frame, digits) + (f"\n\nCSV: `{csv_name}`" if csv_name else ""),
        )

    def key_values(self, rows: dict) -> None:
        """A table of settings; a value that is a table itself reads as ``key: value; ...`` (not Python's repr)."""
        rows = {k: "; ".join(f"{a}: {b}" for a, b in v.items()) if isinstance(v, dict) else v for k, v in rows.items()}
        body = "".join(
            f"<tr><th>{html.escape(str(k))}</th><td class='text'>{html.escape(str(v))}</td></tr>"
            for k, v in rows.items()
        )
        md = "| setting | value |\n|---|---|\n" + "\n".join(
            f"| {k} | {str(v).replace('|', '/')} |" for k, v in rows.items()
        )
        self._add(f"<table>{body}</table>", md)

    def figure(self, figure, stem: str, caption: str) -> Path:
        """Save ``figure`` as PNG (and the other formats asked for) and place it with its caption."""
        paths = self.out.save_figure(stem, figure, self.figures)
        files = ", ".join(f"<code>{p.name}</code>" for p in paths.values())
        data = base64.b64encode(paths["png"].read_bytes()).decode("ascii")
        self.figure_count += 1
        self._add(
            f'<figure><img alt="{html.escape(caption)}" src="data:image/png;base64,{data}">'
            f"<figcaption>Figure {self.figure_count}: {html.escape(caption)} "
            f"({files})</figcaption></figure>",
            f"![{caption}]({paths['png'].name})\n\n*Figure {self.figure_count}: {caption}*",
        )
        return paths["png"]

    def write(self, intro: str = "") -> Path:
        """Write ``report.html``, ``report.md`` and an ``index.html`` that opens the report."""
        anchors = [(f"s{i}", title) for i, (title, _) in enumerate(self.sections) if title]
        nav = "<nav>" + "".join(f'<a href="#{a}">{html.escape(t)}</a>' for a, t in anchors) + "</nav>"
        body = "".join(
            (f'<h2 id="s{i}">{html.escape(title)}</h2>' if title else "") + "".join(h for h, _ in parts)
            for i, (title, parts) in enumerate(self.sections)
        )
        page = (
            f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>"
            f"<meta name='viewport' content='width=device-width, initial-scale=1'>"
            f"<title>{html.escape(self.title)}</title><style>{_CSS}</style></head><body>"
            f"<h1>{html.escape(self.title)}</h1><p>{html.escape(intro)}</p>{nav}{body}</body></html>"
        )
        report = self.out.file("report.html")
        report.write_text(page, encoding="utf-8")
        md = [f"# {self.title}", "", intro, ""]
        for title, parts in self.sections:
            if title:
                md += [f"## {title}", ""]
            for _, text in parts:
                md += [text, ""]
        self.out.file("report.md").write_text("\n".join(md), encoding="utf-8")
        self.out.file("index.html").write_text(
            "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><meta http-equiv='refresh' content='0; "
            "url=report.html'><title>report</title></head><body><a href='report.html'>report.html</a></body></html>",
            encoding="utf-8",
        )
        return report


def write_report(
    out, overwrite: bool | str, command: str, figures, title: str, summary: str, fill, data: dict, settings: dict
):
    """One study as its own report folder: ``fill(doc)`` adds its sections, then a Settings section, the
    JSON ``data`` (``{file name: object}``) and report.html/.md; the folder is swapped in at the end.
    Returns the report's path."""
    import matplotlib

    matplotlib.use("Agg")
    out_dir = OutputDirectory(out, overwrite=overwrite, command=command)
    doc = Document(out_dir, title, figures)
    fill(doc)
    doc.section("Settings")
    doc.key_values(settings)
    for name, value in data.items():
        out_dir.write_json(name, value)
    report = doc.write(summary)
    out_dir.finish()
    return out_dir.path / report.name
