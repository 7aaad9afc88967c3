"""Parameter and control-rate sweeps: a base case, axes over any case key, many cases.

A sweep file (the full reference is ``docs/sweep.md``)::

    [base.model]                 # the base case: the tables of a case file
    name = "hfm-rb"              # (or, at top level: base = "case.toml", relative to the sweep file)
    [base.controller]
    kind = "lqr"
    [axes]                       # dotted paths into the scenario
    "loop.control_rate_hz" = [100, 200, 500, 1000]      # dotted keys of Case.with_value
    "model.parameters.bushing_stiffness" = { from = 2e5, to = 2e6, num = 10, scale = "log" }
    [sampling]
    method = "grid"              # | "random" | "latin-hypercube" (then samples = N, seed = 0)
    [seeds]
    count = 2                    # seeds per case: run.seed, run.seed + 1, ... (or values = [1, 7])

A top-level ``method`` says how each case's metrics are made: ``"time"`` (default: the sampled-data
simulation, one per seed), ``"auto"`` (the exact statistics of :meth:`~quartercar.case.Case.bands` wherever the
loop is linear and the road random, the simulation otherwise), ``"sampled"`` or ``"continuous"``. An exact case
has no seed to vary: its seeds give the same numbers.

A top-level ``keep_identities = true`` re-derives the dependent parameters of each case (a swept
bushing stiffness then keeps the static suspension stiffness; see
:meth:`~quartercar.model.parameters.ParameterSet.replace`); by default each swept parameter moves alone.

Each case is the base :class:`~quartercar.case.Case` with :meth:`~quartercar.case.Case.with_value`
applied per axis (``model.name`` and ``controller.kind`` first, so that the other keys apply to the
new model or kind), and every case is built, hence checked, before anything runs. A parameter file
named by the base is read relative to the sweep file and keeps its provenance. Each finished case is written at
once to ``DIR/cases/<index>-<hash>.json`` (the hash covers the case's settings), so an interrupted
sweep loses no finished case and ``resume`` runs only what is missing; the records are merged into
``DIR/results.parquet`` and ``DIR/results.csv`` (one row per case: the varied values, the seed,
every band metric, effort, status, error, runtime). A failing case is recorded with its error and
does not stop the others.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import os
import sys
import time
import traceback
import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..case import Case
from ..errors import InputError, ParameterWarning, unknown_name_error
from ..execution import imap_cases
from ..tomlfile import read_toml
from .noise import interior_noise, noise_outputs

__all__ = ["Sweep", "load_sweep", "run_sweep", "run_case", "merge_records", "SAMPLING_METHODS"]

SAMPLING_METHODS = ("grid", "random", "latin-hypercube")
_TOP = {"base", "axes", "sampling", "seeds", "keep_identities", "method"}
METHODS = ("time", "auto", "sampled", "continuous")


@dataclass(frozen=True)
class Axis:
    """One swept key: explicit values, or a range (``low``, ``high``, ``num``, ``scale``)."""

    path: str
    values: tuple | None = None
    low: float | None = None
    high: float | None = None
    num: int | None = None
    scale: str = "linear"

    def grid(self) -> list:
        if self.values is not None:
            return list(self.values)
        if self.num is None:
            raise InputError(
                f"axis '{self.path}': a grid needs num (how many values from {self.low:g} to {self.high:g})"
            )
        low, high = float(self.low or 0.0), float(self.high or 0.0)  # a range axis has both
        if self.scale == "log":
            return [float(v) for v in np.geomspace(low, high, self.num)]
        return [float(v) for v in np.linspace(low, high, self.num)]

    def at(self, u: float):
        """The value at the unit coordinate ``u`` in [0, 1) (random and Latin-hypercube sampling)."""
        if self.values is not None:
            return self.values[min(int(u * len(self.values)), len(self.values) - 1)]
        low, high = float(self.low or 0.0), float(self.high or 0.0)
        if self.scale == "log":
            return float(np.exp(np.log(low) + u * (np.log(high) - np.log(low))))
        return float(low + u * (high - low))


@dataclass(frozen=True)
class Sweep:
    """A validated sweep: the base case, the axes and the list of cases."""

    base: Case
    axes: tuple
    cases: tuple  # of (varied: dict path -> value, seed: int, Case)
    source: str
    method: str = "time"

    def case_id(self, index: int) -> str:
        varied, seed, case = self.cases[index]
        settings = {**case.to_dict(), **({"method": self.method} if self.method != "time" else {})}
        digest = hashlib.sha1(json.dumps(settings, sort_keys=True, default=str).encode()).hexdigest()[:10]
        return f"{index:06d}-{digest}"


#: Keys applied before the others: they change what the other keys refer to.
_FIRST = ("model.name", "controller.kind")


def _apply(case: Case, point: dict, keep_identities: bool = False) -> Case:
    for path in sorted(point, key=lambda p: (p not in _FIRST, _FIRST.index(p) if p in _FIRST else 0)):
        value = _plain(point[path])
        if path == "road.gd_n0":  # a level given as G_d(n0) replaces the class, and the other way round
            case = case.replace(road=case.road.replace(road_class=None, gd_n0=value))
        elif path == "road.class":
            case = case.replace(road=case.road.replace(road_class=value, gd_n0=None))
        else:
            case = case.with_value(path, value, keep_identities=keep_identities)
    return case


def _axis(path: str, spec, where: str) -> Axis:
    if isinstance(spec, list):
        if not spec:
            raise InputError(f"{where}: axis '{path}' has no values")
        return Axis(path, values=tuple(spec))
    if isinstance(spec, Mapping):
        allowed = {"from", "to", "num", "scale"}
        for key in spec:
            if key not in allowed:
                raise unknown_name_error(f"key of axis '{path}'", key, allowed, where)
        if "from" not in spec or "to" not in spec:
            raise InputError(f"{where}: axis '{path}' needs from and to (and num for a grid)")
        scale = spec.get("scale", "linear")
        if scale not in ("linear", "log"):
            raise unknown_name_error(f"scale of axis '{path}'", scale, ("linear", "log"), where)
        low, high = spec["from"], spec["to"]
        for name, v in (("from", low), ("to", high)):
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not np.isfinite(v):
                raise InputError(f"{where}: axis '{path}' {name} must be a finite number, got {v!r}")
        if scale == "log" and (low <= 0 or high <= 0):
            raise InputError(f"{where}: axis '{path}' on a log scale needs from, to > 0")
        num = spec.get("num")
        if num is not None and (isinstance(num, bool) or not isinstance(num, int) or num < 1):
            raise InputError(f"{where}: axis '{path}' num must be a whole number >= 1, got {num!r}")
        return Axis(path, low=float(low), high=float(high), num=num, scale=scale)
    raise InputError(f"{where}: axis '{path}' must be a list of values or {{ from, to, num, scale }}, got {spec!r}")


def load_sweep(source: str | Path | Mapping[str, Any]) -> Sweep:
    """Validate a sweep (TOML path or dict) and expand it into cases, each validated as a scenario."""
    if isinstance(source, Mapping):
        where, data, folder = "sweep", dict(source), Path.cwd()
    else:
        path = Path(source)
        where, folder = str(path), path.parent
        data = read_toml(path, "sweep file")
    for key in data:
        if key not in _TOP:
            raise unknown_name_error("table", key, _TOP, where)
    keep_identities = data.get("keep_identities", False)
    if not isinstance(keep_identities, bool):
        raise InputError(f"{where}: keep_identities must be true or false, got {keep_identities!r}")
    metrics_method = data.get("method", "time")
    if metrics_method not in METHODS:
        raise unknown_name_error("sweep method", str(metrics_method), METHODS, where)
    base = data.get("base", {})
    if isinstance(base, str):
        base_path = Path(base) if Path(base).is_absolute() else folder / base
        base_case = Case.from_toml(base_path)
    elif isinstance(base, Mapping):
        base_case = Case.from_dict(base, source=f"{where} [base]", base_dir=folder)
    else:
        raise InputError(f"{where}: base must be a case file name or [base.*] tables")
    axes_spec = data.get("axes", {})
    if not isinstance(axes_spec, Mapping) or not axes_spec:
        raise InputError(f'{where}: [axes] must list at least one "table.key" = [values] or {{ from, to, num }}')
    axes = tuple(_axis(p, spec, where) for p, spec in axes_spec.items())
    sampling = dict(data.get("sampling", {}))
    for key in sampling:
        if key not in ("method", "samples", "seed"):
            raise unknown_name_error("key in [sampling]", key, ("method", "samples", "seed"), where)
    method = sampling.get("method", "grid")
    if method not in SAMPLING_METHODS:
        raise unknown_name_error("sampling method", method, SAMPLING_METHODS, where)
    if method == "grid":
        points = [dict(zip([a.path for a in axes], combo)) for combo in itertools.product(*[a.grid() for a in axes])]
    else:
        n = sampling.get("samples")
        if isinstance(n, bool) or not isinstance(n, int) or n < 1:
            raise InputError(f'{where}: [sampling] method = "{method}" needs samples = N (a whole number >= 1)')
        rng_seed = int(sampling.get("seed", 0))
        if method == "random":
            unit = np.random.default_rng(rng_seed).random((n, len(axes)))
        else:
            from scipy.stats import qmc

            unit = qmc.LatinHypercube(d=len(axes), seed=rng_seed).random(n)
        points = [{a.path: a.at(u) for a, u in zip(axes, row)} for row in unit]
    seeds_spec = dict(data.get("seeds", {}))
    for key in seeds_spec:
        if key not in ("count", "values"):
            raise unknown_name_error("key in [seeds]", key, ("count", "values"), where)
    base_seed = base_case.run.seed
    if "values" in seeds_spec:
        seeds = list(seeds_spec["values"])
    else:
        count = seeds_spec.get("count", 1)
        if isinstance(count, bool) or not isinstance(count, int) or count < 1:
            raise InputError(f"{where}: [seeds] count must be a whole number >= 1, got {count!r}")
        seeds = [base_seed + i for i in range(count)]
    cases = []
    notices: set[str] = set()
    for point in points:
        for seed in seeds:
            try:
                with warnings.catch_warnings(record=True) as caught:
                    warnings.simplefilter("always")
                    case = _apply(base_case, {**point, "run.seed": seed}, keep_identities)
                notices.update(str(w.message) for w in caught)
            except InputError as exc:
                shown = ", ".join(f"{k} = {v!r}" for k, v in point.items())
                raise InputError(f"{where}: the case {shown} is not a valid scenario: {exc}") from None
            cases.append((point, seed, case))
    if notices:  # once for the sweep, not once per case
        example = sorted(notices)[0]
        warnings.warn(
            f"{len(notices)} distinct parameter warnings in the cases of {where}, e.g. {example}",
            ParameterWarning,
            stacklevel=2,
        )
    return Sweep(base_case, axes, tuple(cases), where, metrics_method)


def _plain(value):
    return value.item() if isinstance(value, np.generic) else value


def run_case(job: tuple) -> dict:
    """One case's record: its metrics by the sweep's method (top level and picklable: it runs in workers)."""
    varied, seed, case, method = job
    start = time.perf_counter()
    record = {**{f"axis {k}": v for k, v in varied.items()}, "seed": seed}
    notes: dict = {}
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            # what the case built before in this worker, it reuses; with an NTF the sound at the ear too, from the
            # same simulation
            result, noisy = None, case.noise.ntf is not None
            if method == "time":
                if noisy:
                    case = case.with_value("run.outputs", sorted({*case.outputs, *noise_outputs(case)}))
                result = case.simulate()
            stats = result.metrics() if result is not None else case.bands(method)
            record["method"] = stats.settings.get("method", method)
            if noisy:
                record.update(interior_noise(case, method, result=result).metrics())
        notes = {str(w.message): w.message for w in caught}
        record["warnings"] = "; ".join(sorted(notes))
        record.update(stats.indicators())
        record.update(
            {
                "force_rms": stats.force_rms,
                **{k: v for k, v in stats.extra.items() if isinstance(v, (int, float)) and k != "segment_s"},
            }
        )
        record["status"], record["error"] = "ok", ""
    except Exception as exc:  # a failing case is recorded, never stops the sweep
        record["status"] = "error"
        record["error"] = f"{type(exc).__name__}: {exc}" + (
            "" if isinstance(exc, InputError) else "\n" + traceback.format_exc(limit=3)
        )
    record["runtime_s"] = time.perf_counter() - start
    for message in notes.values():  # kept in the record, and said once by the parent (execution.imap_cases)
        warnings.warn(message, stacklevel=1)
    return record


def merge_records(out: Path, sweep: Sweep):
    """Merge the per-case records into ``results.parquet`` and ``results.csv``; returns the table."""
    import pandas as pd

    rows = []
    for index in range(len(sweep.cases)):
        path = out / "cases" / f"{sweep.case_id(index)}.json"
        if path.is_file():
            rows.append({"case": index, **json.loads(path.read_text())})
    table = pd.DataFrame(rows)
    for name, write in (
        ("results.parquet", lambda p: table.to_parquet(p, index=False)),
        ("results.csv", lambda p: table.to_csv(p, index=False, float_format="%.10g")),
    ):
        partial = out / f".{name}.partial"
        write(partial)
        os.replace(partial, out / name)  # atomic: a kill never leaves half a table
    return table


def run_sweep(sweep: Sweep, out: str | Path, executor=None, resume: bool = False, progress: bool | None = False):
    """Run every case not yet recorded in ``out`` (all of them unless ``resume``), then merge.

    Returns
    -------
    pandas.DataFrame
        One row per case (see the module docstring).
    """
    out = Path(out)
    cases_dir = out / "cases"
    if cases_dir.exists() and any(cases_dir.iterdir()) and not resume:
        raise InputError(f"'{out}' already holds sweep results; pass --resume to finish them or choose another --out")
    cases_dir.mkdir(parents=True, exist_ok=True)
    (out / "sweep.json").write_text(
        json.dumps(
            {
                "source": sweep.source,
                "base": sweep.base.to_dict(),
                "axes": [a.__dict__ for a in sweep.axes],
                "cases": len(sweep.cases),
            },
            indent=2,
            default=str,
        )
    )
    todo = [i for i in range(len(sweep.cases)) if not (cases_dir / f"{sweep.case_id(i)}.json").is_file()]
    bar = None
    if progress or (progress is None and sys.stderr.isatty()):
        from tqdm import tqdm

        bar = tqdm(total=len(todo), desc="sweep", unit="case", file=sys.stderr)
    for position, record in imap_cases(run_case, [(*sweep.cases[i], sweep.method) for i in todo], executor):
        target = cases_dir / f"{sweep.case_id(todo[position])}.json"
        temporary = target.with_suffix(".tmp")
        temporary.write_text(json.dumps(record, default=float))
        temporary.replace(target)  # atomic: a kill never leaves half a record
        if bar is not None:
            bar.update(1)
    if bar is not None:
        bar.close()
    return merge_records(out, sweep)
