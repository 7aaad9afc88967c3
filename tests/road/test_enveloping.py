"""The road the tire feels: the tandem cam and the moving mean on steps, cleats and long waves, their laws for any
surface, the contact length; OpenCRG surfaces read back as written; cases and the CLI on a surface; errors."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from quartercar import Case, InputError, ParameterWarning
from quartercar.model.parameter_files import get_parameter_set
from quartercar.road.crg import load_crg_track
from quartercar.road.enveloping import Enveloping, static_contact_length
from quartercar.specs import RoadSpec, RunSpec

DX = 1e-3
CLASS_C = get_parameter_set("c-class")
LENGTH = static_contact_length(CLASS_C)[0]
CAM = Enveloping("tandem-cam", LENGTH)
MEAN = Enveloping("moving-mean", LENGTH)


def test_the_contact_length_follows_from_the_static_deflection():
    """L = 2 sqrt(2 r_0 delta), delta = (m_s + m_ta + m_tb + m_0) g / k_t: 18.5 cm for the C-class corner."""
    length, delta = static_contact_length(CLASS_C)
    assert delta == pytest.approx(336.9 * 9.81 / 244000.0)
    assert length == pytest.approx(2 * np.sqrt(2 * 0.316 * delta)) and 0.17 < length < 0.2


def test_the_tandem_cam_takes_a_step_smoothly_over_about_the_contact_length():
    """A 10 mm step: the effective height rises monotonically and without a jump (at most 0.5 mm per mm) from 10 %
    to 90 % over 0.5-1.5 contact lengths, and ends at the step; the point contact jumps within one sample."""
    x = np.arange(-0.6, 0.6, DX)
    step = np.where(x >= 0, 0.01, 0.0)
    effective = CAM.apply(step, DX)
    assert np.all(np.diff(effective) >= -1e-15) and np.max(np.diff(effective)) < 0.5e-3
    rise = x[np.argmax(effective > 0.009)] - x[np.argmax(effective > 0.001)]
    assert 0.5 * LENGTH < rise < 1.5 * LENGTH
    assert effective[0] == pytest.approx(0.0, abs=1e-15) and effective[-1] == pytest.approx(0.01)


@pytest.mark.parametrize("cleat_m", [0.02, 0.035, 0.05])
def test_a_cleat_shorter_than_the_patch_gives_a_lower_and_longer_effective_height(cleat_m):
    """A 10 mm cleat of 20-50 mm: the tandem cam's effective height peaks below the cleat and lasts longer than
    it (the shape of the effective road over a short cleat in Schmeitz 2004 and Pacejka 2012, section 10.2: lower,
    smooth, spread; MF-Swift's and Altair's cam-contact documentation show the same for 10 x 50 mm); the moving
    mean lower still, exactly its mean (height x cleat / L)."""
    x = np.arange(-0.6, 0.6, DX)
    cleat = np.where((x >= 0) & (x < cleat_m), 0.01, 0.0)
    effective = CAM.apply(cleat, DX)
    assert effective.max() < 0.01
    assert np.sum(effective > 0.5 * effective.max()) * DX > 2 * cleat_m
    assert MEAN.apply(cleat, DX).max() == pytest.approx(0.01 * cleat_m / LENGTH, rel=0.02)


def test_a_long_wave_passes_and_the_moving_mean_is_its_sinc():
    """A wave 25 times the cam distance passes the tandem cam within 1 %; through the moving mean a wave keeps the
    amplitude sinc(L / lambda) of the box average, to the error of the 1 mm linear interpolant the mean is exact
    for (of order (pi dx / lambda)^2)."""
    x = np.arange(0.0, 20.0, DX)
    inner = slice(2000, -2000)
    wave = 25 * CAM.cam_distance_m
    surface = 0.01 * np.sin(2 * np.pi * x / wave)
    assert np.std(CAM.apply(surface, DX)[inner]) / np.std(surface[inner]) == pytest.approx(1.0, abs=0.01)
    for wavelength in (0.1, 0.3, 2.0):
        surface = 0.01 * np.sin(2 * np.pi * x / wavelength)
        ratio = np.std(MEAN.apply(surface, DX)[inner]) / np.std(surface[inner])
        assert ratio == pytest.approx(abs(np.sinc(LENGTH / wavelength)), abs=(np.pi * DX / wavelength) ** 2)


@settings(max_examples=40, deadline=None)
@given(
    st.lists(st.floats(-0.02, 0.02), min_size=30, max_size=300),
    st.floats(0.05, 0.3),
    st.floats(-1.0, 1.0),
)
def test_laws_of_the_effective_road_for_any_surface(heights, length, offset):
    """For any surface: each cam rests on or above it; the effective height stays within the surface's range; a
    constant added to the surface is added to the effective height (both models)."""
    z = np.repeat(np.array(heights), 5)  # 5 mm plateaus
    dx = 1e-3
    cam = Enveloping("tandem-cam", length)
    assert np.all(cam._cam(z, dx) >= z - 1e-15)
    for model in (cam, Enveloping("moving-mean", length)):
        effective = model.apply(z, dx)
        assert z.min() - 1e-12 <= effective.min() and effective.max() <= z.max() + 1e-12
        np.testing.assert_allclose(model.apply(z + offset, dx), effective + offset, rtol=0, atol=1e-12)


# -- OpenCRG ------------------------------------------------------------------------------------------------------
def _surface(u, v):
    return 0.005 * np.sin(2 * np.pi * u / 0.37) + 0.002 * np.cos(2 * np.pi * v / 1.3) + 0.001 * u


@pytest.fixture(scope="module")
def crg_files(tmp_path_factory):
    from pyopencrg import generate

    folder = tmp_path_factory.mktemp("crg")
    road = generate.from_function(_surface, 12.0, 3.0, 0.01, 0.05)
    paths = {}
    for fmt in ("KRBI", "KDBI", "LRFI", "LDFI"):
        paths[fmt] = folder / f"road_{fmt}.crg"
        road.save(str(paths[fmt]), fmt=fmt)
    return paths


@pytest.mark.parametrize("fmt, tolerance", [("KDBI", 1e-9), ("LDFI", 1e-9), ("KRBI", 2e-9), ("LRFI", 1e-7)])
def test_a_crg_reads_back_the_elevation_it_was_written_with(crg_files, fmt, tolerance):
    """Written by pyopencrg in each format and read back along the track v = 0.35 m: the written elevation to
    1e-9 m in the double-precision formats, to float32 rounding (values below 0.02 m: 2e-9 m) in the binary single
    one and to its 7 significant digits in the text single one. The OpenCRG default modifiers put the reference
    line's start at z = 0, so the elevations are compared relative to the first point."""
    u, z, info = load_crg_track(crg_files[fmt], v_m=0.35)
    expected = _surface(u, 0.35)
    np.testing.assert_allclose(z - z[0], expected - expected[0], rtol=0, atol=tolerance)
    assert info["u_start_m"] == 0.0 and info["u_end_m"] == pytest.approx(12.0) and u.size == 1201
    part, _, _ = load_crg_track(crg_files[fmt], v_m=0.35, start_m=2.0, length_m=3.0)
    assert part[0] == pytest.approx(2.0) and part[-1] == pytest.approx(5.0)


