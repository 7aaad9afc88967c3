"""Writing results to disk: tables (CSV/JSON), figures (PNG/SVG) and an HTML page (imported lazily)."""

from __future__ import annotations

from .._lazy import lazy_attributes

_LAZY = {"OutputDirectory": "output", "write_study": "study"}
__all__ = list(_LAZY)

__getattr__ = lazy_attributes(__name__, _LAZY)
