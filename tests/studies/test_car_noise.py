"""The ear in the car (``quartercar.studies.car_noise``): its JSON, the limits its bounds must obey, the continuous
loop's coherence as the references' noise falls, the refusals, greedy against exhaustive selection, and the exact
spectra against a long run's Welch estimate. The canceller runs at 2 kHz where the test is not about its rate (a
quarter of the 8 kHz grid's work; its latencies are then whole half-milliseconds)."""

from __future__ import annotations

import json
import math
import warnings

import numpy as np
import pytest

from quartercar import Case, InputError
from quartercar.acoustics.ntf_matrix import EXAMPLE_CAR_NTF
from quartercar.car_case import car_spectral_function
from quartercar.cli import main
from quartercar.errors import RoadModelWarning
from quartercar.specs import LqrSpec
from quartercar.specs.noise import NoiseSpec
from quartercar.specs.run import RunSpec
from quartercar.studies import car_noise
from quartercar.studies.noise import interior_noise
from quartercar.studies.rnc import exact_grid

BANDS = ("0-20", "20-50", "50-500", "0-500")


@pytest.fixture(autouse=True)
def _quiet_road():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RoadModelWarning)  # ISO 8608's range: said by its own tests
        yield


def _noise(**given) -> NoiseSpec:
    return NoiseSpec(**{"seats": ("driver",), "ecs_references": False, "rnc_rate_hz": 2000.0, **given})


def test_the_car_s_json_holds_every_seat_band_latency_contribution_and_selection(monkeypatch):
    """``to_dict()`` is plain JSON with the keys the users' scripts read: per seat and band the level and both
    bounds, the latency table (0, 2 and 5 ms), each mount's contribution per band, the selection for n = 1 .. 4
    (exhaustive over the eight default candidates), the ECS's sensors beside them. (The circles are not doubled
    here: the keys, not the converged values, are the test's.)"""
    monkeypatch.setattr(car_noise, "MAX_MEMORY_S", car_noise.MEMORY_S)
    case = Case("hfm-rb", vehicle="car", noise=_noise(seats=(), ecs_references=True, rnc_rate_hz=None))
    found = interior_noise(case, ntf=EXAMPLE_CAR_NTF)
    data = json.loads(json.dumps(found.to_dict()))
    assert list(data["seats"]) == ["driver", "front-passenger", "rear-left", "rear-right"]
    assert found.settings["selection"] == "exhaustive" and len(found.settings["candidates"]) == 8
    for seat, row in data["seats"].items():
        for band in BANDS:
            values = row["bands"][band]
            assert all(isinstance(values[k], float) for k in ("LA_dBA", "rnc_dBA", "rnc_causal_dBA"))
            assert set(row["contributions"]) == {"fl", "fr", "rl", "rr"}
            assert all(isinstance(row["contributions"][m][band], float) for m in "fl fr rl rr".split())
        assert [r["latency_ms"] for r in row["latency_table"]] == [0.0, 2.0, 5.0]
        one_circle = exact_grid(2000.0, car_noise.MEMORY_S)[1] / 2000.0  # 16384 points at 2 kHz
        assert all(f["circle_s"] == one_circle for f in data["causal"]["factors"].values())
        assert len(row["ecs"]["references"]) == 11
        chosen = data["selection"][seat]
        assert [r["n"] for r in chosen] == [1, 2, 3, 4]
        assert all(len(r["references"]) == r["n"] and isinstance(r["rnc_causal_dBA"], float) for r in chosen)
        assert row["references"] == chosen[-1]["references"]  # the bands' set is the largest chosen
    assert found.metrics()["LA 0-500"] == data["seats"]["driver"]["bands"]["0-500"]["LA_dBA"]
    assert data["causal"]["rate_hz"] == 2000.0  # the car's default canceller


def test_the_bounds_obey_their_laws_at_every_seat():
    """The causal bound never exceeds the non-causal one (per band, per set: the excess is
    a sum of squares), the overall causal bound falls with the latency, a larger chosen set never does worse on
    the score it was chosen by, and the coherent sum of the paths differs from the incoherent one by their cross
    terms (the difference is recorded, and equals coherent less incoherent)."""
    case = Case("hfm-rb", vehicle="car", noise=_noise(rnc_rate_hz=None, seats=("driver", "rear-left")))
    found = interior_noise(case, ntf=EXAMPLE_CAR_NTF)
    for seat, row in found.seats.items():
        for band in BANDS:
            values = row["bands"][band]
            assert values["rnc_causal_dBA"] <= values["rnc_dBA"] + 1e-9
            paths = row["paths"][band]
            assert paths["cross_terms_dB"] == pytest.approx(paths["coherent_LA_dBA"] - paths["incoherent_LA_dBA"])
        causal = [r["rnc_causal_dBA"] for r in row["latency_table"]]
        assert causal == sorted(causal, reverse=True)
        chosen = found.selection[seat]
        assert all(r["rnc_causal_dBA"] <= r["rnc_dBA"] + 1e-9 for r in chosen)
        scores = [r["selection_score_dBA"] for r in chosen]
        assert scores == sorted(scores)


