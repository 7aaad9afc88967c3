"""MPC: equal to the discrete LQR when the bound is inactive, bounded and no cheaper when active,
failures handled, preview useful."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from quartercar import InputError, StateFeedback, build_model
from quartercar.control import StateFeedbackController
from quartercar.control.mpc import MpcController
from quartercar.engine.loop import simulate_loop
from quartercar.model.actuators import with_first_order_lag
from quartercar.road.roughness import RoadRoughness
from quartercar.road.synthesis import white_velocity_road
from quartercar.specs.run import LoopSettings

PLANT = with_first_order_lag(build_model("hfm-rb"))
ROAD = white_velocity_road(RoadRoughness.from_class("C", 20.0), 30_000, 1e-4, seed=5)
LOOP = LoopSettings(1000)


def _dlqr_run(mpc):
    mpc.reset(PLANT, LOOP.control_period_s)
    return simulate_loop(PLANT, StateFeedbackController(StateFeedback(mpc.lqr_gain, PLANT.state_names)), ROAD, LOOP)


@pytest.mark.parametrize("shortcut", [True, False])
def test_inactive_bound_equals_discrete_lqr(shortcut):
    mpc = MpcController(force_limit_n=1e5, shortcut=shortcut, eps=1e-9)
    result = simulate_loop(PLANT, mpc, ROAD, LOOP)
    reference = _dlqr_run(MpcController(force_limit_n=1e5))
    scale = np.abs(reference.commands).max()
    # shortcut: the same linear algebra (rounding); OSQP: its tolerance 1e-9 on v = U / F_max
    tolerance = 1e-9 * scale if shortcut else 1e-9 * 1e5 * 10
    np.testing.assert_allclose(result.commands, reference.commands, atol=tolerance)
    assert (mpc.stats.shortcut_periods == 3000) == shortcut


def test_active_bound_is_respected_and_qp_cost_no_lower(rng):
    limit = 120.0
    mpc = MpcController(force_limit_n=limit)
    result = simulate_loop(PLANT, mpc, ROAD, LOOP)
    assert np.abs(result.commands).max() <= limit * (1 + 1e-9)
    assert np.abs(result.commands).max() == pytest.approx(limit, rel=1e-6)  # the bound is met
    assert mpc.stats.summary(1e-3)["qp_solves"] > 1000 and not mpc.stats.failures
    for _ in range(20):  # per QP: the bounded optimum costs no less than the unconstrained one
        x = rng.standard_normal(PLANT.n_states) * 0.01
        f = mpc.G @ x
        v_free = mpc._unconstrained @ f
        mpc._solver.update(q=f)
        v = np.clip(mpc._solver.solve(raise_error=False).x, -1, 1)
        cost = lambda z: 0.5 * z @ mpc.H @ z + f @ z
        assert cost(v) >= cost(v_free) - 1e-9 * abs(cost(v_free))


def test_solver_failure_falls_back_without_nan():
    mpc = MpcController(force_limit_n=50.0, fallback="lqr")
    mpc.reset(PLANT, 1e-3)
    mpc._solver.update_settings(max_iter=1)
    x = np.zeros(PLANT.n_states)
    x[PLANT.state_names.index("body_vel")] = 1.0
    u = mpc.command(0.25, x)
    assert np.isfinite(u) and abs(u) <= 50.0
    assert mpc.stats.failures and mpc.stats.failures[0][0] == 0.25
    assert "maximum iterations" in mpc.stats.failures[0][1]
    hold = MpcController(force_limit_n=50.0, fallback="hold")
    hold.reset(PLANT, 1e-3)
    hold._solver.update_settings(max_iter=1)
    assert hold.command(0.0, x) == 0.0  # the last command (none yet: 0)


def test_preview_lowers_the_realised_cost():
    from quartercar.control.lqr import DEFAULT_WEIGHTS

    road = white_velocity_road(RoadRoughness.from_class("C", 20.0), 100_000, 1e-4, seed=2)
    outputs = ["body_acc", "susp_defl", "tire_defl", "body_vel", "hub_vel"]

    def cost(preview):
        result = simulate_loop(PLANT, MpcController(preview_s=preview), road, LOOP, outputs=outputs)
        w = DEFAULT_WEIGHTS.output_weights()
        return sum(w[o] * np.mean(result.steady(o) ** 2) for o in outputs)

    assert cost(0.02) < 0.97 * cost(0.0)


def test_bad_options():
    with pytest.raises(InputError, match="horizon"):
        MpcController(horizon=0)
    with pytest.raises(InputError, match="did you mean 'hold'"):
        MpcController(fallback="holds")
    with pytest.raises(InputError, match="force_limit_n must be > 0"):
        MpcController(force_limit_n=-1)


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10_000), n=st.integers(1, 20), scale=st.floats(0.1, 50.0))
def test_the_box_qp_meets_the_kkt_conditions(seed, n, scale):
    """For any positive definite H and any f: free variables have zero gradient, a variable at its upper
    bound a gradient <= 0, at its lower bound >= 0 (to 1e-8 of the data's scale)."""
    from quartercar.control.boxqp import box_qp

    rng = np.random.default_rng(seed)
    a = rng.standard_normal((n, n))
    H = a @ a.T + 0.1 * np.eye(n)
    f = scale * rng.standard_normal(n)
    v, _, status = box_qp(H, f)
    assert status == 0 and np.all(np.abs(v) <= 1.0)
    g = H @ v + f
    tol = 1e-8 * (np.abs(H).max() + np.abs(f).max())
    free = np.abs(v) < 1.0
    assert np.all(np.abs(g[free]) <= tol)
    assert np.all(g[v >= 1.0] <= tol) and np.all(g[v <= -1.0] >= -tol)


def test_the_compiled_qp_equals_osqp_qp_by_qp():
    """The same QPs (states of a bounded run, 200 N) solved by the compiled active set and by OSQP give the same
    first command to OSQP's tolerance. OSQP stops on residuals (eps 1e-9 here), which leaves ~1e-7 in the scaled
    variable on these QPs (100x less than at eps 1e-6: the error is OSQP's, the active set is exact to rounding),
    so the commands agree to 1e-4 N of the 200 N bound."""
    from quartercar.control.boxqp import box_qp

    mpc = MpcController(force_limit_n=200.0, shortcut=False, eps=1e-9)
    simulate_loop(PLANT, mpc, ROAD, LoopSettings(1000.0), ["force"])
    assert mpc.stats.summary(1e-3)["solver"] == "compiled active set"
    checked = 0
    for x in _states():
        f = mpc.G @ x
        if np.all(np.abs(mpc._unconstrained @ f) <= 1.0):
            continue  # the bound does not act: nothing to compare
        v, _, status = box_qp(mpc.H, f)
        mpc._solver.update(q=f)
        osqp = mpc._solver.solve(raise_error=False).x
        assert status == 0 and abs(v[0] - np.clip(osqp[0], -1, 1)) * 200.0 < 1e-4
        checked += 1
    assert checked >= 20


def _states(count=200):
    """Plant states at the control instants of the bounded case (the Python loop records them)."""
    mpc = MpcController(force_limit_n=200.0, compiled=False)
    seen = []
    original = mpc.command

    def record(t, x):
        if len(seen) < count:
            seen.append(x.copy())
        return original(t, x)

    mpc.command = record
    simulate_loop(PLANT, mpc, ROAD, LoopSettings(1000.0), ["force"])
    return seen
