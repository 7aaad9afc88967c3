"""Relative changes and contributions between model variants."""

import numpy as np
import pytest
from hypothesis import given, strategies as st

from quartercar import InputError
from quartercar.metrics import compare_variants


def test_published_definitions():
    c = compare_variants({"LFM": {"x": 2.0}, "RT": {"x": 3.0}, "RB": {"x": 2.5}})
    assert c.changes[:, 0] == pytest.approx([0.5, -0.25])       # (RT-LFM)/LFM, (RB-RT)/LFM
    assert c.contributions[:, 0] == pytest.approx([200 / 3, -100 / 3])
    frame = c.to_frame()
    assert list(frame.columns) == ["LFM", "RT", "RB", "dX RT", "dX RB", "C RT [%]", "C RB [%]"]


@given(st.lists(st.floats(0.1, 10), min_size=3, max_size=5))
def test_contributions_sum_to_100_in_magnitude(values):
    c = compare_variants({f"v{i}": {"x": v} for i, v in enumerate(values)})
    total = np.abs(c.contributions).sum()
    assert total == pytest.approx(100.0) or np.all(c.changes == 0)
    assert np.sum(c.changes) * values[0] == pytest.approx(values[-1] - values[0], abs=1e-9)


def test_errors():
    with pytest.raises(InputError, match="at least two"):
        compare_variants({"a": {"x": 1.0}})
    with pytest.raises(InputError, match="zero indicator"):
        compare_variants({"a": {"x": 0.0}, "b": {"x": 1.0}})
    with pytest.raises(InputError, match="expected"):
        compare_variants({"a": {"x": 1.0}, "b": {"y": 1.0}})
