"""Vertices of the graph of stable diameters for parts with a partial plateau (Rao & Goldberg, 3.4 and 4).

A part whose diameter function is flat on a range short of the circle (a
circular sector: both jaws on arcs about one centre) rests, squeezed there,
at any orientation of the range (:mod:`shapediam.recognition.arc_squeeze`).
Its stable orientations are its isolated minima and its plateaus. In the
graph of :mod:`shapediam.recognition.graph` every one of them is a vertex
with its stable diameter; a plateau's vertex stands at the plateau's start
and carries the range it covers (``Vertex.span``). Edges (diameters within
the threshold), components and cliques are then what they are for any part.

What such a part does not have is a *step function* ``Gamma_v^(phi_v)``:
from inside a plateau a grasp lands in a sub-interval, not on a vertex. The
migration tables, atoms and resolving sets of the graph therefore refuse it
with :class:`~shapediam.recognition.arc_squeeze.PlateauError`; the planners
run :mod:`shapediam.recognition.planning.plateaus` (atom sets) instead.
"""

from __future__ import annotations

import math

from shapediam.recognition.arc_squeeze import PlateauError
from shapediam.tolerance import ANGLE_TOL

__all__ = ["stable_vertices", "NoSteps"]

PI = math.pi


def stable_vertices(tf) -> list[tuple[float, float, tuple[float, float] | None]]:
    """``(phi, diameter, span)`` of every stable orientation of a part, in ``phi`` order.

    Parameters
    ----------
    tf : TransferFunction or ArcTransferFunction

    Returns
    -------
    list of (float, float, (float, float) or None)
        For a part without a partial plateau exactly its steps' fixed points
        and diameters, ``span`` None (so the graph is unchanged for it). For a
        part with one (kind ``"plateaus"``): each isolated minimum a step rests
        at, ``span`` None, and each plateau at its start with ``span = (start,
        end)`` (``end`` may pass pi) and the plateau's reading. A step resting
        at a plateau's end rests on the plateau (its ends belong to it, as in
        :mod:`shapediam.recognition.arc_squeeze`), so it adds no vertex.
    """
    if getattr(tf, "kind", "steps") != "plateaus":
        return [(float(z), float(dz), None) for z, dz in zip(tf.fixed_points, tf.step_diameters)]
    starts, flat, target, reading = tf.intervals
    spans = [(float(r["start"]), float(r["end"]), float(r["d"])) for r in tf.mechanics]

    def on_plateau(z):
        return any((z - s + ANGLE_TOL) % PI <= (e - s) + 2 * ANGLE_TOL for s, e, _ in spans)

    out, seen = [], []
    for f, z, r in zip(flat, target, reading):
        if f > 0 or on_plateau(float(z)):
            continue
        if any(abs((float(z) - w + PI / 2) % PI - PI / 2) <= ANGLE_TOL for w in seen):
            continue  # two steps resting at one minimum: one vertex
        seen.append(float(z))
        out.append((float(z) % PI, float(r), None))
    out.extend((s % PI, d, (s, e)) for s, e, d in spans)
    out.sort(key=lambda t: t[0])
    return out


class NoSteps:
    """Stands for ``Gamma_v^(phi_v)`` of a vertex of a part with a partial plateau: any use is a PlateauError."""

    __slots__ = ("part",)

    def __init__(self, part: str):
        self.part = part

    def _refuse(self, *_):
        raise PlateauError(f"part {self.part!r} has a partial plateau: from a stable orientation a grasp lands in "
                           "an interval of orientations, not on a vertex, so the graph has no migration or "
                           "resolving sets for it (the planners use shapediam.recognition.planning.plateaus)")

    __iter__ = __getitem__ = __len__ = _refuse
