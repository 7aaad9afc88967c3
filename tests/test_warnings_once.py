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


def test_warnings_that_differ_only_in_their_numbers_are_said_as_one():
    import warnings

    from quartercar.cli import said_once
    from quartercar.metrics.validity import LinearTireWarning

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        for rms in (1.84, 2.06, 1.84):
            warnings.warn(
                f"SKYHOOK-HFM-RB: the dynamic tire load's RMS {rms} kN exceeds 1.63 kN", LinearTireWarning, stacklevel=2
            )
        warnings.warn("another note", LinearTireWarning, stacklevel=2)
    assert said_once(caught) == [
        "SKYHOOK-HFM-RB: the dynamic tire load's RMS 1.84 kN exceeds 1.63 kN (in 3 runs; 1 more alike with other "
        "numbers)",
        "another note",
    ]


def test_a_study_of_the_users_car_is_about_it(tmp_path, capfd):
    """Issue 32: --parameters makes every section the user's car's (titled with its name), the reproduction of the
    published claims stays on the source's car and says so; each warning is said once however many runs."""
    from pathlib import Path

    car = Path(__file__).parents[1] / "examples" / "suv_corner.toml"
    argv = ["study", "--quick", "--workers", "2", "--figures", "none", "--parameters", str(car)]
    assert main([*argv, "--out", str(tmp_path / "s")]) == 0
    page = (tmp_path / "s" / "report.md").read_text()
    assert page.startswith("# Full-band quarter-vehicle study: suv-corner")
    assert "(parameters 'suv-corner'): the claims are about the published vehicle and settings" in page
    data = json.loads((tmp_path / "s" / "study.json").read_text())
    assert data["parameters"]["name"] == "suv-corner" and data["control_rate"]["parameters"] == "suv-corner"
    said = [line for line in capfd.readouterr().err.splitlines() if ": warning: " in line]
    assert len(said) == len({line.split(" kN")[0] for line in said})  # no repeat of a note with other numbers
