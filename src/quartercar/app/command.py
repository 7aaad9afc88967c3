"""``quartercar explore``: the flags to a starting case, then :func:`~quartercar.app.serve.serve`."""

from __future__ import annotations

from pathlib import Path

__all__ = ["run"]


def run(args) -> None:
    """The starting case of ``--case`` and ``--parameters`` (the car for a car file), its NTF, and the server."""
    from ..acoustics.ntf import load_ntf
    from ..case import Case
    from ..model.car import CarParameters
    from .serve import serve

    vehicle = "car" if isinstance(args.parameters, CarParameters) else "corner"
    if args.case:
        case = Case.from_toml(args.case)
        if args.parameters is not None:
            case = case.replace(vehicle=vehicle, parameters=args.parameters)
    else:
        case = Case("hfm-rb", args.parameters, vehicle=vehicle)
    ntf_file = args.ntf or (Path(case.base_dir or ".") / case.noise.ntf if case.noise.ntf is not None else None)
    ntf = load_ntf(ntf_file) if ntf_file is not None else None
    serve(case, ntf, port=args.port, host=args.host, browser=not args.no_browser)
