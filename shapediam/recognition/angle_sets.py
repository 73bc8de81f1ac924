"""Sets of grasp angles: finite unions of half-open intervals of ``[0, pi)`` (Rao & Goldberg, 3.4-3.5).

The resolving set ``R(e)`` of an edge of the graph of stable diameters
(:mod:`shapediam.recognition.graph`, Lemma 5 of [1]_) and ``R(Z)``, the
intersection over a set of edges (3.5), are the grasp angles ``x`` at which
two normalised sensor functions differ by more than the threshold. Since the
transfer functions are step functions with left-closed steps, such a set is
exactly a finite union of half-open intervals ``[a, b)``: an
:class:`IntervalSet`, closed under union, intersection and complement.

The *atoms* of a set of break points are the cyclic intervals between
consecutive points, ``[bps[k], bps[k+1])`` and the last one wrapping through
pi; inside one atom every normalised transfer function is constant
(:func:`atom_mids`, :func:`atom_interval`, :func:`split_wrap`).

Not to be confused with :mod:`shapediam.recognition.intervals`: that module
tracks where a squeeze *sends* an interval of part orientations (set-valued
squeezing of parts with a partial plateau, Section 4), as atoms of one part
and a closed orientation interval. Here a set holds grasp angles and carries
no part; nothing squeezes it.

References
----------
.. [1] A. S. Rao and K. Y. Goldberg, "Shape from Diameter: Recognizing
   Polygonal Parts with a Parallel-Jaw Gripper", 1993.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["IntervalSet", "atom_mids", "atom_interval", "split_wrap"]

PI = math.pi


class IntervalSet:
    """A finite union of disjoint half-open intervals ``[a, b)`` in ``[0, pi)``.

    Immutable. Intervals are kept sorted and merged (touching intervals are
    joined). Orientations are cyclic: an interval ending at pi and one starting
    at 0 are one *run* (:meth:`runs`), though stored apart.

    Parameters
    ----------
    intervals : iterable of (a, b)
        With ``0 <= a < b <= pi``; empty or reversed pairs are dropped.
    """

    __slots__ = ("_iv",)

    def __init__(self, intervals=()):
        iv = sorted((float(a), float(b)) for a, b in intervals if b > a)
        merged: list[list[float]] = []
        for a, b in iv:
            a, b = max(a, 0.0), min(b, PI)
            if b <= a:
                continue
            if merged and a <= merged[-1][1]:
                merged[-1][1] = max(merged[-1][1], b)
            else:
                merged.append([a, b])
        self._iv = tuple((a, b) for a, b in merged)

    @classmethod
    def _from_disjoint(cls, intervals: tuple) -> "IntervalSet":
        """From sorted, disjoint, non-touching ``(a, b)`` already in ``[0, pi]``."""
        r = object.__new__(cls)
        r._iv = intervals
        return r

    @classmethod
    def full(cls) -> "IntervalSet":
        return cls([(0.0, PI)])

    @property
    def intervals(self) -> tuple[tuple[float, float], ...]:
        return self._iv

    def __iter__(self):
        return iter(self._iv)

    def __len__(self) -> int:
        return len(self._iv)

    def __bool__(self) -> bool:
        return bool(self._iv)

    @property
    def is_empty(self) -> bool:
        return not self._iv

    def __eq__(self, other) -> bool:
        return isinstance(other, IntervalSet) and self._iv == other._iv

    def __hash__(self) -> int:
        return hash(self._iv)

    def __contains__(self, x) -> bool:
        x = float(np.remainder(x, PI))
        return any(a <= x < b for a, b in self._iv)

    def __or__(self, other: "IntervalSet") -> "IntervalSet":
        return IntervalSet(self._iv + other._iv)

    def __and__(self, other: "IntervalSet") -> "IntervalSet":
        out, i, j = [], 0, 0
        A, B = self._iv, other._iv
        while i < len(A) and j < len(B):
            a, b = max(A[i][0], B[j][0]), min(A[i][1], B[j][1])
            if b > a:
                out.append((a, b))
            if A[i][1] < B[j][1]:
                i += 1
            else:
                j += 1
        return IntervalSet(out)

    def complement(self) -> "IntervalSet":
        out, prev = [], 0.0
        for a, b in self._iv:
            if a > prev:
                out.append((prev, a))
            prev = b
        if prev < PI:
            out.append((prev, PI))
        return IntervalSet(out)

    @property
    def measure(self) -> float:
        return float(sum(b - a for a, b in self._iv))

    @property
    def endpoints(self) -> list[float]:
        return [p for ab in self._iv for p in ab]

    def runs(self) -> list[tuple[float, float]]:
        """Maximal cyclic runs ``(a, b)``; a run through 0 has ``b > pi``."""
        iv = list(self._iv)
        if len(iv) >= 2 and iv[0][0] == 0.0 and iv[-1][1] == PI:
            first = iv.pop(0)
            iv[-1] = (iv[-1][0], PI + first[1])
        return iv

    def __repr__(self) -> str:
        inner = ", ".join(f"[{a:.6g}, {b:.6g})" for a, b in self._iv)
        return f"IntervalSet({inner})"

    def to_list(self) -> list[list[float]]:
        return [[a, b] for a, b in self._iv]


def atom_mids(bps: np.ndarray) -> np.ndarray:
    """Midpoints of the cyclic atoms ``[bps[k], bps[k+1])`` (last wraps).

    ``bps`` is ``(k,)``, sorted and distinct in ``[0, pi)``; the result is
    ``(k,)`` in ``[0, pi)``, or ``(1,)`` (pi / 2) when there is no break
    point and the whole circle is one atom.
    """
    if len(bps) == 0:
        return np.array([PI / 2])
    nxt = np.append(bps[1:], bps[0] + PI)
    return np.remainder((bps + nxt) / 2, PI)


def atom_interval(bps: np.ndarray, k: int) -> tuple[float, float]:
    """Atom ``k`` of the ``(m,)`` sorted break points ``bps`` as ``(a, b)``; the last one ends at ``bps[0] + pi``."""
    a = float(bps[k])
    b = float(bps[k + 1]) if k + 1 < len(bps) else float(bps[0]) + PI
    return a, b


def split_wrap(ivs):
    """Intervals ``(a, b)`` with ``b`` up to ``2 pi`` as intervals of ``[0, pi)``: one passing pi is cut in two."""
    out = []
    for a, b in ivs:
        if b > PI:
            out.append((a, PI))
            out.append((0.0, b - PI))
        else:
            out.append((a, b))
    return out
