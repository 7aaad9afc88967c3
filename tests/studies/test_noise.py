"""The sound at the ear and the RNC's potential against their oracles: the mount force by hand and by Newton, a flat
NTF's level in closed form, an independent quadrature of the A-weighted level, the closed-form coherence of a noisy
reference, the Welch estimate of a long simulation, and what folded lines and switching do to the coherence."""

import math
import warnings

import numpy as np
import pytest
import scipy.integrate

from quartercar import Case, InputError
from quartercar.acoustics.coherence import multiple_coherence
from quartercar.acoustics.levels import a_weighting_gain2, third_octave_bands
from quartercar.acoustics.ntf import EXAMPLE_NTF, NoiseTransfer
from quartercar.analysis.bands import analytic_band_statistics
from quartercar.case import controller_spec
from quartercar.errors import RoadModelWarning
from quartercar.model.models import MODEL_NAMES, build_model, network_for
from quartercar.model.parameter_files import get_parameter_set
from quartercar.specs import ActuatorSpec, LoopSettings, LqrSpec, RunSpec
from quartercar.specs.noise import NoiseSpec
from quartercar.studies.noise import default_reference_noise, interior_noise

P = get_parameter_set("c-class")
FLAT = NoiseTransfer.flat(0.02)
NOISELESS = NoiseSpec(reference_noise_scale=0.0)


@pytest.fixture(autouse=True)
def _quiet_road():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RoadModelWarning)
        yield


def _lqr(**changes):
    return Case("hfm-rb", controller=LqrSpec(), actuator=ActuatorSpec("first-order"), **changes)


@pytest.mark.parametrize("name", MODEL_NAMES)
def test_the_mount_force_is_the_body_mass_times_its_acceleration(name):
    """Newton on the rigid body: everything that pushes it goes through the mount (and the actuator on it)."""
    model = build_model(name, P)
    force, acc = model.output("mount_force"), model.output("body_acc")
    for row, expected in zip(force, acc):
        assert np.allclose(row, P.sprung_mass * np.asarray(expected), rtol=1e-12, atol=1e-9)


def test_the_mount_force_of_passive_hfm_rb_is_the_bushing_force_by_hand():
    model = build_model("hfm-rb", P)
    c, _, d_w = model.output("mount_force")
    body, top = model.state_names.index("body_rel_disp"), model.state_names.index("top_mount_rel_disp")
    for f in (0.5, 3.0, 12.0, 80.0, 300.0):
        s = 2j * math.pi * f
        x = np.linalg.solve(s * np.eye(model.n_states) - model.A, model.B_w)  # states per road velocity
        relative = x[top] - x[body]  # z_0 - z_s (the road cancels)
        hand = P.bushing_stiffness * relative + P.bushing_damping * s * relative
        assert c @ x + d_w == pytest.approx(hand, rel=1e-9)


def test_the_actuator_reaches_the_body_as_the_model_routes_it():
    """LFM: the actuator pushes the body itself. HFM-RB: it acts on the massless top mount, so the bushing passes on
    the strut's force plus the actuator's; a step of force reaches the body at once by the dampers' share
    c_sb / (c_sb + c_sr)."""
    assert build_model("lfm", P).output("mount_force")[1] == 1.0
    model = build_model("hfm-rb", P)
    net = network_for("hfm-rb", P)
    strut = net.force_on("top_mount", "strut") + net.actuator_force()
    c, d_u, d_w = model.output("mount_force")
    assert np.allclose(c, strut.c, rtol=1e-12, atol=1e-6) and d_w == pytest.approx(strut.d_w, abs=1e-9)
    assert d_u == pytest.approx(strut.d_u) == pytest.approx(P.bushing_damping / (P.bushing_damping + P.strut_damping))
    loop = _lqr().system()  # the closed loop keeps the identity with the actuator's state
    assert np.allclose(
        loop.C[loop.output_names.index("mount_force")], P.sprung_mass * loop.C[loop.output_names.index("body_acc")]
    )


@pytest.mark.parametrize("case", [Case("hfm-rb"), _lqr()], ids=["passive continuous", "lqr sampled"])
def test_a_flat_ntf_gives_the_mount_force_level_in_closed_form(case):
    result = interior_noise(case, ntf=FLAT)
    method = result.settings["method"]
    if method == "sampled":
        loop = case.sampled(outputs=["mount_force"])
        rms = {band: math.sqrt(loop.band_power(["mount_force"], *edges)[0]) for band, edges in
               {"20-50": (20, 50), "50-500": (50, 500), "0-500": (0, 500)}.items()}  # fmt: skip
    else:
        indicators = {"20-50": ("mount_force",), "50-500": ("mount_force",), "0-500": ("mount_force",)}
        system, noise = case.continuous()
        stats = analytic_band_statistics(
            system, case.roughness, indicators, {"20-50": (20, 50), "50-500": (50, 500), "0-500": (0, 500)}, noise
        )
        rms = {band: stats.value(band, "mount_force") for band in indicators}
    for band, value in rms.items():
        assert result.bands[band]["LZ_dB"] == pytest.approx(20 * math.log10(0.02 * value / 20e-6), abs=0.01)
        assert result.bands[band]["mount_force_rms_N"] == pytest.approx(value, rel=1e-5)


