"""What a :class:`~quartercar.case.Case` of the whole car answers (``Case(..., vehicle="car")``, ``[vehicle] kind =
"car"``, ``--vehicle car``; ``docs/model.md``, "The whole car"): its modes, frequency responses, PSDs and band table
(its simulation: :mod:`quartercar.car_run`), and the sound at the ear of its front-left mount
(``quartercar.studies.noise``), for :data:`CAR_KINDS`, by the methods of the corner (exact continuous, the exact
sampled-data loop, the time domain).

The car's band table holds, in every band, ``seat_acc`` and each corner's ``*_body_acc``; in 0-20 Hz also
``heave_acc``, ``pitch_acc``, ``roll_acc`` and each corner's travel and tire load (:data:`CAR_INDICATORS`). Its
``force_rms`` is the four forces' RMS (``sqrt`` of their mean square) over 0-500 Hz, each corner's beside it, and
``seat_acc_wk_rms`` the seat's ISO 2631-1 W_k-weighted RMS over 0-500 Hz.
"""

from __future__ import annotations

import math

import numpy as np

from .errors import InputError, unknown_name_error
from .metrics.bands import BANDS, BandStatistics
from .model.car import CORNERS

__all__ = ["CAR_KINDS", "CAR_INDICATORS", "CAR_METRIC_NAMES", "car_parameters"]

#: The controller kinds the car runs today: the passive car, the LQR of the four corners' unified objectives, with the
#: wheelbase's preview (:mod:`quartercar.control.car_preview`), the LQG on a sensor set
#: (:mod:`quartercar.control.car_lqg`), a corner's fixed gains at every corner, and four controllable dampers: a
#: corner's semi-active law at every corner, or the car's modal skyhook.
CAR_KINDS = (
    "passive",
    "lqr",
    "lqr-preview",
    "lqg",
    "state-feedback",
    "skyhook",
    "groundhook",
    "hybrid",
    "modal-skyhook",
)
#: The kinds of four controllable dampers (:mod:`quartercar.engine.car_dampers`), which run in time only.
CAR_DAMPER_KINDS = ("skyhook", "groundhook", "hybrid", "modal-skyhook")
#: The car's band table (see the module docstring).
CAR_INDICATORS: dict[str, tuple[str, ...]] = {
    "0-20": (
        "seat_acc",
        "heave_acc",
        "pitch_acc",
        "roll_acc",
        *(f"{c}_{name}" for name in ("body_acc", "susp_defl", "tire_load") for c in CORNERS),
    ),
    "20-50": ("seat_acc", *(f"{c}_body_acc" for c in CORNERS)),
    "50-500": ("seat_acc", *(f"{c}_body_acc" for c in CORNERS)),
}
#: Every metric of a car's band table (a sweep's record): the band values, then the effort and comfort figures.
CAR_METRIC_NAMES: tuple[str, ...] = (
    *(f"{out} {band}" for band, outs in CAR_INDICATORS.items() for out in outs),
    "force_rms",
    "seat_acc_wk_rms",
    *(f"{c}_force_rms" for c in CORNERS),
)
#: The range of the car's effort and comfort figures [Hz].
FULL_BAND = (0.0, 500.0)


def car_parameters(parameters, where: str, base_dir=None):
    """The :class:`~quartercar.model.car.CarParameters` of a car case: a car's name, file, table or object (None:
    ``c-class-car``). A corner set is refused with the car file that puts it on the car."""
    from .model.car import CarParameters, _car_from_dict, load_car
    from .model.parameter_files import BUILT_IN
    from .model.parameters import ParameterSet

    if parameters is None:
        return load_car("c-class-car")
    if isinstance(parameters, CarParameters):
        return parameters
    if isinstance(parameters, ParameterSet) or (isinstance(parameters, str) and parameters.lower() in BUILT_IN):
        name = parameters.name if isinstance(parameters, ParameterSet) else parameters
        raise InputError(
            f"{where}: '{name}' is a corner's parameter set; a car needs a car (c-class-car or a car file). To put "
            f'these corners on the car, write a car file: base = "c-class-car", [front] base = "{name}", [rear] base '
            f'= "{name}"'
        )
    if isinstance(parameters, dict):
        return _car_from_dict(parameters, where, base_dir)
    try:
        return load_car(parameters, base_dir)
    except InputError as exc:
        raise InputError(str(exc) if where in str(exc) else f"{where}: {exc}") from None


