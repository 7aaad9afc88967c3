"""The explorer served for real (``quartercar explore --no-browser``) and Debian's Chromium driven by Playwright."""

import os
import signal
import socket
import subprocess
import sys
import time
import urllib.request

import pytest


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def browser(chromium):
    """A headless Chromium page (skips, saying why, where no browser or Playwright can be had)."""
    pytest.importorskip("panel", reason="the explorer's extra is not installed: pip install 'quartercar[app]'")
    sync_api = pytest.importorskip("playwright.sync_api", reason="Playwright is not installed (pip install playwright)")
    path, arguments = chromium
    with sync_api.sync_playwright() as playwright:
        launched = playwright.chromium.launch(executable_path=path, headless=True, args=list(arguments))
        context = launched.new_context(permissions=["clipboard-read", "clipboard-write"])  # for "Copy command"
        page = context.new_page()
        errors: list[str] = []
        page.on("pageerror", lambda error: errors.append(str(error)))
        page.errors = errors
        yield page
        launched.close()


@pytest.fixture
def served(tmp_path):
    """``quartercar explore --no-browser`` in ``tmp_path`` on a free port: ``(port, server)``; stopped with Ctrl-C
    (SIGINT) afterwards, and what it printed kept in ``server.printed``."""
    port = free_port()
    server = subprocess.Popen(
        [sys.executable, "-m", "quartercar.cli", "explore", "--no-browser", "--port", str(port)],
        cwd=tmp_path,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
    )
    deadline = time.monotonic() + 120.0
    while True:
        try:
            urllib.request.urlopen(f"http://127.0.0.1:{port}/", timeout=2.0).read()
            break
        except OSError:
            if server.poll() is not None or time.monotonic() > deadline:
                server.kill()
                pytest.fail(f"the explorer did not serve: {server.stdout.read()}")
            time.sleep(0.3)
    yield port, server
    server.send_signal(signal.SIGINT)
    try:
        server.printed = server.communicate(timeout=30)[0]
    except subprocess.TimeoutExpired:
        server.kill()
        server.printed = server.communicate()[0]
