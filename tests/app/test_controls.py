"""The explorer's controls: a typed value becomes the Case the command line would make, or its message; what is
shown is what is kept."""

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from quartercar import Case, InputError
from quartercar.app.controls import apply, controls_for, shown, value_of


def _control(case, key):
    return next(c for c in controls_for(case) if c.key == key)


def test_the_five_values_a_user_knows_come_first_with_their_units():
    case = Case("hfm-rb")
    vehicle = [c for c in controls_for(case) if c.is_parameter]
    assert [(c.key.rsplit(".", 1)[1], c.unit) for c in vehicle[:5]] == [
        ("sprung_mass", "kg"),
        ("unsprung_mass", "kg"),
        ("suspension_stiffness", "N/m"),
        ("suspension_damping", "N s/m"),
        ("tire_stiffness", "N/m"),
    ]
    assert {"model.parameters.bushing_stiffness", "model.parameters.contact_stiffness"} <= {c.key for c in vehicle}
    keys = {c.key for c in controls_for(case)}
    assert {"controller.kind", "actuator.bandwidth_rad_s", "loop.control_rate_hz", "loop.delay_s"} <= keys
    assert {"road.class", "road.speed_mps", "road.enveloping"} <= keys
    assert "run.duration_s" not in keys  # an exact answer has no length
    assert "run.duration_s" in {c.key for c in controls_for(case.with_value("controller.kind", "skyhook"))}


def test_a_value_with_a_unit_is_the_case_the_same_key_makes():
    """``1.8 Ns/mm`` is 1800 N s/m, with the set's identities kept (HFM-RB's strut damping follows), exactly as
    ``Case.with_value(..., keep_identities=True)``."""
    case = Case("hfm-rb")
    new, said = apply(case, _control(case, "model.parameters.suspension_damping"), "1.8 Ns/mm")
    assert said == []
    assert new == case.with_value("model.parameters.suspension_damping", 1800.0, keep_identities=True)
    assert value_of(new, "model.parameters.suspension_damping") == 1800.0
    assert new.parameters.values()["strut_damping"] == pytest.approx(2400.0, rel=1e-12)  # 1/1800 = 1/6000 + 1/c


def test_a_bad_value_gives_the_command_line_s_message_and_changes_nothing():
    case = Case("hfm-rb")
    with pytest.raises(InputError, match="unknown unit of a speed in '5 kg'"):
        apply(case, _control(case, "road.speed_mps"), "5 kg")
    with pytest.raises(InputError, match="must be >= 0"):
        apply(case, _control(case, "model.parameters.suspension_damping"), "-3")
    with pytest.raises(InputError, match="unknown ISO 8608 road class 'Q'"):
        apply(case, _control(case, "road.class"), "Q")
    with pytest.raises(InputError, match="a value is needed"):
        apply(case, _control(case, "loop.delay_s"), "  ")
    lqr = case.with_value("controller.kind", "lqr")
    with pytest.raises(InputError, match="four comma-separated weights"):
        apply(lqr, _control(lqr, "controller.weights"), "40,100")


def test_a_bare_number_that_reads_as_another_unit_is_said_beside_the_control():
    """``50`` as a speed is 180 km/h: taken as typed, with the warning the command line prints."""
    case = Case("hfm-rb")
    new, said = apply(case, _control(case, "road.speed_mps"), "50")
    assert new.road.speed_mps == 50.0
    assert len(said) == 1 and "50 m/s = 180 km/h" in said[0]


def test_the_controller_s_options_follow_its_kind():
    case = Case("hfm-rb")
    skyhook, _ = apply(case, _control(case, "controller.kind"), "skyhook")
    options = {c.key for c in controls_for(skyhook) if c.group == "controller"}
    assert {"controller.c_sky", "controller.c_min", "controller.c_max"} <= options
    new, _ = apply(skyhook, _control(skyhook, "controller.c_sky"), "2.5 kNs/m")
    assert new.controller.c_sky == 2500.0


def test_the_car_has_its_body_s_values():
    case = Case("hfm-rb")
    car, _ = apply(case, _control(case, "vehicle"), "car")
    assert car.is_car and car.model == "hfm-rb"
    body = [c.key for c in controls_for(car) if c.is_parameter]
    assert body[:4] == [f"model.parameters.{n}" for n in ("sprung_mass", "pitch_inertia", "roll_inertia", "wheelbase")]
    heavier, _ = apply(car, _control(car, "model.parameters.sprung_mass"), "1.5 t")
    assert heavier.parameters.sprung_mass == 1500.0
    back, _ = apply(car, _control(car, "vehicle"), "corner")
    assert not back.is_car and back.parameters == car.parameters.front


@given(st.floats(min_value=100.0, max_value=3e4, allow_nan=False))
def test_what_is_shown_is_what_is_kept(damping):
    """The box shows a value that, typed back, is the same float (no digits lost to the display)."""
    case = Case("lfm").with_value("model.parameters.suspension_damping", damping, keep_identities=True)
    text = shown(value_of(case, "model.parameters.suspension_damping"))
    new, _ = apply(case, _control(case, "model.parameters.suspension_damping"), text)
    assert value_of(new, "model.parameters.suspension_damping") == damping
    assert math.isfinite(float(text))
