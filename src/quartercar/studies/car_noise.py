"""The ear in the car: four mounts to each seat, which corner makes which band, and what a canceller with a real
reference set attains (``docs/model.md``, "The ear in the car").

Each seat's pressure is the four mounts' forces through their paths, ``p_s = sum_m h_sm F_m``
(:mod:`quartercar.acoustics.paths`, convention ``G_ij = E[conj(X_i) X_j]``). The candidates' and the forces' exact
cross-spectral matrix (the car's continuous or exact sampled loop) or its Welch estimate from a run gives, per seat:

* the levels per band, 1/3-octave and overall in dB(A);
* the paths' partial contributions, their incoherent sum beside the coherent one, and their ranking;
* the reference sets: the best ``1 .. [noise] select_references`` of the candidates per seat, chosen on the
  non-causal A-weighted 0-500 Hz reduction summed over the canceller's grid (:mod:`quartercar.acoustics.selection`);
  for each chosen set and for the ECS's own production sensors, the non-causal bound (the residual integrated
  exactly) and the causal one with the RNC's latency (its excess on the grid, Wilson's multichannel factor,
  :mod:`quartercar.studies.rnc`). The bands are those of the largest chosen set.

Each set's causal circle starts at :data:`~quartercar.studies.rnc.MEMORY_S` at the canceller's rate and doubles until
its bound settles (:data:`CONVERGED_DB`; the Welch grid of a run is as it is); its length and its factor's error are
reported with each set. A set whose spectra are its mirror image's in another order (a left-right symmetric car)
takes that set's factor (``_mirror_twins``, checked on the spectra).
"""

from __future__ import annotations

import dataclasses
import functools
import os
import threading
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..acoustics.causal import SpectralFactorError
from ..acoustics.levels import a_weighting_gain2, third_octave_bands
from ..acoustics.ntf import NoiseTransfer
from ..acoustics.ntf_matrix import EXAMPLE_CAR_NTF, NtfMatrix, load_ntf_matrix
from ..acoustics.paths import path_psd, residual_psd, seat_cross, seat_matrix, seat_psd
from ..acoustics.selection import EXHAUSTIVE_MAX, best_subsets
from ..control.sensors import DEFAULT_NOISE_RMS
from ..errors import InputError, unknown_name_error
from ..metrics.bands import BANDS
from ..specs.noise import CORNER_PREFIXES
from .car_noise_result import CarInteriorNoise
from .noise_levels import OVERALL_HZ, bin_pieces, default_reference_noise, exact_pieces, noisy_record
from .rnc import (
    MAX_MEMORY_S,
    MEMORY_S,
    causal_excess_of,
    exact_grid,
    references_factor,
    welch_grid,
)

if TYPE_CHECKING:
    from ..case import Case

__all__ = ["CAR_LATENCIES_MS", "ECS_SENSORS", "car_interior_noise", "car_signals", "car_references", "car_ntf"]

#: The latencies of each seat's latency table and of the selection's [ms].
CAR_LATENCIES_MS = (0.0, 2.0, 5.0)
#: The ECS's production sensors: the three body accelerometers on the strut domes, four wheel accelerometers and
#: four height sensors (``quartercar.control.car_lqg``'s default set).
ECS_SENSORS = (
    "fl_body_acc",
    "fr_body_acc",
    "rl_body_acc",
    *(f"{c}_wheel_acc" for c in ("fl", "fr", "rl", "rr")),
    *(f"{c}_susp_defl_body" for c in ("fl", "fr", "rl", "rr")),
)
_CORNERS = tuple(p[:2] for p in CORNER_PREFIXES)
_RTOL = 1e-7
#: How little [dB] a set's causal whole-band reduction may move when its circle doubles, for the circle to be long
#: enough (a report prints tenths).
CONVERGED_DB = 0.05
#: The finest bins the selection sums its score over [Hz].
SCORE_STEP_HZ = 0.5
#: Threads for the spectral factors and the causal excess.
_WORKERS = max(1, min(2, os.cpu_count() or 1))
#: How nearly [relative, per frequency] a set's spectra must equal its mirror image's for the two to share one
#: factor (rounding; the factor itself reproduces the spectra to 1e-4 or so).
_TWIN_RTOL = 1e-9


