"""Factor studies of the departures: sweeps on shared realisations, paired effects, tables."""

from __future__ import annotations

from dataclasses import replace

import pytest

from nwnbook.cli import main
from nwnbook.errors import NwnbookError
from nwnbook.pipeline.departures import FACTORS, effect_rows, factor_studies, get_factor
from nwnbook.pipeline.layout import ResultsLayout
from nwnbook.pipeline.profiles import get_profile
from nwnbook.pipeline.runs import EXPLORATION_SEEDS
from nwnbook.pipeline.sweeps import paired_effect, sweep
from nwnbook.task import Case

SMOKE = get_profile("smoke")


@pytest.fixture(scope="module")
def washout(tmp_path_factory):
    layout = ResultsLayout(tmp_path_factory.mktemp("results"), "smoke")
    return layout, factor_studies(SMOKE, layout, [get_factor("washout")], workers=1)["washout"]


def test_a_factor_study_runs_on_exploration_realisations_each_on_its_own_window(washout):
    _, levels = washout
    for ev in levels.values():
        assert set(ev.seeds) <= set(EXPLORATION_SEEDS)
        assert len({c.series_offset for c in ev.configs}) == len(ev.configs)
    assert [c.washout_in_train for c in levels[True].configs] == [True] * len(ev.configs)


def test_levels_are_paired_on_the_same_realisation_and_window(washout):
    _, levels = washout
    ref, other = levels[False], levels[True]
    zero = paired_effect(ref, ref, "accuracy_100")
    assert zero.mean == zero.sd == 0.0
    # The washout moves the start of the run, not its autonomous window.
    for a, b in zip(ref.configs, other.configs, strict=True):
        assert a.series_offset + a.teacher_inputs == b.series_offset + b.teacher_inputs
    shuffled = replace(other, records=other.records[::-1])
    with pytest.raises(NwnbookError, match="cannot be paired"):
        paired_effect(ref, shuffled, "accuracy_100")


def test_a_sweep_of_several_levels_is_read_back_whole(tmp_path):
    layout = ResultsLayout(tmp_path, "smoke")
    args = (SMOKE, layout, Case("nonvn", 18), "alpha", (0.3, 0.5, 0.7), (100, 101), "t")
    first = sweep(*args, workers=1)
    again = sweep(*args, workers=1)
    assert all(ev.reused for ev in again.values())
    assert [ev.records for ev in again.values()] == [ev.records for ev in first.values()]


def test_runs_on_other_realisations_cannot_be_paired(washout, tmp_path):
    layout, levels = washout
    elsewhere = sweep(SMOKE, layout, Case("vn", 21), "washout_in_train", (True,), (0, 1), "x")
    with pytest.raises(NwnbookError, match="cannot be paired"):
        paired_effect(levels[False], elsewhere[True], "accuracy_100")


def test_the_defaults_are_one_evaluation_shared_by_every_sweep_of_a_case(washout):
    layout, levels = washout
    assert levels[False].name == "departure-vn-tau21-defaults"
    again = factor_studies(SMOKE, layout, [get_factor("normalisation")], workers=1)
    assert again["normalisation"]["centred"].reused and (
        again["normalisation"]["centred"].records == levels[False].records
    )


def test_the_effect_table_has_a_row_per_level_and_effects_beside_the_reference(washout):
    _, levels = washout
    ref, alt = effect_rows(get_factor("washout"), levels)
    assert "accuracy_100_effect" not in ref and "accuracy_100_effect_se" in alt
    assert ref["runs"] == alt["runs"] == levels[False].summary.n


@pytest.mark.parametrize("factor", FACTORS, ids=lambda f: f.name)
def test_every_factors_levels_are_distinct_on_every_profile(factor):
    for name in ("smoke", "quick", "paper"):
        levels = factor.levels_for(get_profile(name))
        assert len(set(levels)) == len(levels) == len(factor.labels)


def test_an_unknown_factor_is_refused_naming_the_known_ones():
    with pytest.raises(NwnbookError, match="factor must be one of electrodes"):
        get_factor("gravity")


def test_the_command_line_writes_the_effect_tables(tmp_path, capsys):
    args = ["departures", "--profile", "smoke", "--factor", "washout", "--quiet"]
    assert main([*args, "--results", str(tmp_path), "--workers", "1"]) == 0
    assert "inside t_train" in capsys.readouterr().out
    assert {p.suffix for p in (tmp_path / "smoke").glob("departures.*")} == {".md", ".csv", ".json"}
