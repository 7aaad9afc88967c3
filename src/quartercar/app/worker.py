"""A nonlinear loop's answer, simulated in a child process that a newer change can stop.

The exact methods answer a linear loop in tens of milliseconds, in the page's own thread. A semi-active or bounded
loop needs a simulation of seconds; it runs in a fresh process (``spawn``: nothing of the server's threads is
copied), so that a change that supersedes it terminates it rather than waiting for it, and the page stays live
meanwhile. The child ignores Ctrl-C: the terminal's interrupt ends the server, which ends its children.
"""

from __future__ import annotations

import multiprocessing
import signal
import threading
from collections.abc import Callable
from typing import Any

__all__ = ["SimulationWorker"]


def _answer_in_child(case, ntf, connection) -> None:
    """The child's work: the answer, or the message of what stopped it (never a traceback)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    from ..errors import InputError
    from .answers import answer

    try:
        connection.send(answer(case, ntf))
    except InputError as exc:
        connection.send(str(exc))
    except Exception as exc:  # reported on the page; the server goes on
        connection.send(f"the simulation failed: {type(exc).__name__}: {exc}")
    finally:
        connection.close()


class SimulationWorker:
    """Runs :func:`~quartercar.app.answers.answer` for one case at a time in a child process.

    ``submit(case, ntf, done)`` stops the run it supersedes; ``done(answer_or_message)`` is called from a
    background thread when the newest run ends (an :class:`~quartercar.app.answers.Answer`, or the text of the
    error it met).
    """

    def __init__(self) -> None:
        self._context = multiprocessing.get_context("spawn")
        self._lock = threading.Lock()
        self._generation = 0
        self._process: Any = None

    @property
    def busy(self) -> bool:
        return self._process is not None and self._process.is_alive()

    def submit(self, case, ntf, done: Callable) -> None:
        with self._lock:
            self._generation += 1
            generation = self._generation
            self._stop()
            receiver, sender = self._context.Pipe(duplex=False)
            process = self._context.Process(target=_answer_in_child, args=(case, ntf, sender), daemon=True)
            process.start()
            sender.close()
            self._process = process
        threading.Thread(target=self._wait, args=(generation, process, receiver, done), daemon=True).start()

    def cancel(self) -> None:
        """Stop the current run (its answer is never delivered)."""
        with self._lock:
            self._generation += 1
            self._stop()

    def _stop(self) -> None:
        if self._process is not None and self._process.is_alive():
            self._process.terminate()
        self._process = None

    def _wait(self, generation: int, process, receiver, done: Callable) -> None:
        try:
            message = receiver.recv()
        except (EOFError, OSError):  # terminated: superseded or cancelled
            return
        finally:
            receiver.close()
            process.join(timeout=5.0)
        with self._lock:
            if generation != self._generation:
                return
            self._process = None
        done(message)
