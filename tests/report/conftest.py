"""The report tests' headless browser: a page opened in Debian's Chromium, its images and errors read back."""

import json
import re
import subprocess

import pytest

PROBE = """<script>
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


@pytest.fixture
def rendered(tmp_path, chromium):
    """``rendered(page) -> {"images", "broken", "errors"}`` as the browser saw the page (skips without Chromium)."""
    path, arguments = chromium

    def render(page):
        checked = tmp_path / "checked.html"
        checked.write_text(page.read_text().replace("<head>", "<head>" + PROBE, 1))
        result = subprocess.run(
            [
                path,
                "--headless",
                *arguments,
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
        assert "Uncaught" not in result.stderr
        return json.loads(match.group(1).replace("&quot;", '"'))

    return render
