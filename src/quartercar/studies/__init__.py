"""Studies compose the library into the analyses an engineer runs (imported lazily)."""

from __future__ import annotations

from .._lazy import lazy_attributes

_LAZY = {"StudyResult": "published", "run_published_study": "published"}
__all__ = list(_LAZY)

__getattr__ = lazy_attributes(__name__, _LAZY)
