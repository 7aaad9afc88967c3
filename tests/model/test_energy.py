"""The energy balance of the passive model from the simulated signals: the work the road does equals the
energy the dampers dissipate plus the change of the stored energy, to a residual that falls with the plant
step as the trapezoidal rule's order says (h^2)."""

from quartercar.control import PassiveController
from quartercar.engine.loop import simulate_loop
from quartercar.model.models import network_for
from quartercar.model.network import ROAD
from quartercar.model.parameter_files import get_parameter_set
from quartercar.road.record import RoadInput
from quartercar.road.roughness import RoadRoughness
from quartercar.road.synthesis import white_velocity_road
from quartercar.specs.run import LoopSettings


def _residual(net, model, outputs, w, h) -> float:
    """(road work - dissipated - change of stored energy) / dissipated, over the record."""
    S = simulate_loop(model, PassiveController(), RoadInput(w, h, {}), LoopSettings(1000.0, 0.0, h), outputs).signals

    def trapezoid(y):
        return h * (y[:-1] + y[1:]) / 2

    heavy = [n for n in net.nodes if n.mass > 0]
    stored = sum(0.5 * n.mass * S[f"v_{n.name}"] ** 2 for n in heavy)
    stored = stored + sum(0.5 * k.stiffness * S[f"d_{k.name}"] ** 2 for k in net.links)
    dissipated = sum(trapezoid(k.damping * S[f"r_{k.name}"] ** 2).sum() for k in net.links)
    # the road's end of a road link moves with w (held over each step): it does -F w of work on the link
    work = sum(-(trapezoid(S[f"f_{k.name}"]) * w[:-1]).sum() for k in net.links if k.lower == ROAD)
    return (work - dissipated - (stored[-1] - stored[0])) / dissipated


def test_the_passive_energy_balance_closes_at_second_order():
    net = network_for("hfm-rb", get_parameter_set("c-class"))
    rows = {f"v_{n.name}": net.velocity(n.name) for n in net.nodes if n.mass > 0}
    for k in net.links:
        rows[f"d_{k.name}"] = net.deflection(k.upper, k.lower)
        rows[f"r_{k.name}"] = net.velocity(k.upper) - net.velocity(k.lower)
        rows[f"f_{k.name}"] = net.link_force(k.name)
    model = net.model(rows, "energy")
    fine = white_velocity_road(RoadRoughness.from_class("C", 20.0), 40_000, 5e-5, seed=3).velocity
    coarse = fine.reshape(-1, 2).mean(axis=1)  # the same road displacement at every coarse step boundary
    r_coarse = _residual(net, model, list(rows), coarse, 1e-4)
    r_fine = _residual(net, model, list(rows), fine, 5e-5)
    assert abs(r_coarse) < 1e-4  # measured 3.3e-5
    assert 3.0 < r_coarse / r_fine < 5.0  # halving h quarters it (measured 4.0)
