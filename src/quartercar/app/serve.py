"""``quartercar explore``: the explorer served on this machine, and ``Case.explore()`` in a notebook.

It binds to 127.0.0.1 and accepts the page's websocket from ``http://127.0.0.1:PORT/`` and ``http://localhost:PORT/``
alike; ``--host 0.0.0.0`` serves the network and says so. A case file's own code (``kind = "python"``) runs only
with ``--allow-code``, as everywhere in quartercar. Nothing is written but what "Save case" is asked to write.
"""

from __future__ import annotations

import sys
import warnings
from pathlib import Path

from ..errors import InputError

__all__ = ["explore_panel", "serve", "origins"]


def _panel():
    try:
        import panel as pn
    except ImportError:
        raise InputError("the explorer needs its extra: pip install 'quartercar[app]'") from None
    return pn


def origins(host: str, port: int) -> list[str]:
    """The websocket origins the page is accepted from: both local names, and a named host's own."""
    allowed = [f"127.0.0.1:{port}", f"localhost:{port}"]
    if host not in ("127.0.0.1", "localhost", "0.0.0.0"):
        allowed.append(f"{host}:{port}")
    return ["*"] if host == "0.0.0.0" else allowed


def explore_panel(case, ntf=None, folder=None):
    """The explorer of ``case`` as a Panel object: ``case.explore()`` in a notebook shows it inline (``ntf``: a
    :class:`~quartercar.acoustics.NoiseTransfer` or its file)."""
    pn = _panel()
    pn.extension()
    from ..acoustics.ntf import load_ntf
    from .page import Explorer

    if ntf is not None and not hasattr(ntf, "gain2"):
        ntf = load_ntf(ntf)
    return Explorer(case, ntf, folder).panel()


def serve(case, ntf=None, *, port: int = 5006, host: str = "127.0.0.1", browser: bool = True, folder=None) -> None:
    """Serve the explorer of ``case`` until Ctrl-C (a new page per browser tab, each its own case).

    Raises
    ------
    InputError
        For a port in use or out of range.
    """
    pn = _panel()
    from .page import Explorer

    if not 0 < port < 65536:
        raise InputError(f"--port must be 1-65535, got {port}")
    if host == "0.0.0.0":  # said now, not when the server ends (as the command line's warnings are)
        print(
            "quartercar explore: warning: --host 0.0.0.0: anyone on the network who reaches this machine can use the "
            "explorer (and its 'Save case' writes files here)",
            file=sys.stderr,
            flush=True,
        )
    folder = Path(folder) if folder is not None else Path.cwd()
    if case.method() != "time":  # the first page then answers at once: the libraries loaded, the loop compiled
        from .answers import answer

        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # the page says them
            answer(case, ntf)

    def page():
        return Explorer(case, ntf, folder).panel()

    shown_host = "127.0.0.1" if host == "0.0.0.0" else host
    print(f"quartercar explore: http://{shown_host}:{port}/ (Ctrl-C stops)", file=sys.stderr, flush=True)
    try:
        pn.serve(
            {"/": page},
            port=port,
            address=host,
            websocket_origin=origins(host, port),
            show=browser,
            title="quartercar explore",
            threaded=False,
            verbose=False,
        )
    except OSError as exc:
        raise InputError(f"cannot serve on {host}:{port} ({exc.strerror or exc}): choose another --port") from None
