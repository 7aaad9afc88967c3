"""The reference models against an independent dynamic-stiffness (impedance) solution.

The oracle below writes the mass, damping and stiffness matrices of each network
by hand in absolute coordinates and solves ``(s^2 M + s C + K) Z = F`` per
frequency; it shares no code with the assembler. A massless node is just a zero
on the diagonal of M, which the frequency domain handles without special cases.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from quartercar import build_model, get_parameter_set
from quartercar.analysis import frequency_response
from quartercar.model.models import top_mount_dynamic_stiffness

FREQ = np.array([0.3, 1.2, 5.0, 12.7, 30.0, 94.6, 200.0, 500.0])


def _kv(n, i, j, k, c, K, C):
    for M, v in ((K, k), (C, c)):
        M[i, i] += v
        if j is not None:
            M[j, j] += v
            M[i, j] -= v
            M[j, i] -= v


def network_matrices(name, p):
    """(M, C, K, road stiffness, road damping, actuator vector, node index) in absolute coordinates."""
    if name == "lfm":
        idx = {"body": 0, "hub": 1}
        masses = [p.sprung_mass, p.unsprung_mass]
        links = [
            ("body", "hub", p.suspension_stiffness, p.suspension_damping),
            ("hub", None, p.tire_stiffness, p.tire_damping),
        ]
        act = ("body", "hub")
    elif name == "hfm-rt":
        idx = {"body": 0, "hub": 1, "ring": 2}
        masses = [p.sprung_mass, p.hub_mass, p.ring_mass]
        links = [
            ("body", "hub", p.suspension_stiffness, p.suspension_damping),
            ("hub", "ring", p.sidewall_stiffness, p.sidewall_damping),
            ("ring", None, p.contact_stiffness, p.tire_damping),
        ]
        act = ("body", "hub")
    else:
        idx = {"body": 0, "top": 1, "hub": 2, "ring": 3}
        masses = [p.sprung_mass, p.top_mount_mass, p.hub_mass, p.ring_mass]
        links = [
            ("body", "top", p.bushing_stiffness, p.bushing_damping),
            ("hub", "ring", p.sidewall_stiffness, p.sidewall_damping),
            ("ring", None, p.contact_stiffness, p.tire_damping),
        ]
        if name == "hfm-rb":
            links.append(("top", "hub", p.strut_stiffness, p.strut_damping))
        else:  # dual path
            links += [("body", "hub", p.suspension_stiffness, 0.0), ("top", "hub", 0.0, p.suspension_damping)]
        act = ("top", "hub")
    n = len(idx)
    K, C = np.zeros((n, n)), np.zeros((n, n))
    kr, cr = np.zeros(n), np.zeros(n)
    for a, b, k, c in links:
        _kv(n, idx[a], None if b is None else idx[b], k, c, K, C)
        if b is None:
            kr[idx[a]] += k
            cr[idx[a]] += c
    bu = np.zeros(n)
    bu[idx[act[0]]], bu[idx[act[1]]] = 1.0, -1.0
    return np.diag(masses), C, K, kr, cr, bu, idx, act[0]


def impedance_outputs(name, p, f):
    """Outputs per unit road velocity and per unit actuator force, by direct impedance solution."""
    M, C, K, kr, cr, bu, idx, top = network_matrices(name, p)
    tire_node = idx["ring"] if "ring" in idx else idx["hub"]
    out = {}
    for s in 2j * np.pi * f:
        D = s * s * M + s * C + K
        zr = 1.0 / s  # road displacement for unit road velocity
        z_w = np.linalg.solve(D, (kr + s * cr) * zr)
        z_u = np.linalg.solve(D, bu)
        for key, z, road in (("w", z_w, zr), ("u", z_u, 0.0)):
            tire_k = kr[tire_node] + s * cr[tire_node]
            values = {
                "body_acc": s * s * z[idx["body"]],
                "hub_acc": s * s * z[idx["hub"]],
                "susp_defl": z[idx[top]] - z[idx["hub"]],
                "tire_load": tire_k * (road - z[tire_node]),
                "body_vel": s * z[idx["body"]],
            }
            if "ring" in idx:
                values["ring_acc"] = s * s * z[idx["ring"]]
            for name_, v in values.items():
                out.setdefault((key, name_), []).append(v)
    return {k: np.array(v) for k, v in out.items()}


def model_outputs(model, f):
    """The assembled model's responses to w and to u, from its matrices."""
    out = {}
    for key, B, D in (("w", model.B_w, model.D_w), ("u", model.B_u, model.D_u)):
        n = model.n_states
        for i, name in enumerate(model.output_names):
            h = [model.C[i] @ np.linalg.solve(s * np.eye(n) - model.A, B) + D[i] for s in 2j * np.pi * f]
            out[(key, name)] = np.array(h)
    return out


VARIANTS = [
    ("lfm", {}),
    ("hfm-rt", {}),
    ("hfm-rb", {}),
    ("hfm-rb-dual-path", {}),
    ("lfm", {"tire_damping": 150.0}),
    ("hfm-rt", {"tire_damping": 150.0}),
    ("hfm-rb", {"top_mount_mass": 2.5}),
    ("hfm-rb-dual-path", {"top_mount_mass": 1.0, "tire_damping": 80.0}),
]


