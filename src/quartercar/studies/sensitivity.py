"""Which parameter drives which band: local elasticities, Sobol indices and parameter uncertainty.

Every value comes from the case's exact band statistics (:meth:`~quartercar.case.Case.bands`: the sampled-data
loop as it runs for a digital law, the continuous loop of the passive car; milliseconds a point), so the
derivatives have no sampling noise and a global study of thousands of points is affordable (``docs/model.md``,
"Sensitivity").

* **local**: the elasticity ``d ln X / d ln p`` of every metric X with respect to every parameter p the
  model uses, by central differences with the relative step :data:`STEP` (a parameter whose value is
  0 gets the absolute derivative ``dX/dp`` by a forward step instead, marked ``absolute``);
* **sobol**: first-order, total (and second-order) Sobol indices with confidence intervals from SALib
  (``SALib.sample.sobol`` and ``SALib.analyze.sobol``), parameters uniform within ``spread`` of their
  value or as a distribution file gives them; the statistics of each metric over the sample give the
  uncertainty (mean, standard deviation, 5/50/95 % quantiles).

The LFM-level totals a user knows (:data:`~quartercar.model.parameters.TOTALS`) can be varied on every model: a
total carries its HFM-level parts with it (:meth:`~quartercar.model.parameters.ParameterSet.with_total`), so on
HFM-RB the tire stiffness moves the sidewall and the contact. Every other parameter moves alone by default;
``keep_identities`` re-derives the other part of its identity so that the total stays, which near the series limit
moves that part far more than the varied one (the result's ``how`` says by how much). The LQR is redesigned for
every point unless ``fixed_gains`` keeps the nominal gains. With an NTF (``[noise] ntf``) the A-weighted RMS
pressures at the ear are metrics too.
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np

from ..case import Case
from ..errors import InputError, unknown_name_error
from ..execution import map_cases, warnings_noted
from ..model.identities import IDENTITIES, PARTS, TOTALS
from ..model.parameters import SYMBOLS, ParameterSet
from ..specs.controllers import StateFeedbackSpec
from .distributions import load_distributions, salib_problem
from .noise import interior_noise
from .sensitivity_result import STEP, SensitivityResult, elasticity, gains_setting
from .sensitivity_result import case_settings as _case_settings
from .sensitivity_result import quiet as _quiet

__all__ = [
    "run_sensitivity",
    "time_sensitivity",
    "STEP",
    "METRICS",
    "used_parameters",
    "metrics",
    "local_sensitivity",
    "sobol_sensitivity",
    "load_distributions",
    "SensitivityResult",
]

#: Metrics reported (force_rms only for controlled cases).
METRICS = (
    "body_acc 0-20",
    "susp_defl 0-20",
    "tire_load 0-20",
    "body_acc 20-50",
    "body_acc 50-500",
    "force_rms",
    "body_acc_wk_rms",
    *("pA_rms 0-500", "pA_rms 50-500", "pA_residual_rms 0-500"),  # with an NTF: the sound at the ear [Pa]
    "pA_causal_residual_rms 0-500",  # ... and after the causal canceller (the NTF's phase given)
)
_ABSOLUTE_STEP = {"kg": 0.01, "N s/m": 1.0, "N/m": 100.0}


def used_parameters(case: Case) -> list[str]:
    """The parameters that change the case's model (its matrices) when they change."""
    base = case.build_model()
    out = []
    for name in SYMBOLS:
        value = getattr(case.parameters, name)
        other = _quiet(case.parameters.replace, **{name: value * 1.1 if value else 1.0})
        try:
            model = _quiet(case.replace(parameters=other).build_model)
        except InputError:
            out.append(name)  # the change is structural (e.g. a top-mount mass): it is used
            continue
        same = all(np.array_equal(getattr(base, m), getattr(model, m)) for m in ("A", "B_u", "B_w", "C", "D_u", "D_w"))
        if not same or model.state_names != base.state_names:
            out.append(name)
    return out


