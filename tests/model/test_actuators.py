"""First-order actuator augmentation."""

import numpy as np
import pytest

from quartercar import InputError, build_model
from quartercar.model.actuators import with_actuator, with_first_order_lag


def test_force_follows_command_through_first_order_lag():
    """A bandwidth (250 rad/s) that no parameter of the model shares, so the check can only pass for w_a."""
    model = with_first_order_lag(build_model("hfm-rb"), 250.0)
    c, d_u, _ = model.output("force")
    for f in (0.0, 39.8, 250.0):
        s = 2j * np.pi * f
        h = c @ np.linalg.solve(s * np.eye(model.n_states) - model.A, model.B_u) + d_u
        assert h == pytest.approx(250.0 / (s + 250.0), rel=1e-12)


def test_body_acceleration_reads_the_actuator_state():
    """body_acc feels the actuator state through 1/m_s: a sprung mass (350 kg) unlike the bandwidth (250 rad/s)."""
    base = build_model("lfm", {"base": "c-class", "sprung_mass": 350.0})
    lagged = with_first_order_lag(base, 250.0)
    c, d_u, _ = lagged.output("body_acc")
    assert d_u == 0.0 and c[-1] == pytest.approx(1 / 350.0, rel=1e-12)
    assert lagged.A[-1, -1] == pytest.approx(-250.0) and lagged.B_u[-1] == pytest.approx(250.0)
    assert lagged.state_names[-1] == "actuator_force"


def test_bad_actuators():
    with pytest.raises(InputError, match="must be > 0"):
        with_first_order_lag(build_model("lfm"), -3.0)
    with pytest.raises(InputError, match="already has"):
        with_first_order_lag(with_first_order_lag(build_model("lfm")))
    with pytest.raises(InputError, match="did you mean 'first-order'"):
        with_actuator(build_model("lfm"), "first_order")