def car_ntf(case: Case, ntf=None) -> NtfMatrix:
    """The NTF matrix of ``ntf`` (an :class:`NtfMatrix`, a :class:`NoiseTransfer`, a file or folder) or of
    ``[noise] ntf``, to the seats of ``[noise] seats``, with the phase of ``[noise] ntf_phase``."""
    if isinstance(ntf, NoiseTransfer):
        matrix = NtfMatrix.single(ntf)
    elif isinstance(ntf, NtfMatrix):
        matrix = ntf
    else:
        path = ntf if ntf is not None else case.noise.ntf
        if path is None:
            raise InputError(
                "the sound in the car needs its noise transfer functions: [noise] ntf = 'file.csv' or a folder "
                f"(or --ntf FILE); a synthetic example for c-class-car: {EXAMPLE_CAR_NTF}"
            )
        path = Path(path)
        if not path.is_absolute() and case.base_dir is not None:
            path = Path(case.base_dir) / path
        matrix = _read(str(path), _modified(path)) if path.exists() else load_ntf_matrix(path)
    if len(matrix.mounts) > 1 and not matrix.has_phase:
        raise InputError(f"{matrix.source}: the NTF matrix has no phase; the seat's pressure needs the paths' phases")
    matrix = matrix.select(case.noise.seats)
    return matrix.minimum_phase() if case.noise.ntf_phase == "minimum" else matrix


def _modified(path: Path) -> int:
    """The latest change [ns] to a file, or to a folder and its CSV files (the cache's key)."""
    files = [path, *path.glob("*.csv")] if path.is_dir() else [path]
    return max(f.stat().st_mtime_ns for f in files)


@functools.lru_cache(maxsize=16)
def _read(path: str, modified_ns: int) -> NtfMatrix:
    return load_ntf_matrix(path)


def car_references(case: Case) -> tuple[list[str], np.ndarray]:
    """The candidates (``[noise] references``: a name at every corner, a corner's name as it is) and their noise
    densities [unit/sqrt(Hz)] (``[noise] reference_noise`` per name as given, or the sensors' defaults, times
    ``reference_noise_scale``).

    Raises
    ------
    InputError
        A name the car has no output for, or a reference without noise (the rigid body's four strut tops and three
        accelerometers see three degrees of freedom: without noise their matrix is singular).
    """
    spec = case.noise
    given = spec.reference_names(car=True)
    if spec.reference_noise and len(spec.reference_noise) != len(given):
        raise InputError(f"[noise] reference_noise has {len(spec.reference_noise)} values for references {given}")
    outputs = case.plant().output_names
    names: list[str] = []
    given_densities: list[float] = []
    for k, name in enumerate(given):
        for full in [name] if name.startswith(CORNER_PREFIXES) else [f"{c}_{name}" for c in _CORNERS]:
            if full not in outputs:
                raise unknown_name_error("reference in [noise] references", full, outputs, "the car's outputs")
            if full in names:
                raise InputError(f"[noise] references name {full} twice ({', '.join(given)}): name it once")
            if full.endswith("_mount_force"):
                raise InputError(f"[noise] references: {full} is what the seat hears, not a reference")
            if not spec.reference_noise and full[3:] not in DEFAULT_NOISE_RMS and full[3:] != "ring_acc":
                raise InputError(
                    f"[noise] references: {full} has no default noise (the defaults are the sensors': "
                    f"{', '.join(sorted({*DEFAULT_NOISE_RMS, 'ring_acc'}))}); give every reference's noise density "
                    "in [noise] reference_noise, in its unit per sqrt(Hz)"
                )
            names.append(full)
            given_densities.append(spec.reference_noise[k] if spec.reference_noise else _default_density(full))
    densities = np.asarray(given_densities) * spec.reference_noise_scale
    if np.any(densities <= 0):
        raise InputError(
            "the car's references need their noise ([noise] reference_noise and reference_noise_scale > 0): "
            "noiseless rigid-body accelerations (four strut tops on heave, pitch and roll) are linearly dependent, "
            "and the canceller's reference matrix would be singular"
        )
    return names, densities


def _default_density(name: str) -> float:
    return default_reference_noise(name[3:])


def car_signals(case: Case) -> list[str]:
    """The signals the car's ear reads: the candidates, the ECS's sensors and the four mounts' forces."""
    names = car_references(case)[0]
    ecs = ECS_SENSORS if case.noise.ecs_references else ()
    return [*names, *(s for s in ecs if s not in names), *(f"{c}_mount_force" for c in _CORNERS)]


