"""Argument checks shared by pfc's pure-Python layers (``pfc.gym``, ``pfc.ray``, ``pfc.replay``).

They raise what the native module raises for a bad argument: ``pfc.ArgumentError`` with
``.argument`` set and a message that starts with the argument's name (``n: must be an integer >=
1, got 0``), so a caller sees one kind of error whichever layer refused.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .errors import ArgumentError


def argument_error(argument: str, message: str) -> ArgumentError:
    """``pfc.ArgumentError`` with ``.argument`` set, its message starting with the name."""
    e = ArgumentError(f"{argument}: {message}")
    e.argument = argument
    return e


def positive_int(argument: str, value: Any) -> int:
    """``value`` as an int if it is an integer >= 1 (a Python or numpy int, not a bool)."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise argument_error(argument, f"must be an integer >= 1, got {value!r}")
    return int(value)
