"""An output folder that never overwrites what the user did not ask to overwrite."""

from __future__ import annotations

import json
import os
import shutil
import tempfile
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
    """A folder for one run's files, written atomically.

    A folder that exists, is not empty and was not written by quartercar (no :data:`MANIFEST`) is
    refused unless ``overwrite`` is true. The files go to a temporary sibling folder; :meth:`finish`
    writes the manifest last and then swaps the folder into place (a folder quartercar wrote before
    is moved aside first and removed after the swap; into a foreign folder, with ``overwrite``, the
    files are moved one by one and nothing else in it is touched). A command killed half-way leaves
    the previous contents of ``path`` as they were.
    """

    def __init__(self, path: str | Path, overwrite: bool = False, command: str = ""):
        self.path = Path(path)
        if self.path.exists() and not self.path.is_dir():
            raise InputError(f"output path '{self.path}' exists and is not a folder")
        self.foreign = self.path.is_dir() and any(self.path.iterdir()) and not (self.path / MANIFEST).exists()
        if self.foreign and not overwrite:
            raise InputError(
                f"output folder '{self.path}' is not empty and was not written by quartercar; "
                "choose another --out or pass --overwrite"
            )
        self.command = command
        self.files: list[str] = []
        self._staging: Path | None = None

    @property
    def staging(self) -> Path:
        """The temporary sibling folder the files are written to (made on first use)."""
        if self._staging is None:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._staging = Path(
                tempfile.mkdtemp(prefix=f".{self.path.name}.", suffix=".partial", dir=self.path.parent)
            )
        return self._staging

    def file(self, name: str) -> Path:
        """Path of a file in the (staging) folder, recorded in the manifest."""
        self.files.append(name)
        return self.staging / name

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
        """Write the manifest (the list of files and the command) and put the folder in place."""
        staging = self.staging
        (staging / MANIFEST).write_text(
            json.dumps({"command": self.command, "files": sorted(set(self.files))}, indent=2), encoding="utf-8"
        )
        if self.foreign:  # keep what else the user has there
            for item in staging.iterdir():
                os.replace(item, self.path / item.name)
            staging.rmdir()
        else:
            old = None
            if self.path.exists():
                old = self.path.with_name(f".{self.path.name}.{os.getpid()}.old")
                os.replace(self.path, old)
            os.replace(staging, self.path)
            if old is not None:
                shutil.rmtree(old, ignore_errors=True)
        self._staging = self.path
        return self.path / MANIFEST

    def discard(self) -> None:
        """Remove the staging folder of an unfinished run (the target stays as it was)."""
        if self._staging is not None and self._staging != self.path:
            shutil.rmtree(self._staging, ignore_errors=True)
            self._staging = None
