"""Regression: the numbers of the study, the reproduction, the sensitivity and a sweep at quick settings are frozen.

Origin of the fixtures in ``data/`` (each written by :func:`regenerate` below from the commands it names):

* ``study_quick_reference.json``: ``quartercar study --quick --workers 1``, its ``study.json`` without the
  environment, the run times and the MPC solve times. Frozen at commit 5c1dc7b (before the ``Case``
  refactoring); regenerated when the control-rate advice became delay-aware, and again after 92a5083 (the
  newcomer's second day: the study's claims became the reproduction's own, the modal finding and the
  sensitivity's default set changed on purpose; every number of the earlier fixture that still exists was
  checked unchanged to 1e-12 before replacing it); regenerated when the exact sampled-data analysis became the
  default of every digital loop (the study's exact tables, its spectra overlays and the sensitivity of
  A-HFM-RB now describe the 1 kHz loop that runs instead of its continuous counterpart; the continuous values
  are still in the study as ``statistics_continuous``; the passive and time-domain numbers did not change); and
  again when the control-rate section became the exact dense sweep (no simulation) and the band integrals'
  tolerance 1e-8 (the exact values moved by ~1e-11 relative, the control-rate section entirely); with the
  reproduction's when its digital loops became exact; and when the exact spectra came from the plant-rate form
  (analysis/held.py; the exact band values moved by at most 3e-9 relative, inside the integrals' tolerance 1e-8,
  the sensitivity's finite differences of them by up to 1e-4 relative on elasticities below 1e-4); and when the
  parameter sets gained the tire radius (the settings' parameter tables and provenance only; no number moved);
  and when it gained the section on the road the tire feels (new keys; no earlier number moved); and when the
  flexible-ring tire (HFM-FR) came: the section on the tire above 100 Hz and the parameter sets' ring and cavity
  values and ``[tire]`` table (new keys), and the continuous Lyapunov variance solved in balanced coordinates
  (its residual on A-HFM-RB's loop fell from 5e-8 to 4e-11 relative: the variances moved by at most ~1e-9
  relative, the sensitivity's finite differences of them by up to 5e-5 relative on elasticities below 0.05); and
  when it gained the section "At the ear" (the sound at the ear through the synthetic NTF and the RNC's potential:
  new keys, no earlier number moved; regenerated once more when its Welch setting ``coherence_bias`` became
  ``coherence_bias_floor``, the name and the estimate the other sections use; and when its exact integrals were
  taken once over the pieces between all band edges instead of per band (the section's levels moved by at most
  2e-7 dB, inside the integrals' relative tolerance 1e-7 on the mean squares; no other number moved).
* ``reproduction_quick_reference.json``: ``quartercar reproduce --quick`` (``reproduction.json`` without its
  run time), frozen at the same commit, before the kinds took over their assembly (compared in
  ``tests/report/test_reproduction_report.py``, which runs that command once for its tests). Regenerated when the
  digital loops of the claims became exact (the sampled-loop statistics of every variant through the 1 kHz
  anti-aliased record instead of 20 s simulations: the verdict of active-ring-0-20 moved from reproduced, 1.21 %,
  to differs, 1.52 % against the bound 1.5 %, the earlier value being a record's scatter; J_u the expectation over
  the published record; the 100 Hz loop's peaks from the exact PSD; the continuous-loop claims unchanged), and
  with the study's for the plant-rate form, and when the choice of the tire contact joined the open choices (the
  point contact pinned; new sensitivity rows only), and when the choice of the tire above 100 Hz (rigid or
  flexible ring) joined them, with the balanced Lyapunov variance (new rows; moves of ~1e-9 relative).
* ``sensitivity_reference.json``: ``local_sensitivity`` of A-HFM-RB and P-HFM-RB and a 32-sample Sobol study of
  P-HFM-RB, same commit; A-HFM-RB regenerated with the study's fixture (exact sampled statistics), both times,
  and with it for the balanced Lyapunov variance.
* ``sweep_reference.json``: the results table of a 2 x 2 sweep (control rate x bushing stiffness with the
  identities kept, LQR with the lag), without run times, same commit. Regenerated when every record's warnings
  gained the road-model note (ISO 8608 extrapolated in 50-500 Hz at 20 m/s; no number moved), and for the
  parameter sets' ring and cavity values and the ``[tire]`` table (new columns only, if any).

Every number must agree to 1e-12 relative (same seeds). A change that alters the numbers on purpose
regenerates the fixture in its own commit and says why (``python tests/test_regression.py NAME``).
"""

import json
import math
import sys
from pathlib import Path

import pytest

from quartercar.cli import main

