"""Reproduce the published results claim by claim, with the sensitivity that explains each difference.

Every claim of the source (Zhu, Zhang, Meng, Chen) is evaluated under the published settings (plant
step 1e-4 s, LQR at 1 kHz with ZOH, the 300/(s+300) actuator, weights 40, 100, 40, 16, the C-class
set, analysis signals sampled at 1000 Hz), given a verdict by a stated rule, and, when it is not
reproduced, re-evaluated under every modelling choice the source leaves open (a :class:`Choices`
axis), one at a time and then combined, to find the nearest (``docs/model.md``, "Reproduction").

Verdicts: signed band changes are *reproduced* within max(3 percentage points, 15 % of the published
value), *contradicted* when the signs differ and the model is more than 1 point from zero, else
*differ*; frequencies are reproduced within 3 %; bounds and ranges inside; qualitative claims by the
numbers that decide them. The source states no speed and no low-frequency road cut-off: the study's
defaults (20 m/s, n_min = 0.011 cycles/m) are used and shown as choices.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..case import Case
from ..execution import map_cases
from ..metrics.statistics import compare_variants
from ..model.parameter_files import get_parameter_set
from ..model.parameters import ParameterSet
from ..model.statespace import StateFeedback, closed_loop
from ..specs.controllers import ControllerSpec, LqrSpec, MpcSpec
from ..specs.run import ActuatorSpec, LoopSettings, RoadSpec, RunSpec

__all__ = ["Choices", "Claim", "CLAIMS", "AXES", "Evidence", "verdict", "evidence", "reproduce", "ReproductionResult"]

PASSIVE = ("P-LFM", "P-HFM-RT", "P-HFM-RB")
ACTIVE = ("A-LFM", "A-HFM-RT", "A-HFM-RB", "A-HFM-RB-AD1")
_MODEL = {"LFM": "lfm", "HFM-RT": "hfm-rt", "HFM-RB": "hfm-rb"}
_HIDDEN = ("ring_rel_disp", "ring_vel", "top_mount_rel_disp", "top_mount_vel")


@dataclass(frozen=True)
class Choices:
    """The modelling choices the source leaves open; the defaults are the published settings as we read them.

    Attributes
    ----------
    top_mount : {"series", "dual-path"}
        Kelvin-Voigt bushing in series with the strut, or the spring straight to the body.
    strut_damping : float, optional
        Residual strut damping c_sr [N s/m], everything else fixed.
    strut_damping_identity : float, optional
        c_sr [N s/m] with c_sb re-derived by the damping identity (c_sr -> 1500: a rigid bushing).
    bushing_damping : float, optional
        c_sb [N s/m]; 0 leaves the massless node without a damper, so it comes with a 0.5 kg top mount.
    top_mount_mass : float
        [kg].
    speed_mps, n_min : float
        Road speed [m/s] and low-frequency cut-off [cycles/m].
    road_method : {"white-velocity", "harmonic"}
    design : {"continuous", "discrete", "with-actuator"}
        LQR: continuous design emulated, dlqr at the control rate, or designed with the actuator state.
    hidden_gains : bool
        False: the gains on the ring and top-mount states are zero (the controller sees body and hub only).
    analysis : {"1 kHz anti-aliased", "1 kHz sampled", "10 kHz"}
        The signals the metrics are computed from.
    control_rate_hz, delay_periods : float
    """

    top_mount: str = "series"
    strut_damping: float | None = None
    strut_damping_identity: float | None = None
    bushing_damping: float | None = None
    top_mount_mass: float = 0.0
    speed_mps: float = 20.0
    n_min: float = 0.011
    road_method: str = "white-velocity"
    design: str = "continuous"
    hidden_gains: bool = True
    analysis: str = "1 kHz anti-aliased"
    control_rate_hz: float = 1000.0
    delay_periods: float = 0.0

    def parameters(self) -> ParameterSet:
        p = get_parameter_set("c-class")
        changes: dict[str, float] = {}
        if self.strut_damping is not None:
            changes["strut_damping"] = self.strut_damping
        if self.strut_damping_identity is not None:
            c_s, c_sr = p.suspension_damping, self.strut_damping_identity
            changes.update(strut_damping=c_sr, bushing_damping=1.0 / (1.0 / c_s - 1.0 / c_sr))
        if self.bushing_damping is not None:
            changes["bushing_damping"] = self.bushing_damping
            if self.bushing_damping == 0 and self.top_mount_mass == 0:
                changes["top_mount_mass"] = 0.5  # a massless node needs a damper: give it a little mass instead
        if self.top_mount_mass:
            changes["top_mount_mass"] = self.top_mount_mass
        if not changes:
            return p
        import warnings

        from ..errors import ParameterWarning

        with warnings.catch_warnings():  # a choice that breaks an identity on purpose
            warnings.simplefilter("ignore", ParameterWarning)
            return p.replace(keep_identities=False, **changes)

    def case(self, variant: str, duration_s: float = 100.0, seed: int = 1, controller: str = "") -> Case:
        """The Case of a published variant (``P-HFM-RB``, ``A-HFM-RB-AD1``, ...) under these choices."""
        active, name = variant[0] == "A", variant[2:].replace("-AD1", "")
        model = _MODEL[name]
        if model == "hfm-rb" and self.top_mount == "dual-path":
            model = "hfm-rb-dual-path"
        lag = variant.endswith("-AD1")
        spec: ControllerSpec = ControllerSpec()
        if controller == "mpc":
            spec = MpcSpec()
        elif active:
            design = "discrete" if self.design == "discrete" else "continuous"
            with_actuator = lag and self.design == "with-actuator"
            # a top mount with mass (or the actuator state) takes the force out of body_acc's feedthrough:
            # the cost then needs a small command weight, 1e-7 (m/s^2)^2/N^2 (R of the massless mount ~6e-6)
            massive = model.startswith("hfm-rb") and self.parameters().top_mount_mass > 0
            weight = 1e-6 if with_actuator else 1e-7 if massive else 0.0
            spec = LqrSpec(design=design, include_actuator=with_actuator, command_weight=weight)
        period = 1.0 / self.control_rate_hz
        return Case(
            model,
            self.parameters(),
            road=RoadSpec(speed_mps=self.speed_mps, n_min=self.n_min, method=self.road_method),
            actuator=ActuatorSpec("first-order" if lag else "ideal"),
            controller=spec,
            loop=LoopSettings(self.control_rate_hz, self.delay_periods * period),
            run=RunSpec(duration_s, 2.0, seed),
        )

    def feedback(self, case: Case):
        """The variant's state feedback with the hidden-state gains zeroed when asked (None: passive)."""
        fb = case.feedback()
        if fb is None or self.hidden_gains:
            return fb
        return StateFeedback(
            np.array([0.0 if s in _HIDDEN else g for s, g in zip(fb.state_names, fb.gain)]), fb.state_names
        )

    def describe(self) -> str:
        default = Choices()
        changed = [
            f"{f.name} = {getattr(self, f.name)}"
            for f in dataclasses.fields(self)
            if getattr(self, f.name) != getattr(default, f.name)
        ]
        return ", ".join(changed) or "the published settings"


