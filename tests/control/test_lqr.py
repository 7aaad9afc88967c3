"""LQR with cross term: scalar closed form, Riccati residual, value-function identity, optimality."""

import numpy as np
import pytest
import scipy.linalg
from hypothesis import given, settings
from hypothesis import strategies as st

from quartercar import InputError, build_model, closed_loop
from quartercar.control import DEFAULT_WEIGHTS, LqrWeights, design_lqr, lqr_gain, unified_objective
from quartercar.model.actuators import with_first_order_lag


@settings(max_examples=60, deadline=None)
@given(a=st.floats(-5, 5), b=st.floats(0.1, 5), q=st.floats(0.1, 10), r=st.floats(0.1, 10), n=st.floats(-0.9, 0.9))
def test_scalar_lqr_with_cross_term_closed_form(a, b, q, r, n):
    """x' = a x + b u, J = int q x^2 + 2 n x u + r u^2: b^2 P^2 + 2 (n b - a r) P + n^2 - q r = 0."""
    n = n * np.sqrt(q * r)  # keep the cost positive definite
    K, P = lqr_gain(np.array([[a]]), np.array([[b]]), np.array([[q]]), np.array([[r]]), np.array([[n]]))
    beta = a * r - n * b
    p_exact = (beta + np.sqrt(beta**2 - b**2 * (n**2 - q * r))) / b**2
    assert P[0, 0] == pytest.approx(p_exact, rel=1e-8)
    assert K[0, 0] == pytest.approx((b * p_exact + n) / r, rel=1e-8)
    assert a - b * K[0, 0] < 0


def test_unified_objective_terms(c_class):
    model = build_model("lfm")
    Q, R, N = unified_objective(model)
    assert R[0, 0] == pytest.approx(1 / c_class.sprung_mass**2)  # only body_acc feels u directly
    c_acc, d_acc, _ = model.output("body_acc")
    np.testing.assert_allclose(N[:, 0], c_acc * d_acc, rtol=1e-14)
    assert np.all(np.linalg.eigvalsh(Q) > -1e-6 * np.abs(Q).max())


@pytest.mark.parametrize("name", ["lfm", "hfm-rt", "hfm-rb", "hfm-rb-dual-path"])
def test_riccati_residual_and_value_function(name):
    model = build_model(name)
    design = design_lqr(model)
    Q, R, N = unified_objective(model)
    A, B, P, K = model.A, model.B_u[:, None], design.riccati, design.gain[None, :]
    residual = A.T @ P + P @ A - (P @ B + N) @ np.linalg.solve(R, B.T @ P + N.T) + Q
    assert np.abs(residual).max() < 1e-8 * np.abs(Q).max() + 1e-9 * np.abs(A.T @ P).max()
    assert np.all(design.closed_loop_poles.real < 0)
    # Value function: the closed-loop cost from x0 is x0' P x0 (Lyapunov equation of the cost rows).
    Acl = A - B @ K
    Qcl = Q - N @ K - K.T @ N.T + K.T @ R @ K
    X = scipy.linalg.solve_continuous_lyapunov(Acl.T, -Qcl)
    np.testing.assert_allclose(X, P, rtol=1e-6, atol=1e-8 * np.abs(P).max())


@settings(max_examples=15, deadline=None)
@given(st.lists(st.floats(-1, 1), min_size=4, max_size=4))
def test_any_perturbed_gain_costs_more(direction):
    """Optimality: J(K) = trace of the cost Lyapunov solution is minimal at the LQR gain."""
    model = build_model("lfm")
    design = design_lqr(model)
    Q, R, N = unified_objective(model)
    B = model.B_u[:, None]

    def cost(K):
        Acl = model.A - B @ K
        if np.any(np.linalg.eigvals(Acl).real >= 0):
            return np.inf
        Qcl = Q - N @ K - K.T @ N.T + K.T @ R @ K
        return np.trace(scipy.linalg.solve_continuous_lyapunov(Acl.T, -Qcl))

    K0 = design.gain[None, :]
    delta = np.array(direction)[None, :] * 0.05 * np.abs(K0)
    assert cost(K0 + delta) >= cost(K0) * (1 - 1e-9)


