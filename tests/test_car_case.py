"""The whole car as a Case and on the command line (``Case(..., vehicle="car")``, ``--vehicle car``): the decoupled car
is four quarter cars in every band and method, its digital loop's exact spectra meet the corner's lifted loop and
the car in time, the wheelbase filter through ``Case.psd``, the Ammon coherence, round trips and the errors."""

import json
import math
import warnings

import numpy as np
import pytest

from batch_power import batch_power
from quartercar import Case, InputError, ParameterWarning
from quartercar.analysis.integrate import integrate
from quartercar.car_case import car_sampled
from quartercar.cli import main
from quartercar.errors import RoadModelWarning
from quartercar.model.car import CORNERS, load_car
from quartercar.road.tracks import AMMON, track_coherence
from quartercar.specs import ActuatorSpec, LqrSpec, MpcSpec
from quartercar.specs.controllers import StateFeedbackSpec
from quartercar.specs.noise import NoiseSpec
from quartercar.specs.run import LoopSettings, RoadSpec, RunSpec

CAR = load_car("c-class-car")
#: a = b, I_yy = m a b, no bars (c-class-car has the first two): front and rear are independent quarter cars.
DECOUPLED = CAR.replace(anti_roll_front=0.0, anti_roll_rear=0.0)
COHERENT = RoadSpec(coherence="coherent")
#: The corner's output for each of the car's corner outputs.
CORNER_OF = {"body_acc": "body_acc", "susp_defl": "susp_defl", "tire_load": "tire_load"}


@pytest.fixture(autouse=True)
def _quiet_road():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RoadModelWarning)  # the ISO range note of the 50-500 Hz band
        yield


def _pair(**specs):
    """The decoupled car and its quarter car (the corner set's own 300 kg = m / 4) under the same specs."""
    car = Case("hfm-rb", DECOUPLED, vehicle="car", road=COHERENT, **specs)
    return car, Case("hfm-rb", CAR.front, **specs)


@pytest.mark.parametrize(
    "specs",
    [
        {},
        {"controller": LqrSpec()},
        {"controller": LqrSpec(), "actuator": ActuatorSpec("first-order"), "loop": LoopSettings(1000.0, 0.0025)},
        {"controller": LqrSpec(design="discrete"), "loop": LoopSettings(500.0, 0.001)},
        {"controller": StateFeedbackSpec(gains={"body_vel": 2000.0, "hub_vel": -300.0, "body_rel_disp": 1000.0})},
    ],
    ids=["passive", "lqr", "lqr-first-order-delay", "dlqr-500Hz", "fixed-gains"],
)
def test_the_decoupled_car_is_four_quarter_cars_in_every_band(specs):
    """Each corner of the decoupled car on coherent tracks has the quarter car's band values, by the method each
    runs (passive: continuous; LQR and fixed gains: the exact sampled loop, the car's harmonic form against the
    corner's lifted loop), with the corners' summed LQR and the corner's fixed gains at every corner. Both exact,
    integrated to 1e-8: 1e-6."""
    car, quarter = _pair(**specs)
    assert car.method() == quarter.method()
    ours, theirs = car.bands(), quarter.bands()
    for band, values in theirs.bands.items():
        for name, value in values.items():
            for corner in CORNERS:
                assert ours.bands[band][f"{corner}_{CORNER_OF[name]}"] == pytest.approx(value, rel=1e-6), (band, name)
    if "controller" in specs:
        assert ours.force_rms == pytest.approx(math.sqrt(quarter.sampled().band_power(["force"], 0, 500)[0]), 1e-6)


def test_the_decoupled_car_in_the_continuous_method_too():
    """The LQR's continuous counterpart of the decoupled car is the quarter car's, band by band (1e-6)."""
    car, quarter = _pair(controller=LqrSpec(), actuator=ActuatorSpec("first-order"))
    ours, theirs = car.bands("continuous"), quarter.bands("continuous")
    for band, values in theirs.bands.items():
        for name, value in values.items():
            assert ours.bands[band][f"rr_{name}"] == pytest.approx(value, rel=1e-6)


