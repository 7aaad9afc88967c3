"""Nothing a user puts in a results folder is ever deleted: a rerun replaces only what quartercar wrote there."""

import json
from pathlib import Path

import pytest

from quartercar.cli import main
from quartercar.report.output import MANIFEST, OutputDirectory

ROOT = Path(__file__).resolve().parents[2]
MEASURED = ROOT / "examples" / "data" / "synthetic_measurement.csv"

#: Every command that writes a report folder, with settings that keep it short.
COMMANDS = {
    "simulate": ["simulate", "{case}", "--figures", "none"],
    "study": ["study", "--quick", "--analytic-only", "--figures", "none", "--workers", "1"],
    "control-rate": [
        "control-rate",
        *("--rates", "1000", "--delays", "0", "--actuator", "ideal", "--figures", "none"),
        *("--workers", "1"),
    ],
    "validate": [
        "validate",
        *("--measured", str(MEASURED), "--wheel-column", "wheel_g", "--body-column", "body_g", "--speed", "30km/h"),
        *("--time-column", "time_s", "--figures", "none"),
    ],
    "sensitivity": ["sensitivity", "--model", "lfm", "--parameters-varied", "sprung_mass", "--figures", "none"],
    "pareto": [
        "pareto",
        *("--controllers", "lqr", "--hf-weights", "0", "--duration", "3", "--figures", "none"),
    ],
    "semiactive-study": [
        "semiactive-study",
        *("--laws", "skyhook", "--commands", "on-off", "--valve-ms", "0", "--duration", "3", "--figures", "none"),
    ],
}


def _user_files(out: Path) -> None:
    (out / "my_notes.md").write_text("mine")
    (out / "my_plots").mkdir()
    (out / "my_plots" / "a.png").write_bytes(b"\x89PNG mine")


def _kept(out: Path) -> bool:
    return (out / "my_notes.md").read_text() == "mine" and (out / "my_plots" / "a.png").read_bytes() == b"\x89PNG mine"


@pytest.mark.parametrize("command", COMMANDS)
def test_a_rerun_keeps_the_users_file_and_folder(tmp_path, command):
    case = tmp_path / "case.toml"
    case.write_text('[model]\nname = "lfm"\n[run]\nduration_s = 3.0\ntransient_s = 1.0\n')
    out = tmp_path / "out"
    argv = [a.format(case=case) for a in COMMANDS[command]] + ["--out", str(out)]
    assert main(argv) == 0
    first = json.loads((out / MANIFEST).read_text())["files"]
    _user_files(out)
    assert main(argv) == 0
    assert _kept(out)
    assert json.loads((out / MANIFEST).read_text())["files"] == first  # quartercar's files rewritten, listed once
    assert "my_notes.md" not in first and not list(tmp_path.glob(".out.*"))  # no staging left behind


@pytest.fixture(scope="module")
def reproduction():
    """The reproduction of short records without its sensitivity (the writer is what these tests are about)."""
    from quartercar.studies.reproduction import reproduce

    return reproduce(sensitivity=False, duration_s=5.0)


def test_a_rerun_of_reproduce_keeps_the_users_file_and_folder(tmp_path, monkeypatch, reproduction):
    import quartercar.studies.reproduction as module

    monkeypatch.setattr(module, "reproduce", lambda *args, **kwargs: reproduction)
    out = tmp_path / "out"
    argv = ["reproduce", "--figures", "none", "--workers", "1", "--out", str(out)]
    assert main(argv) == 0
    _user_files(out)
    assert main(argv) == 0 and _kept(out) and (out / "reproduction.json").is_file()


def test_a_resumed_sweep_keeps_the_users_file_and_folder(tmp_path):
    sweep = tmp_path / "sweep.toml"
    sweep.write_text(
        '[base.model]\nname = "lfm"\n[base.run]\nduration_s = 3.0\ntransient_s = 1.0\n'
        '[axes]\n"loop.control_rate_hz" = [500, 1000]\n'
    )
    out = tmp_path / "out"
    assert main(["sweep", str(sweep), "--workers", "1", "--out", str(out)]) == 0
    _user_files(out)
    assert main(["sweep", str(sweep), "--workers", "1", "--resume", "--out", str(out)]) == 0
    assert _kept(out) and (out / "results.csv").is_file()


def test_files_quartercar_no_longer_writes_are_removed_and_the_users_stay(tmp_path):
    out = tmp_path / "out"
    first = OutputDirectory(out)
    first.file("a.csv").write_text("1")
    first.file("b.csv").write_text("1")
    first.finish()
    _user_files(out)
    second = OutputDirectory(out)
    second.file("b.csv").write_text("2")
    second.finish()
    assert not (out / "a.csv").exists() and (out / "b.csv").read_text() == "2" and _kept(out)


def test_a_users_file_with_a_name_quartercar_writes_is_not_replaced(tmp_path, capsys):
    out = tmp_path / "out"
    first = OutputDirectory(out)
    first.file("a.csv").write_text("1")
    first.finish()
    (out / "report.html").write_text("my own report")
    second = OutputDirectory(out)
    second.file("report.html").write_text("quartercar's")
    with pytest.raises(ValueError, match="report.html, which quartercar did not write there"):
        second.finish()
    assert (out / "report.html").read_text() == "my own report"
    staged = list(tmp_path.glob(".out.*.partial"))
    assert staged and (staged[0] / "report.html").read_text() == "quartercar's"  # the run's files are not lost


def test_study_into_a_foreign_folder_fails_before_computing(tmp_path, capsys, monkeypatch):
    import quartercar.studies

    def computed(*args, **kwargs):
        raise AssertionError("the study was computed before its folder was checked")

    monkeypatch.setattr(quartercar.studies, "run_published_study", computed)
    out = tmp_path / "theirs"
    out.mkdir()
    (out / "thesis.tex").write_text("mine")
    assert main(["study", "--out", str(out)]) == 2
    assert "not empty and was not written by quartercar" in capsys.readouterr().err
    assert (out / "thesis.tex").read_text() == "mine" and len(list(out.iterdir())) == 1