def test_the_third_octaves_sum_to_their_span_and_the_a_level_is_an_independent_quadrature():
    case = Case("hfm-rb")
    result = interior_noise(case, ntf=FLAT)
    thirds = third_octave_bands(10.0, 500.0)
    lo, hi = thirds[0].lower, thirds[-1].upper

    def integral(weighted):
        def psd(f):
            return case.psd("mount_force", [f])[0] * 0.02**2 * (float(a_weighting_gain2(f)) if weighted else 1.0)

        points = [b.lower for b in thirds] + [11.5, 81.0, 95.0, 110.0]  # the body, hub and ring modes
        return scipy.integrate.quad(psd, lo, hi, points=sorted(points), limit=400, epsabs=0, epsrel=1e-10)[0]

    for key, weighted in (("LZ_dB", False), ("LA_dBA", True)):
        energy = sum(10 ** (row[key] / 10) for row in result.third_octaves)
        assert 10 * math.log10(energy) == pytest.approx(10 * math.log10(integral(weighted) / 20e-6**2), abs=0.01)


def test_a_noiseless_reference_of_a_linear_continuous_loop_is_coherent():
    result = interior_noise(Case("hfm-rb", noise=NOISELESS), ntf=FLAT)
    assert result.settings["method"] == "continuous"
    assert np.max(np.abs(result.coherence - 1.0)) < 1e-9
    both = interior_noise(Case("hfm-rb", noise=NOISELESS.replace(references=("wheel_acc", "body_acc"))), ntf=FLAT)
    assert np.max(np.abs(both.coherence - 1.0)) < 1e-9  # two references of one input: the pseudo-inverse
    # ... whose spectra have no factor: the causal bound is left out with a note, not an error
    assert "rnc_causal_dBA" not in both.bands["0-500"] and "no causal bound" in both.causal["note"]


def test_the_default_reference_noise_gives_the_closed_form_attenuation():
    case = Case("hfm-rb")
    result = interior_noise(case, ntf=FLAT)
    f = result.frequency_hz
    snr = case.psd("wheel_acc", f) / default_reference_noise("wheel_acc") ** 2
    closed = -10 * np.log10(1 - snr / (1 + snr))
    attenuation = result.attenuation_db()
    assert np.all(np.isfinite(attenuation))
    assert np.max(np.abs(attenuation / closed - 1)) < 1e-9
    assert default_reference_noise("wheel_acc") == pytest.approx(9.8e-3 * 9.80665 * math.sqrt(2 / 1000), rel=1e-12)


def test_the_exact_coherence_of_the_digital_loop_is_the_welch_estimate_of_a_long_simulation():
    """LQR-AD1 at 1 kHz with the default wheel accelerometer: at the Welch bins (1 s segments), 100-500 Hz, where
    the folded lines and the noise make the coherence 0.5-0.99, the band means agree within 3 standard errors plus
    the estimate's bias (1 - gamma^2)^2 / n_d."""
    case = _lqr(run=RunSpec(duration_s=300.0))
    timed = interior_noise(case, "time", ntf=FLAT)
    f = timed.frequency_hz
    exact = interior_noise(case, "sampled", ntf=FLAT, frequency_hz=f[f > 0]).coherence
    estimate = timed.coherence[f > 0]
    n_d = timed.settings["segments"] / (1 + 2 * 0.167**2)
    fp = f[f > 0]
    for f1, f2 in ((100, 200), (200, 300), (300, 500)):
        sel = (fp >= f1) & (fp <= f2)
        diff = estimate[sel] - exact[sel]
        bound = 3 * np.std(diff) / math.sqrt(sel.sum()) + np.mean((1 - exact[sel]) ** 2) / n_d
        assert abs(np.mean(diff)) < bound, (f1, f2, np.mean(diff), bound)
    assert np.mean(exact[(fp >= 300) & (fp <= 500)]) < 0.8  # the comparison is where the coherence is lost


def test_folded_lines_and_switching_lower_what_rnc_can_take_away():
    noiseless = NOISELESS
    continuous = interior_noise(_lqr(noise=noiseless), "continuous", ntf=FLAT)
    sampled = interior_noise(_lqr(noise=noiseless, loop=LoopSettings(control_rate_hz=200.0)), "sampled", ntf=FLAT)
    assert continuous.bands["50-500"]["rnc_dBA"] > 60.0  # noiseless and continuous: only rounding limits it
    assert sampled.bands["50-500"]["rnc_dBA"] < continuous.bands["50-500"]["rnc_dBA"] - 20.0
    run = RunSpec(duration_s=40.0)
    passive = interior_noise(Case("hfm-rb", run=run), "time", ntf=FLAT)
    skyhook = interior_noise(Case("hfm-rb", controller=controller_spec({"kind": "skyhook"}), run=run), ntf=FLAT)
    assert skyhook.settings["method"] == "time"
    assert skyhook.bands["50-500"]["rnc_dBA"] < passive.bands["50-500"]["rnc_dBA"] - 10.0


