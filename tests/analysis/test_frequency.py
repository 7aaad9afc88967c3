"""Frequency responses: closed forms and scipy.signal as a second implementation."""

import numpy as np
import pytest

from quartercar import InputError, build_model, closed_loop
from quartercar.analysis import frequency_response, log_frequency_grid
from quartercar.control import design_lqr
from quartercar.model.network import ROAD, Network, Node, kelvin_voigt


def test_one_dof_transmissibility_closed_form():
    m, k, c = 100.0, 1e4, 300.0
    net = Network([Node("body", m)], [kelvin_voigt("mount", "body", ROAD, k, c)])
    model = net.model({"body_vel": net.velocity("body"), "body_acc": net.acceleration("body")})
    f = np.array([0.1, 1.59, 10.0, 300.0])
    s = 2j * np.pi * f
    t = (c * s + k) / (m * s**2 + c * s + k)  # body velocity / road velocity
    fr = frequency_response(model, f)
    np.testing.assert_allclose(fr.response["body_vel"], t, rtol=1e-12)
    np.testing.assert_allclose(fr.response["body_acc"], s * t, rtol=1e-12)


def test_matches_python_control(any_model):
    design = design_lqr(any_model)
    system = closed_loop(any_model, design.feedback).select(["body_acc", "susp_defl", "tire_load"])
    f = log_frequency_grid(0.1, 500, 20)
    fr = frequency_response(system, f)
    reference = system.to_control()(2j * np.pi * f)  # python-control's own evaluation, shape (p, 1, m)
    for i, name in enumerate(system.output_names):
        # two LU solves of (j w I - A), each good to eps cond: relative to the response's largest value (a small
        # response is a difference of large terms: 1e-10 of the maximum, ~1e4 cond x eps on the stiff models)
        scale = np.abs(reference[i, 0]).max()
        np.testing.assert_allclose(fr.response[name], reference[i, 0], rtol=1e-9, atol=1e-10 * scale)


def test_grid_and_errors():
    grid = log_frequency_grid(0.1, 500)
    assert grid[0] == pytest.approx(0.1) and grid[-1] == pytest.approx(500)
    assert np.all(np.diff(np.log(grid)) < np.log(10) / 399)
    with pytest.raises(InputError, match="f_min < f_max"):
        log_frequency_grid(10, 1)
    with pytest.raises(InputError, match="frequencies >= 0"):
        frequency_response(build_model("lfm"), [1.0, float("nan")])
    with pytest.raises(InputError, match="did you mean 'body_acc'"):
        frequency_response(build_model("lfm"), [1.0], outputs="body_accel")


def test_frame_has_magnitude_and_phase():
    frame = frequency_response(build_model("lfm"), [1.0, 2.0], outputs="body_acc").to_frame()
    assert list(frame.columns) == ["body_acc_magnitude", "body_acc_phase_deg"]
