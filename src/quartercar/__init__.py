"""quartercar: full-band (0-500 Hz) quarter-vehicle analysis of electronically controlled suspensions.

Imported lazily: ``import quartercar`` is cheap, each name loads its module on first use.
"""

from __future__ import annotations

from ._lazy import lazy_attributes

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

__getattr__ = lazy_attributes(__name__, _LAZY)


def __dir__() -> list[str]:
    return sorted(__all__)