def test_heave_is_the_quarter_car_through_the_wheelbase_filter():
    """``Case.psd("heave_acc")`` of the decoupled car is the quarter car's body PSD times ``cos^2(pi f L / v)``, in
    the continuous and the exact sampled method (1e-6 of the largest: the nulls are zeros)."""
    f = np.linspace(0.5, 60.0, 300)
    for specs in ({}, {"controller": LqrSpec()}):
        car, quarter = _pair(**specs)
        expected = quarter.psd("body_acc", f) * np.cos(math.pi * f * CAR.wheelbase / car.road.speed_mps) ** 2
        assert np.max(np.abs(car.psd("heave_acc", f) - expected)) < 1e-6 * expected.max()


def test_the_digital_car_in_time_meets_its_exact_sampled_bands():
    """The LQR at 500 Hz with a 1 ms delay and first-order actuators, 160 s at 1 kHz on isotropic tracks: the
    power of the seat (0-20 and 50-400 Hz) and of a force, from 16 batches of 10 s, within 3 standard errors of the
    exact sampled loop's (the same held road and loop: no other allowance)."""
    loop = LoopSettings(500.0, 0.001, plant_step_s=1e-3)
    case = Case("hfm-rb", "c-class-car", vehicle="car", controller=LqrSpec(), actuator=ActuatorSpec("first-order"))
    case = case.replace(loop=loop, run=case.run.replace(duration_s=160.0, seed=3))
    run = case.simulate()
    exact = car_sampled(case, ["seat_acc", "fl_force"])
    batch = 10_000
    for name, (f1, f2) in (("seat_acc", (0.0, 20.0)), ("seat_acc", (50.0, 400.0)), ("fl_force", (0.0, 400.0))):
        exact_power = integrate(lambda f, name=name: exact.psd([name], f).T, max(f1, 1e-9), f2, exact.lines_hz(f1, f2))[
            0
        ]
        mean, error = batch_power(run.signals[name][: 16 * batch], 1e-3, 16, f1, f2)
        assert abs(mean - exact_power) < 3 * error, (name, f1, mean, exact_power, error)


def test_the_ammon_coherence_is_its_formula_and_between_the_limits():
    """gamma^2 = [1 + (2 pi n B^a / Omega_p)^w]^-p (Loehe and Zehelein's parameters), 1 at long waves, falling; on
    the car its roll lies between the coherent and the independent tracks'."""
    n, b = 0.1, 1.5
    expected = (1 + (2 * math.pi * n * b ** AMMON["a"] / AMMON["omega_p"]) ** AMMON["w"]) ** -AMMON["p"]
    assert track_coherence("ammon", np.array([n]), b)[0] ** 2 == pytest.approx(expected, rel=1e-12)
    values = track_coherence("ammon", np.array([1e-6, 0.01, 0.1, 1.0, 10.0]), b)
    assert values[0] == pytest.approx(1.0, abs=1e-6) and np.all(np.diff(values) < 0)
    roll = {
        c: Case("lfm", vehicle="car", road=RoadSpec(coherence=c)).bands().value("0-20", "roll_acc")
        for c in ("coherent", "ammon", "independent")
    }
    assert roll["coherent"] < roll["ammon"] < roll["independent"]


def test_a_car_case_round_trips_and_its_file_names_a_coherence_file(tmp_path):
    """``Case.from_dict(case.to_dict())`` equals the car case; a case file's ``[vehicle]`` and a coherence CSV
    relative to it are read; the corner's ``to_dict`` has no ``vehicle`` table (its files unchanged)."""
    case = Case("hfm-fr", vehicle="car", controller=LqrSpec(), road=RoadSpec(coherence="independent"))
    assert Case.from_dict(case.to_dict()) == case
    assert "vehicle" not in Case().to_dict()
    (tmp_path / "gamma.csv").write_text("wavenumber_cycles_per_m,coherence\n0,1\n10,0\n")
    (tmp_path / "car.toml").write_text('[vehicle]\nkind = "car"\n[road]\ncoherence = "gamma.csv"\n')
    loaded = Case.from_toml(tmp_path / "car.toml")
    assert loaded.is_car and loaded.road.coherence == str(tmp_path / "gamma.csv")
    assert loaded.bands().settings["coherence"] == str(tmp_path / "gamma.csv")


