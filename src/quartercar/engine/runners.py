"""The runners of the controller kinds: one :class:`~quartercar.case.Case` through one of the engine's loops.

A kind names its runner (:mod:`quartercar.control.kind`); each runner reads from the case what its loop needs
(road record, loop timing, outputs, limits, settings) and returns a :class:`~quartercar.engine.result.
SimulationResult`.
"""

from __future__ import annotations

__all__ = ["force_loop", "switched_loop", "damper_loop"]


def force_loop(case, plant, controller, progress):
    """The sampled-data loop of a force controller (:func:`quartercar.engine.loop.simulate_loop`)."""
    from .loop import simulate_loop

    return simulate_loop(
        plant,
        controller,
        case.road_input(),
        case.loop,
        list(case.outputs),
        case.actuator.limits(),
        float(case.run.transient_s),
        progress,
        case.to_dict(),
    )


def switched_loop(case, plants, controller, progress):
    """The loop of a damper switched between linear plants (:func:`quartercar.engine.loop.simulate_switched_loop`)."""
    from .loop import simulate_switched_loop

    return simulate_switched_loop(
        plants,
        controller,
        case.road_input(),
        case.loop,
        list(case.outputs),
        float(case.run.transient_s),
        progress,
        case.to_dict(),
    )


def damper_loop(case, plants, coefficients, law, setup):
    """The loop of a damper as built (:func:`quartercar.engine.damper.simulate_damper_loop`)."""
    from .damper import simulate_damper_loop

    return simulate_damper_loop(
        plants,
        coefficients,
        law,
        setup,
        case.road_input(),
        case.loop,
        list(case.outputs),
        float(case.run.transient_s),
        case.to_dict(),
    )
