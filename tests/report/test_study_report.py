"""The study report: every section and figure, numbers equal to the JSON, and a real browser renders it."""

import json
import re
import shutil
import subprocess

import pandas as pd
import pytest

from quartercar.cli import main

SECTIONS = [
    "Complex modal analysis",
    "Frequency response",
    "LQR gains",
    "Passive comparison",
    "Active (LQR) comparison",
    "LQR vs MPC vs passive on HFM-RB with actuator lag",
    "Control-rate study",
    "Settings and provenance",
]


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("study")
    assert main(["study", "--quick", "--out", str(out), "--overwrite", "--workers", "2"]) == 0
    return out


def test_every_section_and_figure(report):
    page = (report / "report.html").read_text()
    markdown = (report / "report.md").read_text()
    for title in SECTIONS:
        assert f">{title}</h2>" in page, title
        assert f"## {title}" in markdown, title
    figures = re.findall(r"<code>([\w\-]+\.png)</code>", page)
    assert len(figures) == page.count("data:image/png;base64,") >= 12
    for png in figures:
        assert (report / png).stat().st_size > 5_000
        assert (report / png.replace(".png", ".svg")).is_file()
        assert f"]({png})" in markdown
    for stem in ("bode_passive", "psd_active", "force_history", "control_rate_metrics"):
        assert f"{stem}.png" in figures


def test_numbers_equal_the_json(report):
    data = json.loads((report / "study.json").read_text())
    table = pd.read_csv(report / "bands_passive_analytic.csv", index_col=0)
    for variant, values in data["bands_passive_analytic"]["values"].items():
        for indicator, value in values.items():
            assert table.loc[indicator, variant] == pytest.approx(value, rel=1e-9)
    timed = pd.read_csv(report / "bands_active_time.csv", index_col=0)
    for variant, values in data["bands_active_time"]["values"].items():
        for indicator, value in values.items():
            assert timed.loc[indicator, variant] == pytest.approx(value, rel=1e-9)
    page = (report / "report.html").read_text()
    value = data["bands_active_time"]["values"]["A-HFM-RB-AD1"]["body_acc 50-500"]
    assert f"{value:.4g}" in page  # the HTML shows the JSON's number (4 significant digits)
    rates = pd.read_csv(report / "control_rate_metrics.csv")
    assert len(rates) == len(data["control_rate"]["cases"])
    assert data["settings"]["seed"] == 1 and "numpy" in data["environment"]


def _chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        if shutil.which(name):
            return shutil.which(name)
    return None


@pytest.mark.skipif(_chromium() is None, reason="no Chromium on this machine (.ci/run installs Debian's chromium)")
def test_report_renders_in_a_headless_browser(report, tmp_path):
    probe = """<script>
window.__errors = [];
window.addEventListener('error', e => window.__errors.push(String(e.message || (e.target && e.target.src) || e)), true);
const original = console.error; console.error = (...a) => { window.__errors.push(a.join(' ')); original(...a); };
window.addEventListener('load', () => {
  const images = [...document.images];
  const broken = images.filter(i => !(i.complete && i.naturalWidth > 0 && i.naturalHeight > 0)).length;
  document.documentElement.setAttribute('data-check', JSON.stringify({images: images.length, broken,
                                                                      errors: window.__errors}));
});
</script>"""
    page = (report / "report.html").read_text().replace("<head>", "<head>" + probe, 1)
    checked = tmp_path / "checked.html"
    checked.write_text(page)
    result = subprocess.run(
        [
            _chromium(),
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            f"--user-data-dir={tmp_path / 'profile'}",
            "--virtual-time-budget=15000",
            "--dump-dom",
            checked.as_uri(),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    match = re.search(r"data-check=\"([^\"]+)\"", result.stdout)
    assert match, result.stderr[-2000:]
    check = json.loads(match.group(1).replace("&quot;", '"'))
    assert check["images"] >= 12 and check["broken"] == 0 and check["errors"] == []
    assert "Uncaught" not in result.stderr
