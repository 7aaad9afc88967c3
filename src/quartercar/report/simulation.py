"""The files of ``quartercar simulate``: signals, metrics, spectra and the body-acceleration PSD figure."""

from __future__ import annotations

from pathlib import Path

from .output import OutputDirectory

__all__ = ["write_simulation"]


def write_simulation(case, result, out: str | Path, overwrite: bool = False, command: str = "", figures=("png",)):
    """Write ``signals.npz``, ``metrics.json``, ``psd.csv`` and the figure ``psd_body_acc`` in ``figures``
    (formats; empty: no figure, the fastest); returns the folder.

    Parameters
    ----------
    case : Case
    result : SimulationResult
        Of ``case.simulate()``.
    """
    import numpy as np

    folder = OutputDirectory(out, overwrite=overwrite, command=command)
    stats = result.metrics()
    np.savez(folder.file("signals.npz"), time_s=result.time, **result.signals)
    folder.write_json(
        "metrics.json", {"bands": stats.bands, "force_rms": stats.force_rms, **stats.extra, "settings": case.to_dict()}
    )
    spectrum = result.psd()
    names = list(spectrum.psd)
    table = np.column_stack([spectrum.frequency_hz, *(spectrum.psd[n] for n in names)])
    np.savetxt(
        folder.file("psd.csv"),
        table,
        fmt="%.10g",
        delimiter=",",
        header=",".join(["frequency_hz", *names]),
        comments="",
    )  # numpy, not pandas: a run need not import pandas
    if "body_acc" in result.signals and figures:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from ..plotting import psd_band_panels

        fig, axes = plt.subplots(1, 3, figsize=(12, 4), constrained_layout=True)
        psd_band_panels({case.model: spectrum}, "body_acc", axes=axes, title=f"Body acceleration PSD: {case.source}")
        folder.save_figure("psd_body_acc", fig, figures)
    folder.finish()
    return folder.path
