"""The network assembler against closed forms: 1-DOF and 2-DOF oscillators, statics, errors."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from quartercar import InputError, ParameterWarning, build_model
from quartercar.model.models import network_for
from quartercar.model.network import ROAD, Actuator, Network, Node, damper, kelvin_voigt, spring


@settings(max_examples=40, deadline=None)
@given(m=st.floats(1.0, 1e3), k=st.floats(1e2, 1e7), zeta=st.floats(0.01, 0.9))
def test_one_dof_poles_are_closed_form(m, k, zeta):
    c = 2 * zeta * np.sqrt(k * m)
    net = Network([Node("body", m)], [kelvin_voigt("mount", "body", ROAD, k, c)])
    wn = np.sqrt(k / m)
    poles = np.linalg.eigvals(net.A)
    expected = -zeta * wn + 1j * wn * np.sqrt(1 - zeta**2)
    assert np.max(poles.imag) == pytest.approx(expected.imag, rel=1e-9)
    assert poles.real == pytest.approx([expected.real] * 2, rel=1e-9)


def test_two_dof_undamped_frequencies(c_class):
    """Undamped LFM: omega^2 are the roots of m_s m_u w^4 - (k_s (m_s + m_u) + k_t m_s) w^2 + k_s k_t = 0."""
    with pytest.warns(ParameterWarning, match="strut_damping in series"):
        p = c_class.replace(suspension_damping=0.0)
    ms, mu, ks, kt = p.sprung_mass, p.unsprung_mass, p.suspension_stiffness, p.tire_stiffness
    roots = np.sort(np.roots([ms * mu, -(ks * (ms + mu) + kt * ms), ks * kt]).real)
    poles = np.linalg.eigvals(build_model("lfm", p).A)
    assert np.sort(poles.imag[poles.imag > 0]) == pytest.approx(np.sqrt(roots), rel=1e-10)
    assert np.abs(poles.real).max() < 1e-9 * np.abs(poles).max()


def _static_body_deflection(name, p, g):
    """Each spring carries the weight above it (closed form per topology)."""
    ms, mta, mu = p.sprung_mass, p.hub_mass, p.unsprung_mass
    if name == "lfm":
        return ms * g / p.suspension_stiffness + mu * g / p.tire_stiffness + ms * g / p.tire_stiffness
    tire = (ms + mta) * g / p.sidewall_stiffness + (ms + mu) * g / p.contact_stiffness
    if name == "hfm-rb":
        return ms * g / p.bushing_stiffness + ms * g / p.strut_stiffness + tire
    return ms * g / p.suspension_stiffness + tire  # hfm-rt, and dual path (the damper path carries no static load)


@pytest.mark.parametrize("name", ["lfm", "hfm-rt", "hfm-rb", "hfm-rb-dual-path"])
def test_static_deflection_under_gravity(name, c_class):
    g = 9.81
    p = c_class
    expected_body = -_static_body_deflection(name, p, g)
    net = network_for(name, p)
    static = net.static_displacement(g)
    assert static["body"] == pytest.approx(expected_body, rel=1e-12)
    # The series identities keep the LFM's sag to 2.5e-4: the ring's weight (6.9 kg) does not load
    # the sidewall, so the HFM sag differs from the LFM's by m_tb g / k_b = 3.75e-5 m.
    lfm_body = -_static_body_deflection("lfm", p, g)
    assert static["body"] == pytest.approx(lfm_body, rel=3e-4)
    # the same equilibrium from the assembled A: A x = -(gravity on the velocity rows)
    model = build_model(name, p)
    forcing = np.array([-g if s.endswith("_vel") else 0.0 for s in model.state_names])
    x = np.linalg.solve(model.A, -forcing)
    assert x[model.state_names.index("body_rel_disp")] == pytest.approx(static["body"], rel=1e-10)


def test_massless_node_gives_first_order_state():
    """A Maxwell element (spring k in series with damper c via a massless node) to a separate body:
    the decoupled massless node has the real pole -k / c."""
    k, c = 5e4, 250.0
    net = Network(
        [Node("body", 10.0), Node("node")],
        [spring("s", "body", ROAD, 1e3), spring("ks", "node", ROAD, k), damper("cd", "node", ROAD, c)],
    )
    assert net.state_names == ("body_rel_disp", "node_rel_disp", "body_vel")
    assert np.sort(np.linalg.eigvals(net.A).real)[0] == pytest.approx(-k / c)


def test_maxwell_impedance_through_massless_node():
    """Body on a spring-damper series (Maxwell) to the road: transmitted stiffness k c s / (k + c s)."""
    m, k, c = 50.0, 2e4, 400.0
    net = Network([Node("body", m), Node("node")], [spring("k", "body", "node", k), damper("c", "node", ROAD, c)])
    model = net.model({"body_vel": net.velocity("body")})
    for f in (0.5, 3.0, 40.0):
        s = 2j * np.pi * f
        z = k * c * s / (k + c * s)
        expected = (z / s) / (m * s + z / s)  # body velocity per road velocity
        got = model.C[0] @ np.linalg.solve(s * np.eye(3) - model.A, model.B_w)
        assert got == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize(
    "nodes, links, actuator, message",
    [
        ([Node("body", 1.0), Node("body", 2.0)], [spring("s", "body", ROAD, 1.0)], None, "unique"),
        ([Node("road", 1.0)], [], None, "reserved"),
        ([Node("body", 1.0)], [spring("s", "bdy", ROAD, 1.0)], None, "unknown node 'bdy'.*did you mean 'body'"),
        ([Node("body", 1.0)], [spring("s", "body", "body", 1.0)], None, "to itself"),
        ([Node("body", 1.0)], [spring("s", ROAD, "body", 1.0)], None, "road at the lower end"),
        ([Node("body", 1.0), Node("hub", 1.0)], [spring("s", "body", "hub", 1.0)], None, "not attached to the road"),
        ([Node("body", -1.0)], [spring("s", "body", ROAD, 1.0)], None, "mass in node 'body' must be >= 0"),
        ([Node("body", 1.0)], [spring("s", "body", ROAD, float("nan"))], None, "must be finite"),
        ([Node("body", 1.0)], [spring("s", "body", ROAD, 0.0)], None, "neither stiffness nor damping"),
        (
            [Node("body", 1.0), Node("n")],
            [spring("s", "body", "n", 1.0), spring("t", "n", ROAD, 1.0)],
            None,
            "massless node needs a damper.*'n'",
        ),
        ([Node("n")], [kelvin_voigt("s", "n", ROAD, 1.0, 1.0)], None, "at least one node with mass"),
        ([Node("body", 1.0)], [spring("s", "body", ROAD, 1.0)], Actuator("body", "hubb"), "unknown node 'hubb'"),
    ],
)
def test_invalid_networks_are_explained(nodes, links, actuator, message):
    with pytest.raises(InputError, match=message):
        Network(nodes, links, actuator)


def test_unknown_output_node_and_massless_acceleration():
    net = network_for("hfm-rb", build_model.__globals__["resolve_parameters"]("c-class"))
    with pytest.raises(InputError, match="did you mean 'ring'"):
        net.acceleration("rign")
    with pytest.raises(InputError, match="massless"):
        net.acceleration("top_mount")