def test_the_continuous_loop_s_coherence_tends_to_one_as_the_noise_falls_and_the_digital_loop_s_does_not(
    monkeypatch,
):
    """Four wheel accelerometers observe the passive car's four road inputs: in the continuous loop what they
    leave at the seat is their noise, so the bound grows by 20 dB per decade of it (the residual is proportional to
    the noise's variance: to 1 %). The digital ECS's folded lines are power no reference is coherent with: its
    bound stops growing (less than 1 dB from the second decade on). (The non-causal bound is the test's: the causal
    one's circles are not doubled.)"""
    monkeypatch.setattr(car_noise, "MAX_MEMORY_S", car_noise.MEMORY_S)
    bound = {}
    for controller in (None, LqrSpec()):
        for scale in (1e-1, 1e-2, 1e-3):
            kinds = {} if controller is None else {"controller": controller}
            case = Case(
                "hfm-rb",
                vehicle="car",
                noise=_noise(references=("wheel_acc",), select_references=0, reference_noise_scale=scale),
                **kinds,
            )
            bound[controller is None, scale] = interior_noise(case, ntf=EXAMPLE_CAR_NTF).bands["0-500"]["rnc_dBA"]
    assert bound[True, 1e-2] - bound[True, 1e-1] == pytest.approx(20.0, abs=0.05)
    assert bound[True, 1e-3] - bound[True, 1e-2] == pytest.approx(20.0, abs=0.05)
    assert bound[False, 1e-3] - bound[False, 1e-2] < 1.0


def test_noiseless_rigid_body_references_are_singular_and_refused():
    """The four strut tops' body accelerations are heave, pitch and roll at four points: without noise their
    spectral matrix has rank 3 (its smallest eigenvalue under 1e-9 of its largest, rounding of a rank-3 product);
    so zero noise is refused, naming why."""
    case = Case("hfm-rb", vehicle="car")
    names = [f"{c}_body_acc" for c in ("fl", "fr", "rl", "rr")]
    spectra, _ = car_spectral_function(case, "continuous", names)
    eigenvalues = np.linalg.eigvalsh(spectra(np.array([5.0, 60.0, 300.0])))
    assert np.all(eigenvalues[:, 0] < 1e-9 * eigenvalues[:, -1])
    with pytest.raises(InputError, match="noiseless rigid-body accelerations.*singular"):
        interior_noise(case.replace(noise=_noise(reference_noise_scale=0.0)), ntf=EXAMPLE_CAR_NTF)


@pytest.mark.parametrize(
    ("noise", "message"),
    [
        (
            dict(references=("fl_wheel_ac",)),
            "unknown reference in .noise. references 'fl_wheel_ac'.*did you mean 'fl_wheel_acc'",
        ),
        (dict(seats=("drivr",)), "unknown seat 'drivr'.*did you mean 'driver'"),
        (dict(references=("wheel_acc",), reference_noise=(1e-4, 2e-4)), "reference_noise has 2 values"),
        (dict(reference_noise=(1e-4,)), r"reference_noise has 1 values for references \('wheel_acc', 'body_acc'\)"),
        (dict(references=("wheel_acc", "fl_wheel_acc")), "references name fl_wheel_acc twice"),
        (dict(references=("fl_mount_force",)), "fl_mount_force is what the seat hears, not a reference"),
        (dict(references=("fl_tire_defl",)), "fl_tire_defl has no default noise.*reference_noise"),
    ],
    ids=["reference", "seat", "noise-count", "noise-default-count", "twice", "mount-force", "no-default-noise"],
)
def test_bad_car_noise_input_says_what_is_wrong(noise, message):
    with pytest.raises(InputError, match=message):
        interior_noise(Case("hfm-rb", vehicle="car", noise=_noise(**noise)), ntf=EXAMPLE_CAR_NTF)


def test_without_an_ntf_the_car_names_its_example():
    with pytest.raises(InputError, match="synthetic example for c-class-car: .*synthetic-c-class-car.csv"):
        interior_noise(Case("hfm-rb", vehicle="car", noise=_noise()))


