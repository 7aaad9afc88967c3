"""An output folder that never overwrites what the user did not ask to overwrite."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from ..errors import InputError

__all__ = ["OutputDirectory", "MANIFEST", "to_jsonable"]

#: File that marks a folder as written by quartercar (so a rerun may replace it).
MANIFEST = "quartercar-manifest.json"


def to_jsonable(value):
    """Convert numpy scalars/arrays and complex numbers for :func:`json.dump`."""
    if isinstance(value, dict):
        return {str(k): to_jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [to_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return to_jsonable(value.tolist())
    if isinstance(value, (complex, np.complexfloating)):
        return {"real": float(value.real), "imag": float(value.imag)}
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, float) and not np.isfinite(value):
        return None
    return value


class OutputDirectory:
    """A folder for one run's files.

    A folder that exists, is not empty and was not written by quartercar (no
    :data:`MANIFEST`) is refused unless ``overwrite`` is true.
    """

    def __init__(self, path: str | Path, overwrite: bool = False, command: str = ""):
        self.path = Path(path)
        if self.path.exists() and not self.path.is_dir():
            raise InputError(f"output path '{self.path}' exists and is not a folder")
        if self.path.is_dir() and any(self.path.iterdir()) and not (self.path / MANIFEST).exists() and not overwrite:
            raise InputError(
                f"output folder '{self.path}' is not empty and was not written by quartercar; "
                "choose another --out or pass --overwrite"
            )
        self.path.mkdir(parents=True, exist_ok=True)
        self.files: list[str] = []
        self.command = command

    def file(self, name: str) -> Path:
        """Path of a file in the folder, recorded in the manifest."""
        self.files.append(name)
        return self.path / name

    def write_json(self, name: str, data) -> Path:
        path = self.file(name)
        path.write_text(json.dumps(to_jsonable(data), indent=2), encoding="utf-8")
        return path

    def write_csv(self, name: str, frame) -> Path:
        path = self.file(name)
        frame.to_csv(path, float_format="%.10g")
        return path

    def save_figure(self, stem: str, figure, formats=("png", "svg")) -> dict[str, Path]:
        """Save a matplotlib figure in each format; returns ``{format: path}``."""
        import matplotlib.pyplot as plt

        paths = {}
        for fmt in formats:
            paths[fmt] = self.file(f"{stem}.{fmt}")
            figure.savefig(paths[fmt], dpi=130)
        plt.close(figure)
        return paths

    def finish(self) -> Path:
        """Write the manifest (the list of files and the command)."""
        path = self.path / MANIFEST
        path.write_text(
            json.dumps({"command": self.command, "files": sorted(set(self.files))}, indent=2), encoding="utf-8"
        )
        return path
