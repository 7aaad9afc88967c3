"""Named state-space systems: the :class:`Model` (inputs: actuator force and road velocity)
and the :class:`LinearSystem` it becomes once the force is decided (open or closed loop).

States, inputs and outputs carry names so that gains, responses and signals are
looked up by meaning (``"body_acc"``), never by position. Each degree of
freedom (a node's displacement state) remembers its node, mass and mode label,
which the modal analysis uses to label modes.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from ..errors import InputError, unknown_name_error

__all__ = ["DegreeOfFreedom", "Model", "LinearSystem", "StateFeedback", "closed_loop", "as_linear_system"]


@dataclass(frozen=True)
class DegreeOfFreedom:
    """A node's displacement state: which state it is, the node's mass [kg] and mode label."""

    node: str
    label: str
    mass: float
    state: str


def _names_index(names: Sequence[str], wanted: Sequence[str] | str | None, what: str) -> list[int]:
    if wanted is None:
        return list(range(len(names)))
    if isinstance(wanted, str):
        wanted = [wanted]
    index = []
    for name in wanted:
        if name not in names:
            raise unknown_name_error(what, name, names)
        index.append(list(names).index(name))
    return index


@dataclass(frozen=True)
class LinearSystem:
    """``x' = A x + B w``, ``y = C x + D w`` with the road velocity ``w`` [m/s] as input.

    Attributes
    ----------
    A : ndarray, shape (n, n)
    B : ndarray, shape (n,)
    C : ndarray, shape (p, n)
    D : ndarray, shape (p,)
    state_names, output_names : tuple of str
    dofs : tuple of DegreeOfFreedom
    name : str
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    state_names: tuple[str, ...]
    output_names: tuple[str, ...]
    dofs: tuple[DegreeOfFreedom, ...] = ()
    name: str = ""

    def select(self, outputs: Sequence[str] | str | None) -> LinearSystem:
        """The same system keeping only the named outputs (in the given order)."""
        idx = _names_index(self.output_names, outputs, "output")
        return replace(self, C=self.C[idx], D=self.D[idx], output_names=tuple(self.output_names[i] for i in idx))

    @property
    def poles(self) -> np.ndarray:
        """Eigenvalues of ``A`` [rad/s]."""
        return np.linalg.eigvals(self.A)

    def is_stable(self) -> bool:
        """True when every pole has a negative real part."""
        return bool(np.all(self.poles.real < 0))

    def to_scipy(self):
        """The system as :class:`scipy.signal.StateSpace` (input: road velocity)."""
        from scipy import signal

        return signal.StateSpace(self.A, self.B[:, None], self.C, self.D[:, None])

    def to_control(self):
        """The system as :class:`control.StateSpace` with state, input and output names."""
        import control

        return control.ss(
            self.A,
            self.B[:, None],
            self.C,
            self.D[:, None],
            name=self.name or None,
            states=list(self.state_names),
            inputs=["road_vel"],
            outputs=list(self.output_names),
        )


