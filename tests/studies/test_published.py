"""The published study: contents, numbers equal to the library's, and output-folder safety."""

import json

import numpy as np
import pytest

from quartercar import InputError, build_model, closed_loop
from quartercar.analysis import analytic_band_statistics
from quartercar.cli import main
from quartercar.control import design_lqr
from quartercar.report import write_study
from quartercar.road.roughness import RoadRoughness
from quartercar.studies import run_published_study
from quartercar.studies.published import StudySettings


@pytest.fixture(scope="module")
def study():
    return run_published_study(settings=StudySettings().with_value("run.duration_s", 20.0))


def test_variants_and_comparisons(study):
    assert study.passive.variants == ("P-LFM", "P-HFM-RT", "P-HFM-RB")
    assert study.active.variants == ("A-LFM", "A-HFM-RT", "A-HFM-RB", "A-HFM-RB-AD1")
    assert study.passive.indicators == (
        "body_acc 0-20",
        "susp_defl 0-20",
        "tire_load 0-20",
        "body_acc 20-50",
        "body_acc 50-500",
    )
    # the rigid ring raises the 50-500 Hz body acceleration (ring resonance at ~95 Hz)
    assert study.passive.changes[0, -1] > 1.0


def test_time_domain_agrees_with_the_exact_tables_and_the_continuous_counterpart_underestimates(study):
    """Consistency only (18 s records scatter by up to ~12 % per sigma for susp_defl, whose statistical
    bandwidth is ~1 Hz; the tight agreement is tested in tests/analysis/test_sampled.py on 400 s records). The
    exact tables describe the loop that runs, so the simulation agrees with them; the 1 kHz sampled LQR with
    ideal actuator has 50-500 Hz content that its continuous counterpart lacks."""
    for exact, timed in ((study.passive, study.passive_time), (study.active, study.active_time)):
        for i, _ in enumerate(exact.variants):
            np.testing.assert_allclose(timed.values[i], exact.values[i], rtol=0.4)
    row = study.active.variants.index("A-HFM-RB")
    assert study.active.values[row, -1] > 1.2 * study.continuous["A-HFM-RB"].value("50-500", "body_acc")
    assert study.active_time.values[row, -1] == pytest.approx(study.active.values[row, -1], rel=0.1)


def test_numbers_equal_direct_computation(study):
    road = RoadRoughness.from_class("C", 20.0)
    model = build_model("hfm-rt")
    stats = analytic_band_statistics(closed_loop(model, design_lqr(model).feedback), road)
    assert study.continuous["A-HFM-RT"].value("0-20", "body_acc") == pytest.approx(
        stats.bands["0-20"]["body_acc"], rel=1e-14
    )
    from quartercar import Case
    from quartercar.specs import LqrSpec

    row = study.active.variants.index("A-HFM-RT")
    exact = Case("hfm-rt", controller=LqrSpec()).bands("sampled")
    assert study.active.values[row, 0] == pytest.approx(exact.value("0-20", "body_acc"), rel=1e-12)


def test_cli_study_writes_report(tmp_path, study):
    out = tmp_path / "results"
    assert (
        main(
            [
                "study",
                "--out",
                str(out),
                "--duration",
                "20",
                "--rates",
                "250",
                "--delays",
                "0",
                "--workers",
                "1",
            ]
        )
        == 0
    )
    for name in (
        "report.html",
        "report.md",
        "index.html",
        "study.json",
        "modal.csv",
        "modal_deviation.csv",
        "lqr_gains.csv",
        "bands_passive_exact.csv",
        "bands_active_exact.csv",
        "bands_passive_time.csv",
        "bands_active_time.csv",
        "control_effort.csv",
        "bode_passive.png",
        "radar_passive_exact.png",
        "radar_active_time.png",
        "psd_passive.png",
        "psd_active.png",
        "force_history.png",
        "parameters.toml",
        "quartercar-manifest.json",
    ):
        assert (out / name).is_file(), name
    data = json.loads((out / "study.json").read_text())
    np.testing.assert_allclose(
        [data["bands_passive_exact"]["values"]["P-HFM-RB"][i] for i in study.passive.indicators],
        study.passive.values[2],
        rtol=1e-12,
    )
    page = (out / "report.html").read_text()
    for title in (
        "Complex modal analysis",
        "Frequency response",
        "LQR gains",
        "Passive comparison",
        "Active (LQR) comparison",
        "Control effort",
        "Control-rate study",
        "Full-band design",
        "Semi-active switching and the valve",
        "The tire above 100 Hz",
        "The whole car",
        "At the ear",
        "Settings and provenance",
    ):
        assert title in page
    assert (
        page.count("data:image/png;base64,") == 18
    )  # 9 + control-rate PSDs (2) + metrics + front + switching + cam gain + the whole car + at the ear + latency
    assert main(["study", "--out", str(out), "--analytic-only"]) == 0  # a quartercar folder may be rewritten