def check_car_case(case, where: str) -> None:
    """What the car does not run yet, said before anything is built."""
    if case.controller.kind not in CAR_KINDS:
        raise InputError(
            f"{where}: [controller] kind = '{case.controller.kind}' does not run on the car yet; the car runs "
            f"{', '.join(CAR_KINDS)}"
        )
    if case.controller.kind == "state-feedback":
        corner_fixed_gains(case, where)  # the gains name the corner's states
    if case.controller.kind == "lqg":
        check_car_lqg(case.controller, where)
    if case.controller.kind in CAR_DAMPER_KINDS:
        spec = case.controller
        if spec.force_table is not None or spec.bump_clearance_m is not None or spec.rebound_clearance_m is not None:
            raise InputError(
                f"{where}: the car's dampers are linear at each coefficient: no force_table or end stops yet"
            )
    if case.road.coherence is not None:
        from .road.tracks import resolve_coherence

        try:
            resolve_coherence(case.road.coherence)  # a file's errors now, naming the case
        except InputError as exc:
            raise InputError(f"{where}: [road] coherence: {exc}") from None
    if case.actuator.limits().active:
        raise InputError(f"{where}: actuator limits do not run on the car yet (a linear loop only)")
    road = case.road
    if road.method == "profile" and not str(road.profile).lower().endswith(".crg"):
        raise InputError(
            f"{where}: [road] profile = '{road.profile}' is one track; the car needs two: an OpenCRG surface "
            "(.crg, read at +-track/2 about track_v_m), an event (both tracks) or the random road"
        )


def check_car_lqg(spec, where: str) -> None:
    """The car's LQG: its sensors named on the car, without the corner's command low-pass and anti-alias filters (not
    on the car yet)."""
    from .control.car_lqg import car_sensor_names
    from .model.car import build_car_model

    for key, default in (("command_lowpass_hz", None), ("anti_alias_hz", None)):
        if getattr(spec, key) != default:
            raise InputError(f"{where}: [controller] {key} does not run on the car's LQG yet (a corner's only)")
    from .control.car_lqg import car_sensor_rows

    try:
        car_sensor_rows(build_car_model(), car_sensor_names(spec.sensors))  # the names, before anything is built
    except InputError as exc:
        raise InputError(f"{where}: [controller] sensors: {exc}") from None


def wheel_roads(case):
    """The random road per wheel (:func:`~quartercar.road.tracks.per_wheel`): the case's, or with an enveloping
    each axle's tire's (its own radius and its contact length at the car's static load on it); made once per case."""
    if case.road.enveloping in ("auto", "none"):
        return case.roughness

    def axle(corner: str):
        from .road.drive import random_road, resolve_enveloping

        return random_road(case.road, resolve_enveloping(case.road, case.parameters.loaded_corner(corner), case.tire))

    def make():
        front, rear = axle("fl"), axle("rl")
        return (front, front, rear, rear)

    return case.cached("wheel_roads", make, road=True)


def positions(case) -> list[tuple[float, float]]:
    """The wheels' ``(x, y)`` [m] in :data:`~quartercar.model.car.CORNERS` order."""
    return [case.parameters.position(c) for c in CORNERS]


def coherence(case):
    """The tracks' coherence model or file (``[road] coherence``, default isotropic)."""
    return case.road.coherence or "isotropic"


def car_model(case):
    """The car's :class:`~quartercar.model.statespace.Model` (no actuator dynamics)."""
    from .model.car import build_car_model

    return build_car_model(case.parameters, case.model, case.tire, case.rolling_speed)


