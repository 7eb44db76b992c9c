"""The wire-drop generator, the paper preset and network I/O."""

from __future__ import annotations

import networkx as nx
import numpy as np
import pytest
from scipy import stats

from nwnbook.model.network import (
    PAPER_DEGREE_SD,
    PAPER_EDGES,
    NanowireNetwork,
    WireDrop,
    drop_wires,
    paper_network,
)


def test_same_seed_gives_same_network():
    a, b = paper_network(5, n_nodes=120), paper_network(5, n_nodes=120)
    np.testing.assert_array_equal(a.edges, b.edges)
    np.testing.assert_array_equal(a.wire_centres, b.wire_centres)


def test_different_seeds_give_different_networks():
    assert not np.array_equal(
        paper_network(1, n_nodes=120).edges, paper_network(2, n_nodes=120).edges
    )


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_paper_preset_matches_the_paper_family(seed):
    net = paper_network(seed)
    assert net.n_nodes == 500
    assert abs(net.n_edges / PAPER_EDGES - 1) <= 0.03
    assert abs(net.degrees.std() / PAPER_DEGREE_SD - 1) <= 0.15


def test_generator_degrees_resemble_the_paper_network(paper_adjacency):
    paper_degrees = paper_adjacency.sum(axis=1)
    ours = np.concatenate([paper_network(s).degrees for s in range(3)])
    assert stats.ks_2samp(ours, paper_degrees).statistic < 0.08


def test_the_paper_network_loads_from_its_adjacency(paper_adjacency):
    net = NanowireNetwork.from_adjacency(paper_adjacency)
    assert (net.n_nodes, net.n_edges) == (500, 9905)
    np.testing.assert_array_equal(net.adjacency(), paper_adjacency != 0)


def test_junction_points_lie_on_both_wires():
    net = paper_network(0, n_nodes=80)
    ends = net.wire_ends
    for (i, j), point in zip(net.edges[:50], net.junction_xy[:50], strict=True):
        for w in (i, j):
            a, b = ends[w]
            cross = (b - a)[0] * (point - a)[1] - (b - a)[1] * (point - a)[0]
            assert abs(cross) < 1e-6 * np.linalg.norm(b - a) ** 2
            assert np.dot(point - a, b - a) >= -1e-9


def test_drop_keeps_only_the_largest_component():
    net = drop_wires(300, seed=4, drop=WireDrop(box_um=700))
    assert nx.is_connected(net.to_networkx())
    assert net.n_nodes <= 300


def test_vectorised_intersections_match_a_pairwise_check():
    net = drop_wires(60, seed=9, drop=WireDrop(box_um=250))
    ends = net.wire_ends

    def crosses(p1, p2, q1, q2):
        def orient(a, b, c):
            return np.sign((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))

        return orient(p1, p2, q1) != orient(p1, p2, q2) and orient(q1, q2, p1) != orient(q1, q2, p2)

    expected = {
        (i, j)
        for i in range(net.n_nodes)
        for j in range(i + 1, net.n_nodes)
        if crosses(*ends[i], *ends[j])
    }
    assert {tuple(e) for e in net.edges.tolist()} == expected


def _all_pairs_crossings(ends):
    """Every pair tested directly, with the wire drop's own arithmetic."""
    p, r = ends[:, 0], ends[:, 1] - ends[:, 0]
    i, j = np.triu_indices(len(ends), k=1)
    rxs = r[i, 0] * r[j, 1] - r[i, 1] * r[j, 0]
    q = p[j] - p[i]
    with np.errstate(divide="ignore", invalid="ignore"):
        s = (q[:, 0] * r[j, 1] - q[:, 1] * r[j, 0]) / rxs
        t = (q[:, 0] * r[i, 1] - q[:, 1] * r[i, 0]) / rxs
    hit = (rxs != 0) & (s >= 0) & (s <= 1) & (t >= 0) & (t <= 1)
    return np.column_stack([i[hit], j[hit]]), p[i[hit]] + s[hit, None] * r[i[hit]]


def test_the_grid_search_finds_exactly_the_crossings_of_an_all_pairs_test():
    from nwnbook.model.network import _intersections

    rng = np.random.default_rng(5)
    start = rng.uniform(0, 1000, (600, 2))
    # Lengths from a few microns to most of the box: many cells per segment for some.
    step = rng.normal(size=(600, 2)) * rng.choice([5.0, 100.0, 600.0], size=(600, 1))
    step[:5] = [[50.0, 0.0]] * 5  # parallel, collinear-offset segments
    ends = np.stack([start, start + step], axis=1)
    want_pairs, want_points = _all_pairs_crossings(ends)
    pairs, points = _intersections(ends)
    assert len(want_pairs) > 1000
    assert np.array_equal(pairs, want_pairs) and np.array_equal(points, want_points)


def test_save_and_load_round_trip(tmp_path):
    net = paper_network(2, n_nodes=50)
    back = NanowireNetwork.load(net.save(tmp_path / "net.npz"))
    np.testing.assert_array_equal(back.edges, net.edges)
    np.testing.assert_array_equal(back.junction_xy, net.junction_xy)
    assert back.seed == 2 and back.box_um == net.box_um


def test_networkx_export_carries_positions_and_edge_indices():
    net = paper_network(2, n_nodes=50)
    graph = net.to_networkx()
    assert graph.number_of_nodes() == 50 and graph.number_of_edges() == net.n_edges
    i, j = net.edges[7]
    assert graph.edges[int(i), int(j)]["index"] == 7
    assert len(graph.nodes[0]["pos"]) == 2


def test_wire_density_is_kept_across_sizes():
    small, large = paper_network(0, n_nodes=250), paper_network(0, n_nodes=1000)
    assert abs(small.degrees.mean() / large.degrees.mean() - 1) < 0.2


def test_from_edges_normalises_orientation():
    net = NanowireNetwork.from_edges([[1, 0], [2, 1], [0, 2]])
    np.testing.assert_array_equal(net.edges, [[0, 1], [0, 2], [1, 2]])


@pytest.mark.parametrize(
    ("edges", "message"),
    [([[0, 0]], "self-loops"), ([[0, 1], [1, 0]], "repeat"), ([[0, 1], [2, 3]], "connected")],
)
def test_bad_edge_lists_are_refused(edges, message):
    with pytest.raises(ValueError, match=message):
        NanowireNetwork.from_edges(edges)


def test_asymmetric_adjacency_is_refused():
    a = np.zeros((3, 3))
    a[0, 1] = a[1, 2] = a[2, 1] = 1
    with pytest.raises(ValueError, match="symmetric"):
        NanowireNetwork.from_adjacency(a)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"n_nodes": 5}, "n_nodes"),
        ({"seed": -1}, "seed"),
        ({"edge_tolerance": 2.0}, "edge_tolerance"),
    ],
)
def test_bad_preset_arguments_are_refused_by_name(kwargs, name):
    with pytest.raises(ValueError, match=name):
        paper_network(**kwargs)


def test_bad_wire_drop_geometry_is_refused():
    with pytest.raises(ValueError, match="length_mean"):
        WireDrop(length_mean=0)
