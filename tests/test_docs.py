"""Run the Examples sections of every module's docstrings."""

import doctest
import importlib
import pkgutil

import pytest

import quartercar

MODULES = sorted(m.name for m in pkgutil.walk_packages(quartercar.__path__, "quartercar."))


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE | doctest.ELLIPSIS)
    assert result.failed == 0


def test_the_readme_python_example_runs(monkeypatch, capsys):
    import re
    from pathlib import Path

    root = Path(__file__).parents[1]
    code = re.search(r"## Python.*?```python\n(.*?)```", (root / "README.md").read_text(), re.S).group(1)
    monkeypatch.chdir(root)
    exec(compile(code, "README.md", "exec"), {})
    assert "A-HFM-RB-AD1" in capsys.readouterr().out


def test_the_readme_says_what_the_study_folder_holds(tmp_path):
    """The README's quick start names the files of the study's folder: each one exists in a study's output."""
    import re
    from pathlib import Path

    from quartercar.cli import main

    readme = (Path(__file__).parents[1] / "README.md").read_text()
    sentence = re.search(r"runs the main job: the published study, written to `results/`\n\((.*?)\)\.", readme, re.S)
    named = set(re.findall(r"`([\w.-]+\.(?:html|md|json|csv))`", sentence.group(1)))
    assert {"report.html", "index.html", "study.json"} <= named
    assert main(["study", "--analytic-only", "--figures", "none", "--out", str(tmp_path / "s")]) == 0
    for name in named:
        assert (tmp_path / "s" / name).is_file(), name
    assert "report.html" in (tmp_path / "s" / "index.html").read_text()  # index.html opens the report