def metrics(case: Case, parameters: ParameterSet | None = None) -> dict[str, float]:
    """The metrics of :data:`METRICS` of ``case`` (with other ``parameters``), exact (:meth:`Case.bands`)."""
    c = case if parameters is None else case.replace(parameters=parameters)
    stats = c.bands()
    out = {k: v for k, v in stats.indicators().items() if k in METRICS}
    if c.controller.kind != "passive":
        out["force_rms"] = stats.force_rms
    out["body_acc_wk_rms"] = stats.extra["body_acc_wk_rms"]
    if c.noise.ntf:  # a causal value needs the NTF's phase: none from a magnitude-only file (never a NaN)
        out.update({k: v for k, v in interior_noise(c).metrics().items() if k in METRICS and math.isfinite(v)})
    return out


def _perturbed(p: ParameterSet, name: str, value: float, keep: bool) -> ParameterSet:
    """``p`` with ``name`` at ``value``: a total with its parts (:meth:`ParameterSet.with_total`), any other
    value alone or, with ``keep``, with the other part of its identity re-derived."""
    if name in TOTALS:
        return _quiet(p.with_total, name, value)
    return _quiet(p.replace, keep_identities=keep, **{name: value})


def _with_values(p: ParameterSet, values: dict[str, float], keep: bool) -> ParameterSet:
    """``p`` with several values at once: the totals first, each with its parts, then the others."""
    for name in [n for n in values if n in TOTALS]:
        p = _quiet(p.with_total, name, values[name])
    others = {n: v for n, v in values.items() if n not in TOTALS}
    return _quiet(p.replace, keep_identities=keep, **others) if others else p


def how_varied(case: Case, names: list[str], keep: bool) -> dict[str, str]:
    """For each varied parameter, in words, what else moves with it."""
    used = set(used_parameters(case))
    out = {}
    p = case.parameters
    for name in names:
        parts = [part for part in PARTS.get(name, ()) if part in used]
        if name in TOTALS and parts:
            out[name] = f"with its parts {' and '.join(parts)}, scaled with it (the values the model uses)"
        elif keep and any(name in (ratio, dependent) for _, ratio, dependent, _ in IDENTITIES):
            total, other = next((t, b if name == a else a) for t, a, b, _ in IDENTITIES if name in (a, b))
            up, down = (_perturbed(p, name, getattr(p, name) * (1 + sign * STEP), True) for sign in (1, -1))
            ratio = math.log(getattr(up, other) / getattr(down, other)) / (math.log1p(STEP) - math.log1p(-STEP))
            out[name] = (
                f"keeping {total} = {getattr(p, total):g} {SYMBOLS[total][1]}: {other} re-derived, which moves "
                f"{ratio:+.3g} % per 1 % of {name}"
            )
        else:
            out[name] = "alone"
    return out


def _check_varied(case: Case, varied: list[str] | None) -> list[str]:
    """The parameters to vary: the ones given (each used by the model, or a total standing for parts it uses),
    or by default every one the model uses, a total whose parts the model uses being represented by them."""
    used = used_parameters(case)
    replaced: set[str] = set()
    if case.kind.semi_active:  # the controllable damper replaces the model's damper
        from ..model.models import DAMPERS

        replaced = {DAMPERS[case.model][1]}
        replaced |= {total for total, parts in PARTS.items() if replaced & set(parts)}
    used = [u for u in used if u not in replaced]
    stands_for = {t for t in TOTALS if t not in replaced and set(PARTS.get(t, ())) & set(used)}
    if varied is None:
        return [u for u in used if u not in stands_for]
    allowed = [u for u in SYMBOLS if u in used or u in stands_for]
    for name in varied:
        if name not in SYMBOLS:
            raise unknown_name_error("parameter", name, SYMBOLS, "--parameters-varied")
        if name not in allowed:
            raise InputError(
                f"--parameters-varied: model '{case.model}' does not use {name}; it uses {', '.join(allowed)}"
            )
    return list(varied)


def with_fixed_gains(case: Case, fixed_gains: bool) -> Case:
    """The case that is evaluated at other parameters: ``case`` itself (its law redesigned for each vehicle), or
    with ``fixed_gains`` its nominal state feedback kept as a ``state-feedback`` case (passive: itself)."""
    feedback = case.feedback() if fixed_gains else None
    if feedback is None:
        return case
    return case.replace(controller=StateFeedbackSpec(gains=feedback.to_dict()))


