"""The road the tire feels: the tandem cam and the moving mean on steps, cleats and long waves, their laws for any
surface, the contact length; OpenCRG surfaces read back as written; cases and the CLI on a surface; errors."""

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from quartercar import Case, InputError, ParameterWarning
from quartercar.model.parameter_files import get_parameter_set
from quartercar.road.crg import load_crg_track
from quartercar.road.enveloping import Enveloping, RoadEnvelope, static_contact_length
from quartercar.specs import ActuatorSpec, LoopSettings, LqgSpec, LqrSpec, RoadSpec, RunSpec

DX = 1e-3
CLASS_C = get_parameter_set("c-class")
LENGTH = static_contact_length(CLASS_C)[0]
CAM = Enveloping("tandem-cam", LENGTH)
MEAN = Enveloping("moving-mean", LENGTH)


def test_the_chord_follows_from_the_static_deflection():
    """The "chord": L = 2 sqrt(2 r_0 delta), delta = (m_s + m_ta + m_tb + m_0) g / k_t: 18.5 cm for the C-class
    corner (about 1.7 times what tires have)."""
    length, delta = static_contact_length(CLASS_C)
    assert delta == pytest.approx(336.9 * 9.81 / 244000.0)
    assert length == pytest.approx(2 * np.sqrt(2 * 0.316 * delta)) and 0.17 < length < 0.2


def test_the_contact_length_is_mf_tyre_61s_by_default():
    """Issue 33: MF-Tyre 6.1's half-length a = r_0 (q_ra2 delta / r_0 + q_ra1 sqrt(delta / r_0)) with the typical
    published q_ra1 = 0.671, q_ra2 = 0.733 (Besselink, Schmeitz and Pacejka, VSD 2010): 107.7 mm on the C-class
    tire at its 13.5 mm deflection, in the 100-125 mm the issue asks; the chord and a measured length on demand."""
    from quartercar.model.tire import contact_length

    delta = static_contact_length(CLASS_C)[1]
    r = 0.316
    expected = 2 * r * (0.733 * delta / r + 0.671 * np.sqrt(delta / r))
    length, how = contact_length(CLASS_C)
    assert length == pytest.approx(expected, rel=1e-14) and how == "MF-Tyre 6.1"
    assert 0.100 < length < 0.125 and length == pytest.approx(0.1077, abs=5e-5)
    assert contact_length(CLASS_C, "chord") == (static_contact_length(CLASS_C)[0], "geometric chord")
    assert contact_length(CLASS_C, 0.11) == (0.11, "measured")


#: The study's road-felt values before MF-Tyre 6.1 became the default (study fixture at commit e1cb1ad, P-HFM-RB,
#: body acceleration 0-20, 20-50, 50-500 Hz): the chord gives them again, to the band integrals' rounding.
CHORD_BEFORE = {
    "moving-mean": (1.6606257179194432, 0.3643242438595645, 0.06327434494396009),
    "tandem-cam": (1.6736465459110956, 0.3831347793920445, 0.10725971679357098),
}


@pytest.mark.parametrize("kind", list(CHORD_BEFORE))
def test_the_chord_reproduces_the_earlier_contact_and_mf61_shortens_it(kind):
    from quartercar.specs import RoadSpec
    from quartercar.specs.tire import TireSpec

    def body(length):
        stats = Case("hfm-rb", road=RoadSpec(enveloping=kind), tire=TireSpec(contact_length=length)).bands()
        return [stats.value(b, "body_acc") for b in ("0-20", "20-50", "50-500")]

    assert body("chord") == pytest.approx(CHORD_BEFORE[kind], rel=1e-9)  # exact integrals, the same as before
    shorter = body("mf61")
    assert shorter[2] > 1.4 * CHORD_BEFORE[kind][2]  # a shorter patch filters less of 50-500 Hz (issue 33: +47 %)
    assert body("110 mm") == pytest.approx(body(0.11), rel=1e-12)


