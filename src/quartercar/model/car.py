"""The whole car: a rigid body that heaves, pitches and rolls on four corners, each a corner model of its axle's
parameter set, with anti-roll bars, an actuator per corner and a road per wheel (``docs/model.md``, "The whole
car").

The car is assembled by the corners' own assembler (:class:`~quartercar.model.network.Network`): each corner's
network (:func:`~quartercar.model.models.network_for`) loses its body node, its names take the corner's prefix
(``fl_``, ``fr_``, ``rl_``, ``rr_``), its strut top hangs from the body's point above it (heave plus the pitch and
roll angles times the corner's place) and its tire stands on its own road. Pitch (front up positive) and roll
(left up positive) are coordinates with inertia that do not translate. With four roads the displacements are taken
relative to the static response to them, ``y = z - R z_r``, ``R = K^-1 K_r`` (a corner's one road gives the
rigid translation, as before); velocities are absolute.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from importlib.resources import files
from pathlib import Path
from typing import Any

import numpy as np
import tomllib

from ..errors import InputError, ParameterWarning, check_finite_number, unknown_name_error
from ..specs.tire import TireSpec
from .models import DAMPERS, network_for
from .network import FIXED, ROAD, Actuator, Gyroscope, Link, Network, Node, OutputRow, Point, spring
from .parameter_files import resolve_parameters
from .parameters import ParameterSet
from .statespace import Model

__all__ = ["CORNERS", "CAR_KEYS", "CarParameters", "load_car", "car_network", "build_car_model", "BUILT_IN_CARS"]

#: The corners in order: front left, front right, rear left, rear right.
CORNERS = ("fl", "fr", "rl", "rr")
#: The keys of a car file's ``[car]`` table: name -> (unit, meaning).
CAR_KEYS = {
    "sprung_mass": ("kg", "the body's mass (the corners' own sprung_mass is not used)"),
    "pitch_inertia": ("kg m^2", "the body's pitch inertia about its centre of gravity"),
    "roll_inertia": ("kg m^2", "the body's roll inertia about its centre of gravity"),
    "wheelbase": ("m", "front to rear axle, L"),
    "front_axle_to_cg": ("m", "front axle to the centre of gravity, a (b = L - a)"),
    "track_front": ("m", "the front wheels' distance"),
    "track_rear": ("m", "the rear wheels' distance"),
    "anti_roll_front": ("N/m", "the front anti-roll bar's stiffness at the wheel"),
    "anti_roll_rear": ("N/m", "the rear anti-roll bar's stiffness at the wheel"),
    "seat_x": ("m", "the seat point, forward of the centre of gravity"),
    "seat_y": ("m", "the seat point, left of the centre of gravity"),
}
#: The built-in cars (``quartercar/data/cars``).
BUILT_IN_CARS = ("c-class-car",)
#: A pitch dynamic index ``I_yy / (m a b)`` outside this range is warned about (passenger cars lie near 1).
DYNAMIC_INDEX_RANGE = (0.6, 1.4)


@dataclass(frozen=True)
class CarParameters:
    """A car: its body's values (:data:`CAR_KEYS`, SI units) and its front and rear corners' parameter sets."""

    sprung_mass: float
    pitch_inertia: float
    roll_inertia: float
    wheelbase: float
    front_axle_to_cg: float
    track_front: float
    track_rear: float
    anti_roll_front: float
    anti_roll_rear: float
    seat_x: float
    seat_y: float
    front: ParameterSet
    rear: ParameterSet
    name: str = "car"
    provenance: dict = field(default_factory=dict, compare=False)

    def __post_init__(self) -> None:
        where = f"car '{self.name}'"
        for key in CAR_KEYS:
            positive = key not in ("anti_roll_front", "anti_roll_rear", "seat_x", "seat_y")
            value = check_finite_number(getattr(self, key), f"[car] {key}", strictly_positive=positive, where=where)
            if key.startswith("anti_roll") and value < 0:
                raise InputError(f"{where}: [car] {key} = {value:g} N/m: a bar's stiffness is >= 0")
        if not 0 < self.front_axle_to_cg < self.wheelbase:
            raise InputError(
                f"{where}: [car] front_axle_to_cg = {self.front_axle_to_cg:g} m must lie between the axles, "
                f"0-{self.wheelbase:g} m (the wheelbase)"
            )
        index = self.dynamic_index
        low, high = DYNAMIC_INDEX_RANGE
        if not low <= index <= high:
            warnings.warn(
                f"{where}: the pitch dynamic index I_yy / (m a b) = {index:.3g} lies outside {low:g}-{high:g}, where "
                f"passenger cars have it (pitch_inertia = {self.pitch_inertia:g} kg m^2; m a b = "
                f"{self.sprung_mass * self.a * self.b:.4g} kg m^2)",
                ParameterWarning,
                stacklevel=3,
            )

    @property
    def a(self) -> float:
        """Front axle to the centre of gravity [m]."""
        return self.front_axle_to_cg

    @property
    def b(self) -> float:
        """Rear axle to the centre of gravity [m]."""
        return self.wheelbase - self.front_axle_to_cg

    @property
    def dynamic_index(self) -> float:
        """``I_yy / (m a b)``: 1 decouples the front and rear of the body."""
        return self.pitch_inertia / (self.sprung_mass * self.a * self.b)

    def position(self, corner: str) -> tuple[float, float]:
        """``(x, y)`` of a corner's strut top [m]: forward and left of the centre of gravity."""
        front = corner[0] == "f"
        track = self.track_front if front else self.track_rear
        return (self.a if front else -self.b), (track / 2 if corner[1] == "l" else -track / 2)

    def corner(self, corner: str) -> ParameterSet:
        """The corner's parameter set: its axle's."""
        return self.front if corner[0] == "f" else self.rear

    def loaded_corner(self, corner: str) -> ParameterSet:
        """The corner's parameter set carrying its share of the body as its ``sprung_mass`` (``m b / (2 L)`` front,
        ``m a / (2 L)`` rear): what the tire's load-dependent values take (the contact length, the loaded cavity's
        split). The network does not use it otherwise: the body is the car's."""
        p = self.corner(corner)
        share = self.sprung_mass * (self.b if corner[0] == "f" else self.a) / (2 * self.wheelbase)
        return p if share == p.sprung_mass else p.replace(sprung_mass=share)

    def static_wheel_load(self, corner: str) -> float:
        """The corner's static wheel load [N]: its share of the body, ``m g b / (2 L)`` front and ``m g a / (2 L)``
        rear, plus its own unsprung masses' weight (not the corner set's sprung_mass)."""
        from ..metrics.measurements import G
        from .tire import corner_mass

        return corner_mass(self.loaded_corner(corner)) * G

    def origin(self, key: str) -> str:
        """Where a ``[car]`` value came from: ``assumed`` (the file says so) or ``given``."""
        return "assumed" if key in self.provenance.get("assumed", ()) else "given"

    def to_frame(self):
        """The body's values with unit, meaning and origin, the corners' sets and the static wheel loads (from the
        car's mass and ``a``, ``b``: a corner set's own sprung_mass is not used), as a :class:`pandas.DataFrame`."""
        import pandas as pd

        rows = [
            {"name": k, "value": getattr(self, k), "unit": u, "meaning": m, "origin": self.origin(k)}
            for k, (u, m) in CAR_KEYS.items()
        ]
        rows += [
            {
                "name": f"{axle} corners",
                "value": getattr(self, axle).name,
                "unit": "",
                "meaning": "corner set",
                "origin": "given",
            }
            for axle in ("front", "rear")
        ]
        rows += [
            {
                "name": f"{c} static wheel load",
                "value": self.static_wheel_load(c),
                "unit": "N",
                "meaning": "the body's share, m g b / (2 L) front and m g a / (2 L) rear, and the corner's unsprung",
                "origin": "derived",
            }
            for c in ("fl", "rl")
        ]
        rows.append(
            {
                "name": "dynamic index",
                "value": self.dynamic_index,
                "unit": "-",
                "meaning": "I_yy / (m a b)",
                "origin": "derived",
            }
        )
        return pd.DataFrame(rows).set_index("name")

    def to_dict(self) -> dict:
        """The car as a car file has it (it loads back): ``[car]``, the provenance, and each axle's every value."""
        return {
            "name": self.name,
            "provenance": self.provenance,
            "car": {k: getattr(self, k) for k in CAR_KEYS},
            "front": self.front.to_dict(),
            "rear": self.rear.to_dict(),
        }

    def replace(self, **changes: Any) -> CarParameters:
        from dataclasses import replace

        return replace(self, **changes)

    def with_value(self, key: str, value: Any) -> CarParameters:
        """A copy with one ``[car]`` value (:data:`CAR_KEYS`) set, recorded as given (no longer assumed).

        Raises
        ------
        InputError
            For a key that is not a ``[car]`` key (naming the nearest one).
        """
        if key not in CAR_KEYS:
            raise unknown_name_error("[car] key", key, CAR_KEYS, f"car '{self.name}'")
        assumed = [k for k in self.provenance.get("assumed", ()) if k != key]
        return self.replace(**{key: value}, provenance={**self.provenance, "assumed": assumed})


