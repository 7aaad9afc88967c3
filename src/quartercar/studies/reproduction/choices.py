"""The published settings as a base :class:`~quartercar.case.Case`, and the modelling choices the source leaves open.

Every variant of the reproduction is the published case with the variant's model, controller and actuator and
with the choices applied (:meth:`Choices.case`); the choices' defaults are read from the published case, so no
setting of a run is written twice.
"""

from __future__ import annotations

import dataclasses
import functools
import warnings
from dataclasses import dataclass, field

from ...case import Case
from ...errors import ParameterWarning
from ...model.parameters import ParameterSet
from ...specs.controllers import LqrSpec, PassiveSpec, StateFeedbackSpec
from ...specs.run import ActuatorSpec, RoadSpec

__all__ = ["PASSIVE", "ACTIVE", "HIDDEN_STATES", "published_case", "Choices", "AXES"]

PASSIVE = ("P-LFM", "P-HFM-RT", "P-HFM-RB")
ACTIVE = ("A-LFM", "A-HFM-RT", "A-HFM-RB", "A-HFM-RB-AD1")
_MODEL = {"LFM": "lfm", "HFM-RT": "hfm-rt", "HFM-RB": "hfm-rb"}
#: States a controller that sees only the body and the hub does not see.
HIDDEN_STATES = ("ring_rel_disp", "ring_vel", "top_mount_rel_disp", "top_mount_vel")


@functools.cache
def published_case() -> Case:
    """The published settings: the C-class set on an ISO 8608 class C road, LQR of the unified objective (weights
    40, 100, 40, 16) at 1 kHz with ZOH and a 0.1 ms plant step, the 300/(s+300) actuator, 100 s records from seed 1.
    The source states no speed and no low-frequency cut-off: the defaults (20 m/s, n_min = 0.011 cycles/m). The tire
    meets the road at a point, as in the source (``[road] enveloping = "none"``)."""
    road = RoadSpec(enveloping="none")
    return Case("hfm-rb", "c-class", road=road, actuator=ActuatorSpec("first-order"), controller=LqrSpec())


def _published(get):
    return field(default_factory=lambda: get(published_case()))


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
        Road speed [m/s] and low-frequency cut-off [cycles/m] (default: the published case's).
    road_method : {"white-velocity", "harmonic"}
    enveloping : {"none", "moving-mean", "tandem-cam", "moving-mean, chord", "tandem-cam, chord"}
        How the tire meets the road (the source: a point), with the contact length MF-Tyre 6.1's (``[tire]
        contact_length``, the default) or, after a comma, the geometric chord.
    tire : {"rigid-ring", "flexible-ring"}
        HFM-RB's tire as the source has it, or HFM-FR's flexible ring with its cavity (``docs/model.md``, "The
        tire above 100 Hz").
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
    top_mount_mass: float = _published(lambda c: c.parameters.top_mount_mass)
    speed_mps: float = _published(lambda c: c.road.speed_mps)
    n_min: float = _published(lambda c: c.road.n_min)
    road_method: str = _published(lambda c: c.road.method)
    enveloping: str = _published(lambda c: c.road.enveloping)
    tire: str = "rigid-ring"
    design: str = _published(lambda c: c.controller.design)
    hidden_gains: bool = True
    analysis: str = "1 kHz anti-aliased"
    control_rate_hz: float = _published(lambda c: c.loop.control_rate_hz)
    delay_periods: float = 0.0

    def parameters(self) -> ParameterSet:
        p = published_case().parameters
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
        with warnings.catch_warnings():  # a choice that breaks an identity on purpose
            warnings.simplefilter("ignore", ParameterWarning)
            return p.replace(keep_identities=False, **changes)

    def case(
        self, variant: str, duration_s: float | None = None, seed: int | None = None, controller: str = ""
    ) -> Case:
        """The Case of a published variant (``P-HFM-RB``, ``A-HFM-RB-AD1``, ...) under these choices: the published
        case with the variant's model, actuator and controller, these choices, and the record length and seed
        (default the published case's)."""
        base = published_case()
        active, name = variant[0] == "A", variant[2:].replace("-AD1", "")
        model = _MODEL[name]
        if model == "hfm-rb" and self.top_mount == "dual-path":
            model = "hfm-rb-dual-path"
        if model == "hfm-rb" and self.tire == "flexible-ring":
            model = "hfm-fr"
        lag = variant.endswith("-AD1")
        enveloping, _, length = self.enveloping.partition(", ")
        case = base.replace(
            model=model,
            parameters=self.parameters(),
            road=base.road.replace(
                speed_mps=self.speed_mps, n_min=self.n_min, method=self.road_method, enveloping=enveloping
            ),
            tire=base.tire.replace(contact_length=length or "mf61"),
            actuator=base.actuator if lag else ActuatorSpec("ideal", base.actuator.bandwidth_rad_s),
            controller=self._controller(model, lag, active),
            loop=base.loop.replace(
                control_rate_hz=self.control_rate_hz, delay_s=self.delay_periods * (1.0 / self.control_rate_hz)
            ),
            run=base.run.replace(
                duration_s=base.run.duration_s if duration_s is None else duration_s,
                seed=base.run.seed if seed is None else seed,
            ),
        )
        if controller == "mpc":
            return case.with_value("controller.kind", "mpc")
        if active and not self.hidden_gains:  # the same design, the hidden states' gains at zero
            feedback = case.feedback()
            hidden = tuple(s for s in HIDDEN_STATES if s in feedback.state_names)
            return case.replace(controller=StateFeedbackSpec(gains=feedback.to_dict(), masked=hidden))
        return case

    def _controller(self, model: str, lag: bool, active: bool):
        if not active:
            return PassiveSpec()
        design = "discrete" if self.design == "discrete" else "continuous"
        with_actuator = lag and self.design == "with-actuator"
        # a top mount with mass (or the actuator state) takes the force out of body_acc's feedthrough:
        # the cost then needs a small command weight, 1e-7 (m/s^2)^2/N^2 (R of the massless mount ~6e-6)
        massive = model.startswith("hfm-rb") and self.parameters().top_mount_mass > 0
        weight = 1e-6 if with_actuator else 1e-7 if massive else 0.0
        return published_case().controller.replace(design=design, include_actuator=with_actuator, command_weight=weight)

    def describe(self) -> str:
        default = Choices()
        changed = [
            f"{f.name} = {getattr(self, f.name)}"
            for f in dataclasses.fields(self)
            if getattr(self, f.name) != getattr(default, f.name)
        ]
        return ", ".join(changed) or "the published settings"


#: The open choices: axis -> (values, the Choices field, acts on the digital loop only, group)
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
    "tire contact": (
        ("none", "moving-mean", "tandem-cam", "moving-mean, chord", "tandem-cam, chord"),
        "enveloping",
        False,
        "road",
    ),
    "tire above 100 Hz": (("rigid-ring", "flexible-ring"), "tire", False, "structure"),
    "control rate [Hz]": ((500.0, 1000.0, 2000.0), "control_rate_hz", True, "controller"),
    "delay [control periods]": ((0.0, 1.0), "delay_periods", True, "controller"),
}