def car_interior_noise(
    case: Case, method: str = "auto", ntf=None, segment_s: float = 1.0, frequency_hz=None, result=None
) -> CarInteriorNoise:
    """The sound at every seat of the car and what RNC attains there (see the module docstring); the parameters as
    :func:`quartercar.interior_noise`'s."""
    method = case.method(method)
    transfer = car_ntf(case, ntf)
    candidates, densities = car_references(case)
    ecs = list(ECS_SENSORS) if case.noise.ecs_references else []
    references = [*candidates, *(s for s in ecs if s not in candidates)]
    own = [_default_density(s) * case.noise.reference_noise_scale for s in references[len(candidates) :]]
    noise = np.concatenate([densities, own])
    forces = [f"{m}_mount_force" for m in transfer.mounts]
    signals = [*references, *forces]
    rate = case.noise.canceller_rate(car=True)
    latencies = (case.noise.latency_s, *(ms / 1e3 for ms in CAR_LATENCIES_MS))
    thirds = third_octave_bands(10.0, 500.0)
    edges = {**BANDS, "0-500": OVERALL_HZ}
    cuts = np.unique(np.round([e for b in (*edges.values(), *((t.lower, t.upper) for t in thirds)) for e in b], 6))
    settings: dict[str, Any] = {
        "case": case.label,
        "vehicle": "car",
        "method": method,
        "corner_model": case.model,
        "car": case.parameters.name,
        "road": (
            f"{case.roughness.label} at {case.roughness.speed_mps:g} m/s"
            if case.roughness is not None
            else f"{case.road.method} at {case.road.speed_mps:g} m/s"
        ),
        "tire_contact": case.enveloping.describe(),
        "candidates": candidates,
        "reference_noise_density": dict(zip(references, noise.tolist())),
        "reference_noise": "independent of the ECS's own sensor noise (the car does not share it)",
        "ecs_sensors": ecs,
        "ntf": transfer.to_dict(),
        "overall_hz": list(OVERALL_HZ),
    }
    causal_note = ""
    if method == "time":
        from ..metrics.spectra import welch_matrix

        if result is None or not set(signals) <= set(result.signals):
            result = case.with_value("run.outputs", sorted({*case.outputs, *signals})).simulate()
        record = noisy_record(result, signals, references, noise, np.random.default_rng([case.run.seed, 37]))
        f, matrix, segments = welch_matrix(record, result.sample_rate_hz, segment_s)
        if segments <= len(references):
            raise InputError(
                f"the run gives {segments} Welch segments of {segment_s:g} s for {len(references)} references: their "
                "estimated matrix is singular; a longer [run] duration_s (many more segments than references)"
            )
        settings.update(
            {"segment_s": segment_s, "segments": segments, "coherence_bias_floor": len(references) / segments}
        )
        canceller = welch_grid(f, rate)
        if canceller is None:
            causal_note = f"the run's Welch bins reach {f[-1]:g} Hz, under half the canceller's {rate:g} Hz"
            grid_f, grid, n = f, matrix, 0
        else:
            grid_f, n, rate = canceller
            grid = matrix[: grid_f.size]
        spectra, points = None, None
    else:
        from ..car_case import car_spectral_function

        case.warn_road_model()
        exact, lines = car_spectral_function(case, method, signals)

        def spectra(f: np.ndarray) -> np.ndarray:
            out = exact(f)
            out[:, np.arange(noise.size), np.arange(noise.size)] += noise**2
            return out

        def points(f1: float, f2: float) -> np.ndarray:
            return np.concatenate([lines(f1, f2), transfer.knots(f1, f2)])

        grid_f, n = exact_grid(rate, MEMORY_S)
        grid = spectra(grid_f)
    count, ref_index = len(references), {name: i for i, name in enumerate(references)}
    parts = _Parts(grid, count, transfer(grid_f))
    chosen, grid_scores, method_of_selection = _choose(case, transfer.seats, len(candidates), grid_f, parts)
    ecs_set = tuple(ref_index[s] for s in ecs)  # empty without [noise] ecs_references
    sets_of = {seat: list(dict.fromkeys([*chosen[seat], *([ecs_set] if ecs_set else [])])) for seat in transfer.seats}
    factors: dict[tuple, Any] = {}
    excess: dict[tuple, Any] = {}
    if n:
        grids = _Grids(rate, count, transfer, spectra, (grid_f, n, grid, parts))
        factors, excess, causal_note = _causal(grids, sets_of, transfer.seats, latencies, references)
    # the band integrals: every seat's pressure, paths and its sets' residuals, exactly or over the Welch bins
    layout = _Layout(transfer.seats, len(transfer.mounts), sets_of)

    def columns(matrix: np.ndarray, f: np.ndarray) -> np.ndarray:
        return layout.columns(_Parts(matrix, count, transfer(f)), a_weighting_gain2(f))

    if method == "time":
        power = bin_pieces(f, columns(matrix, f), cuts)
    else:
        power = exact_pieces(lambda f: columns(spectra(f), f), cuts, points(cuts[0], cuts[-1]), _RTOL)
    return CarInteriorNoise.from_power(
        power=power,
        cuts=cuts,
        layout=layout,
        transfer=transfer,
        references=references,
        chosen=chosen,
        grid_scores=grid_scores,
        ecs_set=ecs_set,
        excess=excess,
        factors=factors,
        latencies_ms=CAR_LATENCIES_MS,
        latency_ms=1e3 * case.noise.latency_s,
        edges=edges,
        thirds=thirds,
        settings={**settings, "selection": method_of_selection, "causal_note": causal_note, "rate_hz": rate},
        spectra=_log_spectra(spectra, count, transfer, chosen, frequency_hz) if spectra is not None else None,
    )


