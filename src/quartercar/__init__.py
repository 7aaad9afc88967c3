"""quartercar: full-band (0-500 Hz) quarter-vehicle analysis of electronically controlled suspensions.

Imported lazily: ``import quartercar`` is cheap, each name loads its module on first use.
"""

from __future__ import annotations

from ._lazy import lazy_attributes

__version__ = "0.1.0"

_LAZY = {
    "InputError": "errors",
    "ParameterWarning": "errors",
    "RoadModelWarning": "errors",
    "ParameterSet": "model.parameters",
    "get_parameter_set": "model.parameter_files",
    "load_parameters": "model.parameter_files",
    "save_parameters": "model.parameter_files",
    "MODEL_NAMES": "model.models",
    "build_model": "model.models",
    "LinearSystem": "model.statespace",
    "Model": "model.statespace",
    "StateFeedback": "model.statespace",
    "closed_loop": "model.statespace",
    "LoopSettings": "specs.run",
    "SimulationResult": "engine.result",
    "simulate_loop": "engine.loop",
    "Case": "case",
    "interior_noise": "studies.noise",
    "Scenario": "scenario",
    "load_scenario": "scenario",
    "simulate": "scenario",
}

__all__ = [*_LAZY, "__version__"]

__getattr__ = lazy_attributes(__name__, _LAZY)


def __dir__() -> list[str]:
    return sorted(__all__)
