"""User controllers from files: ``kind = "python"`` with ``path = "module:factory"`` or ``"file.py:factory"``."""

from __future__ import annotations

import os
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from ..errors import InputError, unknown_name_error

__all__ = ["load_user_controller", "ALLOW_CODE_ENV", "code_allowed", "check_code_allowed"]

#: Set to 1 to let case and sweep files run their ``kind = "python"`` code (``--allow-code`` sets it).
ALLOW_CODE_ENV = "QUARTERCAR_ALLOW_CODE"


def code_allowed() -> bool:
    """True when the user said that files may run their own code (``--allow-code`` or the environment)."""
    return os.environ.get(ALLOW_CODE_ENV, "").strip() not in ("", "0")


def check_code_allowed(path: str, source: str) -> None:
    """Refuse, with a clean error, to import code named by a file unless the user allowed it.

    A case or sweep file with ``kind = "python"`` makes quartercar import and run a module (on every
    worker too): a file from someone else could run anything.
    """
    if source != "dict" and not code_allowed():
        module = str(path).partition(":")[0]
        raise InputError(
            f"{source}: [controller] kind = \"python\" would import and run '{module}'; run code from a file only "
            f"if you trust it: pass --allow-code (or set {ALLOW_CODE_ENV}=1 for batch use)"
        )


def load_user_controller(path: str, options: Mapping[str, Any] | None = None, source: str = "dict"):
    """Import ``module:factory`` (or ``file.py:factory``) and call ``factory(**options)``.

    A relative file is looked up next to the scenario file. The result must have ``reset`` and
    ``command`` (see :class:`~quartercar.control.Controller`).
    """
    import importlib
    import importlib.util

    module_name, _, factory_name = str(path).partition(":")
    base = Path(source).parent if source not in ("dict", "scenario") else Path.cwd()
    try:
        if module_name.endswith(".py"):
            file = Path(module_name) if Path(module_name).is_absolute() else base / module_name
            if not file.is_file():
                raise InputError(f"controller file '{file}' does not exist")
            spec = importlib.util.spec_from_file_location(file.stem, file)
            if spec is None or spec.loader is None:
                raise InputError(f"controller file '{file}' cannot be imported")
            module = importlib.util.module_from_spec(spec)
            spec.loader.exec_module(module)
        else:
            sys.path.append(str(base))  # after the standard library and the installed packages, never before
            try:
                module = importlib.import_module(module_name)
            finally:
                sys.path.remove(str(base))
    except ImportError as exc:
        raise InputError(f"cannot import controller module '{module_name}': {exc}") from None
    factory = getattr(module, factory_name, None)
    if not callable(factory):
        names = [n for n in dir(module) if callable(getattr(module, n)) and not n.startswith("_")]
        raise unknown_name_error(f"factory in '{module_name}'", factory_name, names)
    try:
        controller = factory(**dict(options or {}))
    except TypeError as exc:
        raise InputError(f"{path}: the factory does not accept the options {dict(options or {})}: {exc}") from None
    for method in ("reset", "command"):
        if not callable(getattr(controller, method, None)):
            raise InputError(f"{path} returned {controller!r}, which has no {method}() method")
    return controller
