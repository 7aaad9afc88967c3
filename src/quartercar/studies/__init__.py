"""Studies compose the library into the analyses an engineer runs; each holds a base Case (imported lazily)."""

from __future__ import annotations

from .._lazy import lazy_attributes

_LAZY = {
    "StudyResult": "published",
    "run_published_study": "published",
    "InteriorNoise": "noise",
    "CarInteriorNoise": "car_noise_result",
    "car_interior_noise": "car_noise",
    "interior_noise": "noise",
    "run_sensitivity": "sensitivity",
    "local_sensitivity": "sensitivity",
    "sobol_sensitivity": "sensitivity",
    "SensitivityResult": "sensitivity",
    "ControlRateResult": "control_rate",
    "run_control_rate_study": "control_rate",
    "ControlRateSettings": "settings",
    "StudySettings": "settings",
    "ValidationSettings": "validation",
    "ValidationResult": "validation",
    "validate": "validation",
    "ParetoSettings": "pareto",
    "ParetoResult": "pareto",
    "run_pareto": "pareto",
    "SwitchingSettings": "switching",
    "SwitchingResult": "switching",
    "run_switching_study": "switching",
    "Sweep": "sweep",
    "load_sweep": "sweep",
    "run_sweep": "sweep",
}
__all__ = list(_LAZY)

__getattr__ = lazy_attributes(__name__, _LAZY)
