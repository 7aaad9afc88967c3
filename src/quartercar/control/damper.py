"""A semi-active damper as built: force-velocity tables per valve level, the valve's lag and end stops.

``docs/model.md``, "Semi-active dampers as built". The characteristic of each command level is a
piecewise-linear table ``F(v)`` [N] of the damper's extension rate ``v`` [m/s] (rebound ``v > 0``,
compression ``v < 0``), on one velocity grid shared by every level, with ``F(0) = 0``, ``F`` nondecreasing
and ``F v >= 0`` (a damper only dissipates); beyond the grid each level continues with its end
segments' slopes. Between two levels the force is interpolated linearly in the valve state, so a
continuous valve position has a characteristic too. A linear damper is the two-segment table ``c v``.

End stops are piecewise-linear springs on the suspension deflection beyond a clearance: a bump stop in
compression, a rebound stop in extension, each with its stiffness.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import InputError, check_finite_number

__all__ = ["DamperTables", "EndStops", "load_damper_tables"]


@dataclass(frozen=True)
class DamperTables:
    """Force tables of every command level on one velocity grid.

    Attributes
    ----------
    velocity_m_s : ndarray, shape (m,)
        Strictly increasing, containing 0.
    force_n : ndarray, shape (levels, m)
        ``force_n[i, j]`` = ``F_i(velocity_m_s[j])``; levels ordered from the softest to the hardest.
    source : str
        Where the tables came from (a file, or "linear").
    """

    velocity_m_s: np.ndarray
    force_n: np.ndarray
    source: str = "linear"

    def __post_init__(self) -> None:
        v = np.asarray(self.velocity_m_s, dtype=float)
        F = np.atleast_2d(np.asarray(self.force_n, dtype=float))
        where = self.source
        if v.ndim != 1 or v.size < 2 or F.shape[1] != v.size:
            raise InputError(f"{where}: a force table needs at least two velocities and one force per velocity")
        if not (np.all(np.isfinite(v)) and np.all(np.isfinite(F))):
            bad = np.argwhere(~np.isfinite(F))
            at = f"level {bad[0][0]}, velocity row {bad[0][1]}" if bad.size else "the velocity column"
            raise InputError(f"{where}: the force table has a non-finite value ({at})")
        if np.any(np.diff(v) <= 0):
            j = int(np.argmax(np.diff(v) <= 0))
            raise InputError(f"{where}: velocities must increase strictly; row {j + 1} ({v[j + 1]:g} m/s) does not")
        zero = np.flatnonzero(v == 0.0)
        if zero.size != 1:
            raise InputError(f"{where}: the velocity grid must contain 0 m/s (F(0) = 0)")
        for i, row in enumerate(F):
            if row[zero[0]] != 0.0:
                raise InputError(f"{where}: level {i} has F(0) = {row[zero[0]]:g} N; a damper gives no force at rest")
            if np.any(np.diff(row) < 0):
                j = int(np.argmax(np.diff(row) < 0))
                raise InputError(
                    f"{where}: level {i} is not monotonic: F falls from {row[j]:g} N at {v[j]:g} m/s to "
                    f"{row[j + 1]:g} N at {v[j + 1]:g} m/s (a damper's force rises with its speed)"
                )
            if np.any(row * v < 0):
                raise InputError(f"{where}: level {i} has F v < 0 somewhere: a damper only dissipates")
        object.__setattr__(self, "velocity_m_s", v)
        object.__setattr__(self, "force_n", F)

    @classmethod
    def linear(cls, coefficients, v_max_m_s: float = 1.0) -> DamperTables:
        """``F_i = c_i v``: the linear damper (two segments, exact everywhere by extrapolation)."""
        c = np.asarray(coefficients, dtype=float)
        v = np.array([-v_max_m_s, 0.0, v_max_m_s])
        return cls(v, np.outer(c, v), "linear")

    @property
    def levels(self) -> int:
        return self.force_n.shape[0]

    def force(self, velocity_m_s, valve_state: float = 0.0) -> np.ndarray:
        """``F(v)`` [N] at a (fractional) valve state in ``[0, levels - 1]``, extrapolated beyond the grid."""
        F = self._blend(valve_state)
        v = np.asarray(velocity_m_s, dtype=float)
        x = self.velocity_m_s
        inner = np.interp(v, x, F)
        low = F[0] + (v - x[0]) * (F[1] - F[0]) / (x[1] - x[0])
        high = F[-1] + (v - x[-1]) * (F[-1] - F[-2]) / (x[-1] - x[-2])
        return np.where(v < x[0], low, np.where(v > x[-1], high, inner))

    def node_velocity(self, a: float, d: float, c: float, valve_state: float = 0.0) -> float:
        """The ``v`` [m/s] that solves ``v (1 - d c) + d F(v; s) = a`` exactly: the damper velocity of a plant
        with the coefficient ``c`` inside it whose damper velocity is ``a + d u`` under the residual force ``u``
        (``quartercar.engine.damper``; the compiled loop has its own copy, ``_kernels._damper_velocity``)."""
        if d == 0.0:
            return float(a)
        grid = self.velocity_m_s
        g = grid * (1.0 - d * c) + d * self._blend(valve_state)
        j = int(np.clip(np.searchsorted(g, a) - 1, 0, g.size - 2))  # the segment, or an end one extended
        return float(grid[j] + (a - g[j]) * (grid[j + 1] - grid[j]) / (g[j + 1] - g[j]))

    def _blend(self, valve_state: float) -> np.ndarray:
        s = min(max(float(valve_state), 0.0), self.levels - 1.0)
        i = min(int(math.floor(s)), self.levels - 2) if self.levels > 1 else 0
        if self.levels == 1:
            return self.force_n[0]
        theta = s - i
        return (1.0 - theta) * self.force_n[i] + theta * self.force_n[i + 1]


def load_damper_tables(path: str | Path, levels: int | None = None) -> DamperTables:
    """Force tables from a CSV file: a ``velocity_m_s`` column, then one force column [N] per level (softest first).

    Raises
    ------
    InputError
        Naming the file, the column or row, and what is allowed.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError(f"damper table '{path}' does not exist")
    try:
        text = path.read_text()
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"damper table '{path}' cannot be read as text ({exc})") from None
    lines = [line for line in text.splitlines() if line.strip() and not line.lstrip().startswith("#")]
    if len(lines) < 3:
        raise InputError(f"damper table '{path}': a header and at least two rows are needed")
    header = [h.strip() for h in lines[0].split(",")]
    if header[0] != "velocity_m_s" or len(header) < 2:
        raise InputError(
            f"damper table '{path}': the first column must be 'velocity_m_s' followed by one force column [N] "
            f"per level, got {header}"
        )
    rows = []
    for number, line in enumerate(lines[1:], start=2):
        cells = [c.strip() for c in line.split(",")]
        if len(cells) != len(header):
            raise InputError(f"damper table '{path}', line {number}: {len(cells)} values for {len(header)} columns")
        try:
            rows.append([float(c) for c in cells])
        except ValueError:
            raise InputError(f"damper table '{path}', line {number}: not a number in {cells}") from None
    data = np.array(rows)
    tables = DamperTables(data[:, 0], data[:, 1:].T, str(path))
    if levels is not None and tables.levels != levels:
        raise InputError(f"damper table '{path}' has {tables.levels} force columns but the damper has {levels} levels")
    return tables


@dataclass(frozen=True)
class EndStops:
    """Bump (compression) and rebound stops on the suspension deflection ``d`` [m] beyond their clearances.

    The stop's extension force [N] is ``k_bump (-c_bump - d)`` for ``d < -c_bump``, ``-k_rebound (d - c_rebound)``
    for ``d > c_rebound`` and 0 between.
    """

    bump_clearance_m: float = 0.05
    rebound_clearance_m: float = 0.07
    bump_stiffness_n_per_m: float = 2e5
    rebound_stiffness_n_per_m: float = 2e5

    def __post_init__(self) -> None:
        for name in ("bump_clearance_m", "rebound_clearance_m"):
            check_finite_number(getattr(self, name), name, minimum=0.0)
        for name in ("bump_stiffness_n_per_m", "rebound_stiffness_n_per_m"):
            check_finite_number(getattr(self, name), name, minimum=0.0)

    def force(self, deflection_m) -> np.ndarray:
        d = np.asarray(deflection_m, dtype=float)
        bump = self.bump_stiffness_n_per_m * np.clip(-self.bump_clearance_m - d, 0.0, None)
        rebound = self.rebound_stiffness_n_per_m * np.clip(d - self.rebound_clearance_m, 0.0, None)
        return bump - rebound
