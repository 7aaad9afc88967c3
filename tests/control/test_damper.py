"""Semi-active dampers as built: the nonlinear loop against the switched loop and the passive model, the
valve lag's limit, end stops, dissipativity measured from the simulated signals, stability beyond the
bushing's damping, and clean errors for bad tables and settings."""

import numpy as np
import pytest

from quartercar import Case, InputError
from quartercar.control.damper import DamperTables, EndStops, load_damper_tables
from quartercar.control.hooks import damper_setup
from quartercar.engine.damper import DamperSetup, simulate_damper_loop
from quartercar.road.record import RoadInput
from quartercar.specs.controllers import SemiActiveSpec
from quartercar.specs.run import RunSpec

V = np.array([-1.0, -0.3, -0.05, 0.0, 0.05, 0.3, 1.0])


def asymmetric(c: float) -> list[float]:
    """Rebound c v, compression 0.4 c v, both blowing off to a third of the slope above 0.3 m/s."""

    def f(v):
        side = 1.0 if v >= 0 else 0.4
        a = abs(v)
        return np.sign(v) * side * (c * a if a <= 0.3 else c * 0.3 + c / 3 * (a - 0.3))

    return [f(v) for v in V]


def run(spec: SemiActiveSpec, setup=None, duration=6.0, outputs=None):
    case = Case("hfm-rb", controller=spec, run=RunSpec(duration, 1.0, 5, outputs=outputs))
    plants, controller = case.prepare()
    setup = setup or damper_setup(case.controller, case, controller.coefficients)
    road, outputs = case.road_input(), list(case.outputs)
    return simulate_damper_loop(plants, controller.coefficients, controller.law, setup, road, case.loop, outputs, 1.0)


def relative(a, b):
    return np.abs(a - b).max() / np.abs(b).max()


@pytest.mark.parametrize("kind", ["skyhook", "groundhook", "hybrid"])
def test_linear_tables_at_the_levels_are_the_switched_loop(kind):
    """Valve at once, stepped command, linear tables: the residual force is 0 and the maps are exact."""
    spec = SemiActiveSpec(kind=kind, valve_time_constant_s=0.0)
    switched = Case("hfm-rb", controller=spec, run=RunSpec(6.0, 1.0, 5)).simulate()
    ours = run(spec, DamperSetup(DamperTables.linear(np.linspace(300.0, 4000.0, 16))))
    for name, signal in switched.signals.items():
        assert relative(ours.signals[name], signal) < 1e-10, name  # 60k steps of rounding, two paths
    np.testing.assert_array_equal(ours.commands, switched.commands)


def test_a_short_valve_lag_tends_to_the_switched_loop():
    switched = Case("hfm-rb", controller=SemiActiveSpec(valve_time_constant_s=0.0), run=RunSpec(6.0, 1.0, 5)).simulate()
    gaps = [
        relative(
            run(SemiActiveSpec(valve_time_constant_s=tau)).signals["damper_force"], switched.signals["damper_force"]
        )
        for tau in (1e-4, 1e-5, 1e-6)
    ]
    assert gaps[0] > gaps[1] > gaps[2] and gaps[2] < 1e-2  # measured 0.32, 0.18, 0.006


def test_equal_range_is_the_passive_model():
    """c_min = c_max = the strut's own damping: the passive HFM-RB, whatever the law and the valve do."""
    spec = SemiActiveSpec(c_min=2000.0, c_max=2000.0, levels=1, valve_time_constant_s=0.01, command="continuous")
    passive = Case("hfm-rb", run=RunSpec(6.0, 1.0, 5, outputs=("body_acc", "susp_defl", "tire_load"))).simulate()
    ours = run(spec)
    for name in ("body_acc", "susp_defl", "tire_load"):
        assert relative(ours.signals[name], passive.signals[name]) < 1e-10, name  # 60k steps, two paths


