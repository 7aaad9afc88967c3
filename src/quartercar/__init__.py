"""quartercar: full-band (0-500 Hz) quarter-vehicle analysis of electronically controlled suspensions.

Imported lazily: ``import quartercar`` is cheap, each name loads its module on first use.
"""

from __future__ import annotations

import importlib
from typing import Any

__version__ = "0.1.0"

_LAZY = {
    "InputError": "errors",
    "ParameterWarning": "errors",
    "ParameterSet": "parameters",
    "get_parameter_set": "parameters",
    "load_parameters": "parameters",
    "save_parameters": "parameters",
    "MODEL_NAMES": "models",
    "build_model": "models",
    "LinearSystem": "statespace",
    "Model": "statespace",
    "StateFeedback": "statespace",
    "closed_loop": "statespace",
    "LoopSettings": "specs",
    "SimulationResult": "simulation",
    "simulate_loop": "simulation",
    "Case": "case",
    "Scenario": "scenario",
    "load_scenario": "scenario",
    "simulate": "scenario",
}

__all__ = [*_LAZY, "__version__"]


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(__all__)