def _choose(case: Case, seats, candidates: int, f: np.ndarray, parts: _Parts) -> tuple[dict, dict, str]:
    """Per seat the best set of each size 1 .. ``[noise] select_references`` of the first ``candidates``
    references, their scores and how they were found. The score: the A-weighted 0-500 Hz non-causal reduction
    [dB] summed over the grid's bins, thinned to :data:`SCORE_STEP_HZ` (the spectra's narrowest features, damped
    resonances, are a few hertz wide)."""
    stride = max(1, int(SCORE_STEP_HZ / (f[1] - f[0])))
    band = np.flatnonzero(f <= OVERALL_HZ[1])[::stride]
    weight = a_weighting_gain2(f[band])
    g_rr, cross, p = parts.g_rr[band], parts.cross[band], parts.p[band]
    largest = case.noise.select_references or candidates
    chosen, scores, method = {}, {}, "every candidate"
    left: dict[tuple, np.ndarray] = {}

    def residuals(subsets: np.ndarray) -> np.ndarray:
        """``(C, seats)``: each subset's A-weighted residual at every seat (the exhaustive search asks each seat
        for the same subsets: each is solved once)."""
        key = (subsets.shape, subsets.tobytes())
        if key not in left:
            left[key] = np.einsum("f,fcs->cs", weight, residual_psd(g_rr, cross, p, subsets))
        return left[key]

    for s, seat in enumerate(seats):
        total = float(weight @ p[:, s])
        if not total > 0:
            raise InputError(f"seat '{seat}' hears nothing over 0-500 Hz (its NTFs or the mounts' forces are zero)")

        def score(subsets: np.ndarray, s=s, total=total) -> np.ndarray:
            return 10.0 * np.log10(total / residuals(subsets)[:, s])

        if case.noise.select_references:
            chosen[seat], method = best_subsets(score, candidates, largest, EXHAUSTIVE_MAX)
        else:
            chosen[seat] = [tuple(range(candidates))]
        scores[seat] = [float(score(np.array([c]))[0]) for c in chosen[seat]]
    return chosen, scores, method


class _Grids:
    """The canceller's circles: per length [s] its grid, the spectral matrix on it and its blocks, made once (under
    a lock: the factors' threads share them). ``spectra`` is None for a Welch estimate, whose grid is as it is."""

    def __init__(self, rate: float, count: int, transfer: NtfMatrix, spectra, first: tuple):
        self.rate, self.count, self.transfer, self.spectra = rate, count, transfer, spectra
        self._grids = {MEMORY_S: first}
        self._lock = threading.Lock()

    def at(self, memory: float) -> tuple:
        with self._lock:
            if memory not in self._grids:
                f, size = exact_grid(self.rate, memory)
                matrix = self.spectra(f)
                self._grids[memory] = (f, size, matrix, _Parts(matrix, self.count, self.transfer(f)))
            return self._grids[memory]


