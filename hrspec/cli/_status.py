"""Exit statuses of the ``hrspec`` subcommands, defined once.

Every subcommand returns one of these; ``scripts/gen_cli_docs.py`` renders the table of each
command (:data:`EXIT_STATUS`) into ``docs/cli.md``.  ``hrspec game`` follows ltlsynt
(0 realizable, 1 unrealizable, 2 error); ``hrspec run`` gives every verdict its own status.
Kept free of heavy imports: the parser is built from it.
"""

from __future__ import annotations

from enum import IntEnum

from hrspec.controller.status import RunStatus, run_status

__all__ = ["Status", "RunStatus", "GameStatus", "EXIT_STATUS", "run_status"]


class Status(IntEnum):
    """The statuses every subcommand shares."""

    OK = 0
    FAILED = 1
    ERROR = 2
    INTERRUPTED = 130
    TERMINATED = 143


class GameStatus(IntEnum):
    """``hrspec game``, as ltlsynt."""

    REALIZABLE = 0
    UNREALIZABLE = 1
    ERROR = 2


_ERROR = (int(Status.ERROR), "bad input (`FILE:line:col: message` on standard error), an "
          "unwritable output file, or a size limit reached")
_SIGNALS = ((int(Status.INTERRUPTED), "interrupted (SIGINT)"),
            (int(Status.TERMINATED), "terminated (SIGTERM)"))
_PLAIN = ((int(Status.OK), "success"), _ERROR) + _SIGNALS

#: Per subcommand, its ``(status, meaning)`` rows in increasing order of status.
EXIT_STATUS: dict[str, tuple[tuple[int, str], ...]] = {
    "check": ((int(Status.OK), "the spec is valid (warnings may have been printed)"),
              (int(Status.FAILED), "with `--solve`: some task cannot be enforced in its "
                                   "context's local game"),
              (_ERROR[0], _ERROR[1] + "; with `--strict` or `-W error`, also a warning"))
             + _SIGNALS,
    "compile": _PLAIN,
    "concat": _PLAIN,
    "equiv": ((int(Status.OK), "the two formulas are equivalent"),
              (int(Status.FAILED), "they are not (a word accepted by one only is printed)"),
              _ERROR) + _SIGNALS,
    "game": ((int(GameStatus.REALIZABLE), "REALIZABLE"),
             (int(GameStatus.UNREALIZABLE), "UNREALIZABLE"),
             _ERROR) + _SIGNALS,
    "generate": _PLAIN,
    "layers": _PLAIN,
    "ltl2dba": ((int(Status.OK), "every formula translated"),
                (_ERROR[0], "a formula or the input is bad (the other formulas are still "
                            "translated), or a limit was reached")) + _SIGNALS,
    "ltlf2dfa": ((int(Status.OK), "every formula translated"),
                 (_ERROR[0], "a formula or the input is bad (the other formulas are still "
                             "translated), or a limit was reached")) + _SIGNALS,
    "run": ((int(RunStatus.DONE), "verdict DONE: every task met; or, with an `(ltl)` top "
                                  "task, verdict RUNNING with a recorded lasso on which the "
                                  "infinite play satisfies the top task"),
            (int(RunStatus.MONITORS_FAILED), "a monitor failed: the controller broke one of "
                                             "its guarantees (whatever the verdict)"),
            _ERROR,
            (int(RunStatus.STUCK), "verdict STUCK: some layer has no move that keeps its task "
                                   "possible"),
            (int(RunStatus.RUNNING), "verdict RUNNING: the step limit (`--steps`) was reached"),
            (int(RunStatus.ASSUMPTION_BROKEN), "verdict ASSUMPTION BROKEN: the environment "
                                               "broke an `assume` line during the play"))
           + _SIGNALS,
    "solve": ((int(Status.OK), "solved (and verified, with `--verify`)"),
              (int(Status.FAILED), "with `--verify`: a strategy failed verification"),
              _ERROR) + _SIGNALS,
    "synth": ((int(Status.OK), "every local game a run could need is realizable"),
              (int(Status.FAILED), "some local game is not (each is listed)"),
              _ERROR) + _SIGNALS,
    "test": ((int(Status.OK), "every scenario passed"),
             (int(Status.FAILED), "some scenario failed"),
             _ERROR) + _SIGNALS,
}
