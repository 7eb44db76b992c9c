"""Tables of evaluations: flat rows, Markdown in the paper's format, CSV and JSON files.

Table 1 (train and autonomous accuracy and NRMSE over the score window, mean ± s.d. over
every run, realisations and their windows, the worst run, the paper's autonomous
accuracy beside ours) and the long-horizon table (NRMSE and JS
distance over the long window beside the paper's, the JS of two unrelated true windows,
the floors, the valid prediction time).

Examples
--------
>>> format_pm(0.9045, 0.0386)
'0.9045 ± 0.0386'
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

from ..errors import NwnbookError
from ..files import with_extension
from ..task.metrics import metric_key, summary_keys
from ..task.paper import PAPER_LONG_HORIZON, PAPER_TABLE1
from .provenance import provenance
from .records import Evaluation

__all__ = [
    "METHOD_LABEL",
    "format_pm",
    "table_markdown",
    "table_rows",
    "write_table",
    "write_tables",
]

METHOD_LABEL = {
    "vn": "VN",
    "nonvn": "non-VN",
    "esn": "ESN",
    "nvar": "NVAR (lin + quad)",
    "nvar3": "NVAR (lin + cubic)",
}
"""How tables and figures name the methods: the paper's readouts and the baselines."""


def format_pm(mean: float, sd: float, digits: int = 4) -> str:
    """``mean ± sd`` with ``digits`` decimals; ``–`` when the mean is not finite."""
    if not math.isfinite(mean):
        return "–"
    return f"{mean:.{digits}f} ± {sd:.{digits}f}"


def table_rows(evaluations: list[Evaluation]) -> list[dict]:
    """One flat row per evaluation: mean and s.d. of each metric, the paper's values."""
    rows = []
    for ev in evaluations:
        s = ev.summary
        cfg = ev.records[0].config
        row: dict = {
            "series": ev.case.series.slug,
            "tau": ev.case.tau,
            "method": ev.case.method,
            "source": ev.source,
            "n": s.n,
            "windows_per_realisation": s.n // max(len(ev.seeds), 1),
            "diverged": s.diverged,
            "score_window": cfg.score_window,
            "long_window": cfg.long_window,
        }
        for key in summary_keys(cfg.score_window, cfg.long_window):
            if key in s:
                row[f"{key}_mean"] = s[key].mean
                row[f"{key}_sd"] = s[key].sd
        row[f"{metric_key('accuracy', cfg.score_window)}_worst"] = s.score.min
        kept = s.score_non_diverged
        row[f"{metric_key('accuracy', cfg.score_window)}_non_diverged_mean"] = (
            kept.mean if kept else math.nan
        )
        paper = {**PAPER_TABLE1.get(ev.case, {}), **PAPER_LONG_HORIZON.get(ev.case, {})}
        for col, (mean, sd) in paper.items():
            row[f"paper_{col}_mean"] = mean
            row[f"paper_{col}_sd"] = sd
        row["params"] = json.dumps(ev.params, sort_keys=True)
        rows.append(row)
    return rows


def _pm(row: dict, col: str, digits: int = 4) -> str:
    if f"{col}_mean" not in row:
        return "–"
    return format_pm(row[f"{col}_mean"], row[f"{col}_sd"], digits)


