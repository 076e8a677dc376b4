"""The exit status of a run, one per verdict; ``hrspec run`` returns it.

Kept free of heavy imports: the command-line parser is built from it.
"""

from __future__ import annotations

from enum import IntEnum

__all__ = ["RunStatus", "run_status"]


class RunStatus(IntEnum):
    """``hrspec run``: one status per verdict (names match :class:`hrspec.controller.run.Verdict`)."""

    DONE = 0
    MONITORS_FAILED = 1
    ERROR = 2
    STUCK = 3
    RUNNING = 4
    ASSUMPTION_BROKEN = 5


def run_status(verdict: str, monitors_ok: bool, *, accepting_lasso: bool = False) -> RunStatus:
    """The status of a run from its verdict's name (``"DONE"``, ``"STUCK"``, ``"RUNNING"``,
    ``"ASSUMPTION_BROKEN"``) and its monitors: a failed monitor outranks every verdict (the
    controller broke a guarantee, whatever the play's end). A RUNNING run of an ``(ltl)`` top
    task with a recorded lasso on which the infinite play satisfies the task
    (``accepting_lasso``) is a success like DONE: status 0.

    Raises
    ------
    KeyError
        For a name that is not a verdict.
    """
    if not monitors_ok:
        return RunStatus.MONITORS_FAILED
    if verdict in ("MONITORS_FAILED", "ERROR"):
        raise KeyError(verdict)
    if verdict == "RUNNING" and accepting_lasso:
        return RunStatus.DONE
    return RunStatus[verdict]
