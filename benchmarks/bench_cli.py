"""CLI latency (wall time of whole commands, numba's on-disk cache warm: each command runs once first).

Targets (the speed issue): ``--help`` < 0.3 s, ``modal`` and ``bands --model hfm-rb`` < 0.8 s,
``simulate`` of a 20 s case < 1.5 s (here with ``--figures none``; with the PNG figure beside). The
baseline printed with each is ``python -c "import numpy"``, the floor of any numerical command.

    python benchmarks/bench_cli.py
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from pathlib import Path


def wall(argv: list[str], repeat: int = 3) -> float:
    """Best wall time of ``repeat`` runs [s]."""
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        subprocess.run(argv, check=True, capture_output=True)
        best = min(best, time.perf_counter() - start)
    return best


def main() -> None:
    folder = Path(tempfile.mkdtemp())
    case = folder / "case.toml"
    case.write_text(
        '[model]\nname = "hfm-rb"\n[actuator]\nkind = "first-order"\n[controller]\nkind = "lqr"\n'
        "[run]\nduration_s = 20\n"
    )
    cli = [sys.executable, "-m", "quartercar.cli"]
    out = ["--out", str(folder / "run"), "--overwrite"]
    commands = {
        "--help": ([*cli, "--help"], 0.3),
        "modal --model hfm-rb": ([*cli, "modal", "--model", "hfm-rb"], 0.8),
        "bands --model hfm-rb": ([*cli, "bands", "--model", "hfm-rb"], 0.8),
        "simulate 20 s --figures none": ([*cli, "simulate", str(case), *out, "--figures", "none"], 1.5),
        "simulate 20 s (PNG figure)": ([*cli, "simulate", str(case), *out], None),
    }
    for argv, _ in commands.values():  # warm numba's cache and the OS file cache
        subprocess.run(argv, check=True, capture_output=True)
    floor = wall([sys.executable, "-c", "import numpy"])
    print(f"{'command':34s} {'wall [s]':>9s} {'target':>8s} {'x import numpy':>15s}")
    for name, (argv, target) in commands.items():
        t = wall(argv)
        shown = f"< {target:g}" if target else "-"
        print(f"{name:34s} {t:9.2f} {shown:>8s} {t / floor:14.1f}x")
    print(f"{'python -c import numpy (floor)':34s} {floor:9.2f}")


if __name__ == "__main__":
    main()
