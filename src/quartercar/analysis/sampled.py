"""The digital loop, exactly: time-averaged spectra and band statistics of the sampled-data loop without simulation.

``docs/model.md``, "Exact sampled-data analysis". The loop the engine runs (plant stepped exactly at ``h``
with held inputs, a digital controller at ``T = N h`` with its delay ``tau = q T + r h``, the road of the
engine's white-velocity synthesis) is ``N``-periodic at the plant rate; lifted to the control rate it is linear
time-invariant (Bamieh & Pearson 1992; Chen & Francis 1995). Its lifted state is
``S_k = [x(t_k), zeta_k, xi_k, u_(k-1), ..., u_(k-q-1)]`` (plant, road filter, controller, the commands the
delay still holds), its input ``W_k = [e_(kN), ..., e_(kN+N-1), nu_k]`` unit white (the road's driving noise per
plant step and the sensors' noise per sample), and its output the ``N`` plant-rate samples of every output in
the period::

    S_(k+1) = A S_k + B W_k,        Y_k = C S_k + D W_k,        H(z) = D + C (z I - A)^-1 B.

The plant-rate output's time-averaged autocovariance has the PSD (per rad/sample, two-sided)

.. math:: S(\\omega) = \\frac{1}{N} \\left\\| H(e^{jN\\omega})^H \\bar v(\\omega) \\right\\|^2,
          \\quad v_i(\\omega) = e^{-j \\omega i},

and its time-averaged variance, the integral of ``S`` over the whole band, is ``(1/N) sum_i (C P C' + D D')_ii``
with ``P`` the discrete Lyapunov solution of the lifted loop (tested to 1e-8 against the integral). Band
values integrate ``S`` with adaptive Gauss-Kronrod panels seeded at every plant-rate image of the lifted poles
(the lines ``|k f_c +- f_m|``); ``H^H v`` is evaluated through a complex Schur form of ``A`` by back-substitution,
thousands of frequencies at once. The W_k-weighted body acceleration is the variance of the plant with the
ISO 2631-1 filter appended; the RMS force the variance of the ``force`` output.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg

from ..errors import InputError
from ..metrics.bands import BAND_INDICATORS, BANDS, BandStatistics
from ..model.statespace import Model
from .harmonic import HarmonicLoop
from .held import HeldPlant
from .integrate import integrate
from .plant_road import road_filter, road_gain2

__all__ = ["SampledLoop", "sampled_loop", "with_wk_output", "pole_lines_hz", "COHERENCE_BANDS"]

#: The bands in which the wheel-to-body coherence is reported (as the time domain reports it).
COHERENCE_BANDS = ("20-50", "50-500")
#: Relative tolerance of the band integrals (the identity tests hold the spectra themselves to 1e-10).
RTOL = 1e-8


def with_wk_output(plant: Model) -> Model:
    """``plant`` with the ISO 2631-1 ``W_k`` filter driven by its body acceleration: output ``body_acc_wk``.

    The filter is continuous and acts on the continuous body acceleration (force and road held over each step,
    as the engine holds them); its states join the plant's (``wk_0``, ...) and nothing feeds back from them.
    """
    from dataclasses import replace

    from ..metrics.spectra import wk_state_space

    aw, bw, cw, dw = wk_state_space()
    c, d_u, d_w = plant.output("body_acc")
    n, m = plant.n_states, aw.shape[0]
    A = np.block([[plant.A, np.zeros((n, m))], [np.outer(bw[:, 0], c), aw]])
    row = np.concatenate([dw[0, 0] * c, cw[0]])
    return replace(
        plant,
        A=A,
        B_u=np.concatenate([plant.B_u, bw[:, 0] * d_u]),
        B_w=np.concatenate([plant.B_w, bw[:, 0] * d_w]),
        C=np.vstack([np.hstack([plant.C, np.zeros((plant.C.shape[0], m))]), row]),
        D_u=np.concatenate([plant.D_u, [dw[0, 0] * d_u]]),
        D_w=np.concatenate([plant.D_w, [dw[0, 0] * d_w]]),
        state_names=plant.state_names + tuple(f"wk_{i}" for i in range(m)),
        output_names=plant.output_names + ("body_acc_wk",),
    )


@dataclass
class SampledLoop:
    """The digital loop lifted to the control rate (see the module docstring).

    Attributes
    ----------
    A, B : ndarray
        Lifted transition ``(n_S, n_S)`` and input ``(n_S, N + n_m)`` maps.
    C : dict
        Output name -> ``(N, n_S)``: the output at the ``N`` plant steps of a period from the lifted state.
    road : dict
        Output name -> ``(N,)``: the lower-triangular Toeplitz direct map from the period's road noise
        (entry ``d``: from ``e_(kN+l)`` to the output ``d`` steps later).
    noise : dict
        Output name -> ``(N, n_m)``: the direct map from the sensors' noise.
    steps, step_s : int, float
        ``N`` and the plant step ``h`` [s].
    state_names : tuple of str
    sensor_noise_rms : ndarray, shape (n_m,)
        The noise of each sensor's sample [sensor unit] (``W_k``'s last ``n_m`` entries, unit white, times these).
    """

    A: np.ndarray
    B: np.ndarray
    C: dict
    road: dict
    noise: dict
    steps: int
    step_s: float
    state_names: tuple[str, ...]
    held: HeldPlant | None = None
    command: tuple[np.ndarray, np.ndarray] | None = None  # (U_S, U_W): c_k = U_S S_k + U_W W_k
    harmonic: HarmonicLoop | None = None  # a road of another spectral shape (the tire's enveloping)
    sensor_noise_rms: np.ndarray = field(default_factory=lambda: np.zeros(0))

    def __post_init__(self) -> None:
        # The lifted state mixes metres, newtons and filter states: balance it (a diagonal similarity, which leaves
        # every transfer unchanged) before anything is factored; unbalanced, the Schur form loses 0.1 % near a
        # slow estimator mode.
        _, (scale, _) = scipy.linalg.matrix_balance(self.A, permute=False, separate=True)
        self.A = self.A * scale[None, :] / scale[:, None]
        self.B = self.B / scale[:, None]
        self.C = {name: rows * scale[None, :] for name, rows in self.C.items()}
        self._scaling = scale
        if self.command is not None:
            self.command = (self.command[0] * scale, self.command[1])
        self._check_stable()
        self._solver: tuple | None = None
        self._inverse: np.ndarray | None = None
        self._covariance: np.ndarray | None = None
        # the analysed record (decimate): every q-th plant step; the kept steps of a period are `spacing` apart, and
        # a record slower than the control rate keeps one period in `folds` (its spectrum folds that many images)
        self._every, self._spacing, self._folds, self._filtered = 1, 1, 1, False
        self._taps: tuple[np.ndarray, np.ndarray] | None = None  # (shifts s, weights b_(c+s-i)) of a decimated record

    @property
    def nyquist_hz(self) -> float:
        """The Nyquist frequency of the analysed record [Hz]."""
        return 0.5 / (self._every * self.step_s)

    @property
    def _scale(self) -> float:
        """From ``|g|^2`` to the one-sided PSD per Hz: ``2 p^2 h / N`` (``N / p`` kept steps, ``p h`` apart)."""
        return 2.0 * self._spacing**2 * self.step_s / self.steps

    def decimate(self, rate_hz: float, anti_alias: bool = True) -> SampledLoop:
        """The loop seen through the record that :meth:`SimulationResult.decimate(rate_hz, anti_alias)
        <quartercar.engine.SimulationResult.decimate>` makes: every ``q``-th plant step kept
        (``q = f_s / rate_hz``), after the zero-phase FIR of ``anti_alias_taps`` (``quartercar.engine.result``) with
        ``anti_alias``. ``q`` must divide the ``N`` steps of a control period (a rate that is a multiple of the
        control rate), so the same phases are kept in every period. The copy's PSDs, band values, variances and
        coherences are those of that record, exactly (what it folds included); the lifted loop is shared.

        Raises
        ------
        InputError
            For a rate that does not divide the plant rate or whose step does not divide the control period.
        """
        import copy

        from ..engine.result import anti_alias_taps

        N = self.steps
        factor = 1.0 / (rate_hz * self.step_s) if rate_hz > 0 else 0.0
        q = int(round(factor))
        if q < 1 or abs(factor - q) > 1e-9 * factor or (N % q and q % N):
            fs, fc = 1.0 / self.step_s, 1.0 / (N * self.step_s)
            raise InputError(
                f"an exact record at {rate_hz:g} Hz needs a rate that divides the plant rate {fs:g} Hz and that "
                f"divides, or is a multiple of, the control rate {fc:g} Hz"
            )
        out = copy.copy(self)
        b = anti_alias_taps(q) if anti_alias and q > 1 else np.ones(1)
        c = (b.size - 1) // 2
        spacing = min(q, N)  # the kept steps of a period; below the control rate, phase 0 of every (q/N)-th period
        shifts = np.arange(-(c // spacing) * spacing, N + c, spacing)
        index = c + shifts[:, None] - np.arange(N)[None, :]  # b_(c+s-i)
        weights = np.where((index >= 0) & (index < b.size), b[np.clip(index, 0, b.size - 1)], 0.0)
        out._every, out._spacing, out._folds, out._filtered = q, spacing, max(q // N, 1), b.size > 1
        out._taps = (shifts, weights) if q > 1 else None
        return out

    # -- stability ------------------------------------------------------------------------------------------------
    def _check_stable(self) -> None:
        values, vectors = np.linalg.eig(self.A)
        worst = int(np.argmax(np.abs(values)))
        radius = float(abs(values[worst]))
        if radius >= 1.0:
            mode = self.state_names[int(np.argmax(np.abs(vectors[:, worst])))]
            z = values[worst]
            raise InputError(
                f"the sampled loop is unstable: spectral radius {radius:.6f} >= 1 (discrete pole "
                f"{z.real:.6f}{z.imag:+.6f}j at the control rate, growing x{radius:.4g} per period), the mode "
                f"mostly in {mode}; raise the control rate, reduce the delay or the gains"
            )
        self.poles = values

    # -- variances ------------------------------------------------------------------------------------------------
    def _direct(self, name: str) -> np.ndarray:
        """The full direct map ``(N, N + n_m)`` of an output from ``W_k``."""
        t = self.road[name]
        N = self.steps
        lag = np.arange(N)[:, None] - np.arange(N)[None, :]
        road = np.where(lag >= 0, t[np.clip(lag, 0, None)], 0.0)
        return np.hstack([road, self.noise[name]])

    def variance(self, name: str) -> float:
        """Time-averaged variance of an output over the period [unit^2] (exact: the lifted Lyapunov solution, over
        the steps the record keeps; through an anti-alias filter, the integral of the record's PSD)."""
        if self._filtered or self.harmonic is not None:
            return float(self.band_power([name], 0.0, self.nyquist_hz)[0])
        if self._covariance is None:
            self._covariance = _lyapunov(self.A, self.B @ self.B.T)
        kept = slice(None, None, self._spacing)
        C, D, P = self.C[name][kept], self._direct(name)[kept], self._covariance
        return float((np.einsum("ij,jk,ik->", C, P, C) + np.sum(D * D)) / C.shape[0])

    def objective(self, weights=None) -> float:
        """The unified objective on the loop that runs: the time-averaged ``body_acc^2 + rho_1 susp_defl^2 + rho_2
        tire_defl^2 + rho_3 body_vel^2 + rho_4 hub_vel^2`` [(m/s^2)^2] (``weights`` an
        :class:`~quartercar.specs.controllers.LqrWeights`, default ``(40, 100, 40, 16)``; the loop must have those
        outputs: ``case.sampled(outputs=[...])``). Exact: the lifted Lyapunov variances."""
        from ..specs.controllers import DEFAULT_WEIGHTS

        terms = (weights or DEFAULT_WEIGHTS).output_weights()
        missing = [name for name in terms if name not in self.C]
        if missing:
            raise InputError(f"the sampled loop was lifted without {missing}: case.sampled(outputs={missing})")
        return sum(w * self.variance(name) for name, w in terms.items())

    # -- spectra --------------------------------------------------------------------------------------------------
    def _phases(self, frequency_hz) -> tuple[np.ndarray, np.ndarray]:
        """``(u, conj(z))`` at the frequencies: the weights ``u`` ``(F, N)`` of the period's ``N`` steps in the
        analysed record, and ``e^{-j N w}``. For the plant-rate record ``u_i = e^{j w i}`` (products, not ``N``
        exponentials each); for a decimated one (:meth:`decimate`) ``u_i = sum_s b_(c+s-i) e^{j w s}`` over the kept
        steps ``s`` (multiples of ``q``) with the record's zero-phase taps ``b`` (centre ``c``)."""
        omega = 2 * math.pi * np.asarray(frequency_hz, dtype=float) * self.step_s
        zbar = np.exp(-1j * self.steps * omega)
        if self._taps is not None:
            shifts, weights = self._taps
            return np.exp(1j * np.outer(omega, shifts)) @ weights, zbar
        step = np.exp(1j * omega)
        u = np.empty((omega.size, self.steps), dtype=complex)
        u[:, 0] = 1.0
        if self.steps > 1:
            np.cumprod(np.broadcast_to(step[:, None], (omega.size, self.steps - 1)), axis=1, out=u[:, 1:])
        return u, zbar

    def _resolvent(self) -> tuple:
        """How ``(conj(z) I - A')^-1`` is applied: ``("modal", lambda, W^-T, W' B)`` with the eigenvectors ``W`` of
        ``A'`` when they are well conditioned (one division per mode and frequency), else ``("schur", T, conj(Z),
        Z' B)`` with ``A' = Z T Z^H`` (a back-substitution: exact for any ``A``, ``n`` times slower)."""
        if self._solver is None:
            values, W = np.linalg.eig(self.A.T)
            if np.linalg.cond(W) < 1e6:
                self._solver = ("modal", values, np.linalg.inv(W).T, W.T @ self.B)
            else:
                T, Z = scipy.linalg.schur(self.A.T, output="complex")
                self._solver = ("schur", T, np.conj(Z), Z.T @ self.B)
        return self._solver

    def _responses(self, names: Sequence[str], u: np.ndarray, zbar: np.ndarray) -> np.ndarray:
        """``g = H(e^{jN w})^H u`` of the outputs, ``(K, F, N + n_m)`` (its squared norm is the PSD over
        :attr:`_scale`), for all of them at once."""
        kind, T, left, right = self._resolvent()
        N = self.steps
        rows = np.stack([self.C[name] for name in names], axis=1) @ left  # (N, K, n)
        b = np.tensordot(u, rows, axes=(1, 0))  # (F, K, n): the right-hand side C' u in the modal or Schur basis
        if kind == "modal":
            x = b / (zbar[:, None, None] - T[None, None, :])
        else:
            x = np.empty_like(b)
            pivots = (zbar[:, None] - np.diag(T)[None, :])[:, None, :]  # (F, 1, n)
            for i in range(T.shape[0] - 1, -1, -1):  # (conj(z) I - T) x = b, T upper triangular
                x[:, :, i] = (b[:, :, i] + x[:, :, i + 1 :] @ T[i, i + 1 :]) / pivots[:, :, i]
        g = np.moveaxis(x @ right, 1, 0)  # (K, F, N + n_m)
        for k, name in enumerate(names):
            if self._taps is None:  # u_i = e^{j w i}: sum_{d <= m} e^{j w d} t_d, a running sum
                partial = np.cumsum(u * self.road[name][None, :], axis=1)
                g[k, :, :N] += u * partial[:, ::-1]
                g[k, :, N:] += u @ self.noise[name]
            else:
                g[k] += u @ self._direct(name)
        return g

    def _command_spectra(self, omega: np.ndarray, road: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(S_c, sigma)`` of the lifted command at ``omega`` (:mod:`.held`): with ``q = U_S (z I - A)^-1``
        (``z = e^{jNw}``, through the modal or the Schur form), ``T_c = q B + U_W``, ``S_c = |T_c|^2`` by its Gram
        terms and ``sigma = q (B_road v)`` from the plant-rate geometric sum ``road``."""
        kind, T, left, _ = self._resolvent()
        u_s, u_w = self.command  # type: ignore[misc]
        z = np.exp(1j * self.steps * omega)
        if kind == "modal":  # A' = W diag(lambda) W^-1, left = W^-T: A = left diag(lambda) left^-1
            if self._inverse is None:
                self._inverse = np.linalg.inv(left)
            q = ((u_s @ left)[None, :] / (z[:, None] - T[None, :])) @ self._inverse
        else:  # A' = Z T Z^H, left = conj(Z): q' = Z (z I - T)^-1 Z^H U_S'
            b = np.broadcast_to(u_s @ left, (z.size, T.shape[0]))
            x = np.empty(b.shape, dtype=complex)
            for i in range(T.shape[0] - 1, -1, -1):
                x[:, i] = (b[:, i] + x[:, i + 1 :] @ T[i, i + 1 :]) / (z - T[i, i])
            q = x @ np.conj(left).T
        gram, cross = self.B @ self.B.T, self.B @ u_w
        s_c = np.sum((q @ gram) * np.conj(q), axis=1).real + 2 * (q @ cross).real + float(u_w @ u_w)
        n_x = road.shape[1]  # B_road v lives on the plant's (balanced) states
        return s_c, np.einsum("fi,fi->f", q[:, :n_x], road / self._scaling[None, :n_x])

    def _harmonic_spectra(self, names: Sequence[str], frequency_hz) -> Callable | None:
        """The harmonic form's ``pair`` (:mod:`.harmonic`) for a road of another spectral shape, else None."""
        if self.harmonic is None:
            return None
        if self._every != 1:
            raise InputError("a decimated record of an enveloped random road is not built; analyse the plant rate")
        return self.harmonic.pair_function(names, 2 * math.pi * np.asarray(frequency_hz, dtype=float) * self.step_s)

    def _held_spectra(self, names: Sequence[str], frequency_hz) -> Callable | None:
        """``pair(i, j) = N sum_l a_l^(i) conj(a_l^(j))`` of the outputs ``names`` from the plant-rate transfers
        (:mod:`.held`), ``(F,)`` each; None when only the lifted responses can do it (a decimated record, an
        ill-conditioned lifted loop)."""
        if self._taps is not None or self._folds != 1 or self.held is None or self.command is None:
            return None
        omega = 2 * math.pi * np.asarray(frequency_hz, dtype=float) * self.step_s
        e, p, road = self.held.transfers(names, omega)
        s_c, sigma = self._command_spectra(omega, road)
        N = self.steps

        def pair(i: int, j: int) -> np.ndarray:
            return (
                N * e[i] * np.conj(e[j])
                + e[i] * np.conj(p[j] * sigma)
                + p[i] * sigma * np.conj(e[j])
                + p[i] * np.conj(p[j]) * s_c
            )

        return pair

    def _folded(self, names: Sequence[str], frequency_hz) -> list[np.ndarray]:
        """The responses at ``f + l R`` for the record's ``folds`` images (``R`` its rate; one image but for a
        record slower than the control rate)."""
        f = np.asarray(frequency_hz, dtype=float)
        rate = 2.0 * self.nyquist_hz
        return [self._responses(names, *self._phases(f + fold * rate)) for fold in range(self._folds)]

    def psd(self, names: Sequence[str], frequency_hz) -> np.ndarray:
        """One-sided time-averaged PSDs of the outputs ``names`` at ``frequency_hz`` [unit^2/Hz], ``(K, F)``."""
        harmonic = self._harmonic_spectra(names, frequency_hz)
        if harmonic is not None:
            return 2.0 * self.step_s * np.array([harmonic(k, k).real for k in range(len(names))])
        held = self._held_spectra(names, frequency_hz)
        if held is not None:
            return self._scale * np.array([held(k, k).real for k in range(len(names))])
        return self._scale * sum(
            np.einsum("kfw,kfw->kf", g.real, g.real) + np.einsum("kfw,kfw->kf", g.imag, g.imag)
            for g in self._folded(names, frequency_hz)
        )

    def spectral_matrix(self, names: Sequence[str], frequency_hz) -> np.ndarray:
        """The one-sided time-averaged cross-spectral matrix of the outputs ``names`` [unit_i unit_j/Hz], ``(F, K, K)``:
        ``G_ij = E[conj(Y_i) Y_j]`` (Hermitian; its diagonal is :meth:`psd`). The lifted loop's every input (the road
        noise of each plant step, the sensors' noise) is independent, so what is folded from other frequencies adds
        power but not coherence."""
        K = len(names)
        pair = self._harmonic_spectra(names, frequency_hz)
        scale = 2.0 * self.step_s
        if pair is None:
            pair, scale = self._held_spectra(names, frequency_hz), self._scale
        if pair is not None:
            f = np.asarray(frequency_hz, dtype=float)
            out = np.empty((f.size, K, K), dtype=complex)
            for i in range(K):
                for j in range(i, K):
                    out[:, i, j] = scale * pair(j, i)
                    out[:, j, i] = np.conj(out[:, i, j])
                out[:, i, i] = out[:, i, i].real
            return out
        return self._scale * sum(np.einsum("kfw,lfw->fkl", g, np.conj(g)) for g in self._folded(names, frequency_hz))

    def cross_psd(self, a: str, b: str, frequency_hz) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(G_aa, G_bb, G_ab)``: the one-sided auto- and cross-spectra of two outputs [unit^2/Hz]."""
        m = self.spectral_matrix([a, b], frequency_hz)
        return m[:, 0, 0].real, m[:, 1, 1].real, m[:, 0, 1]

    def lines_hz(self, f_low: float, f_high: float, slow: float = 0.2) -> np.ndarray:
        """Plant-rate frequencies [Hz] in ``[f_low, f_high]`` of the lifted poles' images (``pole_lines_hz``)."""
        return pole_lines_hz(self.poles, self.steps, self.step_s, f_low, f_high, slow, self._folds)

    def band_power(self, names: Sequence[str], f_low: float, f_high: float) -> np.ndarray:
        """The integrals of the outputs' PSDs over ``[f_low, f_high]`` [unit^2] (adaptive, relative 1e-10)."""
        return integrate(lambda f: self.psd(names, f).T, f_low, f_high, self.lines_hz(f_low, f_high), RTOL)

    def coherence(self, a: str, b: str, f_low: float, f_high: float) -> float:
        """The mean over ``[f_low, f_high]`` of the magnitude-squared coherence of two outputs (exact spectra)."""

        def c(f):
            gaa, gbb, gab = self.cross_psd(a, b, f)
            with np.errstate(invalid="ignore", divide="ignore"):
                return np.nan_to_num(np.abs(gab) ** 2 / (gaa * gbb))[:, None]

        lines = self.lines_hz(f_low, f_high)
        return float(integrate(c, f_low, f_high, lines, 1e-8)[0] / (f_high - f_low))

    def statistics(
        self, indicators=None, bands=None, settings: dict | None = None, coherence: bool = True
    ) -> BandStatistics:
        """Band RMS values, RMS force, W_k comfort and (``coherence``) the wheel-to-body coherence per band (exact)."""
        indicators = indicators or BAND_INDICATORS
        bands = bands or BANDS
        out = {}
        for band, names in indicators.items():
            f1, f2 = bands[band]
            if f2 > self.nyquist_hz * (1 + 1e-12):
                raise InputError(
                    f"band {band} Hz reaches above the Nyquist frequency {self.nyquist_hz:g} Hz of the record"
                )
            out[band] = {n: float(np.sqrt(max(v, 0.0))) for n, v in zip(names, self.band_power(list(names), f1, f2))}
        extra: dict = {}
        if self._every > 1 and "body_acc" in self.C:  # as the time domain weighs a record's PSD
            from ..metrics.spectra import wk_weighting

            def weighted(f):
                return (self.psd(["body_acc"], f)[0] * wk_weighting(f) ** 2)[:, None]

            top = self.nyquist_hz
            extra["body_acc_wk_rms"] = math.sqrt(integrate(weighted, 0.0, top, self.lines_hz(0.0, top), RTOL)[0])
        elif "body_acc_wk" in self.C:
            extra["body_acc_wk_rms"] = math.sqrt(self.variance("body_acc_wk"))
        if coherence and "wheel_acc" in self.C and "body_acc" in self.C:
            for band in COHERENCE_BANDS:
                if band in bands:
                    extra[f"coherence {band}"] = self.coherence("wheel_acc", "body_acc", *bands[band])
        force = math.sqrt(self.variance("force")) if "force" in self.C else 0.0
        return BandStatistics(out, force, dict(settings or {}), extra)


def pole_lines_hz(
    poles, steps: int, step_s: float, f_low: float, f_high: float, slow: float = 0.2, folds: int = 1
) -> np.ndarray:
    """Plant-rate frequencies [Hz] in ``[f_low, f_high]`` of the images of a lifted loop's poles ``z`` (per period of
    ``steps`` plant steps of ``step_s``): where the spectra peak (the lines ``|k f_c +- f_m|``). Poles with ``|z| <
    slow``, and those whose peaks are broader than a tenth of the images' spacing, need no breakpoint: the adaptive
    panels resolve them; ``folds``: a record slower than the control rate, one period in ``folds`` kept."""
    N, h = steps, step_s
    period = 2 * math.pi / (N * folds)  # the images' spacing: the control rate, or a slower record's
    points: list[float] = []
    for z in poles:
        r = abs(z)
        if r < slow or -math.log(r) / N > 0.1 * period:
            continue
        base = math.atan2(z.imag, z.real) / N
        k0 = math.floor((2 * math.pi * f_low * h - base) / period) - 1
        k1 = math.ceil((2 * math.pi * f_high * h - base) / period) + 1
        points.extend(abs(base + k * period) for k in range(k0, k1 + 1))
    f = np.array(points) / (2 * math.pi * h)
    return np.unique(f[(f > f_low) & (f < f_high)])


def _lyapunov(A: np.ndarray, Q: np.ndarray) -> np.ndarray:
    """``P = A P A' + Q = sum_k A^k Q A'^k`` by doubling (Smith's method): ``P <- P + A P A'``, ``A <- A^2``.

    Why not :func:`scipy.linalg.solve_discrete_lyapunov`: the lifted loop mixes a road-filter pole and an
    estimator mode within 1e-5 of the unit circle with fast ones, and the bilinear solver then leaves relative
    residuals of 1e-7 (a 1 % error in an LQG's force variance). The doubling sums positive terms: it is as
    accurate as the products, and ``2^k`` periods are summed after ``k`` steps (60 steps cover any pole with
    ``1 - |z| > 1e-17``).
    """
    P, Ak = Q.copy(), A.copy()
    for _ in range(64):
        P = P + Ak @ P @ Ak.T
        Ak = Ak @ Ak
        if not np.abs(Ak).max() > 1e-18:  # also ends on an underflow to 0
            break
    return 0.5 * (P + P.T)


def sampled_loop(plant: Model, law, loop, roughness, outputs: Sequence[str]) -> SampledLoop:
    """Lift the digital loop of ``plant`` under the discrete ``law``
    (a ``DiscreteController`` (``quartercar.control.discrete``)) at ``loop``'s rates and delay on the random road
    ``roughness``, for ``outputs``.

    ``"body_acc_wk"`` among ``outputs`` appends the W_k filter (``with_wk_output``).
    """
    from ..engine.lifted import discretize_cached

    if "body_acc_wk" in outputs:
        plant = with_wk_output(plant)
    for name in outputs:
        if name not in plant.output_names:
            raise InputError(f"output '{name}' is not an output of model '{plant.name}'")
    h, N = loop.plant_step_s, loop.steps_per_period
    q, r = loop.delay_steps // N, loop.delay_steps % N
    phi, gamma = discretize_cached(plant.A, np.column_stack([plant.B_u, plant.B_w]), h)
    g_u, g_w = gamma[:, 0], gamma[:, 1]
    n = plant.n_states
    road = road_filter(roughness, h)
    if road is None:
        n_x = n
        Phi, G_u, G_e = phi, g_u, g_w * math.sqrt(roughness.velocity_psd / 2.0 / h)
        C_x, D_e_scale, c_r = plant.C, math.sqrt(roughness.velocity_psd / 2.0 / h), None
    else:
        a, s, c_r, d_r = road
        n_x = n + 1
        Phi = np.zeros((n_x, n_x))
        Phi[:n, :n], Phi[:n, n], Phi[n, n] = phi, g_w * c_r, a
        G_u = np.concatenate([g_u, [0.0]])
        G_e = np.concatenate([g_w * d_r, [s]])
        C_x, D_e_scale = np.column_stack([plant.C, plant.D_w * c_r]), d_r
    powers = np.empty((N + 1, n_x, n_x))
    powers[0] = np.eye(n_x)
    for m in range(N):
        np.matmul(powers[m], Phi, out=powers[m + 1])
    P_u, P_e = powers[:N] @ G_u, powers[:N] @ G_e  # P_u[m] = Phi^m Gamma_u
    # the controller: measurements on the plant's states (not the road filter's or W_k's)
    M_x = np.zeros((law.measured_states.shape[0], n_x))
    M_x[:, :n] = law.on(plant.state_names)
    n_c, n_m = law.n_states, M_x.shape[0]
    n_s = n_x + n_c + q + 1
    x_, c_, h_ = slice(0, n_x), slice(n_x, n_x + n_c), n_x + n_c  # h_ + j - 1: u_(k-j), j = 1 .. q+1
    n_w = N + n_m
    M_S = np.zeros((n_m, n_s))
    M_S[:, x_] = M_x
    M_S[:, h_ + q] += law.measured_command  # u_(k-q-1), in force at the sample
    sigma = np.diag(law.noise_rms)
    U_S = law.D @ M_S  # u_k = C_c xi_k + D_c m_k
    U_S[c_] += law.C
    U_W = np.zeros(n_w)
    U_W[N:] = law.D @ sigma
    old_S, old_W = np.eye(n_s)[h_ + q], np.zeros(n_w)
    new_S, new_W = (np.eye(n_s)[h_ + q - 1], np.zeros(n_w)) if q else (U_S, U_W)
    g_old = P_u[N - 1 - np.arange(r)].sum(axis=0) if r else np.zeros(n_x)
    g_new = P_u[N - 1 - np.arange(r, N)].sum(axis=0)
    A = np.zeros((n_s, n_s))
    B = np.zeros((n_s, n_w))
    A[x_, x_] = powers[N]
    A[x_] += np.outer(g_old, old_S) + np.outer(g_new, new_S)
    B[x_] += np.outer(g_new, new_W)
    B[x_, :N] += P_e[::-1].T  # column l: Phi^(N-1-l) Gamma_e
    A[c_] = law.A @ np.eye(n_s)[c_] + law.B @ M_S
    B[c_, N:] = law.B @ sigma
    A[h_], B[h_] = U_S, U_W  # the history shifts: u_k, u_(k-1), ...
    for j in range(1, q + 1):
        A[h_ + j, h_ + j - 1] = 1.0
    names = (
        tuple(plant.state_names)
        + (("road_filter",) if road is not None else ())
        + tuple(f"controller_{i}" for i in range(n_c))
        + tuple(f"command_{j}_periods_ago" for j in range(1, q + 2))
    )
    C, road_maps, noise_maps, held = {}, {}, {}, {}
    i = np.arange(N)
    for name in outputs:
        k = plant.output_names.index(name)
        c, d_u = C_x[k], plant.D_u[k]
        d_e = plant.D_w[k] * D_e_scale
        held[name] = (c, d_u, d_e)
        cp = np.concatenate([[0.0], np.cumsum(P_u @ c)])  # cp[m] = sum_{j<m} c Phi^j Gamma_u
        on_old = cp[i] - cp[i - np.minimum(i, r)] + np.where(i < r, d_u, 0.0)
        on_new = cp[np.maximum(i - r, 0)] + np.where(i >= r, d_u, 0.0)
        rows = (c @ powers[:N]) @ np.eye(n_x, n_s)  # c Phi^i
        C[name] = rows + np.outer(on_old, old_S) + np.outer(on_new, new_S)
        road_maps[name] = np.concatenate([[d_e], (P_e @ c)[: N - 1]])
        noise_maps[name] = np.outer(on_new, new_W[N:]) + np.outer(on_old, old_W[N:])
    plant_rate = HeldPlant(Phi, powers[N], G_u, G_e, held, N, q * N + r)
    harmonic = None
    if roughness.envelope is not None:  # a road of another spectral shape: the harmonic form
        index = {name: plant.output_names.index(name) for name in outputs}
        rows = {name: (plant.C[k], plant.D_u[k], plant.D_w[k]) for name, k in index.items()}
        gain2 = road_gain2(roughness, h)
        harmonic = HarmonicLoop(phi, g_u, g_w, rows, law, law.on(plant.state_names), N, q * N + r, q, gain2)
    return SampledLoop(
        A, B, C, road_maps, noise_maps, N, h, names, plant_rate, (U_S, U_W), harmonic, np.asarray(law.noise_rms, float)
    )