def test_stops_beyond_every_stroke_change_nothing():
    free = run(SemiActiveSpec())
    far = run(SemiActiveSpec(bump_clearance_m=1.0, rebound_clearance_m=1.0))
    for name, signal in free.signals.items():
        np.testing.assert_array_equal(far.signals[name], signal)
    near = run(SemiActiveSpec(bump_clearance_m=0.01, rebound_clearance_m=0.01), outputs=None)
    assert not np.allclose(near.signals["susp_defl"], free.signals["susp_defl"])


@pytest.mark.parametrize("kind", ["skyhook", "groundhook", "hybrid"])
@pytest.mark.parametrize("command", ["stepped", "continuous", "on-off"])
def test_the_damper_dissipates_measured_from_the_simulated_signals(kind, command):
    """F the force the engine applied, v the plant's damper velocity output (the simulated states with the
    applied force in it): F v >= 0 at every step and over every control period, and F = F(v; s) of the table
    at the valve state the loop recorded (the massless node's equation solved exactly)."""
    coefficients = np.linspace(300.0, 4000.0, 16)
    tables = DamperTables(V, np.array([asymmetric(c) for c in coefficients]), "test")
    setup = DamperSetup(tables, 0.01, command, EndStops(0.02, 0.03, 2e5, 2e5))
    spec = SemiActiveSpec(kind=kind, command=command)
    outputs = ("damper_force", "damper_vel", "valve_state", "stop_force")
    result = run(spec, setup, outputs=outputs)
    F, v, s = result.signals["damper_force"], result.signals["damper_vel"], result.signals["valve_state"]
    power = F * v
    assert power.min() >= -1e-9 * np.abs(power).max()
    assert np.all(power.reshape(-1, 10).sum(axis=1) >= 0)
    expected = np.array([tables.force(vi, si) for vi, si in zip(v[::97], s[::97])]).ravel()
    np.testing.assert_allclose(F[::97], expected, rtol=1e-9, atol=1e-9 * np.abs(F).max())
    assert np.abs(result.signals["stop_force"]).max() > 0  # the stops did engage


def test_stable_beyond_the_bushing_damping():
    """HFM-RB's damper sits on the massless top-mount node: with c_max = 3 c_sb the loop stays bounded."""
    spec = SemiActiveSpec(c_min=300.0, c_max=18_000.0, command="continuous")
    result = run(spec, duration=4.0)
    assert np.all(np.isfinite(result.signals["body_acc"])) and np.abs(result.signals["body_acc"]).max() < 100.0


def test_bad_tables_and_settings_are_clean_errors(tmp_path):
    for force, match in (
        ([[-50.0, -10.0, -20.0, 0.0, 5.0, 20.0, 40.0]], "level 0 is not monotonic: F falls from -10 N"),
        ([[-50.0, -10.0, -1.0, 1.0, 2.0, 20.0, 40.0]], "F\\(0\\) = 1"),
        ([[-50.0, -10.0, -1.0, 0.0, np.nan, 20.0, 40.0]], "non-finite value \\(level 0, velocity row 4\\)"),
    ):
        with pytest.raises(InputError, match=match):
            DamperTables(V, np.array(force), "t.csv")
    with pytest.raises(InputError, match="must contain 0 m/s"):
        DamperTables(np.array([-1.0, 1.0]), np.array([[-1.0, 1.0]]), "t.csv")
    for key, value, match in (
        ("valve_time_constant_s", -0.01, "valve_time_constant_s must be >= 0"),
        ("bump_clearance_m", -0.01, "bump_clearance_m must be >= 0"),
        ("command", "half", "allowed: continuous, on-off, stepped"),
        ("c_min", 5000.0, "c_max = 4000 must be >= c_min = 5000"),
    ):
        with pytest.raises(InputError, match=match):
            SemiActiveSpec(**{key: value})
    path = tmp_path / "map.csv"
    path.write_text("velocity_m_s,soft,hard\n-1,-100,-300\n0,0,0\n1,oops,400\n")
    with pytest.raises(InputError, match="map.csv', line 4: not a number"):
        load_damper_tables(path)
    path.write_text("speed,soft\n-1,-100\n0,0\n1,100\n")
    with pytest.raises(InputError, match="first column must be 'velocity_m_s'"):
        load_damper_tables(path)
    path.write_text("velocity_m_s,soft\n-1,-100\n0,0\n1,100\n")
    with pytest.raises(InputError, match="has 1 force columns but the damper has 16 levels"):
        Case("hfm-rb", controller=SemiActiveSpec(force_table=str(path)), run=RunSpec(2.0, 1.0)).simulate()