def _local_row(case, p, name, nominal, keep, step) -> tuple[str, dict]:
    def evaluate(value):
        return metrics(case, _perturbed(p, name, value, keep))

    return elasticity(evaluate, getattr(p, name), nominal, step, _ABSOLUTE_STEP.get(SYMBOLS[name][1], 1e-3))


def local_sensitivity(
    case: Case,
    varied: list[str] | None = None,
    keep_identities: bool = False,
    fixed_gains: bool = False,
    step: float = STEP,
) -> SensitivityResult:
    """Elasticities ``d ln X / d ln p`` (``dX/dp`` for a parameter at 0) by central (forward) differences."""
    if case.method() == "time":
        raise InputError(
            f"controller '{case.controller.kind}' has no exact statistics (a nonlinear loop): the local sensitivity "
            "needs them; use the time domain (--time-domain)"
        )
    names = _check_varied(case, varied)
    evaluated = with_fixed_gains(case, fixed_gains)
    notes: dict = {}
    with warnings_noted(notes):
        nominal = metrics(case)
        values: dict = {m: {} for m in nominal}
        kind = {}
        p = case.parameters
        for name in names:
            try:
                kind[name], row = _local_row(evaluated, p, name, nominal, keep_identities, step)
            except InputError as exc:  # e.g. a top-mount mass takes the force out of the LQR cost
                kind[name], row = f"not evaluated: {exc}", {m: float("nan") for m in nominal}
            for m in nominal:
                values[m][name] = row[m]
    settings = {
        **_case_settings(case),
        "step": step,
        "keep_identities": keep_identities,
        "gains": gains_setting(case, fixed_gains),
        "how": how_varied(case, names, keep_identities),
        "warnings": notes,  # {text: the number of runs that gave it}
    }
    return SensitivityResult("local", names, list(nominal), values, kind, nominal=nominal, settings=settings)


# -- global ------------------------------------------------------------------------------------------------------
def _evaluate(job: tuple) -> list:
    """Metrics of a block of samples (top level, picklable: runs in workers)."""
    case, names, rows, keep = job
    out: list[dict | None] = []
    for row in rows:
        try:
            out.append(metrics(case, _with_values(case.parameters, dict(zip(names, map(float, row))), keep)))
        except InputError:  # an unstable or invalid point (e.g. a negative draw): recorded as missing
            out.append(None)
    return out


def sobol_indices(problem: dict, evaluate, keys: list, samples: int, seed: int = 1, second_order: bool = True):
    """Sobol indices of each output ``keys`` of ``evaluate(x) -> [dict per row]`` on SALib's Sobol sample.

    Returns ``(y, indices)``: the outputs per key over the sample, and per key ``S1``, ``S1_conf``, ``ST``,
    ``ST_conf`` (95 % confidence half-widths) as lists in the order of ``problem["names"]``.
    """
    from SALib.analyze import sobol as analyze
    from SALib.sample import sobol as sample

    x = sample.sample(problem, samples, calc_second_order=second_order, seed=seed)
    rows = evaluate(x)
    failed = sum(r is None for r in rows)
    if failed:
        raise InputError(
            f"{failed} of {len(rows)} sample points have no stationary loop (unstable or invalid): "
            "narrow the spread or the distributions"
        )
    y = {k: np.array([r[k] for r in rows]) for k in keys}
    indices = {}
    for k in keys:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # a metric that does not move: 0 / 0 indices
            s = analyze.analyze(problem, y[k], calc_second_order=second_order, seed=seed)
        indices[k] = {key: [float(v) for v in np.nan_to_num(s[key])] for key in ("S1", "S1_conf", "ST", "ST_conf")}
    return y, indices