@dataclass
class Evidence:
    """What the claims are judged on, for one set of choices."""

    choices: Choices
    analytic: dict  # variant -> BandStatistics (continuous loop, exact)
    peaks: dict  # model -> {"body", "wheel", "ring"} Bode peak of body_acc / road velocity [Hz]
    modal_deviation: dict  # "hfm-rt" | "hfm-rb" -> the deviations of modal_deviation
    timed: dict = field(default_factory=dict)  # variant (and "MPC") -> BandStatistics of the sampled loop
    force: dict = field(default_factory=dict)  # "peak", "p999" [N] of A-HFM-RB-AD1, "seed"
    rate100: dict = field(default_factory=dict)  # the 100 Hz run: largest peak, matched share above 100 Hz


def _bode_peaks(case: Case) -> dict:
    """Peaks of |body_acc / road velocity| in 0.5-3, 5-30 and 50-200 Hz [Hz] (the source's Figure 2)."""
    from ..analysis.frequency import frequency_response

    system = closed_loop(case.plant(), None)
    out = {}
    for label, (f1, f2) in {"body": (0.5, 3.0), "wheel": (5.0, 30.0), "ring": (50.0, 200.0)}.items():
        f = np.linspace(f1, f2, 4001)
        h = np.abs(frequency_response(system, f, "body_acc").response["body_acc"])
        i = int(np.argmax(h))
        out[label] = float(f[i]) if 0 < i < f.size - 1 else float("nan")  # an edge maximum is no peak
    return out


def analytic_evidence(choices: Choices) -> Evidence:
    """The exact (continuous-loop) evidence of one set of choices: milliseconds."""
    from ..analysis.bands import analytic_band_statistics
    from ..analysis.modal import modal_analysis, modal_deviation

    cases = {v: choices.case(v) for v in PASSIVE + ACTIVE}
    analytic = {
        v: analytic_band_statistics(closed_loop(c.plant(), choices.feedback(c)), c.roughness) for v, c in cases.items()
    }
    peaks = {c.model: _bode_peaks(c) for v, c in cases.items() if v in PASSIVE}
    modal = {v: modal_analysis(cases[v].build_model()) for v in PASSIVE}
    deviation = {cases[v].model: modal_deviation(modal["P-LFM"], modal[v]) for v in ("P-HFM-RT", "P-HFM-RB")}
    return Evidence(choices, analytic, peaks, deviation)


def _timed_run(job: tuple) -> dict:
    """One sampled-loop run (top level, picklable): statistics per analysis, and the force record's figures."""
    from ..control.base import StateFeedbackController

    choices, variant, duration_s, seed, controller = job
    case = choices.case(variant, duration_s, seed, controller)
    if controller == "mpc" or case.controller.kind == "passive":
        prepared = None
    else:
        prepared = (case.plant(), StateFeedbackController(choices.feedback(case)))
    run = case.simulate(prepared=prepared)
    out = {
        "10 kHz": run.metrics(),
        "1 kHz anti-aliased": run.decimate(1000, True).metrics(),
        "1 kHz sampled": run.decimate(1000, False).metrics(),
    }
    force = np.abs(run.steady("force"))
    return {"statistics": out, "force_peak": float(force.max()), "force_p999": float(np.percentile(force, 99.9))}


