"""The whole car, in the study: what a corner's answer becomes on four wheels and two tracks, exactly.

``docs/model.md``, "The whole car". The study's passive HFM-RB and its LQR with the first-order actuator (the
variants ``P-HFM-RB`` and ``A-HFM-RB-AD1``) go on the car: its body heaves, pitches and rolls on the four corners,
the tracks are partly coherent, the rear wheels follow the front a wheelbase later. Each is evaluated exactly (the
passive car's continuous loop; the LQR's digital loop in the car's harmonic form). The section shows

* the seat's acceleration per band on the car against the quarter car's body acceleration;
* the tracks' coherence models side by side (the passive car's seat and front-left tire load);
* the wheelbase filter: the nulls ``k v / (2 L)`` where the rear input cancels the front's in heave;
* the ECS on the car against the passive car, per band at the seat and at the front-left tire;
* the ECS with and without wheelbase preview (:mod:`quartercar.control.car_preview`): the LQR's weights, designed
  discrete on the plant with its actuators, with no preview, the ideal front road, and the front road estimated
  from the front corners' sensors, per band at the seat and the rear-left body.

The car's body (mass, inertias, wheelbase, tracks, anti-roll bars) is the built-in ``c-class-car``'s; its corners
are the study's parameter set, front and rear (a user's own car: a car file, ``quartercar parameters show
c-class-car --format toml``).
"""

from __future__ import annotations

import dataclasses
import warnings
from dataclasses import dataclass, field

import numpy as np

from ..case import Case
from ..errors import RoadModelWarning

__all__ = ["WholeCarResult", "run_whole_car", "COHERENCES", "VARIANTS", "PREVIEWS"]

#: The study's variants put on the car, by the label the section gives them.
VARIANTS = {"passive": "P-HFM-RB", "LQR": "A-HFM-RB-AD1"}
#: The tracks' coherence models compared (``[road] coherence``).
COHERENCES = ("coherent", "isotropic", "ammon", "independent")
#: The seat's and a tire's values per band that the section reports.
_SEAT = {"0-20": "seat_acc", "20-50": "seat_acc", "50-500": "seat_acc"}


@dataclass
class WholeCarResult:
    """The whole car's values (each ``{band: value}`` [SI]) and what makes them.

    Attributes
    ----------
    car : str
        The car's name and its corners' set.
    seat : dict
        Variant label -> ``{"quarter car": {band: body_acc}, "car": {band: seat_acc}}`` [m/s^2].
    coherence : dict
        Coherence model -> ``{"seat_acc": {band: value}, "fl_tire_load": {"0-20": value}}`` (the passive car).
    wheelbase : dict
        ``speed_mps``, ``wheelbase_m``, ``delay_s`` and the first ``nulls_hz``.
    ecs : dict
        Variant label -> the car's band table (``BandStatistics.to_dict()``).
    preview : dict
        ``"without preview"``, ``"ideal preview"``, ``"estimated preview"`` -> ``{"seat_acc": {band: value},
        "rl_body_acc": {band: value}, "force_rms": value}`` [m/s^2, N].
    spectra : dict
        ``frequency_hz`` and, per curve, the seat's or the corner's PSD [(m/s^2)^2/Hz] for the figure.
    """

    car: str
    seat: dict
    coherence: dict
    wheelbase: dict
    ecs: dict
    preview: dict = field(default_factory=dict)
    spectra: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        return {
            "car": self.car,
            "seat": self.seat,
            "coherence": self.coherence,
            "wheelbase": self.wheelbase,
            "ecs": self.ecs,
            "preview": self.preview,
        }  # the spectra (hundreds of points) stay with the figure


def _on_the_car(corner_case: Case):
    """``corner_case`` on the built-in car, its corners the case's own set, front and rear."""
    from ..model.car import load_car

    body = load_car("c-class-car")
    corners = corner_case.parameters
    car = dataclasses.replace(body, front=corners, rear=corners, name=f"c-class-car body, {corners.name} corners")
    return corner_case.replace(vehicle="car", parameters=car)


def run_whole_car(variants: dict[str, Case], exact: dict | None = None) -> WholeCarResult:
    """The section's values from the study's variants (see the module docstring); ``exact``: their exact band
    tables where the study has them already (name -> BandStatistics)."""
    from ..analysis.car import wheelbase_nulls

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RoadModelWarning)  # the study says it once
        corners = {label: variants[name] for label, name in VARIANTS.items()}
        cars = {label: _on_the_car(case) for label, case in corners.items()}
        stats = {label: case.bands() for label, case in cars.items()}
        known = exact or {}
        quarter = {label: known.get(VARIANTS[label]) or case.bands() for label, case in corners.items()}
        seat = {
            label: {
                "quarter car": {band: quarter[label].value(band, "body_acc") for band in _SEAT},
                "car": {band: stats[label].value(band, "seat_acc") for band in _SEAT},
            }
            for label in cars
        }
        coherence = {}
        for model in COHERENCES:
            table = cars["passive"].with_value("road.coherence", model).bands()
            coherence[model] = {
                "seat_acc": {band: table.value(band, "seat_acc") for band in _SEAT},
                "fl_tire_load": {"0-20": table.value("0-20", "fl_tire_load")},
            }
        passive = cars["passive"]
        speed, length = passive.road.speed_mps, passive.parameters.wheelbase
        wheelbase = {
            "speed_mps": speed,
            "wheelbase_m": length,
            "delay_s": length / speed,
            "nulls_hz": [float(f) for f in wheelbase_nulls(speed, length, 30.0) if f <= 30.0],
        }
        preview = _preview(cars["LQR"])
        f = np.logspace(0.0, np.log10(500.0), 3000)  # 0.2 % apart: the wheelbase's comb (v / 2L) resolved to 500 Hz
        spectra = {"frequency_hz": f}
        for label in cars:
            spectra[f"{label}, car: seat"] = cars[label].psd("seat_acc", f)
            spectra[f"{label}, quarter car: body"] = corners[label].psd("body_acc", f)
    name = cars["passive"].parameters.name
    ecs = {k: v.to_dict() for k, v in stats.items()}
    return WholeCarResult(name, seat, coherence, wheelbase, ecs, preview, spectra)


#: The preview variants the section compares: the options of ``kind = "lqr-preview"`` for each.
PREVIEWS: dict[str, dict] = {
    "without preview": {"horizon_s": 0.0},
    "ideal preview": {},
    "estimated preview": {"preview": "estimated"},
}


def _preview(car: Case) -> dict:
    """The car's ECS with the weights of ``car``'s LQR, with and without preview (:data:`PREVIEWS`)."""
    from ..specs import LqrPreviewSpec

    weights = getattr(car.controller, "weights", LqrPreviewSpec.weights)
    out = {}
    for label, options in PREVIEWS.items():
        design = LqrPreviewSpec(
            weights=weights, command_weight=getattr(car.controller, "command_weight", 0.0), **options
        )
        table = car.replace(controller=design).bands()
        out[label] = {
            "seat_acc": {band: table.value(band, "seat_acc") for band in _SEAT},
            "rl_body_acc": {band: table.value(band, "rl_body_acc") for band in _SEAT},
            "force_rms": table.force_rms,
        }
    return out
