"""The paper's metrics and the floors every result is compared with.

- NRMSE (paper Eq. 5, :eq:`eq-nrmse`): RMSE divided by the range ``max(y) - min(y)``
  of the *true* signal over the evaluated window; accuracy = 1 - NRMSE. The second
  reading of the paper's words, the range of the whole rescaled series, is stored
  beside it (``nrmse_series``, ``accuracy_series``).
- Normalised power spectral density with a pinned estimator (the paper does not state
  one, and it dominates the JS value): Welch, Hann window, ``nperseg = min(256, n)``,
  50 % overlap, constant detrend, density scaling; divided by its sum.
- Jensen–Shannon *distance* (square root of the divergence, natural log) between two
  normalised PSDs, via :func:`scipy.spatial.distance.jensenshannon`. A constant signal
  has a zero PSD; its distance is defined as the maximum, ``sqrt(ln 2)``.
- Valid prediction time: steps until ``|y_hat - y| / range(y)`` first exceeds a
  threshold (default 0.2), also in Lyapunov times.
- Floors on the same window: predicting the training mean, holding the last true value.
- What a bounded prediction that tracks for ``v`` steps and then wanders the attractor
  independently of the truth can score over ``T`` steps (:func:`decorrelated_nrmse`).
- Memory decay time: how long a recorded quantity (e.g. the network conductance)
  takes to cover a fraction of its fall once the drive is removed (paper Fig. 2).

Metrics over a window of ``T`` steps are stored under :func:`metric_key` names
(``accuracy_100`` for T = 100); the windows themselves are parameters of the
experiment (:class:`nwnbook.task.experiment.ExperimentConfig`), the paper's 100 and 500
by default.

Examples
--------
>>> import numpy as np
>>> y = np.sin(np.linspace(0, 6, 100))
>>> round(accuracy(y, y + 0.1), 3)   # RMSE 0.1 over a range of ~2
0.95
>>> metric_key("accuracy", 100)
'accuracy_100'
"""

from __future__ import annotations

import math

import numpy as np
from scipy import signal
from scipy.spatial.distance import jensenshannon

from ..errors import NwnbookError

__all__ = [
    "JS_MAX",
    "WINDOW_METRICS",
    "accuracy",
    "decay_time",
    "decorrelated_nrmse",
    "delay_embed",
    "floors",
    "js_distance",
    "metric_key",
    "normalised_psd",
    "nrmse",
    "nrmse_by_horizon",
    "summary_keys",
    "valid_prediction_time",
]

JS_MAX = math.sqrt(math.log(2.0))
"""Largest Jensen–Shannon distance (natural log): disjoint spectra or a constant signal."""

PSD_NPERSEG = 256

WINDOW_METRICS = (
    "accuracy",
    "nrmse",
    "accuracy_series",
    "nrmse_series",
    "floor_mean_accuracy",
    "floor_last_value_accuracy",
    "diverged",
)
"""Metrics computed over every window (plus ``js`` and ``js_calibration`` over the long one)."""


def metric_key(name: str, window: int | None = None) -> str:
    """The name a metric is stored under: ``name`` or ``name_<window>``."""
    return name if window is None else f"{name}_{window}"


def summary_keys(score_window: int, long_window: int) -> tuple[str, ...]:
    """The metrics every summary and table reports, in order, for the two windows."""
    return (
        metric_key("accuracy", score_window),
        metric_key("nrmse", score_window),
        metric_key("accuracy_series", score_window),
        "train_accuracy",
        "train_nrmse",
        metric_key("nrmse", long_window),
        metric_key("nrmse_series", long_window),
        metric_key("js", long_window),
        metric_key("js_calibration", long_window),
        metric_key("floor_mean_accuracy", score_window),
        metric_key("floor_last_value_accuracy", score_window),
        "valid_steps",
        "valid_lyapunov_times",
    )