def _rate100_run(job: tuple) -> dict:
    """A-HFM-RB-AD1 at a 100 Hz control rate: the body-acceleration peaks above 20 Hz against the lines."""
    from ..metrics.spectra import find_peaks, welch_psd
    from .control_rate import match_peaks, predicted_lines

    choices, duration_s, seed = job
    case = dataclasses.replace(choices, control_rate_hz=100.0).case("A-HFM-RB-AD1", duration_s, seed)
    run = case.simulate()
    spectrum = welch_psd({"body_acc": run.steady("body_acc")}, run.sample_rate_hz, 1.0)
    peaks = find_peaks(spectrum, "body_acc", f_min=20.0, f_max=500.0)
    modes = {m.label: m.damped_frequency_hz for m in Case("hfm-rb", case.parameters).modal().modes}
    matches = match_peaks(peaks, predicted_lines(100.0, modes), tolerance_hz=2.0)
    largest = max(peaks, key=lambda p: p["psd"]) if peaks else None
    above = [m for m in matches if m["frequency_hz"] > 100.0]
    return {
        "largest_hz": largest["frequency_hz"] if largest else float("nan"),
        "ring_hz": modes.get("ring"),
        "matched_above_100": sum(m["matched"] for m in above),
        "peaks_above_100": len(above),
    }


def evidence(
    choices: Choices,
    duration_s: float = 100.0,
    seed: int = 1,
    executor=None,
    time_domain: bool = True,
    mpc: bool = True,
    rate100: bool = True,
) -> Evidence:
    """The full evidence: exact, and the sampled loop of every variant (and the MPC, and the 100 Hz run)."""
    ev = analytic_evidence(choices)
    if not time_domain:
        return ev
    jobs = [(choices, v, duration_s, seed, "") for v in PASSIVE + ACTIVE]
    if mpc:
        jobs.append((choices, "A-HFM-RB-AD1", duration_s, seed, "mpc"))
    runs = map_cases(_timed_run, jobs, executor)
    for (_, variant, _, _, controller), run in zip(jobs, runs):
        ev.timed["MPC" if controller else variant] = run["statistics"][choices.analysis]
        if variant == "A-HFM-RB-AD1" and not controller:
            ev.force = {"peak": run["force_peak"], "p999": run["force_p999"], "seed": seed, "duration_s": duration_s}
    if rate100:
        ev.rate100 = _rate100_run((choices, min(duration_s, 60.0), seed))
    return ev


# -- claims and verdicts ---------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Claim:
    """One published claim: how it is measured and judged.

    ``kind``: "signed" (a band change in %), "frequency" [Hz], "bound" (the model's value must be below
    ``published``), "range" (every value inside ``published = (low, high)``) or "qualitative".
    ``source``: "analytic" or "time", the evidence the verdict rests on.
    """

    id: str
    claim: str
    published: Any
    unit: str
    kind: str
    source: str
    explanation: str


def _dx(ev: Evidence, variant: str, indicator: str, timed: bool) -> float:
    stats = ev.timed if timed else ev.analytic
    names = PASSIVE if variant.startswith("P") else ACTIVE
    c = compare_variants({n: stats[n].indicators() for n in names})
    return 100.0 * float(c.changes[c.variants.index(variant) - 1, c.indicators.index(indicator)])


