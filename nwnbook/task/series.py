"""Series sources: the scalar signals the reservoir learns to predict.

A source is a small frozen dataclass with

- ``kind`` (class attribute): its name in :data:`SOURCES` and in JSON;
- ``generate(n_steps) -> (n_steps,)``: the raw series, one value per input step;
- ``lyapunov_exponent() -> float``: the largest Lyapunov exponent per step, so that
  horizons can be given in Lyapunov times;
- ``slug`` (for file and study names) and ``label`` (for figures);
- ``to_dict()``: its parameters with ``kind``, read back by :func:`series_from_dict`.

The paper's source is the discrete Mackey–Glass map (:class:`MackeyGlass`, paper Eq. 2)
at any integer delay; ODEs sampled at a fixed step are the others
(:mod:`nwnbook.task.flows`: Lorenz, Rössler, hyperchaotic Rössler). A new source is
registered in :data:`SOURCES`.

Examples
--------
>>> src = series_from_dict({"kind": "mackey-glass", "tau": 21})
>>> src.slug, src.generate(3).shape
('tau21', (3,))
>>> series_from_dict(src.to_dict()) == src
True
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from ..errors import NwnbookError, check_int
from .flows import FLOWS
from .mackey_glass import MackeyGlass

__all__ = ["SOURCES", "SeriesSource", "as_series", "series_from_dict"]


@runtime_checkable
class SeriesSource(Protocol):
    """What the experiment needs of a scalar series."""

    kind: str

    @property
    def slug(self) -> str:
        """Short name for files and studies."""

    @property
    def label(self) -> str:
        """Name for figures and tables."""

    def generate(self, n_steps: int) -> np.ndarray:
        """The raw series, shape (n_steps,)."""

    def lyapunov_exponent(self) -> float:
        """Largest Lyapunov exponent per step."""

    def to_dict(self) -> dict:
        """Parameters and ``kind`` as a JSON-ready dict."""


SOURCES: dict[str, type] = {MackeyGlass.kind: MackeyGlass, **{f.kind: f for f in FLOWS}}
"""Series sources by ``kind``."""


def series_from_dict(data: dict) -> SeriesSource:
    """The source described by ``data`` (as written by its ``to_dict``)."""
    fields = dict(data)
    kind = fields.pop("kind", None)
    if kind not in SOURCES:
        raise NwnbookError(f"series kind must be one of {', '.join(SOURCES)}; got {kind!r}")
    try:
        return SOURCES[kind](**fields)
    except TypeError as exc:
        raise NwnbookError(f"series {kind!r}: {exc}") from None


def as_series(series: SeriesSource | int) -> SeriesSource:
    """A series source; an integer is the delay of the Mackey–Glass map (>= 1).

    Raises
    ------
    NwnbookError
        For anything else, naming what was given.
    """
    if isinstance(series, SeriesSource):
        return series
    if isinstance(series, int) and not isinstance(series, bool):
        return MackeyGlass(tau=check_int("tau", series, low=1))
    raise NwnbookError(f"series must be a series source or a Mackey–Glass delay, got {series!r}")
