"""A seat's pressure from its paths (``quartercar.acoustics.paths``) and the choice of references
(``quartercar.acoustics.selection``): closed forms, the conjugation convention against a time series, and the laws
that hold for every input (hypothesis)."""

from __future__ import annotations

import math
from itertools import combinations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from quartercar.acoustics.coherence import multiple_coherence
from quartercar.acoustics.paths import path_psd, residual_psd, seat_cross, seat_matrix, seat_psd
from quartercar.acoustics.selection import best_subsets
from quartercar.metrics.spectra import welch_matrix

pytestmark = pytest.mark.numerics

seeds = st.integers(0, 2**32 - 1)


def _hermitian(rng: np.random.Generator, f: int, k: int, floor: float = 0.1) -> np.ndarray:
    """``(f, k, k)`` random Hermitian positive definite matrices (``A A^H + floor I``)."""
    a = rng.normal(size=(f, k, k)) + 1j * rng.normal(size=(f, k, k))
    return a @ np.conj(np.swapaxes(a, 1, 2)) + floor * np.eye(k)


def test_the_cross_terms_sign_follows_g_ij_e_conj_x_i_x_j():
    """Two mounts, the second's force the first's ``d`` samples later (``F_2 = e^{-j w d / fs} F_1``): with the
    second path advancing by as much the seat hears ``2 F_1`` (4 times one mount's PSD), with it negated nothing.
    The spectra come from quartercar's Welch estimate, whose cross-spectrum is ``E[conj(X_1) X_2]``; the other
    convention would put the second path's phase the wrong way (and give ``2 (1 + cos 2 w d / fs)``). Exact but for
    the window's edge: a delay of ``d`` samples in a segment of ``N`` decorrelates ``d / N`` of it."""
    fs, d, n = 1000.0, 3, 256
    x = np.random.default_rng(1).normal(size=200_000)
    f, g, _ = welch_matrix({"f1": x[d:], "f2": x[:-d]}, fs, n / fs)  # f2 lags f1 by d samples
    advance = np.exp(2j * np.pi * f * d / fs)
    one = g[:, 0, 0].real
    for sign, expected in ((1.0, 4.0), (-1.0, 0.0)):
        h = np.stack([np.ones_like(advance), sign * advance], axis=1)[:, None, :]
        ratio = seat_psd(g, h)[:, 0] / one
        assert np.allclose(ratio[1:-1], expected, atol=4 * 2 * d / n), sign


@settings(max_examples=30, deadline=None)
@given(seeds)
def test_equal_paths_hear_coherent_forces_16_times_and_incoherent_ones_4_times(seed):
    """Four equal paths ``h``: four equal, fully coherent forces (every element of ``G`` the same PSD ``S``) give
    ``|4 h|^2 S``, four amplitudes; four mutually incoherent ones (``G = S I``) ``4 |h|^2 S``. 1e-12: rounding."""
    rng = np.random.default_rng(seed)
    h1 = rng.normal(size=8) + 1j * rng.normal(size=8)
    s = rng.uniform(0.1, 10.0, size=8)
    h = np.repeat(h1[:, None, None], 4, axis=2)
    coherent = s[:, None, None] * np.ones((8, 4, 4))
    incoherent = s[:, None, None] * np.eye(4)
    one = np.abs(h1) ** 2 * s
    assert seat_psd(coherent, h)[:, 0] == pytest.approx(16 * one, rel=1e-12)
    assert seat_psd(incoherent, h)[:, 0] == pytest.approx(4 * one, rel=1e-12)


@settings(max_examples=30, deadline=None)
@given(seeds)
def test_incoherent_paths_partial_contributions_add_up_to_the_total(seed):
    """Uncorrelated mount forces (diagonal ``G``): the coherent sum is the incoherent one, for any paths."""
    rng = np.random.default_rng(seed)
    g = np.einsum("fi,ij->fij", rng.uniform(0.1, 5.0, size=(6, 4)), np.eye(4))
    h = rng.normal(size=(6, 3, 4)) + 1j * rng.normal(size=(6, 3, 4))
    assert seat_psd(g, h) == pytest.approx(path_psd(g, h).sum(axis=2), rel=1e-12)


