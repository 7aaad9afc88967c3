"""The causal RNC bound of a case at the ear: what the packaged NTF's latency costs, the latency table, the bound
never above the non-causal one, the NTF's minimum phase as the worst case, several references, the grid's
convergence, the time method against the exact one, and the errors and notes of what it cannot do."""

import math

import numpy as np
import pytest

from quartercar import Case, InputError
from quartercar.acoustics.ntf import EXAMPLE_NTF, NoiseTransfer, load_ntf
from quartercar.specs import LoopSettings, RunSpec
from quartercar.specs.controllers import LqgSpec
from quartercar.specs.noise import NoiseSpec
from quartercar.studies import rnc
from quartercar.studies.noise import interior_noise

NTF = load_ntf(EXAMPLE_NTF)


def _noise(**given) -> NoiseSpec:
    return NoiseSpec(**{"latency_s": 0.01, **given})


@pytest.fixture(scope="module")
def passive():
    return interior_noise(Case("hfm-rb", noise=_noise()), ntf=NTF)


def test_ten_milliseconds_cost_the_packaged_ntf_at_least_6_dba(passive):
    """The issue's question: at 10 ms the causal bound lies far (>= 6 dB(A)) under the non-causal 47 dB(A); two
    independent computations gave 16.3-16.4 dB(A) for this case (zero or modal NTF outside 20-500 Hz)."""
    overall = passive.bands["0-500"]
    assert overall["rnc_causal_dBA"] <= overall["rnc_dBA"] - 6.0
    assert 15.0 < overall["rnc_causal_dBA"] < 18.0
    assert passive.metrics()["RNC causal 0-500"] == overall["rnc_causal_dBA"]


def test_the_latency_table_falls_and_stays_under_the_non_causal_bound(passive):
    table = passive.causal["latency_table"]
    assert [row["latency_ms"] for row in table] == list(rnc.LATENCIES_MS)
    causal = np.array([row["rnc_causal_dBA"] for row in table])
    whole = np.array([row["rnc_causal_whole_band_dBA"] for row in table])
    assert np.all(np.diff(causal) <= 0) and np.all(np.diff(whole) <= 1e-9)  # rounding of a dB difference
    assert np.all(causal <= passive.bands["0-500"]["rnc_dBA"])
    # the transport delay (3.8 ms) buys time: up to 2 ms almost nothing is lost, past it much
    assert causal[0] - causal[2] < 0.05 and causal[2] - causal[3] > 5.0


def test_per_band_and_third_octave_the_causal_bound_is_never_above_the_non_causal(passive):
    """Per frequency the causal filter's residual is the non-causal one plus ``|G - G_L|^2 >= 0``: in every band
    and third-octave (the two use the same exact non-causal residual: no tolerance beyond rounding)."""
    rows = [*passive.bands.values(), *passive.third_octaves]
    for row in rows:
        if math.isfinite(row["rnc_dBA"]):
            assert row["rnc_causal_dBA"] <= row["rnc_dBA"] + 1e-9
            assert row["rnc_causal_dB"] <= row["rnc_dB"] + 1e-9


def test_the_minimum_phase_ntf_is_the_worse_case():
    given, minimum = (
        interior_noise(Case("hfm-rb", noise=_noise(latency_s=0.002, ntf_phase=p)), ntf=NTF)
        for p in ("given", "minimum")
    )
    assert minimum.causal["transport_delay_ms"] == 0.0 and minimum.causal["ntf_phase"] == "minimum"
    assert minimum.bands["0-500"]["rnc_causal_dBA"] < given.bands["0-500"]["rnc_causal_dBA"] - 3.0
    assert minimum.bands["0-500"]["LA_dBA"] == pytest.approx(given.bands["0-500"]["LA_dBA"], abs=1e-9)  # |NTF| kept


def test_a_second_reference_never_costs(passive):
    """The filter may ignore a reference: wheel and body accelerometers attain at least the wheel's alone, to the
    grids' difference (their factor needs a 32 s circle, the wheel's 8 s: under 0.02 dB, the convergence test's)."""
    both = interior_noise(Case("hfm-rb", noise=_noise(references=("wheel_acc", "body_acc"))), ntf=NTF)
    assert both.causal["factor"].startswith("Wilson") and both.causal["factor_error"] <= rnc.FACTOR_TARGET
    for one, two in zip(passive.causal["latency_table"], both.causal["latency_table"]):
        assert two["rnc_causal_dBA"] >= one["rnc_causal_dBA"] - 0.02


