"""Nanowire network geometry: the wire drop, junctions, and the graph abstraction.

Nanowires are straight segments dropped in a square box; every crossing of two
segments is a memristive junction (an edge), every wire a node. The generator follows
the group's conventions (Kuncic group simulators):

- wire lengths ~ Gamma with mean ``length_mean`` (um) and s.d. ``length_sd`` (um);
- orientation ~ U[0, pi);
- centres ~ generalised normal (shape ``centre_beta``, location box/2, scale
  ``centre_scale``), redrawn until they fall inside the box;
- the largest connected component is kept (the circuit needs one component).

:func:`paper_network` grows the wire set one wire at a time from a single seeded
pool until the largest component holds exactly the requested number of nodes, so a
preset yields exactly 500 nodes (the paper's size) with ~9,900 junctions.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numba
import numpy as np
import scipy.sparse as sp
import scipy.sparse.csgraph as csgraph
from scipy import stats

from ..errors import NwnbookError, check_int, check_memory
from ..files import npz_path, open_npz

BYTES_PER_WIRE = 16_000
"""Working memory of the wire drop per wire, with margin (cell lists, the crossing
buffer of 64 crossings per wire, the network's arrays), for the size checks that refuse
a network this machine cannot hold."""

__all__ = [
    "BYTES_PER_WIRE",
    "PAPER_DEGREE_SD",
    "PAPER_EDGES",
    "PAPER_NODES",
    "NanowireNetwork",
    "WireDrop",
    "drop_wires",
    "paper_network",
    "read_network",
]

PAPER_NODES = 500
"""Nodes (wires) of the paper's network."""
PAPER_EDGES = 9905
"""Edges (junctions) of the paper's network."""
PAPER_DEGREE_SD = 19.0
"""Degree standard deviation of the paper's network (its published adjacency matrix)."""

_PAPER_BOX_UM = 500.0
_PAPER_CENTRE_SCALE_UM = 121.0


@dataclass(frozen=True)
class WireDrop:
    """Parameters of the random wire drop (lengths in micrometres).

    Parameters
    ----------
    box_um : float
        Side of the square box (um). Default 500.
    length_mean, length_sd : float
        Mean and s.d. of the Gamma-distributed wire lengths (um). Defaults 100 and 20.
    centre_beta : float
        Shape of the generalised normal of the wire centres (2 = Gaussian). Default 3.
    centre_scale_um : float or None
        Scale of the centre distribution (um); ``None`` gives ``0.242 * box_um``
        (121 um in a 500 um box, the group's value).
    """

    box_um: float = _PAPER_BOX_UM
    length_mean: float = 100.0
    length_sd: float = 20.0
    centre_beta: float = 3.0
    centre_scale_um: float | None = None

    def __post_init__(self) -> None:
        for name in ("box_um", "length_mean", "length_sd", "centre_beta"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise NwnbookError(f"WireDrop.{name} must be a finite number > 0, got {value!r}")
        if self.centre_scale_um is not None and not (
            math.isfinite(self.centre_scale_um) and self.centre_scale_um > 0
        ):
            raise NwnbookError(
                f"WireDrop.centre_scale_um must be None or > 0, got {self.centre_scale_um!r}"
            )

    @property
    def scale_um(self) -> float:
        """Scale of the centre distribution actually used (um)."""
        if self.centre_scale_um is not None:
            return self.centre_scale_um
        return self.box_um * _PAPER_CENTRE_SCALE_UM / _PAPER_BOX_UM

    @classmethod
    def for_nodes(cls, n_nodes: int) -> WireDrop:
        """The paper's drop scaled to ``n_nodes`` wires at the same wire density.

        The box side (and the centre scale with it) grows as ``sqrt(n_nodes / 500)``,
        so the number of wires per unit area, and hence the mean degree, stays that of
        the 500-node paper network.
        """
        check_int("n_nodes", n_nodes, low=2)
        return cls(box_um=_PAPER_BOX_UM * math.sqrt(n_nodes / PAPER_NODES))


@dataclass(frozen=True, eq=False)
class NanowireNetwork:
    """A nanowire network as a graph: nodes are wires, edges are junctions.

    Parameters
    ----------
    n_nodes : int
        Number of nodes N.
    edges : numpy.ndarray, shape (E, 2), int64
        Junctions as node pairs ``(i, j)`` with ``i < j``, sorted lexicographically.
        Junction voltage convention: ``v = V[i] - V[j]``.
    wire_centres, wire_ends : numpy.ndarray or None
        Centres (N, 2) and end points (N, 2, 2) of the wires (um), when the network came
        from a wire drop.
    junction_xy : numpy.ndarray or None, shape (E, 2)
        Crossing points of the junctions (um).
    box_um : float or None
        Side of the box (um).
    seed : int or None
        Seed of the wire drop.
    source : str
        Where the network came from (``"wire-drop"``, ``"adjacency"``, ``"edges"`` ...).
    """

    n_nodes: int
    edges: np.ndarray
    wire_centres: np.ndarray | None = None
    wire_ends: np.ndarray | None = None
    junction_xy: np.ndarray | None = None
    box_um: float | None = None
    seed: int | None = None
    source: str = "edges"
    meta: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        n = check_int("n_nodes", self.n_nodes, low=2)
        edges = np.asarray(self.edges)
        if edges.ndim != 2 or edges.shape[1] != 2 or edges.shape[0] == 0:
            raise NwnbookError(f"edges must have shape (E, 2) with E >= 1, got {edges.shape}")
        if not np.issubdtype(edges.dtype, np.integer):
            raise NwnbookError(f"edges must be integer node indices, got dtype {edges.dtype}")
        if edges.min() < 0 or edges.max() >= n:
            raise NwnbookError(f"edges must index nodes in [0, {n - 1}]")
        if np.any(edges[:, 0] >= edges[:, 1]):
            raise NwnbookError(
                "edges must satisfy i < j (no self-loops); use from_edges to normalise"
            )
        key = edges[:, 0].astype(np.int64) * n + edges[:, 1]
        if np.any(np.diff(key) <= 0) and np.unique(key).size != key.size:
            raise NwnbookError("edges must not repeat a node pair")
        n_comp = csgraph.connected_components(self.adjacency_sparse(edges, n), directed=False)[0]
        if n_comp != 1:
            raise NwnbookError(
                f"the network must be one connected component, got {n_comp}; "
                "use largest_component() first"
            )
        object.__setattr__(self, "edges", np.ascontiguousarray(edges, dtype=np.int64))

    # ------------------------------------------------------------------ builders
    @staticmethod
    def adjacency_sparse(edges: np.ndarray, n_nodes: int) -> sp.csr_matrix:
        """Symmetric 0/1 adjacency (CSR) of an edge list."""
        e = np.asarray(edges)
        data = np.ones(2 * len(e))
        rows = np.concatenate([e[:, 0], e[:, 1]])
        cols = np.concatenate([e[:, 1], e[:, 0]])
        return sp.csr_matrix((data, (rows, cols)), shape=(n_nodes, n_nodes))

    @classmethod
    def from_edges(cls, edges: np.ndarray, n_nodes: int | None = None, **kw) -> NanowireNetwork:
        """Build from an edge list (any orientation; duplicates and self-loops refused).

        Parameters
        ----------
        edges : array_like, shape (E, 2)
            Node pairs.
        n_nodes : int, optional
            Number of nodes; default ``max(edges) + 1``.
        """
        e = np.asarray(edges)
        if e.ndim != 2 or e.shape[1] != 2:
            raise NwnbookError(f"edges must have shape (E, 2), got {e.shape}")
        if np.any(e[:, 0] == e[:, 1]):
            raise NwnbookError("edges must not contain self-loops (i == j)")
        e = np.sort(e.astype(np.int64), axis=1)
        if np.unique(e, axis=0).shape[0] != e.shape[0]:
            raise NwnbookError("edges must not repeat a node pair")
        e = e[np.lexsort((e[:, 1], e[:, 0]))]
        n = int(e.max()) + 1 if n_nodes is None else n_nodes
        return cls(n_nodes=n, edges=e, **kw)

    @classmethod
    def from_adjacency(cls, adjacency: np.ndarray, **kw) -> NanowireNetwork:
        """Build from a symmetric adjacency matrix (nonzero entry = junction).

        Parameters
        ----------
        adjacency : array_like, shape (N, N)
            Symmetric; the diagonal must be zero.

        Examples
        --------
        >>> import numpy as np
        >>> a = np.array([[0, 1, 1], [1, 0, 0], [1, 0, 0]])
        >>> NanowireNetwork.from_adjacency(a).edges.tolist()
        [[0, 1], [0, 2]]
        """
        a = np.asarray(adjacency)
        if a.ndim != 2 or a.shape[0] != a.shape[1]:
            raise NwnbookError(f"adjacency must be a square matrix, got shape {a.shape}")
        if not np.all(np.isfinite(a)):
            raise NwnbookError("adjacency must be finite")
        if not np.array_equal(a != 0, (a != 0).T):
            raise NwnbookError("adjacency must be symmetric")
        if np.any(np.diag(a) != 0):
            raise NwnbookError("adjacency must have a zero diagonal (no self-loops)")
        i, j = np.nonzero(np.triu(a != 0, k=1))
        kw.setdefault("source", "adjacency")
        return cls(n_nodes=a.shape[0], edges=np.column_stack([i, j]), **kw)

    # ------------------------------------------------------------------ views
    @property
    def n_edges(self) -> int:
        """Number of junctions E."""
        return int(self.edges.shape[0])

    @property
    def degrees(self) -> np.ndarray:
        """Node degrees, shape (N,)."""
        return np.bincount(self.edges.ravel(), minlength=self.n_nodes)

    @property
    def node_xy(self) -> np.ndarray | None:
        """Positions of the nodes for drawing (wire centres, um), or None."""
        return self.wire_centres

    def adjacency(self) -> np.ndarray:
        """Dense symmetric 0/1 adjacency, shape (N, N)."""
        return self.adjacency_sparse(self.edges, self.n_nodes).toarray()

    def summary(self) -> dict:
        """Counts and degree statistics (population s.d.) as a JSON-ready dict."""
        d = self.degrees
        return {
            "nodes": self.n_nodes,
            "edges": self.n_edges,
            "degree_mean": float(d.mean()),
            "degree_sd": float(d.std()),
            "degree_min": int(d.min()),
            "degree_max": int(d.max()),
            "seed": self.seed,
            "source": self.source,
            "box_um": self.box_um,
        }

    def to_networkx(self):
        """A :class:`networkx.Graph` with node ``pos`` (um) and edge ``index``/``xy`` attributes."""
        import networkx as nx

        graph = nx.Graph()
        for i in range(self.n_nodes):
            attrs = {}
            if self.wire_centres is not None:
                attrs["pos"] = tuple(float(c) for c in self.wire_centres[i])
            graph.add_node(i, **attrs)
        for k, (i, j) in enumerate(self.edges):
            attrs = {"index": k}
            if self.junction_xy is not None:
                attrs["xy"] = tuple(float(c) for c in self.junction_xy[k])
            graph.add_edge(int(i), int(j), **attrs)
        return graph

    # ------------------------------------------------------------------ files
    def save(self, path: str | Path) -> Path:
        """Write the network to a ``.npz`` file (edges, geometry when present, metadata JSON)."""
        path = Path(path)
        arrays: dict[str, np.ndarray] = {"edges": self.edges, "n_nodes": np.array(self.n_nodes)}
        for name in ("wire_centres", "wire_ends", "junction_xy"):
            value = getattr(self, name)
            if value is not None:
                arrays[name] = value
        info = {"box_um": self.box_um, "seed": self.seed, "source": self.source, "meta": self.meta}
        arrays["info_json"] = np.array(json.dumps(info))
        path = npz_path(path)
        np.savez_compressed(path, **arrays)
        return path

    @classmethod
    def load(cls, path: str | Path) -> NanowireNetwork:
        """Read a network written by :meth:`save` (damage is reported naming the file)."""
        with open_npz(path, "a network file") as f:
            if "edges" not in f or "n_nodes" not in f:
                raise NwnbookError(f"{path} is not an nwnbook network file (needs edges, n_nodes)")
            info = json.loads(str(f["info_json"])) if "info_json" in f else {}
            geometry = {k: f[k] for k in ("wire_centres", "wire_ends", "junction_xy") if k in f}
            return cls(
                n_nodes=int(f["n_nodes"]),
                edges=f["edges"],
                box_um=info.get("box_um"),
                seed=info.get("seed"),
                source=info.get("source", "file"),
                meta=info.get("meta", {}),
                **geometry,
            )


# ---------------------------------------------------------------------- wire drop
def _draw_wires(n: int, drop: WireDrop, rng: np.random.Generator) -> tuple[np.ndarray, ...]:
    """Centres (n, 2), angles (n,) and lengths (n,) of ``n`` wires, in draw order."""
    shape = (drop.length_mean / drop.length_sd) ** 2
    lengths = rng.gamma(shape, drop.length_mean / shape, size=n)
    angles = rng.uniform(0.0, math.pi, size=n)
    centres = np.empty((n, 2))
    gennorm = stats.gennorm(drop.centre_beta, loc=drop.box_um / 2, scale=drop.scale_um)
    for axis in range(2):
        values = gennorm.rvs(size=n, random_state=rng)
        outside = (values < 0) | (values > drop.box_um)
        while outside.any():
            values[outside] = gennorm.rvs(size=int(outside.sum()), random_state=rng)
            outside = (values < 0) | (values > drop.box_um)
        centres[:, axis] = values
    return centres, angles, lengths


def _intersections(ends: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """All crossings of the segments ``ends`` (n, 2, 2): pairs (E, 2) with i < j, sorted,
    and points (E, 2).

    Segment i is ``p_i + s r_i`` with s in [0, 1]; pairs i < j cross when the solution of
    ``p_i + s r_i = p_j + t r_j`` has s, t in [0, 1]. Parallel pairs never cross.

    Only pairs whose bounding boxes overlap can cross, and those are found on a square
    grid of cells as large as the mean segment length: each segment is listed in every
    cell its box touches, and a pair is examined in the one cell that holds the lower
    left corner of the overlap of the two boxes (both boxes touch it), so each pair is
    examined once and the work grows with the number of segments times the local
    density, not with its square (a compiled loop, :func:`_cell_crossings`). The same
    arithmetic as a direct test of every pair, so the result is the same to the bit.
    """
    n = len(ends)
    p = ends[:, 0, :]
    r = ends[:, 1, :] - ends[:, 0, :]
    lo, hi = ends.min(axis=1), ends.max(axis=1)
    empty = np.zeros((0, 2), dtype=np.int64), np.zeros((0, 2))
    if n < 2:
        return empty
    if not np.all(np.isfinite(ends)):
        raise NwnbookError("wire ends must be finite numbers")
    origin = lo.min(axis=0)
    extent = float(np.max(hi.max(axis=0) - origin))
    # At least 2**-20 of the extent, so that cell numbers stay far from overflow.
    cell = max(float(np.mean(np.hypot(r[:, 0], r[:, 1]))), extent * 2.0**-20, 1e-300)
    first = np.floor((lo - origin) / cell).astype(np.int64)
    last = np.floor((hi - origin) / cell).astype(np.int64)
    width = int(last[:, 0].max()) + 1
    span = last - first + 1
    per_wire = span[:, 0] * span[:, 1]
    # Every (wire, cell) membership, wires in order within each cell.
    wire = np.repeat(np.arange(n), per_wire)
    k = np.arange(wire.size) - np.repeat(np.cumsum(per_wire) - per_wire, per_wire)
    cx = first[wire, 0] + k % span[wire, 0]
    cy = first[wire, 1] + k // span[wire, 0]
    cell_id = cy * width + cx
    order = np.argsort(cell_id * n + wire)
    wire, cell_id = wire[order], cell_id[order]
    starts = np.flatnonzero(np.r_[True, cell_id[1:] != cell_id[:-1]])
    sizes = np.diff(np.r_[starts, wire.size])
    capacity = 64 * n
    while True:
        pairs = np.empty((capacity, 2), dtype=np.int64)
        points = np.empty((capacity, 2))
        found = _cell_crossings(
            wire, starts, sizes, cell_id, lo, hi, p, r, origin, cell, width, pairs, points
        )
        if found <= capacity:
            break
        capacity = found
    order = np.argsort(pairs[:found, 0] * n + pairs[:found, 1])
    return pairs[:found][order], points[:found][order]


@numba.njit(cache=True)
def _cell_crossings(wire, starts, sizes, cell_id, lo, hi, p, r, origin, cell, width, pairs, points):
    """The crossings of the wires listed in each cell (see :func:`_intersections`), written
    into ``pairs`` and ``points`` while they fit; returns how many there are."""
    found = 0
    capacity = pairs.shape[0]
    for g in range(starts.size):
        s0 = starts[g]
        here = cell_id[s0]
        for a in range(s0, s0 + sizes[g]):
            i = wire[a]
            for b in range(a + 1, s0 + sizes[g]):
                j = wire[b]
                if lo[i, 0] > hi[j, 0] or lo[j, 0] > hi[i, 0]:
                    continue
                if lo[i, 1] > hi[j, 1] or lo[j, 1] > hi[i, 1]:
                    continue
                cx = np.floor((max(lo[i, 0], lo[j, 0]) - origin[0]) / cell)
                cy = np.floor((max(lo[i, 1], lo[j, 1]) - origin[1]) / cell)
                if int(cy) * width + int(cx) != here:
                    continue  # the pair is examined in the cell of its overlap's corner
                rxs = r[i, 0] * r[j, 1] - r[i, 1] * r[j, 0]
                if rxs == 0:
                    continue
                q0 = p[j, 0] - p[i, 0]
                q1 = p[j, 1] - p[i, 1]
                s = (q0 * r[j, 1] - q1 * r[j, 0]) / rxs
                t = (q0 * r[i, 1] - q1 * r[i, 0]) / rxs
                if not (0 <= s <= 1 and 0 <= t <= 1):
                    continue
                if found < capacity:
                    pairs[found, 0] = i
                    pairs[found, 1] = j
                    points[found, 0] = p[i, 0] + s * r[i, 0]
                    points[found, 1] = p[i, 1] + s * r[i, 1]
                found += 1
    return found


def _wire_ends(centres: np.ndarray, angles: np.ndarray, lengths: np.ndarray) -> np.ndarray:
    half = 0.5 * lengths[:, None] * np.column_stack([np.cos(angles), np.sin(angles)])
    return np.stack([centres - half, centres + half], axis=1)


def _network_from_wires(
    centres: np.ndarray,
    ends: np.ndarray,
    keep: np.ndarray,
    crossings: tuple[np.ndarray, np.ndarray],
    drop: WireDrop,
    seed: int | None,
    meta: dict,
) -> NanowireNetwork:
    """Largest component of the wires ``keep`` (increasing indices) as a network (nodes
    renumbered in draw order); ``crossings`` are the pairs and points of
    :func:`_intersections` among those wires, numbered as in ``keep``."""
    pairs, points = crossings
    n = len(keep)
    adj = NanowireNetwork.adjacency_sparse(pairs, n) if len(pairs) else sp.csr_matrix((n, n))
    _, labels = csgraph.connected_components(adj, directed=False)
    biggest = np.argmax(np.bincount(labels))
    members = np.flatnonzero(labels == biggest)
    if len(members) < 2:
        raise NwnbookError("the wire drop produced no junctions; use more wires or a smaller box")
    new_index = -np.ones(n, dtype=np.int64)
    new_index[members] = np.arange(len(members))
    inside = (new_index[pairs[:, 0]] >= 0) & (new_index[pairs[:, 1]] >= 0)
    edges = new_index[pairs[inside]]
    order = np.lexsort((edges[:, 1], edges[:, 0]))
    wires = keep[members]
    return NanowireNetwork(
        n_nodes=len(members),
        edges=edges[order],
        wire_centres=centres[wires],
        wire_ends=ends[wires],
        junction_xy=points[inside][order],
        box_um=drop.box_um,
        seed=seed,
        source="wire-drop",
        meta={**meta, "drop": {**drop.__dict__, "centre_scale_um": drop.scale_um}},
    )


def drop_wires(n_wires: int, seed: int, drop: WireDrop | None = None) -> NanowireNetwork:
    """Drop ``n_wires`` wires and return the largest connected component.

    Parameters
    ----------
    n_wires : int
        Number of wires dropped (>= 2); the network has at most this many nodes.
    seed : int
        Seed of :func:`numpy.random.default_rng`.
    drop : WireDrop, optional
        Geometry; default :meth:`WireDrop.for_nodes` of ``n_wires``.

    Examples
    --------
    >>> net = drop_wires(100, seed=0)
    >>> net.n_nodes <= 100, net.source
    (True, 'wire-drop')
    """
    check_int("n_wires", n_wires, low=2)
    check_int("seed", seed, low=0)
    check_memory(f"dropping {n_wires:,} wires", BYTES_PER_WIRE * n_wires)
    drop = drop or WireDrop.for_nodes(n_wires)
    rng = np.random.default_rng(seed)
    centres, angles, lengths = _draw_wires(n_wires, drop, rng)
    ends = _wire_ends(centres, angles, lengths)
    return _network_from_wires(
        centres,
        ends,
        np.arange(n_wires),
        _intersections(ends),
        drop,
        seed,
        {"wires_dropped": n_wires},
    )


def _grow_connected(
    n_nodes: int, drop: WireDrop, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray, np.ndarray, tuple[np.ndarray, np.ndarray]]:
    """Wires of a pool added in draw order until the largest component has ``n_nodes``.

    A wire that would push the largest component past ``n_nodes`` is skipped. Returns
    the pool's centres, ends, the indices of the kept wires and the crossings among
    them (:func:`_intersections`, renumbered as the kept wires).
    """
    pool = 2 * n_nodes + 50
    centres, angles, lengths = _draw_wires(pool, drop, rng)
    ends = _wire_ends(centres, angles, lengths)
    pairs, points = _intersections(ends)
    # Wire b meets the earlier wires a of its pairs (a < b) when it is added.
    by_later = np.argsort(pairs[:, 1], kind="stable")
    earlier = pairs[by_later, 0]
    indptr = np.r_[0, np.cumsum(np.bincount(pairs[:, 1], minlength=pool))]
    kept = _grow(indptr, earlier, pool, n_nodes)
    if kept.size == 0:
        raise NwnbookError(
            f"could not assemble {n_nodes} connected wires from a pool of {pool}; "
            "the drop is too sparse (raise the density or length_mean)"
        )
    index = -np.ones(pool, dtype=np.int64)
    index[kept] = np.arange(kept.size)
    inside = (index[pairs[:, 0]] >= 0) & (index[pairs[:, 1]] >= 0)
    return centres, ends, kept, (index[pairs[inside]], points[inside])


@numba.njit(cache=True)
def _grow(indptr, earlier, pool, n_nodes):
    """Union-find over the pool in draw order (see :func:`_grow_connected`): the kept
    wires, or an empty array when the largest component never reaches ``n_nodes``."""
    parent = np.arange(pool)
    size = np.ones(pool, dtype=np.int64)
    kept = np.zeros(pool, dtype=np.bool_)
    roots = np.empty(pool, dtype=np.int64)
    for w in range(pool):
        n_roots = 0
        total = 1
        for k in range(indptr[w], indptr[w + 1]):
            a = earlier[k]
            if not kept[a]:
                continue
            x = a
            while parent[x] != x:
                parent[x] = parent[parent[x]]
                x = parent[x]
            seen = False
            for m in range(n_roots):
                if roots[m] == x:
                    seen = True
                    break
            if not seen:
                roots[n_roots] = x
                n_roots += 1
                total += size[x]
        if total > n_nodes:
            continue
        for m in range(n_roots):
            parent[roots[m]] = w
            size[w] += size[roots[m]]
        kept[w] = True
        if size[w] == n_nodes:
            return np.flatnonzero(kept)
    return np.empty(0, dtype=np.int64)


def paper_network(
    seed: int = 0,
    n_nodes: int = PAPER_NODES,
    drop: WireDrop | None = None,
    edge_target: int | None = None,
    edge_tolerance: float = 0.03,
    max_attempts: int = 200,
) -> NanowireNetwork:
    """A network of the paper's family with exactly ``n_nodes`` nodes.

    Wires are drawn from one seeded pool and added one at a time; a wire that would
    push the largest component past ``n_nodes`` is skipped, so the result has exactly
    ``n_nodes`` nodes. At 500 nodes the unconditioned drop gives 10,100 +- 450 edges
    (40 seeds), so by default the preset conditions on the paper's edge count: a drop
    whose edge count is outside ``edge_target * (1 +- edge_tolerance)`` is redrawn
    from the next sub-seed ``default_rng([seed, attempt])``. The attempt used is
    recorded in ``meta``.

    Parameters
    ----------
    seed : int
        Seed (>= 0) of the wire pools.
    n_nodes : int
        Nodes of the result (>= 10).
    drop : WireDrop, optional
        Geometry; default the paper's drop at the same wire density
        (:meth:`WireDrop.for_nodes`).
    edge_target : int, optional
        Edge count to condition on; default 9,905 for 500 nodes, ``None``
        (unconditioned) for other sizes unless given.
    edge_tolerance : float
        Relative tolerance on ``edge_target`` (default 0.03).
    max_attempts : int
        Sub-seeds tried before giving up.

    Examples
    --------
    >>> net = paper_network(seed=0)
    >>> net.n_nodes, abs(net.n_edges / PAPER_EDGES - 1) <= 0.03
    (500, True)
    >>> paper_network(seed=1, n_nodes=60).n_nodes
    60
    """
    check_int("n_nodes", n_nodes, low=10)
    check_int("seed", seed, low=0)
    check_memory(f"a network of {n_nodes:,} nodes", 2 * BYTES_PER_WIRE * n_nodes)
    check_int("max_attempts", max_attempts, low=1)
    if not (0 < edge_tolerance < 1):
        raise NwnbookError(f"edge_tolerance must lie in (0, 1), got {edge_tolerance!r}")
    drop = drop or WireDrop.for_nodes(n_nodes)
    if edge_target is None and n_nodes == PAPER_NODES:
        edge_target = PAPER_EDGES
    for attempt in range(max_attempts):
        rng = np.random.default_rng([seed, attempt])
        centres, ends, kept, crossings = _grow_connected(n_nodes, drop, rng)
        meta = {
            "wires_dropped": len(kept),
            "preset": "paper",
            "attempt": attempt,
            "edge_target": edge_target,
            "edge_tolerance": edge_tolerance,
        }
        net = _network_from_wires(centres, ends, kept, crossings, drop, seed, meta)
        if edge_target is None or abs(net.n_edges / edge_target - 1) <= edge_tolerance:
            return net
    raise NwnbookError(
        f"no drop within {edge_tolerance:.0%} of {edge_target} edges in {max_attempts} "
        "attempts; check edge_target against the drop's density"
    )


def read_network(path: str | Path) -> NanowireNetwork:
    """A network from a file: ``.npy`` (a symmetric adjacency matrix) or ``.npz``
    (written by :meth:`NanowireNetwork.save`)."""
    path = Path(path)
    if not path.exists():
        raise NwnbookError(f"network file {path}: no such file")
    if path.suffix == ".npy":
        return NanowireNetwork.from_adjacency(np.load(path), source=f"adjacency:{path.name}")
    return NanowireNetwork.load(path)
