"""Studies compose the library into the analyses an engineer runs (imported lazily)."""

from __future__ import annotations

import importlib
from typing import Any

_LAZY = {"StudyResult": "published", "run_published_study": "published"}
__all__ = list(_LAZY)


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
