"""The published study (``docs/model.md``, "Report").

Modal tables with deviations, Bode responses, LQR gains, and the band comparisons of the
passive (P-LFM, P-HFM-RT, P-HFM-RB) and LQR-controlled (A-LFM, A-HFM-RT, A-HFM-RB,
A-HFM-RB-AD1) variants with ``dX`` and ``C_i``, each both exact (the digital loop that runs, without
simulation; the passive car's continuous loop) and, beside the active variants' continuous counterpart,
and time domain (the sampled-data loop at the control rate on one shared seeded road), with
body-acceleration spectra and the actuator force history.
"""

from __future__ import annotations

import platform
import time
import warnings
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from .. import __version__
from ..analysis.frequency import FrequencyResponse
from ..analysis.modal import ModalResult, modal_deviation
from ..case import Case
from ..control.lqr import LqrDesign
from ..errors import RoadModelWarning
from ..execution import map_cases
from ..metrics.bands import BandStatistics
from ..metrics.spectra import Spectrum, welch_psd
from ..metrics.statistics import Comparison, compare_variants
from ..model.parameter_files import resolve_parameters
from ..model.parameters import ParameterSet
from .settings import StudySettings

__all__ = ["StudySettings", "StudyResult", "run_published_study", "REFERENCE_MODELS"]

REFERENCE_MODELS = ("lfm", "hfm-rt", "hfm-rb")
_LABEL = {"lfm": "LFM", "hfm-rt": "HFM-RT", "hfm-rb": "HFM-RB"}
PASSIVE = tuple(f"P-{_LABEL[n]}" for n in REFERENCE_MODELS)
ACTIVE = tuple(f"A-{_LABEL[n]}" for n in REFERENCE_MODELS) + ("A-HFM-RB-AD1",)


@dataclass
class StudyResult:
    """Everything the published study computes; the report only reads it."""

    parameters: ParameterSet
    settings: StudySettings
    modal: dict[str, ModalResult]
    modal_deviation: dict[str, dict]
    bode: list[FrequencyResponse]
    bode_active: list[FrequencyResponse]
    lqr: dict[str, LqrDesign]
    exact: dict[str, BandStatistics]  # the loop as it runs: sampled-data (LQR variants), continuous (passive)
    passive: Comparison
    active: Comparison
    time_domain: dict[str, BandStatistics] = field(default_factory=dict)
    passive_time: Comparison | None = None
    active_time: Comparison | None = None
    spectra: dict[str, Spectrum] = field(default_factory=dict)
    exact_spectra: dict[str, tuple] = field(default_factory=dict)
    continuous: dict[str, BandStatistics] = field(default_factory=dict)  # the LQR variants' continuous counterpart
    force_window: dict[str, tuple] = field(default_factory=dict)
    controllers: dict[str, BandStatistics] = field(default_factory=dict)
    mpc_solves: dict = field(default_factory=dict)
    control_rate: Any = None
    reproduction: Any = None  # the reproduction's own result (ReproductionResult) at the study's record length
    drivers: dict = field(default_factory=dict)  # "P-HFM-RB" | "A-HFM-RB" -> local SensitivityResult
    pareto: Any = None  # the full-band front of A-HFM-RB-AD1 (ParetoResult)
    switching: Any = None  # the compact semi-active switching study (SwitchingResult)
    road_felt: Any = None  # the random road with and without the tire's enveloping (RoadFeltResult)
    tire_ring: Any = None  # the rigid ring against the flexible ring with its cavity (TireRingResult)
    whole_car: Any = None  # the variants on the whole car (WholeCarResult)
    at_the_ear: dict = field(default_factory=dict)  # variant -> InteriorNoise (the sound at the ear, RNC)
    runtime_s: float = 0.0
    environment: dict = field(default_factory=dict)

    def _repr_html_(self) -> str:
        """The exact passive and active band tables (what the report opens with) as notebook tables."""
        from .._html import frame_html

        return frame_html(self.passive.to_frame(), "passive models, exact") + frame_html(
            self.active.to_frame(), "LQR variants, exact (the digital loop that runs)"
        )

    def to_dict(self) -> dict:
        data = {
            "settings": self.settings.to_dict(),
            "environment": self.environment,
            "parameters": self.parameters.to_dict(),
            "modal": {k: v.to_dict() for k, v in self.modal.items()},
            "modal_deviation": self.modal_deviation,
            "lqr": {k: v.to_dict() for k, v in self.lqr.items()},
            "bands_passive_exact": self.passive.to_dict(),
            "bands_active_exact": self.active.to_dict(),
            "statistics_exact": {k: v.to_dict() for k, v in self.exact.items()},
            "statistics_continuous": {k: v.to_dict() for k, v in self.continuous.items()},
            "runtime_s": self.runtime_s,
        }
        if self.time_domain and self.passive_time is not None and self.active_time is not None:
            data["bands_passive_time"] = self.passive_time.to_dict()
            data["bands_active_time"] = self.active_time.to_dict()
            data["statistics_time"] = {k: v.to_dict() for k, v in self.time_domain.items()}
            data["controllers_hfm_rb_ad1"] = {k: v.to_dict() for k, v in self.controllers.items()}
            data["mpc_solves"] = self.mpc_solves
        if self.control_rate is not None:
            data["control_rate"] = self.control_rate.to_dict()
        if self.reproduction is not None:
            data["reproduction"] = self.reproduction.to_dict()
        if self.drivers:
            data["drivers"] = {k: v.to_dict() for k, v in self.drivers.items()}
        if self.pareto is not None:
            data["pareto"] = self.pareto.to_dict()
        if self.switching is not None:
            data["switching"] = self.switching.to_dict()
        if self.road_felt is not None:
            data["road_felt"] = self.road_felt.to_dict()
        if self.tire_ring is not None:
            data["tire_ring"] = self.tire_ring.to_dict()
        if self.whole_car is not None:
            data["whole_car"] = self.whole_car.to_dict()
        if self.at_the_ear:
            data["at_the_ear"] = {k: v.to_dict() for k, v in self.at_the_ear.items()}
        return data


