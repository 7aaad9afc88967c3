"""The loop of a semi-active damper as built: force tables, the valve's lag and end stops, at the plant rate.

``docs/model.md``, "Semi-active dampers as built". The linear part stays exact: each command level is a
linear plant with that level's coefficient ``c_l`` in place of the model's damper, discretised exactly
(ZOH) at the plant step. At every plant step the valve state ``s`` selects the nearest level's maps; what
the damper does beyond ``c_l v`` (its table ``F(v; s)``, nonlinear and between levels) and the end stops'
force enter as a residual force ``u = c_l v - F + F_stop`` through the model's force input, which acts at
the damper's own nodes, held over the step. On HFM-RB the damper sits on the massless top-mount node, so
``v`` itself depends on ``u``: the node's algebraic equation ``v (1 - d c_l) + d F(v; s) = c_v x + d F_stop``
is solved exactly for the piecewise-linear table every step (``_kernels._damper_velocity``), never
explicitly, which is what keeps the loop stable up to ``c_max`` (tested). A linear table and a valve at a
level leave ``u = 0``: the plant is then exactly the switched loop's.

The whole loop, the built-in skyhook / groundhook / hybrid law included, runs compiled
(``_kernels.damper_loop``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..control.damper import DamperTables, EndStops
from ..errors import InputError, check_finite_number, unknown_name_error
from ..model.outputs import DAMPER_LOOP_SIGNALS
from ..model.statespace import Model
from ..road.record import RoadInput
from ..specs.run import LoopSettings
from .lifted import discretize
from .loop import _check_road
from .result import SimulationResult

__all__ = ["COMMAND_MODES", "DamperSetup", "simulate_damper_loop"]

#: How the law's request reaches the valve: the nearest level, any value in the range, or c_min / c_max.
COMMAND_MODES = {"stepped": 0, "continuous": 1, "on-off": 2}
#: Signals the loop records besides the plant's outputs (``damper_vel`` is the plant's output: the relative
#: velocity of the simulated states with the applied force in it, independent of the solve's own ``v``).
DAMPER_SIGNALS = ("damper_force", *DAMPER_LOOP_SIGNALS)


@dataclass(frozen=True)
class DamperSetup:
    """What the damper is: its tables, its valve and its command, and the end stops (None: none)."""

    tables: DamperTables
    valve_time_constant_s: float = 0.0
    command: str = "stepped"
    stops: EndStops | None = None

    def __post_init__(self) -> None:
        check_finite_number(self.valve_time_constant_s, "valve_time_constant_s [s]", minimum=0.0)
        if self.command not in COMMAND_MODES:
            raise unknown_name_error("valve command", self.command, COMMAND_MODES)


def simulate_damper_loop(
    plants: Sequence[Model],
    coefficients: np.ndarray,
    law,
    setup: DamperSetup,
    road: RoadInput,
    loop: LoopSettings,
    outputs: Sequence[str],
    transient_s: float = 2.0,
    settings: dict | None = None,
) -> SimulationResult:
    """Run the damper loop over the whole road record.

    Parameters
    ----------
    plants : sequence of Model
        One per level, the level's coefficient [N s/m] (``coefficients``) in place of the model's damper.
    law : DamperLaw or None
        The built-in law (``alpha``, ``c_sky``, ``c_ground``); None: the valve stays at level 0 (a passive
        damper as built).
    setup : DamperSetup
    road, loop, outputs, transient_s, settings
        As in :func:`quartercar.engine.simulate_loop`; the delay must be whole control periods. Besides
        the plant's outputs, ``damper_force`` is the force the damper applied [N], ``valve_state`` the
        valve's (fractional) level and ``stop_force`` the end stops' extension force [N].

    Returns
    -------
    SimulationResult
        ``commands``: the valve target chosen at each control instant (a level index).
    """
    w = _check_road(road, loop)
    N = loop.steps_per_period
    if loop.delay_steps % N:
        raise InputError(f"a damper loop needs a delay of whole control periods; got {loop.delay_s:g} s")
    tables = setup.tables
    L = len(plants)
    if tables.levels != L:
        raise InputError(f"the damper has {L} levels but its force table has {tables.levels}")
    first = plants[0]
    for name in outputs:
        if name == "force" or (name not in first.output_names and name not in DAMPER_SIGNALS):
            allowed = [o for o in first.output_names if o != "force"] + list(DAMPER_SIGNALS)
            raise unknown_name_error("output of a damper loop", name, allowed)
    plant_outputs = [o for o in outputs if o not in DAMPER_SIGNALS]
    h = loop.plant_step_s
    maps = [discretize(p.A, np.column_stack([p.B_u, p.B_w]), h) for p in plants]
    idx = [first.output_names.index(o) for o in plant_outputs]
    arrays = {
        "phis": np.array([phi for phi, _ in maps]),
        "gus": np.array([g[:, 0] for _, g in maps]),
        "gws": np.array([g[:, 1] for _, g in maps]),
        "Cs": np.array([p.C[idx] for p in plants]).reshape(L, len(idx), first.n_states),
        "Dus": np.array([p.D_u[idx] for p in plants]).reshape(L, len(idx)),
        "Dws": np.array([p.D_w[idx] for p in plants]).reshape(L, len(idx)),
        "cv": np.array([p.output("damper_vel")[0] for p in plants]),
        "dv": np.array([p.output("damper_vel")[1] for p in plants]),
    }
    defl, d_u, _ = first.output("susp_defl")
    if d_u != 0.0:
        raise InputError(f"model '{first.name}': the suspension deflection feels the force directly")
    stops = setup.stops
    stop_args = (
        np.zeros(4)
        if stops is None
        else np.array(
            [
                stops.bump_clearance_m,
                stops.rebound_clearance_m,
                stops.bump_stiffness_n_per_m,
                stops.rebound_stiffness_n_per_m,
            ]
        )
    )
    coefficients = np.asarray(coefficients, dtype=float)
    if law is None:
        mode, law_args, s0 = 3, np.zeros(7), 0.0
    else:
        mode, s0 = COMMAND_MODES[setup.command], float(L // 2)
        body, hub = first.state_names.index("body_vel"), first.state_names.index("hub_vel")
        law_args = np.array([law.alpha, law.c_sky, law.c_ground, body, hub, coefficients[0], coefficients[-1]])
    tau = setup.valve_time_constant_s
    decay = float(np.exp(-h / tau)) if tau > 0 else 0.0
    mean = float(-np.expm1(-h / tau) * tau / h) if tau > 0 else 0.0  # the valve's mean over a step, per unit
    K = -(-w.size // N)
    Y = np.empty((len(idx), w.size))
    rec = np.empty((4, w.size))
    targets = np.zeros(K)
    from .kernels import damper_loop

    damper_loop(  # type: ignore[call-arg]  # numba types the dispatcher loosely
        *(np.ascontiguousarray(arrays[k]) for k in ("phis", "gus", "gws", "Cs", "Dus", "Dws", "cv", "dv")),
        coefficients,
        tables.velocity_m_s,
        np.ascontiguousarray(tables.force_n),
        np.ascontiguousarray(w),
        N,
        loop.delay_steps // N,
        decay,
        mean,
        mode,
        law_args,
        stop_args,
        np.ascontiguousarray(defl),
        s0,
        Y,
        rec,
        targets,
    )
    if not np.all(np.isfinite(Y)) or np.abs(Y).max(initial=0.0) > 1e12:
        raise InputError("the damper loop diverged")
    recorded = dict(zip(DAMPER_SIGNALS, rec[[0, 2, 3]]))
    signals = {o: (recorded[o] if o in recorded else Y[plant_outputs.index(o)]) for o in outputs}
    return SimulationResult(signals, 1.0 / h, targets, loop.control_rate_hz, transient_s, dict(settings or {}))