def test_the_car_case_s_errors_say_what_to_do():
    with pytest.raises(InputError, match="did you mean 'car'"):
        Case(vehicle="cars")
    with pytest.raises(InputError, match=r"corner's parameter set.*\[front\] base"):
        Case(parameters="test-vehicle-front", vehicle="car")
    with pytest.raises(InputError, match="did you mean 'hub_vel'"):
        Case(vehicle="car", controller=StateFeedbackSpec(gains={"hub_vell": 1.0}))
    with pytest.raises(
        InputError, match="does not run on the car yet; the car runs passive, lqr, lqr-preview, lqg, state-feedback"
    ):
        Case(vehicle="car", controller=MpcSpec())
    with pytest.raises(InputError, match="did you mean 'isotropic'"):
        RoadSpec(coherence="isotropc")
    with pytest.raises(InputError, match="output of the car"):
        Case(vehicle="car").psd("seat_accel", [1.0])
    with pytest.raises(InputError, match="output of the car"):  # the exact sampled loop's too
        Case(vehicle="car", controller=LqrSpec()).psd("body_acc", [1.0])
    with pytest.raises(InputError, match="'c-class' is a corner's parameter set"):
        Case("lfm", "c-class", vehicle="car")
    with pytest.raises(InputError, match="the car has no lifted loop: that is a corner's"):
        Case(vehicle="car", controller=LqrSpec()).sampled()
    with pytest.raises(InputError, match="a corner has one road"):
        Case("lfm").frequency_response("body_acc", [1.0], wheel="rl")
    with pytest.warns(ParameterWarning, match="ignored for a corner"):
        Case("lfm", road=RoadSpec(coherence="ammon"))
    with pytest.raises(InputError, match=r"\[road\] coherence: coherence file 'none.csv' does not exist"):
        Case(vehicle="car", road=RoadSpec(coherence="none.csv"))
    with pytest.raises(InputError, match="wheel"):
        Case(vehicle="car").frequency_response("seat_acc", [1.0], wheel="front")


def test_bands_modal_and_bode_on_the_car(capsys, tmp_path):
    """``bands --vehicle car`` keeps today's JSON shapes (one controller: bands -> band -> metric; several:
    controllers -> kind -> bands), ``modal`` names heave, pitch, roll, hop and tramp, ``bode`` writes its figure."""
    assert main(["bands", "--model", "lfm", "--vehicle", "car", "--format", "json"]) == 0
    one = json.loads(capsys.readouterr().out)
    assert set(one["bands"]["0-20"]) >= {"seat_acc", "heave_acc", "pitch_acc", "roll_acc", "fl_tire_load"}
    assert set(one["bands"]["50-500"]) == {"seat_acc", *(f"{c}_body_acc" for c in CORNERS)}
    assert one["units"]["pitch_acc 0-20"] == "rad/s^2" and one["units"]["fl_tire_load 0-20"] == "N"
    assert main(["bands", "--model", "lfm", "--vehicle", "car", "--controller", "passive,lqr", "--format", "json"]) == 0
    two = json.loads(capsys.readouterr().out)
    assert (
        two["controllers"]["lqr"]["bands"]["0-20"]["seat_acc"]
        < two["controllers"]["passive"]["bands"]["0-20"]["seat_acc"]
    )
    assert main(["modal", "--model", "hfm-rb", "--vehicle", "car", "--format", "json"]) == 0
    labels = {m["label"] for m in json.loads(capsys.readouterr().out)["modes"]}
    assert {"heave", "pitch", "roll", "front hop", "rear tramp"} <= labels
    out = tmp_path / "bode.png"
    assert main(["bode", "--model", "lfm", "--vehicle", "car", "--out", str(out)]) == 0  # the seat by default
    assert out.is_file()
    f = np.array([1.0, 3.0])
    assert np.array_equal(
        Case("lfm", vehicle="car").psd(frequencies_hz=f), Case("lfm", vehicle="car").psd("seat_acc", f)
    )
    assert main(["bands", "--model", "lfm", "--vehicle", "car", "--parameters", "test-vehicle-front"]) == 2
    assert "a car needs a car" in capsys.readouterr().err


