"""Speed of the explorer (issue: explore in the browser), in one run, measured in the browser:

* from a control's change to the updated band table and PSD, for the linear quarter car (HFM-RB, LQR at 1 kHz: the
  exact lifted loop): target under 150 ms. In the page, ``performance.now()`` before the damper's new value is
  committed and after the frame in which its 50-500 Hz cell shows the new value (the table and the PSD's data come
  in the same message from the server's one callback);
* against the same answer computed in Python alone (the page's overhead: websocket, Bokeh, layout), and against the
  obvious workflow it replaces: ``quartercar bands`` rerun in a new process after editing a value.

* beside the framework's own floor: a Panel page that computes nothing, the same round trip in the same browser.

Run: python benchmarks/bench_explore.py (needs quartercar[app], playwright and Debian's chromium);
``--screenshot docs/figures/explore.png`` makes the docs' picture instead.
"""

from __future__ import annotations

import shutil
import signal
import socket
import statistics
import subprocess
import sys
import time
import urllib.request
import warnings

from quartercar import Case
from quartercar.app.answers import answer
from quartercar.specs import LqrSpec

_CHANGE = """
async ([value, old]) => {
  const deep = (root, selector) => {
    const found = root.querySelector(selector);
    if (found) return found;
    for (const element of root.querySelectorAll('*')) {
      if (element.shadowRoot) { const inner = deep(element.shadowRoot, selector); if (inner) return inner; }
    }
    return null;
  };
  const host = deep(document, '.qc-model-parameters-suspension-damping');
  const box = host.shadowRoot.querySelector('input');
  const start = performance.now();
  box.value = value;
  box.dispatchEvent(new Event('change', {bubbles: true}));
  while (true) {
    await new Promise(requestAnimationFrame);
    const cell = deep(document, "td[data-metric='body_acc 50-500']");
    if (cell && cell.dataset.value !== old) return [performance.now() - start, cell.dataset.value];
  }
}
"""


