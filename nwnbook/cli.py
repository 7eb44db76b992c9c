"""Command line: ``nwnbook network | simulate | predict | tune | evaluate | reproduce |
departures | beyond | bench``.

This module only parses arguments, calls the package and prints. Bad input
(:class:`nwnbook.errors.NwnbookError`) becomes one line on stderr and exit code 2; any
other exception is a bug and shows its traceback.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np

from .errors import NwnbookError

__all__ = ["build_parser", "main"]


def _positive_int(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be an integer >= 1, got {text}")
    return value


def _nonneg_int(text: str) -> int:
    value = int(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be an integer >= 0, got {text}")
    return value


def _positive_float(text: str) -> float:
    value = float(text)
    if not (np.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"must be a finite number > 0, got {text}")
    return value


def _checked(check, what: str):
    """An argparse type running a :mod:`nwnbook.files` check before any work starts."""

    def parse(text: str) -> Path:
        try:
            return check(Path(text), what)
        except NwnbookError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    return parse


def _out_file(text: str) -> Path:
    """An ``--out`` path, checked for writability before any work starts."""
    from .files import check_writable

    return _checked(check_writable, "--out")(text)


def _results_dir(text: str) -> Path:
    """A ``--results`` root: created if missing, and checked for writability."""
    from .files import writable_dir

    return _checked(writable_dir, "--results")(text)


def _network_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--nodes", type=_positive_int, default=500, help="nodes (wires), default 500")
    p.add_argument("--seed", type=_nonneg_int, default=0, help="network seed, default 0")
    p.add_argument(
        "--network", type=Path, help="load this network (.npz from --out, or .npy adjacency)"
    )


def _load_network(args):
    from .model.network import paper_network, read_network

    if args.network is None:
        return paper_network(args.seed, n_nodes=args.nodes)
    return read_network(args.network)


def _series(args):
    """The series named by ``--series`` (and ``--tau`` for Mackey–Glass)."""
    from .errors import NwnbookError
    from .task.series import SOURCES

    if args.series in (None, "mackey-glass"):
        return SOURCES["mackey-glass"](tau=18 if args.tau is None else args.tau)
    if args.tau is not None:
        raise NwnbookError(f"--tau is the Mackey-Glass delay; --series {args.series} has none")
    return SOURCES[args.series]()


def _case(args):
    from .task import Case

    return Case(args.method, _series(args))


def _profile(args):
    """The profile named by ``--profile``, read literally with ``--literal``, with
    ``--windows`` windows per evaluation realisation."""
    from .pipeline.profiles import get_profile

    prof = get_profile(args.profile)
    prof = prof.literal() if args.literal else prof
    windows = getattr(args, "windows", None)
    return replace(prof, n_windows=windows) if windows else prof


def _cmd_network(args) -> int:
    net = _load_network(args)
    summary = net.summary()
    if args.out:
        summary["file"] = str(net.save(args.out))
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        for key, value in summary.items():
            print(f"{key:12s} {value}")
    return 0


def _cmd_simulate(args) -> int:
    from .model import JunctionParams, SolverOptions
    from .pipeline.jobs import simulate_to_file

    summary = simulate_to_file(
        _load_network(args),
        n_inputs=args.inputs,
        electrode_seed=args.electrode_seed,
        dt=args.dt,
        steps=args.steps,
        substeps=args.substeps,
        drive_file=args.drive,
        amplitude=args.amplitude,
        params=JunctionParams(decay_stops_at_zero=args.decay_stops_at_zero),
        solver=SolverOptions(preconditioner=args.solver),
        out=args.out,
        progress=not args.quiet,
    )
    print(json.dumps(summary, indent=2))
    return 0


def _cmd_bench(args) -> int:
    from .model import SolverOptions
    from .pipeline.bench import format_table, run_benchmark
    from .pipeline.provenance import provenance

    for name in (*args.preconditioners, *args.size_preconditioners):
        SolverOptions(preconditioner=name)  # a clear error before anything runs

    sizes = tuple(args.sizes)
    result = run_benchmark(
        sizes=sizes,
        steps=args.steps,
        seed=args.seed,
        processes=args.processes,
        parallel_nodes=args.parallel_nodes,
        preconditioners=tuple(args.preconditioners),
        size_preconditioners=tuple(args.size_preconditioners),
        progress=(lambda _msg: None) if args.json else print,
    )
    result["provenance"] = provenance(
        {
            "sizes": sizes,
            "steps": args.steps,
            "seed": args.seed,
            "preconditioners": args.preconditioners,
            "size_preconditioners": args.size_preconditioners,
            "processes": args.processes,
            "parallel_nodes": args.parallel_nodes,
        }
    )
    if args.out:
        Path(args.out).write_text(json.dumps(result, indent=2))
    if args.json:
        print(json.dumps(result["records"] + result["sizes"], indent=2))
    else:
        print()
        print(format_table(result))
    return 0


_OVERRIDES = {
    "alpha": float,
    "ridge": float,
    "t_train": int,
    "dt": float,
    "period": float,
    "n_readout": int,
    "n_virtual": int,
    "nonvn_nodes": int,
    "scheme": str,
    "normalisation": str,
    "washout": int,
    "series_offset": int,
    "horizon": int,
    "score_window": int,
    "long_window": int,
    "n_nodes": int,
    "network_seed": int,
    "electrode_seed": int,
    "weight_seed": int,
    "esn_units": int,
    "esn_radius": float,
    "esn_leak": float,
    "esn_density": float,
    "esn_bias": float,
    "nvar_delays": int,
    "nvar_stride": int,
}


def _cmd_predict(args) -> int:
    from .pipeline.jobs import predict
    from .task import preset
    from .task.metrics import summary_keys

    config = preset(args.method, _series(args), args.preset).with_seed(args.seed)
    changes = {k: getattr(args, k) for k in _OVERRIDES if getattr(args, k) is not None}
    if args.bias:
        changes["bias"] = True
    config = replace(config, **changes)
    record = {**predict(config, out=args.out, progress=not args.quiet), "preset": args.preset}
    if args.json:
        print(json.dumps(record, indent=2))
    else:
        m = record["metrics"]
        print(f"{args.method} {config.series.label} seed={args.seed} ({args.preset} preset)")
        for key in (*summary_keys(config.score_window, config.long_window), "diverged"):
            if key in m:
                print(f"  {key:32s} {m[key]}")
        print(f"  wall_s                           {record['info']['wall_s']:.1f}")
    return 0


def _cmd_tune(args) -> int:
    from .pipeline.tuning import tune

    summary = tune(
        _case(args),
        trials=args.trials,
        profile=_profile(args),
        storage=args.storage,
        name=args.study,
        space=args.space,
        workers=args.workers,
        seed=args.seed,
        results=args.results,
        prune=not args.no_prune,
        ridge_search=args.ridge_search,
        dask=args.dask,
        progress=not args.quiet,
    )
    print(json.dumps(summary, indent=2))
    return 0


def _cmd_evaluate(args) -> int:
    from .pipeline.layout import ResultsLayout
    from .pipeline.protocol import evaluate
    from .pipeline.tables import table_markdown, table_rows, write_tables

    case = _case(args)
    prof = _profile(args)
    ev = evaluate(
        case,
        profile=prof,
        source=args.params,
        storage=args.storage,
        study=args.study,
        space=args.space,
        workers=args.workers,
        results=args.results,
        progress=not args.quiet,
        force=args.force,
        ridge_search=args.ridge_search,
        dask=args.dask,
    )
    stem = ResultsLayout(args.results, ev.profile).case_table(case, args.params, prof.n_windows)
    write_tables([ev], stem, {"profile": prof.name, "params": args.params})
    if args.json:
        body = {
            "origin": ev.origin,
            "params": ev.params,
            "seeds": ev.seeds,
            "summary": ev.summary.to_json(),
        }
        print(json.dumps(body, indent=2))
    else:
        print(table_markdown(table_rows([ev])))
        print(f"written: {stem}.md/.csv/.json ({'reused' if ev.reused else 'computed'})")
    return 0


def _cmd_reproduce(args) -> int:
    from .pipeline.layout import ResultsLayout
    from .pipeline.protocol import reproduce

    prof = _profile(args)
    record = reproduce(
        prof,
        workers=args.workers,
        storage=args.storage,
        results=args.results,
        sources=tuple(args.params),
        progress=not args.quiet,
        ridge_search=args.ridge_search,
        series=None if args.series is None and args.tau is None else _series(args),
        seed=args.seed,
        dask=args.dask,
    )
    layout = ResultsLayout(args.results, prof.name)
    print((layout.base / record["table"]).read_text())
    log = layout.reproduce_log
    print(f"total wall {record['provenance']['wall_s']:.0f} s; steps in {log}")
    return 0


def _cmd_departures(args) -> int:
    from .pipeline.departures import FACTORS, effect_rows, factor_studies, get_factor, write_effects
    from .pipeline.layout import ResultsLayout

    prof = _profile(args)
    layout = ResultsLayout(args.results, prof.name)
    factors = [get_factor(name) for name in args.factor] if args.factor else FACTORS
    studies = factor_studies(
        prof, layout, factors, args.workers, progress=not args.quiet, dask=args.dask
    )
    rows = [row for f in factors for row in effect_rows(f, studies[f.name])]
    path = write_effects(
        rows, layout.departures, {"profile": prof.name, "factors": [f.name for f in factors]}
    )
    print(path.read_text())
    return 0


def _cmd_beyond(args) -> int:
    import optuna

    from .pipeline.beyond import STUDIES, run_study
    from .report.tables import markdown_table

    optuna.logging.set_verbosity(optuna.logging.WARNING)  # many studies: tables, not trial lines
    prof = _profile(args)
    for name in args.study or STUDIES:
        _, path = run_study(
            name, prof, args.results, args.workers, not args.quiet, args.dask, args.seed
        )
        rows = json.loads(path.read_text())["rows"]
        keys = [*STUDIES[name], "runs", "diverged", "accuracy_mean", "valid_steps_mean"]
        keys += [k for k in ("trials", "tuning_s") if k in rows[0]]
        cells = [[f"{r[k]:.3f}" if isinstance(r[k], float) else r[k] for k in keys] for r in rows]
        print(f"## {name} ({path})\n\n{markdown_table(keys, cells)}\n")
    return 0


def _budget_args(p: argparse.ArgumentParser, workers_default: int | None = None) -> None:
    """Profile, results root, workers, progress and the literal protocol (every command
    that runs the protocol's realisations)."""
    p.add_argument("--profile", default="quick", help="smoke, quick or paper (default quick)")
    p.add_argument(
        "--workers",
        type=_positive_int,
        default=workers_default,
        help=f"local processes (default: {workers_default or 'all CPUs'})",
    )
    p.add_argument(
        "--dask",
        metavar="ADDRESS",
        help="run the tasks on a Dask cluster: a scheduler address (tcp://host:8786) or "
        "'local' (a local cluster of --workers one-thread processes); the numbers do not "
        "change",
    )
    p.add_argument("--results", type=_results_dir, default=Path("results"), help="results root")
    p.add_argument("--quiet", action="store_true", help="no progress bars")
    p.add_argument(
        "--literal",
        action="store_true",
        help="the paper's protocol read literally: one fixed window for every realisation, "
        "tuning scored over T = 100 only (results under <profile>-literal)",
    )


def _protocol_args(
    p: argparse.ArgumentParser, workers_default: int | None = None, windows: bool = True
) -> None:
    """:func:`_budget_args`, the Optuna storage and ridge search, and (evaluations only)
    the windows per realisation."""
    _budget_args(p, workers_default)
    p.add_argument(
        "--storage",
        help="Optuna storage URL or journal file (default results/<profile>/optuna.journal)",
    )
    p.add_argument(
        "--ridge-search",
        choices=["tpe", "grid"],
        help="search the ridge with TPE or exactly inside each trial (default: the profile's)",
    )
    if windows:
        p.add_argument(
            "--windows",
            type=_positive_int,
            help="windows per evaluation realisation (default 1; each a run of its own)",
        )


def _study_seed_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--seed",
        type=_nonneg_int,
        default=0,
        help="the studies' seed (batch b of a study is proposed by TPE seeded by (seed, b)); "
        "default 0",
    )


