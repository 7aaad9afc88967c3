"""Writing results to disk: tables (CSV/JSON), figures (PNG/SVG) and an HTML page."""

from .output import OutputDirectory
from .study import write_study

__all__ = ["OutputDirectory", "write_study"]
