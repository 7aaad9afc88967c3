"""Explore a case in the browser (``quartercar explore``, ``Case.explore()``; docs/explore.md).

Needs the extra ``quartercar[app]`` (Panel, on a Bokeh server). The page's logic lives in modules without a web
library, each tested on its own: :mod:`.controls` (a typed value -> a new Case, or the command line's message),
:mod:`.answers` (what a case shows), :mod:`.saving` (the case file and the command line); :mod:`.worker` runs a
nonlinear loop's simulation in a process a newer change stops; :mod:`.page` and :mod:`.serve` are the web part.
"""

from .serve import explore_panel, serve

__all__ = ["explore_panel", "serve"]
