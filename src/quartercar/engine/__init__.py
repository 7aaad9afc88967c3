"""The sampled-data loop in time: exact discretisation, the lifted maps, the compiled loops and their result.

Imported lazily: each name loads its module on first use.
"""

from __future__ import annotations

from .._lazy import lazy_attributes

_LAZY = {
    "ActuatorLimits": "limits",
    "discretize": "lifted",
    "LiftedPlant": "lifted",
    "simulate_switched_loop": "loop",
    "simulate_loop": "loop",
    "SimulationResult": "result",
    "COMMAND_MODES": "damper",
    "DamperSetup": "damper",
    "simulate_damper_loop": "damper",
}

__all__ = list(_LAZY)

__getattr__ = lazy_attributes(__name__, _LAZY)
