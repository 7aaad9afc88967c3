"""The typed settings of one run: tire, road, actuator, controller, loop, run and noise (``docs/scenario.md``).

One frozen dataclass per table of a case file (``run`` for ``[road]`` ``[actuator]`` ``[loop]`` ``[run]``,
``controllers`` for ``[controller]``); their defaults are the one source of every default. Imports no numpy.
"""

from __future__ import annotations

from .base import MODEL_NAMES, Spec, model_name, option
from .controllers import (
    DEFAULT_FORCE_LIMIT_N,
    DEFAULT_WEIGHTS,
    HF_BAND_HZ,
    SENSORS,
    AsBuiltSpec,
    ControllerSpec,
    DamperSpec,
    LqgSpec,
    LqrPreviewSpec,
    LqrSpec,
    LqrWeights,
    ModalSkyhookSpec,
    MpcSpec,
    PassiveSpec,
    PythonSpec,
    SemiActiveSpec,
    WeightedSpec,
)
from .noise import REFERENCES, NoiseSpec
from .run import (
    ACTUATOR_KINDS,
    DEFAULT_BANDWIDTH_RAD_S,
    DEFAULT_N_MIN,
    EVENT_KINDS,
    MAX_PLAUSIBLE_SPEED_MPS,
    MIN_PLANT_STEP_S,
    ROAD_CLASSES,
    ROAD_METHODS,
    ActuatorSpec,
    LoopSettings,
    RoadSpec,
    RunSpec,
    fitting_plant_step,
)
from .tire import MAX_RING_MODES, TIRE_CONTACTS, TireSpec

__all__ = [
    "MODEL_NAMES",
    "model_name",
    "option",
    "Spec",
    "DEFAULT_N_MIN",
    "DEFAULT_BANDWIDTH_RAD_S",
    "ROAD_CLASSES",
    "MAX_PLAUSIBLE_SPEED_MPS",
    "ROAD_METHODS",
    "EVENT_KINDS",
    "ACTUATOR_KINDS",
    "RoadSpec",
    "ActuatorSpec",
    "MIN_PLANT_STEP_S",
    "fitting_plant_step",
    "LoopSettings",
    "RunSpec",
    "TireSpec",
    "MAX_RING_MODES",
    "TIRE_CONTACTS",
    "NoiseSpec",
    "REFERENCES",
    "DEFAULT_FORCE_LIMIT_N",
    "LqrWeights",
    "DEFAULT_WEIGHTS",
    "ControllerSpec",
    "WeightedSpec",
    "LqrPreviewSpec",
    "LqrSpec",
    "ModalSkyhookSpec",
    "MpcSpec",
    "SENSORS",
    "HF_BAND_HZ",
    "LqgSpec",
    "AsBuiltSpec",
    "PassiveSpec",
    "DamperSpec",
    "SemiActiveSpec",
    "PythonSpec",
]
