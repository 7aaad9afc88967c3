"""A sampled LQG's sensor noise as one accelerometer's: the simulation's record of it (the LQG's own draws, their
band-limited continuation and the independent rest above the control Nyquist frequency) and the exact density."""

import math

import numpy as np
import pytest

from quartercar import Case
from quartercar.analysis.shared_sensors import continued_sensor_noise, sensor_noise_density
from quartercar.control.sensors import DEFAULT_NOISE_RMS
from quartercar.specs import RunSpec
from quartercar.specs.controllers import LqgSpec


def test_the_continued_noise_passes_through_the_samples_the_lqg_drew():
    """Without the remainder the record is the samples' band-limited interpolation: at the sample instants it is
    the samples (the FFT's zero padding; rounding of a 4096-point transform, 1e-12 of the RMS)."""
    rng = np.random.default_rng(1)
    samples = rng.standard_normal(4096)
    record = continued_sensor_noise(samples, 10, 10_000.0, 0.0, rng, 40_960)
    np.testing.assert_allclose(record[::10], samples, atol=1e-12 * samples.std())
    spectrum = np.abs(np.fft.rfft(record)) ** 2
    assert spectrum[2049:].max() < 1e-20 * spectrum.max()  # nothing above the control Nyquist frequency


def test_the_remainder_has_the_sensor_s_density_above_the_control_nyquist_frequency_only():
    """With zero samples the record is the independent rest: none of it below f_c / 2 (the samples' bins), the
    one-sided density q^2 above (the mean of 16384 periodogram bins: 3 standard errors of 1/sqrt(16384))."""
    fs, steps, q = 10_000.0, 10, 4e-4
    record = continued_sensor_noise(np.zeros(4096), steps, fs, q, np.random.default_rng(2), 40_960)
    periodogram = 2.0 * np.abs(np.fft.rfft(record)) ** 2 / (fs * record.size)  # one-sided [unit^2/Hz]
    assert periodogram[:2049].max() < 1e-20 * q**2  # an FFT round trip's rounding, 1e-16 in amplitude
    above = periodogram[2049:-1]
    assert above.mean() == pytest.approx(q**2, rel=3.0 / math.sqrt(above.size))


def test_a_run_records_the_noise_its_lqg_samples_carried():
    """One draw per control period, of the sensor's RMS (1.47 mg body, 9.8 mg wheel; 3 standard errors of the
    sample RMS, 1/sqrt(2 n)), and the exact analysis reads it as the density sigma sqrt(2 T)."""
    case = Case("hfm-rb", controller=LqgSpec(sensors=("body_acc", "wheel_acc")), run=RunSpec(duration_s=4.0))
    result = case.simulate()
    periods = round(case.run.duration_s * case.loop.control_rate_hz)
    for name in ("body_acc", "wheel_acc"):
        draws = result.sensor_noise[name]
        assert draws.shape == (periods,)
        assert np.sqrt(np.mean(draws**2)) == pytest.approx(DEFAULT_NOISE_RMS[name], rel=3.0 / math.sqrt(2 * periods))
    loop = case.sampled(outputs=["mount_force"])
    expected = [DEFAULT_NOISE_RMS[n] * math.sqrt(2.0 / case.loop.control_rate_hz) for n in ("body_acc", "wheel_acc")]
    np.testing.assert_allclose(sensor_noise_density(loop), expected, rtol=1e-12)
    assert Case("hfm-rb").simulate().sensor_noise == {}  # a passive car reads no sensor
