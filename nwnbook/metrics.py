"""The paper's metrics and the floors every result is compared with.

- NRMSE (paper Eq. 5): RMSE divided by the range ``max(y) - min(y)`` of the *true*
  signal over the evaluated window; accuracy = 1 - NRMSE.
- Normalised power spectral density with a pinned estimator (the paper does not state
  one, and it dominates the JS value): Welch, Hann window, ``nperseg = min(256, n)``,
  50 % overlap, constant detrend, density scaling; divided by its sum.
- Jensen–Shannon *distance* (square root of the divergence, natural log) between two
  normalised PSDs, via :func:`scipy.spatial.distance.jensenshannon`. A constant signal
  has a zero PSD; its distance is defined as the maximum, ``sqrt(ln 2)``.
- Valid prediction time: steps until ``|y_hat - y| / range(y)`` first exceeds a
  threshold (default 0.2), also in Lyapunov times.
- Floors on the same window: predicting the training mean, holding the last true value.
- Memory decay time: how long a recorded quantity (e.g. the network conductance)
  takes to cover a fraction of its fall once the drive is removed (paper Fig. 2).
"""

from __future__ import annotations

import math

import numpy as np
from scipy import signal
from scipy.spatial.distance import jensenshannon

__all__ = [
    "JS_MAX",
    "accuracy",
    "decay_time",
    "delay_embed",
    "floors",
    "js_distance",
    "normalised_psd",
    "nrmse",
    "valid_prediction_time",
]

JS_MAX = math.sqrt(math.log(2.0))
"""Largest Jensen–Shannon distance (natural log): disjoint spectra or a constant signal."""

PSD_NPERSEG = 256


def _pair(y_true: np.ndarray, y_pred: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    t = np.asarray(y_true, dtype=np.float64).ravel()
    p = np.asarray(y_pred, dtype=np.float64).ravel()
    if t.shape != p.shape or t.size < 2:
        raise ValueError(
            f"y_true and y_pred must have the same length >= 2, got {t.size}, {p.size}"
        )
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(p))):
        raise ValueError("y_true and y_pred must be finite")
    return t, p


def nrmse(y_true: np.ndarray, y_pred: np.ndarray) -> float:
    """RMSE / (max(y_true) - min(y_true)) over the window (paper Eq. 5).

    Raises
    ------
    ValueError
        If the true signal is constant over the window (range 0).
    """
    t, p = _pair(y_true, y_pred)
    span = float(t.max() - t.min())
    if span <= 0:
        raise ValueError("y_true is constant over the window: NRMSE is undefined")
    return float(np.sqrt(np.mean((p - t) ** 2)) / span)


def accuracy(y_true: np.ndarray, y_pred: np.ndarray) -> float:
    """1 - NRMSE."""
    return 1.0 - nrmse(y_true, y_pred)


def normalised_psd(y: np.ndarray, nperseg: int = PSD_NPERSEG) -> tuple[np.ndarray, np.ndarray]:
    """Frequencies (cycles/step) and the PSD of ``y`` normalised to sum 1.

    A signal constant to within 1e-12 of its magnitude has no spectrum: zeros.
    """
    y = np.asarray(y, dtype=np.float64).ravel()
    if y.size < 8 or not np.all(np.isfinite(y)):
        raise ValueError("y must be finite with at least 8 samples")
    f, p = signal.welch(
        y,
        fs=1.0,
        window="hann",
        nperseg=min(nperseg, y.size),
        detrend="constant",
        scaling="density",
    )
    if np.ptp(y) <= 1e-12 * max(1.0, float(np.abs(y).max())):
        return f, np.zeros_like(p)  # constant up to rounding: no spectrum
    return f, p / p.sum()


def js_distance(y_true: np.ndarray, y_pred: np.ndarray, nperseg: int = PSD_NPERSEG) -> float:
    """Jensen–Shannon distance between the normalised PSDs (natural log); JS_MAX if constant."""
    t, p = _pair(y_true, y_pred)
    _, pt = normalised_psd(t, nperseg)
    _, pp = normalised_psd(p, nperseg)
    if pt.sum() == 0 or pp.sum() == 0:
        return JS_MAX
    return float(jensenshannon(pt, pp))


def valid_prediction_time(y_true: np.ndarray, y_pred: np.ndarray, threshold: float = 0.2) -> int:
    """Steps before ``|y_pred - y_true| / range(y_true)`` first exceeds ``threshold``."""
    t, p = _pair(y_true, y_pred)
    if not (0 < threshold < 10):
        raise ValueError(f"threshold must lie in (0, 10), got {threshold!r}")
    err = np.abs(p - t) / float(t.max() - t.min())
    above = np.flatnonzero(err > threshold)
    return int(above[0]) if above.size else int(t.size)


def delay_embed(y: np.ndarray, lag: int = 17, dim: int = 2) -> np.ndarray:
    """Delay coordinates ``(y[n], y[n - lag], ...)``, shape (n - lag (dim - 1), dim)."""
    y = np.asarray(y, dtype=np.float64).ravel()
    if lag < 1 or dim < 2 or y.size <= lag * (dim - 1):
        raise ValueError(f"need lag >= 1, dim >= 2 and more than {lag * (dim - 1)} samples")
    n = y.size - lag * (dim - 1)
    return np.column_stack([y[lag * (dim - 1 - k) : lag * (dim - 1 - k) + n] for k in range(dim)])


def floors(y_true: np.ndarray, train_mean: float, last_value: float) -> dict[str, float]:
    """Accuracy of the two trivial predictors on the window: training mean, last true value."""
    t = np.asarray(y_true, dtype=np.float64)
    return {
        "mean": accuracy(t, np.full_like(t, train_mean)),
        "last_value": accuracy(t, np.full_like(t, last_value)),
    }


def decay_time(x: np.ndarray, dt: float, start: int, fraction: float = 0.9) -> float:
    """Time (s) for ``x`` to cover ``fraction`` of its fall after index ``start``.

    With ``x_end = x[-1]`` the settled value, returns ``k dt`` for the first ``k >= 0``
    with ``x[start + k] - x_end <= (1 - fraction) (x[start] - x_end)``.

    Parameters
    ----------
    x : numpy.ndarray, shape (S,)
        Samples every ``dt`` seconds, long enough after ``start`` to have settled.
    dt : float
        Sample spacing (s).
    start : int
        Index of the last sample before the fall (the drive is removed after it).
    fraction : float
        In (0, 1): 0.9 gives the 90 % decay time.
    """
    x = np.asarray(x, dtype=np.float64)
    if x.ndim != 1 or not np.all(np.isfinite(x)):
        raise ValueError("x must be a finite 1-D array")
    if not (0 <= start < x.size - 1):
        raise ValueError(f"start must lie in [0, {x.size - 2}], got {start}")
    if not (0 < fraction < 1):
        raise ValueError(f"fraction must lie in (0, 1), got {fraction}")
    if not (math.isfinite(dt) and dt > 0):
        raise ValueError(f"dt must be a finite number > 0 (s), got {dt}")
    drop = x[start] - x[-1]
    if not drop > 0:
        raise ValueError("x does not fall after start (x[start] <= x[-1])")
    k = int(np.argmax(x[start:] - x[-1] <= (1.0 - fraction) * drop))
    return k * dt
