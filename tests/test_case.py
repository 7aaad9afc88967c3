"""quartercar.Case: round trips, dotted keys, the analyses it answers, and their agreement with the library."""

import pickle

import numpy as np
import pytest

from quartercar import Case, InputError, build_model, closed_loop
from quartercar.analysis import analytic_band_statistics, modal_analysis
from quartercar.control import design_lqr
from quartercar.model.actuators import with_first_order_lag
from quartercar.model.parameter_files import get_parameter_set
from quartercar.road.roughness import RoadRoughness
from quartercar.specs.controllers import LqrSpec, MpcSpec, SemiActiveSpec
from quartercar.specs.run import ActuatorSpec, RoadSpec, RunSpec

CASES = {
    "passive": {"model": {"name": "lfm"}},
    "lqr": {
        "model": {
            "name": "hfm-rb",
            "parameters": {"base": "c-class", "bushing_stiffness": 5e5, "strut_stiffness": 1 / (1 / 2e4 - 1 / 5e5)},
        },
        "actuator": {"kind": "first-order", "force_limit_n": 900.0},
        "controller": {"kind": "lqr", "weights": [10, 100, 40, 16], "design": "discrete"},
        "loop": {"control_rate_hz": 500, "delay_s": 2e-3},
        "road": {"gd_n0": 1e-4, "speed_mps": 15.0, "n_min": 0.0},
        "run": {"duration_s": 5.0, "transient_s": 1.0, "seed": 7, "outputs": ["body_acc", "force"]},
    },
    "mpc": {"controller": {"kind": "mpc", "horizon": 5, "force_limit_n": 200.0}, "actuator": {"kind": "first-order"}},
    "hybrid": {"model": {"name": "HFM-RT"}, "controller": {"kind": "hybrid", "alpha": 0.3, "levels": 4}},
    "event": {"road": {"method": "event", "event": "sine", "frequency_hz": 3.0}},
}


@pytest.mark.parametrize("name", CASES)
def test_dict_and_toml_round_trips_give_an_equal_case(name, tmp_path):
    case = Case.from_dict(CASES[name])
    assert Case.from_dict(case.to_dict()) == case
    path = case.to_toml(tmp_path / "case.toml")
    again = Case.from_toml(path)
    assert again == case
    assert Case.from_toml(again.to_toml(tmp_path / "again.toml")) == case
    with pytest.raises(InputError, match="exists"):
        case.to_toml(path)


def test_to_dict_writes_the_parameter_values_with_their_provenance():
    data = Case.from_dict(CASES["lqr"]).to_dict()
    parameters = data["model"]["parameters"]
    assert parameters["parameters"]["bushing_stiffness"] == 5e5
    assert parameters["parameters"]["sprung_mass"] == 300.0  # from the base set, written out
    assert parameters["provenance"]["source"].startswith("Z. Zhu") and "modified" in parameters["provenance"]["source"]
    other = Case.from_dict({**data, "model": {"name": "hfm-rb", "parameters": {**parameters, "provenance": {}}}})
    assert other.parameters.values() == Case.from_dict(data).parameters.values()
    assert other != Case.from_dict(data)  # equality compares the provenance too


def test_a_parameter_file_is_relative_to_the_case_file(tmp_path):
    folder = tmp_path / "vehicle"
    folder.mkdir()
    (folder / "car.toml").write_text('base = "c-class"\n[parameters]\nsprung_mass = 350.0\n')
    (folder / "case.toml").write_text('[model]\nparameters = "car.toml"\n')
    case = Case.from_toml(folder / "case.toml")
    assert case.parameters.sprung_mass == 350.0 and case.parameters.name == "car"


def test_with_value_sets_dotted_keys():
    case = Case.from_dict(CASES["lqr"])
    assert case.with_value("loop.control_rate_hz", 1000).loop.control_rate_hz == 1000
    assert case.with_value("road.gd_n0", 2e-4).roughness.gd_n0 == 2e-4
    assert case.with_value("model.parameters.sprung_mass", 320.0).parameters.sprung_mass == 320.0
    assert "sprung_mass=320.0" in case.with_value("model.parameters.sprung_mass", 320.0).parameters.provenance.notes
    assert case.with_value("model.parameters", "test-vehicle-front").parameters.name == "test-vehicle-front"
    assert case.with_value("model.name", "lfm").model == "lfm"
    mpc = case.with_value("controller.kind", "mpc")
    assert isinstance(mpc.controller, MpcSpec) and mpc.controller.weights == (10.0, 100.0, 40.0, 16.0)
    assert mpc.with_value("controller.kind", "lqr").controller == LqrSpec(weights=(10.0, 100.0, 40.0, 16.0))
    assert case.with_value("controller.weights", [1, 2, 3, 4]).controller.weights == (1.0, 2.0, 3.0, 4.0)


