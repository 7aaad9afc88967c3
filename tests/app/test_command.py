"""``quartercar explore`` as a command: where it binds and whom it accepts, what it says of the network, and the
errors it gives before serving (a port in use, a case file's code without --allow-code)."""

import contextlib
import io
import socket
import subprocess
import sys

import pytest

pn = pytest.importorskip("panel", reason="the explorer's extra: pip install 'quartercar[app]'")

from quartercar.cli import main  # noqa: E402


@pytest.fixture
def served(monkeypatch):
    """``panel.serve`` replaced by a recorder: what the command would serve, without serving."""
    calls = []
    monkeypatch.setattr(pn, "serve", lambda *args, **kwargs: calls.append(kwargs))
    return calls


def _run(argv) -> tuple[int, str]:
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = main(argv)
    return code, err.getvalue()


def test_it_binds_to_this_machine_and_accepts_both_local_names(served):
    code, said = _run(["explore", "--no-browser", "--port", "5123"])
    assert code == 0 and "http://127.0.0.1:5123/" in said and "warning" not in said
    (call,) = served
    assert call["address"] == "127.0.0.1" and call["port"] == 5123 and call["show"] is False
    assert call["websocket_origin"] == ["127.0.0.1:5123", "localhost:5123"]


def test_serving_the_network_says_so(served):
    code, said = _run(["explore", "--no-browser", "--host", "0.0.0.0"])
    assert code == 0 and "warning: --host 0.0.0.0: anyone on the network" in said
    assert served[0]["address"] == "0.0.0.0"


def test_a_port_in_use_is_a_clear_error():
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        done = subprocess.run(
            [sys.executable, "-m", "quartercar.cli", "explore", "--no-browser", "--port", str(port)],
            capture_output=True,
            text=True,
            timeout=120,
        )
    assert done.returncode == 2, done.stderr
    assert f"cannot serve on 127.0.0.1:{port}" in done.stderr and "choose another --port" in done.stderr
    assert "Traceback" not in done.stderr


def test_a_case_file_s_code_runs_only_with_allow_code(tmp_path, served):
    case = tmp_path / "coded.toml"
    case.write_text('[model]\nname = "hfm-rb"\n\n[controller]\nkind = "python"\npath = "mine.py:make"\n')
    (tmp_path / "mine.py").write_text("raise SystemExit('this code must not run')\n")
    code, said = _run(["explore", "--no-browser", "--case", str(case)])
    assert code == 2 and "--allow-code" in said and served == []


def test_without_its_extra_the_command_says_how_to_install_it(monkeypatch):
    """No Panel (``quartercar`` installed without ``[app]``): one line naming the extra, no traceback."""
    monkeypatch.setitem(sys.modules, "panel", None)  # import panel then raises ImportError
    code, said = _run(["explore", "--no-browser"])
    assert code == 2 and "pip install 'quartercar[app]'" in said and "Traceback" not in said
