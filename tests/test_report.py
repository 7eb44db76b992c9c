"""The report layer: every figure function draws a Figure with the expected axes.

One smoke-profile reproduction (module fixture, ~15 s on two workers) provides the
evaluations, saved runs and Optuna studies; a small driven network provides the
arrays of the network figures.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.figure import Figure

from nwnbook import JunctionParams, Record, Simulator, choose_electrodes, paper_network
from nwnbook.errors import NwnbookError
from nwnbook.pipeline.beyond import Tuned
from nwnbook.pipeline.layout import ResultsLayout
from nwnbook.pipeline.profiles import get_profile
from nwnbook.pipeline.protocol import load_evaluation, reproduce
from nwnbook.pipeline.spaces import SPACES
from nwnbook.pipeline.storage import make_storage
from nwnbook.pipeline.tuning import study_name
from nwnbook.report import figures
from nwnbook.report.style import case_label
from nwnbook.report.tables import markdown_table
from nwnbook.task import CASES, Case

SMOKE_SPACE = "smoke"


@pytest.fixture(scope="module")
def reproduction(tmp_path_factory):
    """A smoke reproduction: its layout and every (case, source) evaluation."""
    root = tmp_path_factory.mktemp("results")
    reproduce("smoke", workers=2, results=root, progress=False)
    evaluations = {
        (case, source): load_evaluation(case, "smoke", source, results=root)
        for case in CASES
        for source in ("best", "default")
    }
    return ResultsLayout(root, "smoke"), evaluations


@pytest.fixture(scope="module")
def best(reproduction):
    """The tuned evaluation of each case, in the order of CASES."""
    return [reproduction[1][(case, "best")] for case in CASES]


@pytest.fixture(scope="module")
def completed(reproduction):
    """The completed trials of each case's study."""
    import optuna
    from optuna.trial import TrialState

    storage = make_storage(None, reproduction[0])
    return {
        case: optuna.load_study(
            study_name=study_name(case, SMOKE_SPACE, get_profile("smoke")), storage=storage
        ).get_trials(deepcopy=False, states=(TrialState.COMPLETE,))
        for case in CASES
    }


@pytest.fixture(scope="module")
def driven():
    """A 30-node network driven for 60 steps and then held at 0 V for 20 finer steps."""
    net = paper_network(seed=1, n_nodes=30)
    inputs, ground = choose_electrodes(net.n_nodes, 3, seed=1)
    drive = np.vstack([np.full((60, inputs.size), 2.0), np.zeros((20, inputs.size))])
    record = Record(nodes=None, conductance=True, network_conductance=True)
    run = Simulator(net, inputs, ground, 0.05).run(drive, record=record)
    return net, inputs, ground, run


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def _titles(fig: Figure) -> list[str]:
    return [ax.get_title() for ax in fig.axes]


# ------------------------------------------------------------------------- network
def test_wire_drop_draws_the_box_of_the_network_in_micrometres():
    net = paper_network(seed=1, n_nodes=30)
    fig = figures.wire_drop(net)
    assert isinstance(fig, Figure) and len(fig.axes) == 1
    ax = fig.axes[0]
    assert ax.get_xlim() == pytest.approx((0, net.box_um)) and ax.get_xlabel() == "x (µm)"


def test_conductance_snapshots_draw_a_panel_a_snapshot_and_a_colour_bar(driven):
    net, inputs, ground, run = driven
    snapshots = {"driven": 59, "after": 70}
    fig = figures.conductance_snapshots(
        net, run.conductance, snapshots, inputs, ground, 10 * JunctionParams().g_off
    )
    assert len(fig.axes) == len(snapshots) + 1
    assert [t.split(":")[0] for t in _titles(fig)[:2]] == list(snapshots)
    assert fig.axes[-1].get_ylabel() == "junction conductance (S)"


def test_degree_histograms_draw_one_outline_per_network():
    nets = [paper_network(seed, n_nodes=30) for seed in range(3)]
    fig = figures.degree_histograms(nets)
    assert len(fig.axes) == 1 and len(fig.axes[0].patches) == len(nets)


def test_conductance_decay_has_a_twin_conductance_axis_and_a_log_inset(driven):
    run = driven[-1]
    g = run.network_conductance
    fig = figures.conductance_decay(np.full(60, 2.0), g[:60], 0.05, g[60:], g[60:], 0.005)
    voltage, conductance = fig.axes
    assert conductance.get_ylabel() == "network conductance (S)"
    (inset,) = voltage.child_axes
    assert inset.get_yscale() == "log"