def _causal(grids: _Grids, sets_of: dict, seats, latencies, references) -> tuple[dict, dict, str]:
    """``(factors, excess, note)``: every set's factor ``(circle [s], SpectralFactor)``, found once (two at a time:
    the compiled Newton steps and numpy's FFTs release the GIL; the largest first; a mirror image's shared), and
    its causal excess at every seat that hears it; a note for a set without a factor."""
    every = sorted({c for sets in sets_of.values() for c in sets}, key=len, reverse=True)
    first_seat = {c: next(s for s, seat in enumerate(seats) if c in sets_of[seat]) for c in every}
    rate = grids.rate

    def names_of(chosen_set: tuple) -> str:
        return ", ".join(references[i] for i in chosen_set)

    def factor_of(chosen_set: tuple):
        """``(circle, factor, settled, excess)``: the set's factor, on circles doubled from :data:`MEMORY_S` until
        the causal A-weighted reduction over the canceller's whole band at the first seat that hears the set, at every
        latency, moves by less than :data:`CONVERGED_DB` (or :data:`MAX_MEMORY_S`: ``settled`` False, said in the
        note). The other seats and the bands share that circle. A car's references are nearly coherent in narrow
        bands (a height sensor and the accelerometers at its corner near 10 Hz), and their factor's memory can be
        far longer than the corner's. ``excess``: the last check's, at that seat (None for one reference)."""
        memory, index, last = MEMORY_S, list(chosen_set), None
        while True:
            f, size, matrix, blocks = grids.at(memory)
            try:
                factor = references_factor(matrix[:, index][:, :, index], len(index), size)
            except SpectralFactorError as exc:
                return exc
            if len(index) == 1 or grids.spectra is None:
                return memory, factor, True, None
            target = seat_matrix(*blocks.of(chosen_set, first_seat[chosen_set]))
            excess = causal_excess_of(target, len(index), None, f, size, rate, latencies, factor)
            settled = last is not None and np.max(np.abs(excess.whole_band_dba - last)) < CONVERGED_DB
            if settled or memory >= MAX_MEMORY_S:
                return memory, factor, settled, excess
            memory, last = 2 * memory, excess.whole_band_dba

    def excess_of(key: tuple):
        chosen_set, s = key
        memory, factor, _, checked = found_of[chosen_set]
        if checked is not None and s == first_seat[chosen_set]:
            return checked  # the circle's check was this seat's
        f, size, _, blocks = grids.at(memory)
        target = seat_matrix(*blocks.of(chosen_set, s))
        return causal_excess_of(target, len(chosen_set), None, f, size, rate, latencies, factor)

    factors: dict[tuple, Any] = {}
    notes = []
    twins = _mirror_twins(every, references, grids.at(MEMORY_S)[2][:, : grids.count, : grids.count])
    with ThreadPoolExecutor(max_workers=_WORKERS) as pool:
        own = [c for c in every if c not in twins]
        found_of = dict(zip(own, pool.map(factor_of, own)))
        found_of.update({c: _reordered(found_of[a], order, names_of(a)) for c, (a, order) in twins.items()})
        for chosen_set in every:
            found = found_of[chosen_set]
            names = names_of(chosen_set)
            if isinstance(found, SpectralFactorError):
                notes.append(f"no causal bound for {names}: {found}")
                continue
            factors[chosen_set] = found[:3]
            if not found[2]:
                notes.append(f"the causal bound of {names} had not settled to {CONVERGED_DB} dB on {MAX_MEMORY_S:g} s")
        keys = [(c, s) for s, seat in enumerate(seats) for c in sets_of[seat] if c in factors]
        excess = dict(zip(keys, pool.map(excess_of, keys)))
    return factors, excess, "; ".join(notes)


def _mirror_twins(sets: list, references: list[str], g_rr: np.ndarray) -> dict[tuple, tuple[tuple, list[int]]]:
    """The sets whose references are another set's mirror image (left and right corners swapped) with the same
    spectra to ``_TWIN_RTOL`` at every frequency of ``g_rr`` (a left-right symmetric car on isotropic tracks),
    each ``-> (that set, order)``: its factor is the other's with its rows in ``order`` (``S_B = P S_A P^T``, so
    ``Psi_B = P Psi_A``). Checked on the spectra of the first circle, never assumed: an asymmetric car (whose
    smooth spectra differ on any grid) or a Welch estimate has none."""
    index = {name: i for i, name in enumerate(references)}
    swap = {"fl": "fr", "fr": "fl", "rl": "rr", "rr": "rl"}
    twins: dict[tuple, tuple[tuple, list[int]]] = {}
    for b in sets:
        mirrored = [index.get(f"{swap[references[i][:2]]}{references[i][2:]}", -1) for i in b]
        a = tuple(sorted(mirrored))
        if -1 in mirrored or a == b or a not in sets or a in twins:
            continue
        order = [a.index(m) for m in mirrored]  # B's reference k is A's reference order[k], mirrored
        block_a = g_rr[:, list(a)][:, :, list(a)][:, order][:, :, order]
        block_b = g_rr[:, list(b)][:, :, list(b)]
        if np.all(np.linalg.norm(block_a - block_b, axis=(1, 2)) <= _TWIN_RTOL * np.linalg.norm(block_b, axis=(1, 2))):
            twins[b] = (a, order)
    return twins


