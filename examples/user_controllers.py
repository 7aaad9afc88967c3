"""Two user-written controllers for the quartercar sampled-data loop.

Any object with ``reset(plant, control_period_s)`` and ``command(time_s, state) -> float`` plugs
in. Use from Python::

    from quartercar.engine.loop import simulate_loop
    simulate_loop(plant, BodyVelocityPD(gain=2000.0), road, loop)

or from a scenario file::

    [controller]
    kind = "python"
    path = "user_controllers.py:make_filtered_lqr"   # next to the scenario file
    options = { cutoff_hz = 30.0 }
"""

import numpy as np


class BodyVelocityPD:
    """``u = -(K_p v_s + K_d a_s)``: a skyhook-like damping force on the body velocity, with an
    optional derivative of it estimated by a backward difference at the control rate."""

    def __init__(self, gain: float = 2000.0, derivative_gain: float = 0.0):
        self.gain, self.derivative_gain = gain, derivative_gain

    def reset(self, plant, control_period_s):
        self.index = plant.state_names.index("body_vel")
        self.period = control_period_s
        self.previous = 0.0

    def command(self, time_s, state):
        v = state[self.index]
        derivative = (v - self.previous) / self.period
        self.previous = v
        return -(self.gain * v + self.derivative_gain * derivative)


class FilteredLQR:
    """LQR whose command passes a first-order digital low-pass (a pre-controller filter that
    softens the steps of the zero-order hold), designed on the plant given at reset."""

    def __init__(self, cutoff_hz: float = 30.0, weights=(40.0, 100.0, 40.0, 16.0)):
        self.cutoff_hz, self.weights = cutoff_hz, weights

    def reset(self, plant, control_period_s):
        from quartercar.control import LqrWeights, design_lqr

        # designed on the plant itself; with an actuator state the command needs a small weight
        command_weight = 1e-8 if "actuator_force" in plant.state_names else 0.0
        weights = LqrWeights(*self.weights, command_weight=command_weight)
        self.gain = design_lqr(plant, weights).feedback.aligned(plant.state_names)
        self.alpha = 1.0 - np.exp(-2 * np.pi * self.cutoff_hz * control_period_s)
        self.filtered = 0.0

    def command(self, time_s, state):
        self.filtered += self.alpha * (-(self.gain @ state) - self.filtered)
        return self.filtered


def make_pd(gain=2000.0, derivative_gain=0.0):
    return BodyVelocityPD(gain, derivative_gain)


def make_filtered_lqr(cutoff_hz=30.0):
    return FilteredLQR(cutoff_hz)
