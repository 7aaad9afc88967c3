"""Writing results to disk: tables (CSV/JSON), figures (PNG/SVG) and an HTML page (imported lazily)."""

from __future__ import annotations

import importlib
from typing import Any

_LAZY = {"OutputDirectory": "output", "write_study": "study"}
__all__ = list(_LAZY)


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