def sobol_sensitivity(
    case: Case,
    varied: list[str] | None = None,
    spread: float = 0.2,
    samples: int = 1024,
    seed: int = 1,
    distributions: dict | None = None,
    keep_identities: bool = False,
    fixed_gains: bool = False,
    executor=None,
    second_order: bool = True,
) -> SensitivityResult:
    """First-order and total Sobol indices (with 95 % confidence half-widths) and the metrics' uncertainty.

    ``samples`` is the base sample count N (a power of two); SALib evaluates N (2 D + 2) points
    (N (D + 2) without ``second_order``).
    """
    if case.method() == "time":
        raise InputError(f"controller '{case.controller.kind}' is a nonlinear loop: Sobol needs exact statistics")
    if isinstance(samples, bool) or not isinstance(samples, int) or samples < 2 or samples & (samples - 1):
        raise InputError(f"--samples must be a power of two (Sobol' sequences), got {samples!r}")
    if not 0 < spread < 1:
        raise InputError(f"--spread must lie between 0 and 100 %, got {spread:.0%}")
    names = _check_varied(case, varied)
    left_out = []
    if varied is None:  # a spread around 0 is nothing: by default a parameter at 0 is left out (and said)
        left_out = [n for n in names if getattr(case.parameters, n) == 0 and n not in (distributions or {})]
        names = [n for n in names if n not in left_out]
    for name in distributions or {}:
        if name not in names:
            if name not in used_parameters(case):
                raise InputError(f"the distribution of {name}: model '{case.model}' does not use it")
            names.append(name)
    problem = salib_problem(case, names, spread, distributions)
    evaluated = with_fixed_gains(case, fixed_gains)

    def evaluate(x):
        blocks = np.array_split(x, max(1, min(64, len(x) // 64)))
        jobs = [(evaluated, names, b, keep_identities) for b in blocks]
        return [r for block in map_cases(_evaluate, jobs, executor) for r in block]

    notes: dict = {}
    with warnings_noted(notes):
        nominal = metrics(case)
        y, indices = sobol_indices(problem, evaluate, list(nominal), samples, seed, second_order)
    values, conf, total, total_conf = (
        {k: dict(zip(names, indices[k][key])) for k in nominal} for key in ("S1", "S1_conf", "ST", "ST_conf")
    )
    # An index is a share of variance, >= 0: a negative estimate is sampling error around 0; clipped (and said).
    clipped = [
        {"metric": k, "parameter": n, "index": which, "estimate": table[k][n]}
        for which, table in (("S1", values), ("ST", total))
        for k in nominal
        for n in names
        if table[k][n] < 0
    ]
    for row in clipped:
        (values if row["index"] == "S1" else total)[row["metric"]][row["parameter"]] = 0.0
    uncertainty = {}
    for k in nominal:
        q05, q50, q95 = np.percentile(y[k], [5, 50, 95])
        uncertainty[k] = {
            "mean": float(y[k].mean()),
            "std": float(y[k].std(ddof=1)),
            "q05": float(q05),
            "q50": float(q50),
            "q95": float(q95),
        }
    rows = len(y[next(iter(y))])
    settings = {
        **_case_settings(case),
        "spread": spread,
        "samples": samples,
        "evaluations": rows,
        "seed": seed,
        "keep_identities": keep_identities,
        "gains": gains_setting(case, fixed_gains),
        "distributions": problem["dists"],
        "bounds": problem["bounds"],
        "left_out": {n: "its value is 0: a spread around 0 is nothing (give it a distribution)" for n in left_out},
        "clipped": clipped,
        "confidence": "95 % bootstrap confidence half-widths (SALib, 100 resamples)",
        "how": how_varied(case, names, keep_identities),
        "warnings": notes,  # {text: the number of runs that gave it}
    }
    return SensitivityResult(
        "sobol",
        names,
        list(nominal),
        values,
        {n: "sobol" for n in names},
        conf,
        total,
        total_conf,
        uncertainty,
        nominal,
        settings,
    )


# -- the sampled loop, through the sweep machinery --------------------------------------------------------------
#: Relative step of the time-domain differences: large enough to stand above what is left of the
#: estimator's scatter once both sides share the road (common random numbers), small enough to stay local.
TIME_STEP = 0.05


def time_sensitivity(
    case: Case,
    out: str | Path,
    varied: list[str] | None = None,
    step: float = TIME_STEP,
    keep_identities: bool = False,
    executor=None,
    resume: bool = False,
) -> SensitivityResult:
    """Local elasticities from the sampled-data simulation (MPC, semi-active, or any case's sampled loop).

    Each parameter is moved by ``+-step`` (relative; a forward step at 0); every run is a sweep case on the
    same road seed as the nominal one (common random numbers), with its record in ``out/cases`` so that an
    interrupted study resumes (``resume``) on the pool or Dask ``executor``.
    """
    from .sweep import Sweep, run_sweep

    names = _check_varied(case, varied)
    p = case.parameters
    points: list[tuple] = [({"nominal": 0.0}, case.run.seed, case)]
    for name in names:
        value = getattr(p, name)
        for sign in (+1, -1) if value > 0 else (+1,):
            changed = value * (1 + sign * step) if value > 0 else _ABSOLUTE_STEP.get(SYMBOLS[name][1], 1e-3)
            points.append(
                (
                    {f"model.parameters.{name}": changed},
                    case.run.seed,
                    case.replace(parameters=_perturbed(p, name, changed, keep_identities)),
                )
            )
    sweep = Sweep(case, (), tuple(points), f"sensitivity of {case.model}")
    table = run_sweep(sweep, out, executor, resume=resume)
    failed = table[table["status"] != "ok"]
    if len(failed):
        raise InputError(f"{len(failed)} of {len(table)} runs failed: {failed['error'].iloc[0]}")
    rows = iter(table.iloc[i] for i in range(1, len(table)))
    nominal = {m: float(table.iloc[0][m]) for m in METRICS if m in table.columns and np.isfinite(table.iloc[0][m])}
    values: dict = {m: {} for m in nominal}
    kind = {}
    for name in names:  # the runs come in the order they were made: +step then -step (one forward step at 0)
        kind[name], row = elasticity(
            lambda _value: next(rows), getattr(p, name), nominal, step, _ABSOLUTE_STEP.get(SYMBOLS[name][1], 1e-3)
        )
        for m in nominal:
            values[m][name] = row[m]
    settings = {
        **_case_settings(case),
        "step": step,
        "keep_identities": keep_identities,
        "gains": gains_setting(case, False),
        "method": "time (sampled loop)",
        "seed": case.run.seed,
        "duration_s": case.run.duration_s,
        "runs": len(table),
    }
    return SensitivityResult("local", names, list(nominal), values, kind, nominal=nominal, settings=settings)


def run_sensitivity(
    case: Case,
    method: str = "local",
    time_domain: bool = False,
    varied: list[str] | None = None,
    *,
    runs: str | Path | None = None,
    resume: bool = False,
    spread: float = 0.2,
    samples: int = 1024,
    seed: int = 1,
    distributions: str | Path | dict | None = None,
    keep_identities: bool = False,
    fixed_gains: bool = False,
    executor=None,
) -> SensitivityResult:
    """One entry for every sensitivity study: ``method`` "local" or "sobol" on the exact statistics (the sampled
    loop's for a digital law, :meth:`~quartercar.Case.bands`), or ``time_domain`` (and every nonlinear loop) local from
    simulations, its runs in ``runs``."""
    if method not in ("local", "sobol"):
        raise unknown_name_error("sensitivity method", str(method), ("local", "sobol"))
    if case.is_car:
        if method != "local" or time_domain or case.method() == "time":
            raise InputError(
                "the car's sensitivity is local, on its exact band values (--method local, a linear loop); Sobol "
                "indices and the time domain run on a corner"
            )
        from .car_sensitivity import car_local_sensitivity

        return car_local_sensitivity(case, varied)
    if time_domain or case.method() == "time":
        if method == "sobol":
            raise InputError("the time-domain sensitivity is local (--method local); Sobol needs exact statistics")
        if runs is None:
            raise InputError("a sampled-loop sensitivity needs a folder for its runs")
        return time_sensitivity(case, runs, varied, keep_identities=keep_identities, executor=executor, resume=resume)
    if method == "local":
        return local_sensitivity(case, varied, keep_identities, fixed_gains)
    dists = load_distributions(distributions) if isinstance(distributions, (str, Path)) else distributions
    return sobol_sensitivity(case, varied, spread, samples, seed, dists, keep_identities, fixed_gains, executor)
