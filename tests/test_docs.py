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