def load_car(spec: str | Path | CarParameters, base_dir: str | Path | None = None) -> CarParameters:
    """A car by built-in name (:data:`BUILT_IN_CARS`) or TOML file: a top-level ``name`` and ``base`` (a car),
    ``[provenance]``, ``[car]`` (:data:`CAR_KEYS`), and ``[front]``, ``[rear]``, each a corner set's ``base`` (a
    built-in corner set or file) with any corner key.

    Raises
    ------
    InputError
        For an unknown key (with the nearest valid one), a value out of range, a missing file.
    """
    if isinstance(spec, CarParameters):
        return spec
    text_name = str(spec)
    if text_name.lower() in BUILT_IN_CARS:
        where = f"built-in car '{text_name.lower()}'"
        data = tomllib.loads((files("quartercar") / "data" / "cars" / f"{text_name.lower()}.toml").read_text())
        return _car_from_dict(data, where, None)
    path = Path(spec)
    if not path.is_absolute() and base_dir is not None:
        path = Path(base_dir) / path
    if not path.is_file():
        raise unknown_name_error("car (a built-in car or a TOML file)", text_name, BUILT_IN_CARS)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{path}: not valid TOML ({exc})") from None
    return _car_from_dict(data, str(path), path.parent)


_TOP = ("name", "base", "provenance", "car", "front", "rear")