def test_the_contact_length_is_checked_and_the_road_alias_is_deprecated():
    from quartercar import InputError, ParameterWarning
    from quartercar.specs import RoadSpec
    from quartercar.specs.tire import TireSpec

    with pytest.raises(InputError, match="contact_length is mf61, chord or a length"):
        TireSpec(contact_length="oval")
    with pytest.raises(InputError, match="a tire's contact is 0-1 m long"):
        TireSpec(contact_length="2 m")
    with pytest.warns(ParameterWarning, match=r"\[road\] contact_length_m is deprecated"):
        road = RoadSpec(enveloping="moving-mean", contact_length_m=0.2)
    assert Case("hfm-rb", road=road).enveloping.contact_length_m == 0.2


def test_hfm_frs_patch_takes_the_same_contact_length():
    from quartercar.specs.tire import TireSpec

    chord, mf61 = (Case("hfm-fr", tire=TireSpec(contact_length=c)).build_model() for c in ("chord", "mf61"))
    assert not np.allclose(chord.B_w, mf61.B_w) or not np.allclose(chord.A, mf61.A)  # the patch mean moved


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
    assert (
        "profile cobbles.crg" in header and "tire contact: tandem cam (contact length 10.8 cm (MF-Tyre 6.1)" in header
    )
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
    # a 5 cm bump under MF-Tyre 6.1's 10.8 cm patch: its effective height 0.86 of the bump's (0.8 took the chord)
    assert felt.displacement().max() < 0.9 * point.displacement().max()
    assert felt.description["method"] == "bump" and felt.description["enveloping"].startswith("tandem cam")


# -- the random road: the same filtering in spatial frequency ----------------------------------------------------
class _Flat(RoadEnvelope):
    """A unit gain through the enveloped paths: they must then give the point contact's numbers."""

    def gain2(self, n):
        return np.ones_like(np.asarray(n, dtype=float))


def test_with_a_unit_gain_the_enveloped_paths_give_the_point_contact():
    """Two new evaluations against the established ones: the continuous loop's weighted quadrature against its
    partial fractions (bands 1e-10; force and W_k over 0-inf 1e-8: the quadrature's tolerance 1e-9 and the tail
    beyond 100 kHz it leaves out), and the exact sampled loop's harmonic form against the lifted
    and plant-rate forms (1e-7, PSD and cross-spectrum, LQR with 2.7 ms of delay at 250 Hz, LQG with noise)."""
    from quartercar.analysis.bands import analytic_band_statistics
    from quartercar.analysis.sampled import sampled_loop

    lqr = Case("hfm-rb", controller=LqrSpec(), actuator=ActuatorSpec("first-order"))
    flat = dataclasses.replace(lqr.roughness, envelope=_Flat("moving-mean", 1.0))
    exact, weighted = (
        analytic_band_statistics(lqr.system(), lqr.roughness),
        analytic_band_statistics(lqr.system(), flat),
    )
    for band, values in exact.bands.items():
        for name, value in values.items():
            assert weighted.value(band, name) == pytest.approx(value, rel=1e-10)
    assert weighted.force_rms == pytest.approx(exact.force_rms, rel=1e-8)
    assert weighted.extra["body_acc_wk_rms"] == pytest.approx(exact.extra["body_acc_wk_rms"], rel=1e-8)
    f = np.linspace(0.01, 4999.0, 3001)
    for case in (
        lqr.replace(loop=LoopSettings(250.0, 0.0027)),
        Case("hfm-rb", controller=LqgSpec(sensors=("body_acc", "wheel_acc")), actuator=ActuatorSpec("first-order")),
    ):
        lifted = case.sampled()
        law = case.kind.sampled(case.controller, case)
        harmonic = sampled_loop(case.plant(), law, case.loop, flat, sorted(lifted.C))
        assert harmonic.harmonic is not None
        names = ["body_acc", "tire_load", "force"]
        for ours, theirs in zip(
            (*harmonic.psd(names, f), *harmonic.cross_psd("wheel_acc", "body_acc", f)),
            (*lifted.psd(names, f), *lifted.cross_psd("wheel_acc", "body_acc", f)),
        ):
            np.testing.assert_allclose(ours, theirs, rtol=1e-7, atol=1e-12 * np.abs(theirs).max())


