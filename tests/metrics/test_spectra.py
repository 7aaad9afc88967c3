"""PSD estimation, band integration, the zero-phase band-pass, peaks and ISO 2631-1 W_k."""

import numpy as np
import pytest
import scipy.signal
from hypothesis import given, settings
from hypothesis import strategies as st

from quartercar import InputError
from quartercar.metrics.spectra import band_power, band_rms_filtered, find_peaks, welch_psd, wk_weighting

FS = 1000.0


def test_welch_equals_scipy(rng):
    x = rng.standard_normal((2, 50_000))
    spectrum = welch_psd({"a": x[0], "b": x[1]}, FS, segment_s=4.0)
    f, p = scipy.signal.welch(x, fs=FS, window="hann", nperseg=4096, noverlap=2048, detrend="constant")
    np.testing.assert_allclose(spectrum.frequency_hz, f)
    # single-precision FFTs (spectra.py): rounding ~5e-7 relative against scipy's double precision
    np.testing.assert_allclose(spectrum.psd["a"], p[0], rtol=1e-5)
    np.testing.assert_allclose(spectrum.psd["b"], p[1], rtol=1e-5)
    assert spectrum.segment_s == pytest.approx(4.096)


@settings(max_examples=8, deadline=None)
@given(amplitude=st.floats(0.01, 10), frequency=st.floats(25.0, 45.0), phase=st.floats(0, 6.28))
def test_sine_band_rms_is_amplitude_over_root_two(amplitude, frequency, phase):
    t = np.arange(100_000) / FS
    x = amplitude * np.sin(2 * np.pi * frequency * t + phase)
    spectrum = welch_psd({"x": x}, FS, segment_s=8.0)
    # Hann leakage spreads the line over +-2 bins (0.25 Hz): entirely inside 20-50 Hz
    assert np.sqrt(band_power(spectrum.frequency_hz, spectrum.psd["x"], 20, 50)) == pytest.approx(
        amplitude / np.sqrt(2), rel=1e-3
    )
    assert band_rms_filtered(x, FS, 20, 50) == pytest.approx(amplitude / np.sqrt(2), rel=1e-3)
    # A record that does not hold whole periods leaks through the rectangular (brick-wall) filter
    # with sidelobes falling as 1 / (pi k): up to ~1 % of the amplitude lands 6 Hz away.
    assert band_rms_filtered(x, FS, 0, 20) < 0.02 * amplitude


def test_white_noise_parseval_and_band_additivity(rng):
    x = rng.standard_normal(400_000) * 0.7
    spectrum = welch_psd({"x": x}, FS)
    f, p = spectrum.frequency_hz, spectrum.psd["x"]
    total = band_power(f, p, 0, FS / 2)
    assert total == pytest.approx(np.var(x), rel=0.02)
    parts = band_power(f, p, 0, 20) + band_power(f, p, 20, 50) + band_power(f, p, 50, 500)
    assert parts == pytest.approx(total, rel=1e-12)
    assert band_power(f, p, 20.03, 20.03) == 0.0


def test_peaks():
    t = np.arange(100_000) / FS
    x = (
        np.sin(2 * np.pi * 94.6 * t)
        + 0.3 * np.sin(2 * np.pi * 200 * t)
        + 0.01 * np.random.default_rng(1).standard_normal(t.size)
    )
    peaks = find_peaks(welch_psd({"x": x}, FS, 4.0), "x", f_min=20)
    assert [p["frequency_hz"] for p in peaks] == [pytest.approx(94.6, abs=0.25), pytest.approx(200.0, abs=0.25)]


def test_wk_matches_iso_2631_table():
    """ISO 2631-1:1997 Table 3, W_k x 1000 at the one-third-octave frequencies."""
    table = {
        0.5: 418,
        1.0: 482,
        2.0: 531,
        4.0: 967,
        5.0: 1039,
        6.3: 1054,
        8.0: 1036,
        10.0: 988,
        12.5: 902,
        16.0: 768,
        20.0: 636,
        31.5: 405,
        63.0: 186,
        80.0: 132,
    }
    f = np.array(list(table))
    expected = np.array(list(table.values())) / 1000
    # the table is rounded to 3 digits and uses nominal band frequencies
    np.testing.assert_allclose(wk_weighting(f), expected, rtol=6e-3)


