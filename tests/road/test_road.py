"""Road synthesis reproduces the ISO 8608 target PSD; events and profiles; errors."""

import numpy as np
import pytest

from quartercar import InputError, ParameterWarning
from quartercar.metrics.spectra import welch_psd
from quartercar.road.events import event_road
from quartercar.road.profiles import load_profile_csv, profile_road
from quartercar.road.roughness import RoadRoughness
from quartercar.road.synthesis import harmonic_road, synthesize_road, white_velocity_road

H = 1e-4


def _level_check(road, level, f_lo, f_hi, shape):
    """Mean PSD/target over [f_lo, f_hi]: Welch averages n_seg segments x n_bins bins, each bin of
    a Welch PSD is chi^2 with 2 n_seg degrees of freedom (std 1/sqrt(n_seg) relative), so the
    band mean of the ratio has std ~ 1/sqrt(n_seg n_bins); 5 sigma plus the sinc^2 hold shape."""
    spectrum = welch_psd({"w": road.velocity}, 1 / H, segment_s=1.6384)
    f, p = spectrum.frequency_hz, spectrum.psd["w"]
    sel = (f >= f_lo) & (f <= f_hi)
    target = level.velocity_psd * shape(f[sel]) * np.sinc(f[sel] * H) ** 2
    ratio = np.mean(p[sel] / target)
    n_seg = 2 * road.velocity.size // 16384 - 1
    sigma = 1 / np.sqrt(n_seg * sel.sum())
    assert ratio == pytest.approx(1.0, abs=5 * sigma), (ratio, sigma)


@pytest.mark.parametrize("n_min", [0.0, 0.011])
def test_white_velocity_reproduces_target(n_min):
    level = RoadRoughness.from_class("C", 20.0, n_min=n_min)
    road = white_velocity_road(level, 2_000_000, H, seed=4)
    f0 = n_min * 20.0
    _level_check(road, level, 0.1, 500.0, lambda f: f**2 / (f**2 + f0**2))


def test_harmonic_reproduces_target_and_is_band_limited():
    level = RoadRoughness.from_class("D", 25.0)
    road = harmonic_road(level, 2_000_000, H, seed=9)
    f_max = 1.1 * 500 / 25.0 * 25.0
    _level_check(road, level, 2.0, 500.0, lambda f: np.ones_like(f))
    spectrum = welch_psd({"w": road.velocity}, 1 / H, segment_s=1.6384)
    above = spectrum.psd["w"][spectrum.frequency_hz > f_max * 1.1]
    assert above.max() < 1e-6 * level.velocity_psd  # nothing beyond n_max v (Hann leakage only)


def test_displacement_psd_follows_iso8608():
    """The displacement profile itself: G_d(n) = G_d(n0) (n/n0)^-2 in the spatial domain."""
    level = RoadRoughness.from_class("C", 20.0)
    road = harmonic_road(level, 1_000_000, H, seed=2)
    z = road.displacement()[:-1]
    spectrum = welch_psd({"z": z}, 1 / (20.0 * H), segment_s=200.0)  # spatial: samples per metre
    n, g = spectrum.frequency_hz, spectrum.psd["z"]
    sel = (n > 0.05) & (n < 5.0)
    ratio = g[sel] / (level.gd_n0 * (n[sel] / 0.1) ** -2)
    assert np.median(ratio) == pytest.approx(1.0, abs=0.1)


def test_reproducible_bit_for_bit():
    level = RoadRoughness.from_class("C", 20.0)
    for method in ("white-velocity", "harmonic"):
        a = synthesize_road(method, level, 10_000, H, 3)
        b = synthesize_road(method, level, 10_000, H, 3)
        c = synthesize_road(method, level, 10_000, H, 4)
        assert np.array_equal(a.velocity, b.velocity) and not np.array_equal(a.velocity, c.velocity)


def test_displacement_is_exact_at_step_boundaries():
    road = event_road("bump", 20_000, H, 10.0, height_m=0.04, length_m=0.5, start_s=0.5)
    z = road.displacement()
    t = np.arange(z.size) * H
    phase = np.clip((t - 0.5) / 0.05, 0, 1)
    np.testing.assert_allclose(z, 0.02 * (1 - np.cos(2 * np.pi * phase)), atol=1e-15)
    assert z.max() == pytest.approx(0.04)


