"""quartercar: full-band (0-500 Hz) quarter-vehicle analysis of electronically controlled suspensions."""

from .errors import InputError, ParameterWarning
from .parameters import ParameterSet, get_parameter_set, load_parameters, save_parameters
from .models import MODEL_NAMES, build_model
from .statespace import LinearSystem, Model, StateFeedback, closed_loop
from .simulation import LoopSettings, SimulationResult, simulate_loop
from .scenario import Scenario, load_scenario, simulate

__version__ = "0.1.0"

__all__ = ["InputError", "ParameterWarning", "ParameterSet", "get_parameter_set", "load_parameters",
           "save_parameters", "MODEL_NAMES", "build_model", "LinearSystem", "Model", "StateFeedback",
           "closed_loop", "LoopSettings", "SimulationResult", "simulate_loop", "Scenario", "load_scenario",
           "simulate", "__version__"]