def test_greedy_selection_never_beats_the_exhaustive_one_and_agrees_on_one_reference(monkeypatch):
    """On the eight default candidates, forced greedy (no exhaustive search) against exhaustive: the same best
    single reference, and never a better set of any size on the score they both maximise (the exhaustive search
    sees every set the greedy one does). Where they differ is the note's."""
    case = Case("hfm-rb", vehicle="car", noise=_noise(seats=("driver", "rear-left")))
    exhaustive = interior_noise(case, ntf=EXAMPLE_CAR_NTF)
    monkeypatch.setattr(car_noise, "EXHAUSTIVE_MAX", 0)
    greedy = interior_noise(case, ntf=EXAMPLE_CAR_NTF)
    assert greedy.settings["selection"] == "greedy"
    for seat in exhaustive.selection:
        best, grown = exhaustive.selection[seat], greedy.selection[seat]
        assert grown[0]["references"] == best[0]["references"]
        for a, b in zip(best, grown):
            assert b["selection_score_dBA"] <= a["selection_score_dBA"] + 1e-12
        for smaller, larger in zip(grown, grown[1:]):
            assert set(smaller["references"]) < set(larger["references"])


def test_the_exact_spectra_meet_a_long_run_s_welch_estimate():
    """240 s of the passive car in 8 s Welch segments (72): the levels at each seat within 0.5 dB and the bound of
    the two front wheels' accelerometers within 1 dB. The segments are long because the rear's forces are the front
    road's 0.14 s later: a Welch estimate in segments of T loses about 2 x 0.14 / T of such a delayed coherence (in
    1 s segments the bound falls by 4-5 dB); here 3.5 %, and the estimate's own upward bias is K / segments
    (3 %)."""
    spec = _noise(seats=(), references=("fl_wheel_acc", "fr_wheel_acc"), select_references=0)
    case = Case("hfm-rb", vehicle="car", noise=spec, run=RunSpec(duration_s=240.0))
    exact = interior_noise(case, ntf=EXAMPLE_CAR_NTF)
    timed = interior_noise(case, "time", ntf=EXAMPLE_CAR_NTF, segment_s=8.0)
    for seat in exact.seats:
        for band in ("50-500", "0-500"):
            a, b = exact.seats[seat]["bands"][band], timed.seats[seat]["bands"][band]
            assert b["LA_dBA"] == pytest.approx(a["LA_dBA"], abs=0.5), (seat, band)
            assert b["rnc_dBA"] == pytest.approx(a["rnc_dBA"], abs=1.0), (seat, band)
            assert b["rnc_causal_dBA"] == pytest.approx(a["rnc_causal_dBA"], abs=1.0), (seat, band)
        for mount, levels in exact.seats[seat]["contributions"].items():
            assert timed.seats[seat]["contributions"][mount]["0-500"] == pytest.approx(levels["0-500"], abs=0.5)


def test_noise_vehicle_car_writes_its_report(tmp_path, capsys):
    out = tmp_path / "ear"
    main(
        [
            "noise",
            "--model",
            "hfm-rb",
            "--vehicle",
            "car",
            "--ntf",
            str(EXAMPLE_CAR_NTF),
            "--seats",
            "driver,rear-left",
            "--references",
            "fl_wheel_acc,fr_wheel_acc,rl_wheel_acc",
            "--select-references",
            "2",
            "--rnc-latency",
            "2ms",
            "--rnc-rate",
            "2000",
            "--out",
            str(out),
        ]
    )
    printed = capsys.readouterr().out
    assert "driver:" in printed and "rear-left:" in printed and "causal at 2 ms" in printed
    (label,) = json.loads((out / "noise.json").read_text())
    for name in (
        "report.html",
        "noise.json",
        "seats.csv",
        "contributions.csv",
        "selection.csv",
        f"third_octaves_{label}.csv",
        f"spectrum_{label}.csv",
        f"contributions_{label}.png",
        f"selection_{label}.png",
    ):
        assert (out / name).is_file(), name
    data = json.loads((out / "noise.json").read_text())
    (label,) = data
    assert [r["n"] for r in data[label]["selection"]["rear-left"]] == [1, 2]
    assert math.isfinite(data[label]["seats"]["driver"]["bands"]["0-500"]["rnc_causal_dBA"])


def test_a_set_s_circle_is_long_enough_that_doubling_it_again_moves_its_bound_by_less_than_the_criterion(
    monkeypatch,
):
    """The four wheel accelerometers' circle doubles from 8 s until their causal reduction settles; on a circle
    twice the one it chose, their bound at the driver, per band and at every latency, moves by less than
    :data:`~quartercar.studies.car_noise.CONVERGED_DB` (the criterion is on the whole band; a band's share moves
    less)."""
    spec = _noise(references=("wheel_acc",), select_references=0, rnc_rate_hz=None)
    found = interior_noise(Case("hfm-rb", vehicle="car", noise=spec), ntf=EXAMPLE_CAR_NTF)
    (circle,) = [f["circle_s"] for f in found.causal["factors"].values()]
    assert circle > car_noise.MEMORY_S
    monkeypatch.setattr(car_noise, "MEMORY_S", 2 * circle)
    monkeypatch.setattr(car_noise, "MAX_MEMORY_S", 2 * circle)
    longer = interior_noise(Case("hfm-rb", vehicle="car", noise=spec), ntf=EXAMPLE_CAR_NTF)
    for band in BANDS:
        a, b = found.bands[band]["rnc_causal_dBA"], longer.bands[band]["rnc_causal_dBA"]
        assert abs(a - b) < car_noise.CONVERGED_DB, band
    for a, b in zip(found.seats["driver"]["latency_table"], longer.seats["driver"]["latency_table"]):
        assert abs(a["rnc_causal_dBA"] - b["rnc_causal_dBA"]) < car_noise.CONVERGED_DB