#: A text CRG written by hand in the standard's layout: header blocks, then the cross sections as fixed-width
#: fields (20 characters in LDFI, 4 to an 80-character line), one record per section.
TEXT_CRG_HEADER = """$CT
a hand-written surface in the OpenCRG text layout: 5 cross sections of 3 points
$
$ROAD_CRG
REFERENCE_LINE_START_U   = 0.0
REFERENCE_LINE_END_U     = 0.4
REFERENCE_LINE_INCREMENT = 0.1
LONG_SECTION_V_RIGHT     = -0.5
LONG_SECTION_V_LEFT      = 0.5
LONG_SECTION_V_INCREMENT = 0.5
$
$KD_DEFINITION
#:LDFI
D:long section 1,m
D:long section 2,m
D:long section 3,m
$
$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$
"""
SECTIONS = [(0.0, 0.0, 0.0), (0.001, 0.002, 0.003), (0.002, 0.004, 0.006), (0.001, 0.002, 0.003), (0.0, 0.0, 0.0)]


def _text_crg(sections) -> str:
    return TEXT_CRG_HEADER + "".join("".join(f"{value:20.12f}" for value in row) + "\n" for row in sections)


TEXT_CRG = _text_crg(SECTIONS)


def test_a_hand_written_text_crg_reads(tmp_path):
    path = tmp_path / "hand.crg"
    path.write_text(TEXT_CRG)
    u, z, _ = load_crg_track(path, v_m=0.0)
    np.testing.assert_allclose(u, [0.0, 0.1, 0.2, 0.3, 0.4])
    np.testing.assert_allclose(z, [0.0, 0.002, 0.004, 0.002, 0.0], atol=1e-12)
    _, right, _ = load_crg_track(path, v_m=-0.25)  # halfway to the right edge: linear across the section
    np.testing.assert_allclose(right, [0.0, 0.0015, 0.003, 0.0015, 0.0], atol=1e-12)


