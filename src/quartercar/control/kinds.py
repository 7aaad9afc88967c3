"""The built-in controller kinds, each one registry entry with the hooks that assemble its run.

Made exactly as a user's kind is made (:class:`~quartercar.control.kind.ControllerKind`); the registry
(:mod:`quartercar.control.registry`) starts with them. Imports no numpy at module level.
"""

from __future__ import annotations

from ..errors import InputError
from ..specs.controllers import (
    LqgSpec,
    LqrPreviewSpec,
    LqrSpec,
    ModalSkyhookSpec,
    MpcSpec,
    PassiveSpec,
    PythonSpec,
    SemiActiveSpec,
    StateFeedbackSpec,
)
from . import hooks
from .kind import ControllerKind

__all__ = ["BUILT_IN"]


# -- passive --------------------------------------------------------------------------------------------------
def _no_force(spec, case):
    return None


def _passive(spec, case):
    from .base import PassiveController

    return PassiveController()


# -- state feedback: LQR and fixed gains ----------------------------------------------------------------------
def _lqr_feedback(spec, case):
    return case.lqr_design().feedback


def _state_feedback_controller(spec, case):
    from .base import StateFeedbackController

    return StateFeedbackController(case.feedback(), name=f"lqr-{spec.design}" if spec.kind == "lqr" else spec.kind)


def _fixed_feedback(spec, case):
    import numpy as np

    from ..model.statespace import StateFeedback

    gains = spec.applied_gains()
    return StateFeedback(np.array(list(gains.values()), dtype=float), tuple(gains))


def _check_fixed_gains(spec, case) -> None:
    states = case.plant().state_names
    unknown = [s for s in (*spec.gains, *spec.masked) if s not in states]
    if unknown:
        where = case.source if case.source != "dict" else "case"
        raise InputError(
            f"{where}: [controller] gains name states the plant does not have: {', '.join(unknown)}; "
            f"its states: {', '.join(states)}"
        )


def _car_only(spec, case):
    where = case.source if case.source != "dict" else "case"
    raise InputError(
        f'{where}: [controller] kind = "{spec.kind}" is the whole car\'s: it runs on the car ([vehicle] kind = "car", '
        "--vehicle car)"
    )


# -- MPC and LQG ----------------------------------------------------------------------------------------------
def _mpc(spec, case):
    from .mpc import MpcController

    return MpcController(spec.lqr_weights(), spec.horizon, spec.force_limit_n, spec.preview_s, spec.fallback)


def filter_road(case):
    """The road the LQG's filter assumes: the case's random road (an event or profile: ISO 8608 class C)."""
    from ..road.roughness import RoadRoughness

    return case.roughness or RoadRoughness.from_class("C", case.road.speed_mps)


def _lqg(spec, case):
    from .bandweight import check_weighting_band
    from .lqg import LqgController

    if spec.hf_weight > 0:
        check_weighting_band(spec.hf_band_hz, case.loop.control_rate_hz)
    return LqgController(
        spec.sensors,
        filter_road(case).velocity_psd,
        spec.lqr_weights(),
        spec.noise_scale,
        spec.noise_seed,
        case.loop.delay_s,
        hf_weight=spec.hf_weight,
        hf_band_hz=spec.hf_band_hz,
        command_lowpass_hz=spec.command_lowpass_hz,
    )


def _lqg_continuous(spec, case):
    from .lqg import continuous_lqg
    from .sensors import noise_rms

    if spec.hf_weight > 0 or spec.command_lowpass_hz is not None:
        raise InputError(
            "the analytic (continuous) counterpart of the band-weighted LQG or of the command low-pass is not "
            'built; use the time domain (case.bands(method="time"), --method time)'
        )
    plant = case.plant()
    gain = case.lqr_design().feedback.aligned(plant.state_names)
    noise = list(noise_rms(spec.sensors, spec.noise_scale)) if spec.sensors != ("state",) else []
    velocity_psd = filter_road(case).velocity_psd
    return continuous_lqg(plant, gain, list(spec.sensors), velocity_psd, noise, case.loop.control_period_s)


# -- semi-active and user code --------------------------------------------------------------------------------
def _damper_law(spec, case):
    from .semiactive import DamperLaw

    return DamperLaw(spec.kind, spec.c_sky, spec.c_ground, spec.alpha)


def _python(spec, case):
    from .user import load_user_controller

    return load_user_controller(spec.path, spec.options, case.source)


def _check_code(spec, case) -> None:
    from .user import check_code_allowed

    check_code_allowed(str(spec.path), case.source)


_SEMI_ACTIVE = (
    ("skyhook", "damper to the sky on the body"),
    ("groundhook", "damper to the ground on the wheel"),
    ("hybrid", "alpha x skyhook + (1 - alpha) x groundhook"),
)

#: The built-in kinds, in the order the command line lists them.
BUILT_IN: tuple[ControllerKind, ...] = (
    ControllerKind(
        "passive",
        _passive,
        PassiveSpec,
        feedback=_no_force,
        description="no force (the model's damper)",
        runner=hooks.run_passive,
        linear=hooks.not_as_built,
        outputs=hooks.passive_outputs,
        recordable=hooks.passive_signals,
        force_actuator=False,
        label="P",
    ),
    ControllerKind(
        "lqr",
        _state_feedback_controller,
        LqrSpec,
        feedback=_lqr_feedback,
        description="LQR of the unified objective",
        design=hooks.lqr_design,
        label="A",
    ),
    ControllerKind(
        "lqr-preview",
        _car_only,
        LqrPreviewSpec,
        description="the whole car's discrete LQR with wheelbase preview for the rear",
        check=_car_only,
        linear=hooks.always(True),
    ),
    ControllerKind("mpc", _mpc, MpcSpec, description="linear MPC with a force bound (OSQP)", design=hooks.lqr_design),
    ControllerKind(
        "lqg",
        _lqg,
        LqgSpec,
        description="discrete LQR on a Kalman estimate from noisy sampled sensors",
        continuous=_lqg_continuous,
        plant=hooks.filtered_plant,
        design=hooks.lqr_design,
        sampled=hooks.lqg_law,
    ),
    *(
        ControllerKind(law, _damper_law, SemiActiveSpec, semi_active=True, description=f"semi-active: {text}")
        for law, text in _SEMI_ACTIVE
    ),
    ControllerKind(
        "modal-skyhook",
        _car_only,
        ModalSkyhookSpec,
        description="the whole car's dampers: heave, pitch and roll skyhook from the body accelerometers",
        check=_car_only,
        semi_active=True,
    ),
    ControllerKind(
        "state-feedback",
        _state_feedback_controller,
        StateFeedbackSpec,
        feedback=_fixed_feedback,
        description="fixed gains u = -K x by state name (a design kept, or with states masked)",
        check=_check_fixed_gains,
        label="SF",
    ),
    ControllerKind(
        "python",
        _python,
        PythonSpec,
        description='your own controller: path = "module:factory"',
        check=_check_code,
    ),
)
