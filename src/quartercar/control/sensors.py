"""The sensors of an ECS: what each measures on a model, its default noise, and analog anti-alias filters
(``docs/model.md``, "Sensors and LQG")."""

from __future__ import annotations

import numpy as np

from ..errors import InputError, check_finite_number, unknown_name_error
from ..model.statespace import Model
from ..specs.controllers import SENSORS

__all__ = ["SENSORS", "DEFAULT_NOISE_RMS", "noise_rms", "sensor_rows", "with_anti_alias_filters", "measured_rows"]

G = 9.80665
#: Default white measurement noise RMS per sample [SI]: the source's test vehicle's accelerometers
#: (1.47 mg, 9.8 mg), 0.1 mm for a deflection sensor and 1 mm/s for the idealised velocity (our choices).
DEFAULT_NOISE_RMS = {
    "body_acc": 1.47e-3 * G,
    "wheel_acc": 9.8e-3 * G,
    "susp_defl": 1e-4,
    "susp_defl_body": 1e-4,
    "body_vel": 1e-3,
}


def noise_rms(sensors, scale: float = 1.0) -> np.ndarray:
    """Each sensor's noise RMS per sample [SI], ``scale`` times its default (the LQG's ``noise_scale``)."""
    return scale * np.array([DEFAULT_NOISE_RMS[s] for s in sensors], dtype=float)


def sensor_rows(model: Model, sensors) -> tuple[np.ndarray, np.ndarray]:
    """``(C, D)`` of the named sensors on ``model``'s states and input (``y = C x + D u``)."""
    sensors = list(sensors)
    if not sensors:
        raise InputError(f"an LQG needs at least one sensor; allowed: {', '.join(SENSORS)}")
    if sensors == ["state"]:
        return np.eye(model.n_states), np.zeros(model.n_states)
    rows, feed = [], []
    for name in sensors:
        if name not in SENSORS:
            raise unknown_name_error("sensor", name, SENSORS)
        if name == "state":
            raise InputError(f"sensor 'state' (every state, noiseless) stands alone, got {sensors}")
        if name == "susp_defl_body":
            c = np.zeros(model.n_states)
            c[model.state_names.index("body_rel_disp")] = 1.0
            c[model.state_names.index("hub_rel_disp")] = -1.0
            rows.append(c)
            feed.append(0.0)
            continue
        c, d_u, _ = model.output(name)
        rows.append(c)
        feed.append(d_u)
    return np.array(rows), np.array(feed)


def with_anti_alias_filters(plant: Model, sensors, corner_hz: float) -> Model:
    """``plant`` with an analog anti-alias filter on every sensor: a second-order Butterworth low-pass at
    ``corner_hz`` between the sensor and the sampler.

    The filters are physical (they act on the continuous signal), so their states join the plant that the
    loop simulates (two per sensor, ``"<sensor>_aa"`` and ``"<sensor>_aa_rate"``, in the scaled companion
    form ``y' = w v``, ``v' = w (s - y) - sqrt2 w v``) and their outputs ``"<sensor>_aa"`` are what the LQG
    samples. Every other output is unchanged.
    """
    check_finite_number(corner_hz, "anti-alias corner [Hz]", strictly_positive=True)
    C_s, D_s = sensor_rows(plant, sensors)
    n, p = plant.n_states, len(sensors)
    w, r2 = 2.0 * np.pi * corner_hz, np.sqrt(2.0)
    A = np.zeros((n + 2 * p, n + 2 * p))
    A[:n, :n] = plant.A
    B_u, B_w = np.concatenate([plant.B_u, np.zeros(2 * p)]), np.concatenate([plant.B_w, np.zeros(2 * p)])
    C_aa = np.zeros((p, n + 2 * p))
    for j in range(p):
        y, v = n + 2 * j, n + 2 * j + 1
        A[y, v] = w
        A[v, :n] += w * C_s[j]
        A[v, y], A[v, v] = -w, -r2 * w
        B_u[v] = w * D_s[j]
        C_aa[j, y] = 1.0
    from dataclasses import replace

    return replace(
        plant,
        A=A,
        B_u=B_u,
        B_w=B_w,
        C=np.vstack([np.hstack([plant.C, np.zeros((plant.C.shape[0], 2 * p))]), C_aa]),
        D_u=np.concatenate([plant.D_u, np.zeros(p)]),
        D_w=np.concatenate([plant.D_w, np.zeros(p)]),
        state_names=plant.state_names + tuple(f"{s}{part}" for s in sensors for part in ("_aa", "_aa_rate")),
        output_names=plant.output_names + tuple(f"{s}_aa" for s in sensors),
        name=f"{plant.name}+AA",
        notes={**plant.notes, "anti_alias_hz": corner_hz},
    )


def measured_rows(plant: Model, sensors) -> tuple[np.ndarray, np.ndarray]:
    """The rows the LQG samples: the anti-alias filters' outputs when ``plant`` has them, else the sensors."""
    if not all(f"{s}_aa" in plant.output_names for s in sensors):
        return sensor_rows(plant, sensors)
    rows = [plant.output(f"{s}_aa") for s in sensors]
    return np.array([r[0] for r in rows]), np.array([r[1] for r in rows])
