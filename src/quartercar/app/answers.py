"""What the explorer shows of one case, computed as the library computes it (no web library here).

A linear loop answers from the exact methods (:meth:`Case.bands <quartercar.Case.bands>` with ``"auto"``: the
lifted digital loop, or the continuous one for a passive car), a nonlinear kind from one simulation (its band
values are :meth:`~quartercar.engine.SimulationResult.metrics`, as ``Case.bands("time")`` gives them, and its PSD
the same record's Welch estimate). An :class:`Answer` holds plain numbers and arrays, so a simulation in another
process can send it back.
"""

from __future__ import annotations

import time
import warnings
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError

__all__ = ["Answer", "answer", "ear", "PSD_FREQUENCIES_HZ"]

#: Where the exact PSD is drawn: 1-500 Hz, 150 points per decade (a point every 1.5 %, as a screen shows lines).
PSD_FREQUENCIES_HZ = np.logspace(0.0, np.log10(500.0), 406)


@dataclass
class Answer:
    """One case's band table, body-acceleration PSD, modes and (with an NTF) sound at the ear.

    Attributes
    ----------
    label, method, method_text : str
        The case's label, the band method (``sampled``, ``continuous`` or ``time``) and how its column ran.
    bands : dict
        Metric (``"body_acc 50-500"``, ``"force_rms"``, ...) -> ``(value, unit)`` [SI].
    frequency_hz, psd : ndarray
        The body acceleration's one-sided PSD [(m/s^2)^2/Hz] (the car's: the seat's).
    lines_hz : ndarray
        The digital loop's folded lines ``|k f_c +- f_m|`` in 1-500 Hz (empty for a continuous or simulated one).
    modes : list of dict
        ``label``, ``natural_frequency_hz``, ``damping_ratio`` per mode and real pole (the passive car's for a
        nonlinear loop).
    noise : dict or None
        Per band ``{LA_dBA, rnc_dBA, rnc_causal_dBA}`` and ``thirds``: ``[(nominal_hz, LA_dBA), ...]``.
    notes : list of str
        What the computation warned (the road's range, the linear tire), once each.
    seconds : float
        The computation's wall time [s].
    """

    label: str
    method: str
    method_text: str
    bands: dict
    frequency_hz: np.ndarray
    psd: np.ndarray
    lines_hz: np.ndarray
    modes: list
    noise: dict | None = None
    notes: list = field(default_factory=list)
    seconds: float = 0.0


def answer(case, ntf=None) -> Answer:
    """The :class:`Answer` of ``case`` (``ntf``: a :class:`~quartercar.acoustics.NoiseTransfer` for the ear)."""
    from ..case_answers import noted
    from ..model.outputs import metric_unit
    from ..report.bands import band_values, column_text

    started = time.perf_counter()
    output = case.default_output
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        method = case.method()
        result = None
        if method == "time":
            result = _simulation(case, ntf)
            stats = noted(case, result.metrics())
            spectrum = result.psd([output])
            f, psd, lines = spectrum.frequency_hz, spectrum.psd[output], np.zeros(0)
            keep = (f >= 1.0) & (f <= 500.0)
            f, psd = f[keep], psd[keep]
        else:
            stats = case.bands()
            f = PSD_FREQUENCIES_HZ
            psd = case.psd(output, f)
            lines = case.sampled().lines_hz(1.0, 500.0) if method == "sampled" and not case.is_car else np.zeros(0)
        noise = ear(case, ntf, result) if ntf is not None else None
        modes = _modes(case)
    notes = [str(w.message) for w in caught if issubclass(w.category, UserWarning)]
    return Answer(
        case.label,
        method,
        column_text(case, method, stats),
        {name: (float(value), metric_unit(name)) for name, value in band_values(stats).items()},
        np.asarray(f, dtype=float),
        np.asarray(psd, dtype=float),
        np.asarray(lines, dtype=float),
        modes,
        noise,
        list(dict.fromkeys(notes)),
        time.perf_counter() - started,
    )


def _simulation(case, ntf):
    """The one simulation of a nonlinear loop, recording what the ear needs too."""
    outputs = {*case.outputs, case.default_output}
    if ntf is not None and not case.is_car:
        outputs |= {*case.noise.reference_names(car=False), "mount_force"}
    return case.with_value("run.outputs", sorted(outputs)).simulate()


def ear(case, ntf, result=None) -> dict:
    """The sound at the ear (:func:`~quartercar.studies.noise.interior_noise`) as :attr:`Answer.noise` holds it;
    ``result``: the simulation of a nonlinear loop, reused."""
    from ..studies.noise import interior_noise

    found = interior_noise(case, ntf=ntf, result=result)
    keys = ("LA_dBA", "rnc_dBA", "rnc_causal_dBA")
    out: dict = {band: {k: float(row.get(k, np.nan)) for k in keys} for band, row in found.bands.items()}
    out["thirds"] = [(float(row["nominal_hz"]), float(row["LA_dBA"])) for row in found.third_octaves]
    return out


def _modes(case) -> list:
    """The loop's modes; a nonlinear loop has none: the passive car's, labelled so."""
    try:
        modal = case.modal()
        prefix = ""
    except InputError:
        modal = case.with_value("controller.kind", "passive").modal()
        prefix = "passive: "
    rows = modal.to_frame()
    return [
        {
            "label": prefix + str(row.label) + (" (real pole)" if row.kind == "real pole" else ""),
            "natural_frequency_hz": float(row.natural_frequency_hz),
            "damping_ratio": float(row.damping_ratio),
        }
        for row in rows.itertuples()
    ]
