"""The validation report: measured against simulated PSDs per channel, fitted roughness, band errors."""

from __future__ import annotations

from pathlib import Path

from ..studies.validation import VALIDATION_BANDS, ValidationResult
from .document import Document
from .output import OutputDirectory

__all__ = ["write_validation"]

_COLOURS = {"0-20": "#e8f1fa", "20-50": "#fdf1e1", "50-100": "#eef7ea", "100-500": "#f4eefa"}


def write_validation(
    result: ValidationResult, out: str | Path, overwrite: bool | str = False, command: str = "", figures=("png",)
) -> Path:
    """Write ``report.html`` / ``report.md``, ``validation.json``, ``validation_metrics.csv`` and the figures."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import pandas as pd

    from ..plotting.figures import thin_spectrum

    out_dir = OutputDirectory(out, overwrite=overwrite, command=command)
    s = result.settings
    where = f", the {s.corner} corner of the whole car" if s.vehicle == "car" else ""
    doc = Document(
        out_dir,
        f"Validation: {Path(result.source).name} against {s.model.upper()}{where} ({result.parameters.name})",
        figures,
    )
    if result.synthetic:
        doc.paragraph(
            "This record is SYNTHETIC (its file says so): a simulation with noise, not a measurement. "
            "The comparison shows what the method recovers, not how well the model fits a real vehicle."
        )
    units = ", ".join(f"{ch} in {u}" for ch, u in result.units.items()) or "m/s^2"
    doc.section("Fitted road roughness")
    doc.paragraph(
        f"G_d(n0) = {result.fitted_gd_n0:.4g} m^3 (nearest ISO 8608 class {result.equivalent_class}), "
        f"fitted by least squares on the log wheel PSD over {s.fit_band_hz[0]:g}-{s.fit_band_hz[1]:g} Hz at "
        f"{s.speed_mps * 3.6:.4g} km/h ({s.speed_mps:.4g} m/s; closed form: the model PSD is proportional to "
        "G_d(n0)). Units of the record: "
        f"{units} (converted to m/s^2)."
    )
    doc.section("Spectra")
    f = result.measured.frequency_hz
    for channel in ("wheel", "body"):
        fig, ax = plt.subplots(figsize=(8, 4.5), constrained_layout=True)
        sel = f > 0
        lower, upper = result.confidence["lower"][channel][sel], result.confidence["upper"][channel][sel]
        ax.fill_between(
            f[sel],
            lower,
            upper,
            color="#999999",
            alpha=0.3,
            lw=0,
            label=f"measured, {result.confidence['confidence']:.0%} confidence",
        )
        ax.loglog(*thin_spectrum(f[sel], result.measured.psd[channel][sel]), color="black", lw=1.0, label="measured")
        ax.loglog(
            *thin_spectrum(f[sel], result.simulated.psd[channel][sel]),
            color="#d62728",
            lw=1.0,
            label="simulated (fitted road)",
        )
        fa, pa = result.analytic[channel]
        ax.loglog(fa, pa, color="#d62728", lw=0.8, ls="--", label="model, analytic")
        rms = s.wheel_noise_rms_g if channel == "wheel" else s.body_noise_rms_g
        ax.axhline(
            result.noise_floor[channel],
            color="#555555",
            lw=0.8,
            ls=":",
            label=f"sensor-noise floor ({rms * 1e3:g} mg rms)",
        )
        for band, (f1, f2) in VALIDATION_BANDS.items():
            ax.axvspan(max(f1, f[1]), f2, color=_COLOURS[band], zorder=0, lw=0)
        ax.set_xlim(f[1], s.analysis_rate_hz / 2)
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel(f"PSD of {channel} acceleration [(m/s^2)^2/Hz]")
        ax.set_title(f"{channel.capitalize()} acceleration: measured against simulated")
        ax.grid(True, which="major", color="#cccccc", lw=0.5)
        ax.legend(fontsize=8)
        doc.figure(
            fig,
            f"validation_{channel}",
            f"{channel.capitalize()} acceleration PSD, bands shaded (0-20, 20-50, 50-100, 100-500 Hz)",
        )
    doc.section("Agreement per band")
    doc.paragraph(
        "Mean log-PSD error 10 log10(P_sim / P_meas) over each band's bins [dB]: positive where the model "
        "gives more vibration than measured. The model form is not fitted away. noise_limited: the measured "
        "PSD lies within 3 dB of the sensor-noise floor there (the accelerometers' rms noise, white over the "
        "record's band), so the record holds noise, not vibration, and a negative error says nothing of the model."
    )
    doc.table(result.metrics_frame().set_index(["channel", "band"]), "validation_metrics.csv")
    peaks = pd.DataFrame(result.peaks).T
    peaks.index.name = "peak"
    doc.table(peaks, "validation_peaks.csv")
    doc.section("Band RMS, measured against model")
    doc.paragraph(
        "The acceleration RMS per quartercar band [m/s^2]: measured (its Welch PSD integrated), the model's exact "
        "value on the fitted road, and the 95 % interval that a record of this length of the model would show "
        "(chi-square with 2 B_e T degrees of freedom, B_e the band's effective bandwidth): a measured value outside "
        "it is more than the record's own scatter."
    )
    rows = [
        {
            "band": band,
            "channel": channel,
            **values,
            "inside": values["model_low"] <= values["measured"] <= values["model_high"],
        }
        for band, channels in result.extra.get("band_rms", {}).items()
        for channel, values in channels.items()
    ]
    if rows:
        doc.table(pd.DataFrame(rows).set_index(["band", "channel"]), "validation_band_rms.csv")
    doc.section("Settings")
    doc.key_values(
        {
            **{k: v for k, v in result.to_dict()["settings"].items()},
            "parameter set": result.parameters.name,
            "measured file": result.source,
            "record [s]": f"{result.extra['duration_s']:.1f}",
            "Welch segments": result.confidence["segments"],
            "command": command,
        }
    )
    out_dir.write_json("validation.json", result.to_dict())
    report = doc.write(
        "Wheel-centre and body accelerations compared with a simulation of the same vehicle on a road "
        "of equivalent roughness (quartercar docs/model.md, 'Validation against measurements')."
    )
    out_dir.finish()
    return out_dir.path / report.name