def car_plant(case):
    """The car with its four actuators (with four controllable dampers: the car with each at ``c_min``)."""
    from .model.actuators import with_actuator

    if case.controller.kind == "passive":
        return case.build_model()
    if case.controller.kind in CAR_DAMPER_KINDS:
        from .model.car import build_car_model

        c_min = case.controller.c_min
        return build_car_model(case.parameters, case.model, case.tire, case.rolling_speed, c_min)
    return with_actuator(case.build_model(), case.actuator.kind, case.actuator.bandwidth_rad_s)


def corner_fixed_gains(case, where: str = "case") -> np.ndarray:
    """``K`` (forces x the plant's states) of ``state-feedback`` on the car: the gains, named by a corner's states,
    applied at every corner to its own states; a corner's ``body_rel_disp`` and ``body_vel`` are the body's point
    above it (heave plus the pitch and roll angles times the corner's place). On the decoupled car under equal
    left and right inputs each corner is the quarter car under the same law (tested).

    Raises
    ------
    InputError
        For a gain on a state no corner has (naming a corner's states).
    """
    plant, car = case.plant(), case.parameters
    gain = np.zeros((len(CORNERS), plant.n_states))
    corner_states = sorted(
        {name[3:] for name in plant.state_names if name[:2] in CORNERS} | {"body_rel_disp", "body_vel"}
    )
    for i, c in enumerate(CORNERS):
        x, y = car.position(c)
        for state, k in case.controller.applied_gains().items():
            if state in ("body_rel_disp", "body_vel"):
                kind = "disp" if state == "body_rel_disp" else "vel"
                on = {state: 1.0, f"pitch_{kind}": x, f"roll_{kind}": y}
            elif f"{c}_{state}" in plant.state_names:
                on = {f"{c}_{state}": 1.0}
            else:
                raise unknown_name_error("state of a corner in [controller] gains", state, corner_states, where)
            for name, weight in on.items():
                gain[i, plant.state_names.index(name)] += k * weight
    return gain


def car_law(case):
    """The car's digital law: None (passive), the gain ``K`` (forces x the plant's states) of the LQR or of the
    fixed gains (:func:`car_gain`), or the :class:`~quartercar.control.car_law.CarLaw` of the preview LQR or of the
    LQG on its sensors."""
    from .control.kinds import filter_road

    kind = case.controller.kind
    if kind == "lqg":
        from .control.car_lqg import car_lqg_law

        return car_lqg_law(case.plant(), case.controller, filter_road(case).velocity_psd, case.loop)
    if kind == "lqr-preview":
        from .control.car_preview import car_preview_law

        model, objective = _design(case)
        car, speed, psd = case.parameters, case.road.speed_mps, filter_road(case).velocity_psd
        return car_preview_law(case.plant(), model, objective, case.loop, car.wheelbase, speed, case.controller, psd)
    return car_gain(case)


def _design(case):
    """``(model, (Q, R, N))``: what the car's LQR is designed on (the model, or with ``include_actuator`` the plant
    with its actuators) and the four corners' unified objectives on it (with the body's weights)."""
    from .control.car import car_unified_objective

    spec = case.controller
    model = case.plant() if spec.include_actuator else case.build_model()
    return model, car_unified_objective(model, spec.lqr_weights(), spec.body_weights)


def car_gain(case) -> np.ndarray | None:
    """``K`` (forces x the plant's states) of the car's LQR, or None (passive): the continuous design (or ``design =
    "discrete"``, dlqr at the control period with the exactly sampled cost) of the sum of the four corners' unified
    objectives, on the model (or with ``include_actuator`` its actuators)."""
    if case.controller.kind == "passive":
        return None
    if case.controller.kind == "state-feedback":
        return corner_fixed_gains(case, case.source)
    from .control.lqr import discretize_cost, dlqr, lqr_gain

    plant = case.plant()
    model, (Q, R, N) = _design(case)
    if case.controller.design == "discrete":
        phi, gamma, q_d, r_d, n_d = discretize_cost(model.A, model.B_u, Q, R, N, case.loop.control_period_s)
        design, _ = dlqr(phi, gamma, q_d, r_d, n_d)
    else:
        design, _ = lqr_gain(model.A, model.B_u, Q, R, N)
    gain = np.zeros((design.shape[0], plant.n_states))
    for j, name in enumerate(model.state_names):
        gain[:, plant.state_names.index(name)] = design[:, j]
    return gain


