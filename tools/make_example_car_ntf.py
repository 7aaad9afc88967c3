"""Write the packaged SYNTHETIC car NTF (``quartercar.acoustics.EXAMPLE_CAR_NTF``): four mounts to four seats of
``c-class-car`` as a modal sum, for examples and tests only. Run from the repository's root::

    python tools/make_example_car_ntf.py

Each path is ``NTF_sm(f) = sum_n r_n phi_n(seat) phi_n(mount) H_n(f) exp(-j w tau_sm)``: ``H_n`` a band-pass
resonance (peak 1 at ``f_n``, damping ``zeta_n``), ``phi_n`` the mode's shape in the plan of the car (a cabin's
rigid-walled box modes ``cos(k_x pi x / L) cos(k_y pi y / W)`` and two body-panel modes that every point sees with the
same sign), ``tau_sm`` 3 ms of structure plus the air's way from the mount to the seat at 343 m/s. Typical in level
(0.002-0.03 Pa/N over 50-500 Hz), not in detail.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

OUT = Path(__file__).resolve().parent.parent / "src" / "quartercar" / "data" / "ntf" / "synthetic-c-class-car.csv"
#: Plan positions [m]: x behind the front axle, y left of the centre line (c-class-car: wheelbase 2.84 m, tracks
#: 1.588 and 1.570 m; left-hand drive).
MOUNTS = {"fl": (0.0, 0.794), "fr": (0.0, -0.794), "rl": (2.84, 0.785), "rr": (2.84, -0.785)}
SEATS = {
    "driver": (1.30, 0.37),
    "front-passenger": (1.30, -0.37),
    "rear-left": (2.20, 0.38),
    "rear-right": (2.20, -0.38),
}
#: The cabin's box for its modes [m]: from x0 over L, and its width W about the centre line.
X0, LENGTH, WIDTH = -0.2, 3.2, 1.6
#: (f_n [Hz], zeta_n, r_n [Pa/N], (k_x, k_y) or None for a body-panel mode seen alike everywhere).
MODES = (
    (38.0, 0.08, 0.010, None),
    (56.0, 0.06, 0.012, (1, 0)),
    (92.0, 0.05, 0.008, None),
    (110.0, 0.05, 0.010, (2, 0)),
    (128.0, 0.04, 0.009, (0, 1)),
    (160.0, 0.04, 0.008, (1, 1)),
    (215.0, 0.035, 0.009, (3, 0)),
    (260.0, 0.035, 0.007, (2, 1)),
    (330.0, 0.03, 0.008, (4, 0)),
    (420.0, 0.03, 0.006, (3, 1)),
)


def shape(mode, point) -> float:
    if mode is None:
        return 1.0
    (kx, ky), (x, y) = mode, point
    return math.cos(kx * math.pi * (x - X0) / LENGTH) * math.cos(ky * math.pi * (y + WIDTH / 2) / WIDTH)


def path(seat, mount, f: np.ndarray) -> np.ndarray:
    w = 2 * math.pi * f
    total = np.zeros(f.size, dtype=complex)
    for fn, zeta, r, mode in MODES:
        wn = 2 * math.pi * fn
        band = 2 * zeta * wn * 1j * w / (wn**2 - w**2 + 2j * zeta * wn * w)
        total += r * shape(mode, SEATS[seat]) * shape(mode, MOUNTS[mount]) * band
    distance = math.dist(SEATS[seat], MOUNTS[mount])
    return total * np.exp(-1j * w * (3e-3 + distance / 343.0))


def main() -> None:
    f = np.arange(20.0, 501.0, 2.0)
    lines = [
        "# SYNTHETIC noise transfer functions of c-class-car: NOT measurements. For examples and tests only.",
        "# From each strut top mount (vertical force) to four seats, a modal sum of ten resonances: eight box modes of",
        "# the cabin and two body-panel modes seen alike everywhere (made by tools/make_example_car_ntf.py, which says",
        "# how), each path delayed by 3 ms of structure plus the air's way at 343 m/s.",
        "# Typical in level, not in detail: replace them with your vehicle's measured NTFs.",
        "seat,mount,frequency_hz,magnitude_pa_per_n,phase_deg",
    ]
    for seat in SEATS:
        for mount in MOUNTS:
            h = path(seat, mount, f)
            phase = np.degrees(np.unwrap(np.angle(h)))
            lines += [f"{seat},{mount},{fk:g},{abs(hk):.6g},{pk:.4f}" for fk, hk, pk in zip(f, h, phase)]
    OUT.write_text("\n".join(lines) + "\n", encoding="utf-8")
    print(f"wrote {OUT} ({len(lines)} lines)")


if __name__ == "__main__":
    main()
