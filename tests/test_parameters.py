"""Parameter sets: built-in values, derived values, validation errors, TOML round trips."""

import math
import warnings

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from quartercar import InputError, ParameterSet, ParameterWarning, get_parameter_set, load_parameters, save_parameters
from quartercar.parameters import SYMBOLS, resolve_parameters


def test_c_class_matches_published_table(c_class):
    assert (c_class.sprung_mass, c_class.hub_mass, c_class.ring_mass) == (300.0, 30.0, 6.9)
    assert (c_class.bushing_stiffness, c_class.strut_damping) == (750_000.0, 2_000.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert c_class.check_identities() == []


def test_test_vehicle_keeps_c_class_ratios(c_class):
    tv = get_parameter_set("test-vehicle-front")
    assert (tv.sprung_mass, tv.unsprung_mass, tv.suspension_stiffness, tv.tire_stiffness) == (559.0, 72.6, 36e3, 307e3)

    def zeta(p):
        return p.suspension_damping / (2 * math.sqrt(p.suspension_stiffness * p.sprung_mass))

    assert zeta(tv) == pytest.approx(zeta(c_class), rel=1e-12)
    assert tv.ring_mass / tv.unsprung_mass == pytest.approx(c_class.ring_mass / c_class.unsprung_mass, rel=1e-12)
    assert tv.sidewall_stiffness / tv.tire_stiffness == pytest.approx(
        c_class.sidewall_stiffness / c_class.tire_stiffness
    )
    assert tv.bushing_damping / tv.suspension_damping == pytest.approx(4.0)
    for lhs, rhs in tv.identity_errors().values():
        assert lhs == pytest.approx(rhs, rel=1e-12)  # derived exactly through the identities
    assert "bushing_stiffness" in tv.provenance.assumed and "sprung_mass" not in tv.provenance.assumed
    # static wheel load 6.20 kN = (m_s + m_u) g
    assert (tv.sprung_mass + tv.unsprung_mass) * 9.81 == pytest.approx(6200, rel=2e-3)


@pytest.mark.parametrize(
    "key, value, message",
    [
        ("sprung_mass", -1.0, "sprung_mass .* must be > 0"),
        ("tire_stiffness", 0.0, "tire_stiffness .* must be > 0"),
        ("bushing_damping", -5.0, "bushing_damping .* must be >= 0"),
        ("ring_mass", float("nan"), "ring_mass .* must be finite"),
        ("hub_mass", "30", "hub_mass .* must be a number"),
    ],
)
def test_invalid_values_are_named(c_class, key, value, message):
    with pytest.raises(InputError, match=message):
        c_class.replace(**{key: value})


def test_unknown_key_suggests_nearest(c_class):
    with pytest.raises(InputError, match="unknown parameter 'bushing_stifness'.*did you mean 'bushing_stiffness'"):
        c_class.replace(bushing_stifness=1.0)


def test_missing_keys_listed():
    with pytest.raises(InputError, match="missing .*ring_mass"):
        ParameterSet.from_mapping({"sprung_mass": 300.0})


def test_violated_identity_warns_with_numbers(c_class):
    with pytest.warns(ParameterWarning, match=r"strut_stiffness in series .* 333333 vs 20000"):
        c_class.replace(bushing_stiffness=5e5, strut_stiffness=1e6)


def test_toml_round_trip(tmp_path, c_class):
    path = save_parameters(c_class, tmp_path / "car.toml")
    back = load_parameters(path)
    assert back.values() == c_class.values()
    assert back.provenance == c_class.provenance and back.name == "c-class"


def test_save_refuses_to_overwrite(tmp_path, c_class):
    path = save_parameters(c_class, tmp_path / "car.toml")
    with pytest.raises(InputError, match="exists"):
        save_parameters(c_class, path)
    save_parameters(c_class, path, overwrite=True)


def test_toml_with_base_and_override(tmp_path):
    path = tmp_path / "soft.toml"
    path.write_text(
        'name = "soft"\nbase = "c-class"\n[parameters]\nsuspension_damping = 1200.0\nstrut_damping = 1500.0\n'
    )
    p = load_parameters(path)
    assert p.suspension_damping == 1200.0 and p.sprung_mass == 300.0 and p.name == "soft"


@pytest.mark.parametrize(
    "text, message",
    [
        ("name = 'x'\nbase = 'c-class'\ncolour = 1\n", "unknown key 'colour'"),
        ("base = 'c-class'\n[parameters]\nsprung_mas = 1.0\n", "did you mean 'sprung_mass'"),
        ("base = 'c-klass'\n", "unknown parameter set 'c-klass'.*did you mean 'c-class'"),
        ("base = 'c-class'\n[parameters]\nsprung_mass = -3.0\n", "sprung_mass in .*bad.toml must be > 0"),
        ("this is = not [toml\n", "not valid TOML"),
    ],
)
def test_bad_files_name_file_and_key(tmp_path, text, message):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(InputError, match=message):
        load_parameters(path)


def test_missing_file_and_unknown_name():
    with pytest.raises(InputError, match="does not exist"):
        load_parameters("no/such/file.toml")
    with pytest.raises(InputError, match="c-class.*or give the path"):
        resolve_parameters("c-clas")


def test_resolve_table_with_base():
    p = resolve_parameters({"base": "c-class", "top_mount_mass": 1.5})
    assert p.top_mount_mass == 1.5 and p.ring_mass == 6.9


positive = st.floats(min_value=1e-3, max_value=1e7, allow_nan=False, allow_infinity=False)


@settings(max_examples=25, deadline=None)
@given(st.fixed_dictionaries({k: positive for k in SYMBOLS}))
def test_any_valid_set_round_trips_exactly(tmp_path_factory, values):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ParameterWarning)  # random values break the identities
        p = ParameterSet.from_mapping(values, name="random")
        path = save_parameters(p, tmp_path_factory.mktemp("rt") / "p.toml")
        assert load_parameters(path).values() == p.values()
