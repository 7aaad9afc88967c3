"""Complex modal analysis (``docs/model.md``, "Mode labels").

For each complex pole pair ``l`` of the system matrix: damped natural frequency
``|Im l| / 2 pi`` [Hz], undamped ``|l| / 2 pi`` [Hz], damping ratio ``-Re l / |l|``,
the mode shape over the displacement degrees of freedom, its kinetic-energy shares
``m_i |phi_i|^2``, and a label: the node (body, wheel, ring, top-mount, ...) with the largest
share of the mode's participation factors ``|v_i w_i|`` (right and left eigenvectors), which
needs no mass, so a massless node (the top mount) gets its own real pole on every vehicle.
Real poles (the massless top-mount node gives one, the actuator another) are listed separately.
"""

from __future__ import annotations

import warnings
from dataclasses import asdict, dataclass

import numpy as np

from ..errors import ParameterWarning
from ..model.statespace import LinearSystem, Model, as_linear_system

__all__ = [
    "Mode",
    "RealPole",
    "ModalResult",
    "modal_analysis",
    "modal_deviation",
    "check_mode_ranges",
    "MODE_RANGES_HZ",
]


@dataclass(frozen=True)
class Mode:
    """One oscillatory mode (a complex pole pair).

    Attributes
    ----------
    label : str
        Dominant degree of freedom (by kinetic energy share).
    damped_frequency_hz, natural_frequency_hz : float
        [Hz]
    damping_ratio : float
        [-]
    pole : complex
        The pole with positive imaginary part [rad/s].
    shape : dict
        Node -> complex displacement amplitude, normalised to the largest = 1 (phase 0).
    energy_share : dict
        Node -> share of the kinetic energy ``m |phi|^2`` (sums to 1 over nodes with mass).
    """

    label: str
    damped_frequency_hz: float
    natural_frequency_hz: float
    damping_ratio: float
    pole: complex
    shape: dict
    energy_share: dict

    def to_dict(self) -> dict:
        return {
            "label": self.label,
            "damped_frequency_hz": self.damped_frequency_hz,
            "natural_frequency_hz": self.natural_frequency_hz,
            "damping_ratio": self.damping_ratio,
            "pole_real": self.pole.real,
            "pole_imag": self.pole.imag,
            "shape": {
                k: {"magnitude": abs(v), "phase_deg": float(np.degrees(np.angle(v)))} for k, v in self.shape.items()
            },
            "energy_share": dict(self.energy_share),
        }


@dataclass(frozen=True)
class RealPole:
    """A real pole ``l`` [rad/s]: corner frequency ``|l| / 2 pi`` [Hz], time constant ``-1/l`` [s]."""

    pole: float
    corner_frequency_hz: float
    time_constant_s: float
    label: str

    def to_dict(self) -> dict:
        return asdict(self)


@dataclass(frozen=True)
class ModalResult:
    """The modes and real poles of one system, sorted by frequency."""

    model: str
    modes: tuple[Mode, ...]
    real_poles: tuple[RealPole, ...]

    def mode(self, label: str) -> Mode:
        """The lowest-frequency mode with the given label."""
        for mode in self.modes:
            if mode.label == label:
                return mode
        raise KeyError(f"no '{label}' mode in {self.model}; labels: {[m.label for m in self.modes]}")

    def to_dict(self) -> dict:
        return {
            "model": self.model,
            "modes": [m.to_dict() for m in self.modes],
            "real_poles": [p.to_dict() for p in self.real_poles],
        }

    def _repr_html_(self) -> str:
        from .._html import frame_html

        return frame_html(self.to_frame().set_index(["kind", "label"]), f"modes of {self.model}")

    def to_frame(self):
        """One row per mode and real pole (``kind`` column), as a :class:`pandas.DataFrame`."""
        import pandas as pd

        rows = [
            {
                "model": self.model,
                "kind": "mode",
                "label": m.label,
                "damped_frequency_hz": m.damped_frequency_hz,
                "natural_frequency_hz": m.natural_frequency_hz,
                "damping_ratio": m.damping_ratio,
            }
            for m in self.modes
        ]
        rows += [
            {
                "model": self.model,
                "kind": "real pole",
                "label": p.label,
                "damped_frequency_hz": 0.0,
                "natural_frequency_hz": p.corner_frequency_hz,
                "damping_ratio": 1.0,
            }
            for p in self.real_poles
        ]
        return pd.DataFrame(rows)


def _node_states(system: LinearSystem) -> dict[str, list[int]]:
    """Each node's states: its displacement and, for a node with mass, its velocity (``<node>_vel``)."""
    names = list(system.state_names)
    return {
        dof.node: [names.index(dof.state)] + ([names.index(f"{dof.node}_vel")] if f"{dof.node}_vel" in names else [])
        for dof in system.dofs
    }


def _label(participation: np.ndarray, system: LinearSystem, states: dict[str, list[int]]) -> str:
    """The node that takes the largest share of a mode's participation factors ``|v_i w_i|`` (right and left
    eigenvector, summed over the node's states), massless nodes included; a mode in which the non-mechanical states
    (actuator, filter) take more than any node is named by its largest state."""
    labels = {dof.node: dof.label for dof in system.dofs}
    if not states:
        return system.state_names[int(np.argmax(participation))] if participation.size else "state"
    share = {node: float(participation[index].sum()) for node, index in states.items()}
    node = max(share, key=lambda k: share[k])
    mechanical = {i for index in states.values() for i in index}
    others = [(p, i) for i, p in enumerate(participation) if i not in mechanical]
    if others and max(others)[0] > share[node]:
        return system.state_names[max(others)[1]]
    return labels[node]