def run_published_study(
    parameters: ParameterSet | str | None = None,
    settings: StudySettings | None = None,
    control_rate=None,
    executor=None,
    progress: bool | None = False,
    log=None,
) -> StudyResult:
    """Run the published study for one vehicle.

    Parameters
    ----------
    parameters : ParameterSet or str
        Default the parameters of the settings' base case (the C-class set).
    settings : StudySettings, optional
    control_rate : ControlRateSettings, optional
        Also run the control-rate study with these settings (its cases go to ``executor``).
    log : callable, optional
        Called with a line of text as each stage starts (the CLI prints them as progress).
    """
    start = time.perf_counter()
    note = log or (lambda text: None)
    note("modes, frequency responses, LQR and exact band statistics")
    s = settings or StudySettings()
    p = resolve_parameters(parameters) if parameters is not None else s.base.parameters
    variants = {f"P-{_LABEL[n]}": s.case(p, n) for n in REFERENCE_MODELS}
    variants.update({f"A-{_LABEL[n]}": s.case(p, n, "lqr") for n in REFERENCE_MODELS})
    variants["A-HFM-RB-AD1"] = s.case(p, "hfm-rb", "lqr", "first-order")
    modal = {name: variants[f"P-{_LABEL[name]}"].modal() for name in REFERENCE_MODELS}
    deviation = {name: modal_deviation(modal["lfm"], modal[name]) for name in REFERENCE_MODELS[1:]}
    lqr = {name: variants[f"A-{_LABEL[name]}"].lqr_design() for name in REFERENCE_MODELS}
    exact = {name: case.bands() for name, case in variants.items()}  # each variant's exact method (Case.method)

    def comparison(statistics, names):
        return compare_variants({n: statistics[n].indicators() for n in names})

    bode = [variants[n].frequency_response("body_acc") for n in PASSIVE]
    bode_active = [variants[n].frequency_response("body_acc") for n in ACTIVE]
    result = StudyResult(
        p,
        s,
        modal,
        deviation,
        bode,
        bode_active,
        lqr,
        exact,
        comparison(exact, PASSIVE),
        comparison(exact, ACTIVE),
    )
    result.continuous = {name: variants[name].bands("continuous") for name in ACTIVE}
    if s.time_domain:
        note(f"{len(variants) + 1} time-domain runs of {s.duration_s:g} s (sampled loop at {s.control_rate_hz:g} Hz)")
        _time_domain(result, variants, executor, progress)
    from .sensitivity import local_sensitivity

    result.drivers = {name: local_sensitivity(variants[name]) for name in ("P-HFM-RB", "A-HFM-RB")}
    from .road_felt import run_road_felt

    note("the road the tire feels: point contact, moving mean and tandem cam, exact")
    result.road_felt = run_road_felt(variants)
    from .tire_ring import run_tire_ring

    note("the tire above 100 Hz: rigid ring against flexible ring with its cavity, exact")
    result.tire_ring = run_tire_ring(variants)
    from .whole_car import run_whole_car

    note("the whole car: the seat against the quarter car, the tracks' coherence, the ECS on the car, exact")
    result.whole_car = run_whole_car(variants, result.exact)
    from .noise import run_at_the_ear

    note("at the ear: passive, LQR, LQG and skyhook as built through the synthetic NTF, with the RNC's potential")
    result.at_the_ear = run_at_the_ear(variants, s.time_domain, s.duration_s)
    if s.time_domain:
        from .pareto import ParetoSettings, run_pareto
        from .reproduction import reproduce

        note(f"published claims: the reproduction at the published settings, {s.duration_s:g} s records")
        result.reproduction = reproduce(executor=executor, sensitivity=False, duration_s=s.duration_s)
        ad1 = variants["A-HFM-RB-AD1"]  # its front: 3 weights, records of at most 30 s (budget: 1.5 s of the study)
        base = replace(ad1, run=replace(ad1.run, duration_s=min(s.duration_s, 30.0)))
        note("full-band front: LQR and LQG at 3 band weights, exact")
        result.pareto = run_pareto(ParetoSettings(hf_weights=(0.0, 10.0, 100.0), base=base))
        from .switching import SwitchingSettings, run_switching_study

        passive = variants["P-HFM-RB"]  # skyhook on-off and continuous, valve at once and 10 ms (budget: 2 s)
        base = replace(passive, run=replace(passive.run, duration_s=min(s.duration_s, 30.0)))
        note(f"semi-active switching: skyhook, 2 commands x 2 valves, {base.run.duration_s:g} s each")
        compact = SwitchingSettings(("skyhook",), ("on-off", "continuous"), (0.0, 10.0), base=base)
        result.switching = run_switching_study(compact)
    if control_rate is not None:
        from .control_rate import run_control_rate_study

        rates = control_rate.rate_list()
        loops = len(rates) * len(control_rate.delays) * len(control_rate.actuators)
        note(f"control-rate study: {loops} exact sampled loops ({min(rates):g} to {max(rates):g} Hz)")
        result.control_rate = run_control_rate_study(p, control_rate, executor, progress)
    result.runtime_s = time.perf_counter() - start
    import osqp
    import scipy

    result.environment = {
        "quartercar": __version__,
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "osqp": osqp.__version__,
        "platform": platform.platform(),
        "runtime_s": result.runtime_s,
    }
    return result