def _case_args(p: argparse.ArgumentParser, required: bool = False) -> None:
    from .task.experiment import METHODS

    p.add_argument(
        "--method",
        choices=METHODS,
        required=required,
        default="nonvn",
        help="the paper's readouts (nonvn, vn) or a software baseline: esn, nvar "
        "(NG-RC, linear + quadratic), nvar3 (linear + cubic); default nonvn",
    )
    _series_args(p)


def _series_args(p: argparse.ArgumentParser, what: str = "the series to predict") -> None:
    from .task.series import SOURCES

    p.add_argument(
        "--series",
        choices=tuple(SOURCES),
        help=f"{what}: the paper's Mackey-Glass map (default) or a flow sampled at its "
        "default step (nwnbook.task.flows: lorenz63, rossler, hyper-rossler; coordinate x)",
    )
    p.add_argument(
        "--tau",
        type=_positive_int,
        help="Mackey-Glass delay, any integer >= 1 (the paper: 18, 21; default 18)",
    )


def build_parser() -> argparse.ArgumentParser:
    """The ``nwnbook`` argument parser."""
    from .model.preconditioners import KINDS
    from .pipeline.beyond import STUDIES
    from .pipeline.protocol import SOURCES

    parser = argparse.ArgumentParser(prog="nwnbook", description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("network", help="generate (or load) a network and print its statistics")
    _network_args(p)
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument("--out", type=_out_file, help="save the network (.npz)")
    p.set_defaults(func=_cmd_network)

    p = sub.add_parser("simulate", help="drive a network and save the run (.npz)")
    _network_args(p)
    p.add_argument("--steps", type=_positive_int, default=200, help="input values, default 200")
    p.add_argument("--dt", type=_positive_float, default=0.05, help="time step (s), default 0.05")
    p.add_argument("--substeps", type=_positive_int, default=1, help="steps per input value")
    p.add_argument("--inputs", type=_positive_int, default=25, help="input electrodes, default 25")
    p.add_argument("--electrode-seed", type=_nonneg_int, default=0, help="electrode/drive seed")
    p.add_argument(
        "--amplitude",
        type=_positive_float,
        default=0.5,
        help="default drive amplitude (V), default 0.5",
    )
    p.add_argument(
        "--drive",
        type=Path,
        help="drive .npy: (steps, inputs) volts, or (steps,) for the same on all",
    )
    p.add_argument("--solver", default="auto", choices=["auto", *KINDS])
    p.add_argument(
        "--decay-stops-at-zero",
        action="store_true",
        help="stop decaying states at zero instead of the published sgn(lambda)",
    )
    p.add_argument("--out", type=_out_file, help="save the run (.npz)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=_cmd_simulate)

    p = sub.add_parser("predict", help="train a readout and predict Mackey-Glass autonomously")
    _case_args(p)
    p.add_argument(
        "--seed",
        type=_nonneg_int,
        default=0,
        help="realisation: network, electrode and weight seeds (default 0)",
    )
    p.add_argument(
        "--preset",
        choices=["default", "paper"],
        default="default",
        help="hyperparameters: this project's defaults or the paper's (section 2.5)",
    )
    for name, kind in _OVERRIDES.items():
        flag = "--" + name.replace("_", "-")
        p.add_argument(flag, type=kind, default=None, help=f"override {name}")
    p.add_argument("--bias", action="store_true", help="fit an unpenalised readout intercept")
    p.add_argument("--json", action="store_true", help="print everything as JSON")
    p.add_argument("--out", type=_out_file, help="save trajectories and metrics (.npz)")
    p.add_argument("--quiet", action="store_true", help="no progress bars")
    p.set_defaults(func=_cmd_predict)

    p = sub.add_parser("tune", help="run or continue an Optuna study (resumable, parallel)")
    _case_args(p, required=True)
    p.add_argument("--trials", type=_positive_int, help="finished trials wanted (profile's)")
    p.add_argument("--space", help="search space: paper, wide or smoke (profile's default)")
    p.add_argument(
        "--study",
        help="study name (default e.g. vn-tau18-wide-h500-seeded-quick: case, space, "
        "objective, profile)",
    )
    _study_seed_arg(p)
    p.add_argument("--no-prune", action="store_true", help="never prune a trial early")
    _protocol_args(p, workers_default=1, windows=False)
    p.set_defaults(func=_cmd_tune)

    p = sub.add_parser(
        "evaluate", help="Table 1 for one case on fresh evaluation realisations (T = 500)"
    )
    _case_args(p, required=True)
    p.add_argument(
        "--params",
        choices=SOURCES,
        default="best",
        help="the study's best trial (default; chosen after re-scoring), the best tuning "
        "score alone (best-tuning), the project defaults, or the paper's values",
    )
    p.add_argument("--study", help="study name for --params best")
    p.add_argument("--space", help="search space of the study (profile's default)")
    p.add_argument("--force", action="store_true", help="recompute even if results exist")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    _protocol_args(p)
    p.set_defaults(func=_cmd_evaluate)

    p = sub.add_parser(
        "reproduce",
        help="tune, evaluate and tabulate the four cases and the baselines (idempotent)",
    )
    p.add_argument(
        "--params",
        nargs="+",
        choices=SOURCES,
        default=["best", "default"],
        help="hyperparameter sources to evaluate (default: best default)",
    )
    _series_args(p, "instead of the paper's four cases, every method on this series")
    _study_seed_arg(p)
    _protocol_args(p)
    p.set_defaults(func=_cmd_reproduce)

    p = sub.add_parser(
        "departures",
        help="factor studies of the departures from the paper, on exploration realisations",
    )
    p.add_argument(
        "--factor",
        nargs="+",
        help="factors to run (default: all of nwnbook.pipeline.departures.FACTORS)",
    )
    _budget_args(p)
    p.set_defaults(func=_cmd_departures)

    p = sub.add_parser(
        "beyond",
        help="the paper's open questions: tuned network sizes, readout selection, other systems",
    )
    p.add_argument(
        "--study",
        nargs="+",
        choices=list(STUDIES),
        help="studies to run (default: all of nwnbook.pipeline.beyond.STUDIES)",
    )
    _study_seed_arg(p)
    _budget_args(p)
    p.set_defaults(func=_cmd_beyond)

    p = sub.add_parser("bench", help="simulator speed against the dense MNA reference")
    p.add_argument(
        "--sizes",
        type=_positive_int,
        nargs="*",
        default=[250, 500, 1000, 2000, 5000],
        help="network sizes of the scaling lines (none: skip them)",
    )
    p.add_argument(
        "--preconditioners",
        nargs="+",
        default=["chol32", "chol", "lowrank", "dense", "jacobi"],
        help="solvers timed at every operating point of the paper-size network",
    )
    p.add_argument(
        "--size-preconditioners",
        nargs="+",
        default=["auto"],
        help="solvers of the scaling lines (default: auto, the simulator's own choice)",
    )
    p.add_argument("--steps", type=_positive_int, default=600, help="timed steps per point")
    p.add_argument("--seed", type=_nonneg_int, default=0)
    p.add_argument(
        "--processes",
        type=_positive_int,
        default=2,
        help="independent realisations run at once for the throughput line",
    )
    p.add_argument(
        "--parallel-nodes",
        type=_positive_int,
        default=500,
        help="network size of the throughput line (default 500)",
    )
    p.add_argument("--json", action="store_true", help="print the records as JSON")
    p.add_argument("--out", type=_out_file, help="also write the full result (JSON)")
    p.set_defaults(func=_cmd_bench)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``nwnbook`` console script."""
    from threadpoolctl import threadpool_limits

    args = build_parser().parse_args(argv)
    # One BLAS thread per process (faster for these solves) unless the user set one.
    limit = None if "OPENBLAS_NUM_THREADS" in os.environ else 1
    try:
        with threadpool_limits(limits=limit):
            return args.func(args)
    except NwnbookError as exc:  # bad input: one clear line, no traceback
        print(f"nwnbook {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:  # finished trials and evaluations are kept
        print(f"nwnbook {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    raise SystemExit(main())
