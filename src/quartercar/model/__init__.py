"""What the vehicle is: parameter sets, the network assembler, the reference models, named state-space
systems and the actuator.

Imported lazily: each name loads its module on first use.
"""

from __future__ import annotations

from .._lazy import lazy_attributes

_LAZY = {
    "SYMBOLS": "parameters",
    "PLAUSIBLE_RANGES": "parameters",
    "Provenance": "parameters",
    "ParameterSet": "parameters",
    "check_value": "parameters",
    "IDENTITY_TOLERANCE": "identities",
    "IDENTITIES": "identities",
    "PARTS": "identities",
    "TOTALS": "identities",
    "derive_values": "identities",
    "identity_text": "identities",
    "combine": "identities",
    "remainder": "identities",
    "BUILT_IN": "parameter_files",
    "get_parameter_set": "parameter_files",
    "parameters_from_dict": "parameter_files",
    "load_parameters": "parameter_files",
    "save_parameters": "parameter_files",
    "resolve_parameters": "parameter_files",
    "ROAD": "network",
    "FIXED": "network",
    "Point": "network",
    "Node": "network",
    "Link": "network",
    "Actuator": "network",
    "OutputRow": "network",
    "Network": "network",
    "spring": "network",
    "damper": "network",
    "kelvin_voigt": "network",
    "MODEL_NAMES": "models",
    "DAMPERS": "models",
    "build_model": "models",
    "network_for": "models",
    "top_mount_dynamic_stiffness": "models",
    "DegreeOfFreedom": "statespace",
    "Model": "statespace",
    "LinearSystem": "statespace",
    "StateFeedback": "statespace",
    "closed_loop": "statespace",
    "as_linear_system": "statespace",
    "ACTUATOR_KINDS": "actuators",
    "DEFAULT_BANDWIDTH_RAD_S": "actuators",
    "with_first_order_lag": "actuators",
    "with_actuator": "actuators",
    "OUTPUTS": "outputs",
    "DEFAULT_OUTPUTS": "outputs",
    "DAMPER_OUTPUTS": "outputs",
    "DAMPER_LOOP_SIGNALS": "outputs",
    "METRIC_UNITS": "outputs",
    "unit": "outputs",
    "metric_unit": "outputs",
    "psd_unit": "outputs",
    "per_road_velocity_unit": "outputs",
    "describe": "outputs",
}

__all__ = list(_LAZY)

__getattr__ = lazy_attributes(__name__, _LAZY)