def test_a_table_file_drives_the_loop(tmp_path):
    coefficients = np.linspace(300.0, 4000.0, 4)
    rows = ["velocity_m_s," + ",".join(f"level{i}" for i in range(4))]
    rows += [f"{v}," + ",".join(f"{asymmetric(c)[j]:.10g}" for c in coefficients) for j, v in enumerate(V)]
    (tmp_path / "map.csv").write_text("\n".join(rows) + "\n")
    spec = SemiActiveSpec(levels=4, force_table="map.csv")
    case = Case("hfm-rb", controller=spec, run=RunSpec(3.0, 1.0), base_dir=tmp_path)
    result = case.simulate()
    assert result.metrics().bands["0-20"]["body_acc"] > 0


def test_a_passive_damper_as_built():
    """kind = "passive" with a table and stops: a linear table is the passive model to 1e-12; the stops engage
    and the loop is no longer linear time-invariant (no analytic statistics)."""
    outputs = ["body_acc", "susp_defl", "tire_load", "damper_force", "stop_force"]

    def case(**controller):
        run = {"duration_s": 6.0, "transient_s": 1.0, "seed": 5, "outputs": outputs}
        return Case.from_dict(
            {"model": {"name": "hfm-rb"}, "controller": {"kind": "passive", **controller}, "run": run}
        )

    plain = Case("hfm-rb", run=RunSpec(6.0, 1.0, 5, outputs=("body_acc", "susp_defl", "tire_load"))).simulate()
    linear = case(force_table={"velocity_m_s": [-1.0, 0.0, 1.0], "force_n": [[-2000.0, 0.0, 2000.0]]}).simulate()
    for name in ("body_acc", "susp_defl", "tire_load"):
        assert relative(linear.signals[name], plain.signals[name]) < 1e-10, name  # 60k steps, two paths
    stopped = case(bump_clearance_m=0.01, rebound_clearance_m=0.01)
    assert not stopped.is_lti and np.abs(stopped.simulate().signals["stop_force"]).max() > 0
    with pytest.raises(InputError, match="not a linear time-invariant loop"):
        stopped.bands("analytic")
    with pytest.raises(InputError, match="keys velocity_m_s and force_n"):
        case(force_table={"velocity": [0.0, 1.0]})
    with pytest.raises(InputError, match="force_table has 2 force rows; the damper has 1 levels"):
        case(force_table={"velocity_m_s": [-1.0, 0.0, 1.0], "force_n": [[-1.0, 0.0, 1.0], [-2.0, 0.0, 2.0]]}).simulate()


@pytest.mark.parametrize("model", ["lfm", "hfm-rt", "hfm-rb-dual-path"])
def test_end_stops_on_every_model(model):
    outputs = ("body_acc", "damper_force", "damper_vel", "stop_force")
    spec = SemiActiveSpec(bump_clearance_m=0.02, rebound_clearance_m=0.02, command="continuous")
    result = Case(model, controller=spec, run=RunSpec(6.0, 1.0, 5, outputs=outputs)).simulate()
    assert np.abs(result.signals["stop_force"]).max() > 0
    power = result.signals["damper_force"] * result.signals["damper_vel"]
    assert power.min() >= -1e-9 * np.abs(power).max()


def test_the_example_damper_as_built_runs():
    from pathlib import Path

    path = Path(__file__).parents[2] / "examples" / "hfm_rb_skyhook_as_built.toml"
    case = Case.from_toml(path).with_value("run.duration_s", 3.0).with_value("run.transient_s", 1.0)
    assert damper_setup(case.controller, case, np.linspace(300.0, 4000.0, 16)).tables.levels == 16
    assert case.simulate().metrics().bands["50-500"]["body_acc"] > 0


