"""The entry point of the ``hrspec`` console script and of ``python -m hrspec``.

A SIGINT that arrives while the command's own modules are still being imported (before
:func:`hrspec.cli.main` handles signals itself) ends the command like any other
interruption: one line on standard error and exit status 130, no traceback.
"""

from __future__ import annotations

import sys

__all__ = ["main"]


def main() -> int:
    """Run the ``hrspec`` command with the process's arguments; returns the exit status."""
    try:
        from hrspec.cli import main as command
    except KeyboardInterrupt:
        sys.stderr.write("hrspec: interrupted\n")
        return 130
    return command()
