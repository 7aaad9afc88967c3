"""The explorer in a real browser: its first view, a moved damper's 50-500 Hz value against the library's, a bad
value's message beside its control, a saved case reloaded and its command line copied; under both local names.
Waits are generous bounds (the speed is benchmarks/bench_explore.py's)."""

import contextlib
import io
import time

import pytest

from quartercar import Case
from quartercar.cli import main

CELL = "td[data-metric='body_acc 50-500']"


def _value_after(page, old: str, timeout_s: float = 30.0) -> float:
    """The 50-500 Hz cell's exact value once it differs from ``old``."""
    cell = page.locator(CELL)
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        value = cell.get_attribute("data-value")
        if value != old:
            return float(value)
        time.sleep(0.05)
    pytest.fail(f"the 50-500 Hz cell kept {old} for {timeout_s} s")


def _cli_error(argv) -> str:
    """What the command line says of a bad flag, after its ``argument --flag:`` prefix."""
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        assert main(argv) == 2
    return err.getvalue().strip().splitlines()[-1].split(": ", 3)[-1]


def _type(page, key_class: str, text: str) -> None:
    box = page.locator(f".{key_class} input")
    box.fill(text)
    box.press("Enter")


def test_the_explorer_answers_in_the_browser_as_the_library_does(browser, served, tmp_path):
    port, server = served
    page = browser
    page.goto(f"http://localhost:{port}/")
    page.locator(CELL).wait_for(timeout=10_000)  # the first view, without user action
    start = page.locator(CELL).get_attribute("data-value")
    assert float(start) == Case("hfm-rb").bands().value("50-500", "body_acc")

    _type(page, "qc-model-parameters-suspension-damping", "1.8 Ns/mm")
    moved = Case("hfm-rb").with_value("model.parameters.suspension_damping", 1800.0, keep_identities=True)
    assert _value_after(page, start) == moved.bands().value("50-500", "body_acc")

    _type(page, "qc-road-speed-mps", "5 kg")
    message = page.locator(".qc-road-speed-mps-message .qc-said")
    message.wait_for(timeout=10_000)
    assert _cli_error(["bands", "--model", "hfm-rb", "--speed", "5 kg"]) in message.inner_text()
    assert page.locator(".qc-road-speed-mps input").input_value() == "5 kg"  # what was typed stays
    assert float(page.locator(CELL).get_attribute("data-value")) == moved.bands().value("50-500", "body_acc")

    _type(page, "qc-save-name", "found.toml")
    page.locator(".qc-save button").click()
    saved = tmp_path / "found.toml"
    deadline = time.monotonic() + 30.0
    while not (saved.is_file() and (tmp_path / "found-vehicle.toml").is_file()) and time.monotonic() < deadline:
        time.sleep(0.1)
    reloaded = Case.from_toml(saved)
    assert reloaded.bands().value("50-500", "body_acc") == moved.bands().value("50-500", "body_acc")
    command = page.locator(".qc-command textarea")
    deadline = time.monotonic() + 30.0
    while "found-vehicle.toml" not in command.input_value() and time.monotonic() < deadline:
        time.sleep(0.1)
    assert f"--parameters {tmp_path / 'found-vehicle.toml'}" in command.input_value()
    page.locator(".qc-copy button").click()
    assert page.evaluate("navigator.clipboard.readText()") == command.input_value()

    page.goto(f"http://127.0.0.1:{port}/")  # the other local name: a fresh page of the starting case
    page.locator(CELL).wait_for(timeout=10_000)
    assert page.locator(CELL).get_attribute("data-value") == start
    assert page.errors == []
    server.send_signal(2)
    printed = server.communicate(timeout=30)[0]
    assert "Traceback" not in printed and "http://127.0.0.1" in printed, printed
    assert sorted(p.name for p in tmp_path.iterdir()) == ["found-vehicle.toml", "found.toml"]  # nothing unasked