def test_the_grid_has_converged(passive, monkeypatch):
    """Doubling the circle (8 s to 16 s at 8 kHz) moves the bound by under 0.02 dB: the cepstrum's aliasing and the
    bins' rectangle rule are that small."""
    monkeypatch.setattr(rnc, "MEMORY_S", 2 * rnc.MEMORY_S)
    finer = interior_noise(Case("hfm-rb", noise=_noise()), ntf=NTF)
    for coarse, fine in zip(passive.causal["latency_table"], finer.causal["latency_table"]):
        assert fine["rnc_causal_dBA"] == pytest.approx(coarse["rnc_causal_dBA"], abs=0.02)


def test_the_canceller_rate_is_stated_and_matters():
    slow = interior_noise(Case("hfm-rb", noise=_noise(rnc_rate_hz="1 kHz")), ntf=NTF)
    assert slow.causal["rate_hz"] == 1000.0 and slow.causal["grid_points"] == 8192
    fast = interior_noise(Case("hfm-rb", noise=_noise()), ntf=NTF)
    assert slow.bands["0-500"]["rnc_causal_dBA"] != pytest.approx(fast.bands["0-500"]["rnc_causal_dBA"], abs=0.1)
    with pytest.raises(InputError, match="rnc_rate_hz = 500 Hz: the canceller must sample 0-500 Hz"):
        NoiseSpec(rnc_rate_hz=500.0)


def test_the_time_method_agrees_with_the_exact_one_where_its_bias_allows():
    """Welch's coherence is biased up by ~K / segments, which caps a large non-causal attenuation; at 10 ms the
    causal residual is ~1000 times the bias and the two methods agree within 1 dB(A) (60 s, 1.2 Hz bins)."""
    case = Case("hfm-rb", noise=_noise(), run=RunSpec(duration_s=60.0))
    exact = interior_noise(case, "continuous", ntf=NTF).bands["0-500"]["rnc_causal_dBA"]
    time = interior_noise(case, "time", ntf=NTF)
    assert time.causal["rate_hz"] == pytest.approx(8000.0, abs=time.causal["grid_step_hz"])  # the nearest bin
    assert time.bands["0-500"]["rnc_causal_dBA"] == pytest.approx(exact, abs=1.0)


def test_a_digital_loop_s_folded_power_above_500_hz_is_the_canceller_s_to_weigh():
    """The sampled LQG puts power above 500 Hz (its held steps' lines); the canceller minimises its whole band,
    which is non-increasing in the latency, and says so beside the 0-500 Hz value."""
    result = interior_noise(Case("hfm-rb", controller=LqgSpec(), noise=_noise()), ntf=NTF)
    assert result.settings["method"] == "sampled"
    whole = [row["rnc_causal_whole_band_dBA"] for row in result.causal["latency_table"]]
    assert np.all(np.diff(whole) <= 1e-9)
    assert whole[0] < result.causal["latency_table"][0]["rnc_causal_dBA"]  # the lines above 500 Hz are harder


def test_a_rate_above_the_plant_step_s_is_a_clear_error():
    case = Case("hfm-rb", controller=LqgSpec(), noise=_noise(rnc_rate_hz=16000.0))
    with pytest.raises(InputError, match="above the plant step's rate 10000 Hz"):
        interior_noise(case, "sampled", ntf=NTF)
    coarse = case.replace(loop=LoopSettings(plant_step_s=2e-4), noise=_noise(), run=RunSpec(duration_s=4.0))
    result = interior_noise(coarse, "time", ntf=NTF)
    assert "latency_table" not in result.causal and "under half the canceller's 8000 Hz" in result.causal["note"]


def test_a_flat_ntf_has_no_delay_and_the_bound_is_the_mount_force_s():
    flat = NoiseTransfer.flat(0.01)
    assert flat.transport_delay_s == 0.0
    result = interior_noise(Case("hfm-rb", noise=_noise(latency_s=0.0)), ntf=flat)
    assert result.bands["0-500"]["rnc_causal_dBA"] <= result.bands["0-500"]["rnc_dBA"]


