"""From the strut top to the driver's ear: the interior noise of a case in dB(A), per band and 1/3-octave, and what
road-noise cancellation (RNC) can take away (``docs/model.md``, "At the ear").

The pressure at the ear is the mount force (``mount_force``: what the strut transmits into the body) through the
vehicle's noise transfer function, ``G_pp(f) = |NTF(f)|^2 G_FF(f)``. The RNC's references (wheel or body
accelerometers, each with its own white noise) and the mount force form one cross-spectral matrix; its multiple
coherence ``gamma^2`` gives the residual after an ideal (Wiener) canceller, ``G_pp (1 - gamma^2)``. Three ways to the
matrix, as :meth:`~quartercar.case.Case.bands` has them:

* ``continuous``: the continuous loop's transfers (with the LQG's sensor noise as further inputs);
* ``sampled``: the time-averaged cross-spectra of the lifted digital loop, so that the lines folded from other
  frequencies (``|k f_c +- f|``) count as the incoherent power they are;
* ``time``: Welch estimates of a simulation (nonlinear loops: semi-active switching, limits), the references' noise
  added to the recorded signals.

Levels over a band are integrals of the exact spectra (adaptive, with panels at the loop's lines and modes and the
NTF file's points), or of the Welch estimate over its bins. Beside the ideal canceller's bound stands the causal one
of a canceller at ``[noise] rnc_rate_hz`` that must act ``[noise] latency_s`` early (``quartercar.studies.rnc``).
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from ..acoustics.causal import SpectralFactorError
from ..acoustics.coherence import attainable_attenuation_db, multiple_coherence
from ..acoustics.levels import a_weighting_gain2, third_octave_bands
from ..acoustics.ntf import NoiseTransfer, load_ntf
from ..errors import InputError
from ..metrics.bands import BANDS, NOISE_METRICS
from .noise_levels import (
    OVERALL_HZ,
    band_levels,
    band_metrics,
    bin_pieces,
    default_reference_noise,
    exact_pieces,
    noisy_record,
)
from .rnc import LATENCIES_MS, causal_excess_of, exact_causal_excess, welch_grid

if TYPE_CHECKING:
    from ..case import Case
    from .car_noise_result import CarInteriorNoise

__all__ = [
    "InteriorNoise",
    "interior_noise",
    "run_at_the_ear",
    "default_reference_noise",
    "noise_outputs",
    "band_metrics",
    "OVERALL_HZ",
    "NOISE_METRICS",
    "TARGET",
]

#: The signal the NTF carries to the ear.
TARGET = "mount_force"
_RTOL = 1e-7
_COLUMNS = ("pressure", "pressure_a", "residual", "residual_a", "force")


def noise_outputs(case: Case) -> list[str]:
    """The outputs the sound at the ear of ``case`` reads: its references and the mount force (the car's: every
    candidate, the ECS's sensors and the NTF's mounts' forces)."""
    if case.is_car:
        from .car_noise import car_signals

        return car_signals(case)
    return [*case.noise.reference_names(car=False), TARGET]


@dataclass
class InteriorNoise:
    """The sound at the ear of one case, and what RNC can cancel.

    Attributes
    ----------
    bands : dict
        Per quartercar band and ``"0-500"`` (overall): ``LZ_dB`` and ``LA_dBA`` [dB re 20 uPa], ``residual_LA_dBA``
        (after an ideal RNC), ``rnc_dBA`` (the attainable A-weighted reduction [dB]), ``mount_force_rms_N`` and
        ``ntf_coverage`` (the fraction of the band the NTF file covers).
    third_octaves : list of dict
        Per 1/3-octave band (IEC 61260-1, nominal 10-500 Hz): ``nominal_hz``, ``lower_hz``, ``upper_hz``, the same
        levels and ``rnc_dB`` (unweighted attainable reduction in the band).
    frequency_hz, force_psd, pressure_psd, residual_psd, coherence : ndarray
        The spectra on a grid (1-500 Hz, or the Welch bins): mount force [N^2/Hz], pressure and residual [Pa^2/Hz],
        multiple coherence [-].
    causal : dict
        The causal bound's settings (``rate_hz``, ``latency_ms``, ``ntf_phase``, ``transport_delay_ms``, the spectral
        factor and its accuracy, the grid) and ``latency_table``: per latency of ``quartercar.studies.rnc.LATENCIES_MS``
        the overall (0-500 Hz) ``rnc_causal_dBA`` and ``rnc_causal_dB`` beside ``rnc_dBA``, and the canceller's
        whole-band reduction; ``note`` says why a bound is missing.
    settings : dict
        Case, method, references and their noise densities, the NTF.
    """

    bands: dict
    third_octaves: list
    frequency_hz: np.ndarray
    force_psd: np.ndarray
    pressure_psd: np.ndarray
    residual_psd: np.ndarray
    coherence: np.ndarray
    causal: dict
    settings: dict = field(default_factory=dict)

    def attenuation_db(self) -> np.ndarray:
        """The attainable attenuation spectrum ``-10 log10(1 - gamma^2)`` [dB] on ``frequency_hz``."""
        return attainable_attenuation_db(self.coherence)

    def metrics(self) -> dict[str, float]:
        """``{"LA 0-500": dB(A), "LA 50-500": ..., "LZ 0-20": dB, "RNC 0-500": dB(A) (the A-weighted reduction), "RNC
        causal 0-500": dB(A) (the causal bound at the case's latency), ...}``
        (:data:`~quartercar.metrics.NOISE_METRICS`)."""
        return band_metrics(self.bands)

    def to_dict(self) -> dict:
        units = {
            "LZ_dB": "dB re 20 uPa",
            "LA_dBA": "dB(A)",
            "residual_LA_dBA": "dB(A)",
            "rnc_dBA": "dB",
            "rnc_dB": "dB",
        }
        return {
            "units": {**units, "mount_force_rms_N": "N", "ntf_coverage": "-"},
            "bands": self.bands,
            "third_octaves": self.third_octaves,
            "causal": self.causal,
            "settings": self.settings,
        }

    def _repr_html_(self) -> str:
        import pandas as pd

        from .._html import frame_html

        frame = pd.DataFrame(self.bands).T.drop(columns="rnc_dB")
        frame.index.name = "band [Hz]"
        return frame_html(frame, f"at the ear: {self.settings['case']} ({self.settings['method']})")

    def spectrum_frame(self):
        """The spectra as a :class:`pandas.DataFrame` indexed by ``frequency_hz``."""
        import pandas as pd

        return pd.DataFrame(
            {
                "mount_force_psd_n2_per_hz": self.force_psd,
                "pressure_psd_pa2_per_hz": self.pressure_psd,
                "residual_psd_pa2_per_hz": self.residual_psd,
                "coherence": self.coherence,
                "attainable_attenuation_db": self.attenuation_db(),
            },
            index=pd.Index(self.frequency_hz, name="frequency_hz"),
        )

    def third_octave_frame(self):
        """The 1/3-octave levels as a :class:`pandas.DataFrame` indexed by the nominal frequency [Hz]."""
        import pandas as pd

        return pd.DataFrame(self.third_octaves).set_index("nominal_hz")


def _ntf_of(case: Case, ntf) -> NoiseTransfer:
    if isinstance(ntf, NoiseTransfer):
        return ntf
    path = ntf if ntf is not None else case.noise.ntf
    if path is None:
        raise InputError(
            "the sound at the ear needs a noise transfer function: [noise] ntf = 'file.csv' (or --ntf FILE); "
            "a synthetic example: quartercar.acoustics.EXAMPLE_NTF"
        )
    from pathlib import Path

    path = Path(path)
    if not path.is_absolute() and case.base_dir is not None:
        path = Path(case.base_dir) / path
    if not path.is_file():
        return load_ntf(path)  # its error names the file
    return _read_ntf(str(path), path.stat().st_mtime_ns)


@functools.lru_cache(maxsize=16)
def _read_ntf(path: str, modified_ns: int) -> NoiseTransfer:
    """An NTF file read once per process while it is unchanged (a sweep or a Sobol study asks for it per case)."""
    return load_ntf(path)


def _at_mount(case: Case, name: str) -> str:
    """A corner's signal, on the car the front-left corner's (its mount until the ear takes all four)."""
    return f"fl_{name}" if case.is_car and not name.startswith(("fl_", "fr_", "rl_", "rr_")) else name


def _references(case: Case, shared: dict[str, int] | None = None) -> tuple[list[str], np.ndarray]:
    """The references and their own noise densities (0 for those that share an LQG sensor's noise)."""
    spec = case.noise
    names = [_at_mount(case, name) for name in spec.reference_names(car=False)]
    outputs = case.build_model().output_names
    for name in names:
        if name not in outputs:
            raise InputError(f"reference '{name}' is not an output of model '{case.model}' (it has no rigid ring)")
    if spec.reference_noise and len(spec.reference_noise) != len(names):
        raise InputError(
            f"[noise] reference_noise has {len(spec.reference_noise)} values for the references {', '.join(names)}"
        )
    given = spec.reference_noise or tuple(default_reference_noise(n[3:] if case.is_car else n) for n in names)
    own = np.asarray(given, dtype=float) * spec.reference_noise_scale
    return names, np.where([name in (shared or {}) for name in names], 0.0, own)


def _shared(case: Case, names: list[str]) -> dict[str, int]:
    """The references that are one of the LQG's sensors, and that sensor's place in its list: they carry its
    noise (``[noise] shared_sensors``; docs/model.md, "Shared sensors"). In the continuous loop that noise is a
    white input of the Kalman-Bucy filter; in the lifted and the simulated loops a white noise of the same density
    whose part below the control Nyquist frequency the LQG's samples hold
    (:mod:`quartercar.analysis.shared_sensors`)."""
    sensors = list(getattr(case.controller, "sensors", ()))
    if not case.noise.shared_sensors or sensors == ["state"]:
        return {}
    return {name: sensors.index(name) for name in names if name in sensors}


def _shared_record(case: Case, result, name: str, rng: np.random.Generator) -> np.ndarray:
    """A shared sensor's noise in a simulation's steady record: the samples the run's LQG drew, band-limited, plus
    the rest of the accelerometer's white noise above the control Nyquist frequency."""
    from ..analysis.shared_sensors import continued_sensor_noise
    from ..control.sensors import noise_rms

    fs, period = result.sample_rate_hz, 1.0 / case.loop.control_rate_hz
    scale = getattr(case.controller, "noise_scale", 1.0)  # an LQG's: only its sensors are shared
    density = float(noise_rms([name], scale)[0]) * math.sqrt(2.0 * period)  # as the LQG reads it
    whole = continued_sensor_noise(result.sensor_noise[name], round(fs * period), fs, density, rng, result.n_samples)
    return whole[result.n_samples - result.steady(name).size :]


def _with_shared_noise(noise: list, shared: dict[str, int]) -> list:
    """The LQG's noise inputs with each shared reference's output carrying its sensor's noise directly."""
    out = list(noise)
    for name, j in shared.items():
        system, level = out[j]
        d = np.array(system.D, dtype=float)
        d[system.output_names.index(name)] += 1.0
        out[j] = (dataclasses.replace(system, D=d), level)
    return out


def _exact_spectra(case: Case, method: str, names: list[str], shared: dict[str, int] | None = None):
    """``(spectra(f) -> (F, K, K), breakpoints(f1, f2))`` of the exact methods."""
    if case.is_car:
        from ..car_case import car_spectral_function

        return car_spectral_function(case, method, names)
    if method == "sampled":
        from ..analysis.shared_sensors import shared_sensor_spectra

        loop = case.sampled(outputs=names)
        nyquist = 0.5 / (loop.steps * loop.step_s)  # where a shared sensor's noise stops being the LQG's

        def lines(f1: float, f2: float) -> np.ndarray:
            return np.concatenate([loop.lines_hz(f1, f2), [nyquist] if shared and f1 < nyquist < f2 else []])

        return (lambda f: shared_sensor_spectra(loop, names, shared or {}, f)), lines
    from ..analysis.spectral import continuous_spectra

    system, noise = case.continuous()
    noise = _with_shared_noise(noise, shared or {})
    road = case.roughness
    if road is None:
        raise InputError(
            f'the continuous sound at the ear needs a random road; [road] method = "{case.road.method}" is '
            'deterministic: use the time domain (method="time", --method time)'
        )
    modes = np.abs(np.linalg.eigvals(system.A)) / (2 * math.pi)

    def breakpoints(f1: float, f2: float) -> np.ndarray:
        nulls = road.speed_mps * road.envelope.nulls(f1 / road.speed_mps, f2 / road.speed_mps) if road.envelope else []
        return np.concatenate([modes, nulls])

    return continuous_spectra(system, road, names, noise), breakpoints


def _columns(matrix: np.ndarray, references: int, ntf: NoiseTransfer, f: np.ndarray) -> tuple:
    """The integrands ``(F, 5)`` (pressure, A-weighted pressure, residual, A-weighted residual, force) and gamma^2."""
    force = matrix[:, -1, -1].real
    gamma2 = multiple_coherence(matrix, references)
    pressure = ntf.gain2(f) * force
    residual = pressure * (1.0 - gamma2)
    weight = a_weighting_gain2(f)
    return np.column_stack([pressure, pressure * weight, residual, residual * weight, force]), gamma2


def _with_noise(matrix: np.ndarray, noise: np.ndarray) -> np.ndarray:
    out = matrix.copy()
    k = noise.size
    out[:, np.arange(k), np.arange(k)] += noise**2
    return out


def interior_noise(
    case: Case, method: str = "auto", ntf=None, segment_s: float = 1.0, frequency_hz=None, result=None
) -> InteriorNoise | CarInteriorNoise:
    """The sound at the ear of ``case`` and the RNC's attainable attenuation (see the module docstring); on the car
    at every seat (:func:`~quartercar.studies.car_interior_noise`).

    Parameters
    ----------
    case : Case
        Its ``[noise]`` table names the NTF file, the references and their noise.
    method : {"auto", "sampled", "continuous", "time"}
        As :meth:`~quartercar.Case.bands`; ``auto`` is the exact form of the loop that runs, the simulation for a
        nonlinear one.
    ntf : NoiseTransfer, NtfMatrix or path, optional
        Instead of ``[noise] ntf``; on the car an NTF matrix (a long CSV, a folder, or one path from the front-left
        mount).
    segment_s : float
        Welch segment of the time method [s] (1 s: 1 Hz bins).
    frequency_hz : array_like, optional
        Where the exact methods give the spectra (default 1-500 Hz, 400 points per decade); the time method's are
        the Welch bins up to 500 Hz.
    result : SimulationResult, optional
        The time method's simulation of ``case``, when it recorded the references and ``mount_force`` (else it is run).

    Raises
    ------
    InputError
        Without an NTF, for a bad NTF file (naming the line), a reference the model lacks.
    """
    if case.is_car:
        from .car_noise import car_interior_noise

        return car_interior_noise(case, method, ntf, segment_s, frequency_hz, result)
    return corner_noise(case, method, ntf, segment_s, frequency_hz, result)


def corner_noise(
    case: Case, method: str = "auto", ntf=None, segment_s: float = 1.0, frequency_hz=None, result=None
) -> InteriorNoise:
    """:func:`interior_noise` of a quarter car (one mount, one ear)."""

    method = case.method(method)
    shared = _shared(case, list(case.noise.reference_names(car=False)))
    names, noise = _references(case, shared)
    transfer = _ntf_of(case, ntf)
    if case.noise.ntf_phase == "minimum" and transfer.has_phase:
        transfer = transfer.minimum_phase()
    signals = [*names, _at_mount(case, TARGET)]
    edges = {**BANDS, "0-500": OVERALL_HZ}
    thirds = third_octave_bands(10.0, 500.0)
    rate = case.noise.canceller_rate(car=False)
    latencies = (case.noise.latency_s, *(ms / 1e3 for ms in LATENCIES_MS))
    causal_note = "" if transfer.has_phase else "the NTF has no phase (magnitude only): no causal bound"
    settings: dict[str, Any] = {
        "case": case.label,
        "model": case.model,
        "method": method,
        "references": names,
        "reference_noise_density": dict(zip(names, noise.tolist())),
        "references_sharing_lqg_noise": sorted(shared),
        "reference_noise_unit": "(m/s^2)/sqrt(Hz)",
        "ntf": transfer.to_dict(),
        "overall_hz": list(OVERALL_HZ),
    }
    if method != "time":  # a simulation says it itself
        case.warn_road_model()
    if method == "time":
        from ..metrics.spectra import welch_matrix

        if result is None or not set(signals) <= set(result.signals) or not set(shared) <= set(result.sensor_noise):
            result = case.with_value("run.outputs", sorted({*case.outputs, *signals})).simulate()
        rng = np.random.default_rng([case.run.seed, 25])
        fs = result.sample_rate_hz
        record = noisy_record(result, signals, names, noise, rng)
        for name in shared:  # the LQG's own noise samples, continued as the one accelerometer's
            record[name] = record[name] + _shared_record(case, result, name, rng)
        f, matrix, segments = welch_matrix(record, fs, segment_s)
        values, gamma2 = _columns(matrix, len(names), transfer, f)

        def pieces(cuts: np.ndarray) -> np.ndarray:
            return bin_pieces(f, values, cuts)

        grid = f <= 500.0
        grid_f, grid_matrix, grid_values, grid_gamma2 = f[grid], matrix[grid], values[grid], gamma2[grid]
        canceller = welch_grid(f, rate) if transfer.has_phase else None
        excess = None
        if canceller is not None:
            grid, n, rate = canceller
            try:
                excess = causal_excess_of(matrix[: grid.size], len(names), transfer, grid, n, rate, latencies)
            except SpectralFactorError as exc:
                causal_note = f"no causal bound: {exc}"
        elif transfer.has_phase:
            causal_note = (
                f"the simulation's Welch bins reach {f[-1]:g} Hz, under half the canceller's {rate:g} Hz: no causal "
                "bound (a finer [loop] plant_step_s or a lower --rnc-rate)"
            )
        floor = len(names) * (1 + 2 * 0.167**2) / segments  # K references' estimated coherence with an unrelated target
        settings.update({"segment_s": segment_s, "segments": segments, "coherence_bias_floor": floor})
    else:
        spectra, lines = _exact_spectra(case, method, signals, shared)

        def pieces(cuts: np.ndarray) -> np.ndarray:
            def integrand(f: np.ndarray) -> np.ndarray:
                return _columns(_with_noise(spectra(f), noise), len(names), transfer, f)[0]

            lo, hi = cuts[0], cuts[-1]
            return exact_pieces(integrand, cuts, np.concatenate([lines(lo, hi), transfer.knots(lo, hi)]), _RTOL)

        from ..analysis.frequency import log_frequency_grid

        grid_f = log_frequency_grid(1.0, 500.0, 400) if frequency_hz is None else np.asarray(frequency_hz, float)
        grid_matrix = _with_noise(spectra(grid_f), noise)
        grid_values, grid_gamma2 = _columns(grid_matrix, len(names), transfer, grid_f)
        excess = None
        if transfer.has_phase:
            if method == "sampled" and rate > 1.0 / case.loop.plant_step_s:
                raise InputError(
                    f"[noise] rnc_rate_hz = {rate:g} Hz is above the plant step's rate "
                    f"{1.0 / case.loop.plant_step_s:g} Hz, where the sampled loop's spectra end: a lower --rnc-rate "
                    "or a finer [loop] plant_step_s"
                )
            try:
                excess = exact_causal_excess(
                    lambda f: _with_noise(spectra(f), noise), len(names), transfer, rate, latencies
                )
            except SpectralFactorError as exc:
                causal_note = f"no causal bound: {exc}"
    # the spectra are integrated once over the pieces between every band edge; each band sums its pieces
    cuts = np.unique(
        np.round([e for band in (*edges.values(), *((t.lower, t.upper) for t in thirds)) for e in band], 6)
    )
    power = pieces(cuts)

    excess_pieces = excess.pieces(cuts) if excess is not None else None  # (latencies, pieces, 2)

    def over(values: np.ndarray, f1: float, f2: float) -> np.ndarray:
        return values[np.searchsorted(cuts, round(f1, 6)) : np.searchsorted(cuts, round(f2, 6))].sum(axis=0)

    def levels(f1: float, f2: float, row: int = 0) -> dict:
        causal = None if excess_pieces is None else over(excess_pieces[row], f1, f2)
        return band_levels(over(power, f1, f2), transfer.coverage(f1, f2), causal)

    rows = {name: levels(f1, f2) for name, (f1, f2) in edges.items()}
    third_rows = [
        {"nominal_hz": band.nominal, "lower_hz": band.lower, "upper_hz": band.upper, **levels(band.lower, band.upper)}
        for band in thirds
    ]
    causal: dict[str, Any] = {"latency_ms": 1e3 * case.noise.latency_s, "rate_hz": rate, "note": causal_note}
    causal["ntf_phase"] = transfer.phase_model if transfer.has_phase else "missing"
    causal["transport_delay_ms"] = 1e3 * transfer.transport_delay_s
    if excess is not None:
        causal.update(excess.to_dict())
        causal["latency_table"] = [
            {
                "latency_ms": ms,
                **{k: levels(*OVERALL_HZ, row)[k] for k in ("rnc_dBA", "rnc_causal_dBA", "rnc_causal_dB")},
                "rnc_causal_whole_band_dBA": float(excess.whole_band_dba[row]),
            }
            for row, ms in enumerate(LATENCIES_MS, start=1)  # row 0 is the case's own latency
        ]
    return InteriorNoise(
        rows,
        third_rows,
        grid_f,
        grid_values[:, 4],
        grid_values[:, 0],
        grid_values[:, 2],
        grid_gamma2,
        causal,
        settings,
    )


def run_at_the_ear(variants: dict, time_domain: bool = True, duration_s: float = 30.0) -> dict[str, InteriorNoise]:
    """The study's section "At the ear": the passive car, the LQR and the LQG (production sensors) with the lagging
    actuator at 1 kHz (exact), and skyhook as built (simulated, ``duration_s`` at most; only with ``time_domain``),
    each on HFM-RB through the packaged synthetic NTF, with the wheel accelerometer as the RNC reference."""
    import warnings
    from dataclasses import replace

    from ..acoustics.ntf import EXAMPLE_NTF
    from ..errors import RoadModelWarning
    from ..specs.controllers import LqgSpec, SemiActiveSpec

    ad1 = variants["A-HFM-RB-AD1"]
    cases = {
        "P-HFM-RB": variants["P-HFM-RB"],
        "A-HFM-RB-AD1": ad1,
        "LQG-HFM-RB-AD1": ad1.replace(controller=LqgSpec(weights=ad1.controller.weights)),
    }
    if time_domain:
        passive = variants["P-HFM-RB"]
        run = replace(passive.run, duration_s=min(passive.run.duration_s, duration_s))
        cases["SKYHOOK-HFM-RB"] = passive.replace(controller=SemiActiveSpec(), run=run)
    ntf = load_ntf(EXAMPLE_NTF)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RoadModelWarning)  # said once, in the road's section
        return {label: corner_noise(case, ntf=ntf) for label, case in cases.items()}