def _shape(vector: np.ndarray, system: LinearSystem) -> tuple[dict, dict]:
    """Normalised displacement shape and kinetic-energy share ``m_i |phi_i|^2`` of an eigenvector."""
    index = {name: i for i, name in enumerate(system.state_names)}
    amplitudes = {dof.node: vector[index[dof.state]] for dof in system.dofs}
    energy = {dof.node: dof.mass * abs(amplitudes[dof.node]) ** 2 for dof in system.dofs if dof.mass > 0}
    total = sum(energy.values())
    if not amplitudes:
        return {}, {}
    ref = max(amplitudes.values(), key=abs)
    shape = {k: complex(v / ref) if ref != 0 else 0j for k, v in amplitudes.items()}
    share = {k: float(e / total) if total > 0 else 0.0 for k, e in energy.items()}
    return shape, share


def modal_analysis(system: Model | LinearSystem) -> ModalResult:
    """Complex modal analysis of a model (passive) or a closed loop.

    Parameters
    ----------
    system : Model or LinearSystem
        A :class:`~quartercar.model.Model` is analysed passive (``u = 0``).

    Returns
    -------
    ModalResult

    Examples
    --------
    >>> from quartercar import build_model
    >>> result = modal_analysis(build_model("lfm"))
    >>> [m.label for m in result.modes]
    ['body', 'wheel']
    >>> round(result.mode("body").damped_frequency_hz, 3)
    1.216
    """
    system = as_linear_system(system, "modal_analysis: system")
    values, vectors = np.linalg.eig(system.A)
    participation = np.abs(vectors * np.linalg.inv(vectors).T)  # [state i, mode k] = |v_ik w_ki|
    states = _node_states(system)
    modes, real = [], []
    scale = np.max(np.abs(values)) if values.size else 1.0
    for k, (value, vector) in enumerate(zip(values, vectors.T)):
        is_real = abs(value.imag) <= 1e-9 * scale
        label = _label(participation[:, k], system, states)
        shape, share = _shape(vector, system)
        if is_real:
            lam = float(value.real)
            real.append(RealPole(lam, abs(lam) / (2 * np.pi), -1.0 / lam if lam != 0 else np.inf, label))
        elif value.imag > 0:
            modes.append(
                Mode(
                    label,
                    float(value.imag / (2 * np.pi)),
                    float(abs(value) / (2 * np.pi)),
                    float(-value.real / abs(value)),
                    complex(value),
                    shape,
                    share,
                )
            )
    modes.sort(key=lambda m: m.natural_frequency_hz)
    real.sort(key=lambda p: -p.pole)
    return ModalResult(system.name, tuple(modes), tuple(real))


def modal_deviation(
    reference: ModalResult, other: ModalResult, labels: tuple[str, ...] = ("body", "wheel")
) -> dict[str, dict[str, float]]:
    """Relative deviation of the labelled modes of ``other`` from ``reference``.

    Returns
    -------
    dict
        ``{label: {"reference_hz", "model_hz", "deviation", "damping_ratio_reference",
        "damping_ratio_model"}}`` with the damped frequencies and
        ``deviation = (f_model - f_reference) / f_reference`` [-].
    """
    out = {}
    for label in labels:
        ref, mod = reference.mode(label), other.mode(label)
        out[label] = {
            "reference_hz": ref.damped_frequency_hz,
            "model_hz": mod.damped_frequency_hz,
            "deviation": (mod.damped_frequency_hz - ref.damped_frequency_hz) / ref.damped_frequency_hz,
            "damping_ratio_reference": ref.damping_ratio,
            "damping_ratio_model": mod.damping_ratio,
        }
    return out


#: Ranges of the passive body and wheel modes of road vehicles [Hz] (``docs/model.md``, "Plausibility").
MODE_RANGES_HZ = {"body": (0.5, 3.0), "wheel": (5.0, 25.0)}


def check_mode_ranges(model, parameters: str) -> None:
    """Warn when the passive model has no oscillatory body mode, or a body or wheel mode outside its range."""
    modes = {m.label: m for m in modal_analysis(model).modes}
    place = f"model '{model.name}' of parameter set '{parameters}'"
    for label, (low, high) in MODE_RANGES_HZ.items():
        if label not in modes:
            warnings.warn(
                f"{place} has no oscillatory {label} mode (its poles are real): check the stiffness and mass "
                "units (a spring in N/mm written as N/m?)",
                ParameterWarning,
                stacklevel=4,
            )
        elif not low <= modes[label].damped_frequency_hz <= high:
            warnings.warn(
                f"{place}: the {label} mode at {modes[label].damped_frequency_hz:.3g} Hz is outside the range of "
                f"road vehicles ({low:g}-{high:g} Hz); check the stiffness and mass units",
                ParameterWarning,
                stacklevel=4,
            )