@pytest.mark.parametrize(
    "key, value, message",
    [
        ("lop.control_rate_hz", 1, r"unknown table 'lop'.*did you mean 'loop'"),
        ("loop.control_rate", 1, r"unknown key in \[loop\] 'control_rate'.*did you mean 'control_rate_hz'"),
        ("controller.horizon", 3, r"did you mean 'controller.design'|unknown key"),
        ("model.parameters.sprung_mas", 3.0, "did you mean 'sprung_mass'"),
        ("loop.control_rate_hz", 30000, "above the plant rate"),
        ("road.class", "D", "both class and gd_n0"),
        ("model.colour", "red", "unknown key"),
    ],
)
def test_with_value_errors_name_the_nearest_key(key, value, message):
    with pytest.raises(InputError, match=message):
        Case.from_dict(CASES["lqr"]).with_value(key, value)


def test_model_names_are_case_insensitive_and_unknown_ones_suggest():
    assert Case("HFM-RB").model == "hfm-rb" and build_model("Hfm-Rt").name == "hfm-rt"
    with pytest.raises(InputError, match="did you mean 'hfm-rb'"):
        Case("hfm-rbb")


def test_analyses_equal_the_library_computed_directly():
    """The oracle is the library's own chain, assembled by hand: model -> actuator -> LQR -> closed loop."""
    case = Case(
        "hfm-rb",
        controller=LqrSpec(),
        actuator=ActuatorSpec("first-order"),
        road=RoadSpec(road_class="D", speed_mps=25),
    )
    model = build_model("hfm-rb")
    loop = closed_loop(with_first_order_lag(model), design_lqr(model).feedback)
    direct = analytic_band_statistics(loop, RoadRoughness.from_class("D", 25.0))
    ours = case.bands("continuous")
    assert ours.bands == direct.bands and ours.force_rms == direct.force_rms
    assert case.bands("analytic").bands == direct.bands  # the earlier name
    modes = case.modal()
    assert [m.damped_frequency_hz for m in modes.modes] == [m.damped_frequency_hz for m in modal_analysis(loop).modes]
    f = np.array([1.0, 12.0, 95.0])
    n, row = loop.A.shape[0], loop.output_names.index("body_acc")
    x = np.linalg.solve(2j * np.pi * f[:, None, None] * np.eye(n) - loop.A, np.broadcast_to(loop.B[:, None], (3, n, 1)))
    expected = x[..., 0] @ loop.C[row] + loop.D[row]  # H(s) = C (sI - A)^-1 B + D
    np.testing.assert_allclose(case.frequency_response("body_acc", f).response["body_acc"], expected, rtol=1e-12)


def test_time_bands_agree_with_analytic_for_the_passive_loop():
    """Welch band RMS of a 60 s record against the exact integral: within the estimator's spread (~5 %)."""
    case = Case("lfm", run=RunSpec(duration_s=60.0, seed=3))
    analytic, timed = case.bands("analytic"), case.bands("time")
    assert timed.value("0-20", "body_acc") == pytest.approx(analytic.value("0-20", "body_acc"), rel=0.06)


@pytest.mark.parametrize(
    "controller",
    [MpcSpec(), SemiActiveSpec()],
)
def test_cases_without_an_lti_form_refuse_the_analytic_methods(controller):
    case = Case("hfm-rb", controller=controller)
    for method in (case.modal, case.frequency_response, lambda: case.bands("continuous")):
        with pytest.raises(InputError, match="not a linear time-invariant loop"):
            method()
    with pytest.raises(InputError, match=r"is not a linear loop.*use the time domain \(--method time"):
        case.bands("sampled")
    assert case.method() == "time"


def test_an_event_road_has_no_analytic_statistics():
    with pytest.raises(InputError, match="random road"):
        Case.from_dict(CASES["event"]).bands("continuous")


def test_a_case_pickles_without_its_cache_and_simulates_the_same():
    case = Case.from_dict(CASES["lqr"])
    first = case.simulate()
    clone = pickle.loads(pickle.dumps(case))
    assert clone == case and clone._cache == {}
    np.testing.assert_array_equal(clone.simulate().signals["force"], first.signals["force"])