def test_the_moving_mean_in_frequency_is_the_moving_mean_of_a_synthesised_road():
    """The point-contact road synthesised for 200 s (20 m/s), made a surface and averaged over the contact length in
    space (Enveloping.apply), has the road-velocity band powers that G_w |high-pass|^2 sinc^2(f L / v) gives: within
    3 standard errors (16 blocks) and 3 % per band."""
    from quartercar.analysis.integrate import integrate
    from quartercar.metrics.spectra import band_power, welch_psd
    from quartercar.road.synthesis import white_velocity_road

    case = Case("hfm-rb").with_value("road.enveloping", "moving-mean")
    roughness, h, v = case.roughness, case.loop.plant_step_s, case.road.speed_mps
    point = white_velocity_road(dataclasses.replace(roughness, envelope=None), 2_000_000, h, 4)
    felt = np.diff(Enveloping("moving-mean", case.enveloping.contact_length_m).apply(point.displacement(), v * h)) / h
    w0 = roughness.cutoff_rad_s

    def model(f):
        w = 2 * np.pi * f
        return (roughness.velocity_psd * w**2 / (w**2 + w0**2) * roughness.envelope_gain2(f))[:, None]

    for f1, f2 in ((0.05, 20.0), (20.0, 50.0), (50.0, 500.0)):
        nulls = v * roughness.envelope.nulls(f1 / v, f2 / v)
        expected = integrate(model, f1, f2, nulls, 1e-10)[0]
        spectrum = welch_psd({"w": felt}, 1 / h, 5.0)
        estimate = band_power(spectrum.frequency_hz, spectrum.psd["w"], f1, f2)
        blocks = [
            band_power(*(lambda s: (s.frequency_hz, s.psd["w"]))(welch_psd({"w": b}, 1 / h, 5.0)), f1, f2)
            for b in np.array_split(felt, 16)
        ]
        assert abs(estimate - expected) <= 3 * np.std(blocks, ddof=1) / 4, (f1, estimate / expected)
        assert estimate == pytest.approx(expected, rel=0.03)


def test_the_tandem_cams_fitted_gain_is_its_time_domain_response():
    """One cam's fitted gain 1 / (1 + (n / n_c)^p) against the gain the nonlinear cam has on 400 m of a class C road
    (the estimate it is fitted to): band means within 5 % from 0.2 to 125 cycles/m (wavelengths 5 m to 8 mm)."""
    from quartercar.road.enveloping import cam_gain_estimate, fit_cam_gain

    n, estimate = cam_gain_estimate(CAM, 256e-6, 0.011)
    corner, slope = fit_cam_gain(CAM, 256e-6, 0.011)
    fitted = 1.0 / (1.0 + (n / corner) ** slope)
    for low, high in ((0.2, 2.0), (2.0, 10.0), (10.0, 30.0), (30.0, 60.0), (60.0, 125.0)):
        band = (n >= low) & (n < high)
        assert fitted[band].mean() == pytest.approx(estimate[band].mean(), rel=0.05), (low, high)
    assert 10.0 < corner < 40.0 and 1.5 < slope < 3.0


@pytest.mark.parametrize("enveloping", ["moving-mean", "tandem-cam"])
def test_the_exact_loop_on_an_enveloped_random_road_is_what_a_simulation_gives(enveloping):
    """LQR on A-HFM-RB-AD1 at 1 kHz on the enveloped class C road: the exact sampled values (harmonic form) against
    a 400 s simulation of the same road (synthesised, then filtered by the same gain), within 3 standard errors and
    3 % per band; enveloping lowers 50-500 Hz and leaves 0-20 Hz within 2 %."""
    import sys

    sys.path.insert(0, str(Path(__file__).parents[1] / "analysis"))
    from test_sampled import _block_estimates

    from quartercar.metrics.spectra import band_power, welch_psd

    base = Case("hfm-rb", controller=LqrSpec(), actuator=ActuatorSpec("first-order"))
    case = base.with_value("road.enveloping", enveloping)
    exact = case.bands()
    assert exact.settings["method"] == "sampled (exact)"
    run = case.replace(run=RunSpec(400.0, 5.0, 11)).simulate()
    x = run.steady("body_acc")
    for band, (f1, f2) in {"0-20": (0.05, 20.0), "20-50": (20.0, 50.0), "50-500": (50.0, 500.0)}.items():
        value = case.sampled().band_power(["body_acc"], f1, f2)[0]
        spectrum = welch_psd({"x": x}, run.sample_rate_hz, 5.0)
        estimate = band_power(spectrum.frequency_hz, spectrum.psd["x"], f1, f2)
        error = np.std(_block_estimates(x, run.sample_rate_hz, f1, f2), ddof=1) / 4
        assert abs(estimate - value) <= 3 * error and np.sqrt(estimate / value) == pytest.approx(1.0, abs=0.03)
    point = base.bands()
    # MF-Tyre 6.1's 10.8 cm patch filters 50-500 Hz to 0.82 of the point contact's (the 18.5 cm chord: 0.55)
    assert exact.value("50-500", "body_acc") < 0.85 * point.value("50-500", "body_acc")
    assert exact.value("0-20", "body_acc") == pytest.approx(point.value("0-20", "body_acc"), rel=0.02)


