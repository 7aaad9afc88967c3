"""The full-band front on the whole car (``quartercar pareto --vehicle car``): the band weight on each corner's body
acceleration reduces to the quarter car's on the decoupled car, and the command writes the car's front."""

import json
import warnings

import pytest

from quartercar import Case
from quartercar.cli import main
from quartercar.errors import RoadModelWarning
from quartercar.model.car import load_car
from quartercar.specs import ActuatorSpec
from quartercar.specs.run import RoadSpec, RunSpec
from quartercar.studies.pareto import CAR_POINT_METRICS, ParetoSettings, run_pareto

#: a = b, I_yy = m a b, no bars: front and rear are independent quarter cars of the C-class corner set.
DECOUPLED = load_car("c-class-car").replace(anti_roll_front=0.0, anti_roll_rear=0.0)


@pytest.fixture(autouse=True)
def _quiet_road():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RoadModelWarning)
        yield


@pytest.mark.numerics
def test_the_car_s_front_on_the_decoupled_car_is_the_quarter_car_s():
    """The full-state LQR's front on the decoupled car with coherent tracks: each corner's band-weighted objective
    (its body acceleration through its own copy of the filter) sums to the quarter car's at each corner, so the
    front-left corner's travel and tire load are the quarter car's at every band weight (both exact, integrated to
    1e-8: 1e-6). (The car's ``force_rms`` is over 0-500 Hz, the corner's over the whole band: not compared.)"""
    actuator, run = ActuatorSpec("first-order"), RunSpec(30.0)
    car = Case("hfm-rb", DECOUPLED, vehicle="car", actuator=actuator, road=RoadSpec(coherence="coherent"), run=run)
    quarter = Case("hfm-rb", DECOUPLED.front, actuator=actuator, run=run)
    weights = (0.0, 10.0)
    ours = run_pareto(ParetoSettings(("lqr",), weights, base=car)).points
    theirs = run_pareto(ParetoSettings(("lqr",), weights, base=quarter)).points
    for mine, corner in zip(ours, theirs):
        assert mine["fl_tire_load 0-20"] == pytest.approx(corner["tire_load 0-20"], rel=1e-6)
        assert mine["fl_susp_defl 0-20"] == pytest.approx(corner["susp_defl 0-20"], rel=1e-6)
    assert ours[1]["seat_acc 50-500"] < ours[0]["seat_acc 50-500"]


def test_pareto_on_the_car_writes_the_seat_s_front(capsys, tmp_path):
    """``quartercar pareto --vehicle car``: the points carry the seat's and the front-left corner's figures, and the
    band weight lowers the seat's 50-500 Hz acceleration for the production-sensor LQG."""
    out = tmp_path / "front"
    argv = ["pareto", "--vehicle", "car", "--controllers", "lqg", "--hf-weights", "0,100", "--figures", "none"]
    assert main([*argv, "--out", str(out)]) == 0
    assert "seat_acc 50-500" in capsys.readouterr().out
    points = json.loads((out / "pareto.json").read_text())["points"]
    assert set(CAR_POINT_METRICS) <= set(points[0])
    assert points[1]["seat_acc 50-500"] < 0.7 * points[0]["seat_acc 50-500"]