def test_errors(rng):
    with pytest.raises(InputError, match="NaN or inf"):
        welch_psd({"x": np.r_[rng.standard_normal(100), np.nan]}, FS)
    with pytest.raises(InputError, match="too short"):
        welch_psd({"x": np.zeros(8)}, FS)


def test_coherence_is_one_for_a_linear_path_and_low_for_independent_signals():
    """A linear filter of one input gives MSC 1 (to the estimator); two independent records give about the
    stated bias floor 1/n_d."""
    from scipy.signal import lfilter

    from quartercar.metrics.spectra import band_coherence

    x = np.random.default_rng(4).standard_normal(200_000)
    y = lfilter([0.2, 0.3], [1.0, -0.5], x)
    bands = {"20-50": (20.0, 50.0), "50-500": (50.0, 500.0)}
    same, info = band_coherence(x, y, FS, bands)
    assert min(same.values()) > 0.999
    other = np.random.default_rng(5).standard_normal(200_000)
    independent, info = band_coherence(x, other, FS, bands)
    assert all(v < 3 * info["bias_floor"] for v in independent.values())
    assert info["bias_floor"] == pytest.approx((1 + 2 * 0.167**2) / info["segments"])


def test_band_coherence_is_scipys_welch_coherence():
    from scipy.signal import coherence

    from quartercar.metrics.spectra import band_coherence, segment_samples

    rng = np.random.default_rng(6)
    x = rng.standard_normal(50_001)
    y = 0.5 * x + np.convolve(rng.standard_normal(50_001), [1.0, 0.4, 0.2], "same")
    bands = {"a": (20.0, 50.0), "b": (50.0, 500.0), "c": (300.0, 900.0)}
    means, _ = band_coherence(x, y, FS, bands, segment_s=0.1)
    n = segment_samples(0.1, FS, x.size)
    f, c = coherence(x, y, fs=FS, window="hann", nperseg=n, noverlap=n // 2)
    for band, (f1, f2) in bands.items():
        assert means[band] == pytest.approx(np.mean(c[(f >= f1) & (f <= f2)]), rel=1e-10)


def test_the_sampled_loop_lowers_the_wheel_to_body_coherence():
    """Passive: an LTI path from the road, coherence ~1; LQR at 100 Hz with held commands: lower above 50 Hz."""
    from quartercar import Case
    from quartercar.specs.controllers import LqrSpec
    from quartercar.specs.run import LoopSettings, RunSpec

    passive = Case("hfm-rb", run=RunSpec(20.0)).bands("time").extra
    held = Case("hfm-rb", controller=LqrSpec(), loop=LoopSettings(100.0), run=RunSpec(20.0)).bands("time").extra
    assert passive["coherence 50-500"] > 0.99 and passive["coherence 20-50"] > 0.99
    assert held["coherence 50-500"] < passive["coherence 50-500"] - 0.05


def test_the_welch_matrix_has_welch_psd_on_its_diagonal_and_band_coherence_off_it():
    from quartercar.metrics.spectra import band_coherence, welch_matrix, welch_psd

    rng = np.random.default_rng(4)
    x = rng.normal(size=40_000)
    y = np.convolve(x, [0.5, 0.3, -0.2], mode="same") + 0.3 * rng.normal(size=x.size)
    f, g, segments = welch_matrix({"x": x, "y": y}, 1000.0, 1.0)
    psd = welch_psd({"x": x, "y": y}, 1000.0, 1.0)
    assert np.allclose(g[:, 0, 0].real, psd.psd["x"], rtol=1e-5) and np.allclose(
        g[:, 1, 1].real, psd.psd["y"], rtol=1e-5
    )
    assert np.allclose(g[:, 0, 1], np.conj(g[:, 1, 0]))
    coherence = np.abs(g[:, 0, 1]) ** 2 / (g[:, 0, 0].real * g[:, 1, 1].real)
    means, info = band_coherence(x, y, 1000.0, {"b": (50.0, 400.0)})
    sel = (f >= 50) & (f <= 400)
    assert np.mean(coherence[sel]) == pytest.approx(means["b"], rel=1e-9) and segments == info["segments"]
