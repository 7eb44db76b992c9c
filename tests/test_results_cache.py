"""The results cache under damage: truncated, deleted or edited files are recomputed or
refused by name, never reused as they are."""

from __future__ import annotations

import json

import pytest

from nwnbook.errors import NwnbookError
from nwnbook.pipeline.layout import ResultsLayout
from nwnbook.pipeline.protocol import evaluate, load_evaluation, reproduce
from nwnbook.pipeline.records import Evaluation
from nwnbook.pipeline.storage import make_storage
from nwnbook.task import Case

CASE = Case("nonvn", 18)


@pytest.fixture
def evaluated(tmp_path):
    """A smoke evaluation of the defaults, saved with its run files."""
    ev = evaluate(CASE, "smoke", "default", results=tmp_path, progress=False)
    return tmp_path, ev


def _layout(root):
    return ResultsLayout(root, "smoke")


def _run_file(root, ev):
    return _layout(root).runs(ev.name) / ev.records[0].file


def test_an_intact_evaluation_is_reused(evaluated):
    root, ev = evaluated
    again = evaluate(CASE, "smoke", "default", results=root, progress=False)
    assert again.reused and again.records == ev.records


@pytest.mark.parametrize("damage", ["truncate", "delete"])
def test_a_damaged_run_file_is_recomputed(evaluated, damage):
    root, ev = evaluated
    path = _run_file(root, ev)
    if damage == "truncate":
        path.write_bytes(path.read_bytes()[:100])
    else:
        path.unlink()
    again = evaluate(CASE, "smoke", "default", results=root, progress=False)
    assert not again.reused
    assert not again.damaged_runs(_layout(root))
    assert again.load_run(again.records[0], _layout(root)).metrics == ev.records[0].metrics


def test_an_edited_metric_is_refused_by_name_and_recomputed(evaluated):
    root, ev = evaluated
    path = _layout(root).evaluation(ev.name)
    data = json.loads(path.read_text())
    data["records"][0]["metrics"]["accuracy_100"] = 0.9999
    path.write_text(json.dumps(data))
    with pytest.raises(NwnbookError, match=f"{path.name} was changed after it was written"):
        load_evaluation(CASE, "smoke", "default", results=root)
    again = evaluate(CASE, "smoke", "default", results=root, progress=False)
    assert not again.reused and again.records[0].metrics == ev.records[0].metrics


def test_a_truncated_evaluation_is_refused_by_name_and_recomputed(evaluated):
    root, ev = evaluated
    path = _layout(root).evaluation(ev.name)
    path.write_text(path.read_text()[:200])
    with pytest.raises(NwnbookError, match=f"{path.name} cannot be read as an evaluation"):
        Evaluation.load(path)
    assert not evaluate(CASE, "smoke", "default", results=root, progress=False).reused


def test_a_damaged_journal_is_refused_by_name(tmp_path):
    import optuna

    layout = _layout(tmp_path)
    store = make_storage(None, layout)
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.create_study(study_name="s", storage=store)
    study.optimize(lambda t: t.suggest_float("x", 0, 1), n_trials=3)
    lines = layout.journal.read_text().splitlines(True)
    lines[2] = lines[2][:40] + "\n"
    layout.journal.write_text("".join(lines))
    with pytest.raises(NwnbookError, match=r"optuna\.journal: the Optuna journal is damaged"):
        make_storage(None, layout)


def test_a_damaged_reproduce_log_is_refused_before_any_work(tmp_path):
    log = _layout(tmp_path).reproduce_log
    log.parent.mkdir(parents=True)
    log.write_text('{"history": [{"profile": ')
    with pytest.raises(NwnbookError, match=r"reproduce\.json is damaged"):
        reproduce("smoke", results=tmp_path, progress=False)
    assert not _layout(tmp_path).journal.exists()