# -- surfaces and events ----------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def surfaces(tmp_path_factory):
    """Two OpenCRG surfaces 80 m long: one alike across (every track the same profile), one antisymmetric about
    its reference line (``z(u, -v) = -z(u, v)``: the left track the right one's negative)."""
    from pyopencrg import generate

    folder = tmp_path_factory.mktemp("car-crg")

    def profile(u):
        return 0.004 * np.sin(2 * np.pi * u / 1.7) + 0.002 * np.sin(2 * np.pi * u / 0.31)

    paths = {"alike": folder / "alike.crg", "antisymmetric": folder / "antisymmetric.crg"}
    generate.from_function(lambda u, v: profile(u) + 0 * v, 80.0, 3.0, 0.01, 0.05).save(str(paths["alike"]), "KDBI")
    generate.from_function(lambda u, v: profile(u) * v, 80.0, 3.0, 0.01, 0.05).save(str(paths["antisymmetric"]), "KDBI")
    return paths


def _on(path, **road):
    return RoadSpec(method="profile", profile=str(path), speed_mps=10.0, **road)


def test_on_a_surface_alike_across_each_corner_is_the_corner_on_its_track(surfaces):
    """The decoupled car on a surface whose tracks are one profile (point contact): its front-left corner is the
    corner's engine on that track, the rear-left the same a wheelbase later (2840 plant steps at 10 m/s), and roll
    is 0. Two codes (the corner's engine, the car's loop) on the same held road, exact steps: 1e-9 of the largest."""
    run = RunSpec(duration_s=6.0, transient_s=0.5)
    road = _on(surfaces["alike"], enveloping="none")
    car = Case("hfm-rb", DECOUPLED, vehicle="car", road=road, run=run).simulate().signals
    corner = Case("hfm-rb", CAR.front, road=road, run=run).simulate().signals["body_acc"]
    scale = np.max(np.abs(corner))
    assert np.max(np.abs(car["fl_body_acc"] - corner)) < 1e-9 * scale
    lag = round(CAR.wheelbase / 10.0 / 1e-4)
    assert np.max(np.abs(car["rl_body_acc"][lag:] - corner[:-lag])) < 1e-9 * scale
    assert np.max(np.abs(car["roll_acc"])) < 1e-9 * scale


def test_on_an_antisymmetric_surface_the_car_rolls_and_does_not_heave(surfaces):
    """Left track the right one's negative, equal front and rear tracks, point contact (the tandem cam is not linear
    in the surface): the body rolls and neither heaves nor pitches (1e-9 of the corners' acceleration: rounding),
    and the band table comes from the time domain."""
    car = CAR.replace(track_rear=CAR.track_front)
    road = _on(surfaces["antisymmetric"], enveloping="none")
    case = Case("lfm", car, vehicle="car", road=road, run=RunSpec(duration_s=4.0))
    signals = case.simulate().signals
    scale = np.max(np.abs(signals["fl_body_acc"]))
    assert np.max(np.abs(signals["heave_acc"])) < 1e-9 * scale and np.max(np.abs(signals["pitch_acc"])) < 1e-9 * scale
    assert np.max(np.abs(signals["roll_acc"])) > 0.1 * scale
    assert case.method() == "time" and case.bands().settings["method"] == "time (welch)"
    with pytest.raises(InputError, match="needs a random road"):
        case.bands("sampled")


def test_each_tire_envelops_its_own_road_and_the_rear_reads_it_later(surfaces):
    """With the tandem cam, a rear tire of another radius and the centre of gravity 1.2 m behind the front axle,
    each wheel's road is the corner's enveloped road of its own tire at its static load (the car's share) on its own
    track (the rear's read L / v later): the car's road per wheel against the corner's record (the same function on
    one track) to rounding."""
    from quartercar.car_run import surface_roads
    from quartercar.engine.car import read_later
    from quartercar.road.drive import resolve_enveloping, road_record

    car = CAR.replace(rear=CAR.rear.replace(tire_radius=0.36), front_axle_to_cg=1.2, pitch_inertia=1200 * 1.2 * 1.64)
    case = Case("lfm", car, vehicle="car", road=_on(surfaces["antisymmetric"], enveloping="tandem-cam"))
    roads = surface_roads(case, 20_000)
    for column, (corner, v, lag) in enumerate(
        [("fl", CAR.track_front / 2, 0.0), ("rr", -CAR.track_rear / 2, CAR.wheelbase / 10.0)]
    ):
        wheel = case.road.replace(track_v_m=v)
        share = car.sprung_mass * (car.b if corner[0] == "f" else car.a) / (2 * car.wheelbase)
        params = car.corner(corner).replace(sprung_mass=share)  # its load: the car's share, not the set's 300 kg
        felt = road_record(wheel, None, resolve_enveloping(wheel, params, case.tire), 1e-4, 20_000, 0).velocity
        expected = read_later(felt, lag, 1e-4) if lag else felt
        assert np.max(np.abs(roads[:, 3 * column] - expected)) < 1e-12 * np.max(np.abs(expected))
    assert not np.allclose(roads[:, 2], read_later(roads[:, 0], CAR.wheelbase / 10.0, 1e-4))  # the rear's own tire


