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
  2e-7 dB, inside the integrals' relative tolerance 1e-7 on the mean squares; no other number moved); and when
  the sensitivity's settings said "none (no designed feedback)" instead of "redesigned per point" for the passive
  car (issue 32; the NTF's columns read and the warnings' counts are new keys; no number moved beyond its class's
  tolerance); and when the control-rate advice also asked the digital loop to beat the passive car (issue 32: the
  1 kHz loop of the quick study, within x1.35 of the continuous loop but above passive in 50-500 Hz, is no longer
  recommended; the recommendation rows gain their ratios to passive; no number moved); and when the contact length
  became MF-Tyre 6.1's (issue 33: 107.7 mm instead of the 185 mm chord; the road-felt section's enveloped values
  and HFM-FR's patch-mean values moved, the section gained the lengths side by side, the parameter sets'
  provenance the two coefficients; the point-contact numbers, every other section's, did not move); and when
  HFM-FR's cavity became the loaded, rolling tire's (issue 33: the load's 2.7 Hz split and the rotation's
  f_c +- 10.1 Hz at 20 m/s; HFM-FR's values in the tire section moved, the section gained the ear per
  1/3-octave and its modes the fore-aft cavity line; the parameter sets' cavity_split became cavity_split_rated
  and tire_rated_load, the ``[tire]`` table gained cavity_rolling; no HFM-RB, LFM or HFM-RT number moved); and
  when RNC's causal bound came (issue 34): the NTF rolls off at 40 dB/decade outside its file instead of ending
  (the levels of the bands it does not cover, 0-20 Hz, became finite; the covered bands' moved by the roll-off's
  share), each band and third-octave gained ``rnc_causal_dBA``, ``rnc_causal_dB`` and ``residual_causal_LA_dBA``,
  ``causality`` (the group delay) became ``causal`` with the latency table, and the LQG's continuous counterpart
  shares its wheel sensor's noise with the reference; the settings gained ``[noise]``'s new keys; and when the
  sampled LQG shares it too (issue 34, item 4: ``at_the_ear.LQG-HFM-RB-AD1`` moved, its 0-500 Hz bound from
  16.9 to 25.1 dB(A); no other number moved); and when it gained the section "The whole car" (issue 36: new
  keys ``whole_car``; every earlier number checked unchanged to 1e-12); and when the control-rate study named
  its output (``control_rate.output``, ``body_acc``, for the car's ``seat_acc``; the one new key, no number moved);
  and when the whole car's section compared the ECS with and without wheelbase preview (issue 36: the new key
  ``whole_car.preview``; the car's LQR now runs through the general digital law, its band values moved by 3e-11
  at most, the quadrature's rounding); and when ``[noise]`` gained the car's ear (issue 37: the settings' new keys
  ``seats``, ``select_references``, ``ecs_references``; ``references`` and ``rnc_rate_hz`` now default to the
  vehicle's, so the settings record them empty and absent; no number moved by more than 1e-9).
* ``reproduction_quick_reference.json``: ``quartercar reproduce --quick`` (``reproduction.json`` without its
  run time), frozen at the same commit, before the kinds took over their assembly (compared in
  ``tests/report/test_reproduction_report.py``, which runs that command once for its tests). Regenerated when the
  digital loops of the claims became exact (the sampled-loop statistics of every variant through the 1 kHz
  anti-aliased record instead of 20 s simulations: the verdict of active-ring-0-20 moved from reproduced, 1.21 %,
  to differs, 1.52 % against the bound 1.5 %, the earlier value being a record's scatter; J_u the expectation over
  the published record; the 100 Hz loop's peaks from the exact PSD; the continuous-loop claims unchanged), and
  with the study's for the plant-rate form, and when the choice of the tire contact joined the open choices (the
  point contact pinned; new sensitivity rows only), and when the choice of the tire above 100 Hz (rigid or
  flexible ring) joined them, with the balanced Lyapunov variance (new rows; moves of ~1e-9 relative), and when
  the contact length became MF-Tyre 6.1's (the tire-contact and flexible-ring rows moved; the chord joined the
  tire-contact choice), and when HFM-FR's cavity became the loaded, rolling tire's (the flexible-ring rows moved).
* ``sensitivity_reference.json``: ``local_sensitivity`` of A-HFM-RB and P-HFM-RB and a 32-sample Sobol study of
  P-HFM-RB, same commit; A-HFM-RB regenerated with the study's fixture (exact sampled statistics), both times,
  and with it for the balanced Lyapunov variance, and for the passive car's gains wording (issue 32).
* ``sweep_reference.json``: the results table of a 2 x 2 sweep (control rate x bushing stiffness with the
  identities kept, LQR with the lag), without run times, same commit. Regenerated when every record's warnings
  gained the road-model note (ISO 8608 extrapolated in 50-500 Hz at 20 m/s; no number moved), and for the
  parameter sets' ring and cavity values and the ``[tire]`` table (new columns only, if any).

Tolerances. A regression test checks repeatability: that the same code gives the same numbers on any IEEE-754
machine, with any BLAS kernel set (``OPENBLAS_CORETYPE``) and thread count (which change the order of sums). Its
bound is therefore what rounding and conditioning can move, never the digits of the processor that froze the
fixture, and never the solver's accuracy (which is the same on every machine). Each number belongs to one class
(``RULES`` below, first match):

* **exact statistics** (band RMS from Lyapunov solutions and exact integrals, eigenvalues, Riccati gains, the
  sampled loop's lifted statistics): ``1e-8`` relative. Rounding times conditioning, about 1e-12 here: the
  Riccati solutions move by ~1e3 times a relative perturbation of A (measured on the pareto front's LQG designs),
  and the stiffest loop's balanced Lyapunov solve leaves a relative residual of 4e-11 (HFM-FR's ring spans ten
  decades of state). Beyond rounding, the adaptive quadrature (``analysis/integrate.py``, tolerance 1e-8) may
  split a panel on one machine and not on another when an error estimate lies at its threshold; the value then
  moves by that panel's own error, below the estimate |G7 - K15| and so below 1e-8 of the integral (a band
  weighted LQG's 0-20 Hz travel moved by 5e-10 between kernel sets).
* **seeded simulations** (the ``*_time`` statistics, switching, the controllers' records, the force on the
  published road): ``1e-9`` relative. The exponential discretisation differs by kappa eps (~1e-13), and the
  stable loop accumulates each step's rounding over its slowest decay (body mode, ~5e3 plant steps): ~1e-12.
* **differences** (relative changes ``dX``, deviations, method gaps): ``2e-8 (1 + |x|)`` absolute, the error of a
  ratio of two exact values less one; in percent (a claim whose unit is ``%``: its value, its alternatives'
  models and distances), ``2e-6 (1 + |x| / 100)`` points. **Shares** (``contributions_percent``, each change as a
  percentage of the sum of their magnitudes): ``100 * 2e-8 / sum |dX|``, the change's error over that sum.
* **elasticities** by central differences (``values`` of a local sensitivity): ``1e-9 / h`` absolute with the
  relative step ``h`` (1e-4). The up and down evaluations integrate over the same panels (their breakpoints,
  the spectral peaks, move by 1e-4 of one parameter), so their difference carries rounding alone, 1e-9 of each
  value, over the step ``2 h`` in the log. Absolute, not relative: an elasticity near 0 is a difference of
  nearly equal values (they spread by ~5e-9 across kernel sets); one below 1e-5 in magnitude is zero within
  what the method repeats.
* **Sobol indices and their bootstrap intervals**: ``2e-8 (mean^2 + std^2) / std^2`` absolute per metric (from
  its ``uncertainty``): Saltelli's estimators divide products of outputs (each good to 1e-8) by the variance.
* **levels at the ear** [dB]: ``10 log10(e) * 1e-8`` absolute (~4e-8 dB). The ear's spectra are exact per
  frequency to 1e-8 relative (the lifted loop's cross-spectral matrices, kappa eps with the stiff states).
* **attainable attenuation** [dB] (``rnc_dB``, ``rnc_dBA``, ``residual_LA_dBA``): ``10 log10(e) * 1e-8 * 10^(A/10)``
  with ``A`` the record's attenuation: the residual ``(1 - gamma^2) S`` is a difference of nearly equal
  spectra, so its relative error is the spectra's times ``1 / (1 - gamma^2) = 10^(A/10)`` (2e-5 dB was seen
  between kernel sets at A = 42 dB, inside the bound of 7e-4 dB).
* **the causal bound** [dB] (``rnc_causal_dB``, ``rnc_causal_dBA``, ``residual_causal_LA_dBA``,
  ``rnc_causal_whole_band_dBA``): the same with ``A`` the record's causal attenuation: its residual is the
  non-causal one plus the grid's excess ``|(1 - P_L) G|^2``, and a relative change of the spectra moves either by
  that change of the captured power, ``10^(A/10)`` times the residual. ``factor_error`` is a rounding measure
  (~1e-14, the machine's): absolute 1e-10, what says "exact" as well as any smaller number.
* **verdicts, counts, names and texts**: exact. The one exception is a claim's verdict whose value lies within
  its number's tolerance of the rule's threshold: the test says so and accepts either side ("near the
  threshold").

Each bound is checked to fail when a number really moves: ``test_a_change_of_one_part_in_a_million_is_caught``
moves the sprung mass by 1e-6 relative (body_acc 0-20's elasticity to it is about -0.9, so it moves by ~1e-6, 100
times its tolerance). A change that alters the numbers on purpose regenerates the fixture in its own commit and
says why (``python tests/test_regression.py NAME``).
"""

import json
import math
import re
import sys
from pathlib import Path

import pytest

from quartercar.cli import main

pytestmark = pytest.mark.numerics  # rerun under other BLAS kernels and with one thread (.ci/run)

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

#: Relative repeatability of the exact statistics (the module's docstring): rounding and the quadrature's panels.
EXACT = 1e-8
#: Relative rounding of one evaluation: a seeded simulation, or each of an elasticity's two evaluations.
ROUNDING = 1e-9
#: Relative repeatability of the exact spectra per frequency, which the ear's levels and coherences integrate.
SPECTRUM = 1e-8
_DB = 10 / math.log(10)  # d(10 log10 x) / (dx / x)


def _clean(value):
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items() if k not in _DROP}
    if isinstance(value, list):
        return [_clean(v) for v in value]
    return value


def _at(root, keys):
    for key in keys:
        root = root[key]
    return root


def _attenuation_tol(root, keys) -> float:
    record = _at(root, keys[:-1])
    attenuation = max(abs(record.get(k, 0.0)) for k in ("rnc_dB", "rnc_dBA"))
    return _DB * SPECTRUM * 10 ** (attenuation / 10)


def _causal_tol(root, keys) -> float:
    record = _at(root, keys[:-1])
    names = ("rnc_causal_dB", "rnc_causal_dBA", "rnc_causal_whole_band_dBA")
    attenuation = max(abs(record.get(k, 0.0)) for k in names)
    return _DB * SPECTRUM * 10 ** (attenuation / 10)


def _share_tol(root, keys) -> float:
    # keys: ..., "contributions_percent", variant, indicator: that indicator's changes in every variant
    changes = _at(root, keys[:-3])["changes"]
    return 100 * 2 * EXACT / max(sum(abs(c[keys[-1]]) for c in changes.values()), 1e-300)


def _claim_tol(x, root, keys) -> float:
    """A claim in percent is a relative change, every number of its record (value, alternatives' models,
    distances) a percentage of one: the difference class in points; any other unit, an exact statistic."""
    record = _at(root, keys[: keys.index("claims") + 2])
    return 100 * 2 * EXACT * (1 + abs(x) / 100) if record.get("unit") == "%" else EXACT * abs(x)


def _elasticity_tol(root, keys) -> float:
    return ROUNDING / _at(root, keys[: keys.index("values")])["settings"]["step"]


def _sobol_tol(root, keys) -> float:
    uncertainty = _at(root, keys[:1])["uncertainty"]
    metric = next((k for k in keys if k in uncertainty), None) or _at(root, keys[:-1])["metric"]  # or a clipped one's
    u = uncertainty[metric]
    return 2 * EXACT * (u["mean"] ** 2 + u["std"] ** 2) / u["std"] ** 2


#: (pattern on the dotted path, absolute tolerance from the expected value, the fixture and the path); first match.
RULES = [
    (
        r"\.(rnc_causal_dBA?|residual_causal_LA_dBA|rnc_causal_whole_band_dBA)$",
        lambda x, root, keys: _causal_tol(root, keys),
    ),
    (r"\.factor_error$", lambda x, root, keys: 1e-10),
    (r"\.(rnc_dBA?|residual_LA_dBA)$", lambda x, root, keys: _attenuation_tol(root, keys)),
    (r"\.(LA_dBA|LZ_dB)$", lambda x, root, keys: _DB * SPECTRUM),
    (r"\.contributions_percent\.", lambda x, root, keys: _share_tol(root, keys)),
    (r"(^|\.)claims\[\d+\]\.", _claim_tol),
    (r"\.changes\.|\.deviation$|\.beside\.(dX |other )", lambda x, root, keys: 2 * EXACT * (1 + abs(x))),
    (r"^(drivers\.[^.]+|[^.]+ local)\.values\.", lambda x, root, keys: _elasticity_tol(root, keys)),
    (
        r"sobol\.(values|total|confidence|total_confidence)\.|sobol\.settings\.clipped\[\d+\]\.estimate$",
        lambda x, root, keys: _sobol_tol(root, keys),
    ),
    (
        r"^(statistics_time|bands_(passive|active)_time|switching|controllers_hfm_rb_ad1|force_road)\.",
        lambda x, root, keys: ROUNDING * abs(x),
    ),
    (r"", lambda x, root, keys: EXACT * abs(x)),  # exact statistics
]
_RULES = [(re.compile(pattern), tol) for pattern, tol in RULES]


def _dotted(keys) -> str:
    return "".join(f"[{k}]" if isinstance(k, int) else f".{k}" for k in keys).lstrip(".")


def tolerance(expected: float, root, keys: tuple) -> float:
    """The absolute tolerance of the frozen number at ``keys`` in the fixture ``root`` (its class: ``RULES``)."""
    path = _dotted(keys)
    return next(tol for pattern, tol in _RULES if pattern.search(path))(expected, root, keys)


def _verdicts_near(record: dict, tol: float) -> set[str] | None:
    """The verdicts a claim's rule gives within its value's tolerance, when they are more than one."""
    from quartercar.studies.reproduction.claims import CLAIMS
    from quartercar.studies.reproduction.verdict import verdict

    claim = next((c for c in CLAIMS if c.id == record.get("id")), None)
    if claim is None or not isinstance(record.get("value"), float):
        return None
    verdicts = {verdict(claim, record["value"] + shift)[0] for shift in (-tol, 0.0, tol)}
    return verdicts if len(verdicts) > 1 else None


def _compare(expected, actual, keys, root, problems, notes):
    path = _dotted(keys)
    if isinstance(expected, dict):
        missing = set(expected) - set(actual)
        if missing:
            problems.append(f"{path}: missing keys {sorted(missing)}")
        near = None
        if "verdict" in expected and isinstance(expected.get("value"), float):
            near = _verdicts_near(expected, tolerance(expected["value"], root, (*keys, "value")))
        for key in expected:
            if key not in actual:
                continue
            if key == "verdict" and near is not None:
                notes.append(f"{path}: near the threshold: verdict {actual[key]!r}, either of {sorted(near)} holds")
                if actual[key] not in near:
                    problems.append(f"{path}.verdict: {actual[key]!r} is none of {sorted(near)}")
                continue
            _compare(expected[key], actual[key], (*keys, key), root, problems, notes)
    elif isinstance(expected, list):
        if len(expected) != len(actual):
            problems.append(f"{path}: {len(actual)} items, expected {len(expected)}")
        for i, (e, a) in enumerate(zip(expected, actual)):
            _compare(e, a, (*keys, i), root, problems, notes)
    elif isinstance(expected, float):
        if isinstance(actual, float) and math.isnan(expected) and math.isnan(actual):
            return
        tol = tolerance(expected, root, keys)
        if not isinstance(actual, (int, float)) or not abs(actual - expected) <= tol:
            problems.append(f"{path}: {actual!r} != {expected!r} (tolerance {tol:.2g})")
    elif expected != actual:
        problems.append(f"{path}: {actual!r} != {expected!r}")


def problems_against(name: str, actual) -> list[str]:
    """What differs between the fixture ``name`` and ``actual`` beyond each number's tolerance (printed: the
    verdicts near their thresholds)."""
    expected = json.loads((DATA / f"{name}_reference.json").read_text())
    problems: list[str] = []
    notes: list[str] = []
    _compare(expected, json.loads(json.dumps(_clean(actual), default=float)), (), expected, problems, notes)
    print("\n".join(notes))
    return problems


def assert_unchanged(name: str, actual) -> None:
    problems = problems_against(name, actual)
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


def test_a_change_of_one_part_in_a_million_is_caught():
    """The tolerances can fail: the sprung mass moved by 1e-6 relative moves body_acc 0-20 (elasticity about
    -0.9) by ~1e-6, which the exact class's 1e-8 sees; the unmoved mass passes."""
    from dataclasses import replace

    from quartercar import Case, get_parameter_set
    from quartercar.studies.sensitivity import metrics

    c_class = get_parameter_set("c-class")
    case = Case("hfm-rb")
    expected = json.loads((DATA / "sensitivity_reference.json").read_text())["P-HFM-RB local"]

    def problems(parameters):
        found: list[str] = []
        _compare(expected["nominal"], metrics(case, parameters), ("nominal",), expected, found, [])
        return found

    assert problems(c_class) == []
    moved = problems(replace(c_class, sprung_mass=c_class.sprung_mass * (1 + 1e-6)))
    assert any(p.startswith("nominal.body_acc 0-20:") for p in moved), moved


def regenerate(name: str) -> None:
    """Write ``data/<name>_reference.json`` from the current code (run on purpose, never in the tests)."""
    import tempfile

    with tempfile.TemporaryDirectory() as folder:
        data = _clean(NUMBERS[name](Path(folder)))
    (DATA / f"{name}_reference.json").write_text(json.dumps(data, indent=1, default=float, sort_keys=True) + "\n")


if __name__ == "__main__":
    for fixture in sys.argv[1:]:
        regenerate(fixture)
