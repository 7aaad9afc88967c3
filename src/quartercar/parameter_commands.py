"""``quartercar parameters``: a parameter set shown (table, TOML, JSON), and ``fit-ring``, the flexible ring fitted to
a tire's measured modal frequencies and written as a parameter file."""

from __future__ import annotations

import os
import sys
from pathlib import Path

from .errors import InputError
from .printing import emit
from .specs.tire import TireSpec

__all__ = ["run"]


def run(args) -> None:
    """``quartercar parameters show|fit-ring``."""
    if args.action == "fit-ring":
        return _fit_ring(args)
    p = args.name
    if args.format == "toml":
        import tomli_w

        sys.stdout.write(tomli_w.dumps(p.to_dict()))
    elif args.format == "json":
        emit(p.to_dict(), "json")
    else:
        source = p.provenance["source"] if isinstance(p.provenance, dict) else p.provenance.source  # a car's: a table
        print(f"{p.name}: {source}")
        emit(p.to_frame(), "table")


def _base_reference(base: str, out: str | None) -> str:
    """How a written parameter file names its base so that it loads: a built-in name as it is, a file as an
    absolute path (printed) or relative to the file written (``--out``)."""
    from .model.parameter_files import BUILT_IN

    if base.lower() in BUILT_IN:
        return base.lower()
    path = Path(base).resolve()
    return str(path) if out is None else os.path.relpath(path, Path(out).resolve().parent)


def _new_file(path: str, overwrite: bool) -> Path:
    target = Path(path)
    if target.exists() and not overwrite:
        raise InputError(f"'{target}' exists; pass --overwrite to replace it")
    if target.is_dir():
        raise InputError(f"'{target}' is a folder: --out names the parameter file to write")
    if not target.parent.is_dir():
        raise InputError(f"the folder of '{target}' does not exist: make it first, or name another --out")
    return target


def _fit_ring(args) -> None:
    import pandas as pd

    from .model.parameter_files import resolve_parameters
    from .model.tire import contact_length, fit_ring, ring_fit_intervals

    base = resolve_parameters(args.base, "--base")
    tire = {
        "ring_mass": base.ring_mass,
        "radius": base.tire_radius,
        "belt_width": base.belt_width,
        "inflation_pressure": args.pressure,
        "static_stiffness": base.tire_stiffness,
        "half_angle": contact_length(base, TireSpec().contact_length)[0] / (2 * base.tire_radius),
    }
    fit = fit_ring(args.frequencies, **tire)
    intervals = ring_fit_intervals(args.frequencies, args.frequency_uncertainty, **tire)
    failed = intervals.pop("_failed")
    source = f"quartercar parameters fit-ring on '{base.name}': free-ring modes {args.frequencies} Hz"
    data = {
        "name": f"{base.name} (ring fitted)",
        "base": _base_reference(args.base, args.out),
        "provenance": {"source": source, "notes": f"largest frequency misfit {fit.residual:.3g}"},
        "parameters": fit.values,
    }
    if args.format == "toml":
        import tomli_w

        if args.out is None:
            sys.stdout.write(tomli_w.dumps(data))
        else:
            _new_file(args.out, args.overwrite).write_text(tomli_w.dumps(data), encoding="utf-8")
            print(f"parameter file written to {args.out} (base {data['base']})")
        return
    misfit = pd.DataFrame(
        {"measured_hz": fit.measured_hz, "fitted_hz": fit.fitted_hz}, index=pd.Index(sorted(fit.measured_hz), name="n")
    )
    if args.format == "json":
        records = misfit.reset_index().to_dict("records")
        uncertainty = {"frequency_uncertainty_hz": args.frequency_uncertainty, "intervals": intervals}
        emit({**data, "frequencies": records, "residual": fit.residual, **uncertainty}, "json")
        return
    print(f"ring fitted on '{base.name}' (belt mass {base.ring_mass:g} kg, radius {base.tire_radius:g} m):")
    emit(misfit, "table")
    print(f"each value with its 5-95 % interval for a frequency uncertainty of {args.frequency_uncertainty:g} Hz:")
    for key, value in fit.values.items():
        low, high = intervals[key]["interval"]
        poorly = "" if intervals[key]["identified"] else "  (poorly identified by these modes)"
        print(f"  {key} = {value:.6g}  [{low:.4g}, {high:.4g}]{poorly}")
    if failed:
        print(f"  ({100 * failed:.0f} % of the redrawn frequencies fit no ring with non-negative stiffnesses)")
    print(f"largest frequency misfit {fit.residual:.3g}; HFM-FR's contact stiffness {fit.contact_stiffness:.6g} N/m")
