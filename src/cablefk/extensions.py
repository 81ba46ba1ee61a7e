"""The optional compiled extensions (built by ``pip install`` wherever a C compiler exists).

Each compiled module has a numpy path beside it that gives the same answers; this module
decides, once per process, which one runs.
"""

from __future__ import annotations

import importlib
import os
from types import ModuleType


def disabled() -> bool:
    """True when ``CABLEFK_NO_EXTENSION`` is set (to anything but ``""`` or ``"0"``)."""
    return os.environ.get("CABLEFK_NO_EXTENSION", "0") not in ("", "0")


def load(name: str) -> ModuleType | None:
    """The compiled module ``name`` (e.g. ``"cablefk.learn._fastfk"``), or None.

    None when it was not built (no C compiler at install time) or when
    ``CABLEFK_NO_EXTENSION=1`` forces the numpy path.
    """
    if disabled():
        return None
    try:
        return importlib.import_module(name)
    except ImportError:
        return None