def test_a_reference_that_is_an_lqg_sensor_carries_its_noise():
    """The wheel accelerometer the LQG reads is the RNC's reference: its noise, which drives the actuator and so the
    mount force, is seen by the canceller (continuous loop). Independent noise of the same density hides that part
    of the force from it: the shared sensor attains far more."""
    case = Case("hfm-rb", controller=LqgSpec(), noise=_noise(latency_s=0.002))
    shared = interior_noise(case, "continuous", ntf=NTF)
    alone = interior_noise(case.replace(noise=_noise(latency_s=0.002, shared_sensors=False)), "continuous", ntf=NTF)
    assert shared.settings["references_sharing_lqg_noise"] == ["wheel_acc"]
    assert shared.settings["reference_noise_density"] == {"wheel_acc": 0.0}  # its noise is the LQG's
    assert alone.settings["references_sharing_lqg_noise"] == []
    assert shared.bands["0-500"]["rnc_dBA"] > alone.bands["0-500"]["rnc_dBA"] + 10.0
    from quartercar.report.noise import _shared_note

    assert "LQG (wheel_acc)" in _shared_note({"LQG": shared}) and _shared_note({"LQG": alone}) == ""  # the report


@pytest.mark.numerics  # an oracle cross-check or exact identity: rerun under other BLAS kernels (.ci/run)
def test_the_digital_lqg_s_sensor_shares_its_noise_below_the_control_nyquist_frequency():
    """In the lifted loop the LQG's samples hold the accelerometer's noise below 500 Hz (1 kHz control): the
    8 kHz reference sees it there, and the canceller attains 8 dB(A) more in 50-500 Hz than with independent noise.
    The simulation, with the samples its LQG drew continued as one noise, agrees within 0.5 dB: 8 s Welch segments
    leave 0.1 dB of resolution bias on the loop's lines (1.6 dB at 2 s, 4 dB at 1 s) and 59 segments' scatter is
    hundredths of a dB over 3600 bins."""
    case = Case("hfm-rb", controller=LqgSpec(), noise=_noise(latency_s=0.002), run=RunSpec(duration_s=240.0))
    shared = interior_noise(case, "sampled", ntf=NTF)
    alone = interior_noise(case.replace(noise=_noise(latency_s=0.002, shared_sensors=False)), "sampled", ntf=NTF)
    assert shared.settings["references_sharing_lqg_noise"] == ["wheel_acc"]
    assert shared.bands["50-500"]["rnc_dBA"] > alone.bands["50-500"]["rnc_dBA"] + 5.0
    time = interior_noise(case, "time", ntf=NTF, segment_s=8.0)
    assert time.settings["references_sharing_lqg_noise"] == ["wheel_acc"]
    for key in ("rnc_dBA", "rnc_causal_dBA"):
        assert time.bands["50-500"][key] == pytest.approx(shared.bands["50-500"][key], abs=0.5)


def test_the_bound_is_levinson_s_fir_wiener_filter_of_the_same_memory():
    """Independent: the causal FIR Wiener filter from the Toeplitz normal equations (Levinson, scipy), with the
    covariances of the same spectra and as many taps as the circle's half, leaves the residual of the canceller's
    whole band that the factor gives (1 kHz, 10 ms; the FIR's finite memory and the circle's wrap: 0.01 dB)."""
    import scipy.linalg

    from quartercar.acoustics.levels import a_weighting_response
    from quartercar.studies import noise as ear

    case = Case("hfm-rb", noise=_noise(rnc_rate_hz=1000.0))
    names, noise = ear._references(case)
    spectra, _ = ear._exact_spectra(case, "continuous", [*names, ear.TARGET])
    f, n = rnc.exact_grid(1000.0)
    matrix = ear._with_noise(spectra(f), noise)
    excess = rnc.causal_excess_of(matrix, 1, NTF, f, n, 1000.0, (0.01,))
    weight = a_weighting_response(f) * NTF(f)
    lag, taps = 10, n // 2
    r_rr = np.fft.irfft(matrix[:, 0, 0].real, n=n)[:taps]
    r_rd = np.fft.irfft(weight * matrix[:, 0, -1], n=n)[lag : lag + taps]
    w = scipy.linalg.solve_toeplitz(r_rr, r_rd)
    target = np.abs(weight) ** 2 * matrix[:, -1, -1].real
    variance = (target[0] + 2 * target[1:-1].sum() + target[-1]) / n
    assert 10 * np.log10(variance / (variance - w @ r_rd)) == pytest.approx(excess.whole_band_dba[0], abs=0.01)
