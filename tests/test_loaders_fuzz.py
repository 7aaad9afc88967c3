"""Every file loader, fed arbitrary tables, values and bytes: a valid result or an InputError naming the file.

Hypothesis writes random TOML documents (the loaders' own keys and others, values of every TOML type,
NaN and infinity included) and random bytes; anything but an :class:`InputError` whose message names
the file (or a valid result) is a bug. ParameterWarning is filtered: random values are implausible.
"""

import math
import warnings

import pytest
import tomli_w
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from quartercar import Case, InputError, ParameterWarning, load_parameters
from quartercar.metrics.measurements import load_measurement
from quartercar.model.parameters import SYMBOLS
from quartercar.road.profiles import load_profile_csv, profile_road
from quartercar.specs.controllers import LqrSpec, MpcSpec, SemiActiveSpec
from quartercar.specs.run import ActuatorSpec, LoopSettings, RoadSpec, RunSpec
from quartercar.studies.sweep import load_sweep

FUZZ = settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])

scalars = st.one_of(
    st.integers(-(10**6), 10**6),
    st.floats(allow_nan=True, allow_infinity=True, width=64),
    st.sampled_from([0.0, 1e-4, 1000.0, -1.0, 20.0, 300.0, 1e9, math.nan, math.inf]),
    st.text(max_size=12),
    st.sampled_from(["c-class", "hfm-rb", "lqr", "C", "period", "white-velocity", "event", "skyhook", "python", "x"]),
    st.booleans(),
)
values = st.one_of(scalars, st.lists(scalars, max_size=5))


def _keys(*specs):
    return sorted({k for spec in specs for k in spec.keys()})


def table_of(keys):
    return st.dictionaries(st.one_of(st.sampled_from(keys), st.text(min_size=1, max_size=8)), values, max_size=6)


CASE_TABLES = st.fixed_dictionaries(
    {},
    optional={
        "model": st.dictionaries(st.sampled_from(["name", "parameters", "nmae"]), values, max_size=2),
        "road": table_of(_keys(RoadSpec)),
        "actuator": table_of(_keys(ActuatorSpec)),
        "controller": table_of(_keys(LqrSpec, MpcSpec, SemiActiveSpec)),
        "loop": table_of(_keys(LoopSettings)),
        "run": table_of(_keys(RunSpec)),
        "extra": table_of(["a"]),
    },
)


def _check(load, path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ParameterWarning)
        try:
            load(path)
        except InputError as exc:
            assert path.name in str(exc), str(exc)


@FUZZ
@given(data=CASE_TABLES)
def test_case_files(tmp_path, data):
    path = tmp_path / "fuzz_case.toml"
    path.write_text(tomli_w.dumps(data))
    _check(Case.from_toml, path)


@FUZZ
@given(
    base=st.one_of(st.none(), st.sampled_from(["c-class", "test-vehicle-front", "x"]), scalars),
    parameters=table_of(sorted(SYMBOLS)),
    provenance=table_of(["source", "assumed", "notes", "given", "derived", "base"]),
)
def test_parameter_files(tmp_path, base, parameters, provenance):
    data = {"parameters": parameters, "provenance": provenance, **({"base": base} if base is not None else {})}
    path = tmp_path / "fuzz_parameters.toml"
    path.write_text(tomli_w.dumps(data))
    _check(load_parameters, path)


@FUZZ
@given(
    axes=st.dictionaries(
        st.sampled_from(["loop.control_rate_hz", "road.speed_mps", "model.parameters.sprung_mass", "lop.x", "run"]),
        st.one_of(st.lists(scalars, max_size=3), table_of(["from", "to", "num", "scale"])),
        max_size=2,
    ),
    sampling=table_of(["method", "samples", "seed"]),
    seeds=table_of(["count", "values"]),
    keep=values,
)
def test_sweep_files(tmp_path, axes, sampling, seeds, keep):
    data = {
        "base": {"run": {"duration_s": 3.0}},
        "axes": axes,
        "sampling": sampling,
        "seeds": seeds,
        "keep_identities": keep,
    }
    path = tmp_path / "fuzz_sweep.toml"
    path.write_text(tomli_w.dumps(data))
    _check(load_sweep, path)


@FUZZ
@given(content=st.binary(max_size=400))
def test_any_bytes_as_toml_case_csv_and_mat(tmp_path, content):
    for name, load in (
        ("fuzz.toml", Case.from_toml),
        ("fuzz.csv", lambda p: load_measurement(p, {"wheel": "w", "body": "b"}, time_column="t", units="g")),
        ("fuzz.mat", lambda p: load_measurement(p, {"wheel": "w", "body": "b"}, sample_rate_hz=100.0, units="g")),
        ("fuzz_profile.csv", lambda p: profile_road(*load_profile_csv(p), 100, 1e-3, 10.0, str(p))),
    ):
        path = tmp_path / name
        path.write_bytes(content)
        _check(load, path)


@FUZZ
@given(
    rows=st.lists(st.lists(scalars, min_size=0, max_size=4), max_size=12),
    header=st.lists(st.sampled_from(["t", "w", "b", "x", ""]), max_size=4),
)
def test_measured_and_profile_csv_tables(tmp_path, rows, header):
    text = ",".join(header) + "\n" + "\n".join(",".join(str(v) for v in row) for row in rows)
    path = tmp_path / "fuzz_table.csv"
    path.write_text(text)
    _check(lambda p: load_measurement(p, {"wheel": "w", "body": "b"}, time_column="t", units="m/s2"), path)
    _check(lambda p: profile_road(*load_profile_csv(p), 50, 1e-3, 5.0, str(p)), path)


def test_a_corrupt_mat_file_is_an_input_error(tmp_path):
    """The case of the issue: the MAT reader's IndexError on a truncated header."""
    path = tmp_path / "corrupt.mat"
    path.write_bytes(b"MATLAB 5.0 MAT-file" + b"\x00" * 100 + b"\x01\x02")
    with pytest.raises(InputError, match="corrupt.mat"):
        load_measurement(path, {"wheel": "w", "body": "b"}, sample_rate_hz=100.0, units="g")