def test_where_the_road_model_stops_is_said():
    """A band beyond ISO 8608's range at the speed (2.83 cycles/m: 56.6 Hz at 20 m/s) is a RoadModelWarning naming
    the range and the band's spatial frequencies; a surface's grid likewise; the CLI prints it once."""
    from quartercar import RoadModelWarning
    from quartercar.metrics.bands import BANDS
    from quartercar.road.drive import road_model_notes

    case = Case("hfm-rb")
    (note,) = case.road_model_notes()
    assert "ISO 8608" in note and "beyond" in note and "0.011-2.83 cycles/m" in note and "50-500 Hz (2.5-25" in note
    with pytest.warns(RoadModelWarning, match="ISO 8608 defines the road spectrum"):
        case.bands()
    slow = case.with_value("road.speed_mps", 5.0).road_model_notes()[0]
    assert "the bands 0-20 Hz (0-4 cycles/m), 20-50 Hz" in slow
    assert not road_model_notes(case.road, {"0-20": (0.0, 20.0)})  # 1 cycle/m: inside
    surface = RoadSpec(method="profile", profile="x.csv", speed_mps=20.0)
    assert road_model_notes(surface, BANDS, None, 0.01) == []  # a 1 cm grid resolves 50 cycles/m: 25 is inside
    coarse = road_model_notes(surface, BANDS, None, 0.05)
    assert coarse and "grid of 5 cm resolves up to 10 cycles/m" in coarse[0]


def test_the_cli_prints_the_road_model_note_once(capsys):
    from quartercar.cli import main

    assert main(["bands", "--model", "hfm-rb", "--controller", "passive,lqr"]) == 0
    err = capsys.readouterr().err
    assert err.count("ISO 8608 defines the road spectrum") == 1 and "beyond" in err


def test_a_surfaces_own_spectrum_and_iso_class_are_shown_beside_the_result(cobbles, tmp_path, capsys):
    """The track's displacement PSD and its ISO 8608 class: a synthesised class C surface is estimated within 10 %
    (the log's bias removed); quartercar simulate prints the estimate and writes the PSD beside the result."""
    import json

    from quartercar.cli import main
    from quartercar.road.profiles import surface_spectrum

    rng, dx = np.random.default_rng(0), 0.01
    slope = rng.standard_normal(20_000) * np.sqrt((2 * np.pi * 0.1) ** 2 * 256e-6 / 2 / dx)
    estimate = surface_spectrum(np.arange(20_000) * dx, np.cumsum(slope) * dx)
    assert estimate["iso8608_class"] == "C" and estimate["gd_n0_m3"] == pytest.approx(256e-6, rel=0.1)
    assert main(["simulate", str(cobbles / "case.toml"), "--out", str(tmp_path / "run"), "--figures", "none"]) == 0
    assert "surface: G_d(n0) = " in capsys.readouterr().out
    metrics = json.loads((tmp_path / "run" / "metrics.json").read_text())
    assert metrics["surface"]["iso8608_class"] in "ABCDEFGH" and (tmp_path / "run" / "surface_psd.csv").is_file()