def _simulate_variant(variant: tuple) -> dict:
    """One time-domain run of the study (top level, picklable: runs in a worker process)."""
    name, case = variant
    plant, controller = case.prepare()
    with warnings.catch_warnings():  # said once by the parent (a worker would print it once per run)
        warnings.simplefilter("ignore", RoadModelWarning)
        run = case.simulate(prepared=(plant, controller))
    out = {"statistics": run.metrics(), "spectrum": welch_psd({"body_acc": run.steady("body_acc")}, run.sample_rate_hz)}
    if case.controller.kind != "passive":
        t0 = case.run.transient_s
        i0, i1 = (int(round(t * run.sample_rate_hz)) for t in (t0 + 1.0, t0 + 1.1))
        out["force_window"] = (np.arange(i0, i1) / run.sample_rate_hz, run.signals["force"][i0:i1].copy())
    if case.controller.kind == "mpc":
        out["mpc_solves"] = controller.stats.summary(case.loop.control_period_s)
    return out


def _time_domain(result: StudyResult, variants: dict[str, Case], executor, progress) -> None:
    s = result.settings
    cases = list(variants.items())
    cases.append(("MPC", s.case(result.parameters, "hfm-rb", "mpc", "first-order")))  # LQR vs MPC vs passive
    runs = dict(zip([c[0] for c in cases], map_cases(_simulate_variant, cases, executor, progress, "study runs")))
    grid = np.linspace(0.05, 500.0, 5000)
    for name, case in variants.items():
        result.time_domain[name] = runs[name]["statistics"]
        result.spectra[name] = runs[name]["spectrum"]
        result.exact_spectra[name] = (grid, case.psd("body_acc", grid))
        if "force_window" in runs[name]:
            result.force_window[name] = runs[name]["force_window"]
    result.passive_time = compare_variants({n: result.time_domain[n].indicators() for n in PASSIVE})
    result.active_time = compare_variants({n: result.time_domain[n].indicators() for n in ACTIVE})
    result.controllers = {
        "passive": result.time_domain["P-HFM-RB"],
        "LQR": result.time_domain["A-HFM-RB-AD1"],
        "MPC": runs["MPC"]["statistics"],
    }
    result.mpc_solves = runs["MPC"]["mpc_solves"]
