"""An output folder that never overwrites what the user did not ask to overwrite."""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from pathlib import Path

import numpy as np

from ..errors import InputError

__all__ = ["OutputDirectory", "MANIFEST", "to_jsonable", "discard_unfinished"]

#: The output folders of this process whose files are staged but not finished (a stop discards them).
_UNFINISHED: set[OutputDirectory] = set()


def _subcommand(command_line: str) -> str:
    """``"quartercar study --quick"`` -> ``"quartercar study"``."""
    words = command_line.split()
    return " ".join(words[:2]) if words[:1] == ["quartercar"] else " ".join(words[:1])


def discard_unfinished() -> None:
    """Remove the staging folders of every unfinished output of this process (a stopped or failed command)."""
    for folder in list(_UNFINISHED):
        folder.discard()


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
    """A folder for one run's files, written so that nothing the user put there is lost.

    A folder that exists, is not empty and was not written by quartercar (no ``MANIFEST``) is
    refused unless ``overwrite`` is true, and so is a folder another command wrote (its manifest names it). A file
    that no manifest lists is the user's: a file of the run with its name is refused even with ``overwrite``,
    unless ``overwrite == "all"`` (``--overwrite-all``). The files go to a temporary sibling folder while the run
    computes, so a command killed before :meth:`finish` leaves ``path`` as it was. :meth:`finish` then
    moves each new file into place (one atomic rename per file), removes the files that quartercar wrote
    there before (its manifest lists them) and no longer writes, and writes the manifest last. Everything
    else in the folder (a user's notes, plots, subfolders) is never touched. While the files move, the
    manifest lists both the old and the new files, so a kill at any moment leaves every file quartercar
    wrote listed and every file of the user's in place.
    """

    def __init__(self, path: str | Path, overwrite: bool | str = False, command: str = ""):
        self.path = Path(path)
        if self.path.exists() and not self.path.is_dir():
            raise InputError(f"output path '{self.path}' exists and is not a folder")
        self.foreign = self.path.is_dir() and any(self.path.iterdir()) and not (self.path / MANIFEST).exists()
        if self.foreign and not overwrite:
            raise InputError(
                f"output folder '{self.path}' is not empty and was not written by quartercar; "
                "choose another --out or pass --overwrite"
            )
        before = self.written_by()
        if before and command and _subcommand(before) != _subcommand(command) and not overwrite:
            raise InputError(
                f"output folder '{self.path}' holds the results of '{before}'; '{_subcommand(command)}' would replace "
                "them: choose another --out or pass --overwrite"
            )
        self.overwrite = overwrite
        self.command = command
        self.files: list[str] = []
        self._staging: Path | None = None

    def written_by(self) -> str:
        """The command line that wrote the folder before (its manifest's; empty for a new or foreign folder)."""
        try:
            command = json.loads((self.path / MANIFEST).read_text(encoding="utf-8")).get("command", "")
        except (ValueError, OSError, AttributeError):
            return ""
        return command if isinstance(command, str) else ""

    @property
    def staging(self) -> Path:
        """The temporary sibling folder the files are written to (made on first use)."""
        if self._staging is None:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._staging = Path(
                tempfile.mkdtemp(prefix=f".{self.path.name}.", suffix=".partial", dir=self.path.parent)
            )
            _UNFINISHED.add(self)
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

    def owned(self) -> list[str]:
        """The files quartercar wrote in ``path`` before (its manifest's list; empty for a new folder)."""
        manifest = self.path / MANIFEST
        if not manifest.is_file():
            return []
        try:
            files = json.loads(manifest.read_text(encoding="utf-8")).get("files", [])
        except (ValueError, OSError, AttributeError):
            return []
        return [f for f in files if isinstance(f, str) and f != MANIFEST and "/" not in f and "\\" not in f]

    def _write_manifest(self, files) -> None:
        temporary = self.path / f".{MANIFEST}.partial"
        temporary.write_text(json.dumps({"command": self.command, "files": sorted(set(files))}, indent=2), "utf-8")
        os.replace(temporary, self.path / MANIFEST)

    def finish(self) -> Path:
        """Move the new files into place beside whatever else the folder holds, then write the manifest.

        Raises
        ------
        InputError
            When a file of the user's (not in the manifest) has the name of a file quartercar writes and
            ``overwrite`` was not given; the new files are left in the staging folder the message names.
        """
        staging = self.staging
        new = sorted({*self.files, *(item.name for item in staging.iterdir())})
        self.path.mkdir(parents=True, exist_ok=True)
        old = self.owned()
        clash = [name for name in new if name not in old and (self.path / name).exists()]
        if clash and self.overwrite != "all":  # a file no manifest lists is the user's: only --overwrite-all
            raise InputError(
                f"output folder '{self.path}' holds {', '.join(clash)}, which quartercar did not write there; "
                f"this run's files are in '{staging}'. Move your file(s) or pass --overwrite-all"
            )
        self._write_manifest([*old, *new])  # while the files move, every file of quartercar's is listed
        for name in new:
            target = self.path / name
            if target.is_dir() and not target.is_symlink():
                shutil.rmtree(target)  # only with --overwrite (a clash is refused above otherwise)
            os.replace(staging / name, target)
        for name in old:
            if name not in new:
                (self.path / name).unlink(missing_ok=True)
        self._write_manifest(new)
        shutil.rmtree(staging, ignore_errors=True)
        self._staging = self.path
        _UNFINISHED.discard(self)
        return self.path / MANIFEST

    def discard(self) -> None:
        """Remove the staging folder of an unfinished run (the target stays as it was)."""
        if self._staging is not None and self._staging != self.path:
            shutil.rmtree(self._staging, ignore_errors=True)
            self._staging = None
        _UNFINISHED.discard(self)
