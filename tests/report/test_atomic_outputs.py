"""Output folders are swapped into place at the end: a command killed half-way leaves --out as it was."""

import hashlib
import os
import signal
import subprocess
import sys
import time

from quartercar.report.output import MANIFEST, OutputDirectory


def _digest(folder):
    return {p.name: hashlib.sha1(p.read_bytes()).hexdigest() for p in sorted(folder.iterdir()) if p.is_file()}


def test_a_killed_study_leaves_the_previous_folder_untouched(tmp_path):
    out = tmp_path / "study"
    command = [sys.executable, "-m", "quartercar.cli", "study", "--quick", "--workers", "1", "--out", str(out)]
    subprocess.run(command, check=True, capture_output=True)
    before = _digest(out)
    process = subprocess.Popen([*command, "--seed", "7"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    while not list(tmp_path.glob(".study.*.partial")) and time.monotonic() < deadline:  # writing has begun
        time.sleep(0.02)
    os.kill(process.pid, signal.SIGKILL)
    process.wait()
    assert list(tmp_path.glob(".study.*.partial")), "the run ended before it started writing"
    assert _digest(out) == before


def test_finish_swaps_and_keeps_foreign_files(tmp_path):
    target = tmp_path / "out"
    first = OutputDirectory(target)
    first.file("a.txt").write_text("1")
    assert not target.exists()  # nothing in place before finish
    first.finish()
    second = OutputDirectory(target)
    second.file("b.txt").write_text("2")
    second.finish()
    assert sorted(p.name for p in target.iterdir()) == sorted(["b.txt", MANIFEST])  # a quartercar folder: replaced
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("keep")
    third = OutputDirectory(mine, overwrite=True)
    third.file("c.txt").write_text("3")
    third.finish()
    assert (mine / "notes.txt").read_text() == "keep" and (mine / "c.txt").read_text() == "3"
    assert not list(tmp_path.glob(".*.partial"))
