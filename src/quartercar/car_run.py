"""The whole car in time (``Case(..., vehicle="car").simulate()``; ``docs/model.md``, "The whole car"): its run on the
random road's two tracks after the start-up, or on a surface or an event from rest, under its digital law
(:mod:`quartercar.engine.car`) or with four controllable dampers (:mod:`quartercar.engine.car_dampers`), and the
run's metrics, the car's band table (:data:`~quartercar.car_case.CAR_INDICATORS`)."""

from __future__ import annotations

import math

import numpy as np

from .car_case import (
    CAR_DAMPER_KINDS,
    CAR_INDICATORS,
    FULL_BAND,
    _check_outputs,
    _law,
    _settings,
    band_outputs,
    coherence,
    positions,
    wheel_roads,
)
from .engine.result import SimulationResult
from .metrics.bands import BandStatistics
from .model.car import CORNERS

__all__ = ["CarSimulation", "car_outputs", "surface_roads", "car_simulate", "damper_law"]


class CarSimulation(SimulationResult):
    """A time-domain run of the car (:class:`~quartercar.engine.SimulationResult`'s signals), whose metrics are the
    car's band table (:data:`CAR_INDICATORS`, ``seat_acc_wk_rms``, the forces)."""

    def metrics(self, **options):
        from .metrics.spectra import band_power, wk_weighting
        from .metrics.statistics import time_domain_statistics

        stats = time_domain_statistics(self, indicators=CAR_INDICATORS, **options)
        spectrum = self.psd(["seat_acc"], stats.extra["segment_s"])
        weighted = spectrum.psd["seat_acc"] * wk_weighting(spectrum.frequency_hz) ** 2
        stats.extra["seat_acc_wk_rms"] = math.sqrt(band_power(spectrum.frequency_hz, weighted, *FULL_BAND))
        forces = [name for name in self.signals if name.endswith("_force") and name[:2] in CORNERS]
        if forces:
            squares = {name: float(np.mean(self.signals[name] ** 2)) for name in forces}
            stats.extra.update({f"{name}_rms": math.sqrt(p) for name, p in squares.items()})
            force_rms = math.sqrt(float(np.mean(list(squares.values()))))
            stats = BandStatistics(stats.bands, force_rms, stats.settings, stats.extra)
        return stats


def car_outputs(case) -> list[str]:
    """What a car's run records: ``[run] outputs``, or the band table's outputs and the forces."""
    return list(case.run.outputs) if case.run.outputs is not None else band_outputs(case)


def surface_roads(case, n_steps: int) -> np.ndarray:
    """``(n_steps, 4)``: the road velocities [m/s] of the four wheels on a surface or an event, each through its own
    tire's enveloping (its axle's parameter set): an OpenCRG surface read at ``track_v_m +- track / 2``, an event
    under both tracks; the rear wheels read theirs ``L / v`` later (:func:`~quartercar.engine.car.read_later`)."""
    from .engine.car import read_later
    from .road.drive import resolve_enveloping, road_record

    road, car, step = case.road, case.parameters, case.loop.plant_step_s
    surface = road.method == "profile"
    columns = []
    for c in CORNERS:
        track = car.track_front if c[0] == "f" else car.track_rear
        lateral = road.track_v_m + (track / 2 if c[1] == "l" else -track / 2)
        wheel = road.replace(track_v_m=lateral) if surface else road
        felt = road_record(wheel, None, resolve_enveloping(wheel, car.loaded_corner(c), case.tire), step, n_steps, 0)
        later = 0.0 if c[0] == "f" else car.wheelbase / road.speed_mps
        columns.append(read_later(felt.velocity, later, step) if later else felt.velocity)
    return np.column_stack(columns)