CLAIMS = (
    Claim(
        "modes-body",
        "body mode (peak of the Bode plot from road velocity to body acceleration), LFM",
        1.32,
        "Hz",
        "frequency",
        "analytic",
        "The peak of a damped response lies between the damped (1.22 Hz) and the undamped "
        "(1.27 Hz) natural frequency; 1.32 Hz needs a stiffer or lighter body than the C-class set gives.",
    ),
    Claim(
        "modes-wheel",
        "unsprung mode (peak of the same Bode plot), LFM",
        12.7,
        "Hz",
        "frequency",
        "analytic",
        "The wheel-hop peak of body acceleration is set by k_t + k_s over m_u and the suspension damping.",
    ),
    Claim(
        "modes-ring",
        "rigid-ring mode (peak of the Bode plot of HFM-RT)",
        94.6,
        "Hz",
        "frequency",
        "analytic",
        "The ring mass on the sidewall and contact stiffnesses resonates near sqrt((k_b + k_ct) / m_tb) / 2 pi.",
    ),
    Claim(
        "modes-lowfreq-deviation",
        "body and wheel frequency and damping ratio of HFM-RT / HFM-RB vs LFM",
        3.0,
        "%",
        "bound",
        "analytic",
        "Two Kelvin-Voigt elements in series keep the static stiffness and the high-frequency "
        "damping only; at the body mode the strut's own damping (2000 N s/m) acts, so the damping ratio rises.",
    ),
    Claim(
        "passive-0-20",
        "passive, RT and RB changes of the 0-20 Hz indicators",
        1.0,
        "%",
        "bound",
        "analytic",
        "HFM-RB senses the suspension deflection at the strut side of the bushing (z_0 - z_hub), which moves "
        "more than z_s - z_hub, so susp_defl changes although the body hardly does.",
    ),
    Claim(
        "passive-ring-20-50",
        "passive, dX HFM-RT, 20-50 Hz",
        14.1,
        "%",
        "signed",
        "analytic",
        "The ring adds a transmission path above the wheel mode whose resonance tail reaches into 20-50 Hz.",
    ),
    Claim(
        "passive-ring-50-500",
        "passive, dX HFM-RT, 50-500 Hz",
        174.4,
        "%",
        "signed",
        "analytic",
        "The ring resonance near 95 Hz transmits road input that the LFM's massless tire filters out.",
    ),
    Claim(
        "passive-bushing-20-50",
        "passive, dX HFM-RB, 20-50 Hz",
        -3.8,
        "%",
        "signed",
        "analytic",
        "With the series identities the strut-plus-bushing path is damper-dominated above 20 Hz with the same "
        "series damping as the LFM, so the bushing cannot attenuate unless its damping is lower than the strut's.",
    ),
    Claim(
        "passive-bushing-50-500",
        "passive, dX HFM-RB, 50-500 Hz",
        -14.0,
        "%",
        "signed",
        "analytic",
        "Attenuation above 50 Hz needs a softer high-frequency path: a dual-path mount or a low bushing damping.",
    ),
    Claim(
        "active-ring-0-20",
        "LQR, ring effect on the 0-20 Hz indicators",
        1.5,
        "%",
        "bound",
        "time",
        "Below 20 Hz the ring moves with the hub; the controller's comfort result hardly changes.",
    ),
    Claim(
        "active-ring-20-50",
        "LQR, dX A-HFM-RT, 20-50 Hz",
        6.0,
        "%",
        "signed",
        "time",
        "The controller damps the body but not the ring path, so the ring's 20-50 Hz tail remains.",
    ),
    Claim(
        "active-ring-50-500",
        "LQR, dX A-HFM-RT, 50-500 Hz",
        179.1,
        "%",
        "signed",
        "time",
        "The ring resonance transmits above 50 Hz whatever the controller does at the body.",
    ),
    Claim(
        "active-bushing-50-500",
        "LQR, dX A-HFM-RB, 50-500 Hz",
        -17.8,
        "%",
        "signed",
        "time",
        "A full-state LQR that knows the massless node's state compensates the bushing: RB moves little from RT.",
    ),
    Claim(
        "active-bushing-susp",
        "LQR, A-HFM-RB: change of the 20-50 Hz body acceleration and the 0-20 Hz suspension deflection",
        1.0,
        "%",
        "bound",
        "time",
        "The bushing sits in series with a controlled strut; the sensed deflection moves to the strut side.",
    ),
    Claim(
        "active-ad1",
        "actuator lag raises every band, most above 50 Hz",
        "qualitative",
        "",
        "qualitative",
        "time",
        "A 47 Hz lag delays the force: above its bandwidth the command arrives out of phase and feeds vibration.",
    ),
    Claim(
        "force-rms",
        "RMS actuator force, A-LFM / RT / RB / RB-AD1",
        (312.0, 342.0),
        "N",
        "range",
        "time",
        "The force level scales as sqrt(G_d(n0) v): speed and roughness, which the source does not state, set it.",
    ),
    Claim(
        "force-peak",
        "actuator force over the run",
        1500.0,
        "N",
        "bound",
        "time",
        "A Gaussian-like force of RMS ~340 N peaks at about 4.5 sigma over 100 s.",
    ),
    Claim(
        "effort-order",
        "J_u: RT slightly above LFM, RB higher, RB-AD1 slightly below RB",
        "qualitative",
        "",
        "qualitative",
        "time",
        "Effort follows what the controller fights: more structure, more force; the lag "
        "filters the force's high-frequency part.",
    ),
    Claim(
        "mpc-vs-lqr",
        "MPC: better 0-20 Hz suppression than LQR with a higher RMS force; similar 20-500 Hz amplification",
        "qualitative",
        "",
        "qualitative",
        "time",
        "An MPC designed on the sampled model with the actuator state does not suffer the emulated LQR's lag "
        "penalty, so its high-frequency vibration is lower, not similar.",
    ),
    Claim(
        "rate-100hz",
        "at a 100 Hz control rate the largest response is near the ring mode; peaks above 100 Hz at k f_c +- f_m",
        "qualitative",
        "",
        "qualitative",
        "time",
        "The held command modulates each structural mode to |k f_c +- f_m|; at 100 Hz the ring (95 Hz) images fall "
        "near the ring itself and across the band.",
    ),
    Claim(
        "actuator-bandwidth",
        "300/(s+300): about 47 Hz bandwidth, 10 ms response",
        47.0,
        "Hz",
        "frequency",
        "analytic",
        "The -3 dB frequency of w_a / (s + w_a) is w_a / 2 pi; 10 ms is three time constants (95 %).",
    ),
)


