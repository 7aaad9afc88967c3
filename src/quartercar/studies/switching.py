"""The switching study: what semi-active switching adds in 50-500 Hz and how much the valve takes out.

Imports no numpy (the CLI builds its flags from the settings here).

Skyhook, groundhook and hybrid laws with on-off, 16-level and continuous commands and valve time
constants of 0, 5, 10 and 20 ms, each a run of the damper loop as built (:mod:`quartercar.engine.damper`) on
the same road, beside the passive damper and the LQR: band metrics, the wheel-to-body coherence per band
(what road-noise cancellation relies on), and the spectra of the body acceleration and of the damper
force (``docs/model.md``, "Semi-active dampers as built"). On the whole car (a car base case) the dampers of all
four corners switch, each with its own law (``quartercar.engine.car_dampers``), and the study reads the front-left
corner: its body, wheel, travel, tire load and damper, as the corner's study reads the quarter car's.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace

from ..case import Case
from ..errors import InputError, unknown_name_error
from ..specs.controllers import LqrSpec, SemiActiveSpec
from ..specs.run import RunSpec

__all__ = ["SwitchingSettings", "SwitchingResult", "run_switching_study"]

LAWS = ("skyhook", "groundhook", "hybrid")
#: The corner of the whole car the study reads.
CORNER = "fl_"
COMMANDS = ("on-off", "stepped", "continuous")


@dataclass(frozen=True)
class SwitchingSettings:
    """The grid of the study and the base case (model, road, loop, record)."""

    laws: tuple = LAWS
    commands: tuple = COMMANDS
    valve_ms: tuple = (0.0, 5.0, 10.0, 20.0)
    base: Case = field(default_factory=lambda: Case("hfm-rb", run=RunSpec(60.0)))

    def __post_init__(self) -> None:
        for name in self.laws:
            if name not in LAWS:
                raise unknown_name_error("semi-active law", name, LAWS, "--laws")
        for name in self.commands:
            if name not in COMMANDS:
                raise unknown_name_error("valve command", name, COMMANDS, "--commands")
        if not self.laws or not self.commands or not self.valve_ms:
            raise InputError("the switching study needs at least one law, one command and one valve time constant")
        for tau in self.valve_ms:
            if not (isinstance(tau, (int, float)) and 0 <= tau < float("inf")):
                raise InputError(f"--valve-ms must be finite and >= 0, got {tau!r}")

    def cases(self) -> dict[str, Case]:
        """Label -> Case: ``passive``, ``lqr``, then ``<law> <command> <tau> ms``."""
        prefix = CORNER if self.base.is_car else ""
        outputs = tuple(prefix + n for n in ("body_acc", "susp_defl", "tire_load", "damper_force", "damper_vel"))
        run = replace(self.base.run, outputs=(*outputs, prefix + "wheel_acc"))
        active = replace(run, outputs=(*outputs[:3], prefix + "force", prefix + "wheel_acc", prefix + "damper_force"))
        cases = {"passive": replace(self.base, run=active), "lqr": replace(self.base, controller=LqrSpec(), run=active)}
        for law in self.laws:
            for command in self.commands:
                for tau in self.valve_ms:
                    spec = SemiActiveSpec(kind=law, command=command, valve_time_constant_s=tau / 1e3)
                    cases[f"{law} {command} {tau:g} ms"] = replace(self.base, controller=spec, run=run)
        return cases

    def to_dict(self) -> dict:
        return {
            "laws": list(self.laws),
            "commands": list(self.commands),
            "valve_ms": [float(t) for t in self.valve_ms],
            "case": self.base.to_dict(),
        }


@dataclass(frozen=True)
class SwitchingResult:
    """Per run: metrics (``rows``) and spectra (``spectra``: label -> (f [Hz], body_acc PSD, damper force PSD))."""

    settings: SwitchingSettings
    rows: dict
    spectra: dict
    elapsed_s: float

    def frame(self):
        import pandas as pd

        frame = pd.DataFrame(self.rows).T
        frame.index.name = "run"
        return frame

    def to_dict(self) -> dict:
        return {"settings": self.settings.to_dict(), "runs": self.rows, "elapsed_s": self.elapsed_s}


def _damper_force_band(f1: float, f2: float, spectrum) -> float:
    from ..metrics.spectra import band_power

    return math.sqrt(band_power(spectrum.frequency_hz, spectrum.psd["damper_force"], f1, f2))


def _corner_view(result):
    """The car's run as the study's corner sees it: :data:`CORNER`'s signals under the corner's names."""
    from ..engine.result import SimulationResult

    signals = {name.removeprefix(CORNER): value for name, value in result.signals.items() if name.startswith(CORNER)}
    return SimulationResult(
        signals, result.sample_rate_hz, result.commands, result.control_rate_hz, result.transient_s, result.settings
    )


def run_switching_study(settings: SwitchingSettings, log=None) -> SwitchingResult:
    """Every run of the grid (about 0.3 s per 60 s run, compiled), with its metrics and spectra."""
    from ..metrics.spectra import welch_psd

    started = time.perf_counter()
    rows, spectra = {}, {}
    for label, case in settings.cases().items():
        result = _corner_view(case.simulate()) if case.is_car else case.simulate()
        stats = result.metrics()
        row = {**stats.indicators(), **{k: v for k, v in stats.extra.items() if k.startswith("coherence ")}}
        names = ["body_acc"] + (["damper_force"] if "damper_force" in result.signals else [])
        spectrum = welch_psd({n: result.steady(n) for n in names}, result.sample_rate_hz, 1.0)
        if "damper_force" in result.signals:
            row["damper_force 0-20"] = _damper_force_band(0.0, 20.0, spectrum)
            row["damper_force 50-500"] = _damper_force_band(50.0, 500.0, spectrum)
        row["coherence_bias_floor"] = stats.extra.get("coherence_bias_floor", float("nan"))
        rows[label] = {k: float(v) for k, v in row.items()}
        spectra[label] = (spectrum.frequency_hz, spectrum.psd["body_acc"], spectrum.psd.get("damper_force"))
        if log:
            log(f"{label}: body_acc 50-500 {row['body_acc 50-500']:.4g} m/s^2")
    return SwitchingResult(settings, rows, spectra, time.perf_counter() - started)
