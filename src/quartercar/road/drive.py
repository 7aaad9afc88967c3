"""The road a case drives on: the random road, an event or a measured surface, as the tire feels it.

From the ``[road]`` table (:class:`~quartercar.specs.run.RoadSpec`) and the vehicle's parameters: the enveloping
resolved (:func:`resolve_enveloping`), the surface along the wheel's track (:func:`surface`: a CSV profile or an
OpenCRG file), and the road velocity record per plant step (:func:`road_record`).
"""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np

from ..errors import InputError, RoadModelWarning
from .enveloping import Enveloping, road_envelope
from .record import RoadInput
from .roughness import ISO_8608_RANGE

__all__ = [
    "ISO_8608_RANGE",
    "CAM_FIT_RANGE",
    "road_model_notes",
    "resolve_enveloping",
    "random_road",
    "surface",
    "track_spectrum",
    "road_record",
]

#: Where one cam's gain is fitted on a random road [cycles/m] (:func:`~quartercar.road.enveloping.fit_cam_gain`).
CAM_FIT_RANGE = (0.2, 125.0)


def road_model_notes(
    road, bands, enveloping: Enveloping | None = None, surface_step_m: float | None = None
) -> list[str]:
    """Where a band needs the road beyond the range its model is defined or fitted on, in words: the ISO 8608
    range for the random road (and the cam gain's fitted range when it envelops), the surface's grid for a measured
    surface (its Nyquist spatial frequency). Empty when every band lies inside."""
    v = float(road.speed_mps)

    def beyond(limit: float) -> str:  # "the band X lies" / "the bands X, Y lie", or ""
        outside = [f"{b} Hz ({f1 / v:.3g}-{f2 / v:.3g} cycles/m)" for b, (f1, f2) in bands.items() if f2 / v > limit]
        if not outside:
            return ""
        return f"the band {outside[0]} lies" if len(outside) == 1 else f"the bands {', '.join(outside)} lie"

    notes = []
    if road.is_random:
        outside = beyond(ISO_8608_RANGE[1])
        if outside:
            low, high = ISO_8608_RANGE
            notes.append(
                f"ISO 8608 defines the road spectrum for {low:g}-{high:g} cycles/m; at {v:g} m/s {outside} beyond "
                "it, where the n^-2 spectrum is extrapolated"
            )
        outside = beyond(CAM_FIT_RANGE[1])
        if enveloping is not None and enveloping.kind == "tandem-cam" and outside:
            low, high = CAM_FIT_RANGE
            notes.append(f"the tandem cam's gain is fitted on {low:g}-{high:g} cycles/m; at {v:g} m/s {outside} beyond")
    elif surface_step_m:
        top = 0.5 / surface_step_m
        outside = beyond(top)
        if outside:
            notes.append(
                f"the surface's grid of {surface_step_m * 100:.3g} cm resolves up to {top:.3g} cycles/m; at {v:g} m/s "
                f"{outside} beyond it, where it is interpolated linearly"
            )
    return notes


def resolve_enveloping(road, parameters, tire=None) -> Enveloping:
    """``[road] enveloping`` with its dimensions: ``auto`` is the tandem cam on a measured surface or an event and
    the point contact on the ISO 8608 random road; the contact length is the tire's (``[tire] contact_length``:
    MF-Tyre 6.1's by default, ``quartercar.model.tire.contact_length``), or ``[road] contact_length_m``, its
    deprecated alias, when given; the cams' semi-axes default to the tire radius (MF-Swift's estimate)."""
    from ..model.tire import contact_length
    from ..specs.tire import TireSpec

    kind = road.enveloping if road.enveloping != "auto" else ("none" if road.is_random else "tandem-cam")
    if road.contact_length_m is not None:
        length, how = road.contact_length_m, "[road] contact_length_m"
    else:
        length, how = contact_length(parameters, (tire or TireSpec()).contact_length)
    return Enveloping(
        kind,
        float(length),
        float(road.cam_length_m if road.cam_length_m is not None else parameters.tire_radius),
        float(road.cam_height_m if road.cam_height_m is not None else parameters.tire_radius),
        float(road.cam_order),
        float(road.cam_shift),
        how,
    )


def random_road(road, enveloping: Enveloping):
    """The :class:`~quartercar.road.roughness.RoadRoughness` of a random ``[road]`` with ``enveloping`` as its
    spectral gain (``road_envelope``); None for events and surfaces."""
    roughness = road.roughness()
    if roughness is None or enveloping.kind == "none":
        return roughness
    return dataclasses.replace(roughness, envelope=road_envelope(enveloping, roughness.gd_n0, roughness.n_min))


def surface(road) -> tuple[np.ndarray, np.ndarray]:
    """``(distance [m], elevation [m])`` of the measured surface along the wheel's track: a CSV profile, or an
    OpenCRG file's track (:func:`~quartercar.road.crg.load_crg_track`), from ``track_start_m`` for
    ``track_length_m``."""
    from .crg import load_crg_track
    from .profiles import load_profile_csv

    if road.method != "profile":
        raise InputError(f'[road] method = "{road.method}" has no measured surface')
    if str(road.profile).lower().endswith(".crg"):
        u, z, _ = load_crg_track(road.profile, road.track_v_m, road.track_start_m, road.track_length_m)
        return u, z
    u, z = load_profile_csv(road.profile)
    keep = np.ones(u.size, bool)
    start = road.track_start_m if road.track_start_m is not None else u[0]
    if road.track_start_m is not None:
        keep &= u >= start
    if road.track_length_m is not None:
        keep &= u <= start + road.track_length_m
    return u[keep], z[keep]


def track_spectrum(road) -> dict:
    """The measured surface's own displacement PSD along the track and its ISO 8608 class estimate
    (:func:`~quartercar.road.profiles.surface_spectrum`)."""
    from .profiles import surface_spectrum

    return surface_spectrum(*surface(road))


def road_record(road, roughness, enveloping: Enveloping, step_s: float, n_steps: int, seed: int) -> RoadInput:
    """The road velocity held per plant step: the random road's synthesis, the event or the surface driven at the
    road's speed through ``enveloping``."""
    from .events import event_road
    from .profiles import profile_road
    from .synthesis import synthesize_road

    h, n = step_s, n_steps
    if road.is_random:
        options = {"n_max": road.n_max} if road.method == "harmonic" else {}
        return synthesize_road(road.method, roughness, n, h, seed, **options)
    if road.method == "event":
        event = event_road(
            road.event,
            n,
            h,
            road.speed_mps,
            height_m=road.height_m,
            length_m=road.length_m,
            start_s=road.start_s,
            frequency_hz=road.frequency_hz,
            end_frequency_hz=road.end_frequency_hz,
            amplitude_m=road.amplitude_m,
        )
        if enveloping.kind == "none":
            return event
        distance = road.speed_mps * h * np.arange(n + 1)  # the event's surface, as the tire feels it
        felt = profile_road(distance, event.displacement(), n, h, road.speed_mps, f"{road.event} event", enveloping)
        return dataclasses.replace(felt, description={**event.description, "enveloping": enveloping.describe()})
    distance, elevation = surface(road)
    record = profile_road(distance, elevation, n, h, road.speed_mps, str(road.profile), enveloping, road.repeat)
    step = float(np.median(np.diff(distance)))
    from ..metrics.bands import BANDS

    for note in road_model_notes(road, BANDS, enveloping, step):
        warnings.warn(note, RoadModelWarning, stacklevel=3)
    return dataclasses.replace(record, description={**record.description, "surface_step_m": step})