def measure(claim: Claim, ev: Evidence, timed: bool | None = None) -> dict:
    """The model's value of ``claim`` from ``ev`` (``timed``: the sampled loop; default the claim's source)."""
    timed = (claim.source == "time") if timed is None else timed
    if timed and not ev.timed:
        timed = False
    i = claim.id
    if i in ("modes-body", "modes-wheel"):
        label = i.split("-")[1]
        return {"value": ev.peaks["lfm"][label], "beside": {m: p[label] for m, p in ev.peaks.items()}}
    if i == "modes-ring":
        return {"value": ev.peaks["hfm-rt"]["ring"], "beside": {m: p["ring"] for m, p in ev.peaks.items()}}
    if i == "modes-lowfreq-deviation":
        values = {
            f"{model} {label} {what}": 100.0
            * (d["deviation"] if what == "frequency" else d["damping_ratio_model"] / d["damping_ratio_reference"] - 1.0)
            for model, dev in ev.modal_deviation.items()
            for label, d in dev.items()
            for what in ("frequency", "damping ratio")
        }
        worst = max(values, key=lambda k: abs(values[k]))
        return {"value": abs(values[worst]), "beside": values, "worst": worst}
    if i in ("passive-0-20", "active-ring-0-20", "active-bushing-susp"):
        pairs = {
            "passive-0-20": [
                (v, ind)
                for v in ("P-HFM-RT", "P-HFM-RB")
                for ind in ("body_acc 0-20", "susp_defl 0-20", "tire_load 0-20")
            ],
            "active-ring-0-20": [("A-HFM-RT", ind) for ind in ("body_acc 0-20", "susp_defl 0-20", "tire_load 0-20")],
            "active-bushing-susp": [("A-HFM-RB", "body_acc 20-50"), ("A-HFM-RB", "susp_defl 0-20")],
        }[i]
        values = {f"dX {v} {ind}": _dx(ev, v, ind, timed) for v, ind in pairs}
        worst = max(values, key=lambda k: abs(values[k]))
        return {"value": abs(values[worst]), "beside": values, "worst": worst}
    if claim.kind == "signed":
        variant = "P-HFM-" if i.startswith("passive") else "A-HFM-"
        variant += "RT" if "ring" in i else "RB"
        band = i.rsplit("-", 2)[-2] + "-" + i.rsplit("-", 1)[-1]
        other = _dx(ev, variant, f"body_acc {band}", not timed) if ev.timed else None
        return {"value": _dx(ev, variant, f"body_acc {band}", timed), "beside": {"other method": other}}
    stats = ev.timed if timed else ev.analytic
    if i == "active-ad1":
        changes = {
            band: 100.0
            * (stats["A-HFM-RB-AD1"].value(band, "body_acc") / stats["A-HFM-RB"].value(band, "body_acc") - 1)
            for band in ("0-20", "20-50", "50-500")
        }
        return {"value": changes}
    if i == "force-rms":
        return {"value": {v: stats[v].force_rms for v in ACTIVE}}
    if i == "force-peak":
        return {"value": ev.force.get("peak", float("nan")), "beside": {"99.9th percentile": ev.force.get("p999")}}
    if i == "effort-order":
        return {"value": {v: stats[v].extra.get("J_u", stats[v].force_rms ** 2) for v in ACTIVE}}
    if i == "mpc-vs-lqr":
        if "MPC" not in ev.timed:
            return {"value": None}
        lqr, mpc = ev.timed["A-HFM-RB-AD1"], ev.timed["MPC"]
        return {
            "value": {
                k: {
                    "LQR": lqr.value(*b, "body_acc") if b else lqr.force_rms,
                    "MPC": mpc.value(*b, "body_acc") if b else mpc.force_rms,
                }
                for k, b in (
                    ("body_acc 0-20", ("0-20",)),
                    ("body_acc 20-50", ("20-50",)),
                    ("body_acc 50-500", ("50-500",)),
                    ("force_rms", ()),
                )
            }
        }
    if i == "rate-100hz":
        return {"value": ev.rate100 or None}
    if i == "actuator-bandwidth":
        return {
            "value": 300.0 / (2 * np.pi),
            "beside": {"time constant [ms]": 1e3 / 300.0, "95 % settling [ms]": 3e3 / 300.0},
        }
    raise KeyError(i)


