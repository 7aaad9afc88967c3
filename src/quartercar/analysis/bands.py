"""Analytic stationary band statistics (``docs/model.md``, "Analytic band statistics").

For a stable linear system driven by white road velocity of one-sided PSD
``G_w`` [m^2/s^2/Hz], the band-limited RMS of an output is

.. math:: X_{[f_1, f_2]} = \\sqrt{G_w \\int_{f_1}^{f_2} |H(j 2 \\pi f)|^2 df}.

The integral is evaluated in closed form (:func:`band_integral`): with the
modal expansion ``H(s) = d + sum_i r_i / (s - l_i)``, every term of ``|H|^2`` is a
partial fraction whose antiderivative is a complex logarithm,

.. math:: \\int \\frac{d\\omega}{j\\omega - l} = -j \\log(j\\omega - l),

continuous on the real axis because ``Re(j omega - l) = -Re l > 0``. The result is
exact up to rounding (tests: agreement with adaptive quadrature to 1e-9 and with
the Lyapunov variance over 0-inf); it costs one eigen-decomposition. When the
eigenvectors are ill-conditioned (near-defective poles) it falls back to
adaptive quadrature split at the modal frequencies.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg

from ..errors import InputError
from ..metrics.bands import BAND_INDICATORS, BANDS, BandStatistics
from ..model.statespace import LinearSystem, Model, as_linear_system
from ..road.roughness import RoadRoughness

__all__ = [
    "band_integral",
    "total_variance",
    "analytic_band_statistics",
    "check_stable",
    "wk_weighted",
    "with_road_shape",
    "analytic_psd",
]

#: Eigenvector condition number above which the closed form gives way to quadrature.
_MAX_CONDITION = 1e8


def check_stable(system: LinearSystem | Model) -> None:
    """Raise :class:`InputError` naming the unstable poles when ``system`` is not asymptotically stable."""
    system = as_linear_system(system, "check_stable: system")
    poles = system.poles
    bad = poles[poles.real >= 0]
    if bad.size:
        listed = ", ".join(f"{p.real:.4g}{p.imag:+.4g}j" for p in bad)
        raise InputError(
            f"system '{system.name}' is not stable (poles with Re >= 0: {listed} rad/s); "
            "stationary statistics do not exist"
        )


def _modal_integral(A, B, C, D, w1, w2):
    lam, V = np.linalg.eig(A)
    if np.linalg.cond(V) > _MAX_CONDITION:
        return None
    residue = (C @ V) * np.linalg.solve(V, B.astype(complex))[None, :]
    F = -1j * (np.log(1j * w2 - lam) - np.log(1j * w1 - lam))
    pair = (F[:, None] + F.conj()[None, :]) / (lam[:, None] + lam.conj()[None, :])
    cross = np.einsum("pi,ik,pk->p", residue, pair, residue.conj()).real
    return D**2 * (w2 - w1) + 2.0 * D * (residue @ F).real - cross


def _quadrature_integral(A, B, C, D, w1, w2):
    import scipy.integrate

    n = A.shape[0]
    breaks = np.abs(np.linalg.eigvals(A))
    breaks = np.sort(breaks[(breaks > w1) & (breaks < w2)])

    def h2(w, i):
        x = np.linalg.solve(1j * w * np.eye(n) - A, B.astype(complex))
        return abs(C[i] @ x + D[i]) ** 2

    out = np.empty(C.shape[0])
    edges = np.concatenate([[w1], breaks, [w2]])
    for i in range(C.shape[0]):
        out[i] = sum(
            scipy.integrate.quad(h2, a, b, args=(i,), epsabs=0.0, epsrel=1e-11, limit=400)[0]
            for a, b in zip(edges[:-1], edges[1:])
        )
    return out


def band_integral(system: LinearSystem | Model, f_low: float, f_high: float, method: str = "exact") -> np.ndarray:
    """``int_{f_low}^{f_high} |H(j 2 pi f)|^2 df`` for every output of ``system``.

    Parameters
    ----------
    system : LinearSystem
        Stable; input road velocity.
    f_low, f_high : float
        Band edges [Hz], ``0 <= f_low < f_high < inf``.
    method : {"exact", "quadrature"}
        Closed form (falls back to quadrature for ill-conditioned eigenvectors) or
        adaptive quadrature (``scipy.integrate.quad``, relative tolerance 1e-11).

    Returns
    -------
    ndarray, shape (p,)
        [output unit^2 / (m/s)^2 * Hz]; multiply by ``G_w`` for the band variance.
    """
    system = as_linear_system(system, "band_integral: system")
    if not (0 <= f_low < f_high < np.inf):
        raise InputError(f"band edges need 0 <= f_low < f_high < inf, got {f_low}, {f_high} Hz")
    if method not in ("exact", "quadrature"):
        raise InputError(f"method must be 'exact' or 'quadrature', got {method!r}")
    check_stable(system)
    args = (system.A, system.B, system.C, system.D, 2 * np.pi * f_low, 2 * np.pi * f_high)
    value = _modal_integral(*args) if method == "exact" else None
    if value is None:
        value = _quadrature_integral(*args)
    return np.maximum(value, 0.0) / (2 * np.pi)


def total_variance(system: LinearSystem | Model, velocity_psd: float) -> np.ndarray:
    """Variance over 0-inf of every output for white road velocity ``G_w`` [m^2/s^2/Hz].

    Lyapunov: ``A P + P A' + (G_w / 2) B B' = 0``, variance ``C P C'``; infinite for
    an output with feedthrough (``D != 0``). Solved in balanced coordinates (``scipy.linalg.matrix_balance``: a
    diagonal scaling, exact): a stiff flexible ring's states span ten decades, where Bartels-Stewart unscaled
    loses digits.
    """
    system = as_linear_system(system, "total_variance: system")
    check_stable(system)
    A, (scale, _) = scipy.linalg.matrix_balance(system.A, permute=False, separate=True)
    B = system.B / scale
    P = scipy.linalg.solve_continuous_lyapunov(A, -0.5 * velocity_psd * np.outer(B, B))
    C = system.C * scale
    var = np.einsum("pi,ij,pj->p", C, P, C)
    return np.where(system.D != 0, np.inf, var)


def analytic_band_statistics(
    system: LinearSystem | Model,
    road: RoadRoughness,
    indicators: dict[str, tuple[str, ...]] | None = None,
    bands: dict[str, tuple[float, float]] | None = None,
    noise=(),
) -> BandStatistics:
    """Analytic band RMS values of ``system`` on a random road (``docs/model.md``, "Bands, indicators and comparisons").

    Parameters
    ----------
    system : LinearSystem
        Open or closed loop with outputs including those in ``indicators`` and ``force``.
    road : RoadRoughness
        Level and speed; with ``n_min > 0`` the road velocity is high-passed at ``n_min v``
        exactly as :func:`quartercar.road.white_velocity_road` synthesises it.
    indicators : dict, optional
        Band name -> outputs; default :data:`BAND_INDICATORS`.
    bands : dict, optional
        Band name -> (f_low, f_high) [Hz]; default :data:`BANDS`.
    noise : sequence of (LinearSystem, float), optional
        Further independent white inputs (the LQG's sensor noise): per input, the system from it to the
        same outputs and its one-sided PSD [unit^2/Hz]; their band variances add to the road's.

    Examples
    --------
    >>> from quartercar import build_model
    >>> from quartercar.road import RoadRoughness
    >>> stats = analytic_band_statistics(build_model("lfm").open_loop(), RoadRoughness.from_class("C", 20.0))
    >>> round(stats.value("0-20", "body_acc"), 4)
    1.5619
    """
    system = as_linear_system(system, "analytic_band_statistics: system")
    indicators = indicators or BAND_INDICATORS
    bands = bands or BANDS
    inputs = [(with_road_shape(system, road), road.velocity_psd), *noise]  # independent: variances add
    system = as_linear_system(inputs[0][0], "analytic_band_statistics: system")
    # the road's variance of outputs over [f1, f2]: closed form, or with the tire's enveloping its weighted integral
    road_power = _enveloped_power(system, road) if road.envelope is not None else None

    def closed(s, psd, f1, f2):  # exact, by partial fractions (over 0-inf: the Lyapunov variance)
        return total_variance(s, psd) if np.isinf(f2) else psd * band_integral(s, f1, f2)

    def variance(select, f1, f2, names) -> np.ndarray:
        terms = [closed(select(s, names), psd, f1, f2) for s, psd in inputs[1 if road_power else 0 :]]
        return (road_power(select(system, names), f1, f2) if road_power else 0.0) + sum(terms)

    out = {}
    for band, names in indicators.items():
        if band not in bands:
            raise InputError(f"band '{band}' has no edges; known: {', '.join(bands)}")
        chosen = variance(lambda s, n: s.select(list(n)), *bands[band], names)
        out[band] = {name: float(v) for name, v in zip(names, np.sqrt(chosen))}
    force_rms = 0.0
    if "force" in system.output_names:
        force_rms = float(np.sqrt(variance(lambda s, n: s.select("force"), 0.0, np.inf, ["force"])[0]))
    extra = {}
    if "body_acc" in system.output_names:
        wk = variance(lambda s, n: wk_weighted(s.select("body_acc")), 0.0, np.inf, ["body_acc"])[0]
        extra["body_acc_wk_rms"] = float(np.sqrt(wk))
    settings = {"system": system.name, "method": "analytic", "road": road.to_dict()}
    return BandStatistics(out, force_rms, settings, extra)


def _enveloped_power(shaped: LinearSystem, road: RoadRoughness):
    """``power(system, f1, f2)``: ``G_w int |H(j 2 pi f)|^2 |H_env(f / v)|^2 df`` per output of a system driven by
    the shaped road velocity, by adaptive quadrature (:mod:`.integrate`) with panels at its modes and at the
    envelope's nulls; ``f2 = inf`` means far above every mode (1000 times the fastest, and 100 kHz)."""
    from .integrate import integrate

    def power(system: LinearSystem, f1: float, f2: float) -> np.ndarray:
        values, V = np.linalg.eig(system.A)
        left, right = system.C @ V, np.linalg.solve(V, system.B)
        modes = np.abs(values) / (2 * np.pi)
        top = max(1e5, 1e3 * float(modes.max(initial=1.0))) if np.isinf(f2) else f2
        points = [*modes, *(road.speed_mps * road.envelope.nulls(f1 / road.speed_mps, top / road.speed_mps))]
        if np.isinf(f2):
            points += list(np.geomspace(max(f1, 1e-3), top, 80))

        def integrand(f):
            s = 2j * np.pi * np.asarray(f)
            h = (left[None, :, :] * right[None, None, :] / (s[:, None, None] - values[None, None, :])).sum(-1)
            h = h + system.D[None, :]
            return road.velocity_psd * np.abs(h) ** 2 * road.envelope_gain2(f)[:, None]

        return integrate(integrand, f1, top, [p for p in points if f1 < p < top], 1e-9)

    return power


def with_road_shape(system: LinearSystem | Model, road: RoadRoughness) -> LinearSystem:
    """``system`` driven through the road's first-order high-pass ``s / (s + w_0)``, ``w_0 = 2 pi n_min v``.

    The input of the result is white road velocity of level ``G_w``; unchanged when ``n_min = 0``.
    """
    system = as_linear_system(system, "with_road_shape: system")
    w0 = road.cutoff_rad_s
    if w0 == 0:
        return system
    n = system.A.shape[0]
    # filter state xf' = -w0 xf + w; shaped velocity = w - w0 xf
    A = np.block([[system.A, -w0 * system.B[:, None]], [np.zeros((1, n)), np.array([[-w0]])]])
    B = np.concatenate([system.B, [1.0]])
    C = np.column_stack([system.C, -w0 * system.D])
    return LinearSystem(
        A,
        B,
        C,
        system.D.copy(),
        system.state_names + ("road_high_pass",),
        system.output_names,
        system.dofs,
        system.name,
    )


def wk_weighted(system: LinearSystem | Model) -> LinearSystem:
    """``system`` (one output) followed by the ISO 2631-1 ``W_k`` filter, as one system.

    Its total variance is the exact ``W_k``-weighted RMS^2 of the output.
    """
    system = as_linear_system(system, "wk_weighted: system")
    from ..metrics.spectra import wk_state_space

    if len(system.output_names) != 1:
        raise InputError("wk_weighted needs a single-output system")
    aw, bw, cw, dw = wk_state_space()
    n, m = system.A.shape[0], aw.shape[0]
    c, d = system.C[0], system.D[0]
    A = np.block([[system.A, np.zeros((n, m))], [bw @ c[None, :], aw]])
    B = np.concatenate([system.B, bw[:, 0] * d])
    C = np.concatenate([dw[0, 0] * c, cw[0]])[None, :]
    names = system.state_names + tuple(f"wk_{i}" for i in range(m))
    return LinearSystem(
        A, B, C, np.array([dw[0, 0] * d]), names, (f"{system.output_names[0]}_wk",), system.dofs, system.name
    )


def analytic_psd(
    system: LinearSystem | Model, road: RoadRoughness, frequency_hz: np.ndarray, outputs: list[str] | None = None
) -> dict[str, np.ndarray]:
    """One-sided PSD ``G_w |H(j 2 pi f)|^2`` of each output on the road (with its high-pass) [unit^2/Hz]."""
    system = as_linear_system(system, "analytic_psd: system")
    from .frequency import frequency_response

    shaped = with_road_shape(system, road)
    response = frequency_response(shaped, frequency_hz, outputs=outputs)
    weight = road.velocity_psd * road.envelope_gain2(frequency_hz)  # the tire's enveloping, if any
    return {name: weight * np.abs(h) ** 2 for name, h in response.response.items()}