def test_node_velocity_solves_the_massless_node_equation():
    tables = DamperTables(V, np.array([asymmetric(c) for c in (500.0, 3000.0)]), "test")
    for a in (-2.0, -0.2, 0.0, 0.03, 0.4, 2.5):  # inside the grid and on both extensions
        for s in (0.0, 0.3, 1.0):
            v = tables.node_velocity(a, 1.25e-4, 1500.0, s)
            assert v * (1 - 1.25e-4 * 1500.0) + 1.25e-4 * float(tables.force(v, s)) == pytest.approx(a, abs=1e-12)


def test_the_damper_loop_converges_to_an_ode_solver():
    """A passive damper as built (asymmetric blow-off table, stops that engage; no law, so no decisions that
    could part the trajectories) against solve_ivp (DOP853, rtol 1e-9) on the same continuous dynamics, the
    node's equation solved at every right-hand side: the error of the held residual force is first order in
    the plant step (halving the step halves it) and small."""
    import scipy.integrate

    from quartercar.road.roughness import RoadRoughness
    from quartercar.road.synthesis import white_velocity_road
    from quartercar.specs.run import LoopSettings

    tables = DamperTables(V, np.array([asymmetric(2000.0)]), "test")
    stops = EndStops(0.004, 0.004, 2e5, 2e5)
    fine = white_velocity_road(RoadRoughness.from_class("D", 20.0), 4000, 5e-5, seed=2).velocity
    case = Case("hfm-rb")
    plant = case.plant()
    c_v, d_v, _ = plant.output("damper_vel")
    c_a, d_a, _ = plant.output("body_acc")
    defl = plant.output("susp_defl")[0]

    def force_input(x):
        stop = float(stops.force(defl @ x))
        v = tables.node_velocity(c_v @ x + d_v * stop, d_v, 2000.0)
        return 2000.0 * v - float(tables.force(v)) + stop

    def ode(w, h):
        x, out = np.zeros(plant.n_states), np.empty(w.size)
        for j in range(w.size):
            u = force_input(x)
            out[j] = c_a @ x + d_a * u

            def rhs(t, z, j=j):
                return plant.A @ z + plant.B_u * force_input(z) + plant.B_w * w[j]

            x = scipy.integrate.solve_ivp(rhs, (0.0, h), x, method="DOP853", rtol=1e-9, atol=1e-12).y[:, -1]
        return out

    errors, engaged = [], 0.0
    for h, w in ((1e-4, fine.reshape(-1, 2).mean(axis=1)), (5e-5, fine)):
        loop = LoopSettings(1000.0, 0.0, h)
        setup = DamperSetup(tables, 0.0, "stepped", stops)
        result = simulate_damper_loop(
            [plant], [2000.0], None, setup, RoadInput(w, h, {}), loop, ["body_acc", "stop_force"]
        )
        engaged = max(engaged, np.abs(result.signals["stop_force"]).max())
        reference = ode(w, h)
        errors.append(relative(result.signals["body_acc"][:: 2 if h < 1e-4 else 1], reference[:: 2 if h < 1e-4 else 1]))
    assert engaged > 0 and errors[0] < 5e-3  # measured 1.9e-3 and 9.4e-4 of the peak
    assert 1.7 < errors[0] / errors[1] < 2.3  # first order in the plant step (measured 2.01)


def test_errors_of_a_case_file_name_the_file_and_the_key_once(tmp_path):
    path = tmp_path / "case.toml"
    path.write_text('[model]\nname = "hfm-rb"\n[controller]\nkind = "skyhook"\nforce_table = "missing.csv"\n')
    with pytest.raises(InputError, match=r"case.toml: \[controller\] force_table: damper table .*missing.csv' does"):
        Case.from_toml(path).with_value("run.duration_s", 3.0).simulate()
    path.write_text('[model]\nname = "hfm-rb"\n[controller]\nkind = "skyhook"\ncommand = "smooth"\n')
    with pytest.raises(InputError) as error:
        Case.from_toml(path)
    assert str(error.value).count("[controller]") == 1 and "allowed: continuous, on-off, stepped" in str(error.value)