def verdict(claim: Claim, value) -> tuple[str, float]:
    """``(verdict, distance)``: the rule of the module docstring; the distance ranks choices (0 inside)."""
    pub = claim.published
    if value is None or (isinstance(value, float) and not np.isfinite(value)):
        return "not evaluated", float("inf")
    if claim.kind == "signed":
        distance = abs(value - pub)
        if distance <= max(3.0, 0.15 * abs(pub)):
            return "reproduced", distance
        if np.sign(value) != np.sign(pub) and abs(value) > 1.0:
            return "contradicted", distance
        return "differs", distance
    if claim.kind == "frequency":
        distance = abs(value - pub) / pub
        return ("reproduced" if distance <= 0.03 else "differs"), distance
    if claim.kind == "bound":
        return ("reproduced" if value < pub else "differs"), max(0.0, value - pub)
    if claim.kind == "range":
        low, high = pub
        values = list(value.values())
        distance = max(max(low - v, v - high, 0.0) for v in values)
        return ("reproduced" if distance == 0 else "differs"), distance
    return _qualitative(claim, value)


def _by_checks(checks: list) -> tuple[str, float]:
    """All the claim's parts hold: reproduced; none: contradicted; some: differs (partly)."""
    if all(checks):
        return "reproduced", 0.0
    if not any(checks):
        return "contradicted", float(len(checks))
    return "differs (partly)", float(len(checks) - sum(checks))


def _qualitative(claim: Claim, value) -> tuple[str, float]:
    if claim.id == "active-ad1":
        raised = [b for b, c in value.items() if c > 0]
        most = max(value, key=lambda b: value[b])
        if len(raised) == 3 and most == "50-500":
            return "reproduced", 0.0
        return ("contradicted", 2.0) if not raised else ("differs (partly)", 1.0)
    if claim.id == "effort-order":
        j = value
        checks = [j["A-HFM-RT"] > j["A-LFM"], j["A-HFM-RB"] > j["A-HFM-RT"], j["A-HFM-RB-AD1"] < j["A-HFM-RB"]]
        return _by_checks(checks)
    if claim.id == "mpc-vs-lqr":
        v = value
        better = v["body_acc 0-20"]["MPC"] < v["body_acc 0-20"]["LQR"]
        stronger = v["force_rms"]["MPC"] > v["force_rms"]["LQR"]
        similar = all(abs(v[k]["MPC"] / v[k]["LQR"] - 1) <= 0.2 for k in ("body_acc 20-50", "body_acc 50-500"))
        checks = [better, stronger, similar]
        return _by_checks(checks)
    if claim.id == "rate-100hz":
        near = abs(value["largest_hz"] - value["ring_hz"]) <= 0.1 * value["ring_hz"]
        lines = value["peaks_above_100"] > 0 and value["matched_above_100"] >= 0.8 * value["peaks_above_100"]
        return (
            ("reproduced", 0.0) if near and lines else ("differs (partly)", 1.0) if near or lines else ("differs", 2.0)
        )
    raise KeyError(claim.id)


def shown(claim: Claim, value) -> str:
    """The model's value as the table shows it."""
    if value is None:
        return "-"
    if claim.kind == "signed":
        return f"{value:+.1f} %"
    if claim.kind in ("frequency",):
        return f"{value:.3g} Hz"
    if claim.kind == "bound":
        return f"{value:.3g} {claim.unit}"
    if claim.kind == "range":
        return f"{min(value.values()):.0f} to {max(value.values()):.0f} N"
    if claim.id == "active-ad1":
        return ", ".join(f"{b} Hz {c:+.0f} %" for b, c in value.items())
    if claim.id == "effort-order":
        return ", ".join(f"{k} {v:.3g}" for k, v in value.items()) + " N^2 s"
    if claim.id == "mpc-vs-lqr":
        return "; ".join(f"{k}: MPC {v['MPC']:.3g}, LQR {v['LQR']:.3g}" for k, v in value.items())
    if claim.id == "rate-100hz":
        return (
            f"largest peak {value['largest_hz']:.1f} Hz (ring {value['ring_hz']:.1f} Hz); "
            f"{value['matched_above_100']} of {value['peaks_above_100']} peaks above 100 Hz on |k f_c +- f_m|"
        )
    return str(value)


def published_text(claim: Claim) -> str:
    if claim.kind == "signed":
        return f"{claim.published:+.1f} %"
    if claim.kind == "frequency":
        return f"{claim.published:g} Hz"
    if claim.kind == "bound":
        return f"< {claim.published:g} {claim.unit}"
    if claim.kind == "range":
        return f"{claim.published[0]:g} to {claim.published[1]:g} {claim.unit}"
    return "qualitative"