def car_simulate(case) -> CarSimulation:
    """The car's digital loop in time (:func:`~quartercar.engine.car.simulate_car`): on the random road ``[run]``
    duration after its transient; on a surface or an event from rest, the transient left to the metrics (as a
    corner's run); at the plant step, with the law (the LQR, the LQG) sampled at the control rate and delayed."""
    from .engine.car import run_car, simulate_car

    if case.controller.kind in CAR_DAMPER_KINDS:
        return _simulate_dampers(case)
    law = _law(case)
    loop, run = case.loop, case.run
    noise_seed = getattr(case.controller, "noise_seed", 2)
    plant = case.plant()
    _check_outputs(plant, car_outputs(case))
    if not case.road.is_random:
        signals = run_car(
            plant,
            surface_roads(case, case.n_steps),
            loop.plant_step_s,
            car_outputs(case),
            law,
            loop.steps_per_period,
            loop.delay_steps,
            noise_seed,
        )
        settings = {**_settings(case, "time"), "duration_s": run.duration_s}
        return CarSimulation(
            signals, 1 / loop.plant_step_s, np.zeros(0), loop.control_rate_hz, run.transient_s, settings
        )
    result = simulate_car(
        plant,
        case.parameters,
        wheel_roads(case),
        coherence(case),
        run.duration_s,
        loop.plant_step_s,
        run.seed,
        car_outputs(case),
        run.transient_s,
        law,
        loop.steps_per_period,
        loop.delay_steps,
        noise_seed,
    )
    settings = {**_settings(case, "time"), "seed": run.seed, "duration_s": run.duration_s}
    return CarSimulation(result.signals, result.sample_rate_hz, np.zeros(0), loop.control_rate_hz, 0.0, settings)


def damper_law(case):
    """The :class:`~quartercar.engine.car_dampers.CarDamperLaw` of a car case's controllable dampers."""
    from .control.car_lqg import BODY_ACCELEROMETERS
    from .control.semiactive import SEMI_ACTIVE_KINDS
    from .control.sensors import DEFAULT_NOISE_RMS
    from .engine.car_dampers import CarDamperLaw

    spec = case.controller
    if spec.kind != "modal-skyhook":
        share = SEMI_ACTIVE_KINDS[spec.kind]
        return CarDamperLaw("corner", spec.alpha if share is None else share, spec.c_sky, spec.c_ground)
    places = None
    if spec.velocities == "accelerometers":
        places = [case.parameters.position(c) for c in BODY_ACCELEROMETERS]
    noise = spec.noise_scale * DEFAULT_NOISE_RMS["body_acc"]
    gains = (spec.c_heave, spec.c_pitch, spec.c_roll)
    return CarDamperLaw("modal", modal_gains=gains, accelerometers=places, leak_hz=spec.leak_hz, noise_rms=noise)


def _simulate_dampers(case) -> CarSimulation:
    """The car with its four controllable dampers in time (:mod:`quartercar.engine.car_dampers`): the random road's
    tracks after the start-up, or a surface or an event from rest."""
    from .engine.car import car_tracks
    from .engine.car_dampers import run_car_dampers
    from .road.tracks import per_wheel

    loop, run, plant = case.loop, case.run, case.plant()
    outputs, step = car_outputs(case), loop.plant_step_s
    _check_outputs(plant, outputs)
    seed = getattr(case.controller, "noise_seed", 2)
    law, places = damper_law(case), positions(case)
    if not case.road.is_random:
        roads = surface_roads(case, case.n_steps)
        signals = run_car_dampers(plant, roads, step, outputs, law, case.controller, loop, places, seed)
        settings = {**_settings(case, "time"), "duration_s": run.duration_s}
        return CarSimulation(signals, 1 / step, np.zeros(0), loop.control_rate_hz, run.transient_s, settings)
    import scipy.fft

    wheels = per_wheel(wheel_roads(case), 4)
    skip = int(math.ceil((run.transient_s + case.parameters.wheelbase / wheels[0].speed_mps) / step))
    n_steps = int(round(run.duration_s / step)) + skip
    tracks = car_tracks(
        wheels, coherence(case), case.parameters, scipy.fft.next_fast_len(n_steps, real=True), step, run.seed
    )
    roads = np.column_stack([tracks[c][:n_steps] for c in CORNERS])
    signals = run_car_dampers(plant, roads, step, outputs, law, case.controller, loop, places, seed)
    settings = {**_settings(case, "time"), "seed": run.seed, "duration_s": run.duration_s}
    kept = {name: signal[skip:] for name, signal in signals.items()}
    return CarSimulation(kept, 1 / step, np.zeros(0), loop.control_rate_hz, 0.0, settings)