def _car_from_dict(data: dict, where: str, folder: Path | None) -> CarParameters:
    for key in data:
        if key not in _TOP:
            raise unknown_name_error("key", key, _TOP, where)
    base = load_car(data["base"], folder) if "base" in data else None
    body = data.get("car", {})
    for key in body:
        if key not in CAR_KEYS:
            raise unknown_name_error("[car] key", key, CAR_KEYS, where)
    values = {key: body.get(key, getattr(base, key) if base else None) for key in CAR_KEYS}
    missing = [key for key, value in values.items() if value is None]
    if missing:
        raise InputError(f'{where}: [car] is missing {", ".join(missing)} (or give base = "c-class-car")')
    axles: dict[str, ParameterSet] = {}
    for axle in ("front", "rear"):
        table = dict(data.get(axle, {}))
        corner_base = table.pop("base", None)
        if corner_base is None and base is None and not table:
            raise InputError(f'{where}: [{axle}] needs base = a corner set ("c-class") or a corner file')
        if corner_base is not None:  # a corner file's own rules: the values not given derive from the base's
            axles[axle] = resolve_parameters({"base": corner_base, **table}, f"{where} [{axle}]", folder)
        elif base is None:  # every value given
            axles[axle] = resolve_parameters(table, f"{where} [{axle}]", folder)
        else:
            start = getattr(base, axle)
            axles[axle] = start.replace(keep_identities=True, **table) if table else start
    name = str(data.get("name", Path(where).stem))
    provenance = dict(data.get("provenance", {}))
    return CarParameters(**values, front=axles["front"], rear=axles["rear"], name=name, provenance=provenance)


def _prefixed(corner: str, end: str, roads: dict[str, str]) -> str:
    if end == "body":
        return f"{corner}_body"
    if end == ROAD:
        return roads[corner]
    if end == FIXED:
        return FIXED
    return f"{corner}_{end}"


def car_network(
    car: CarParameters,
    model: str = "hfm-rb",
    tire: TireSpec | None = None,
    speed: float = 0.0,
    damper_damping: float | None = None,
) -> tuple[Network, dict[str, str]]:
    """The car's :class:`~quartercar.model.network.Network` with each corner ``model``, and each corner's damper
    link (prefixed). Roads ``road_fl`` .. ``road_rr``, actuators in :data:`CORNERS` order, the point ``seat``."""
    roads = {c: f"road_{c}" for c in CORNERS}
    nodes = [
        Node("body", car.sprung_mass, "heave"),
        Node("pitch", car.pitch_inertia, "pitch", translates=False),
        Node("roll", car.roll_inertia, "roll", translates=False),
    ]
    links: list[Link] = []
    points = [Point("seat", (("body", 1.0), ("pitch", car.seat_x), ("roll", car.seat_y)))]
    gyroscopes = []
    actuators = []
    dampers = {}
    for c in CORNERS:
        x, y = car.position(c)
        points.append(Point(f"{c}_body", (("body", 1.0), ("pitch", x), ("roll", y))))
        corner = network_for(model, car.loaded_corner(c), damper_damping, tire, speed)  # its load: the car's
        nodes += [
            Node(_prefixed(c, n.name, roads), n.mass, f"{c} {n.mode_label}", n.translates)
            for n in corner.nodes
            if n.name != "body"
        ]
        links += [
            Link(f"{c}_{k.name}", _prefixed(c, k.upper, roads), _prefixed(c, k.lower, roads), k.stiffness, k.damping)
            for k in corner.links
        ]
        points += [
            Point(f"{c}_{p.name}", tuple((_prefixed(c, n, roads), w) for n, w in p.weights))
            for p in corner.points.values()
        ]
        gyroscopes += [
            Gyroscope(f"{c}_{g.name}", _prefixed(c, g.first, roads), _prefixed(c, g.second, roads), g.coefficient)
            for g in corner.gyroscopes
        ]
        actuator = corner.actuator
        assert actuator is not None
        actuators.append(Actuator(_prefixed(c, actuator.upper, roads), _prefixed(c, actuator.lower, roads)))
        dampers[c] = f"{c}_{DAMPERS[model][0]}"
    for axle, stiffness in (("f", car.anti_roll_front), ("r", car.anti_roll_rear)):
        if stiffness > 0:  # the bar twists with the difference of the two wheels' travel
            for side in "lr":
                c = axle + side
                x, y = car.position(c)
                points.append(Point(f"{c}_travel", ((f"{c}_hub", 1.0), ("body", -1.0), ("pitch", -x), ("roll", -y))))
            links.append(spring(f"{axle}_anti_roll", f"{axle}l_travel", f"{axle}r_travel", stiffness))
    network = Network(nodes, links, actuators, points, gyroscopes, tuple(roads.values()))
    return network, dampers


