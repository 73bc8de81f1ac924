"""The in-process runner the CLI tests share."""

from shapediam.cli import main


def run(args, capsys):
    """Run ``shapediam ARGS``; return ``(exit code, stdout, stderr)``."""
    code = main(args)
    out = capsys.readouterr()
    return code, out.out, out.err
