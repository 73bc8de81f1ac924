"""The graph of stable diameters and its resolving sets (Rao & Goldberg, 3.4).

Vertices are the stable orientations in ``[0, pi)`` of every part; two
vertices are joined when their stable diameters differ by at most a
*threshold*. The paper's ``G_eps`` uses ``threshold = eps``; with the package's
reading model (a reading is the diameter plus noise in ``[-eps, eps]``, and
the nearest branch is taken) two diameters up to ``2 eps`` apart can give the
same reading, so the package's planners build the graph with
``threshold = 2 eps`` (``factor=2``). Both are available.

Each vertex ``v`` carries its part, orientation ``phi_v`` and diameter. A grasp
at relative angle ``x`` *migrates* it to ``Gamma_v(phi_v + x)``, which is again
a vertex, so everything here works on integer vertex ids. For each vertex the
normalised transfer function ``Gamma_v^(phi_v)`` is stored as sorted break
points over ``x`` in ``[0, pi)`` with the target vertex of each step.

The resolving set ``R(e)`` of an edge is the set of ``x`` where the two
normalised sensor functions differ by more than the threshold, an exact
:class:`~shapediam.recognition.angle_sets.IntervalSet` of half-open intervals
(steps are left-closed).

Two concepts built on the graph have modules of their own, and their names
are re-exported here (the same objects): sets of grasp angles
(:mod:`shapediam.recognition.angle_sets`: ``IntervalSet`` and the atoms of a
set of break points) and the good partitions of Lemma 8 and Fig. 11
(:mod:`shapediam.recognition.good_partitions`: ``GoodPartitionTable``,
``group_by_threshold``).

References
----------
.. [1] A. S. Rao and K. Y. Goldberg, "Shape from Diameter: Recognizing
   Polygonal Parts with a Parallel-Jaw Gripper", 1993.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import networkx as nx
import numpy as np

from shapediam.errors import InvalidInputError
from shapediam.io import Part
from shapediam.geometry.polygon import Polygon
from shapediam.recognition.angle_sets import IntervalSet, atom_interval, atom_mids, split_wrap
from shapediam.recognition.good_partitions import GoodPartitionTable, group_by_threshold
from shapediam.recognition.graph_plateaus import NoSteps, stable_vertices
from shapediam.recognition.squeeze import TransferFunction, transfer_function
from shapediam.tolerance import ANGLE_TOL, length_tol

__all__ = [
    "IntervalSet",
    "Vertex",
    "PartLibrary",
    "StableDiameterGraph",
    "GoodPartitionTable",
    "stable_diameter_graph",
    "group_by_threshold",
    "as_library",
]

PI = math.pi

MERGE_CHUNK = 1 << 20
"""Break points merged at once by :meth:`PartLibrary.resolving_sets_of`."""
MERGE_BYTES_PER_POINT = 160
"""Working bytes per merged break point: about twenty 8-byte arrays of the batched merge."""
RESULT_BYTES_PER_PAIR = 200
"""Bytes an empty or one-interval :class:`IntervalSet` result takes, with its list slot and cache entry."""

# The names these helpers had when they lived here: the planners and tests import them from this module.
_atom_mids, _atom_interval, _split_wrap = atom_mids, atom_interval, split_wrap


# ---------------------------------------------------------------------------
# Parts and vertices
# ---------------------------------------------------------------------------
@dataclass(frozen=True)
class Vertex:
    """A stable orientation of one part: a vertex of the graph of [1]_, 3.4.

    ``id`` indexes :attr:`StableDiameterGraph.vertices`; ``step`` is the index
    of the step of the part's transfer function whose fixed point is ``phi``.
    ``span`` is None but for a plateau of a part with a partial plateau: the
    orientations ``(start, end)`` it covers, ``phi`` its start
    (:mod:`shapediam.recognition.graph_plateaus`).
    """

    id: int
    part: str
    part_index: int
    step: int
    phi: float
    diameter: float
    span: tuple[float, float] | None = None


def as_library(parts) -> tuple[tuple[str, ...], tuple[Polygon, ...]]:
    """Names and polygons from Parts, ``(name, Polygon)`` or ``(name, vertices)`` pairs."""
    from shapediam.checks import sequence

    names, polys = [], []
    for p in sequence("parts", parts):
        if isinstance(p, Part):
            name, poly = p.name, p.polygon
        else:
            try:
                name, poly = p
            except (TypeError, ValueError):
                raise InvalidInputError("parts must be Parts or (name, polygon) pairs") from None
        if not isinstance(name, str) or not name:
            raise InvalidInputError(f"part names must be non-empty strings, got {name!r}")
        names.append(name)
        if not isinstance(poly, Polygon):
            from shapediam.geometry import GeneralizedPolygon  # arcs (issue 12): shapediam.recognition.arc_squeeze

            poly = poly if isinstance(poly, GeneralizedPolygon) else Polygon(poly)
        polys.append(poly)
    if not names:
        raise InvalidInputError("need at least one part")
    if len(set(names)) != len(names):
        raise InvalidInputError("part names must be unique")
    return tuple(names), tuple(polys)


class PartLibrary:
    """Parts with their transfer functions and the vertex migration tables.

    Parameters
    ----------
    parts : list of Part or (name, polygon) pairs

    Attributes
    ----------
    names : tuple of str
    polygons : tuple of Polygon
    transfer : tuple of TransferFunction
    vertices : tuple of Vertex
        All stable orientations, part by part, in step order.
    scale : float
        Largest part size: the length scale of the tolerance policy.
    """

    def __init__(self, parts):
        self.names, self.polygons = as_library(parts)
        self.transfer: tuple[TransferFunction, ...] = tuple(transfer_function(P) for P in self.polygons)
        verts, offsets = [], []
        for pi_, (name, tf) in enumerate(zip(self.names, self.transfer)):
            offsets.append(len(verts))
            for j, (z, dz, span) in enumerate(stable_vertices(tf)):  # plateaus: graph_plateaus (issue 12)
                verts.append(Vertex(len(verts), name, pi_, j, float(z), float(dz), span))
        self.vertices = tuple(verts)
        self.offsets = tuple(offsets)
        self.scale = float(max(P.size for P in self.polygons))
        self._diam = np.array([v.diameter for v in verts])
        self._diam.setflags(write=False)
        self._part_of = np.array([v.part_index for v in verts])
        self._part_of.setflags(write=False)
        self._norm = [NoSteps(v.part) if getattr(self.transfer[v.part_index], "kind", "") == "plateaus"
                      else self._normalised(v) for v in verts]

    @property
    def n(self) -> int:
        return len(self.vertices)

    @property
    def diameters(self) -> np.ndarray:
        """``(n,)`` stable diameters."""
        return self._diam

    @property
    def part_of(self) -> np.ndarray:
        """``(n,)`` part index of each vertex."""
        return self._part_of

    def _normalised(self, v: Vertex):
        # Gamma_v^(phi_v)(x) = Gamma(phi_v + x): the step boundaries seen from
        # phi_v, sorted, and the vertex each step ends at. Step i of Gamma
        # covers [b_i, b_{i+1}); in x it covers [b_i - phi_v, ...) mod pi.
        s, order = self.transfer[v.part_index].normalized_starts(v.phi)
        t = self.offsets[v.part_index] + order
        s.setflags(write=False)
        t.setflags(write=False)
        return s, t

    def breakpoints(self, v: int) -> np.ndarray:
        """Sorted step starts of ``Gamma_v^(phi_v)`` over ``x`` in ``[0, pi)``."""
        return self._norm[v][0]

    def migrate(self, v: int, x):
        """Vertex id ``Gamma_v(phi_v + x)`` reaches (vectorised over ``x``).

        Implements the vertex migration of step 4.1 of SUBOPTIMAL in [1]_.
        Computed from the part's transfer function directly, the same way the
        verifier and executor do.
        """
        vert = self.vertices[v]
        tf = self.transfer[vert.part_index]
        return self.offsets[vert.part_index] + tf.step_index(vert.phi + np.asarray(x, float))

    def migrate_table(self, vs, xs) -> np.ndarray:
        """``(len(vs), len(xs))`` targets of many vertices under many grasps.

        Row ``r`` is :meth:`migrate` of ``vs[r]`` at every ``x``: the step of
        ``Gamma_v^(phi_v)`` holding ``x mod pi`` (the last step before the
        first start). All rows are found by one search over integer keys
        ``(vertex, rank of the start among all starts)``, which compares
        exactly what a search per vertex compares (no float is altered).
        """
        xs = np.remainder(np.asarray(xs, float).ravel(), PI)
        vs = np.asarray(vs, int).ravel()
        if len(vs) == 0 or len(xs) == 0:
            return np.empty((len(vs), len(xs)), int)
        lens, ptr, _, T = self._flat_steps()
        U, keys, M = self._rank_keys()
        # Starts of v at or below x are those of rank below the number of
        # distinct starts at or below x.
        below = np.searchsorted(U, xs, side="right") - 1
        q = (vs * M)[:, None] + below[None, :]
        count = np.searchsorted(keys, q, side="right") - ptr[vs][:, None]
        idx = np.where(count > 0, ptr[vs][:, None] + count - 1, (ptr[vs + 1] - 1)[:, None])
        return T[idx]  # count == 0: the wrapping (last) step

    def _rank_keys(self):
        # Every normalised start as the integer vertex * M + (its rank among
        # the distinct starts): sorted, since each vertex's starts are.
        if not hasattr(self, "_keys"):
            lens, ptr, S, _ = self._flat_steps()
            U = np.unique(S)
            M = len(U) + 1
            owner = np.repeat(np.arange(self.n), lens)
            self._keys = (U, owner * M + np.searchsorted(U, S), M)
        return self._keys

    def atoms(self, vs) -> np.ndarray:
        """Sorted distinct break points of all ``Gamma_v^(phi_v)``, ``v`` in vs.

        Between consecutive break points (cyclically) every vertex of ``vs``
        migrates to the same target: these intervals are the atoms from which
        Lemma 8's set A of [1]_ is formed.
        """
        if len(vs) == 0:
            return np.zeros(0)
        x = np.sort(np.concatenate([self._norm[v][0] for v in vs]))
        keep = np.ones(len(x), bool)
        keep[1:] = x[1:] != x[:-1]  # np.unique's own test, without its overhead
        return x[keep]

    def resolving_set(self, u: int, v: int, threshold: float) -> IntervalSet:
        """``R((u, v)) = {x : |sigma_u(phi_u + x) - sigma_v(phi_v + x)| > threshold}``.

        Implements Lemma 5 of [1]_: one linear merge of the two normalised
        step functions, O(|Gamma_u| + |Gamma_v|).
        """
        su, tu = self._norm[u]
        sv, tv = self._norm[v]
        d = self._diam
        i = j = 0
        cu, cv = tu[-1], tv[-1]  # x in [0, first start) is in the wrapping step
        x = 0.0
        out = []
        while True:
            nu = su[i] if i < len(su) else PI
            nv = sv[j] if j < len(sv) else PI
            nxt = min(nu, nv)
            # Break points of two parts within ANGLE_TOL are one (tolerance
            # policy): the hair between them is rounding, not a resolving set.
            if nxt - x > ANGLE_TOL and abs(d[cu] - d[cv]) > threshold:
                out.append((x, nxt))
            if nxt >= PI:
                break
            x = nxt
            if nu == nxt:
                cu = tu[i]
                i += 1
            if nv == nxt:
                cv = tv[j]
                j += 1
        return IntervalSet(out)

    def _flat_steps(self):
        # All normalised step starts and targets, vertex by vertex (CSR layout).
        if not hasattr(self, "_flat"):
            lens = np.array([len(s) for s, _ in self._norm], int)
            ptr = np.concatenate([[0], np.cumsum(lens)])
            S = np.concatenate([s for s, _ in self._norm]) if self.n else np.zeros(0)
            T = np.concatenate([t for _, t in self._norm]) if self.n else np.zeros(0, int)
            self._flat = (lens, ptr, S, T)
        return self._flat

    def resolving_sets_of(self, pairs, threshold: float, budget=None, chunk: int | None = None) -> list[IntervalSet]:
        """:meth:`resolving_set` of many vertex pairs at once, same results.

        Lemma 5's merge done for every pair together: the break points of
        both normalised step functions of every pair are sorted in one pass
        (by pair, then angle), the step each function is in is carried
        forward with a running maximum, and the intervals where the two
        diameters differ by more than ``threshold`` are kept. Still
        O(|Gamma_u| + |Gamma_v|) work per pair (plus one sort), without a
        Python loop per break point.

        The pairs are merged in chunks of at most :data:`MERGE_CHUNK` break
        points (each pair's result is its own, so chunking changes none), so
        the working memory stays bounded whatever the number of pairs; a
        ``budget`` is ticked per chunk and asked up front
        (:meth:`~shapediam.budget.Budget.reserve`) for one chunk's working
        arrays plus the results (:data:`MERGE_BYTES_PER_POINT` per break point,
        :data:`RESULT_BYTES_PER_PAIR` per pair, measured).

        Parameters
        ----------
        pairs : (E, 2) int
        threshold : float
        budget : shapediam.budget.Budget, optional
        chunk : int, optional
            Break points per chunk (default :data:`MERGE_CHUNK`).
        """
        pairs = np.asarray(pairs, int).reshape(-1, 2)
        E = len(pairs)
        if E == 0:
            return []
        lens = self._flat_steps()[0]
        chunk = MERGE_CHUNK if chunk is None else max(1, int(chunk))
        size = lens[pairs[:, 0]] + lens[pairs[:, 1]] + 1  # break points of each pair, the virtual one included
        ends = np.cumsum(size)
        if budget is not None:
            budget.reserve(MERGE_BYTES_PER_POINT * min(int(ends[-1]), chunk + int(size.max()))
                           + RESULT_BYTES_PER_PAIR * E,
                           f"resolving sets of {E} vertex pairs ({int(ends[-1])} break points)")
        out: list[IntervalSet] = []
        a = 0
        while a < E:
            # at least one pair per chunk, then as many as fit
            b = max(a + 1, int(np.searchsorted(ends, (ends[a - 1] if a else 0) + chunk, side="right")))
            if budget is not None:
                budget.tick(a, E, "resolving sets (vertex pairs)")
            out.extend(self._resolving_sets_merged(pairs[a:b], threshold))
            a = b
        return out

    def _resolving_sets_merged(self, pairs: np.ndarray, threshold: float) -> list[IntervalSet]:
        # One batched merge of Lemma 5 (see resolving_sets_of).
        E = len(pairs)
        lens, ptr, S, T = self._flat_steps()

        def gather(vs):
            ln = lens[vs]
            which = np.repeat(np.arange(E), ln)
            within = np.arange(int(ln.sum())) - np.repeat(np.cumsum(ln) - ln, ln)
            return which, np.repeat(ptr[vs], ln) + within

        eu, iu = gather(pairs[:, 0])
        ev, iv = gather(pairs[:, 1])
        # One virtual entry at angle 0 per pair opens its first interval
        # (x in [0, first start) lies in each function's wrapping step).
        edge = np.concatenate([np.arange(E), eu, ev])
        ang = np.concatenate([np.zeros(E), S[iu], S[iv]])
        src = np.concatenate([np.zeros(E, int), np.ones(len(eu), int), np.full(len(ev), 2)])
        tgt = np.concatenate([np.zeros(E, int), T[iu], T[iv]])
        order = np.lexsort((src > 0, ang, edge))
        edge, ang, src, tgt = edge[order], ang[order], src[order], tgt[order]
        k = np.arange(len(edge))
        first = np.searchsorted(edge, np.arange(E))

        def current(which, vs):
            last = np.maximum.accumulate(np.where(src == which, k, -1))
            wrap = T[ptr[vs + 1] - 1][edge]  # the last step, before any start is passed
            return np.where(last >= first[edge], tgt[np.maximum(last, 0)], wrap)

        cu = current(1, pairs[:, 0])
        cv = current(2, pairs[:, 1])
        hi = np.append(ang[1:], PI)
        hi[np.append(edge[1:] != edge[:-1], True)] = PI
        # As in resolving_set: hairs of at most ANGLE_TOL are rounding.
        keep = np.flatnonzero((hi - ang > ANGLE_TOL) & (np.abs(self._diam[cu] - self._diam[cv]) > threshold))
        if len(keep) == 0:
            return [IntervalSet._from_disjoint(()) for _ in range(E)]
        ek, lo, hi = edge[keep], ang[keep], hi[keep]
        start = np.ones(len(keep), bool)
        start[1:] = (ek[1:] != ek[:-1]) | (lo[1:] > hi[:-1])  # touching intervals are one
        gs = np.flatnonzero(start)
        ge = np.append(gs[1:], len(keep)) - 1
        ek, lo, hi = ek[gs], lo[gs], hi[ge]
        bounds = np.searchsorted(ek, np.arange(E + 1)).tolist()
        ivs = list(zip(lo.tolist(), hi.tolist()))
        return [IntervalSet._from_disjoint(tuple(ivs[bounds[e]:bounds[e + 1]])) for e in range(E)]

    def max_difference(self, u: int, v: int) -> tuple[float, IntervalSet]:
        """Largest ``|sigma_u^(phi_u) - sigma_v^(phi_v)|`` and where it is reached."""
        bps = self.atoms([u, v])
        mids = atom_mids(bps)
        tab = self.migrate_table([u, v], mids)
        diff = np.abs(self._diam[tab[0]] - self._diam[tab[1]])
        best = float(diff.max())
        where = [atom_interval(bps, k) for k in np.flatnonzero(diff == best)]
        return best, IntervalSet(split_wrap(where))


# ---------------------------------------------------------------------------
# The graph
# ---------------------------------------------------------------------------
class StableDiameterGraph:
    """The graph of stable diameters G of [1]_, Section 3.4 (Theorem 6).

    Parameters
    ----------
    parts : list of Part or (name, polygon) pairs, or a PartLibrary
    eps : float
        Sensor error bound (> 0).
    factor : float
        Vertices are joined when their diameters differ by at most
        ``factor * eps`` (1: the paper's ``G_eps``; 2: the package's reading
        model, where two diameters ``2 eps`` apart can give one reading).

    Attributes
    ----------
    library : PartLibrary
    vertices : tuple of Vertex
    graph : networkx.Graph
        Nodes are vertex ids with attributes ``part``, ``phi``, ``diameter``.
    threshold : float
    """

    def __init__(self, parts, eps: float, factor: float = 1.0):
        from shapediam.checks import positive

        eps = positive("eps", eps)
        factor = positive("factor", factor)
        if not math.isfinite(factor * eps):
            raise InvalidInputError(f"factor * eps = {factor:g} * {eps:g} is larger than the largest float")
        self.library = parts if isinstance(parts, PartLibrary) else PartLibrary(parts)
        self.eps = float(eps)
        self.factor = float(factor)
        self.threshold = self.factor * self.eps
        # Diameters within the length tolerance of the threshold count as
        # within it: a difference of "exactly 2 eps" must not separate two
        # diameters that a reading at the midpoint cannot tell apart.
        self.join_threshold = self.threshold + length_tol(self.library.scale)
        self._R: dict[tuple[int, int], IntervalSet] = {}
        g = nx.Graph()
        for v in self.vertices:
            g.add_node(v.id, part=v.part, phi=v.phi, diameter=v.diameter)
        d = self.library.diameters
        order = np.argsort(d, kind="stable")
        # Sorted sweep: each vertex meets only the ones within the threshold.
        for a in range(len(order)):
            b = a + 1
            while b < len(order) and d[order[b]] - d[order[a]] <= self.join_threshold:
                g.add_edge(int(order[a]), int(order[b]))
                b += 1
        self.graph = g

    @property
    def vertices(self) -> tuple[Vertex, ...]:
        return self.library.vertices

    @property
    def n(self) -> int:
        return len(self.vertices)

    @cached_property
    def components(self) -> tuple[frozenset, ...]:
        """Connected components, ordered by their smallest diameter."""
        comps = [frozenset(c) for c in nx.connected_components(self.graph)]
        d = self.library.diameters
        return tuple(sorted(comps, key=lambda c: (min(d[list(c)]), min(c))))

    @cached_property
    def maximal_cliques(self) -> tuple[frozenset, ...]:
        """All maximal cliques (Bron-Kerbosch per component)."""
        out = [frozenset(c) for c in nx.find_cliques(self.graph)]
        return tuple(sorted(out, key=lambda c: sorted(c)))

    def is_clique(self, vs) -> bool:
        vs = list(vs)
        k = len(vs)
        return self.graph.subgraph(vs).number_of_edges() == k * (k - 1) // 2

    @cached_property
    def all_components_cliques(self) -> bool:
        """True when G splits into disjoint cliques (footnote 11 of [1]_)."""
        return all(self.is_clique(c) for c in self.components)

    def heterogeneity(self, vs) -> int:
        return len({self.vertices[v].part_index for v in vs})

    def resolving_set(self, u: int, v: int) -> IntervalSet:
        """``R((u, v))`` at this graph's threshold (Lemma 5 of [1]_), cached."""
        key = (u, v) if u < v else (v, u)
        r = self._R.get(key)
        if r is None:
            r = self.library.resolving_set(key[0], key[1], self.join_threshold)
            self._R[key] = r
        return r

    def resolving_sets(self, budget=None) -> dict[tuple[int, int], IntervalSet]:
        """R(e) of every edge (the O(n^3) part of Theorem 6's construction).

        Computed for all uncached edges at once by
        :meth:`PartLibrary.resolving_sets_of` (the same merge, batched), which
        ticks ``budget`` and refuses beyond its memory limit.
        """
        keys = sorted((min(u, v), max(u, v)) for u, v in self.graph.edges)
        self._resolve_edges(keys, budget)
        return {e: self._R[e] for e in keys}

    def _resolve_edges(self, keys, budget=None) -> None:
        todo = [e for e in keys if e not in self._R]
        for e, r in zip(todo, self.library.resolving_sets_of(todo, self.join_threshold, budget)):
            self._R[e] = r

    def resolving_set_of(self, edges) -> IntervalSet:
        """``R(Z) = intersection of R(e)`` over a set of edges (3.5 of [1]_)."""
        out = IntervalSet.full()
        for u, v in edges:
            out = out & self.resolving_set(u, v)
            if not out:
                break
        return out

    def sigma_equivalent_pairs(self, budget=None) -> list[tuple[int, int]]:
        """Edges between different parts with ``R(e)`` empty (3.4's test).

        Such parts are sigma-equivalent at ``(phi_u, phi_v)`` up to the
        threshold: no single grasp tells them apart from those orientations.
        ``budget`` as in :meth:`resolving_sets`. Only the edges between
        different parts are resolved (one many-vertex part joins most of its
        own orientations, and those edges cannot be sigma-equivalent pairs).
        """
        part = self.library.part_of
        keys = sorted((min(u, v), max(u, v)) for u, v in self.graph.edges if part[u] != part[v])
        self._resolve_edges(keys, budget)
        return [e for e in keys if not self._R[e]]

    def good_partitions(self, vs=None, margin: float = 0.0) -> "GoodPartitionTable":
        """The partitions generated by the points of Lemma 8's set A (Fig. 11).

        ``margin``: see :class:`GoodPartitionTable` (``BOUNDARY_MARGIN`` keeps
        every row's angle clear of the step boundaries).
        """
        return GoodPartitionTable(self, vs, margin)

    def partition_generated(self, vs, x: float) -> list[list[int]]:
        """Blocks of ``vs`` by the diameters after grasp ``x`` (threshold groups)."""
        vs = list(vs)
        tgt = self.library.migrate_table(vs, [x])[:, 0]
        lab = group_by_threshold(self.library.diameters[tgt], self.join_threshold)
        blocks: dict[int, list[int]] = {}
        for v, l in zip(vs, lab):
            blocks.setdefault(int(l), []).append(v)
        return [blocks[k] for k in sorted(blocks)]

    def to_dict(self) -> dict:
        return {
            "eps": self.eps,
            "threshold": self.threshold,
            "vertices": [{"id": v.id, "part": v.part, "phi": v.phi, "diameter": v.diameter} for v in self.vertices],
            "edges": [[int(u), int(v)] for u, v in sorted((min(e), max(e)) for e in self.graph.edges)],
            "components": [sorted(c) for c in self.components],
            "maximal_cliques": [sorted(c) for c in self.maximal_cliques],
        }


def stable_diameter_graph(parts, eps: float, factor: float = 1.0) -> StableDiameterGraph:
    """Build the graph of stable diameters (Theorem 6 of [1]_).

    Parameters
    ----------
    parts : list of Part or (name, polygon) pairs
    eps : float
        Sensor error bound.
    factor : float, default 1
        Join threshold as a multiple of eps (1 as in the paper; 2 for the
        reading model of docs/formats.md).
    """
    return StableDiameterGraph(parts, eps, factor)


def distinct_values(values, scale: float) -> list[float]:
    """Sorted values with near-duplicates (within the length tolerance) merged."""
    tol = length_tol(scale)
    out: list[float] = []
    for x in sorted(float(v) for v in values):
        if not out or x - out[-1] > tol:
            out.append(x)
    return out