def test_bad_surfaces_are_one_line_errors(tmp_path, crg_files):
    with pytest.raises(InputError, match="road surface '.*missing.crg' does not exist"):
        load_crg_track(tmp_path / "missing.crg")
    corrupt = tmp_path / "corrupt.crg"
    corrupt.write_bytes(b"\x00\x01 this is no CRG \xff" * 20)
    with pytest.raises(InputError, match="corrupt.crg' is not a readable OpenCRG file") as error:
        load_crg_track(corrupt)
    assert "\n" not in str(error.value)
    with pytest.raises(InputError, match=r"track_v_m = 2 m lies outside the surface, which spans v = -1.5 to 1.5"):
        load_crg_track(crg_files["KDBI"], v_m=2.0)
    with pytest.raises(InputError, match="track_start_m = 20 m lies outside the surface"):
        load_crg_track(crg_files["KDBI"], start_m=20.0)
    with pytest.raises(InputError, match="runs past the surface's end at u = 12 m"):
        load_crg_track(crg_files["KDBI"], start_m=10.0, length_m=5.0)
    holed = tmp_path / "holed.crg"
    holed.write_text(_text_crg(SECTIONS[:2] + [(float("nan"),) * 3] + SECTIONS[3:]))
    with pytest.raises(InputError, match=r"holed.crg' is not a readable OpenCRG file: .*only NaN values \(first at u"):
        load_crg_track(holed)  # a whole cross section missing: the standard's checks refuse it, naming where


# -- cases ----------------------------------------------------------------------------------------------------------
def _cobbles(u, v):
    """10 cm blocks of random height (+-2 mm) with 1.5 cm gaps 8 mm deep: cobble-like edges."""
    heights = np.random.default_rng(3).uniform(-0.002, 0.002, 400)
    block = (np.floor(u / 0.115).astype(int)) % 400
    return np.where(np.mod(u, 0.115) < 0.1, heights[block], -0.008) + 0.0 * v


@pytest.fixture(scope="module")
def cobbles(tmp_path_factory):
    from pyopencrg import generate

    folder = tmp_path_factory.mktemp("cobbles")
    generate.from_function(_cobbles, 20.0, 2.0, 0.005, 0.1).save(str(folder / "cobbles.crg"), fmt="KRBI")
    (folder / "case.toml").write_text(
        '[model]\nname = "hfm-rb"\n[road]\nmethod = "profile"\nprofile = "cobbles.crg"\nspeed_mps = "30 km/h"\n'
        "[run]\nduration_s = 2.0\ntransient_s = 0.5\n"
    )
    return folder


def test_enveloping_takes_the_cobbles_edges_out_of_50_500_hz_and_leaves_0_20_hz(cobbles, capsys):
    """quartercar simulate on a CRG case names its tire contact in the header; with the tandem cam (the default on
    a surface) the 50-500 Hz body acceleration falls well below the point contact's, the 0-20 Hz one changes by a
    few per cent."""
    from quartercar.cli import main

    assert main(["simulate", str(cobbles / "case.toml"), "--out", str(cobbles / "run"), "--figures", "none"]) == 0
    header = capsys.readouterr().out.splitlines()[0]
    assert "profile cobbles.crg" in header and "tire contact: tandem cam (contact length 18.5 cm" in header
    case = Case.from_toml(cobbles / "case.toml")
    felt = case.simulate().metrics().bands
    point = case.with_value("road.enveloping", "none").simulate().metrics().bands
    assert felt["50-500"]["body_acc"] < 0.3 * point["50-500"]["body_acc"]
    assert felt["0-20"]["body_acc"] == pytest.approx(point["0-20"]["body_acc"], rel=0.05)
    mean = case.with_value("road.enveloping", "moving-mean").simulate().metrics().bands
    assert mean["50-500"]["body_acc"] < 0.5 * point["50-500"]["body_acc"]


def test_a_surface_shorter_than_the_run_stops_it_or_repeats(cobbles):
    case = Case.from_toml(cobbles / "case.toml").with_value("run.duration_s", 3.0)  # 25 m at 8.33 m/s; 20 m given
    with pytest.warns(ParameterWarning, match=r"ends after 20 m: the run stops at 2.4 s of the 3 s asked"):
        record = case.road_input()
    assert record.velocity.size == 24000 and record.description["stopped_at_s"] == pytest.approx(2.4)
    repeated = case.with_value("road.repeat", True).road_input()
    assert repeated.velocity.size == 30000
    z = repeated.displacement()
    joint = int(round(20.0 / (25.0 / 3.0) / 1e-4))
    assert abs(z[joint + 1] - z[joint]) < 2e-3  # no step at the joint beyond the surface's own
    with pytest.raises(InputError, match="leaves no road"):
        case.with_value("road.track_length_m", 1e-4).road_input()


def test_events_are_enveloped_by_default_and_the_random_road_is_not():
    bump = RoadSpec(method="event", event="bump", height_m=0.01, length_m=0.05, speed_mps=10.0)
    case = Case("hfm-rb", road=bump, run=RunSpec(1.0, 0.0, 1))
    assert case.enveloping.kind == "tandem-cam" and Case("hfm-rb").enveloping.kind == "none"
    felt, point = case.road_input(), case.with_value("road.enveloping", "none").road_input()
    assert felt.displacement().max() < 0.8 * point.displacement().max()
    assert felt.description["method"] == "bump" and felt.description["enveloping"].startswith("tandem cam")