def test_an_lqg_s_own_sensor_noise_is_incoherent_with_the_reference():
    lqg = Case("hfm-rb", controller=controller_spec({"kind": "lqg"}), noise=NOISELESS)
    result = interior_noise(lqg, "continuous", ntf=FLAT)
    assert np.min(result.coherence) < 1 - 1e-6  # its sensor noise drives the force, and the wheel does not see it


def test_the_ntf_range_is_stated_and_outside_it_the_ntf_rolls_off():
    """Outside its file the NTF continues at 40 dB/decade (no brick wall): 0-20 Hz, which the file does not cover,
    is heard only through the roll-off, far under the covered bands, and the coverage says so."""
    result = interior_noise(Case("hfm-rb", noise=NoiseSpec(ntf=str(EXAMPLE_NTF))))
    assert result.settings["ntf"]["synthetic"] is True
    assert result.bands["0-20"]["ntf_coverage"] == 0.0
    assert result.bands["0-20"]["LA_dBA"] < result.bands["20-50"]["LA_dBA"] - 20.0
    assert result.bands["0-500"]["ntf_coverage"] == pytest.approx(0.96)
    assert result.causal["transport_delay_ms"] == pytest.approx(4.0, abs=0.3)  # made with 4 ms (not min. phase)
    metrics = result.metrics()
    assert metrics["pA_rms 0-500"] == pytest.approx(20e-6 * 10 ** (metrics["LA 0-500"] / 20), rel=1e-12)


def test_bad_references_and_a_missing_ntf_are_one_line_errors():
    with pytest.raises(InputError, match="unknown reference .*'wheel_accel'.*did you mean 'wheel_acc'"):
        NoiseSpec(references=("wheel_accel",))
    with pytest.raises(InputError, match="reference 'ring_acc' is not an output of model 'lfm'"):
        interior_noise(Case("lfm", noise=NoiseSpec(references=("ring_acc",))), ntf=FLAT)
    with pytest.raises(InputError, match="needs a noise transfer function"):
        interior_noise(Case("hfm-rb"))
    with pytest.raises(InputError, match="2 values for 1 references"):
        NoiseSpec(references=("wheel_acc",), reference_noise=(1e-3, 2e-3))
    with pytest.raises(InputError, match="reference_noise has 2 values for the references wheel_acc"):
        interior_noise(Case("hfm-rb", noise=NoiseSpec(reference_noise=(1e-3, 2e-3))), ntf=FLAT)  # the default's one
    with pytest.raises(InputError, match="does not exist"):
        interior_noise(Case("hfm-rb", noise=NoiseSpec(ntf="missing.csv")))


def test_a_case_file_names_its_ntf_beside_it(tmp_path):
    (tmp_path / "ntf.csv").write_text(EXAMPLE_NTF.read_text(encoding="utf-8"), encoding="utf-8")
    (tmp_path / "case.toml").write_text('[noise]\nntf = "ntf.csv"\nreferences = ["wheel_acc", "body_acc"]\n')
    case = Case.from_toml(tmp_path / "case.toml")
    assert case.noise.ntf == str(tmp_path / "ntf.csv")
    result = interior_noise(case)
    assert result.settings["references"] == ["wheel_acc", "body_acc"]
    assert multiple_coherence(np.eye(3)[None] + 0j, 2)[0] == 0.0  # independent signals: nothing to cancel


def test_an_unstable_loop_has_no_sound_at_the_ear_and_no_spectrum():
    from quartercar.specs.controllers import StateFeedbackSpec

    unstable = Case("hfm-rb", controller=StateFeedbackSpec(gains={"body_vel": -2e5}))
    for method in ("continuous", "sampled"):
        with pytest.raises(InputError, match="not stable|unstable"):
            interior_noise(unstable, method, ntf=FLAT)
    with pytest.raises(InputError, match="not stable"):
        unstable.psd("body_acc", [10.0], method="continuous")


def test_an_ntf_file_is_read_again_when_it_changes(tmp_path):
    path = tmp_path / "ntf.csv"
    path.write_text("frequency_hz,magnitude_pa_per_n,phase_deg\n0,0.02,0\n1000,0.02,0\n", encoding="utf-8")
    case = Case("hfm-rb", noise=NoiseSpec(ntf=str(path)))
    first = interior_noise(case).bands["50-500"]["LZ_dB"]
    assert interior_noise(case).bands["50-500"]["LZ_dB"] == first
    import os

    path.write_text("frequency_hz,magnitude_pa_per_n,phase_deg\n0,0.04,0\n1000,0.04,0\n", encoding="utf-8")
    os.utime(path, ns=(path.stat().st_atime_ns, path.stat().st_mtime_ns + 10**9))
    assert interior_noise(case).bands["50-500"]["LZ_dB"] == pytest.approx(first + 20 * math.log10(2), abs=1e-9)