def test_events():
    pothole = event_road("pothole", 20_000, H, 10.0, height_m=0.03)
    assert pothole.displacement().min() == pytest.approx(-0.03)
    step = event_road("step", 10_000, H, 10.0, height_m=0.02, start_s=0.3)
    assert step.displacement()[-1] == pytest.approx(0.02) and np.count_nonzero(step.velocity) == 1
    sine = event_road("sine", 10_000, H, 10.0, amplitude_m=0.01, frequency_hz=2.0)
    assert np.abs(sine.displacement()).max() == pytest.approx(0.01, rel=1e-3)
    sweep = event_road("swept-sine", 100_000, H, 10.0, amplitude_m=1e-3, frequency_hz=1.0, end_frequency_hz=100.0)
    assert np.abs(sweep.displacement()).max() == pytest.approx(1e-3, rel=1e-3)
    with pytest.raises(InputError, match="did you mean 'pothole'"):
        event_road("pot-hole", 100, H, 10.0)


def test_profile_csv(tmp_path):
    path = tmp_path / "profile.csv"
    x = np.linspace(0, 50, 501)
    path.write_text("distance_m,elevation_m\n" + "\n".join(f"{a},{0.01 * np.sin(a)}" for a in x))
    road = profile_road(*load_profile_csv(path), 20_000, H, 20.0)  # 2 s at 20 m/s = 40 m, point contact
    z = road.displacement()
    xs = 20.0 * H * np.arange(z.size)
    np.testing.assert_allclose(z, np.interp(xs, x, 0.01 * np.sin(x)) - 0.0, atol=1e-15)


@pytest.mark.parametrize(
    "text, message",
    [
        ("d,z\n0,0\n1,x\n", "line 3: non-numeric"),
        ("0,0\n1,0,3\n", "line 2: expected 2 columns"),
        ("0,0\n", "fewer than 2"),
    ],
)
def test_bad_profile_files(tmp_path, text, message):
    path = tmp_path / "p.csv"
    path.write_text(text)
    with pytest.raises(InputError, match=message):
        load_profile_csv(path)


def test_bad_profiles():
    with pytest.raises(InputError, match="increase strictly; data row 3"):
        profile_road(np.array([0, 1, 1, 2.0]), np.zeros(4), 10, H, 1.0)
    with pytest.raises(InputError, match="non-finite value in data row 2"):
        profile_road(np.array([0, 1, 2.0]), np.array([0, np.nan, 0]), 10, H, 1.0)
    with pytest.warns(ParameterWarning, match="ends after 2 m: the run stops at 1 s of the 10 s asked"):
        assert profile_road(np.array([0, 1, 2.0]), np.zeros(3), 100_000, H, 2.0).velocity.size == 10_000
    with pytest.raises(InputError, match="leaves no road"):
        profile_road(np.array([0, 1e-5]), np.zeros(2), 100, H, 2.0)
    with pytest.raises(InputError, match="does not exist"):
        load_profile_csv("nope.csv")


def test_synthesis_errors():
    level = RoadRoughness.from_class("C", 20.0)
    with pytest.raises(InputError, match="did you mean 'harmonic'"):
        synthesize_road("harmonik", level, 100, H, 1)
    with pytest.raises(InputError, match="above the plant Nyquist"):
        harmonic_road(level, 1000, 1e-3, 1)
    with pytest.raises(InputError, match="at least 2 steps"):
        white_velocity_road(level, 1, H, 1)
    with pytest.raises(InputError, match="n_min .* must be >= 0"):
        RoadRoughness.from_class("C", 20.0, n_min=-1.0)


def test_the_compiled_ar1_velocity_is_lfilter_differenced():
    from scipy.signal import lfilter

    from quartercar.road.synthesis import _ar1_velocity

    x = np.random.default_rng(3).standard_normal(10_000)
    expected = np.diff(lfilter([0.0123], [1.0, -0.99986], x)) / 1e-4
    # the same recursion: equal on x86-64; where a compiler fuses multiply-adds, rounding grows by 1 / (1 - a) ~ 7e3
    ours = _ar1_velocity(x.copy(), 0.99986, 0.0123, 1e-4)
    np.testing.assert_allclose(ours, expected, rtol=0, atol=1e-11 * np.abs(expected).max())