def test_a_path_that_carries_nothing_and_a_run_too_short_for_its_references_say_so(tmp_path):
    """A path that is zero everywhere carries nothing (and would leave a seat nothing to choose by, 0/0): refused,
    naming it. A run of
    fewer Welch segments than references has a singular estimated matrix: refused, saying what to lengthen. A
    list given as a string is refused, not split into letters."""
    rows = ["seat,mount,frequency_hz,real_pa_per_n,imag_pa_per_n"]
    rows += [f"quiet,{m},{f},0,0" for m in ("fl", "fr", "rl", "rr") for f in (10, 1000)]
    (tmp_path / "quiet.csv").write_text("\n".join(rows) + "\n")
    with pytest.raises(InputError, match=r"quiet.csv \(seat quiet, mount fl\): the NTF is zero at every frequency"):
        interior_noise(Case("hfm-rb", vehicle="car", noise=_noise(seats=())), ntf=tmp_path / "quiet.csv")
    short = Case("hfm-rb", vehicle="car", noise=_noise(), run=RunSpec(duration_s=8.0))
    with pytest.raises(InputError, match="Welch segments of 4 s for 8 references.*longer .run. duration_s"):
        interior_noise(short, "time", ntf=EXAMPLE_CAR_NTF, segment_s=4.0)
    with pytest.raises(InputError, match=r"seats must be a list of names \(seats = \[\"driver\"\]\)"):
        NoiseSpec(seats="driver")


def test_a_set_shares_its_mirror_image_s_factor_only_when_their_spectra_are_the_same(monkeypatch):
    """On the symmetric car the driver's and the front passenger's best sets are mirror images, and each pair is
    factored once. The shared factor's bounds are the ones each set's own factor gives: both are Wilson's fixed
    point on the same grid (the bound does not see the factor's constant unitary freedom), stopped at a relative
    change of 1e-6 of its error: 1e-4 dB. A spectrum that differs by 1e-6 (an asymmetric car) shares nothing."""
    case = Case("hfm-rb", vehicle="car", noise=_noise(seats=()))
    shared = interior_noise(case, ntf=EXAMPLE_CAR_NTF)
    assert any("mirrored from" in f["method"] for f in shared.causal["factors"].values())
    monkeypatch.setattr(car_noise, "_mirror_twins", lambda *args: {})
    alone = interior_noise(case, ntf=EXAMPLE_CAR_NTF)
    assert not any("mirrored" in f["method"] for f in alone.causal["factors"].values())
    for seat, rows in shared.selection.items():
        for a, b in zip(rows, alone.selection[seat]):
            assert a["references"] == b["references"]
            assert a["rnc_causal_dBA"] == pytest.approx(b["rnc_causal_dBA"], abs=1e-4), (seat, a["references"])
    monkeypatch.undo()

    names = ["fl_wheel_acc", "fr_wheel_acc", "rl_body_acc", "rr_body_acc"]
    mirror = [1, 0, 3, 2]
    rng = np.random.default_rng(5)
    a = rng.normal(size=(7, 4, 4)) + 1j * rng.normal(size=(7, 4, 4))
    g = a @ np.conj(np.swapaxes(a, 1, 2))
    g = g + g[:, mirror][:, :, mirror]  # the same under left and right swapped
    sets = [(0, 1, 2), (0, 1, 3), (0, 2), (1, 3)]
    twins = car_noise._mirror_twins(sets, names, g)
    # (0, 1, 2) is fl, fr, rl: mirrored fr, fl, rr, which is (0, 1, 3) in the order 1, 0, 2
    assert twins == {(0, 1, 2): ((0, 1, 3), [1, 0, 2]), (0, 2): ((1, 3), [0, 1])}
    b, (source, order) = (0, 1, 2), twins[(0, 1, 2)]
    assert np.allclose(g[:, list(source)][:, :, list(source)][:, order][:, :, order], g[:, list(b)][:, :, list(b)])
    g[3, 2, 2] *= 1 + 1e-6
    assert car_noise._mirror_twins(sets, names, g) == {}