@pytest.mark.parametrize("name, changes", VARIANTS)
def test_frequency_response_equals_impedance_solution(name, changes, c_class):
    p = c_class.replace(**changes) if changes else c_class
    model = build_model(name, p)
    expected = impedance_outputs(name, p, FREQ)
    got = model_outputs(model, FREQ)
    for key, value in expected.items():
        # Both are direct solves of well-conditioned small systems: agreement to ~1e-9 relative.
        np.testing.assert_allclose(got[key], value, rtol=1e-8, atol=1e-12 * np.max(np.abs(value)), err_msg=str(key))
    fr = frequency_response(model, FREQ)
    np.testing.assert_allclose(fr.response["body_acc"], expected[("w", "body_acc")], rtol=1e-8)


def test_test_vehicle_models_match_impedance():
    p = get_parameter_set("test-vehicle-front")
    for name in ("lfm", "hfm-rt", "hfm-rb"):
        expected = impedance_outputs(name, p, FREQ)
        got = model_outputs(build_model(name, p), FREQ)
        np.testing.assert_allclose(got[("w", "body_acc")], expected[("w", "body_acc")], rtol=1e-8)


pos = st.floats(0.5, 2.0)


@settings(max_examples=20, deadline=None)
@given(st.tuples(pos, pos, pos, pos, pos, pos))
def test_random_hfm_rb_matches_impedance(c_class, scales):
    import warnings

    from quartercar import ParameterWarning

    names = ["sprung_mass", "hub_mass", "bushing_stiffness", "strut_damping", "sidewall_damping", "contact_stiffness"]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ParameterWarning)
        p = c_class.replace(**{k: getattr(c_class, k) * s for k, s in zip(names, scales)})
    expected = impedance_outputs("hfm-rb", p, FREQ)
    got = model_outputs(build_model("hfm-rb", p), FREQ)
    for key in (("w", "body_acc"), ("u", "susp_defl"), ("w", "tire_load")):
        np.testing.assert_allclose(got[key], expected[key], rtol=1e-7)


def test_every_model_has_the_spec_outputs(any_model):
    required = {
        "body_acc",
        "body_vel",
        "hub_vel",
        "susp_defl",
        "tire_defl",
        "tire_load",
        "hub_acc",
        "wheel_acc",
        "force",
    }
    assert required <= set(any_model.output_names)
    assert ("ring_acc" in any_model.output_names) == (any_model.name != "lfm")


def test_body_acceleration_feedthrough(c_class):
    """u reaches the body directly: 1/m_s with the actuator on the body; through the massless
    top-mount node only the bushing's share of the node damping, c_sb / ((c_sb + c_sr) m_s)."""
    p = c_class
    for name in ("lfm", "hfm-rt"):
        assert build_model(name).output("body_acc")[1] == pytest.approx(1 / p.sprung_mass, rel=1e-14)
    d_u = build_model("hfm-rb").output("body_acc")[1]
    assert d_u == pytest.approx(p.bushing_damping / ((p.bushing_damping + p.strut_damping) * p.sprung_mass), rel=1e-12)
    assert build_model("hfm-rb", p.replace(top_mount_mass=1.0)).output("body_acc")[1] == 0.0


def test_tire_deflection_is_load_over_static_stiffness(any_model, c_class):
    c_load, *_ = any_model.output("tire_load")
    c_defl, *_ = any_model.output("tire_defl")
    np.testing.assert_allclose(c_defl * c_class.tire_stiffness, c_load, rtol=1e-14)


def test_series_top_mount_preserves_static_and_high_frequency_limits(c_class):
    z = top_mount_dynamic_stiffness(c_class, np.array([0.0, 1.2, 13.0, 1e6]))
    assert z["series"][0].real == pytest.approx(c_class.suspension_stiffness, rel=1e-5)  # identity rounded to 2.5e-6
    assert z["equivalent_damping"][-1] == pytest.approx(c_class.suspension_damping, rel=1e-4)
    # ...but not the damping at the body mode: there the stiff bushing barely moves and the
    # strut's own damping c_sr = 2000 > c_s = 1500 dominates (1897 N s/m at 1.2 Hz).
    assert 1.2 * c_class.suspension_damping < z["equivalent_damping"][1] < c_class.strut_damping


def test_export_to_scipy_and_control(any_model):
    sys_scipy = any_model.to_scipy()
    assert sys_scipy.B.shape == (any_model.n_states, 2)
    ctl = any_model.to_control()
    assert list(ctl.input_labels) == ["force", "road_vel"]
    assert list(ctl.state_labels) == list(any_model.state_names)
    w = 2 * np.pi * 12.0
    np.testing.assert_allclose(
        ctl(1j * w)[0, 1], frequency_response(any_model, [12.0], "body_acc").response["body_acc"][0], rtol=1e-10
    )