def test_an_event_is_under_both_tracks_and_a_csv_profile_is_refused(tmp_path):
    """A bump under both tracks: no roll, the rear wheel meets it a wheelbase later; a CSV profile is one track."""
    road = RoadSpec(method="event", event="bump", speed_mps=10.0, start_s=0.2)
    signals = Case("lfm", vehicle="car", road=road, run=RunSpec(duration_s=1.5, transient_s=0.0)).simulate().signals
    front, rear = (int(np.argmax(np.abs(signals[f"{c}_tire_load"]))) for c in ("fl", "rl"))
    assert (rear - front) * 1e-4 == pytest.approx(CAR.wheelbase / 10.0, abs=0.02)
    assert np.max(np.abs(signals["roll_acc"])) < 1e-9 * np.max(np.abs(signals["fl_body_acc"]))
    (tmp_path / "p.csv").write_text("distance_m,elevation_m\n0,0\n1,0.01\n2,0\n")
    with pytest.raises(InputError, match="one track; the car needs two"):
        Case(vehicle="car", road=RoadSpec(method="profile", profile=str(tmp_path / "p.csv")))


@pytest.mark.parametrize("controller", [None, LqrSpec()], ids=["passive", "lqr"])
def test_on_the_random_road_each_tire_envelops_its_own(controller):
    """The tandem cam with a rear tire of 0.36 m: on the decoupled car (coherent tracks) the front corners are the
    quarter car of the front set and the rear corners the quarter car of the rear set, each through its own tire's
    enveloping, in the method each runs (continuous; the exact sampled loop): 1e-6."""
    kinds = {} if controller is None else {"controller": controller}
    rear = CAR.rear.replace(tire_radius=0.36)
    road = RoadSpec(enveloping="tandem-cam")
    car = Case("hfm-rb", DECOUPLED.replace(rear=rear), vehicle="car", road=road.replace(coherence="coherent"), **kinds)
    ours = car.bands()
    for corner, params in (("fl", CAR.front), ("rr", rear)):
        theirs = Case("hfm-rb", params, road=road, **kinds).bands()
        for band, values in theirs.bands.items():
            for name, value in values.items():
                assert ours.bands[band][f"{corner}_{name}"] == pytest.approx(value, rel=1e-6), (corner, band, name)
    front = Case("hfm-rb", CAR.front, road=road, **kinds).bands().value("50-500", "body_acc")
    assert ours.value("50-500", "rr_body_acc") != pytest.approx(front, rel=1e-3)  # the rear's own tire tells


def test_in_time_each_wheel_s_road_is_its_own_tire_s():
    """The same per-wheel roads in time: 40 s of the tracks at 0.1 ms, the rear wheels' road velocity power over
    100-300 Hz against the front's is the ratio of their tires' enveloping gains integrated (from 10 batches,
    within 3 standard errors)."""
    from quartercar.car_case import wheel_roads
    from quartercar.engine.car import simulate_car

    case = Case("lfm", DECOUPLED.replace(rear=CAR.rear.replace(tire_radius=0.36)), vehicle="car")
    case = case.replace(road=RoadSpec(enveloping="tandem-cam", coherence="coherent"))
    roads = wheel_roads(case)
    run = simulate_car(case.plant(), case.parameters, roads, "coherent", 40.0, 1e-4, 4, ["seat_acc"])
    f = np.linspace(100.0, 300.0, 2001)
    expected = np.trapezoid(roads[2].envelope_gain2(f), f) / np.trapezoid(roads[0].envelope_gain2(f), f)
    batch = 40_000
    powers = {}
    for wheel in ("fl", "rl"):
        x = run.roads[wheel][: 10 * batch].reshape(10, batch)
        bins = np.fft.rfftfreq(batch, 1e-4)
        spectrum = np.abs(np.fft.rfft(x, axis=1)) ** 2
        powers[wheel] = spectrum[:, (bins >= 100.0) & (bins <= 300.0)].sum(axis=1)
    ratio = powers["rl"] / powers["fl"]
    assert abs(ratio.mean() - expected) < 3 * ratio.std(ddof=1) / math.sqrt(ratio.size)
    assert abs(expected - 1) > 0.05  # the two tires differ where it is measured


