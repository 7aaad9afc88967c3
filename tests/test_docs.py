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
