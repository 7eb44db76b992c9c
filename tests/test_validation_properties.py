"""Property tests of the validators of the public entry points: any value either works
or is refused with :class:`NwnbookError` naming the parameter, never another exception."""

from __future__ import annotations

import dataclasses

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from nwnbook.errors import NwnbookError
from nwnbook.model import JunctionParams, Record, Simulator, SolverOptions, paper_network
from nwnbook.model.electrodes import check_electrodes
from nwnbook.task import ExperimentConfig, MackeyGlass
from nwnbook.task.inputs import InputScheme

ANY = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(min_value=-(10**12), max_value=10**12),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=8),
    st.lists(st.integers(-3, 3), max_size=3),
)
SETTINGS = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _accepts_or_names(build, name: str) -> None:
    try:
        build()
    except NwnbookError as exc:
        assert name.split(".")[-1] in str(exc), f"{exc} does not name {name}"


def _field_names(cls) -> list[str]:
    return [f.name for f in dataclasses.fields(cls)]


@SETTINGS
@given(name=st.sampled_from(_field_names(JunctionParams)), value=ANY)
def test_junction_params_accept_or_name_the_field(name, value):
    _accepts_or_names(lambda: JunctionParams(**{name: value}), name)


@SETTINGS
@given(name=st.sampled_from(_field_names(SolverOptions)), value=ANY)
def test_solver_options_accept_or_name_the_field(name, value):
    _accepts_or_names(lambda: SolverOptions(**{name: value}), name)


CONFIG_FIELDS = [n for n in _field_names(ExperimentConfig) if n not in ("method", "series")]


@SETTINGS
@given(
    method=st.sampled_from(["vn", "nonvn"]),
    name=st.sampled_from(CONFIG_FIELDS),
    value=ANY,
)
def test_experiment_config_accepts_or_names_the_field(method, name, value):
    _accepts_or_names(lambda: ExperimentConfig(method, 18, **{name: value}), name)


@SETTINGS
@given(tau=ANY)
def test_mackey_glass_accepts_or_names_tau(tau):
    _accepts_or_names(lambda: MackeyGlass(tau=tau), "tau")


@SETTINGS
@given(scheme=ANY, alpha=ANY, normalisation=ANY)
def test_input_scheme_accepts_or_refuses_clearly(scheme, alpha, normalisation):
    try:
        InputScheme(scheme, alpha, normalisation)
    except NwnbookError as exc:
        assert any(n in str(exc) for n in ("scheme", "alpha", "normalisation"))


@SETTINGS
@given(inputs=st.lists(ANY, max_size=4), ground=st.lists(ANY, max_size=2))
def test_electrodes_accept_or_refuse_clearly(inputs, ground):
    try:
        check_electrodes(10, inputs, ground)
    except NwnbookError as exc:
        assert any(n in str(exc) for n in ("inputs", "ground", "free node"))


NET = paper_network(0, n_nodes=40)


@SETTINGS
@given(dt=ANY)
def test_simulator_accepts_or_names_dt(dt):
    _accepts_or_names(lambda: Simulator(NET, [0, 1], [2], dt=dt), "dt")


@SETTINGS
@given(
    drive=st.lists(st.floats(allow_nan=True, allow_infinity=True), min_size=1, max_size=6),
    substeps=ANY,
    nodes=ANY,
)
def test_simulator_runs_or_refuses_a_drive_clearly(drive, substeps, nodes):
    sim = Simulator(NET, [0, 1], [2], dt=0.05)
    d = np.asarray(drive, dtype=float)
    d = d[: 2 * (d.size // 2)].reshape(-1, 2) if d.size >= 2 else d.reshape(1, -1)
    try:
        sim.run(d, substeps=substeps, record=Record(nodes=nodes))
    except NwnbookError as exc:
        assert any(n in str(exc) for n in ("drive", "substeps", "Record.nodes", "recording"))