def _pair(y_true: np.ndarray, y_pred: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    t = np.asarray(y_true, dtype=np.float64).ravel()
    p = np.asarray(y_pred, dtype=np.float64).ravel()
    if t.shape != p.shape or t.size < 2:
        raise NwnbookError(
            f"y_true and y_pred must have the same length >= 2, got {t.size}, {p.size}"
        )
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(p))):
        raise NwnbookError("y_true and y_pred must be finite")
    return t, p


def nrmse(y_true: np.ndarray, y_pred: np.ndarray, span: float | None = None) -> float:
    """RMSE / range (paper Eq. 5).

    The paper divides by "the range of the true signal" of signals "rescaled to [0, 1]",
    which reads two ways: the range of the true signal over the scored window (the
    default here), or the range of the whole rescaled series (pass it as ``span``).

    Parameters
    ----------
    y_true, y_pred : numpy.ndarray, shape (T,)
    span : float, optional
        The range to divide by (> 0); default ``max(y_true) - min(y_true)``.

    Raises
    ------
    NwnbookError
        If the true signal is constant over the window (range 0) and no ``span`` is
        given, or ``span`` is not positive.
    """
    t, p = _pair(y_true, y_pred)
    if span is None:
        span = float(t.max() - t.min())
        if span <= 0:
            raise NwnbookError("y_true is constant over the window: NRMSE is undefined")
    elif not (math.isfinite(span) and span > 0):
        raise NwnbookError(f"span must be a positive range, got {span!r}")
    return float(np.sqrt(np.mean((p - t) ** 2)) / span)


def nrmse_by_horizon(y_true: np.ndarray, y_pred: np.ndarray) -> np.ndarray:
    """NRMSE over the first ``T`` steps for every ``T`` (paper Eq. 5 with the window's
    range), in one pass.

    Returns
    -------
    numpy.ndarray, shape (len(y_true),)
        Element ``T - 1`` is ``nrmse(y_true[:T], y_pred[:T])``; ``nan`` while the true
        signal has been constant (range 0).

    Examples
    --------
    >>> t = np.array([0.0, 1.0, 0.0, 2.0])
    >>> nrmse_by_horizon(t, t + 0.5)
    array([ nan, 0.5 , 0.5 , 0.25])
    """
    t, p = _pair(y_true, y_pred)
    mse = np.cumsum((p - t) ** 2) / np.arange(1, t.size + 1)
    span = np.maximum.accumulate(t) - np.minimum.accumulate(t)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(span > 0, np.sqrt(mse) / span, np.nan)


def accuracy(y_true: np.ndarray, y_pred: np.ndarray) -> float:
    """1 - NRMSE."""
    return 1.0 - nrmse(y_true, y_pred)


def normalised_psd(y: np.ndarray, nperseg: int = PSD_NPERSEG) -> tuple[np.ndarray, np.ndarray]:
    """Frequencies (cycles/step) and the PSD of ``y`` normalised to sum 1.

    A signal constant to within 1e-12 of its magnitude has no spectrum: zeros.
    """
    y = np.asarray(y, dtype=np.float64).ravel()
    if y.size < 8 or not np.all(np.isfinite(y)):
        raise NwnbookError("y must be finite with at least 8 samples")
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
    """Jensen–Shannon distance between the normalised PSDs (natural log); JS_MAX if constant.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.arange(500)
    >>> js_distance(np.sin(0.3 * t), np.sin(0.3 * t + 1.0)) < 0.01   # a phase shift: ~0
    True
    >>> js_distance(np.sin(0.3 * t), np.zeros(500)) == JS_MAX       # no spectrum at all
    True
    """
    t, p = _pair(y_true, y_pred)
    _, pt = normalised_psd(t, nperseg)
    _, pp = normalised_psd(p, nperseg)
    if pt.sum() == 0 or pp.sum() == 0:
        return JS_MAX
    return float(jensenshannon(pt, pp))


