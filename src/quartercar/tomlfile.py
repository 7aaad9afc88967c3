"""Reading TOML files with errors that name the file (parameters, scenarios and sweeps)."""

from __future__ import annotations

import sys
from pathlib import Path

from .errors import InputError

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

__all__ = ["read_toml", "tomllib"]


def read_toml(path: str | Path, what: str) -> dict:
    """The parsed TOML document at ``path``; ``what`` (e.g. "scenario file") names it in errors."""
    path = Path(path)
    if not path.is_file():
        raise InputError(f"{what} '{path}' does not exist")
    try:
        return tomllib.loads(path.read_text(encoding="utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise InputError(f"{what} '{path}' is not valid TOML: {exc}") from None