def test_weights_validation():
    assert LqrWeights.from_sequence([40, 100, 40, 16]) == DEFAULT_WEIGHTS
    with pytest.raises(InputError, match="4 values"):
        LqrWeights.from_sequence([1, 2, 3])
    with pytest.raises(InputError, match="hub_vel must be >= 0"):
        LqrWeights(hub_vel=-1.0)


def test_design_with_actuator_state_needs_a_command_weight():
    model = with_first_order_lag(build_model("hfm-rb"))
    with pytest.raises(InputError, match="command_weight"):
        design_lqr(model)
    design = design_lqr(model, LqrWeights(command_weight=1e-8))
    assert "actuator_force" in design.feedback.state_names
    assert closed_loop(model, design.feedback).is_stable()


def test_emulated_gain_pads_the_actuator_state():
    model = build_model("hfm-rb")
    design = design_lqr(model)
    lagged = with_first_order_lag(model)
    row = design.feedback.aligned(lagged.state_names)
    assert row[-1] == 0.0 and np.array_equal(row[:-1], design.gain)
    with pytest.raises(InputError, match="does not have"):
        design_lqr(lagged, LqrWeights(command_weight=1e-8)).feedback.aligned(model.state_names)


def test_discrete_lqr_tends_to_continuous():
    """dlqr on the ZOH plant with the exactly sampled cost -> continuous gain as T -> 0 (first order in T)."""
    from quartercar.control import design_discrete_lqr

    model = build_model("lfm")
    continuous = design_lqr(model).gain
    errors = [np.abs(design_discrete_lqr(model, T).gain / continuous - 1).max() for T in (1e-3, 1e-4, 1e-5)]
    assert errors[0] > errors[1] > errors[2]
    assert errors[2] < 2e-3
    assert errors[1] / errors[2] == pytest.approx(10, rel=0.3)


def test_sampled_cost_closed_form():
    """Van Loan on a scalar: x' = a x + b u held; int_0^T q x^2 dt with x(t) = e^{at} x0 is q x0^2 (e^{2aT}-1)/(2a)."""
    from quartercar.control.lqr import discretize_cost

    a, b, q, T = -2.0, 1.0, 3.0, 0.1
    phi, gamma, q_d, r_d, n_d = discretize_cost(
        np.array([[a]]), np.array([[b]]), np.array([[q]]), np.array([[0.0]]), np.array([[0.0]]), T
    )
    assert phi[0, 0] == pytest.approx(np.exp(a * T))
    assert gamma[0, 0] == pytest.approx(b * (np.exp(a * T) - 1) / a)
    assert q_d[0, 0] == pytest.approx(q * (np.exp(2 * a * T) - 1) / (2 * a), rel=1e-12)


@pytest.mark.parametrize("a", [-2.0, -3e3, -8e6])
def test_sampled_cost_of_a_stiff_mode_stays_exact(a):
    """The same closed form for a mode that decays in a tiny fraction of the period (a light top mount:
    |a| T = 8 000): Van Loan's block exponential would hold e^{8000}; the halved period and the doubling keep
    the cost exact to 1e-12, and the process noise likewise."""
    from quartercar.control.lqg import _process_noise
    from quartercar.control.lqr import discretize_cost, van_loan_halvings

    b, q, T = 1.0, 3.0, 1e-3
    A = np.array([[a]])
    phi, gamma, q_d, r_d, n_d = discretize_cost(
        A, np.array([[b]]), np.array([[q]]), np.zeros((1, 1)), np.zeros((1, 1)), T
    )
    # Van Loan's exponential by scaling and squaring: ~(number of squarings) eps relative, 1e-11 for |a| T up to 8e3
    assert q_d[0, 0] == pytest.approx(q * np.expm1(2 * a * T) / (2 * a), rel=1e-11, abs=0)
    assert gamma[0, 0] == pytest.approx(b * np.expm1(a * T) / a, rel=1e-11, abs=0)
    assert r_d[0, 0] == pytest.approx(
        q * (b / a) ** 2 * (T - 2 * np.expm1(a * T) / a + np.expm1(2 * a * T) / (2 * a)), rel=1e-9
    )
    w = _process_noise(A, np.array([b]), T, 2.0 * q)  # intensity q: int_0^T e^{2 a s} q b^2 ds
    assert w[0, 0] == pytest.approx(q * b * b * np.expm1(2 * a * T) / (2 * a), rel=1e-11, abs=0)
    assert (van_loan_halvings(A, T) > 0) == (abs(a) * T > 4)