def build_car_model(
    car: CarParameters | str = "c-class-car",
    model: str = "hfm-rb",
    tire: TireSpec | None = None,
    speed: float = 0.0,
    damper_damping: float | None = None,
) -> Model:
    """The car as a :class:`~quartercar.model.statespace.Model` with four actuators (``B_u``: a column per corner) and
    four roads (``B_w``: a column per wheel's road velocity).

    Outputs: ``heave_acc`` [m/s^2], ``pitch_acc`` and ``roll_acc`` [rad/s^2], ``seat_acc`` [m/s^2] (vertical, at the
    seat point), and per corner (prefixed ``fl_`` .. ``rr_``) ``body_acc`` (the body at the strut top),
    ``wheel_acc`` [m/s^2], ``susp_defl`` [m] (strut top to hub), ``susp_defl_body`` [m] (the body's point above
    the corner to the hub: a height sensor), ``damper_vel`` [m/s] and ``damper_force`` [N] (its damper's
    extension rate and force, tension positive), ``tire_load`` [N] (compression positive), ``mount_force`` [N]
    (into the body, up positive) and ``force`` [N] (the corner's actuator); and what the corners' unified
    objective weighs, ``body_vel`` and ``hub_vel`` [m/s] and ``tire_defl`` [m]. ``damper_damping`` [N s/m]
    replaces every corner's damper coefficient (one level of four controllable dampers).
    """
    car = load_car(car)
    net, dampers = car_network(car, model, tire, speed, damper_damping)
    names = {n.name for n in net.nodes}
    links = {k.name: k for k in net.links}
    outputs: dict[str, OutputRow] = {
        "heave_acc": net.acceleration("body"),
        "pitch_acc": net.acceleration("pitch"),
        "roll_acc": net.acceleration("roll"),
        "seat_acc": net.acceleration("seat"),
    }
    zero = OutputRow(np.zeros(len(net.state_names)), np.zeros(4), np.zeros(4))
    for i, c in enumerate(CORNERS):
        top = f"{c}_top_mount" if f"{c}_top_mount" in names else f"{c}_body"
        rate = net.velocity(links[dampers[c]].upper) - net.velocity(links[dampers[c]].lower)
        tire_load = zero
        for name in net.road_links(f"road_{c}"):
            tire_load = tire_load - net.link_force(name)
        mount = zero
        for link in net.links:  # the links that hold the body's point: their force on the body, up positive
            if link.upper == f"{c}_body":
                mount = mount - net.link_force(link.name)
            elif link.lower == f"{c}_body":
                mount = mount + net.link_force(link.name)
        if net.actuators[i].upper == f"{c}_body":
            mount = mount + net.actuator_force(i)
        outputs.update(
            {
                f"{c}_body_acc": net.acceleration(f"{c}_body"),
                f"{c}_body_vel": net.velocity(f"{c}_body"),
                f"{c}_hub_vel": net.velocity(f"{c}_hub"),
                f"{c}_tire_defl": tire_load * (1.0 / car.corner(c).tire_stiffness),
                f"{c}_wheel_acc": net.acceleration(f"{c}_hub"),
                f"{c}_susp_defl": net.deflection(top, f"{c}_hub"),
                f"{c}_susp_defl_body": net.deflection(f"{c}_body", f"{c}_hub"),
                f"{c}_damper_vel": rate,
                f"{c}_damper_force": rate * links[dampers[c]].damping,
                f"{c}_tire_load": tire_load,
                f"{c}_mount_force": mount,
                f"{c}_force": net.actuator_force(i),
            }
        )
    return net.model(
        outputs, name=f"{car.name} ({model})", notes={"car": car.name, "corner_model": model, "actuators": CORNERS}
    )
