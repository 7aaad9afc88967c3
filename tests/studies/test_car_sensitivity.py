"""The whole car's local sensitivity: the elasticities are derivatives (the joint one is the sum of the partial
ones), the names are the car file's, and the command runs it and refuses what it does not do."""

import json
import math
import warnings

import pytest

from quartercar import Case, InputError
from quartercar.cli import main
from quartercar.errors import RoadModelWarning
from quartercar.studies.car_sensitivity import car_local_sensitivity, car_values, with_car_value
from quartercar.studies.sensitivity import STEP


@pytest.fixture(scope="module")
def car():
    return Case("hfm-rb", vehicle="car")


@pytest.mark.numerics  # an oracle cross-check or exact identity: rerun under other BLAS kernels (.ci/run)
def test_scaling_both_axles_is_the_sum_of_the_two_partial_elasticities(car):
    """d ln X / d ln s for a common scale s of the front and the rear damper is the sum of the two partial
    elasticities (the chain rule). Each elasticity is a difference of logs of band values good to the
    quadrature's 1e-8 relative, over 2e-4 in the log: 1e-4 each; three of them: 5e-4."""
    names = ["front.suspension_damping", "rear.suspension_damping"]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RoadModelWarning)
        partial = car_local_sensitivity(car, names)
        values = car_values(car.parameters)

        def scaled(factor):
            p = car.parameters
            for name in names:
                p = with_car_value(p, name, values[name] * factor)
            return car.replace(parameters=p).bands()

        up, down = scaled(1 + STEP), scaled(1 - STEP)
    for band in ("0-20", "20-50", "50-500"):
        metric = f"seat_acc {band}"
        joint = (math.log(up.value(band, "seat_acc")) - math.log(down.value(band, "seat_acc"))) / (
            math.log1p(STEP) - math.log1p(-STEP)
        )
        assert joint == pytest.approx(sum(partial.values[metric][n] for n in names), abs=5e-4)


def test_the_car_s_values_are_its_body_s_and_each_axle_s(car):
    values = car_values(car.parameters)
    expected = {"sprung_mass", "roll_inertia", "wheelbase", "front.suspension_damping", "rear.tire_stiffness"}
    assert expected <= set(values)
    heavier = with_car_value(car.parameters, "rear.unsprung_mass", 50.0)
    assert heavier.rear.unsprung_mass == 50.0 and heavier.front == car.parameters.front
    assert heavier.rear.hub_mass + heavier.rear.ring_mass == pytest.approx(50.0, rel=1e-12)  # its parts carried
    with pytest.raises(InputError, match="did you mean 'front.suspension_damping'"):
        car_local_sensitivity(car, ["front.suspension_dampng"])
    with pytest.raises(InputError, match="needs a car case"):
        car_local_sensitivity(Case("hfm-rb"))


def test_the_command_runs_the_car_s_sensitivity_and_refuses_sobol_on_it(tmp_path, capsys):
    out = tmp_path / "car-sensitivity"
    argv = ["sensitivity", "--model", "hfm-rb", "--vehicle", "car"]
    assert main([*argv, "--parameters-varied", "sprung_mass,front.tire_stiffness", "--out", str(out)]) == 0
    assert "seat_acc 50-500 is driven most by" in capsys.readouterr().out
    data = json.loads((out / "sensitivity.json").read_text())
    assert data["parameters"] == ["sprung_mass", "front.tire_stiffness"] and data["settings"]["vehicle"] == "car"
    assert "Seat acceleration per band" in (out / "report.md").read_text()
    assert main([*argv, "--method", "sobol", "--out", str(tmp_path / "sobol")]) == 2
    assert "the car's sensitivity is local" in capsys.readouterr().err
