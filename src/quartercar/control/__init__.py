"""Controllers: the interface of the sampled-data loop, the registry of kinds, design functions and laws.

Imported lazily: ``from quartercar.control import register`` does not load numpy.
"""

from __future__ import annotations

from .._lazy import lazy_attributes
from .registry import ControllerKind, get_kind, kind_names, register, unregister

_LAZY = {
    "Controller": "base",
    "PassiveController": "base",
    "StateFeedbackController": "base",
    "DEFAULT_WEIGHTS": "lqr",
    "LqrDesign": "lqr",
    "LqrWeights": "lqr",
    "design_discrete_lqr": "lqr",
    "design_lqr": "lqr",
    "lqr_gain": "lqr",
    "unified_objective": "lqr",
}

__all__ = ["ControllerKind", "register", "unregister", "get_kind", "kind_names", *_LAZY]

__getattr__ = lazy_attributes(__name__, _LAZY)