def test_a_sweep_runs_on_the_car_with_its_own_metrics(tmp_path, capsys):
    """``[base.vehicle] kind = "car"``: each case's exact band table is recorded under the car's metric names, a
    body value is an axis (more roll inertia, less roll acceleration), the figures plot the seat, and a corner's
    metric in ``--plot`` names the car's."""
    import pandas as pd

    sweep = tmp_path / "sweep.toml"
    sweep.write_text(
        'method = "auto"\n[base.vehicle]\nkind = "car"\n[base.model]\nname = "lfm"\n'
        '[axes]\n"model.parameters.roll_inertia" = [400, 600]\n'
    )
    assert main(["sweep", str(sweep), "--out", str(tmp_path / "out")]) == 0
    table = pd.read_csv(tmp_path / "out" / "results.csv")
    assert list(table["method"]) == ["continuous (exact)"] * 2
    assert table["roll_acc 0-20"].iloc[1] < table["roll_acc 0-20"].iloc[0]
    exact = Case("lfm", CAR.with_value("roll_inertia", 600.0), vehicle="car").bands().value("0-20", "roll_acc")
    assert table["roll_acc 0-20"].iloc[1] == pytest.approx(exact, rel=1e-9)
    assert (tmp_path / "out" / "sweep_seat_acc_0_20.png").is_file()
    assert main(["sweep", str(sweep), "--out", str(tmp_path / "other"), "--plot", "body_acc 0-20"]) == 2
    error = capsys.readouterr().err
    assert "unknown metric 'body_acc 0-20' in --plot" in error and "seat_acc 0-20" in error


def test_the_car_s_lqr_weighs_the_body_when_asked():
    """``body_weights`` on heave, pitch and roll acceleration: zero weights are the corners' objective alone (the same
    gain), a heavier heave weight lowers heave, and the design is optimal for its own cost: the white-road cost
    ``tr(B_w' P B_w)`` of its closed loop (a Lyapunov solve) is below that of the gain without the body's weights.
    The corner has no body to weigh."""
    import scipy.linalg

    from quartercar.car_case import car_gain
    from quartercar.control.car import car_unified_objective

    cases = {
        bw: Case("lfm", vehicle="car", controller=LqrSpec(body_weights=bw)) for bw in (None, (0, 0, 0), (10, 1, 1))
    }
    gains = {bw: car_gain(case) for bw, case in cases.items()}
    assert np.array_equal(gains[None], gains[(0, 0, 0)])
    heave = [
        Case("lfm", vehicle="car", controller=LqrSpec(body_weights=(w, 0, 0))).bands("continuous") for w in (0, 3, 30)
    ]
    values = [stats.value("0-20", "heave_acc") for stats in heave]
    assert values[0] > values[1] > values[2]
    model = cases[None].build_model()
    Q, R, N = car_unified_objective(model, cases[None].controller.lqr_weights(), (10, 1, 1))

    def cost(gain):
        weights = np.block([[Q, N], [N.T, R]])
        on = np.vstack([np.eye(model.n_states), -gain])
        P = scipy.linalg.solve_continuous_lyapunov((model.A - model.B_u @ gain).T, -(on.T @ weights @ on))
        return np.trace(model.B_w.T @ P @ model.B_w)

    assert cost(gains[(10, 1, 1)]) < cost(gains[None])
    with pytest.raises(InputError, match="body_weights weigh the whole car"):
        Case("lfm", controller=LqrSpec(body_weights=(1, 0, 0)))


