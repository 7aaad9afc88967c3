"""A command's result on standard output: a frame as a table or CSV, or data as JSON (no numpy at import)."""

from __future__ import annotations

import json
import sys

__all__ = ["emit"]


def emit(data, fmt: str) -> None:
    """Print a frame as a table or CSV, or data as JSON."""
    if fmt == "json":
        from .report.output import to_jsonable

        print(json.dumps(to_jsonable(data), indent=2))
    elif fmt == "csv":
        sys.stdout.write(data.to_csv(float_format="%.10g"))
    else:
        print(data.to_string(float_format=lambda x: f"{x:.6g}", na_rep="-"))
