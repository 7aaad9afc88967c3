"""The parameter distributions of a global sensitivity study
(:func:`~quartercar.studies.sensitivity.sobol_sensitivity`): a TOML table per parameter (uniform, normal with an
optional truncation, lognormal), checked, and SALib's problem from them."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..case import Case
from ..errors import InputError, unknown_name_error
from ..model.parameters import SYMBOLS

__all__ = ["load_distributions", "salib_problem"]

_DISTRIBUTION_KEYS = {"uniform": ("low", "high"), "normal": ("mean", "sd"), "lognormal": ("median", "sigma")}


def load_distributions(path: str | Path) -> dict:
    """Per-parameter distributions from TOML::

    [bushing_stiffness]
    kind = "uniform"       # low, high
    low = 5e5
    high = 1e6
    [sprung_mass]
    kind = "normal"        # mean, sd; optional low, high (a truncated normal)
    mean = 300.0
    sd = 15.0
    [strut_damping]
    kind = "lognormal"     # median, sigma (of the logarithm)
    median = 2000.0
    sigma = 0.1
    """
    from ..tomlfile import read_toml

    where = str(path)
    data = read_toml(path, "distribution file")
    out = {}
    for name, spec in data.items():
        if name not in SYMBOLS:
            raise unknown_name_error("parameter", name, SYMBOLS, where)
        if not isinstance(spec, dict) or spec.get("kind") not in _DISTRIBUTION_KEYS:
            raise InputError(f"{where}: [{name}] needs kind = uniform, normal or lognormal, got {spec!r}")
        allowed = {"kind", *_DISTRIBUTION_KEYS[spec["kind"]], "low", "high"}
        for key, value in spec.items():
            if key not in allowed:
                raise unknown_name_error(f"key in [{name}]", key, allowed, where)
            if key != "kind" and (
                isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value)
            ):
                raise InputError(f"{where}: [{name}] {key} must be a finite number, got {value!r}")
        for key in _DISTRIBUTION_KEYS[spec["kind"]]:
            if key not in spec:
                raise InputError(f"{where}: [{name}] kind = {spec['kind']} needs {key}")
        if "low" in spec and "high" in spec and spec["low"] >= spec["high"]:
            raise InputError(f"{where}: [{name}] low = {spec['low']:g} must be below high = {spec['high']:g}")
        if spec["kind"] == "uniform" and "low" not in spec:
            raise InputError(f"{where}: [{name}] kind = uniform needs low and high")
        for key in ("sd", "sigma"):
            if key in spec and spec[key] <= 0:
                raise InputError(f"{where}: [{name}] {key} must be > 0, got {spec[key]:g}")
        out[name] = dict(spec)
    return out


def salib_problem(case: Case, names: list[str], spread: float, distributions: dict | None) -> dict:
    """SALib's problem: each parameter uniform within ``spread`` of its value in ``case``, or as ``distributions``
    gives it (bounds, or the truncated normal's, normal's and lognormal's parameters)."""
    bounds, dists = [], []
    for name in names:
        d = (distributions or {}).get(name)
        value = getattr(case.parameters, name)
        if d is None:
            if value == 0:
                raise InputError(
                    f"{name} is 0 in '{case.parameters.name}': a spread around 0 is nothing; give it a "
                    "distribution (--distributions) or leave it out (--parameters-varied)"
                )
            bounds.append([value * (1 - spread), value * (1 + spread)])
            dists.append("unif")
        elif d["kind"] == "uniform":
            bounds.append([d["low"], d["high"]])
            dists.append("unif")
        elif d["kind"] == "normal" and ("low" in d or "high" in d):
            bounds.append([d.get("low", -np.inf), d.get("high", np.inf), d["mean"], d["sd"]])
            dists.append("truncnorm")
        elif d["kind"] == "normal":
            bounds.append([d["mean"], d["sd"]])
            dists.append("norm")
        else:
            bounds.append([math.log(d["median"]), d["sigma"]])
            dists.append("lognorm")
    return {"num_vars": len(names), "names": names, "bounds": bounds, "dists": dists}