def _reordered(found, order: list[int], source: str):
    """A twin's ``(circle, factor, settled, None)`` from its mirror image's (``source``), the factor's rows in
    ``order``."""
    if isinstance(found, SpectralFactorError):
        return found
    memory, factor, settled, _ = found
    mirrored = dataclasses.replace(
        factor, psi=factor.psi[:, order, :], method=f"{factor.method}, mirrored from {source}"
    )
    return memory, mirrored, settled, None


class _Parts:
    """The blocks of a matrix of references then forces, with the seats' pressure and cross-spectra."""

    def __init__(self, matrix: np.ndarray, count: int, h: np.ndarray):
        self.g_rr = matrix[:, :count, :count]
        g_ff = matrix[:, count:, count:]
        self.p = seat_psd(g_ff, h)
        self.paths = path_psd(g_ff, h)
        self.cross = seat_cross(matrix[:, :count, count:], h)

    def of(self, chosen: tuple, seat: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(g_rr, g_rp, g_pp)`` of a set and a seat."""
        index = list(chosen)
        return self.g_rr[:, index][:, :, index], self.cross[:, index, seat], self.p[:, seat]


class _Layout:
    """The integrand's columns per seat: pressure, A-weighted pressure, the incoherent sum (both), each path's
    partial contribution (both), then each of the seat's sets' residual (both)."""

    def __init__(self, seats, mounts: int, sets_of: dict):
        self.seats, self.mounts, self.sets_of = tuple(seats), mounts, sets_of
        self.start, width = {}, 0
        for seat in self.seats:
            self.start[seat] = width
            width += 4 + 2 * mounts + 2 * len(sets_of[seat])
        self.width = width

    def columns(self, parts: _Parts, weight: np.ndarray) -> np.ndarray:
        out = np.empty((weight.size, self.width))
        for s, seat in enumerate(self.seats):
            p, paths = parts.p[:, s], parts.paths[:, s]
            incoherent = paths.sum(axis=1)
            residuals = [_residual(parts, chosen, s) for chosen in self.sets_of[seat]]
            block = [p, p * weight, incoherent, incoherent * weight]
            block += [*paths.T, *(paths * weight[:, None]).T]
            for r in residuals:
                block += [r, r * weight]
            out[:, self.start[seat] : self.start[seat] + len(block)] = np.column_stack(block)
        return out

    def index(self, seat: str, what: str, k: int = 0) -> int:
        """The column of ``what`` (``p``, ``pa``, ``inc``, ``inca``, ``path``, ``patha``, ``res``, ``resa``)."""
        base, m = self.start[seat], self.mounts
        offsets = {"p": 0, "pa": 1, "inc": 2, "inca": 3, "path": 4 + k, "patha": 4 + m + k}
        if what in offsets:
            return base + offsets[what]
        return base + 4 + 2 * m + 2 * k + (what == "resa")


def _residual(parts: _Parts, chosen: tuple, seat: int) -> np.ndarray:
    """``(F,)``: what the set ``chosen`` leaves at the seat."""
    return residual_psd(*parts.of(chosen, seat), np.arange(len(chosen))[None, :])[:, 0]


def _log_spectra(spectra, count: int, transfer: NtfMatrix, chosen: dict, frequency_hz) -> dict:
    """The spectra to draw, on 1-500 Hz at 400 points per decade (or ``frequency_hz``): per seat the pressure, the
    residual of its bands' set and its multiple coherence, and the paths' contributions."""
    from ..analysis.frequency import log_frequency_grid

    f = log_frequency_grid(1.0, 500.0, 400) if frequency_hz is None else np.asarray(frequency_hz, dtype=float)
    parts = _Parts(spectra(f), count, transfer(f))
    residual = np.column_stack([_residual(parts, chosen[seat][-1], s) for s, seat in enumerate(transfer.seats)])
    with np.errstate(invalid="ignore", divide="ignore"):
        coherence = np.where(parts.p > 0, 1.0 - residual / np.where(parts.p > 0, parts.p, 1.0), 0.0)
    return {"frequency_hz": f, "pressure": parts.p, "residual": residual, "coherence": coherence, "paths": parts.paths}