#: The framework's own floor: a Panel page whose one text box rewrites one table cell, nothing computed.
_MINIMAL = """
import sys, panel as pn
def page():
    box = pn.widgets.TextInput(label="damper", value="1500", css_classes=["qc-model-parameters-suspension-damping"])
    cell = lambda v: f"<table><tr><td data-metric='body_acc 50-500' data-value='{v}'>{v}</td></tr></table>"
    out = pn.pane.HTML(cell("1500"))
    box.param.watch(lambda event: setattr(out, "object", cell(event.new)), "value")
    return pn.Column(box, out)
pn.serve({"/": page}, port=int(sys.argv[1]), address="127.0.0.1", show=False, threaded=False)
"""


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _served(command: list[str]) -> tuple[subprocess.Popen, int]:
    port = _free_port()
    server = subprocess.Popen([*command, str(port)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    for _ in range(400):
        try:
            urllib.request.urlopen(f"http://127.0.0.1:{port}/", timeout=2.0).read()
            return server, port
        except OSError:
            time.sleep(0.3)
    raise SystemExit(f"{command} did not serve")


def _round_trips(playwright, port: int, values: list[str]) -> list[float]:
    """Each value typed into the damper's box: the milliseconds until the 50-500 Hz cell shows its answer."""
    chromium = playwright.chromium.launch(
        executable_path=shutil.which("chromium"),
        headless=True,
        args=["--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-sync"],
    )
    page = chromium.new_page()
    page.goto(f"http://127.0.0.1:{port}/")
    cell = page.locator("td[data-metric='body_acc 50-500']")
    cell.wait_for(timeout=30_000)
    old, out = cell.get_attribute("data-value"), []
    for value in values:
        elapsed, old = page.evaluate(_CHANGE, [value, old])
        out.append(elapsed)
    chromium.close()
    return out


def screenshot(path: str) -> None:
    """The docs' picture: the LQR corner with the packaged NTF, a pinned reference and a softer bushing."""
    from playwright.sync_api import sync_playwright

    from quartercar.acoustics.ntf import EXAMPLE_NTF

    case_file = "/tmp/quartercar-bench-explore.toml"
    Case("hfm-rb", controller=LqrSpec()).to_toml(case_file, overwrite=True)
    command = [sys.executable, "-m", "quartercar.cli", "explore", "--no-browser", "--case", case_file]
    server, port = _served([*command, "--ntf", str(EXAMPLE_NTF), "--port"])
    try:
        with sync_playwright() as playwright:
            chromium = playwright.chromium.launch(
                executable_path=shutil.which("chromium"), headless=True, args=["--no-sandbox"]
            )
            page = chromium.new_page(viewport={"width": 1400, "height": 1000})
            page.goto(f"http://127.0.0.1:{port}/")
            page.locator("td[data-metric='body_acc 50-500']").wait_for(timeout=30_000)
            page.locator("td[data-band='0-500']").first.wait_for(timeout=30_000)
            page.locator(".qc-pin button").click()
            box = page.locator(".qc-model-parameters-bushing-stiffness input")
            box.fill("375 N/mm")
            box.press("Enter")
            page.get_by_text("reference (A-HFM-RB)").wait_for(timeout=30_000)
            time.sleep(3.0)  # the ear's table follows the band table
            page.screenshot(path=path, full_page=True)
            chromium.close()
    finally:
        server.send_signal(signal.SIGINT)
        server.wait(timeout=30)
    print(f"wrote {path}")


def main() -> None:
    from playwright.sync_api import sync_playwright

    if len(sys.argv) == 3 and sys.argv[1] == "--screenshot":
        screenshot(sys.argv[2])
        return

    case_file = "/tmp/quartercar-bench-explore.toml"
    base = Case("hfm-rb", controller=LqrSpec())
    base.to_toml(case_file, overwrite=True)
    values = [f"{1500 + 10 * k} N s/m" for k in range(1, 21)]
    explore = [sys.executable, "-m", "quartercar.cli", "explore", "--no-browser", "--case", case_file, "--port"]
    timings = {}
    with sync_playwright() as playwright:
        for name, command in (("page", explore), ("floor", [sys.executable, "-c", _MINIMAL])):
            server, port = _served(command)
            try:
                timings[name] = _round_trips(playwright, port, values)
            finally:
                server.send_signal(signal.SIGINT)
                server.wait(timeout=30)

    compute_ms = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for k in range(len(values)):
            case = base.with_value("model.parameters.suspension_damping", 1500.0 + 10 * (k + 1), keep_identities=True)
            started = time.perf_counter()
            answer(case)
            compute_ms.append(1e3 * (time.perf_counter() - started))
    rerun_ms = []
    for _ in range(3):
        started = time.perf_counter()
        subprocess.run(
            [sys.executable, "-m", "quartercar.cli", "bands", "--model", "hfm-rb", "--controller", "lqr"],
            capture_output=True,
            check=True,
        )
        rerun_ms.append(1e3 * (time.perf_counter() - started))

    page, floor = statistics.median(timings["page"]), statistics.median(timings["floor"])
    compute, rerun = statistics.median(compute_ms), statistics.median(rerun_ms)
    print(
        f"control change -> updated table and PSD in the browser: median {page:.0f} ms, max "
        f"{max(timings['page']):.0f} ms over {len(values)} changes (target < 150 ms)"
    )
    print(f"  the exact answer in Python alone: median {compute:.0f} ms")
    print(f"  a Panel page that computes nothing, the same round trip: median {floor:.0f} ms")
    print(f"  page / (floor + answer) = x{page / (floor + compute):.2f}")
    print(f"edit and rerun `quartercar bands` in a new process: median {rerun:.0f} ms (x{rerun / page:.1f} the page)")


if __name__ == "__main__":
    main()
