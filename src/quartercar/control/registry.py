"""One registry of controller kinds: what ``[controller] kind = "..."`` and ``--controller`` accept.

A kind is a name, a spec dataclass (its options: the keys of the ``[controller]`` table, their
defaults, units and which of them the CLI exposes as flags) and a factory that makes a fresh
controller for a :class:`~quartercar.case.Case`::

    from quartercar.control import register
    from quartercar.specs import ControllerSpec, option

    @dataclass(frozen=True)
    class BodyDamperSpec(ControllerSpec):
        kind: str = "body-damper"
        gain: float = option(1500.0, "N s/m", "force per body velocity")

    register("body-damper", lambda spec, case: BodyDamper(spec.gain), spec=BodyDamperSpec)

A registered kind is usable in a case file, on the CLI and as a sweep axis value, with no other
module edited. In-process, :func:`register` is enough. Another process (the CLI, pool and Dask
workers) finds a kind through the entry-point group ``quartercar.controllers`` of an installed
package: the entry point's name is the kind, its object a :class:`ControllerKind` (or a factory,
registered with the plain :class:`~quartercar.specs.controllers.ControllerSpec`).

Three roles a kind may play:

* a force controller (``reset(plant, period)``, ``command(t, x) -> u``; see
  :mod:`quartercar.control.base`);
* with ``feedback``: a linear time-invariant law ``u = -K x`` whose continuous loop has modes,
  frequency responses and exact analytic band statistics;
* with ``semi_active=True``: a damper law that requests a damper coefficient; the engine owns the
  damper's physics (the spec subclasses :class:`~quartercar.specs.controllers.DamperSpec`, whose range and
  levels define the damper; see :mod:`quartercar.control.semiactive`).

This module imports no numpy: the built-in factories import what they need when called.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from ..errors import InputError, unknown_name_error
from ..specs.controllers import (
    ControllerSpec,
    DamperSpec,
    LqgSpec,
    LqrSpec,
    MpcSpec,
    PassiveSpec,
    PythonSpec,
    SemiActiveSpec,
)

__all__ = ["ControllerKind", "register", "unregister", "get_kind", "kind_names", "ENTRY_POINT_GROUP"]

ENTRY_POINT_GROUP = "quartercar.controllers"


@dataclass(frozen=True)
class ControllerKind:
    """A controller kind.

    Attributes
    ----------
    name : str
    factory : callable
        ``factory(spec, case)`` -> a fresh controller (a damper law for semi-active kinds).
    spec : type
        A frozen dataclass subclass of :class:`~quartercar.specs.controllers.ControllerSpec`.
    feedback : callable, optional
        ``feedback(spec, case)`` -> :class:`~quartercar.model.statespace.StateFeedback` or None (no force):
        the law as LTI state feedback. Kinds without it have no analytic (LTI) form.
    semi_active : bool
        The factory makes a damper law (its spec subclasses :class:`~quartercar.specs.controllers.DamperSpec`).
    description : str
    analytic : callable, optional
        ``analytic(spec, case)`` -> ``(road system, [(noise system, one-sided PSD), ...])``: a continuous LTI
        counterpart with further white inputs (the LQG's sensor noise) for the analytic band statistics of a
        kind that has no state-feedback form.
    """

    name: str
    factory: Callable[[Any, Any], Any]
    spec: type[ControllerSpec] = ControllerSpec
    feedback: Callable[[Any, Any], Any] | None = None
    semi_active: bool = False
    description: str = ""
    analytic: Callable[[Any, Any], Any] | None = None

    def __post_init__(self) -> None:
        if not (isinstance(self.spec, type) and issubclass(self.spec, ControllerSpec)):
            raise TypeError(
                f"the spec of controller kind '{self.name}' must be a ControllerSpec subclass, got {self.spec!r}"
            )
        if self.semi_active and not issubclass(self.spec, DamperSpec):
            raise TypeError(f"the spec of semi-active kind '{self.name}' must subclass DamperSpec")
        if not callable(self.factory):
            raise TypeError(f"the factory of controller kind '{self.name}' must be callable")

    @property
    def is_lti(self) -> bool:
        return self.feedback is not None


_REGISTRY: dict[str, ControllerKind] = {}


def register(
    kind: str | ControllerKind,
    factory: Callable | None = None,
    *,
    spec: type[ControllerSpec] = ControllerSpec,
    feedback: Callable | None = None,
    semi_active: bool = False,
    description: str = "",
    analytic: Callable | None = None,
    replace: bool = False,
) -> ControllerKind:
    """Register a controller kind (see the module docstring); returns it.

    Raises
    ------
    InputError
        When the name is taken and ``replace`` is false.
    """
    if isinstance(kind, ControllerKind):
        entry = kind
    elif factory is None:
        raise TypeError(f"register('{kind}', factory): the factory is missing")
    else:
        entry = ControllerKind(kind, factory, spec, feedback, semi_active, description, analytic)
    if entry.name in _REGISTRY and not replace:
        raise InputError(f"controller kind '{entry.name}' is already registered; pass replace=True to replace it")
    _REGISTRY[entry.name] = entry
    return entry


def unregister(kind: str) -> None:
    """Remove a registered kind (tests, plug-in reloads)."""
    _REGISTRY.pop(kind, None)


def _entry_points():
    from importlib.metadata import entry_points

    return {ep.name: ep for ep in entry_points(group=ENTRY_POINT_GROUP)}


def kind_names() -> list[str]:
    """Every kind: registered ones, then those of installed packages' entry points."""
    names = list(_REGISTRY)
    return names + [name for name in _entry_points() if name not in _REGISTRY]


def get_kind(kind: str, where: str = "") -> ControllerKind:
    """The kind registered as ``kind`` (or installed through an entry point), else an error naming the nearest."""
    if kind in _REGISTRY:
        return _REGISTRY[kind]
    if str(kind).lower() in _REGISTRY:  # names are case-insensitive: "LQR" is "lqr"
        return _REGISTRY[str(kind).lower()]
    points = _entry_points()
    if kind in points:
        loaded = points[kind].load()
        entry = loaded if isinstance(loaded, ControllerKind) else ControllerKind(kind, loaded)
        if entry.name != kind:
            entry = ControllerKind(
                kind, entry.factory, entry.spec, entry.feedback, entry.semi_active, entry.description
            )
        return register(entry, replace=True)
    raise unknown_name_error("controller kind", str(kind), list(_REGISTRY) + list(points), where)


# -- the built-in kinds, registered like any other --------------------------------------------------------
def _no_force(spec, case):
    return None


def _passive(spec, case):
    from .base import PassiveController

    return PassiveController()


def _lqr_feedback(spec, case):
    return case.lqr_design().feedback


def _lqr(spec, case):
    from .base import StateFeedbackController

    return StateFeedbackController(_lqr_feedback(spec, case), name=f"lqr-{spec.design}")


def _mpc(spec, case):
    from .mpc import MpcController

    return MpcController(spec.lqr_weights(), spec.horizon, spec.force_limit_n, spec.preview_s, spec.fallback)


def _lqg(spec, case):
    from ..road.roughness import RoadRoughness
    from .bandweight import check_weighting_band
    from .lqg import LqgController

    # An event or profile road has no roughness: the filter then assumes an ISO 8608 class C road.
    roughness = case.roughness or RoadRoughness.from_class("C", case.road.speed_mps)
    if spec.hf_weight > 0:
        check_weighting_band(spec.hf_band_hz, case.loop.control_rate_hz)
    return LqgController(
        spec.sensors,
        roughness.velocity_psd,
        spec.lqr_weights(),
        spec.noise_scale,
        spec.noise_seed,
        case.loop.delay_s,
        hf_weight=spec.hf_weight,
        hf_band_hz=spec.hf_band_hz,
        command_lowpass_hz=spec.command_lowpass_hz,
    )


def _lqg_analytic(spec, case):
    from ..road.roughness import RoadRoughness
    from .lqg import DEFAULT_NOISE_RMS, continuous_lqg

    if spec.hf_weight > 0 or spec.command_lowpass_hz is not None:
        raise InputError(
            "the analytic (continuous) counterpart of the band-weighted LQG or of the command low-pass is not "
            'built; use the time domain (case.bands(method="time"), --method time)'
        )
    plant = case.plant()
    roughness = case.roughness or RoadRoughness.from_class("C", case.road.speed_mps)
    gain = case.lqr_design().feedback.aligned(plant.state_names)
    noise = [spec.noise_scale * DEFAULT_NOISE_RMS[s] for s in spec.sensors] if spec.sensors != ("state",) else []
    return continuous_lqg(plant, gain, list(spec.sensors), roughness.velocity_psd, noise, case.loop.control_period_s)


def _damper_law(spec, case):
    from .semiactive import DamperLaw

    return DamperLaw(spec.kind, spec.c_sky, spec.c_ground, spec.alpha)


def _python(spec, case):
    from .user import load_user_controller

    return load_user_controller(spec.path, spec.options, case.source)


register("passive", _passive, spec=PassiveSpec, feedback=_no_force, description="no force (the model's damper)")
register("lqr", _lqr, spec=LqrSpec, feedback=_lqr_feedback, description="LQR of the unified objective")
register("mpc", _mpc, spec=MpcSpec, description="linear MPC with a force bound (OSQP)")
register(
    "lqg",
    _lqg,
    spec=LqgSpec,
    description="discrete LQR on a Kalman estimate from noisy sampled sensors",
    analytic=_lqg_analytic,
)
for _law, _text in (
    ("skyhook", "damper to the sky on the body"),
    ("groundhook", "damper to the ground on the wheel"),
    ("hybrid", "alpha x skyhook + (1 - alpha) x groundhook"),
):
    register(_law, _damper_law, spec=SemiActiveSpec, semi_active=True, description=f"semi-active: {_text}")
register("python", _python, spec=PythonSpec, description='your own controller: path = "module:factory"')
