"""Stopping a run (issue 31): Ctrl-C (SIGINT) or SIGTERM to a running command, serial or on a process pool, ends
it with one line, exit code 130 or 143, no traceback, no process of ours left behind and ``--out`` as it was (or
the cases a sweep kept, for --resume). The waits are bounded generously so that a test cannot hang; the 2 s the
issue promises are measured in ``benchmarks/bench_stop.py``."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

# 16 cases long enough (2 minutes of simulation each) that no command ends on its own before it is stopped: at 30 s
# the whole dask sweep took 6 s, as long as its start and the wait into the cases, and once ended first (exit 0)
SWEEP = """
[base.model]
name = "hfm-rb"
[base.controller]
kind = "lqr"
[base.run]
duration_s = 120
[axes]
"loop.control_rate_hz" = [200, 250, 500, 1000]
"model.parameters.sprung_mass" = [280.0, 290.0, 300.0, 310.0]
"""

COMMANDS = {
    "sobol": ["sensitivity", "--model", "hfm-rb", "--method", "sobol", "--samples", "1024", "--workers", "2"],
    "sweep": ["sweep", "{sweep}", "--workers", "2"],
    "dask": ["sweep", "{sweep}", "--workers", "2", "--executor", "dask"],
    "study": ["study", "--workers", "2"],
    "serial": ["sensitivity", "--model", "hfm-fr", "--workers", "1"],
}


def _session(sid: int) -> list[int]:
    """The processes of the session ``sid`` (the command's, started as a session leader)."""
    found = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[3]) == sid and fields[0] != "Z":
                found.append(int(entry.name))
    return found


def _catches_sigterm(pid: int) -> bool:
    """Whether the process has its own SIGTERM handler yet (``SigCgt`` of ``/proc/<pid>/status``): the command's
    handlers are installed once its imports are done. Before that a signal would meet the interpreter's defaults
    (or, under a shell that ignores SIGINT in background jobs, nothing at all)."""
    try:
        status = Path(f"/proc/{pid}/status").read_text()
    except OSError:
        return False
    caught = int(next(line.split()[1] for line in status.splitlines() if line.startswith("SigCgt:")), 16)
    return bool(caught >> (signal.SIGTERM - 1) & 1)


def start(name, tmp_path, workers=None):
    """Start a command in its own session; return it once its ``workers`` (default: 2, none when serial) run."""
    sweep = tmp_path / "sweep.toml"
    sweep.write_text(SWEEP)
    argv = [a.format(sweep=sweep) for a in COMMANDS[name]]
    out = tmp_path / "out"
    figures = [] if COMMANDS[name][0] == "sweep" else ["--figures", "none"]
    process = subprocess.Popen(
        [sys.executable, "-m", "quartercar.cli", *argv, *figures, "--out", str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    deadline = time.monotonic() + 120
    workers = (0 if name == "serial" else 2) if workers is None else workers
    while len(_session(process.pid)) < 1 + workers + (1 if workers else 0) or not _catches_sigterm(process.pid):
        assert process.poll() is None, process.communicate()  # + the resource tracker; the handlers installed
        assert time.monotonic() < deadline, "the command's workers did not start"
        time.sleep(0.1)
    time.sleep(3.0 if COMMANDS[name][0] == "sweep" else 1.0)  # into the cases
    return process, out


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads the process table from /proc")
@pytest.mark.parametrize(
    "name, signum",
    [
        ("sobol", signal.SIGINT),
        ("sobol", signal.SIGTERM),
        ("sweep", signal.SIGINT),
        ("study", signal.SIGTERM),
        ("serial", signal.SIGINT),
        ("dask", signal.SIGINT),
    ],
)
def test_a_signal_stops_the_command_and_everything_it_started(name, signum, tmp_path):
    process, out = start(name, tmp_path)
    assert process.poll() is None, "the command ended before it was stopped: give it more work"
    os.kill(process.pid, signum)  # the parent alone, as `kill` does (a terminal's Ctrl-C reaches the group)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 128 + signum
    assert "Traceback" not in err, err
    lines = [line for line in err.splitlines() if "stopped" in line]
    assert len(lines) == 1, err
    deadline = time.monotonic() + 30
    while _session(process.pid) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert _session(process.pid) == []  # no worker, no resource tracker left behind
    assert not list(tmp_path.glob(".out.*.partial"))  # nothing staged left beside --out
    if COMMANDS[name][0] == "sweep":
        kept = len(list((out / "cases").glob("*.json")))
        assert lines[0].endswith(f"stopped; {kept} of 16 cases kept in {out} for --resume")
    else:
        assert lines[0].endswith(f"stopped; nothing written to {out}") and not out.exists()


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads the process table from /proc")
def test_a_stop_on_a_remote_cluster_cancels_its_cases_and_leaves_the_cluster_running(tmp_path):
    from dask.distributed import Client, LocalCluster

    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, host="127.0.0.1") as cluster:
        with Client(cluster) as client:
            COMMANDS["remote"] = ["sweep", "{sweep}", "--executor", "dask", "--scheduler", cluster.scheduler_address]
            try:
                process, out = start("remote", tmp_path, workers=0)
            finally:
                del COMMANDS["remote"]
            os.kill(process.pid, signal.SIGINT)
            _, err = process.communicate(timeout=60)
            assert process.returncode == 130 and "Traceback" not in err, err
            assert "stopped; " in err and "for --resume" in err
            deadline = time.monotonic() + 30
            while client.run_on_scheduler(lambda dask_scheduler: len(dask_scheduler.tasks)) and (
                time.monotonic() < deadline
            ):
                time.sleep(0.2)
            assert client.run_on_scheduler(lambda dask_scheduler: len(dask_scheduler.tasks)) == 0  # cancelled
            assert len(client.scheduler_info()["workers"]) == 1  # the cluster goes on
