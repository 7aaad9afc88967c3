"""Studies compose the library into the analyses an engineer runs."""

from .published import StudyResult, run_published_study

__all__ = ["StudyResult", "run_published_study"]
