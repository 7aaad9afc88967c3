"""Relative changes and contributions between model variants."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from quartercar import InputError
from quartercar.metrics.statistics import compare_variants


def test_published_definitions():
    c = compare_variants({"LFM": {"x": 2.0}, "RT": {"x": 3.0}, "RB": {"x": 2.5}})
    assert c.changes[:, 0] == pytest.approx([0.5, -0.25])  # (RT-LFM)/LFM, (RB-RT)/LFM
    assert c.contributions[:, 0] == pytest.approx([200 / 3, -100 / 3])
    frame = c.to_frame()
    assert list(frame.columns) == ["LFM", "RT", "RB", "dX RT", "dX RB", "C RT [%]", "C RB [%]"]


@settings(deadline=None)  # a first call compiles; times belong in benchmarks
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


def _result(signals, fs=1000.0, transient=1.0):
    from quartercar.engine.result import SimulationResult

    return SimulationResult(signals, fs, np.zeros(1), 100.0, transient, {"case": "synthetic"})


def test_effort_figures_closed_form():
    """u = F sin(2 pi f t): F_rms = F / sqrt 2, J_u = F^2 T / 2 over whole periods, F_peak = F."""
    fs, T = 1000.0, 11.0
    t = np.arange(int(T * fs)) / fs
    F = 250.0
    signals = {
        "force": F * np.sin(2 * np.pi * 5 * t),
        "body_acc": np.sin(2 * np.pi * 30 * t),
        "susp_defl": 0 * t,
        "tire_load": 0 * t,
    }
    from quartercar.metrics.statistics import time_domain_statistics

    stats = time_domain_statistics(_result(signals))
    assert stats.force_rms == pytest.approx(F / np.sqrt(2), rel=1e-9)
    assert stats.extra["J_u"] == pytest.approx(F**2 * 10.0 / 2, rel=1e-9)
    assert stats.extra["force_peak"] == pytest.approx(F, rel=1e-6)
    assert stats.bands["20-50"]["body_acc"] == pytest.approx(1 / np.sqrt(2), rel=1e-3)
    assert stats.bands["50-500"]["body_acc"] < 1e-3
    # W_k of a 30 Hz sine: |W_k(30 Hz)| / sqrt 2
    from quartercar.metrics.spectra import wk_weighting

    assert stats.extra["body_acc_wk_rms"] == pytest.approx(wk_weighting([30.0])[0] / np.sqrt(2), rel=2e-3)
    assert set(stats.to_dict()) >= {"bands", "force_rms", "J_u", "force_peak", "settings"}


def test_time_domain_errors():
    from quartercar.metrics.statistics import time_domain_statistics

    t = np.zeros(5000)
    with pytest.raises(InputError, match="did not record"):
        time_domain_statistics(_result({"body_acc": t}))
    with pytest.raises(InputError, match="transient"):
        time_domain_statistics(_result({"body_acc": t, "susp_defl": t, "tire_load": t}, transient=10.0))
    with pytest.raises(InputError, match="Nyquist"):
        time_domain_statistics(_result({"body_acc": t, "susp_defl": t, "tire_load": t}, fs=500.0))
    with pytest.raises(InputError, match="'welch' or 'filter'"):
        time_domain_statistics(_result({"body_acc": t, "susp_defl": t, "tire_load": t}), method="fft")