def table_markdown(rows: list[dict], which: str = "both") -> str:
    """Table 1 (paper format, with the paper's autonomous accuracy beside ours) and/or the
    long-horizon table, as Markdown; ``which`` is ``"table1"``, ``"long"`` or ``"both"``."""
    if which not in ("table1", "long", "both"):
        raise NwnbookError(f"which must be 'table1', 'long' or 'both', got {which!r}")
    lines, lines2 = [], []
    for r in rows:
        s, w = r["score_window"], r["long_window"]
        acc, nr = metric_key("accuracy", s), metric_key("nrmse", s)
        nl, js = metric_key("nrmse", w), metric_key("js", w)
        case = r["tau"] if r["tau"] is not None else r["series"]
        label = METHOD_LABEL[r["method"]]
        lines.append(
            f"| {case} | {label} | {r['source']} | {_pm(r, 'train_accuracy')} "
            f"| {_pm(r, acc)} | {r[acc + '_worst']:.4f} "
            f"| {_pm(r, metric_key('accuracy_series', s))} "
            f"| {_pm(r, 'train_nrmse')} | {_pm(r, nr)} "
            f"| {_pm(r, 'paper_' + acc)} | {r['diverged']}/{r['n']} |"
        )
        lines2.append(
            f"| {case} | {label} | {r['source']} | {_pm(r, nl, 3)} "
            f"| {_pm(r, metric_key('nrmse_series', w), 3)} | {_pm(r, 'paper_' + nl, 3)} "
            f"| {_pm(r, js, 3)} | {_pm(r, 'paper_' + js, 3)} "
            f"| {_pm(r, metric_key('js_calibration', w), 3)} "
            f"| {_pm(r, metric_key('floor_mean_accuracy', s), 3)} "
            f"| {_pm(r, metric_key('floor_last_value_accuracy', s), 3)} "
            f"| {_pm(r, 'valid_steps', 1)} | {_pm(r, 'valid_lyapunov_times', 2)} |"
        )
    s, w = (rows[0]["score_window"], rows[0]["long_window"]) if rows else (100, 500)
    head = (
        "| τ | method | params | train accuracy | autonomous accuracy | worst run "
        "| autonomous accuracy, series range | train NRMSE "
        "| autonomous NRMSE | paper autonomous accuracy | diverged |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|\n"
    )
    head2 = (
        f"| τ | method | params | NRMSE T={w} | NRMSE T={w}, series range | paper "
        f"| JS T={w} | paper | JS of two true "
        f"windows | floor accuracy T={s}: mean | floor: last value | valid steps "
        "| Lyapunov times |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n"
    )
    table1 = head + "\n".join(lines) + "\n"
    long = head2 + "\n".join(lines2) + "\n"
    return {"table1": table1, "long": long, "both": table1 + "\n" + long}[which]


def write_table(rows: list[dict], path: str | Path, provenance: dict | None = None) -> None:
    """Write summary rows (flat dicts) as CSV and JSON next to each other.

    The JSON holds the list of rows, or ``{"rows": ..., "provenance": ...}`` when a
    provenance record is given.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    body = rows if provenance is None else {"rows": rows, "provenance": provenance}
    with_extension(path, ".json").write_text(json.dumps(body, indent=2))
    keys: list[str] = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    with with_extension(path, ".csv").open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=keys)
        writer.writeheader()
        for r in rows:
            writer.writerow(
                {
                    k: (f"{v:.6g}" if isinstance(v, float) and math.isfinite(v) else v)
                    for k, v in r.items()
                }
            )


def write_tables(
    evaluations: list[Evaluation], stem: str | Path, meta: dict | None = None, **run
) -> Path:
    """Write ``stem.md`` (Markdown), ``stem.csv`` and ``stem.json``.

    The Markdown is a pure function of the evaluations and ``meta`` (what defines the
    numbers: profile, protocol, seed), so the same results give the same bytes; the
    provenance (command, date, commit, versions) and ``run`` (how it ran: executor,
    workers) go into the JSON.
    """
    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    rows = table_rows(evaluations)
    info = provenance(meta or {}, **run)
    write_table(rows, stem, provenance=info)
    seeds = sorted({s for ev in evaluations for s in ev.seeds})
    text = (
        "# Table 1 recomputed (mean ± s.d. over runs: realisations and their windows)\n\n"
        f"Accuracy = 1 − NRMSE over the first {rows[0]['score_window'] if rows else 100} "
        f"closed-loop steps; evaluation seeds {seeds}; "
        "a diverged run scores NRMSE 2 (accuracy −1) and JS √ln2.\n\n" + table_markdown(rows)
    )
    if meta:
        text += "\nRun: " + json.dumps(meta) + "\n"
    sidecar = with_extension(stem, ".json").name
    text += f"\nProvenance (command, date, commit, versions): {sidecar}\n"
    with_extension(stem, ".md").write_text(text)
    return with_extension(stem, ".md")