@pytest.mark.parametrize("controller", [None, LqrSpec()], ids=["passive-continuous", "lqr-sampled"])
def test_the_ear_of_the_car_is_its_front_left_mount_s(controller):
    """``interior_noise`` on the car with one NTF file takes it as the front-left mount's path to one seat: with the
    front-left wheel's accelerometer as the reference, on the decoupled car with coherent tracks it is the quarter
    car's sound at the ear, levels and RNC bounds (the causal one too), to 1e-6 of their values (both exact,
    integrated to 1e-7)."""
    from quartercar.acoustics.ntf import EXAMPLE_NTF
    from quartercar.studies.noise import interior_noise

    kinds = {} if controller is None else {"controller": controller}
    quarter = interior_noise(Case("hfm-rb", CAR.front, **kinds), ntf=EXAMPLE_NTF)
    one = NoiseSpec(references=("fl_wheel_acc",), select_references=0, rnc_rate_hz=8000.0)  # the corner's rate
    car = interior_noise(Case("hfm-rb", DECOUPLED, vehicle="car", road=COHERENT, noise=one, **kinds), ntf=EXAMPLE_NTF)
    assert car.seats["ear"]["references"] == ["fl_wheel_acc"]
    theirs, ours = quarter.metrics(), car.metrics()
    for key in ("LA 0-500", "LA 50-500", "RNC 0-500", "RNC causal 0-500", "pA_rms 0-500"):
        assert ours[key] == pytest.approx(theirs[key], rel=1e-6), key


def test_on_the_car_the_other_wheels_limit_the_canceller():
    """On c-class-car (isotropic tracks, bars) the front-left mount also hears the other three wheels through the
    body, which its own wheel's accelerometer cannot see: the ideal RNC's reduction falls far below the decoupled
    car's, and the time method meets the exact one. 30 s in 1 s Welch segments: the level's power is estimated to
    about 1/sqrt(60) (3 sigma: 0.5 dB), the bound through a coherence whose estimate is biased by ~1/60 (1 dB)."""
    from quartercar.acoustics.ntf import EXAMPLE_NTF
    from quartercar.studies.noise import interior_noise

    one = NoiseSpec(references=("fl_wheel_acc",), select_references=0)
    case = Case("lfm", vehicle="car", run=RunSpec(duration_s=30.0), noise=one)
    exact = interior_noise(case, ntf=EXAMPLE_NTF).metrics()
    alone = interior_noise(Case("lfm", DECOUPLED, vehicle="car", road=COHERENT, noise=one), ntf=EXAMPLE_NTF).metrics()
    assert exact["RNC 0-500"] < alone["RNC 0-500"] - 20.0
    timed = interior_noise(case, "time", ntf=EXAMPLE_NTF).metrics()
    assert timed["LA 0-500"] == pytest.approx(exact["LA 0-500"], abs=0.5)
    assert timed["RNC 0-500"] == pytest.approx(exact["RNC 0-500"], abs=1.0)


def test_bad_frequencies_and_unstable_loops_say_so():
    """A NaN, infinite or negative frequency is an error naming it (corner and car), never a NaN spectrum; a car
    loop that cannot be stable says so by every method: the sampled loop's spectral radius, the continuous loop's
    poles, the time domain's divergence (the corner engine's 1e12 bound)."""
    with pytest.raises(InputError, match="frequency nan Hz: frequencies must be finite"):
        Case("lfm", vehicle="car").psd("seat_acc", [float("nan"), 1.0])
    with pytest.raises(InputError, match="frequency -1 Hz"):
        Case("lfm").psd("body_acc", [-1.0])
    with pytest.raises(InputError, match="frequency inf Hz"):
        Case("lfm", vehicle="car").frequency_response("seat_acc", [float("inf")])
    case = Case("lfm", vehicle="car", controller=StateFeedbackSpec(gains={"hub_vel": 1e6}))
    with pytest.raises(InputError, match="sampled loop is unstable: spectral radius"):
        case.bands()
    with pytest.raises(InputError, match="state-feedback' is not stable"):
        case.bands("continuous")
    with pytest.raises(InputError, match="the car's loop diverged"):
        case.replace(run=RunSpec(duration_s=10.0)).bands("time")
