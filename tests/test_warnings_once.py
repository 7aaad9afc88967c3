"""Every command says each distinct warning once, formatted, whatever the number of cases or workers, with the
number of runs it concerns (issue 31); sweeps and sensitivity studies keep the notes in their records."""

import json

import pytest

from quartercar.cli import main

ROAD = "ISO 8608 defines the road spectrum"  # every default run at 20 m/s extrapolates 50-500 Hz

SWEEP = """
[base.model]
name = "lfm"
[base.controller]
kind = "lqr"
[axes]
"loop.control_rate_hz" = [500, 1000]
"model.parameters.sprung_mass" = [280.0, 300.0]
"""

COMMANDS = {
    "sensitivity local": ["sensitivity", "--model", "lfm", "--workers", "2"],
    "sensitivity sobol": ["sensitivity", "--model", "lfm", "--method", "sobol", "--samples", "8", "--workers", "2"],
    "sweep": ["sweep", "{sweep}", "--workers", "2"],
    "pareto": ["pareto", "--model", "lfm", "--hf-weights", "0,10", "--controllers", "lqr"],
    "control-rate": ["control-rate", "--model", "lfm", "--rates", "250,1000", "--delays", "0", "--workers", "2"],
    "study": ["study", "--quick", "--workers", "2"],
    "noise": ["noise", "--model", "lfm", "--controller", "passive,skyhook", "--ntf", "{ntf}", "--duration", "4"],
}


def _stderr_of(argv, tmp_path, capfd) -> list[str]:
    """The command's standard error (its workers' too), run on two workers where it has them."""
    from quartercar.acoustics import EXAMPLE_NTF

    tmp_path.mkdir(exist_ok=True)
    sweep = tmp_path / "sweep.toml"
    sweep.write_text(SWEEP)
    argv = [a.format(sweep=sweep, ntf=EXAMPLE_NTF) for a in argv]
    figures = [] if argv[0] == "sweep" else ["--figures", "none"]
    assert main([*argv, *figures, "--out", str(tmp_path / "out")]) == 0
    return capfd.readouterr().err.splitlines()


@pytest.mark.parametrize("name", list(COMMANDS))
def test_each_warning_is_said_once_however_many_runs(name, tmp_path, capfd):
    lines = _stderr_of(COMMANDS[name], tmp_path, capfd)
    assert not any("Warning:" in line or line.startswith("  ") for line in lines), lines[:5]  # no raw warnings
    said = [line for line in lines if ": warning: " in line]
    assert len(said) == len(set(said)), said
    (road,) = [line for line in said if ROAD in line]
    assert road.startswith(f"quartercar {name.split()[0]}: warning: ")
    if name.startswith("sensitivity") or name == "sweep":
        assert "runs)" in road  # the number of runs that gave it


def test_the_records_keep_the_notes(tmp_path, capfd):
    _stderr_of(COMMANDS["sensitivity sobol"], tmp_path, capfd)
    notes = json.loads((tmp_path / "out" / "sensitivity.json").read_text())["settings"]["warnings"]
    ((text, runs),) = [(text, runs) for text, runs in notes.items() if ROAD in text]
    assert runs >= 8 * 2 * 2  # at least every Saltelli row of the 8 base samples
    _stderr_of(COMMANDS["sweep"], tmp_path / "sweep", capfd)
    records = [json.loads(p.read_text()) for p in (tmp_path / "sweep" / "out" / "cases").glob("*.json")]
    assert len(records) == 4 and all(ROAD in r["warnings"] for r in records)