# -- sensitivity -----------------------------------------------------------------------------------------------
#: axis -> (values, the Choices field, time domain needed, group)
AXES: dict[str, tuple[tuple, str, bool, str]] = {
    "top mount": (("series", "dual-path"), "top_mount", False, "structure"),
    "strut damping c_sr, others fixed [N s/m]": (
        (1500.0, 1625.0, 1750.0, 1875.0, 2000.0),
        "strut_damping",
        False,
        "structure",
    ),
    "strut damping c_sr, c_sb by the identity [N s/m]": (
        (1550.0, 1700.0, 1850.0, 2000.0),
        "strut_damping_identity",
        False,
        "structure",
    ),
    "bushing damping c_sb [N s/m] (0: with a 0.5 kg top mount)": (
        (0.0, 1000.0, 3000.0, 6000.0),
        "bushing_damping",
        False,
        "structure",
    ),
    "top-mount mass [kg]": ((0.0, 1.0, 2.5, 5.0), "top_mount_mass", False, "structure"),
    "speed [m/s]": ((10.0, 15.0, 20.0, 25.0, 30.0), "speed_mps", False, "road"),
    "road cut-off n_min [cycles/m]": ((0.0, 0.011), "n_min", False, "road"),
    "LQR design": (("continuous", "discrete", "with-actuator"), "design", False, "controller"),
    "gains on ring and top-mount states": ((True, False), "hidden_gains", False, "controller"),
    "analysis signals": (("10 kHz", "1 kHz anti-aliased", "1 kHz sampled"), "analysis", True, "analysis"),
    "road synthesis": (("white-velocity", "harmonic"), "road_method", True, "road"),
    "control rate [Hz]": ((500.0, 1000.0, 2000.0), "control_rate_hz", True, "controller"),
    "delay [control periods]": ((0.0, 1.0), "delay_periods", True, "controller"),
}


def _groups(claim: Claim) -> tuple[str, ...]:
    """The choice groups that can move a claim: the modes depend on the structure only, passive bands on the
    structure, the road and the analysis, everything else on every group."""
    if claim.id.startswith("modes"):
        return ("structure",)
    if claim.id.startswith("passive"):
        return ("structure", "road", "analysis")
    return ("structure", "road", "controller", "analysis")


@dataclass
class ClaimResult:
    claim: Claim
    value: Any
    verdict: str
    distance: float
    beside: dict
    sensitivity: dict = field(default_factory=dict)  # axis -> [(value, model value, verdict, distance)]
    closest: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        c = self.claim
        return {
            "id": c.id,
            "claim": c.claim,
            "published": published_text(c),
            "model": shown(c, self.value),
            "unit": c.unit,
            "verdict": self.verdict,
            "explanation": c.explanation,
            "closest": self.closest,
            "source": "exact analytic" if c.source == "analytic" else "sampled loop",
            "value": self.value,
            "beside": self.beside,
            "sensitivity": {
                axis: [{"choice": v, "model": m, "verdict": vd} for v, m, vd, _ in rows]
                for axis, rows in self.sensitivity.items()
            },
        }


@dataclass
class ReproductionResult:
    claims: list
    settings: dict
    force_road: dict
    runtime_s: float = 0.0

    def to_dict(self) -> dict:
        return {
            "claims": [c.to_dict() for c in self.claims],
            "settings": self.settings,
            "force_road": self.force_road,
            "runtime_s": self.runtime_s,
        }

    def frame(self):
        import pandas as pd

        rows = [
            {k: v for k, v in c.to_dict().items() if k in ("id", "claim", "published", "model", "verdict", "source")}
            for c in self.claims
        ]
        return pd.DataFrame(rows).set_index("id")

    def not_reproduced(self) -> list:
        return [c for c in self.claims if c.verdict != "reproduced"]


def _scalar(claim: Claim, value) -> float | None:
    """A number to plot against a choice (None for qualitative claims)."""
    if claim.kind in ("signed", "frequency", "bound"):
        return float(value) if value is not None else None
    if claim.kind == "range" and value:
        return float(max(value.values()))
    return None


def _force_road(ev: Evidence, claim: Claim) -> dict:
    """Which roughness puts all four RMS forces in the published range at the study's speed.

    At a fixed speed the force is exactly proportional to sqrt(G_d(n0)) (a linear loop driven by a road of
    fixed shape), so one roughness range exists or none does; the speed also moves the road's cut-off
    ``n_min v``, so speed and roughness are confounded only approximately (the speed axis shows it).
    """
    low, high = claim.published
    forces = {v: ev.analytic[v].force_rms for v in ACTIVE}
    lo = max((low / f) ** 2 for f in forces.values())
    hi = min((high / f) ** 2 for f in forces.values())
    road = ev.choices.case("A-LFM").roughness
    return {
        "forces_n": forces,
        "gd_n0_now_m3": road.gd_n0,
        "speed_mps": road.speed_mps,
        "allowed": lo <= hi,
        "gd_n0_range_m3": [lo * road.gd_n0, hi * road.gd_n0] if lo <= hi else None,
        "spread": max(forces.values()) / min(forces.values()),
        "published_spread": high / low,
    }