DATA = Path(__file__).parent / "data"
_DROP = {
    "runtime_s",
    "elapsed_s",
    "environment",
    "mpc_solves",
    "compiled_time_s",
    "loop_time_s",
    "solve_time_p50_s",
    "ntf_path",  # where the packaged NTF is installed
}


def _clean(value):
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items() if k not in _DROP}
    if isinstance(value, list):
        return [_clean(v) for v in value]
    return value


def _compare(expected, actual, path, problems):
    if isinstance(expected, dict):
        missing = set(expected) - set(actual)
        if missing:
            problems.append(f"{path}: missing keys {sorted(missing)}")
        for key in expected:
            if key in actual:
                _compare(expected[key], actual[key], f"{path}.{key}", problems)
    elif isinstance(expected, list):
        if len(expected) != len(actual):
            problems.append(f"{path}: {len(actual)} items, expected {len(expected)}")
        for i, (e, a) in enumerate(zip(expected, actual)):
            _compare(e, a, f"{path}[{i}]", problems)
    elif isinstance(expected, float) and not isinstance(expected, bool):
        if isinstance(actual, float) and math.isnan(expected) and math.isnan(actual):
            return
        if not isinstance(actual, (int, float)) or not math.isclose(expected, actual, rel_tol=1e-12, abs_tol=1e-300):
            problems.append(f"{path}: {actual!r} != {expected!r}")
    elif expected != actual:
        problems.append(f"{path}: {actual!r} != {expected!r}")


def assert_unchanged(name: str, actual) -> None:
    expected = json.loads((DATA / f"{name}_reference.json").read_text())
    problems: list[str] = []
    _compare(expected, json.loads(json.dumps(_clean(actual), default=float)), name, problems)
    assert not problems, "\n".join(problems[:20])


def study_numbers(tmp_path):
    assert main(["study", "--quick", "--workers", "1", "--figures", "none", "--out", str(tmp_path / "study")]) == 0
    return json.loads((tmp_path / "study" / "study.json").read_text())


def reproduction_numbers(tmp_path):
    out = tmp_path / "reproduction"
    assert main(["reproduce", "--quick", "--workers", "2", "--figures", "none", "--out", str(out)]) == 0
    return json.loads((out / "reproduction.json").read_text())


def sensitivity_numbers(tmp_path=None):
    from quartercar import Case
    from quartercar.specs.controllers import LqrSpec
    from quartercar.studies.sensitivity import local_sensitivity, sobol_sensitivity

    return {
        "A-HFM-RB local": local_sensitivity(Case("hfm-rb", controller=LqrSpec())).to_dict(),
        "P-HFM-RB local": local_sensitivity(Case("hfm-rb")).to_dict(),
        "P-HFM-RB sobol": sobol_sensitivity(
            Case("hfm-rb"), ["bushing_damping", "strut_damping", "hub_mass"], samples=32
        ).to_dict(),
    }


def sweep_numbers(tmp_path):
    from quartercar.studies.sweep import load_sweep, run_sweep

    sweep = load_sweep(
        {
            "base": {
                "model": {"name": "hfm-rb"},
                "controller": {"kind": "lqr"},
                "actuator": {"kind": "first-order"},
                "run": {"duration_s": 6.0},
            },
            "axes": {"loop.control_rate_hz": [500, 1000], "model.parameters.bushing_stiffness": [5e5, 1e6]},
            "keep_identities": True,
        }
    )
    table = run_sweep(sweep, tmp_path / "sweep")
    return table.drop(columns=["runtime_s"]).to_dict(orient="records")


#: fixture name -> what makes its numbers
NUMBERS = {
    "study_quick": study_numbers,
    "reproduction_quick": reproduction_numbers,
    "sensitivity": sensitivity_numbers,
    "sweep": sweep_numbers,
}


def test_quick_study_numbers_are_unchanged(tmp_path, capsys):
    assert_unchanged("study_quick", study_numbers(tmp_path))


@pytest.mark.parametrize("name", ["sensitivity", "sweep"])
def test_sensitivity_and_sweep_numbers_are_unchanged(name, tmp_path):
    assert_unchanged(name, NUMBERS[name](tmp_path))


def regenerate(name: str) -> None:
    """Write ``data/<name>_reference.json`` from the current code (run on purpose, never in the tests)."""
    import tempfile

    with tempfile.TemporaryDirectory() as folder:
        data = _clean(NUMBERS[name](Path(folder)))
    (DATA / f"{name}_reference.json").write_text(json.dumps(data, indent=1, default=float, sort_keys=True) + "\n")


if __name__ == "__main__":
    for fixture in sys.argv[1:]:
        regenerate(fixture)
