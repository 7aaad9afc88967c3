"""One run, composed: :class:`Case` (model + parameters + tire + road + actuator + controller + loop + run + noise).

Every front end builds a Case (a case file, the CLI's flags, the studies, each case of a sweep: a base Case with
:meth:`Case.with_value` per axis), which answers everything about its run: modes, frequency responses, band
statistics, spectra, the sound at the ear, the simulation. Like pvlib's ``ModelChain`` and PyBaMM's ``Simulation``.

A case file (every table and key is optional; the full reference is ``docs/scenario.md``)::

    [model]
    name = "hfm-rb"              # lfm | hfm-rt | hfm-rb | hfm-rb-dual-path | hfm-fr
    parameters = "c-class"       # a built-in set, a parameter TOML path (relative to this file),
                                 # or a table { base = "c-class", bushing_stiffness = 5e5 }
    [road]
    class = "C"                  # or gd_n0 = 2.56e-4 [m^3]
    speed_mps = 20.0
    [actuator]
    kind = "first-order"
    [controller]
    kind = "lqr"                 # any registered kind: passive | lqr | mpc | skyhook | groundhook | hybrid | python
    weights = [40, 100, 40, 16]
    [loop]
    control_rate_hz = 1000
    [run]
    duration_s = 100
    seed = 1
    [noise]
    ntf = "strut-to-ear.csv"     # measured NTF [Pa/N] (docs/model.md, "At the ear")
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .case_keys import TABLES, VEHICLES
from .control.registry import ControllerKind, controller_spec, get_kind
from .errors import InputError, unknown_name_error
from .model.outputs import DAMPER_OUTPUTS, DEFAULT_OUTPUTS
from .model.parameter_files import DEFAULT_PARAMETERS, resolve_parameters
from .model.parameters import ParameterSet
from .specs.base import MODEL_NAMES, Spec, model_name
from .specs.controllers import ControllerSpec
from .specs.noise import NoiseSpec
from .specs.run import ActuatorSpec, LoopSettings, RoadSpec, RunSpec
from .specs.tire import TireSpec

__all__ = ["Case", "MODEL_NAMES", "TABLES", "DEFAULT_OUTPUTS", "DAMPER_OUTPUTS", "controller_spec"]

#: What a Case builds once and shares with every Case of the same assembly (model, parameters, actuator,
#: controller, loop) in this process: sweeps and studies that differ only in road or seed build nothing twice.
_SHARED: dict = {}
#: The outputs the exact sampled analysis of a band table needs (and the sound at the ear with a wheel or body
#: reference: one lifted loop serves both).
_SAMPLED_OUTPUTS = ("body_acc", "susp_defl", "tire_load", "force", "wheel_acc", "body_acc_wk", "mount_force")
_SHARED_SIZE = 1024
#: The tables an assembled piece may depend on.
_ASSEMBLY = ("model", "tire", "actuator", "controller", "loop")


@dataclass(frozen=True)
class Case:
    """A typed, immutable description of one run.

    Parameters
    ----------
    model : str
        ``"lfm"``, ``"hfm-rt"``, ``"hfm-rb"``, ``"hfm-rb-dual-path"`` or ``"hfm-fr"`` (case-insensitive).
    parameters : ParameterSet or str or Path or dict, optional
        Resolved once, at construction: a built-in name, a TOML path (relative to ``base_dir``), a
        table, or a :class:`~quartercar.model.parameters.ParameterSet`; default ``"c-class"`` (the car's:
        ``"c-class-car"``).
    road, actuator, controller, loop, run, tire, noise : specs
        See :mod:`quartercar.specs`; defaults: ISO 8608 class C at 20 m/s, ideal actuator, passive,
        1 kHz without delay at a 0.1 ms plant step, 100 s with 2 s start-up and seed 1; HFM-FR's tire with 8
        flexural modes, its cavity, over the contact patch; no NTF, the wheel accelerometer as RNC reference.
    source : str
        Where it came from (a path, or "dict"); a relative user-controller file is looked up next to it.

    Examples
    --------
    >>> from quartercar.specs import ActuatorSpec, LqrSpec
    >>> case = Case("hfm-rb", controller=LqrSpec(), actuator=ActuatorSpec("first-order"))
    >>> case.label
    'A-HFM-RB-AD1'
    >>> round(case.bands().value("50-500", "body_acc"), 4)  # exact: the digital loop at 1 kHz
    0.1939
    >>> round(case.bands("continuous").value("50-500", "body_acc"), 4)  # its continuous counterpart
    0.1752
    >>> case.with_value("loop.control_rate_hz", 500).loop.control_rate_hz
    500
    """

    model: str = "hfm-rb"
    parameters: Any = None
    road: RoadSpec = field(default_factory=RoadSpec)
    actuator: ActuatorSpec = field(default_factory=ActuatorSpec)
    controller: ControllerSpec = field(default_factory=ControllerSpec)
    loop: LoopSettings = field(default_factory=LoopSettings)
    run: RunSpec = field(default_factory=RunSpec)
    tire: TireSpec = field(default_factory=TireSpec)
    noise: NoiseSpec = field(default_factory=NoiseSpec)
    vehicle: str = "corner"
    source: str = field(default="dict", compare=False)
    base_dir: Any = field(default=None, compare=False, repr=False)
    _cache: dict = field(default_factory=dict, init=False, compare=False, repr=False)
    #: What the case did not apply as given (an actuator on a kind that drives none), said in its results.
    notes: tuple = field(default=(), init=False, compare=False, repr=False)
    _given_actuator: Any = field(default=None, init=False, compare=False, repr=False)  # back on a kind that drives it

    def __post_init__(self) -> None:
        where = self.source if self.source != "dict" else "case"
        set_ = object.__setattr__
        set_(self, "model", model_name(self.model, f"{where} [model] name"))
        if self.vehicle not in VEHICLES:
            raise unknown_name_error("[vehicle] kind", str(self.vehicle), VEHICLES, where)
        if self.is_car:
            from .car_case import car_parameters

            set_(self, "parameters", car_parameters(self.parameters, f"{where} [model] parameters", self.base_dir))
        elif self.parameters is None:
            set_(self, "parameters", resolve_parameters(DEFAULT_PARAMETERS, f"{where} [model] parameters"))
        elif not isinstance(self.parameters, ParameterSet):
            try:
                resolved = resolve_parameters(self.parameters, f"{where} [model] parameters", self.base_dir)
            except InputError as exc:  # a parameter file's own error names that file: say which case named it
                raise InputError(str(exc) if where in str(exc) else f"{where} [model] parameters: {exc}") from None
            set_(self, "parameters", resolved)
        specs: dict[str, type[Spec]] = {"controller": ControllerSpec, **TABLES}
        for name, spec in specs.items():
            if not isinstance(getattr(self, name), spec):
                raise TypeError(f"Case.{name} must be a {spec.__name__}, got {type(getattr(self, name)).__name__}")
        if type(self.controller) is not self.kind.spec:  # e.g. ControllerSpec() for passive: the kind's own spec
            set_(self, "controller", controller_spec(self.controller.to_table(), where))
        if not self.kind.force_actuator and self.actuator.kind != "ideal":  # as the command line's columns do
            note = f'[actuator] kind = "{self.actuator.kind}" not applied: {self.kind.name} drives no force actuator'
            set_(self, "notes", (*self.notes, note))
            set_(self, "_given_actuator", self.actuator)
            set_(self, "actuator", ActuatorSpec())
        from .case_keys import check_tables

        check_tables(self, where)

    def __getstate__(self) -> dict:
        state = dict(self.__dict__)
        state["_cache"] = {}  # rebuilt on demand in the receiving process (unpickling updates __dict__)
        return state

    # -- construction ------------------------------------------------------------------------------
    @classmethod
    def from_dict(cls, data: Mapping[str, Any], *, source: str = "dict", base_dir: str | Path | None = None) -> Case:
        """A Case from its tables (``model``, ``road``, ``actuator``, ``controller``, ``loop``, ``run``).

        Raises
        ------
        InputError
            Naming the source, table, key and value, and what is allowed (with the nearest key).
        """
        from .case_keys import case_from_dict

        return case_from_dict(cls, data, source, base_dir)

    @classmethod
    def from_toml(cls, path: str | Path) -> Case:
        """A Case from a case (scenario) file; relative paths in it are relative to its folder."""
        from .tomlfile import read_toml

        path = Path(path)
        return cls.from_dict(read_toml(path, "case file"), source=str(path), base_dir=path.parent)

    def to_dict(self) -> dict[str, Any]:
        """Every table, with the resolved parameter values inline with their provenance.

        ``Case.from_dict(case.to_dict()) == case``.
        """
        return {
            "model": {"name": self.model, "parameters": self.parameters.to_dict()},
            **({"vehicle": {"kind": "car"}} if self.is_car else {}),
            "controller": self.controller.to_table(),
            **{name: getattr(self, name).to_table() for name in TABLES},
        }

    def to_toml(self, path: str | Path, *, overwrite: bool = False) -> Path:
        """Write :meth:`to_dict` as a case file that :meth:`from_toml` reads back equal."""
        import tomli_w

        path = Path(path)
        if path.exists() and not overwrite:
            raise InputError(f"'{path}' exists; pass overwrite=True to replace it")
        path.write_text(tomli_w.dumps(self.to_dict()), encoding="utf-8")
        return path

    def replace(self, **changes: Any) -> Case:
        """A checked copy with some fields replaced (``model``, ``parameters``, a spec, ...)."""
        names = [f.name for f in dataclasses.fields(self) if f.init]
        for name in changes:
            if name not in names:
                raise unknown_name_error("Case field", name, names)
        if "actuator" not in changes and self._given_actuator is not None:  # the actuator as given, for the new kind
            changes = {**changes, "actuator": self._given_actuator}
        return dataclasses.replace(self, **changes)

    def with_value(self, key: str, value: Any, *, keep_identities: bool = False) -> Case:
        """A copy with one dotted key set, as sweeps name them.

        ``"loop.control_rate_hz"``, ``"road.class"``, ``"controller.kind"`` (the options the new
        kind shares with the old one are kept), ``"model.name"``, ``"model.parameters"`` (a set) or
        ``"model.parameters.bushing_stiffness"`` (one value; the provenance records it; with
        ``keep_identities`` the dependent values are re-derived, see
        :meth:`~quartercar.model.ParameterSet.replace`).

        Raises
        ------
        InputError
            For an unknown key, naming the nearest one.
        """
        from .case_keys import with_value

        return with_value(self, key, value, keep_identities)

    def explore(self, ntf=None):
        """This case in the explorer, inline in a notebook (a Panel object; needs ``quartercar[app]``; ``ntf``: a
        :class:`~quartercar.acoustics.NoiseTransfer` or a file, for the ear). ``quartercar explore`` serves it.

        The explorer sits above Case (it uses the studies), so Case reaches it as a plug-in, through the entry
        point group ``quartercar.viewers`` (as controllers come through ``quartercar.controllers``)."""
        from importlib.metadata import entry_points

        viewers = {point.name: point for point in entry_points(group="quartercar.viewers")}
        if "explore" not in viewers:
            raise InputError("the explorer is not installed: pip install 'quartercar[app]'")
        return viewers["explore"].load()(self, ntf)

    def _repr_html_(self) -> str:
        from ._html import case_html

        return case_html(self)

    def keys(self) -> list[str]:
        """Every dotted key :meth:`with_value` accepts (parameter names included)."""
        from .case_keys import keys

        return keys(self)

    # -- the pieces ---------------------------------------------------------------------------------
    def _cached(self, key: str, make, *, road: bool = False, tables: tuple = _ASSEMBLY):
        """``make()`` once per instance, and once per assembly in this process (see ``_SHARED``): what it depends
        on is ``tables`` of :meth:`to_dict` (the model alone depends on ``[model]``) and, with ``road``, the road (the
        LQG's filter assumes its level)."""
        if key not in self._cache:
            if "tables" not in self._cache:
                import json

                data = self.to_dict()
                text = {k: json.dumps(data[k], sort_keys=True, default=str) for k in _ASSEMBLY}
                text["tire"] += f"@{self.rolling_speed!r}"  # the rolling cavity's model depends on the speed
                text["model"] += f"@{self.vehicle}"
                self._cache["tables"] = text
            assembly = tuple(self._cache["tables"][t] for t in tables)
            shared = (assembly, key, self.road if road else None)
            if shared not in _SHARED:
                while len(_SHARED) >= _SHARED_SIZE:
                    del _SHARED[next(iter(_SHARED))]
                _SHARED[shared] = make()
            self._cache[key] = _SHARED[shared]
        return self._cache[key]

    def cached(self, key: str, make, *, road: bool = False, tables: tuple = _ASSEMBLY):
        """What a kind's hook builds for this case, built once per what it depends on (see ``_cached``)."""
        return self._cached(f"kind:{key}", make, road=road, tables=tables)

    @property
    def kind(self) -> ControllerKind:
        """The registered controller kind."""
        return get_kind(self.controller.kind, "[controller] kind")

    @property
    def is_linear(self) -> bool:
        """True when the loop is linear: the kind's law is (passive, LQR, LQG, fixed gains) and no actuator limit
        clips it. A damper as built, an MPC with its bound and a Python controller are not."""
        return self.kind.linear(self.controller) and not self.actuator.limits().active

    @property
    def is_lti(self) -> bool:
        """True when the loop is linear time-invariant as continuous state feedback (passive, LQR, fixed gains): it
        has modes, frequency responses and analytic statistics."""
        return self.kind.is_lti and self.kind.linear(self.controller)

    @property
    def roughness(self):
        """The :class:`~quartercar.road.roughness.RoadRoughness` of a random road, with the tire's enveloping as
        its spectral gain when asked (:func:`~quartercar.road.random_road`), or None (events, profiles)."""
        if "roughness" not in self._cache:
            roughness = self.road.roughness()  # imports no numpy: a Case is made at parser build
            if roughness is not None and self.road.enveloping not in ("auto", "none"):  # auto: point contact
                from .road.drive import random_road

                roughness = random_road(self.road, self.enveloping)
            self._cache["roughness"] = roughness
        return self._cache["roughness"]

    @property
    def is_car(self) -> bool:
        """True for the whole car (``vehicle="car"``; its answers: ``quartercar.car_case``)."""
        return self.vehicle == "car"

    @property
    def default_output(self) -> str:
        """The output a response or a PSD is of when none is named: ``body_acc``, the car's ``seat_acc``."""
        return "seat_acc" if self.is_car else "body_acc"

    @property
    def label(self) -> str:
        """The published variant name: ``P-LFM``, ``A-HFM-RB``, ``A-HFM-RB-AD1``; other kinds by name; the car's
        with ``CAR``: ``A-CAR-HFM-RB``."""
        suffix = "-AD1" if self.actuator.kind == "first-order" else ""
        return f"{self.kind.label}-{'CAR-' if self.is_car else ''}{self.model.upper()}{suffix}"

    @property
    def outputs(self) -> tuple[str, ...]:
        """Recorded outputs: ``[run] outputs``, or the defaults of the controller kind."""
        if self.run.outputs is not None:
            return tuple(self.run.outputs)
        if self.is_car:
            from .car_run import car_outputs

            return tuple(car_outputs(self))
        return tuple(self.kind.outputs(self.controller))

    def build_model(self, damper_damping: float | None = None):
        """The :class:`~quartercar.model.statespace.Model` (no actuator dynamics; ``damper_damping`` [N s/m] in place
        of the model's damper, as one level of a semi-active damper); its modes are checked once."""
        from .model.models import build_model

        def build():
            if self.is_car:
                from .car_case import car_model

                return car_model(self)
            model = build_model(self.model, self.parameters, damper_damping, self.tire, self.rolling_speed)
            if damper_damping is None:
                from .analysis.modal import check_mode_ranges

                check_mode_ranges(model, self.parameters.name)
            return model

        key = "model" if damper_damping is None else f"model:{damper_damping!r}"
        return self._cached(key, build, tables=("model", "tire"))

    @property
    def rolling_speed(self) -> float:
        """The speed [m/s] the model's tire rolls at: the road's when HFM-FR's cavity turns with the wheel
        (``[tire] cavity_rolling``), else 0 (no other model depends on the speed)."""
        tire = self.tire
        return float(self.road.speed_mps) if self.model == "hfm-fr" and tire.cavity and tire.cavity_rolling else 0.0

    def plant(self):
        """The simulated plant, as the kind assembles it: the model with its actuator (and the sensors'
        anti-alias filters when an LQG asks; one plant per damper level for a semi-active kind)."""
        from .car_case import car_plant

        make = (lambda: car_plant(self)) if self.is_car else (lambda: self.kind.plant(self.controller, self))
        return self._cached("plant", make)

    def lqr_design(self):
        """The :class:`~quartercar.control.lqr.LqrDesign` behind the kind's law (LQR, MPC, LQG weights)."""
        self._corner_only("LQR design")
        design = self.kind.design
        if design is None:
            raise InputError(f"controller kind '{self.controller.kind}' has no LQR design")
        return design(self.controller, self)  # the hook caches it (case.cached): it knows what it depends on

    def feedback(self):
        """The LTI law as :class:`~quartercar.model.statespace.StateFeedback` (None: no force)."""
        self._corner_only("single-force state feedback")
        self._require_lti("a state-feedback law")
        return self._cached("feedback", lambda: self.kind.feedback(self.controller, self))  # type: ignore[misc]

    def continuous(self):
        """The continuous counterpart of the loop: ``(LinearSystem from road velocity, [(noise system, PSD), ...])``."""
        self._corner_only("continuous loop from one road")
        make = self.kind.continuous
        if make is None or not self.kind.linear(self.controller):
            self._require_lti("continuous counterpart")
        return self._cached("continuous", lambda: make(self.controller, self), road=True)  # type: ignore[misc]

    def system(self):
        """The continuous loop from road velocity to every output (a
        :class:`~quartercar.model.statespace.LinearSystem`)."""
        self._require_lti("continuous loop")
        return self.continuous()[0]

    def make_controller(self):
        """A fresh controller for one run (a damper-law controller for semi-active kinds)."""
        self._corner_only("controller object")
        return self.kind.make(self.controller, self)

    def prepare(self) -> tuple:
        """The plant (as the kind assembles it) and a fresh controller."""
        return self.plant(), self.make_controller()

    n_steps = property(lambda self: int(round(self.run.duration_s / self.loop.plant_step_s)))

    @property
    def enveloping(self):
        """How the tire meets this road (:class:`~quartercar.road.Enveloping`,
        :func:`~quartercar.road.resolve_enveloping`: ``auto`` is the tandem cam on a surface or an event, the point
        contact on the random road)."""
        if "enveloping" not in self._cache:
            from .road.drive import resolve_enveloping

            corner = self.parameters.front if self.is_car else self.parameters  # a car: one tire (car_case checks)
            self._cache["enveloping"] = resolve_enveloping(self.road, corner, self.tire)
        return self._cache["enveloping"]

    def road_model_notes(self) -> list[str]:
        """Where the bands need the road beyond its model's range (:func:`~quartercar.road.road_model_notes`);
        each is also a :class:`~quartercar.errors.RoadModelWarning` when the road is used."""
        from .metrics.bands import BANDS
        from .road.drive import road_model_notes

        step = self.road_input().description.get("surface_step_m") if self.road.method == "profile" else None
        return road_model_notes(self.road, BANDS, self.enveloping, step)

    def warn_road_model(self) -> None:
        """Say the random road's notes (:meth:`road_model_notes`) as :class:`~quartercar.errors.RoadModelWarning`;
        a surface's come with its record (:func:`~quartercar.road.road_record`). Every method that uses the road
        calls it."""
        if self.road.is_random:
            import warnings

            from .errors import RoadModelWarning

            for note in self.road_model_notes():
                warnings.warn(note, RoadModelWarning, stacklevel=3)

    def road_input(self):
        """The road velocity record (:class:`~quartercar.road.record.RoadInput`; seeded: the same every call): the
        random road, the event or the surface as the tire feels it (:func:`~quartercar.road.road_record`)."""
        from .road.drive import road_record

        return road_record(
            self.road, self.roughness, self.enveloping, self.loop.plant_step_s, self.n_steps, self.run.seed
        )

    # -- what a case answers --------------------------------------------------------------------------
    def _corner_only(self, what: str) -> None:
        if self.is_car:
            raise InputError(
                f"the car has no {what}: that is a corner's; ask the car what it answers: case.bands(), case.psd(), "
                "case.frequency_response(), case.modal(), case.simulate()"
            )

    def _require_lti(self, what: str) -> None:
        if not self.is_lti:
            raise InputError(
                f"controller '{self.controller.kind}' is not a linear time-invariant loop: it has no "
                f'{what}; use the time domain (case.bands(method="time"), '
                "'quartercar bands --method time')"
            )

    def modal(self):
        """Complex modal analysis of the loop (:class:`~quartercar.analysis.modal.ModalResult`)."""
        from .analysis.modal import modal_analysis

        if self.is_car:
            from .analysis.car import car_modes
            from .car_case import car_loop

            return car_modes(self.cached("car_loop", lambda: car_loop(self)))
        self._require_lti("modes")
        return modal_analysis(self.system())

    def frequency_response(self, output=None, frequencies_hz=None, wheel: str = "all"):
        """``H(j 2 pi f)`` from road velocity to ``output`` (a name or a list; default ``body_acc``, the car's
        ``seat_acc``); default grid 0.1-500 Hz. The car's (``wheel``): ``"all"``, the four wheels on one road, the
        rear ``L / v`` later; or one wheel's road alone."""
        from .analysis.frequency import frequency_response
        from .case_answers import checked_frequencies

        output = output or self.default_output
        frequencies_hz = None if frequencies_hz is None else checked_frequencies(frequencies_hz)
        if self.is_car:
            from .car_case import car_frequency_response

            return car_frequency_response(self, output, frequencies_hz, wheel)
        if wheel != "all":
            raise InputError(f"wheel = {wheel!r} is the car's (vehicle='car'); a corner has one road")
        self._require_lti("frequency response")
        return frequency_response(self.system(), frequencies_hz, outputs=output, name=self.label)

    def method(self, method: str = "auto") -> str:
        """The band method a request resolves to: ``"sampled"``, ``"continuous"`` or ``"time"``.

        ``"auto"``: the exact sampled-data loop when a linear digital law exerts a force (LQR, LQG, fixed gains, a
        registered linear kind), the continuous loop when none does (passive: the car itself), the time domain
        for a nonlinear loop (MPC, semi-active, a damper as built, actuator limits) or a deterministic road.
        ``"analytic"`` is the earlier name of ``"continuous"``.

        Raises
        ------
        InputError
            For an unknown method, or ``"sampled"`` / ``"continuous"`` on a loop that has no such form (naming
            the time domain).
        """
        from .case_answers import resolve_method

        return resolve_method(self, method)

    def sampled(self, outputs=None):
        """The digital loop lifted to the control rate (:class:`~quartercar.analysis.sampled.SampledLoop`), for the
        band statistics' outputs (and ``outputs``)."""
        from .analysis.sampled import sampled_loop

        self._corner_only("lifted loop")
        self.method("sampled")
        road = self._random_road("the exact sampled-data analysis")
        names = sorted({*_SAMPLED_OUTPUTS, *(outputs or ())})
        law = self._cached("law", lambda: self.kind.sampled(self.controller, self), road=True)  # type: ignore[misc]
        return self._cached(
            f"sampled:{','.join(names)}", lambda: sampled_loop(self.plant(), law, self.loop, road, names), road=True
        )

    def bands(self, method: str = "auto"):
        """Band RMS values, force RMS and W_k comfort (:class:`~quartercar.metrics.bands.BandStatistics`).

        ``method`` (:meth:`method`): ``"sampled"``, exact statistics of the digital loop that runs, without
        simulation (``docs/model.md``, "Exact sampled-data analysis"; also the wheel-to-body coherence per band);
        ``"continuous"`` (or ``"analytic"``), exact integrals of the continuous counterpart (for the LQG its
        Kalman-Bucy form with the sensor noise as further inputs); ``"time"``, the simulation of :meth:`simulate`;
        ``"auto"`` (default) the exact one that describes the loop as it runs.
        """
        from .case_answers import band_statistics

        return band_statistics(self, method)

    def psd(self, output: str | None = None, frequencies_hz=None, method: str = "auto"):
        """The one-sided PSD of ``output`` on the random road [unit^2/Hz] (e.g. ``(m/s^2)^2/Hz`` for ``body_acc``).

        Exact, at ``frequencies_hz`` (default 0.1-500 Hz, log grid); ``method`` as in :meth:`bands`: ``"sampled"``,
        the digital loop's time-averaged PSD with its folded lines ``|k f_c +- f_m|``; ``"continuous"``, the
        continuous loop's (with the road's high-pass and enveloping, the LQG's sensor noise). A simulation's:
        :meth:`~quartercar.engine.SimulationResult.psd`.

        Examples
        --------
        >>> psd = Case("lfm").psd("body_acc", [1.0, 10.0])
        >>> psd.shape
        (2,)
        """
        from .case_answers import output_psd

        return output_psd(self, output, frequencies_hz, method)

    def _random_road(self, what: str):
        exact = self.kind.continuous is not None or self.kind.sampled is not None or self.is_car  # the car: its own
        if not self.is_linear or not exact:
            self._require_lti(what)
        if self.roughness is None:
            raise InputError(
                f'{what} needs a random road; [road] method = "{self.road.method}" is deterministic: use the time '
                'domain (case.bands(method="time"), case.simulate().psd(...))'
            )
        return self.roughness

    def simulate(self, progress: bool | None = False, prepared: tuple | None = None):
        """Run the sampled-data loop (:class:`~quartercar.engine.result.SimulationResult`) with the kind's runner.

        ``prepared``: a ``(plant, controller)`` pair from :meth:`prepare` to reuse, or to read the
        controller's own records afterwards (e.g. the MPC's solve statistics).
        """
        from .metrics.validity import check_record

        if self.is_car:
            from .car_run import car_simulate

            self.warn_road_model()
            return car_simulate(self)
        plant, controller = prepared or self.prepare()
        self.warn_road_model()
        result = self.kind.runner(self, plant, controller, progress)
        check_record(self, result)  # warns where the wheel would lift off
        return result