def reproduce(
    quick: bool = False,
    executor=None,
    sensitivity: bool = True,
    log=None,
    duration_s: float | None = None,
) -> ReproductionResult:
    """Every claim under the published settings, and the sensitivity of each one not reproduced.

    ``quick``: 20 s records (100 s otherwise) and the time-domain axes on 12 s records; ``duration_s`` sets the
    records of the published settings instead (the study passes its own).
    """
    import time

    start = time.perf_counter()
    note = log or (lambda text: None)
    duration = duration_s if duration_s is not None else 20.0 if quick else 100.0
    note(f"published settings: exact, and {len(PASSIVE + ACTIVE) + 1} sampled-loop runs of {duration:g} s")
    base = evidence(Choices(), duration, 1, executor)
    results = []
    for claim in CLAIMS:
        m = measure(claim, base)
        v, d = verdict(claim, m["value"])
        results.append(ClaimResult(claim, m["value"], v, d, m.get("beside", {})))
    if sensitivity:
        note("sensitivity: every open choice, exact where the loop is linear, sampled otherwise")
        _sensitivity([r for r in results if r.verdict != "reproduced"], quick, executor)
    force_claim = next(c for c in CLAIMS if c.id == "force-rms")
    settings = {
        "plant_step_s": 1e-4,
        "control_rate_hz": 1000.0,
        "actuator": "300/(s+300)",
        "lqr_weights": [40.0, 100.0, 40.0, 16.0],
        "parameters": "c-class",
        "road": "ISO 8608 class C",
        "speed_mps": 20.0,
        "n_min_cycles_per_m": 0.011,
        "analysis": Choices().analysis,
        "seed": 1,
        "duration_s": duration,
        "note": "speed and n_min are not stated by the source: the study's defaults",
    }
    return ReproductionResult(results, settings, _force_road(base, force_claim), time.perf_counter() - start)


def _sensitivity(open_claims: list, quick: bool, executor) -> None:
    if not open_claims:
        return
    duration = 12.0 if quick else 30.0
    exact: dict = {}
    timed: dict = {}
    for axis, (values, name, needs_time, _) in AXES.items():
        for value in values:
            choices = dataclasses.replace(Choices(), **{name: value})
            if not needs_time:
                exact[(axis, value)] = _or_error(analytic_evidence, choices)
    groups = {g for r in open_claims for g in _groups(r.claim)}
    time_jobs = [
        (axis, value)
        for axis, (values, _, needs_time, group) in AXES.items()
        if needs_time and group in groups
        for value in values
    ]
    if time_jobs:
        evs = map_cases(
            _timed_evidence,
            [(dataclasses.replace(Choices(), **{AXES[a][1]: v}), duration) for a, v in time_jobs],
            executor,
        )
        timed = dict(zip(time_jobs, evs))
    for r in open_claims:
        for axis, (values, _, needs_time, group) in AXES.items():
            if group not in _groups(r.claim):
                continue
            rows: list[tuple] = []
            for value in values:
                ev = timed[(axis, value)] if needs_time else exact[(axis, value)]
                if isinstance(ev, str):  # e.g. the loop is unstable with this choice
                    rows.append((value, ev, "not evaluated", float("inf")))
                    continue
                m = measure(r.claim, ev, timed=needs_time)["value"]
                vd, dist = verdict(r.claim, m)
                rows.append(
                    (value, _scalar(r.claim, m) if _scalar(r.claim, m) is not None else shown(r.claim, m), vd, dist)
                )
            r.sensitivity[axis] = rows
        best = [(axis, min(rows, key=lambda row: row[3])) for axis, rows in r.sensitivity.items() if rows]
        best = [(axis, row) for axis, row in best if np.isfinite(row[3])]
        if best:
            axis, row = min(best, key=lambda item: item[1][3])
            r.closest = {
                "choice": f"{axis} = {row[0]}",
                "model": row[1],
                "verdict": row[2],
                "distance_from_published": row[3],
            }
            r.closest.update(_combined(r, best))


def _or_error(function, *args):
    """``function(*args)``, or the message of the :class:`InputError` it raises (an unstable loop, say)."""
    from ..errors import InputError

    try:
        return function(*args)
    except InputError as exc:
        return f"not evaluated: {exc}"


def _timed_evidence(job: tuple):
    """The sampled-loop evidence of one choice (top level, picklable); short records."""
    choices, duration = job
    return _or_error(evidence, choices, duration, 1, None, True, False, False)


def _combined(r: ClaimResult, best: list) -> dict:
    """A greedy search over the LTI axes: add each axis's best value, nearest first, while it brings the
    claim nearer the published value (the nearest combination of choices found)."""
    candidates = sorted(
        ((row[3], AXES[axis][1], row[0]) for axis, row in best if not AXES[axis][2]), key=lambda c: c[0]
    )
    current, distance, shown_value = Choices(), r.distance, shown(r.claim, r.value)
    for _, name, value in candidates:
        trial = dataclasses.replace(current, **{name: value})
        if trial.strut_damping is not None and trial.strut_damping_identity is not None:
            continue  # two readings of the same damper
        ev = _or_error(analytic_evidence, trial)
        if isinstance(ev, str):
            continue
        m = measure(r.claim, ev, timed=False)["value"]
        vd, dist = verdict(r.claim, m)
        if dist < distance:
            current, distance, shown_value = trial, dist, shown(r.claim, m)
    if current == Choices():
        return {}
    return {
        "combination": current.describe(),
        "combination_model": shown_value,
        "combination_verdict": verdict(r.claim, measure(r.claim, analytic_evidence(current), timed=False)["value"])[0],
        "combination_distance": distance,
    }
