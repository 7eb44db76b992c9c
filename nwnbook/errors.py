"""The package's error type and the argument checks that raise it.

:class:`NwnbookError` marks input a user can fix: a parameter outside its range, a
missing or damaged file, a study that does not exist yet. Its message names the
parameter (or file) and what is allowed. The command line prints it as one line; any
other exception is a bug and keeps its traceback.

Examples
--------
>>> check_int("n_inputs", 25, low=1)
25
>>> check_int("n_inputs", 0, low=1)
Traceback (most recent call last):
...
nwnbook.errors.NwnbookError: n_inputs must be an integer >= 1, got 0
>>> check_real("dt", 0.05, low=0, low_open=True)
0.05
"""

from __future__ import annotations

import math
import os
from numbers import Integral, Real

__all__ = ["NwnbookError", "check_int", "check_memory", "check_real"]


class NwnbookError(ValueError):
    """Bad input that the user can fix; the message names the parameter and its range."""


def _range_text(low, high, low_open: bool = False, high_open: bool = False) -> str:
    if low is not None and high is not None:
        return f"in {'(' if low_open else '['}{low}, {high}{')' if high_open else ']'}"
    if low is not None:
        return f"{'>' if low_open else '>='} {low}"
    if high is not None:
        return f"{'<' if high_open else '<='} {high}"
    return ""


def check_int(name: str, value: object, low: int | None = None, high: int | None = None) -> int:
    """``value`` as an ``int`` if it is an integer in ``[low, high]``, else :class:`NwnbookError`.

    Booleans are refused (``True`` is not a count).
    """
    ok = isinstance(value, Integral) and not isinstance(value, bool)
    if ok and ((low is not None and value < low) or (high is not None and value > high)):
        ok = False
    if not ok:
        bounds = _range_text(low, high)
        raise NwnbookError(f"{name} must be an integer{' ' * bool(bounds)}{bounds}, got {value!r}")
    return int(value)


def check_real(
    name: str,
    value: object,
    low: float | None = None,
    high: float | None = None,
    *,
    low_open: bool = False,
    high_open: bool = False,
    unit: str = "",
) -> float:
    """``value`` as a ``float`` if it is a finite number in the given range.

    ``low_open`` / ``high_open`` exclude the bound; ``unit`` (e.g. ``"s"``) is named in
    the message.
    """
    ok = isinstance(value, Real) and not isinstance(value, bool) and math.isfinite(value)
    if ok and low is not None and (value < low or (low_open and value == low)):
        ok = False
    if ok and high is not None and (value > high or (high_open and value == high)):
        ok = False
    if not ok:
        bounds = _range_text(low, high, low_open, high_open)
        suffix = f" ({unit})" if unit else ""
        raise NwnbookError(
            f"{name} must be a finite number{' ' * bool(bounds)}{bounds}{suffix}, got {value!r}"
        )
    return float(value)


def physical_memory() -> int:
    """Bytes of physical memory of this machine (0 when the system does not say)."""
    try:
        return os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return 0


def check_memory(what: str, nbytes: float, fraction: float = 0.8) -> None:
    """Refuse, before allocating, work whose arrays need more than ``fraction`` of the
    machine's memory; the message gives the estimate (``what`` says what needs it)."""
    total = physical_memory()
    if total and nbytes > fraction * total:
        raise NwnbookError(
            f"{what} needs about {nbytes / 2**30:,.1f} GiB, more than this machine's "
            f"{total / 2**30:,.1f} GiB allows; ask for less"
        )
