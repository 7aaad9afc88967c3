"""The reproduction report: the table first, a section per claim not reproduced, JSON and CSV, a real browser."""

import json

import pytest

from quartercar.cli import main


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduction")
    assert main(["reproduce", "--quick", "--out", str(out), "--overwrite", "--workers", "2"]) == 0
    return out


def test_table_first_and_a_section_per_claim_not_reproduced(report):
    data = json.loads((report / "reproduction.json").read_text())
    assert len(data["claims"]) == 21 and data["settings"]["control_rate_hz"] == 1000.0
    for claim in data["claims"]:
        assert {"id", "claim", "published", "model", "unit", "verdict", "explanation", "closest"} <= set(claim)
    markdown = (report / "report.md").read_text()
    assert markdown.index("## Claims") < min(
        markdown.index(f"## {c['id']}:") for c in data["claims"] if c["verdict"] != "reproduced"
    )
    for claim in data["claims"]:
        assert (f"## {claim['id']}: {claim['verdict']}" in markdown) == (claim["verdict"] != "reproduced")
    assert (report / "reproduction.csv").read_text().startswith("id,claim,published,model,verdict,source")
    assert "P-LFM" in markdown and "dX" in markdown  # the source's names


@pytest.mark.numerics  # a regression fixture: rerun under other BLAS kernels and one thread (.ci/run)
def test_the_numbers_are_unchanged(report):
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).parents[1]))
    from test_regression import assert_unchanged

    assert_unchanged("reproduction_quick", json.loads((report / "reproduction.json").read_text()))


def test_report_renders_in_a_headless_browser(report, rendered):
    check = rendered(report / "report.html")
    assert check["images"] >= 3 and check["broken"] == 0 and check["errors"] == []