@pytest.mark.parametrize("kind", ["skyhook", "passive"])
def test_an_actuator_on_a_kind_without_one_is_not_applied_and_said(kind):
    """As the command line's columns do (issue 32): the case runs without it, its results' notes say so."""
    case = Case.from_dict({"controller": {"kind": kind}, "actuator": {"kind": "first-order"}, "run": {"duration_s": 3}})
    assert case.actuator.kind == "ideal" and not case.label.endswith("-AD1")
    (note,) = case.notes
    assert note == f'[actuator] kind = "first-order" not applied: {kind} drives no force actuator'
    assert case.with_value("loop.control_rate_hz", 500).notes == case.notes  # kept by a copy
    assert case.bands().settings["notes"] == [note]
    lqr = Case.from_dict({"controller": {"kind": "lqr"}, "actuator": {"kind": "first-order"}})
    assert lqr.notes == () and lqr.label.endswith("-AD1")


def test_public_functions_taking_a_system_accept_a_model_or_name_what_they_expect():
    road = RoadRoughness.from_class("C", 20.0)
    model = build_model("lfm")
    assert analytic_band_statistics(model, road).bands == analytic_band_statistics(model.open_loop(), road).bands
    with pytest.raises(TypeError, match="must be a LinearSystem .* or a Model .*for a Case pass case.system"):
        analytic_band_statistics(Case("lfm"), road)
    with pytest.raises(TypeError, match="closed_loop needs a Model"):
        closed_loop(model.open_loop(), None)


def test_built_in_parameter_sets_are_package_data_read_by_the_user_loader(tmp_path):
    from importlib.resources import files

    from quartercar.model.parameter_files import load_parameters

    for name in ("c-class", "test-vehicle-front"):
        path = tmp_path / f"{name}.toml"
        path.write_text((files("quartercar") / "data" / "parameters" / f"{name}.toml").read_text())
        assert load_parameters(path) == get_parameter_set(name)


def test_modes_outside_the_road_vehicle_ranges_warn_where_the_model_is_built():
    from quartercar import ParameterWarning

    with pytest.warns(ParameterWarning) as caught:  # the parameter checks: 35 N/m, and the strut identity
        soft = get_parameter_set("c-class").replace(suspension_stiffness=35.0)
    assert any("suspension_stiffness = 35 N/m is outside" in str(w.message) for w in caught)
    case = Case("lfm", soft)  # c_s = 1500 N s/m on 35 N/m: the body poles are real (0.0014 Hz)
    with pytest.warns(ParameterWarning, match=r"no oscillatory body mode \(its poles are real\)"):
        case.build_model()
    stiff = Case("lfm", {"base": "c-class", "tire_stiffness": 5e4, "unsprung_mass": 200.0})
    with pytest.warns(ParameterWarning, match=r"the wheel mode at 2.\d* Hz is outside .*\(5-25 Hz\)"):
        stiff.bands()


def test_a_speed_in_kmh_warns():
    from quartercar import ParameterWarning

    with pytest.warns(
        ParameterWarning, match=r"speed_mps = 90 is taken in m/s: 90 m/s = 324 km/h.*'90km/h' \(= 25 m/s\)"
    ):
        RoadSpec(speed_mps=90.0)
    with pytest.warns(ParameterWarning, match="50 m/s = 180 km/h"):
        RoadSpec(speed_mps=50.0)
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        RoadSpec.from_table({"speed_mps": "50 m/s"})  # written with its unit: taken as meant
        RoadSpec(speed_mps=40.0)


def test_names_are_case_insensitive_and_suggestions_ignore_case():
    from quartercar.control import get_kind

    assert get_kind("LQR").name == "lqr" and get_parameter_set("C-Class").name == "c-class"
    with pytest.raises(InputError, match="did you mean 'skyhook'"):
        get_kind("SKYHOK")


def test_case_psd_is_the_response_times_the_road_velocity_psd():
    """Passive HFM-RB: Case.psd = |H(j 2 pi f)|^2 x the road-velocity PSD, G_w w^2 / (w^2 + w_0^2) (the road's
    first-order high-pass at w_0 = 2 pi n_min v), to 1e-9."""
    import numpy as np

    case = Case("hfm-rb")
    f = np.linspace(0.5, 500.0, 997)
    h = case.frequency_response("body_acc", f).response["body_acc"]
    road = case.roughness
    w, w0 = 2 * np.pi * f, road.cutoff_rad_s
    expected = np.abs(h) ** 2 * road.velocity_psd * w**2 / (w**2 + w0**2)
    np.testing.assert_allclose(case.psd("body_acc", f), expected, rtol=1e-9)
    from quartercar.analysis.frequency import log_frequency_grid

    assert case.psd("tire_load").shape == log_frequency_grid().shape
    with pytest.raises(InputError, match="one output name"):
        case.psd(["body_acc", "tire_load"], f)
    with pytest.raises(InputError, match="needs a random road"):
        Case("lfm", road=RoadSpec(method="event")).psd("body_acc", f)