def test_refuses_a_foreign_folder(tmp_path, study, capsys):
    (tmp_path / "thesis.tex").write_text("precious")
    with pytest.raises(InputError, match="not empty"):
        write_study(study, tmp_path)
    assert main(["study", "--out", str(tmp_path), "--analytic-only"]) == 2
    assert "--overwrite" in capsys.readouterr().err
    assert (tmp_path / "thesis.tex").read_text() == "precious"
    assert main(["study", "--out", str(tmp_path), "--overwrite", "--analytic-only"]) == 0
    assert (tmp_path / "thesis.tex").read_text() == "precious"


def test_study_with_other_vehicle_and_road(tmp_path):
    assert (
        main(
            [
                "study",
                "--out",
                str(tmp_path / "tv"),
                "--parameters",
                "test-vehicle-front",
                "--gd-n0",
                "1e-4",
                "--speed",
                "8.33",
                "--analytic-only",
            ]
        )
        == 0
    )
    data = json.loads((tmp_path / "tv" / "study.json").read_text())
    assert data["parameters"]["name"] == "test-vehicle-front"
    assert data["settings"]["road"]["gd_n0_m3"] == pytest.approx(1e-4)


def test_svg_figures_only_when_asked(tmp_path):
    out = tmp_path / "s"
    assert main(["study", "--out", str(out), "--analytic-only"]) == 0
    assert (out / "bode_passive.png").is_file() and not list(out.glob("*.svg"))
    assert main(["study", "--out", str(out), "--analytic-only", "--figures", "png,svg"]) == 0
    assert (out / "bode_passive.svg").is_file()
    assert main(["study", "--out", str(tmp_path / "t"), "--figures", "jpg"]) == 2


def test_the_key_findings_and_quartercar_reproduce_agree(study, tmp_path, capsys):
    """One source of truth: at the same record length the study's claims are the reproduction's own, with the
    same count and verdicts, and its key finding states that count."""
    from quartercar.report.findings import key_findings

    assert main(["reproduce", "--quick", "--workers", "1", "--figures", "none", "--out", str(tmp_path / "r")]) == 0
    capsys.readouterr()
    reproduced = json.loads((tmp_path / "r" / "reproduction.json").read_text())
    assert reproduced["settings"]["duration_s"] == study.reproduction.settings["duration_s"] == 20.0
    ours = {c.claim.id: c.verdict for c in study.reproduction.claims}
    assert ours == {c["id"]: c["verdict"] for c in reproduced["claims"]}
    finding = next(f for f in key_findings(study) if "published claims" in f.text)
    assert finding.numbers == {"claims": len(ours), "reproduced": sum(v == "reproduced" for v in ours.values())}
    modes = next(f for f in key_findings(study) if f.text.startswith("The body bounces"))
    claim = next(c for c in study.reproduction.claims if c.claim.id == "modes-lowfreq-deviation")
    worst = max(abs(modes.numbers[k]) for k in ("frequency_deviation_percent", "damping_ratio_deviation_percent"))
    assert worst == pytest.approx(claim.value, rel=1e-12)  # the finding cites the number the claim is judged on


def test_a_notebook_shows_the_study_as_its_exact_tables(study):
    shown = study._repr_html_()
    assert shown.count("<table") == 2 and "P-HFM-RB" in shown and "A-HFM-RB-AD1" in shown


def test_the_flexible_rings_effect_is_told_per_frequency_range(study):
    """Issue 33: HFM-FR against HFM-RB per range, exact band integrals, against a second method (the exact PSD on
    a 0.05 Hz grid, trapezoids: the cavity's 7 Hz half-power width is resolved to ~1e-4): softer below 200 Hz,
    more transmitted above, most at the cavity (200-250 Hz)."""
    from quartercar import Case
    from quartercar.report.tire_ring import tire_ring_sentence
    from quartercar.studies.tire_ring import RANGES_HZ

    told = study.tire_ring.ranges_db
    assert list(told) == list(RANGES_HZ)
    for band in ("200-250", "100-150"):
        f = np.arange(*RANGES_HZ[band], 0.05)
        rigid, flexible = (np.trapezoid(Case(m).psd("body_acc", f), f) for m in ("hfm-rb", "hfm-fr"))
        assert told[band] == pytest.approx(10 * np.log10(flexible / rigid), abs=0.05)
    assert told["100-150"] < 0 < told["200-250"] and max(told, key=told.get) == "200-250"
    assert "softens the tire below 200 Hz and transmits more above, most at 200-250 Hz" in tire_ring_sentence(
        study.tire_ring
    )
