"""The prediction task: series sources, input mapping, readout, metrics, one experiment.

Data flow of one run (:func:`~nwnbook.task.experiment.run_experiment`): a series source
(:mod:`~nwnbook.task.series`; Mackey–Glass, paper Eq. 2, in
:mod:`~nwnbook.task.mackey_glass`) is normalised and mapped to electrode voltages
(:mod:`~nwnbook.task.inputs`), the network is simulated (:mod:`nwnbook.model`; or a
software baseline runs instead, :mod:`~nwnbook.task.reservoirs`), its voltages become
features and a ridge readout with a skip connection
(:mod:`~nwnbook.task.readout`, Eq. 3-4) predicts, first teacher-forced and then in
closed loop, and the prediction is scored (:mod:`~nwnbook.task.metrics`, Eq. 5). The
paper's cases, presets and reported numbers live in :mod:`~nwnbook.task.paper`; where
each run lies on the series, in :mod:`~nwnbook.task.windows`.

Nothing here imports Optuna or matplotlib.
"""

from .experiment import ExperimentConfig, ExperimentResult, run_experiment
from .mackey_glass import MackeyGlass, mackey_glass
from .metrics import metric_key
from .paper import BASELINE_CASES, CASES, Case, preset
from .series import SeriesSource, series_from_dict
from .windows import WINDOW_DRAWS, window_offsets

__all__ = [
    "BASELINE_CASES",
    "CASES",
    "WINDOW_DRAWS",
    "Case",
    "ExperimentConfig",
    "ExperimentResult",
    "MackeyGlass",
    "SeriesSource",
    "mackey_glass",
    "metric_key",
    "preset",
    "run_experiment",
    "series_from_dict",
    "window_offsets",
]
