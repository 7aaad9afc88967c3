"""Validation against measured accelerations (``docs/model.md``, "Validation against measurements").

Workflow: load the measured wheel-centre and body accelerations, resample to 1 024 Hz, Welch PSDs
with confidence bounds; fit the road roughness ``G_d(n0)`` on the wheel PSD; simulate the vehicle
(passive) at the measured speed on a road of the fitted roughness; compare per channel and band.

On the whole car (``ValidationSettings(vehicle="car", corner="fl")``) the measured wheel and body are one corner's
(``fl_wheel_acc``, ``fl_body_acc``) and the model is that corner of the passive car on its two tracks, the rear a
wheelbase behind (its exact PSDs and band values; the simulation the car's).

The fit is a least-squares problem in log PSD that has a closed form: for a linear model the
wheel PSD is proportional to ``G_d(n0)``, ``P_model(f) = G_d(n0) U(f)`` with ``U`` the analytic
PSD for unit roughness (road high-pass included), so minimising
``sum_f (log P_meas(f) - log G_d - log U(f))^2`` over the fit band gives
``log G_d = mean_f (log P_meas - log U)``. The model form is not fitted away: the residual in each
band is reported as the mean log-PSD error in dB, ``10 log10(P_sim / P_meas)`` averaged over the
band's bins.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from ..analysis.bands import analytic_psd
from ..case import Case
from ..errors import InputError
from ..metrics.measurements import G, Measurement, psd_with_confidence, resample
from ..metrics.spectra import Spectrum
from ..model.parameter_files import resolve_parameters
from ..model.parameters import ParameterSet
from ..road.roughness import DEFAULT_N_MIN, RoadRoughness, nearest_class
from ..specs.run import RoadSpec, RunSpec
from .settings import ValidationSettings

__all__ = ["ValidationSettings", "ValidationResult", "fit_roughness", "validate"]

VALIDATION_BANDS = {"0-20": (0.0, 20.0), "20-50": (20.0, 50.0), "50-100": (50.0, 100.0), "100-500": (100.0, 500.0)}
CHANNELS = {"wheel": "wheel_acc", "body": "body_acc"}


def channels(settings: ValidationSettings) -> dict[str, str]:
    """Measured channel -> the model's output: a corner's, or on the car the named corner's (``fl_wheel_acc``)."""
    prefix = f"{settings.corner}_" if settings.vehicle == "car" else ""
    return {channel: prefix + name for channel, name in CHANNELS.items()}


def _exact_psd(case: Case, frequency_hz: np.ndarray, names) -> dict:
    """The passive model's exact one-sided PSDs [unit^2/Hz]: the corner's analytic form, or the car's."""
    if case.is_car:
        return {name: case.psd(name, frequency_hz, method="continuous") for name in names}
    return analytic_psd(case.system(), case.roughness, frequency_hz, list(names))


def _exact_band_rms(case: Case, names, bands: dict) -> dict:
    """``{band: {output: RMS}}`` of the passive model, exact (Lyapunov for the corner, the car's quadrature)."""
    if case.is_car:
        from ..analysis.car import band_table
        from ..car_case import car_continuous_spectra

        psd, points = car_continuous_spectra(case)
        return band_table(psd, bands, {b: tuple(names) for b in bands}, points)
    from ..analysis.bands import analytic_band_statistics

    stats = analytic_band_statistics(case.system(), case.roughness, {b: tuple(names) for b in bands}, dict(bands))
    return {band: {name: stats.value(band, name) for name in names} for band in bands}


PEAK_RANGES = {"body": (0.5, 4.0), "wheel": (5.0, 30.0)}


@dataclass
class ValidationResult:
    parameters: Any  # a ParameterSet, or the car's CarParameters
    settings: ValidationSettings
    fitted_gd_n0: float
    equivalent_class: str
    measured: Spectrum
    confidence: dict
    simulated: Spectrum
    analytic: dict
    band_errors_db: dict
    peaks: dict
    source: str
    extra: dict = field(default_factory=dict)
    units: dict = field(default_factory=dict)
    synthetic: bool = False
    noise_floor: dict = field(default_factory=dict)

    def noise_limited(self, channel: str, band: str) -> bool:
        """True when the measured PSD of ``channel`` is within 3 dB of the sensor-noise floor over ``band``."""
        f, p = self.measured.frequency_hz, self.measured.psd[channel]
        f1, f2 = VALIDATION_BANDS[band]
        sel = (f >= max(f1, f[1])) & (f <= f2)
        return bool(sel.any() and np.median(p[sel]) < 2.0 * self.noise_floor[channel])

    def to_dict(self) -> dict:
        return {
            "source": self.source,
            "settings": asdict(self.settings),
            "parameters": self.parameters.to_dict(),
            "fitted_gd_n0": self.fitted_gd_n0,
            "fitted_gd_n0_unit": "m^3",
            "equivalent_iso8608_class": self.equivalent_class,
            "band_errors_db": self.band_errors_db,
            "peaks": self.peaks,
            "units": self.units,
            "synthetic_record": self.synthetic,
            "sensor_noise_floor_psd": {ch: {"value": v, "unit": "(m/s^2)^2/Hz"} for ch, v in self.noise_floor.items()},
            "welch": {
                "resolution_hz": self.measured.resolution_hz,
                "segments": self.confidence["segments"],
                "dof": self.confidence["dof"],
                "confidence": self.confidence["confidence"],
            },
            **self.extra,
        }

    def metrics_frame(self):
        import pandas as pd

        rows = [
            {"channel": ch, "band": band, "mean_log_psd_error_db": err, "noise_limited": self.noise_limited(ch, band)}
            for ch, bands in self.band_errors_db.items()
            for band, err in bands.items()
        ]
        return pd.DataFrame(rows)


