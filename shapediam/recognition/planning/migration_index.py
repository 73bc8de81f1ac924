"""Every hypothesis' migration over the library's atoms, computed once (SUBOPTIMAL's look-ahead).

SUBOPTIMAL (Rao & Goldberg, 3.5.1) repeatedly asks, for a set S of
hypotheses (vertices ``v`` with orientation ``phi_v``), where every grasp
``x`` sends each of them: ``Gamma_v(phi_v + x)`` (step 4.1). Between two
consecutive step starts of ``Gamma_v^(phi_v)`` the answer is constant, so
over the sorted distinct starts ``U`` of *all* vertices (``(m,)``) one
``(n, m)`` table ``G[v, r]`` (the target of v for ``x`` in
``[U[r], U[r + 1])``, the last interval wrapping past pi) answers every set's
question. The atoms of S (Lemma 8's intervals) are the starts of S's
vertices, a subset ``U[ranks]``, and S's grasp-outcome table is
``G[S][:, ranks]``.

This is exactly :meth:`PartLibrary.migrate_table`: it finds, for each
``x``, the rank ``r`` of the largest start at or below ``x`` and counts the
starts of each vertex up to that rank, so ``G`` is ``migrate_table`` at
``x = U[r]`` and any ``x`` of rank ``r`` has column ``r`` (``x`` below every
start counts none, as the last column does: the wrapping step).

Sets are bit masks (Python ints, bit v for vertex v), which hash fast and
whose union over a column is the set it leads to.
"""

from __future__ import annotations

import math

import numpy as np

from shapediam.recognition.graph import PartLibrary

__all__ = ["MigrationIndex", "mask_of"]

PI = math.pi

# Entries of the (n, m) table beyond which the planner keeps computing each
# set's table on its own (a 1000-gon has about n * n distinct starts): a
# choice of memory against time, not a tolerance.
MAX_ENTRIES = 4_000_000


def mask_of(ids) -> int:
    """The bit mask of a collection of vertex ids."""
    m = 0
    for v in ids:
        m |= 1 << int(v)
    return m


class MigrationIndex:
    """``G[v, r]`` for every vertex v and global atom r of a library (see the module docstring).

    Parameters
    ----------
    lib : PartLibrary
        A library whose parts have step transfer functions (no partial
        plateaus: their vertices have no migration).

    Attributes
    ----------
    U : ndarray, (m,)
        Sorted distinct normalised step starts of all vertices.
    G : ndarray of int, (n, m)
        Targets: ``G[v, r] = migrate(v, x)`` for ``x`` of rank ``r`` in ``U``.
    starts : ndarray of bool, (n, m)
        ``starts[v, r]``: ``U[r]`` is a step start of ``Gamma_v^(phi_v)``.
    """

    def __init__(self, lib: PartLibrary):
        n = lib.n
        own = [lib.breakpoints(v) for v in range(n)]
        self.U = np.unique(np.concatenate(own))
        m = len(self.U)
        self.G = lib.migrate_table(np.arange(n), self.U)
        self.D = lib.diameters[self.G]  # (n, m) the targets' diameters
        self.starts = np.zeros((n, m), bool)
        for v, s in enumerate(own):
            self.starts[v, np.searchsorted(self.U, s)] = True
        self.n = n
        self._nbytes = 8 * ((n + 63) // 64)
        self._bits = 1 << np.arange(8, dtype=np.uint8)
        # Bit v of a set's mask, as bytes: a column's set is the OR of its rows.
        onehot = np.zeros((n, self._nbytes), np.uint8)
        onehot[np.arange(n), np.arange(n) // 8] = self._bits[np.arange(n) % 8]
        self.onehot = onehot

    @staticmethod
    def fits(lib: PartLibrary, memory_limit: float) -> bool:
        """Whether the tables of ``lib`` are small enough to keep (``MAX_ENTRIES``, the memory limit)."""
        m = sum(len(lib.breakpoints(v)) for v in range(lib.n))  # at least the distinct starts
        entries = lib.n * m
        return entries <= MAX_ENTRIES and 8 * 2 * entries <= memory_limit

    @property
    def exact(self) -> bool:
        """Every start in ``[0, pi)``: columns are then ``migrate_table`` exactly (else do not use the index)."""
        return len(self.U) > 0 and self.U[0] >= 0.0 and self.U[-1] < PI

    @staticmethod
    def ids_of(mask: int) -> list[int]:
        """Sorted vertex ids of a mask."""
        out = []
        while mask:
            low = mask & -mask
            out.append(low.bit_length() - 1)
            mask ^= low
        return out

    def ranks(self, ids) -> np.ndarray:
        """Ranks in ``U`` of the atoms of a set: ``U[ranks]`` is ``lib.atoms(ids)``."""
        return np.flatnonzero(self.starts[ids].any(axis=0))

    def table(self, ids, xs) -> np.ndarray:
        """``lib.migrate_table(ids, xs)`` for ``xs`` in ``[0, pi)``, ``(len(ids), len(xs))``."""
        col = np.searchsorted(self.U, xs, side="right") - 1
        return self.G[ids][:, col]  # col -1: below every start, the last (wrapping) column

    def column_masks(self, sub: np.ndarray) -> list[int]:
        """The set each column of a target table ``sub`` (``(r, c)``) leads to, as masks."""
        rows = np.bitwise_or.reduce(self.onehot[sub], axis=0)  # (c, nbytes)
        raw = rows.tobytes()
        w = self._nbytes
        return [int.from_bytes(raw[i:i + w], "little") for i in range(0, len(raw), w)]