def car_loop(case):
    """The continuous loop: the car with ``u = -K x`` (the passive car as it is)."""
    from .control.car import car_closed_loop

    if case.controller.kind in ("lqg", "lqr-preview"):
        raise InputError(
            f"the car's {case.controller.kind} runs in the exact sampled loop and in time; its continuous counterpart "
            'is not built (method = "sampled" or "time")'
        )
    gain = _law(case)
    plant = case.plant()
    return plant if gain is None else car_closed_loop(plant, gain, case.controller.kind)


def _law(case):
    return case.cached("car_law", lambda: car_law(case))


def _forces(case) -> list[str]:
    """The four forces' outputs (none on the passive car and with controllable dampers: its dampers' forces)."""
    return [] if case.controller.kind in ("passive", *CAR_DAMPER_KINDS) else [f"{c}_force" for c in CORNERS]


def band_outputs(case) -> list[str]:
    """What the band table integrates: :data:`CAR_INDICATORS`' outputs and the forces."""
    return sorted({*(n for outs in CAR_INDICATORS.values() for n in outs), *_forces(case)})


def car_method(case, method: str) -> str:
    """``auto``: the exact sampled-data loop for the LQR, the continuous loop for the passive car, the time domain
    on a surface or an event (which have no exact method)."""
    if not case.road.is_random:
        if method not in ("auto", "time"):
            case._random_road(f"the {method} method")  # says what a deterministic road needs
        return "time"
    if case.controller.kind in CAR_DAMPER_KINDS:
        if method not in ("auto", "time"):
            raise InputError(
                f"the car's controllable dampers ({case.controller.kind}) are a nonlinear loop: they run in time only "
                f'(method = "time"), not by the {method} method'
            )
        return "time"
    if method == "auto":
        return "continuous" if case.controller.kind == "passive" else "sampled"
    return method


def _check_outputs(loop, names) -> None:
    for name in names:
        if name not in loop.output_names:
            raise unknown_name_error("output of the car", name, loop.output_names)


def car_frequency_response(case, output, frequencies_hz, wheel: str = "all"):
    """``H`` from road velocity to ``output`` (a name or a list): ``wheel="all"`` the four wheels on one road, the
    rear ``L / v`` after the front (the car on coherent tracks), or one wheel's road alone (``"fl"`` .. ``"rr"``)."""
    from .analysis.car import car_transfer
    from .analysis.frequency import FrequencyResponse, log_frequency_grid

    loop = case.cached("car_loop", lambda: car_loop(case))
    names = [output] if isinstance(output, str) else list(output)
    _check_outputs(loop, names)
    f = log_frequency_grid(0.1, 500.0) if frequencies_hz is None else np.asarray(frequencies_hz, dtype=float)
    h = car_transfer(loop, names, f)
    if wheel == "all":
        delay = np.exp(-2j * math.pi * f * case.parameters.wheelbase / case.road.speed_mps)
        response = h[:, :, 0] + h[:, :, 1] + (h[:, :, 2] + h[:, :, 3]) * delay[:, None]
    elif wheel in CORNERS:
        response = h[:, :, CORNERS.index(wheel)]
    else:
        raise unknown_name_error("wheel", str(wheel), ("all", *CORNERS))
    return FrequencyResponse(f, {name: response[:, k] for k, name in enumerate(names)}, case.label)


def car_sampled(case, names):
    """The car's exact sampled-data loop (:func:`~quartercar.analysis.car_sampled.car_sampled_loop`) for ``names``,
    made once per case and outputs."""
    from .analysis.car_sampled import car_sampled_loop

    def make():
        return car_sampled_loop(
            case.plant(), _law(case), case.loop, wheel_roads(case), positions(case), coherence(case), names
        )

    return case.cached(f"car_sampled:{','.join(names)}", make, road=True)