def fit_roughness(
    frequency_hz: np.ndarray,
    wheel_psd: np.ndarray,
    model_name: str,
    parameters: ParameterSet,
    speed_mps: float,
    band_hz: tuple = (5.0, 50.0),
    n_min: float = DEFAULT_N_MIN,
    dof: float | None = None,
    settings: ValidationSettings | None = None,
) -> float:
    """``G_d(n0)`` [m^3] that best matches the measured wheel PSD in log over ``band_hz`` (closed form).

    ``settings``: with ``vehicle="car"``, the wheel is that corner's of the car (``parameters`` a car).
    ``dof``: degrees of freedom of the Welch estimate. The log of a chi-square estimate is biased,
    ``E[log P_hat] = log P + psi(nu/2) - log(nu/2)`` (about ``-1/nu``: -2.8 % for 36 degrees of
    freedom); the fit removes that bias when ``dof`` is given.
    """
    f1, f2 = band_hz
    sel = (frequency_hz >= f1) & (frequency_hz <= f2) & (wheel_psd > 0)
    if sel.sum() < 3:
        raise InputError(f"the fit band {f1:g}-{f2:g} Hz holds fewer than 3 PSD bins")
    if settings is not None and settings.vehicle == "car":
        wheel = channels(settings)["wheel"]
        unit_case = Case(
            model_name,
            parameters,
            vehicle="car",
            road=RoadSpec(road_class=None, gd_n0=1.0, speed_mps=speed_mps, n_min=n_min),
        )
        model = _exact_psd(unit_case, frequency_hz[sel], [wheel])[wheel]
    else:
        unit = RoadRoughness(1.0, speed_mps, "unit", n_min)
        model = analytic_psd(Case(model_name, parameters).system(), unit, frequency_hz[sel], ["wheel_acc"])["wheel_acc"]
    log_gd = np.mean(np.log(wheel_psd[sel]) - np.log(model))
    if dof is not None:
        from scipy.special import digamma

        log_gd -= digamma(dof / 2) - np.log(dof / 2)
    return float(np.exp(log_gd))


def _band_error_db(f, simulated, measured, band):
    sel = (f >= max(band[0], f[1])) & (f <= band[1]) & (measured > 0) & (simulated > 0)
    return float(np.mean(10 * np.log10(simulated[sel] / measured[sel]))) if sel.any() else float("nan")


def _peak(f, p, band):
    sel = (f >= band[0]) & (f <= band[1])
    return float(f[sel][np.argmax(p[sel])])


def _nearest_class(gd_n0: float) -> str:
    return nearest_class(gd_n0)


def band_rms(case: Case, names: dict, f: np.ndarray, spectrum: Spectrum, duration_s: float) -> dict:
    """Measured against model band RMS for the bands 0-20, 20-50 and 50-500 Hz, per channel (``names``: channel ->
    the model's output, :func:`channels`).

    ``measured``: the measured Welch PSD integrated over the band (bands above the record's Nyquist frequency
    are left out); ``model``: the model's exact band RMS on the fitted road (``case``: the passive model at the
    fitted roughness, the loop the fit uses); ``model_low``, ``model_high``: the 95 % interval of the RMS a record
    of ``duration_s`` of the model would show. A band's mean square from a record of length T of a Gaussian
    process is ``sigma^2 chi^2_nu / nu`` with ``nu = 2 B_e T`` and the band's effective bandwidth
    ``B_e = (int S)^2 / int S^2`` (Bendat and Piersol, *Random Data*, 4th ed., sec. 8.2), so the interval is
    ``model * sqrt(chi^2_nu(0.025, 0.975) / nu)`` (``B_e`` from the exact PSD on a 2001-point grid: it needs a few
    digits only).
    """
    from scipy.stats import chi2

    from ..metrics.bands import BANDS
    from ..metrics.spectra import band_power

    outputs = tuple(names.values())
    exact = _exact_band_rms(case, outputs, dict(BANDS))
    out: dict = {}
    for band, (f1, f2) in BANDS.items():
        if f2 > f[-1] * (1 + 1e-9):
            continue
        grid = np.linspace(max(f1, 1e-3), f2, 2001)
        psd = _exact_psd(case, grid, outputs)
        out[band] = {}
        for channel, name in names.items():
            model = exact[band][name]
            power = float(np.trapezoid(psd[name], grid))
            squared = float(np.trapezoid(psd[name] ** 2, grid))
            nu = 2.0 * (power**2 / squared) * duration_s if squared > 0 else np.inf
            low, high = (np.sqrt(chi2.ppf(q, nu) / nu) if np.isfinite(nu) else 1.0 for q in (0.025, 0.975))
            measured = float(np.sqrt(band_power(f, spectrum.psd[channel], f1, f2)))
            out[band][channel] = {
                "measured": measured,
                "model": model,
                "model_low": model * low,
                "model_high": model * high,
            }
    return out


