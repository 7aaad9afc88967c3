"""Sphinx configuration of the quartercar site: the user guide (the Markdown pages of docs/, through MyST), the API
reference (numpydoc docstrings, a page per public package: docs/_api.py) and the gallery (sphinx-gallery runs
examples/gallery/plot_*.py and keeps their figures; an example that fails fails the build).

Build: ``pip install ".[docs]" && python -m sphinx -b html -W docs docs/_build/html``.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import _api  # noqa: E402

os.environ.setdefault("MPLBACKEND", "Agg")
_api.write_api(HERE / "api")

project = "quartercar"
author = "the quartercar developers"
copyright = "2026, the quartercar developers"
from quartercar import __version__ as release  # noqa: E402

version = release
extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
    "myst_parser",
    "sphinx_gallery.gen_gallery",
]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
templates_path = ["_templates"]
exclude_patterns = ["_build", "_templates", "gallery/*.ipynb", "gallery/*.py", "gallery/*.zip", "**/*.md5"]
html_theme = "pydata_sphinx_theme"
html_title = f"quartercar {release}"
html_theme_options = {"navigation_with_keys": False, "show_toc_level": 2}
html_static_path: list[str] = []

autosummary_generate = True
autosummary_imported_members = True
autodoc_typehints = "none"  # the numpydoc sections carry types and units
autodoc_member_order = "bysource"
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_validation_checks: set[str] = set()
# Broken cross-references fail the build (-n -W): every role must name a documented public object. Not linked, on
# purpose: other projects' objects (no network needed at build time) and private names (not documented).
nitpicky = True
nitpick_ignore_regex = [
    (r"py:.*", r"(pandas|numpy|scipy|control|time|dask|matplotlib|osqp|SALib|concurrent)(\..*)?"),
    (r"py:.*", r".*\._\w+"),
]
myst_heading_anchors = 3
myst_enable_extensions = ["dollarmath"]
suppress_warnings = ["myst.header"]

sphinx_gallery_conf = {
    "examples_dirs": str(HERE.parent / "examples" / "gallery"),
    "gallery_dirs": "gallery",
    "filename_pattern": r"/plot_",
    "download_all_examples": False,
    "remove_config_comments": True,
    "within_subsection_order": "FileNameSortKey",
    "abort_on_example_error": False,  # every example runs; any failure fails the build at the end
    "image_scrapers": ("matplotlib",),
    # each API page lists the examples that use its object (a runnable example beside every name they use)
    "backreferences_dir": "api/backrefs",
    "doc_module": ("quartercar",),
    "matplotlib_animations": False,
}