@settings(max_examples=30, deadline=None)
@given(seeds, st.integers(2, 6))
def test_the_residual_is_the_multiple_coherence_s_and_a_reference_never_raises_it(seed, k):
    """The residual of a set is ``G_pp (1 - gamma^2)`` with :func:`multiple_coherence`'s independent form (its
    normalised pseudo-inverse; 1e-9 on matrices of condition < 1e3); and every superset's residual is at most its
    subset's at every frequency (the Wiener filter of the subset is one the superset may choose; 1e-12 of
    ``G_pp``: rounding)."""
    rng = np.random.default_rng(seed)
    whole = _hermitian(rng, 5, k + 1)
    g_rr, g_rp, g_pp = whole[:, :k, :k], whole[:, :k, -1], whole[:, -1, -1].real
    every = np.arange(k)[None, :]
    gamma2 = multiple_coherence(seat_matrix(g_rr, g_rp, g_pp), k)
    assert residual_psd(g_rr, g_rp, g_pp, every)[:, 0] == pytest.approx(g_pp * (1 - gamma2), rel=1e-9, abs=1e-9)
    for n in range(1, k):
        for subset in combinations(range(k), n):
            smaller = residual_psd(g_rr, g_rp, g_pp, np.array([subset]))[:, 0]
            for extra in set(range(k)) - set(subset):
                larger = residual_psd(g_rr, g_rp, g_pp, np.array([sorted((*subset, extra))]))[:, 0]
                assert np.all(larger <= smaller + 1e-12 * g_pp)


@settings(max_examples=20, deadline=None)
@given(seeds, st.integers(2, 5), st.integers(1, 4))
def test_several_targets_at_once_are_each_target_alone(seed, k, targets):
    """``residual_psd`` of ``T`` targets (one solve per subset for all) is the one-target call per target, for every
    subset of every size (the same solves in another order: 1e-12 of ``G_pp``, rounding)."""
    rng = np.random.default_rng(seed)
    whole = _hermitian(rng, 5, k + targets)
    g_rr, g_rp, g_pp = whole[:, :k, :k], whole[:, :k, k:], np.einsum("ftt->ft", whole[:, k:, k:]).real
    for n in range(1, k + 1):
        subsets = np.array(list(combinations(range(k), n)))
        together = residual_psd(g_rr, g_rp, g_pp, subsets)
        assert together.shape == (5, len(subsets), targets)
        for t in range(targets):
            alone = residual_psd(g_rr, g_rp[:, :, t], g_pp[:, t], subsets)
            assert np.all(np.abs(together[:, :, t] - alone) <= 1e-12 * g_pp[:, t, None])


def test_seat_cross_sums_the_mounts_through_their_paths():
    """``E[conj(r) p]`` with ``p = sum h_m F_m`` is ``sum_m G_rm h_m``: against the whole matrix's quadratic form
    (the pressure's PSD from ``[r, F]``'s matrix as a reference-free seat)."""
    rng = np.random.default_rng(3)
    whole = _hermitian(rng, 4, 5)  # one reference, four forces
    h = rng.normal(size=(4, 1, 4)) + 1j * rng.normal(size=(4, 1, 4))
    w = np.concatenate([np.full((4, 1, 1), 1.0), h], axis=2)  # r + p: weights (1, h)
    both = seat_psd(whole, w)[:, 0]  # E|r + p|^2 = G_rr + G_pp + 2 Re E[conj(r) p]
    parts = (
        whole[:, 0, 0].real + seat_psd(whole[:, 1:, 1:], h)[:, 0] + 2 * seat_cross(whole[:, :1, 1:], h)[:, 0, 0].real
    )
    assert both == pytest.approx(parts, rel=1e-12)


def test_exhaustive_search_finds_every_size_s_best_and_greedy_nests():
    """On a score with a known best set per size the exhaustive search finds it; the greedy sets grow one by one
    and, on an additive score (each reference's own worth), equal the exhaustive ones."""
    worth = np.array([0.5, 3.0, 1.0, 2.5, 0.1])

    def additive(subsets: np.ndarray) -> np.ndarray:
        return worth[subsets].sum(axis=1)

    exhaustive, method = best_subsets(additive, 5, 3)
    assert method == "exhaustive" and exhaustive == [(1,), (1, 3), (1, 2, 3)]
    greedy, method = best_subsets(additive, 5, 3, exhaustive_max=0)
    assert method == "greedy" and greedy == exhaustive

    def pairs(subsets: np.ndarray) -> np.ndarray:  # 0 and 4 are worth most together, little alone
        together = np.array([{0, 4} <= set(s) for s in subsets.tolist()], dtype=float)
        return worth[subsets].sum(axis=1) + 10.0 * together

    assert best_subsets(pairs, 5, 2)[0][1] == (0, 4)
    assert best_subsets(pairs, 5, 2, exhaustive_max=0)[0] == [(1,), (1, 3)]  # greedy misses it
    assert math.isclose(additive(np.array([(1, 3)]))[0], 5.5)
