"""The API reference's pages: one per public package, every name of its ``__all__`` (written before each build by
``docs/conf.py``; ``tests/test_docs_site.py`` compares them with ``__all__``)."""

from __future__ import annotations

import importlib
from pathlib import Path

#: The public packages, in the order of the reference, with what each holds.
PACKAGES = {
    "quartercar": "the names most scripts need: Case, models, parameter sets, the loop",
    "quartercar.specs": "the typed tables of a case file",
    "quartercar.model": "parameter sets, the network assembler, the reference models, state space",
    "quartercar.road": "ISO 8608 roughness, random roads, events and measured profiles",
    "quartercar.control": "the controller registry, LQR design, the controller interface",
    "quartercar.analysis": "modes, frequency responses, exact band statistics, the lifted digital loop",
    "quartercar.engine": "the sampled-data loop in time",
    "quartercar.metrics": "spectra, band statistics, comparisons, measured records",
    "quartercar.acoustics": "A-weighting, 1/3-octaves, noise transfer functions, RNC coherence",
    "quartercar.studies": "the analyses an engineer runs, each on a base Case",
    "quartercar.execution": "process pools and Dask clusters for many cases",
    "quartercar.studies.reproduction": "the published results claim by claim",
    "quartercar.plotting": "figures for reports",
    "quartercar.report": "reports and output folders",
}


def public_names(package: str) -> list[str]:
    """``__all__`` of a package, without dunder names (``__version__``)."""
    return [name for name in importlib.import_module(package).__all__ if not name.startswith("__")]


def home(package: str, name: str) -> str:
    """The package whose page documents a class: of the packages that export it, the one nearest the module that
    defines it (``ParameterSet``: ``quartercar.model``, though ``quartercar`` exports it too); a class documented
    twice would be two descriptions of one object."""
    obj = getattr(importlib.import_module(package), name)
    if not isinstance(obj, type):
        return package
    exporting = [p for p in PACKAGES if name in public_names(p) and getattr(importlib.import_module(p), name) is obj]
    inside = [p for p in exporting if obj.__module__ == p or obj.__module__.startswith(p + ".")]
    return max(inside or exporting, key=len)


def page(package: str) -> str:
    """The reST of a package's page: its docstring, a summary table with a page per name it is home to, and
    links to the classes it re-exports from another package."""
    title = f"``{package}``"
    names = public_names(package)
    own = [n for n in names if home(package, n) == package]
    lines = [
        title,
        "=" * len(title),
        "",
        f".. automodule:: {package}",
        "   :no-members:",
        "",
        f".. currentmodule:: {package}",
        "",
        ".. autosummary::",
        "   :toctree: generated",
        "   :nosignatures:",
        "",
        *(f"   {name}" for name in own),
        "",
    ]
    others = [n for n in names if n not in own]
    if others:
        lines += ["Also exported here:", ""]
        lines += [f"* ``{package}.{n}``: :class:`{home(package, n)}.{n}`" for n in others]
        lines.append("")
    return "\n".join(lines)


def write_api(folder: str | Path) -> list[Path]:
    """Write ``folder/<package>.rst`` for every package and ``folder/index.rst``; returns the paths."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for package in PACKAGES:
        path = folder / f"{package}.rst"
        text = page(package)
        if not path.exists() or path.read_text(encoding="utf-8") != text:  # unchanged pages keep Sphinx's cache
            path.write_text(text, encoding="utf-8")
        paths.append(path)
    index = ["API reference", "=============", "", "Every public name of every public package, with units.", ""]
    index += [f"* :doc:`{package}`: {what}" for package, what in PACKAGES.items()]
    index += ["", ".. toctree::", "   :hidden:", "", *(f"   {package}" for package in PACKAGES), ""]
    (folder / "index.rst").write_text("\n".join(index), encoding="utf-8")
    return paths