def valid_prediction_time(y_true: np.ndarray, y_pred: np.ndarray, threshold: float = 0.2) -> int:
    """Steps before ``|y_pred - y_true| / range(y_true)`` first exceeds ``threshold``.

    Examples
    --------
    >>> import numpy as np
    >>> y = np.linspace(0, 1, 10)
    >>> valid_prediction_time(y, y + np.linspace(0, 0.5, 10))  # error 0.5 k / 9 > 0.2 from k = 4
    4
    """
    t, p = _pair(y_true, y_pred)
    if not (0 < threshold < 10):
        raise NwnbookError(f"threshold must lie in (0, 10), got {threshold!r}")
    err = np.abs(p - t) / float(t.max() - t.min())
    above = np.flatnonzero(err > threshold)
    return int(above[0]) if above.size else int(t.size)


def delay_embed(y: np.ndarray, lag: int = 17, dim: int = 2) -> np.ndarray:
    """Delay coordinates ``(y[n], y[n - lag], ...)``, shape (n - lag (dim - 1), dim)."""
    y = np.asarray(y, dtype=np.float64).ravel()
    if lag < 1 or dim < 2 or y.size <= lag * (dim - 1):
        raise NwnbookError(f"need lag >= 1, dim >= 2 and more than {lag * (dim - 1)} samples")
    n = y.size - lag * (dim - 1)
    return np.column_stack([y[lag * (dim - 1 - k) : lag * (dim - 1 - k) + n] for k in range(dim)])


def floors(y_true: np.ndarray, train_mean: float, last_value: float) -> dict[str, float]:
    """Accuracy of the two trivial predictors on the window: training mean, last true value."""
    t = np.asarray(y_true, dtype=np.float64)
    return {
        "mean": accuracy(t, np.full_like(t, train_mean)),
        "last_value": accuracy(t, np.full_like(t, last_value)),
    }


def decorrelated_nrmse(y_true: np.ndarray, valid_steps: np.ndarray | int) -> np.ndarray:
    """Expected NRMSE over the window of a prediction that is exact for ``valid_steps``
    steps and then an independent sample of the same attractor.

    After decorrelation the error of two independent values with the true window's
    variance ``s^2`` has mean square ``2 s^2`` (an unrelated stretch of the true
    series), against ``s^2`` for the window-mean predictor, so over ``T`` steps

    .. math:: \\mathrm{NRMSE} \\approx \\frac{s}{y_\\max - y_\\min}
              \\sqrt{2 \\, \\frac{T - v}{T}}

    It is below the mean predictor's ``s / (y_max - y_min)`` only when ``v > T / 2``:
    a bounded run that stays on the attractor beats predicting the mean over T = 500
    only if it tracks the truth for more than 250 steps. An idealisation: a real
    prediction already errs while it is "valid" (up to the valid-time threshold) and
    decorrelates gradually, so real runs score above this curve.

    Parameters
    ----------
    y_true : numpy.ndarray, shape (T,)
        The true window.
    valid_steps : int or numpy.ndarray
        Steps the prediction tracks (0 <= v <= T).
    """
    t = np.asarray(y_true, dtype=np.float64)
    span = float(np.ptp(t))
    if t.size < 2 or span == 0:
        raise NwnbookError("y_true needs at least two distinct values")
    v = np.clip(np.asarray(valid_steps, dtype=np.float64), 0, t.size)
    return float(t.std()) / span * np.sqrt(2.0 * (t.size - v) / t.size)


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
        raise NwnbookError("x must be a finite 1-D array")
    if not (0 <= start < x.size - 1):
        raise NwnbookError(f"start must lie in [0, {x.size - 2}], got {start}")
    if not (0 < fraction < 1):
        raise NwnbookError(f"fraction must lie in (0, 1), got {fraction}")
    if not (math.isfinite(dt) and dt > 0):
        raise NwnbookError(f"dt must be a finite number > 0 (s), got {dt}")
    drop = x[start] - x[-1]
    if not drop > 0:
        raise NwnbookError("x does not fall after start (x[start] <= x[-1])")
    k = int(np.argmax(x[start:] - x[-1] <= (1.0 - fraction) * drop))
    return k * dt
