"""The causal (Wiener-Hopf) bound against its oracles: the cepstral and Wilson factors against closed forms and
each other, the AR(1) predictor's closed-form error, a target that is a minimum-phase filter of the reference times
a pure delay, a noisy reference (the smoother beats the filter at any latency), monotonicity in the latency
(hypothesis), and an FIR Wiener filter fitted by least squares on a long simulation."""

import math

import numpy as np
import pytest
import scipy.signal
from hypothesis import given, settings
from hypothesis import strategies as st

from quartercar import InputError
from quartercar.acoustics.causal import (
    FACTOR_RTOL,
    causal_excess,
    cepstral_factor,
    latency_samples,
    minimum_phase,
    spectral_factor,
    wilson_factor,
)

N = 4096
F = np.arange(N // 2 + 1) / N  # cycles per sample
Z = np.exp(-2j * math.pi * F)  # z^-1 on the circle


def _mean(half: np.ndarray) -> float:
    """The mean over the whole circle of a real spectrum given on its one-sided grid (a process's variance)."""
    return float((half[0] + 2 * half[1:-1].sum() + half[-1]) / N)


def _is_causal(response: np.ndarray, atol: float) -> bool:
    lags = np.fft.irfft(response, n=N, axis=0)
    return bool(np.max(np.abs(lags[N // 2 :])) <= atol)


def test_the_cepstral_factor_of_an_ar1_spectrum_is_its_filter():
    """``S = 1 / |1 - a z^-1|^2`` has the minimum-phase factor ``1 / (1 - a z^-1)``; the cepstrum's aliasing is
    ``a^N``, nothing here: rounding of a 4096-point FFT, bound 1e-12."""
    a = 0.9
    psi = cepstral_factor(1.0 / np.abs(1 - a * Z) ** 2, N)
    assert np.max(np.abs(psi - 1 / (1 - a * Z))) < 1e-12
    shifted = minimum_phase(np.abs(1 - 0.5 * Z), N)  # a zero inside the circle: its own minimum phase
    assert np.max(np.abs(shifted - (1 - 0.5 * Z))) < 1e-12
    maximum = minimum_phase(np.abs(0.5 - Z), N)  # the zero outside, reflected inside: |0.5 - z^-1| = |1 - 0.5 z^-1|
    assert np.max(np.abs(maximum - (1 - 0.5 * Z))) < 1e-12


def _two_by_two() -> np.ndarray:
    """``S = P P^H`` of a causal 2 x 2 filter (E[x x^H] convention)."""
    p = np.zeros((F.size, 2, 2), complex)
    p[:, 0, 0] = 1 / (1 - 0.9 * Z)
    p[:, 0, 1] = 0.4 * Z
    p[:, 1, 0] = 0.5 + 0.2 * Z
    p[:, 1, 1] = 1 + 0.3 * Z
    return p @ np.conj(np.swapaxes(p, 1, 2))


def test_wilsons_factor_reproduces_the_spectrum_and_is_minimum_phase():
    s = _two_by_two()
    factor = wilson_factor(s, N)
    assert factor.error <= FACTOR_RTOL and factor.iterations < 20  # quadratic convergence
    product = factor.psi @ np.conj(np.swapaxes(factor.psi, 1, 2))
    assert np.max(np.abs(product - s) / np.linalg.norm(s, axis=(1, 2))[:, None, None]) <= FACTOR_RTOL
    scale = np.max(np.abs(factor.psi))
    assert _is_causal(factor.psi, 1e-12 * scale)  # causal ...
    assert _is_causal(np.linalg.inv(factor.psi), 1e-9 * scale)  # ... with a causal inverse: minimum phase


@settings(max_examples=30, deadline=None)
@given(k=st.integers(1, 6), seed=st.integers(0, 2**32 - 1))
def test_the_compiled_newton_steps_are_the_stacked_products(k, seed):
    """The kernels against numpy's stacked linear algebra on random Hermitian ``s`` and a well-conditioned ``psi``
    (``3 I`` plus a unit-variance matrix: condition number under ~10): ``psi^-1 s psi^-H + I``, ``psi [g]_+`` and
    the error ``max_f ||. .^H - s|| / ||s||``. Two routes of rounding through an inverse of condition < 10 and
    norms near 10^2: bound 1e-12 relative."""
    from quartercar.acoustics.factor_kernels import advanced, whitened

    rng = np.random.default_rng(seed)
    shape = (33, k, k)
    a = rng.standard_normal(shape) + 1j * rng.standard_normal(shape)
    s = a @ np.conj(np.swapaxes(a, 1, 2)) + np.eye(k)
    psi = 3 * np.eye(k) + rng.standard_normal(shape) + 1j * rng.standard_normal(shape)
    plus = rng.standard_normal(shape) + 1j * rng.standard_normal(shape)
    inverse = np.linalg.inv(psi)
    g = np.empty_like(s)
    whitened(psi, s, g)
    expected = inverse @ s @ np.conj(np.swapaxes(inverse, 1, 2)) + np.eye(k)
    assert np.max(np.abs(g - expected)) <= 1e-12 * np.max(np.abs(expected))
    step = np.empty_like(s)
    error = advanced(psi, plus, s, step)
    assert np.max(np.abs(step - psi @ plus)) <= 1e-12 * np.max(np.abs(psi @ plus))
    product = step @ np.conj(np.swapaxes(step, 1, 2))
    assert error == pytest.approx(np.max(np.linalg.norm(product - s, axis=(1, 2)) / np.linalg.norm(s, axis=(1, 2))))


def test_a_singular_newton_step_is_an_infinite_error_not_a_nan():
    """A ``psi`` with a zero pivot has no inverse: the step's error is infinite, which Wilson's iteration reports as
    no factor (never a NaN that compares false and slips through)."""
    from quartercar.acoustics.factor_kernels import advanced, whitened

    s = np.broadcast_to(np.eye(2, dtype=complex), (5, 2, 2)).copy()
    g = np.empty_like(s)
    whitened(np.zeros_like(s), s, g)
    assert not np.all(np.isfinite(g))
    assert advanced(g, np.ones_like(s), s, np.empty_like(s)) == math.inf


def test_wilson_stops_two_steps_after_its_fixed_point(monkeypatch):
    """A factor whose memory is longer than its circle (a pole at 0.9 on 256 points: ``0.9^128 ~ 1e-6`` wraps
    around) cannot reach ``rtol``: the iteration settles on the grid's fixed point and stops when two steps in a row
    change its error by less than ``_SETTLED`` (not after fifteen idle steps); the best iterate is returned."""
    import quartercar.acoustics.factor_kernels as kernels

    n = 256
    z = np.exp(-2j * math.pi * np.arange(n // 2 + 1) / n)
    p = np.zeros((z.size, 2, 2), complex)
    p[:, 0, 0] = 1 / (1 - 0.9 * z)
    p[:, 1, 0] = 0.5
    p[:, 1, 1] = 1 + 0.3 * z
    s = p @ np.conj(np.swapaxes(p, 1, 2))
    errors = []
    step = kernels.advanced

    def counted(*args):
        errors.append(step(*args))
        return errors[-1]

    monkeypatch.setattr(kernels, "advanced", counted)
    factor = wilson_factor(s, n)
    assert factor.error > 1e-7  # the grid's limit, far above rtol
    assert factor.error == min(errors) and len(errors) < 30
    last = np.array(errors[-3:])
    assert np.all(np.abs(np.diff(last)) <= 1e-6 * last[1:])  # settled: two small changes in a row ...
    assert abs(errors[-3] - errors[-4]) > 1e-6 * errors[-3]  # ... and the step before them was not one


def test_wilson_and_cepstrum_agree_on_one_reference():
    s = 1.0 / np.abs(1 - 0.8 * Z) ** 2 + 0.1
    wilson = wilson_factor(s[:, None, None].astype(complex), N).psi[:, 0, 0]
    assert np.max(np.abs(wilson - cepstral_factor(s, N))) < 1e-9 * np.max(np.abs(wilson))  # Wilson's 1e-10


def test_a_singular_spectrum_is_a_clear_error():
    s = np.ones((F.size, 2, 2), complex)  # two references that are one
    with pytest.raises(InputError, match="give each reference its noise|did not converge"):
        wilson_factor(s, N)
    with pytest.raises(InputError, match="positive, finite spectrum"):
        cepstral_factor(np.zeros(F.size), N)


@pytest.mark.parametrize("a", [0.5, 0.9, -0.7])
@pytest.mark.parametrize("lag", [1, 2, 5])
def test_the_ar1_predictors_error_is_the_closed_form(a, lag):
    """Predicting an AR(1) process ``lag`` samples ahead leaves ``1 - a^(2 lag)`` of its variance (the closed form);
    the non-causal "prediction" of a signal from itself leaves nothing, so the excess is all the residual."""
    s = 1.0 / np.abs(1 - a * Z) ** 2
    factor = spectral_factor(s[:, None, None].astype(complex), N)
    excess = causal_excess(factor, s[:, None].astype(complex), N, [0, lag])
    assert _mean(excess[0]) / _mean(s) < 1e-12  # the present sample is known
    assert _mean(excess[1]) / _mean(s) == pytest.approx(1 - a ** (2 * lag), rel=1e-10)


def test_a_minimum_phase_path_with_a_delay_costs_nothing_until_the_delay():
    """Target ``d = H z^-D r + u``, ``H`` minimum phase, ``u`` unrelated: a canceller ``L <= D`` samples early is the
    non-causal one (excess zero to rounding), one more sample costs."""
    delay = 6
    s = 1.0 / np.abs(1 - 0.7 * Z) ** 2
    path = (1 + 0.5 * Z) * Z**delay  # E[conj(r) d] = H z^-D S
    factor = spectral_factor(s[:, None, None].astype(complex), N)
    excess = causal_excess(factor, (path * s)[:, None], N, [0, delay - 1, delay, delay + 1, delay + 3])
    power = _mean(np.abs(path) ** 2 * s)
    totals = [_mean(e) / power for e in excess]
    assert max(totals[:3]) < 1e-12
    assert totals[3] > 1e-3 and totals[4] > totals[3]


def test_a_noisy_reference_is_smoothed_better_than_filtered():
    """``r = x + n``, target ``x``: the non-causal optimum is a smoother (it uses the reference's future), so the
    causal filter leaves more even at latency 0; without the noise it would leave nothing."""
    x = 1.0 / np.abs(1 - 0.95 * Z) ** 2
    s = x + 1.0  # white noise of unit variance
    factor = spectral_factor(s[:, None, None].astype(complex), N)
    excess = causal_excess(factor, x[:, None].astype(complex), N, [0])[0]
    assert _mean(excess) > 0.01 * _mean(x * 1.0 / s)  # a real cost over the smoother's residual x n / (x + n)


@settings(max_examples=25, deadline=None)
@given(
    poles=st.lists(st.floats(-0.95, 0.95), min_size=1, max_size=3),
    zeros=st.lists(st.floats(-2.0, 2.0), min_size=1, max_size=3),
    noise=st.floats(0.0, 1.0),
)
def test_the_excess_grows_with_the_latency(poles, zeros, noise):
    """For any reference (stable poles) and any target path (zeros anywhere: maybe non-minimum phase), a later
    canceller never leaves less (its filters are a subset); the excess is never negative."""
    reference = 1.0 / np.abs(np.prod([1 - p * Z for p in poles], axis=0)) ** 2
    path = np.prod([1 - q * Z for q in zeros], axis=0)
    factor = spectral_factor((reference + noise + 1e-3)[:, None, None].astype(complex), N)
    excess = causal_excess(factor, (path * reference)[:, None], N, [0, 1, 2, 4, 8, 16])
    totals = np.array([_mean(e) for e in excess])
    scale = _mean(np.abs(path) ** 2 * reference)
    assert np.all(excess >= 0)
    assert np.all(np.diff(totals) >= -1e-12 * scale)


def test_an_fir_wiener_filter_fitted_on_a_simulation_attains_the_bound():
    """Independent: simulate ``r = A(z) w + n``, ``d = B(z) w + u`` (B maximum phase in part: a lag-free canceller
    cannot follow it), fit a causal FIR with the latency by least squares on 2^18 samples, and compare its residual
    with the exact bound. The statistical error of a residual variance from M samples is ~sqrt(2/M) (0.3 %), and
    64 taps leave ~1e-4 of the AR(1)'s memory: bound 1 % (3 sigma)."""
    rng = np.random.default_rng(7)
    m, latency, taps = 2**18, 3, 64
    w, n, u = rng.standard_normal((3, m + 200))
    a_num, a_den = [1.0, 0.4], [1.0, -0.8]
    b_num, b_den = [0.3, -0.5, 1.0], [1.0, -0.6]
    r = scipy.signal.lfilter(a_num, a_den, w) + 0.5 * n
    d = scipy.signal.lfilter(b_num, b_den, w) + 0.2 * u
    r, d = r[200:], d[200:]
    rows = np.column_stack([np.roll(r, k) for k in range(latency, latency + taps)])[latency + taps :]
    target = d[latency + taps :]
    coefficients = np.linalg.lstsq(rows, target, rcond=None)[0]
    fitted = np.mean((target - rows @ coefficients) ** 2)

    def h(num, den):
        return np.polyval(num[::-1], Z) / np.polyval(den[::-1], Z)

    ha, hb = h(a_num, a_den), h(b_num, b_den)
    s_rr = np.abs(ha) ** 2 + 0.25
    cross = np.conj(ha) * hb  # E[conj(r) d]
    s_dd = np.abs(hb) ** 2 + 0.04
    factor = spectral_factor(s_rr[:, None, None].astype(complex), N)
    excess = causal_excess(factor, cross[:, None], N, [latency])[0]
    noncausal = s_dd - np.abs(cross) ** 2 / s_rr
    exact = _mean(noncausal + excess)
    assert fitted == pytest.approx(exact, rel=0.01)  # 3 sigma
    assert fitted > _mean(noncausal) * 1.05  # the latency costs here: the check is not of the non-causal bound


def test_a_latency_is_whole_samples_rounded_up():
    assert latency_samples(0.0, 8000.0) == 0
    assert latency_samples(1e-3, 8000.0) == 8
    assert latency_samples(1.01e-3, 8000.0) == 9
    assert latency_samples(0.125e-3, 8000.0) == 1  # exactly one sample, not two by rounding


@pytest.mark.parametrize("delay_ms", [0.0, 2.0, 5.0])
def test_an_ntf_s_transport_delay_is_its_excess_phase(delay_ms):
    """A minimum-phase resonance times a pure delay, given on 20-500 Hz: the fitted excess-phase slope is the delay.
    Outside the file the true magnitude differs from the 40 dB/decade roll-off, so the minimum phase inside is not
    quite the true one: bound 0.3 ms (the packaged NTF's modal sum, made with 4 ms, gives 3.8)."""
    from quartercar.acoustics.ntf import NoiseTransfer

    f = np.arange(20.0, 501.0, 2.0)
    s = 2j * math.pi * f
    w0 = 2 * math.pi * 120.0
    response = 0.01 * 2 * 0.1 * w0 * s / (s**2 + 2 * 0.1 * w0 * s + w0**2) * np.exp(-s * delay_ms / 1e3)
    ntf = NoiseTransfer(f, np.abs(response), np.unwrap(np.angle(response)), "test")
    assert ntf.transport_delay_s * 1e3 == pytest.approx(delay_ms, abs=0.3)
    worst = ntf.minimum_phase()
    assert worst.transport_delay_s == 0.0 and worst.phase_model == "minimum"
    assert np.allclose(np.abs(worst(f)), np.abs(response), rtol=1e-12)
