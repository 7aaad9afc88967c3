"""Outputs that name their owner (issue 31): another command into a folder is refused unless --overwrite, naming
both commands; --overwrite never replaces a file that no manifest lists, unless --overwrite-all."""

import json

from quartercar.cli import main
from quartercar.report.output import MANIFEST

PARETO = ["pareto", "--model", "lfm", "--hf-weights", "0", "--controllers", "lqr", "--figures", "none"]
SENSITIVITY = ["sensitivity", "--model", "lfm", "--parameters-varied", "sprung_mass", "--figures", "none"]


def _manifest(folder):
    return json.loads((folder / MANIFEST).read_text())


def test_another_command_into_a_folder_is_refused_naming_both(tmp_path, capsys):
    out = tmp_path / "front"
    assert main([*PARETO, "--out", str(out)]) == 0
    before = sorted(p.name for p in out.iterdir())
    capsys.readouterr()
    assert main([*SENSITIVITY, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "holds the results of 'quartercar pareto" in err and "'quartercar sensitivity' would replace" in err
    assert sorted(p.name for p in out.iterdir()) == before  # refused before computing: nothing moved
    assert main([*PARETO, "--out", str(out)]) == 0  # the same command may rewrite its folder
    assert main([*SENSITIVITY, "--out", str(out), "--overwrite"]) == 0
    assert _manifest(out)["command"].startswith("quartercar sensitivity")


def test_overwrite_never_replaces_a_file_no_manifest_lists(tmp_path, capsys):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "report.md").write_text("my own notes")
    (out / "plot.py").write_text("mine too")
    assert main([*PARETO, "--out", str(out), "--overwrite"]) == 2
    err = capsys.readouterr().err
    assert "holds report.md, which quartercar did not write there" in err and "--overwrite-all" in err
    assert (out / "report.md").read_text() == "my own notes" and not (out / MANIFEST).exists()
    assert main([*PARETO, "--out", str(out), "--overwrite-all"]) == 0
    assert (out / "report.md").read_text() != "my own notes" and (out / "plot.py").read_text() == "mine too"
    assert "report.md" in _manifest(out)["files"] and "plot.py" not in _manifest(out)["files"]