@dataclass(frozen=True)
class Model:
    """A quarter-vehicle model: ``x' = A x + B_u u + B_w w``, ``y = C x + D_u u + D_w w``.

    ``u`` is the actuator input [N] (the force itself for an ideal actuator, the
    force command when the model includes actuator dynamics) and ``w`` the road
    vertical velocity [m/s]. States are node displacements relative to the road
    [m], absolute velocities of nodes with mass [m/s] and any actuator states.

    Attributes
    ----------
    A : ndarray, shape (n, n)
    B_u, B_w : ndarray, shape (n,)
    C : ndarray, shape (p, n)
    D_u, D_w : ndarray, shape (p,)
    state_names, output_names : tuple of str
    dofs : tuple of DegreeOfFreedom
    name : str
    """

    A: np.ndarray
    B_u: np.ndarray
    B_w: np.ndarray
    C: np.ndarray
    D_u: np.ndarray
    D_w: np.ndarray
    state_names: tuple[str, ...]
    output_names: tuple[str, ...]
    dofs: tuple[DegreeOfFreedom, ...] = ()
    name: str = ""
    notes: dict = field(default_factory=dict, compare=False)

    @property
    def n_states(self) -> int:
        return len(self.state_names)

    def output(self, name: str) -> tuple[np.ndarray, float, float]:
        """``(c, d_u, d_w)`` of the named output."""
        i = _names_index(self.output_names, name, f"output of model '{self.name}'")[0]
        return self.C[i], float(self.D_u[i]), float(self.D_w[i])

    def open_loop(self) -> LinearSystem:
        """The passive system (``u = 0``) from road velocity to the outputs."""
        return LinearSystem(
            self.A, self.B_w, self.C, self.D_w, self.state_names, self.output_names, self.dofs, self.name
        )

    def to_scipy(self):
        """The model as :class:`scipy.signal.StateSpace` with inputs ``[u, w]``."""
        from scipy import signal

        return signal.StateSpace(
            self.A, np.column_stack([self.B_u, self.B_w]), self.C, np.column_stack([self.D_u, self.D_w])
        )

    def to_control(self):
        """The model as :class:`control.StateSpace` with inputs ``["force", "road_vel"]`` and names."""
        import control

        return control.ss(
            self.A,
            np.column_stack([self.B_u, self.B_w]),
            self.C,
            np.column_stack([self.D_u, self.D_w]),
            name=self.name or None,
            states=list(self.state_names),
            inputs=["force", "road_vel"],
            outputs=list(self.output_names),
        )


@dataclass(frozen=True)
class StateFeedback:
    """A state-feedback law ``u = -K x`` with the gain [N per state unit] named by state.

    When applied to a model with more states than ``state_names`` (e.g. the
    actuator state of a model with actuator lag, for a gain designed without it:
    "emulation"), the missing states get zero gain.
    """

    gain: np.ndarray
    state_names: tuple[str, ...]

    def aligned(self, state_names: Sequence[str]) -> np.ndarray:
        """The gain as a row over ``state_names`` (zero where this law has no entry)."""
        extra = [s for s in self.state_names if s not in state_names]
        if extra:
            raise InputError(
                f"the feedback gain has states {extra} that the model does not have "
                f"(model states: {', '.join(state_names)})"
            )
        row = np.zeros(len(state_names))
        for name, value in zip(self.state_names, self.gain):
            row[list(state_names).index(name)] = value
        return row

    def to_dict(self) -> dict[str, float]:
        return {name: float(k) for name, k in zip(self.state_names, self.gain)}


def closed_loop(model: Model, feedback: StateFeedback | None) -> LinearSystem:
    """Close ``u = -K x`` around ``model``; the result has road velocity as its only input.

    Notes
    -----
    ``A_cl = A - B_u K``, ``C_cl = C - D_u K``; ``B`` and ``D`` are those of ``w``.
    ``feedback=None`` gives the open (passive) loop.
    """
    if not isinstance(model, Model):
        raise TypeError(f"closed_loop needs a Model (inputs u and w), got {type(model).__name__}")
    if feedback is None:
        return model.open_loop()
    k = feedback.aligned(model.state_names)
    return LinearSystem(
        model.A - np.outer(model.B_u, k),
        model.B_w,
        model.C - np.outer(model.D_u, k),
        model.D_w,
        model.state_names,
        model.output_names,
        model.dofs,
        model.name,
    )


def as_linear_system(system: object, what: str = "system") -> LinearSystem:
    """``system`` as a :class:`LinearSystem`: a :class:`Model` becomes its passive (open) loop.

    Raises
    ------
    TypeError
        Naming what was given and what is expected.
    """
    if isinstance(system, LinearSystem):
        return system
    if isinstance(system, Model):
        return system.open_loop()
    expected = "a LinearSystem (closed_loop(model, feedback), model.open_loop()) or a Model (its passive loop)"
    if hasattr(system, "system") and callable(system.system):
        expected += "; for a Case pass case.system()"
    raise TypeError(f"{what} must be {expected}, got {type(system).__name__}")
