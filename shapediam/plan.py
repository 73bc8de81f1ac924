"""Grasp plans: the tree of spec.md's plan file, read, written and walked.

A node is either a grasp (relative gripper rotation ``x`` followed by a
squeeze and a reading, then the branch whose ``diameter`` is nearest to the
reading) or a leaf naming the part(s) identified. Planners build these;
:mod:`shapediam.verify` judges them. Objects are immutable.

Reading a plan file checks more than the shapes of its objects: a node is a
grasp or a leaf, never both; a leaf names distinct known parts, and its
``orientations`` name only parts of that leaf; a grasp is a relative
rotation with ``|x| <= MAX_GRASP`` (two full turns). Larger values are
rejected rather than reduced: reducing 1e300 modulo pi keeps no significant
digit, so such a file is an error, not an angle.

A plan for a single part is a root leaf with length 0: nothing needs to be
measured to name the only part there is.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from .errors import FileFormatError
from .io import read_json, write_json_atomic

__all__ = ["Leaf", "GraspNode", "Plan", "plan_from_json", "plan_to_json", "read_plan", "write_plan", "MAX_GRASP"]

# Largest relative rotation a plan file may give (radians). Planners write
# angles in [0, pi); allowing two full turns accepts any sensible writer
# (e.g. signed angles or [0, 2 pi)) while keeping full float precision.
MAX_GRASP = 4 * math.pi


@dataclass(frozen=True)
class Leaf:
    """The end of a branch: the part names left (several only if sigma-equivalent).

    ``orientations`` optionally lists ``(part, phi)`` final jaw orientations.
    """

    parts: tuple[str, ...]
    orientations: tuple[tuple[str, float], ...] | None = None

    def to_json(self) -> dict:
        d = {"leaf": list(self.parts)}
        if self.orientations is not None:
            d["orientations"] = [{"part": p, "phi": float(phi)} for p, phi in self.orientations]
        return d


@dataclass(frozen=True)
class GraspNode:
    """Rotate by ``grasp`` (radians, relative), squeeze, read, follow a branch.

    ``branches`` is a tuple of ``(diameter, node)`` pairs.
    """

    grasp: float
    branches: tuple[tuple[float, "GraspNode | Leaf"], ...]

    def choose(self, reading: float):
        """The child whose diameter is nearest to ``reading`` (first on a tie)."""
        best = min(range(len(self.branches)), key=lambda i: abs(self.branches[i][0] - reading))
        return self.branches[best][1]

    def to_json(self) -> dict:
        return {"grasp": float(self.grasp),
                "branches": [{"diameter": float(dv), "node": n.to_json()} for dv, n in self.branches]}


Node = "GraspNode | Leaf"


@dataclass(frozen=True)
class Plan:
    """A whole plan file: eps, planner name, part names, the tree, and extras."""

    eps: float
    planner: str
    parts: tuple[str, ...]
    root: GraspNode | Leaf
    extras: dict = field(default_factory=dict, compare=False)

    @property
    def length(self) -> int:
        """Most grasps on any root-to-leaf path (the first grasp included; 0 for a root leaf)."""
        return depth(self.root)

    def to_json(self) -> dict:
        d = {"eps": float(self.eps), "planner": self.planner, "parts": list(self.parts), "root": self.root.to_json()}
        d["length"] = self.length
        for k, v in self.extras.items():
            d.setdefault(k, v)
        return d


def depth(node) -> int:
    if isinstance(node, Leaf):
        return 0
    return 1 + max(depth(n) for _, n in node.branches)


def _number(x, where: str) -> float:
    if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
        raise FileFormatError(f"plan file: {where} must be a finite number, got {x!r}")
    return float(x)


def _node_from_json(obj, names: set[str], where: str, intern: dict | None = None):
    node = _node_from_json_raw(obj, names, where, {} if intern is None else intern)
    return node


def _node_from_json_raw(obj, names: set[str], where: str, intern: dict):
    if not isinstance(obj, dict):
        raise FileFormatError(f"plan file: {where} is not an object")
    if "leaf" in obj and "grasp" in obj:
        raise FileFormatError(f"plan file: {where} has both 'leaf' and 'grasp'")
    if "leaf" in obj:
        leaf = obj["leaf"]
        if not isinstance(leaf, list) or not leaf or not all(isinstance(s, str) for s in leaf):
            raise FileFormatError(f"plan file: {where}.leaf must be a non-empty list of part names")
        unknown = [s for s in leaf if s not in names]
        if unknown:
            raise FileFormatError(f"plan file: {where}.leaf names unknown part(s) {unknown}")
        if len(set(leaf)) != len(leaf):
            raise FileFormatError(f"plan file: {where}.leaf repeats a part name: {leaf}")
        ori = obj.get("orientations")
        if ori is not None:
            if not isinstance(ori, list) or not all(isinstance(o, dict) and "part" in o and "phi" in o for o in ori):
                raise FileFormatError(f"plan file: {where}.orientations must be a list of {{part, phi}}")
            stray = [o["part"] for o in ori if o["part"] not in leaf]
            if stray:
                raise FileFormatError(f"plan file: {where}.orientations name part(s) not in the leaf: {stray}")
            ori = tuple((str(o["part"]), _number(o["phi"], f"{where}.orientations.phi")) for o in ori)
        node = Leaf(tuple(leaf), ori)
        return intern.setdefault(node, node)
    if "grasp" in obj:
        x = _number(obj["grasp"], f"{where}.grasp")
        if abs(x) > MAX_GRASP:
            raise FileFormatError(f"plan file: {where}.grasp must be a relative rotation with |x| <= 4 pi, got {x!r}")
        br = obj.get("branches")
        if not isinstance(br, list) or not br:
            raise FileFormatError(f"plan file: {where}.branches must be a non-empty list")
        out = []
        for i, b in enumerate(br):
            if not isinstance(b, dict) or "diameter" not in b or "node" not in b:
                raise FileFormatError(f"plan file: {where}.branches[{i}] needs 'diameter' and 'node'")
            out.append((_number(b["diameter"], f"{where}.branches[{i}].diameter"),
                        _node_from_json_raw(b["node"], names, f"{where}.branches[{i}].node", intern)))
        # Equal subtrees become one object (a plan file repeats a subtree under
        # every branch diameter that leads to it), so walks can share them.
        node = GraspNode(x, tuple(out))
        return intern.setdefault(node, node)
    raise FileFormatError(f"plan file: {where} is neither a grasp nor a leaf")


def plan_from_json(obj) -> Plan:
    """Validate and convert a parsed plan file."""
    if not isinstance(obj, dict):
        raise FileFormatError("plan file: expected an object")
    for key in ("eps", "parts", "root"):
        if key not in obj:
            raise FileFormatError(f"plan file: missing '{key}'")
    eps = _number(obj["eps"], "eps")
    if eps <= 0:
        raise FileFormatError(f"plan file: eps must be > 0, got {eps}")
    parts = obj["parts"]
    if not isinstance(parts, list) or not parts or not all(isinstance(p, str) and p for p in parts):
        raise FileFormatError("plan file: 'parts' must be a non-empty list of names")
    if len(set(parts)) != len(parts):
        raise FileFormatError("plan file: 'parts' has a repeated name")
    root = _node_from_json(obj["root"], set(parts), "root")
    extras = {k: v for k, v in obj.items() if k not in ("eps", "planner", "parts", "root", "length")}
    return Plan(eps, str(obj.get("planner", "")), tuple(parts), root, extras)


def plan_to_json(plan: Plan) -> dict:
    return plan.to_json()


def read_plan(path) -> Plan:
    return plan_from_json(read_json(path, "plan file"))


def write_plan(path, plan: Plan) -> None:
    write_json_atomic(path, plan.to_json())