def validate(
    measurement: Measurement,
    parameters: Any = "test-vehicle-front",
    settings: ValidationSettings | None = None,
) -> ValidationResult:
    """Fit the roughness on the wheel PSD and compare measured and simulated PSDs per channel and band.

    Parameters
    ----------
    measurement : Measurement
        With channels ``"wheel"`` and ``"body"`` [m/s^2].
    parameters : ParameterSet, CarParameters or str
        The measured vehicle: a corner's set (default ``test-vehicle-front``), or with ``settings.vehicle = "car"``
        a car (``c-class-car``, a car file), measured at ``settings.corner``.
    """
    if settings is None:
        raise InputError("validate needs ValidationSettings(speed_mps=...): the measurement's speed is never assumed")
    s = settings
    if s.vehicle == "car":  # a car: its name, file or object (c-class-car, ...)
        from ..car_case import car_parameters

        p: Any = car_parameters(parameters, "validate")
    else:
        p = resolve_parameters(parameters)
    names = channels(s)
    for channel in CHANNELS:
        if channel not in measurement.channels:
            raise InputError(f"{measurement.source}: the measurement needs a '{channel}' channel")
    measured = resample(measurement, s.analysis_rate_hz)
    spectrum, confidence = psd_with_confidence(measured.channels, s.analysis_rate_hz, s.resolution_hz)
    f = spectrum.frequency_hz
    gd = fit_roughness(f, spectrum.psd["wheel"], s.model, p, s.speed_mps, s.fit_band_hz, s.n_min, confidence["dof"], s)
    # time-domain simulation of the same length, resampled and estimated exactly like the measurement
    case = Case(
        s.model,
        p,
        vehicle=s.vehicle,
        road=RoadSpec(road_class=None, gd_n0=gd, speed_mps=s.speed_mps, n_min=s.n_min),
        run=RunSpec(measurement.duration_s, 0.0, s.seed, tuple(names.values())),
    )
    run = case.simulate()
    skip = int(round(min(2.0, 0.1 * measurement.duration_s) * run.sample_rate_hz))  # start-up transient
    simulated_record = Measurement(
        {ch: run.signals[out][skip:] for ch, out in names.items()}, run.sample_rate_hz, "simulation"
    )
    simulated_record = resample(simulated_record, s.analysis_rate_hz)
    sim_spectrum = welch_psd_like(simulated_record, spectrum)
    psd = _exact_psd(case, f[f > 0], names.values())
    analytic = {ch: (f[f > 0], psd[out]) for ch, out in names.items()}
    errors = {
        ch: {
            band: _band_error_db(f, sim_spectrum.psd[ch], spectrum.psd[ch], edges)
            for band, edges in VALIDATION_BANDS.items()
            if edges[0] < s.analysis_rate_hz / 2
        }
        for ch in CHANNELS
    }
    peaks = {
        ch: {
            "measured_hz": _peak(f, spectrum.psd[ch], PEAK_RANGES[ch]),
            "simulated_hz": _peak(f, sim_spectrum.psd[ch], PEAK_RANGES[ch]),
        }
        for ch in CHANNELS
    }
    rms = band_rms(case, names, f, spectrum, measurement.duration_s)
    noise = {"wheel": s.wheel_noise_rms_g, "body": s.body_noise_rms_g}
    floor = {ch: (rms * G) ** 2 / (measurement.sample_rate_hz / 2) for ch, rms in noise.items()}
    return ValidationResult(
        p,
        s,
        gd,
        _nearest_class(gd),
        spectrum,
        confidence,
        sim_spectrum,
        analytic,
        errors,
        peaks,
        measurement.source,
        {"duration_s": measurement.duration_s, "band_rms": rms},
        dict(measurement.units),
        measurement.is_synthetic,
        floor,
    )


def welch_psd_like(record: Measurement, reference: Spectrum) -> Spectrum:
    """A Welch PSD of ``record`` with the segment length of ``reference``."""
    from ..metrics.spectra import welch_psd

    return welch_psd(record.channels, record.sample_rate_hz, segment_s=reference.segment_s)
