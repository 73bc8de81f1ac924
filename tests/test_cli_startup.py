"""The command starts light: ``--help`` and ``--version`` load no solver stack."""

import importlib.metadata
import json
import subprocess
import sys

import pytest

import shapediam
from shapediam.cli import COMMANDS, main

# What `--help` must not import: the graph and LP/MILP stacks, and the package
# modules built on them (the verifier, the planners, the probe selection).
HEAVY = ["networkx", "cvxpy", "scipy.optimize", "shapediam.verify", "shapediam.graph",
         "shapediam.planning.suboptimal", "shapediam.planning.optimal", "shapediam.planning.opt_grasp",
         "shapediam.planning.exhaustive", "shapediam.probing.selection"]

# One fresh interpreter runs every `--help`; modules only accumulate, so what
# is absent at the end was imported by none of them.
_SCRIPT = """
import json, sys
from shapediam.cli import main
for argv in json.loads(sys.argv[1]):
    try:
        main(argv)
    except SystemExit as exc:
        assert exc.code == 0, (argv, exc.code)
sys.stderr.write(json.dumps(sorted(sys.modules)))
"""


def test_help_imports_no_heavy_module():
    argvs = [["--help"]] + [[c, "--help"] for c in COMMANDS]
    proc = subprocess.run([sys.executable, "-c", _SCRIPT, json.dumps(argvs)], capture_output=True, text=True,
                          timeout=120, check=True)
    loaded = set(json.loads(proc.stderr.strip().splitlines()[-1]))
    # every subcommand printed its help
    for c in COMMANDS:
        assert f"usage: shapediam {c}" in proc.stdout
    assert [m for m in HEAVY if m in loaded] == []


def test_version_comes_from_the_installed_metadata(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0
    expected = importlib.metadata.version("shapediam")
    assert capsys.readouterr().out.strip() == f"shapediam {expected}"
    assert shapediam.__version__ == expected
