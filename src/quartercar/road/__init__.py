"""What the tire feels: ISO 8608 roughness, seeded random roads, events, measured profiles and OpenCRG surfaces, and
the tire's enveloping of them.

Imported lazily: each name loads its module on first use.
"""

from __future__ import annotations

from .._lazy import lazy_attributes

_LAZY = {
    "REFERENCE_WAVENUMBER": "roughness",
    "ISO8608_CLASSES": "roughness",
    "class_gd_n0": "roughness",
    "class_limits": "roughness",
    "RoadRoughness": "roughness",
    "RoadInput": "record",
    "from_displacement": "record",
    "checked_record": "record",
    "check_steps": "record",
    "SYNTHESIS_METHODS": "synthesis",
    "white_velocity_road": "synthesis",
    "harmonic_road": "synthesis",
    "synthesize_road": "synthesis",
    "event_road": "events",
    "profile_road": "profiles",
    "load_profile_csv": "profiles",
    "Enveloping": "enveloping",
    "RoadEnvelope": "enveloping",
    "load_crg_track": "crg",
    "road_record": "drive",
    "random_road": "drive",
    "resolve_enveloping": "drive",
    "road_model_notes": "drive",
}

__all__ = list(_LAZY)

__getattr__ = lazy_attributes(__name__, _LAZY)