# ---------------------------------------------------------------------- prediction
def test_training_and_autonomy_draws_a_panel_a_run_named_for_its_realisation(reproduction):
    layout, evaluations = reproduction
    evs = [evaluations[(Case("vn", tau), "best")] for tau in (18, 21)]
    runs = [ev.load_run(ev.median_record("accuracy_100"), layout) for ev in evs]
    fig = figures.training_and_autonomy(runs)
    assert len(fig.axes) == 2
    for title, run in zip(_titles(fig), runs, strict=True):
        assert title.startswith(f"VN, τ = {run.config.series.tau}: realisation ")
        assert f"accuracy {run.metrics['accuracy_100']:.3f}" in title


def test_accuracy_by_case_labels_one_group_of_dots_a_case(reproduction, best):
    defaults = [reproduction[1][(case, "default")] for case in CASES]
    fig = figures.accuracy_by_case(best, defaults)
    (ax,) = fig.axes
    assert [t.get_text() for t in ax.get_xticklabels()] == [case_label(c) for c in CASES]
    assert ax.get_ylim() == (0, 1.02)


def test_phase_portraits_use_the_series_delay_as_the_lag(reproduction):
    layout, evaluations = reproduction
    evs = [evaluations[(Case("nonvn", tau), "best")] for tau in (18, 21)]
    fig = figures.phase_portraits(
        [ev.load_run(ev.median_record("nrmse_500"), layout) for ev in evs]
    )
    assert [ax.get_ylabel() for ax in fig.axes] == ["$y_{n-18}$", "$y_{n-21}$"]


def test_spectra_put_methods_down_and_series_across(reproduction, best):
    fig = figures.spectra(best, reproduction[0])
    assert len(fig.axes) == 4
    assert _titles(fig) == ["VN, τ = 18", "VN, τ = 21", "non-VN, τ = 18", "non-VN, τ = 21"]
    assert all(ax.get_yscale() == "log" for ax in fig.axes)


def test_error_against_horizon_draws_a_line_a_realisation_and_a_lyapunov_axis(reproduction, best):
    fig = figures.error_against_horizon(best, reproduction[0])
    assert len(fig.axes) == 4
    for ax in fig.axes:
        assert len(ax.child_axes) == 1  # the Lyapunov-time axis on top
        assert len(ax.lines) >= best[0].summary.n  # one a run, plus the floor


def test_paper_comparison_draws_one_panel_a_headline_metric(best):
    fig = figures.paper_comparison(best)
    assert _titles(fig) == [
        "autonomous accuracy, T = 100",
        "NRMSE, T = 500",
        "JS distance, T = 500",
    ]


# -------------------------------------------------------------------------- tuning
def test_optimisation_history_draws_a_panel_a_study(completed):
    fig = figures.optimisation_history(completed)
    assert _titles(fig) == [case_label(c) for c in CASES]


def test_hyperparameter_slices_draw_a_row_a_study_and_a_column_a_dimension(completed):
    dims = SPACES[SMOKE_SPACE]["nonvn"]
    trials = {c: t for c, t in completed.items() if c.method == "nonvn"}
    fig = figures.hyperparameter_slices(trials, dims)
    assert len(fig.axes) == len(trials) * len(dims)
    assert [ax.get_xlabel() for ax in fig.axes[-len(dims) :]] == [d.name for d in dims]


# -------------------------------------------------------------------------- sizes
def test_accuracy_against_size_ticks_exactly_the_sizes_and_draws_references(reproduction):
    ev = reproduction[1]
    study = {"trial_wall_s_total": 12.0}
    by_size = {
        30: Tuned(ev[(Case("nonvn", 18), "best")], study),
        60: Tuned(ev[(Case("nonvn", 18), "default")], study),
    }
    fig = figures.accuracy_against_size(by_size, {"vn": ev[(Case("vn", 18), "best")]})
    assert len(fig.axes) == 3
    assert all(list(ax.get_xticks()) == [30, 60] for ax in fig.axes)
    labels = fig.axes[0].get_legend_handles_labels()[1]
    assert any(label.startswith("VN") for label in labels)
    assert "floor: the training mean" in labels


def test_accuracy_against_readout_draws_all_free_nodes_at_their_count(reproduction):
    ev = reproduction[1]
    full = ev[(Case("nonvn", 18), "best")]
    by_key = {("random", 5): ev[(Case("nonvn", 18), "default")], ("random", None): full}
    fig = figures.accuracy_against_readout(by_key)
    assert list(fig.axes[0].get_xticks()) == [5, full.records[0].config.n_free]
    assert "all free nodes" in fig.axes[0].get_legend_handles_labels()[1]


# -------------------------------------------------------------------------- tables
def test_markdown_table_refuses_a_row_of_another_length():
    with pytest.raises(NwnbookError, match="cells"):
        markdown_table(["a", "b"], [["1"]])