def car_psd(case, output: str, f: np.ndarray, method: str) -> np.ndarray:
    """One output's one-sided PSD [unit^2/Hz] by the exact ``method``."""
    from .analysis.car import car_psd as continuous_psd

    method = car_method(case, method)
    _check_outputs(case.plant(), [output])
    if method == "time":
        raise InputError("a PSD of the car in time is its run's: case.simulate().psd(...)")
    if method == "sampled":
        return car_sampled(case, [output]).psd([output], f)[0]
    loop = case.cached("car_loop", lambda: car_loop(case))
    return continuous_psd(loop, wheel_roads(case), positions(case), output, f, coherence(case))


def car_spectral_function(case, method: str, names):
    """``(spectra(f) -> (F, K, K), breakpoints(f1, f2))`` of ``names`` by the exact ``method``: the spectral matrix
    (``G_ij = E[conj(Y_i) Y_j]``, one-sided [unit_i unit_j/Hz]) and where it peaks (the sound at the ear's)."""
    from .analysis.car import car_spectra, car_spectral_matrix

    _check_outputs(case.plant(), names)
    if car_method(case, method) == "sampled":
        loop = car_sampled(case, names)
        return (lambda f: loop.spectral_matrix(names, f)), loop.lines_hz
    system, roads = case.cached("car_loop", lambda: car_loop(case)), wheel_roads(case)
    _, points = car_spectra(system, roads, positions(case), coherence(case), case.parameters.wheelbase)
    return (lambda f: car_spectral_matrix(system, roads, positions(case), names, f, coherence(case))), (
        lambda f1, f2: np.array(points(f1, f2))
    )


def car_continuous_spectra(case):
    """``(psd, points)`` of the car's continuous loop on its tracks (:func:`~quartercar.analysis.car.car_spectra`):
    ``psd(names, f)`` ``(K, F)`` [unit^2/Hz], ``points(f_low, f_high)`` its modes and wheelbase nulls [Hz]."""
    from .analysis.car import car_spectra

    system = case.cached("car_loop", lambda: car_loop(case))
    return car_spectra(system, wheel_roads(case), positions(case), coherence(case), case.parameters.wheelbase)


def car_bands(case, method: str) -> BandStatistics:
    """The car's band table (:data:`CAR_INDICATORS`) by ``method``, and its figures over :data:`FULL_BAND`: the
    bands' powers summed (they tile 0-500 Hz), the seat's W_k-weighted with the others in one pass."""
    from .analysis.car import band_table
    from .metrics.spectra import wk_weighting

    method = car_method(case, method)
    if method == "time":
        return case.simulate().metrics()
    forces = _forces(case)
    if method == "sampled":
        loop = car_sampled(case, band_outputs(case))
        psd, points = loop.psd, loop.lines_hz
        text = f"sampled (exact), {case.loop.control_rate_hz:g} Hz, delay {case.loop.delay_s * 1e3:g} ms"
    else:
        psd, points = car_continuous_spectra(case)
        text = "continuous (exact)"

    def with_figures(names, f):  # "seat_acc_wk": the seat's PSD W_k-weighted
        values = psd([n.removesuffix("_wk") for n in names], f)
        values[names.index("seat_acc_wk")] *= wk_weighting(f) ** 2
        return values

    figures = (*forces, "seat_acc_wk")
    table = band_table(with_figures, BANDS, {b: (*o, *figures) for b, o in CAR_INDICATORS.items()}, points)
    power = {name: sum(table[band][name] ** 2 for band in BANDS) for name in figures}
    extra = {f"{name}_rms": math.sqrt(p) for name, p in power.items()}
    force_rms = math.sqrt(float(np.mean([power[name] for name in forces]))) if forces else 0.0
    bands = {band: {name: table[band][name] for name in outs} for band, outs in CAR_INDICATORS.items()}
    return BandStatistics(bands, force_rms, _settings(case, text), extra)


def _settings(case, method: str) -> dict:
    road = case.roughness.to_dict() if case.roughness is not None else case.road.to_table()
    tracks = {"coherence": str(coherence(case))} if case.road.is_random else {}
    return {
        "method": method,
        "vehicle": "car",
        "car": case.parameters.name,
        "corner_model": case.model,
        **tracks,
        "road": road,
    }
