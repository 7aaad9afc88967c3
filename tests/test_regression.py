"""Regression: the numbers of ``quartercar study --quick`` are frozen.

Origin of ``data/study_quick_reference.json``: ``quartercar study --quick``, its ``study.json``
without the environment, the run time and the MPC solve times. Frozen at commit 5c1dc7b (before the
``Case`` refactoring); regenerated once since, when the control-rate advice became delay-aware (new
labels "none" for no delay and the recommendation's reasons and fields; every number of the first
fixture unchanged to 1e-12, checked before replacing it). Every number must agree to 1e-12 relative
(same seeds). A change that alters the numbers on purpose regenerates the fixture in its own commit and
says why.
"""

import json
import math
from pathlib import Path

from quartercar.cli import main

REFERENCE = Path(__file__).parent / "data" / "study_quick_reference.json"


def _compare(expected, actual, path, problems):
    if isinstance(expected, dict):
        missing = set(expected) - set(actual)
        if missing:
            problems.append(f"{path}: missing keys {sorted(missing)}")
        for key in expected:
            if key in actual:
                _compare(expected[key], actual[key], f"{path}.{key}", problems)
    elif isinstance(expected, list):
        if len(expected) != len(actual):
            problems.append(f"{path}: {len(actual)} items, expected {len(expected)}")
        for i, (e, a) in enumerate(zip(expected, actual)):
            _compare(e, a, f"{path}[{i}]", problems)
    elif isinstance(expected, float) and not isinstance(expected, bool):
        if not isinstance(actual, (int, float)) or not math.isclose(expected, actual, rel_tol=1e-12, abs_tol=1e-300):
            problems.append(f"{path}: {actual!r} != {expected!r}")
    elif expected != actual:
        problems.append(f"{path}: {actual!r} != {expected!r}")


def test_quick_study_numbers_are_unchanged(tmp_path, capsys):
    assert main(["study", "--quick", "--workers", "1", "--out", str(tmp_path / "study")]) == 0
    actual = json.loads((tmp_path / "study" / "study.json").read_text())
    expected = json.loads(REFERENCE.read_text())
    problems: list[str] = []
    _compare(expected, actual, "study", problems)
    assert not problems, "\n".join(problems[:20])
