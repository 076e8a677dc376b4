"""Named warning categories and the ``-W`` policy that silences them or makes them errors.

Every warning hrspec prints belongs to one category of :data:`SPEC_WARNINGS` (``.hrs`` specs)
or :data:`GAME_WARNINGS` (JSON games of ``hrspec game``).  A :class:`WarningPolicy` is read
from ``-W`` flags: ``no-NAME`` silences one category, ``NAME`` turns it back on,
``error=NAME`` makes it an error, ``error`` makes every warning an error, ``no-error`` undoes
that.  Kept free of heavy imports: the CLI's parser lists the names.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass

from hrspec.errors import HrspecError

__all__ = ["SPEC_WARNINGS", "GAME_WARNINGS", "WarningPolicy", "game_warning_category",
           "flag_help"]

#: Spec warnings (``hrspec check``): name → what it warns about.
SPEC_WARNINGS: Mapping[str, str] = {
    "missing-task": "a context (room, floor or the building) has no task; it gets `true`",
    "unreachable-room": "a room the robot cannot reach from the start even with every door "
                        "open",
    "prefix-vacuous": "under `semantics prefix`, a task the first letter of a local play "
                      "already meets, so it constrains nothing after that letter",
}

#: JSON game warnings (``hrspec game``): name → what it warns about.
GAME_WARNINGS: Mapping[str, str] = {
    "unknown-field": "a field of the game file that hrspec does not know (ignored)",
    "exit-edges": "an exit vertex with outgoing edges (exits end the play: they are ignored)",
    "unused-atom": "a formula's atom that no vertex carries (it is false everywhere)",
}

_GAME_PATTERNS = (("unknown field ignored", "unknown-field"),
                  ("its outgoing edges are", "exit-edges"),
                  ("no vertex carries", "unused-atom"))


def game_warning_category(text: str) -> str:
    """The :data:`GAME_WARNINGS` category of a warning of :func:`hrspec.formats.jsongame.load_game`.

    Raises
    ------
    ValueError
        For a text of no known category.
    """
    for needle, name in _GAME_PATTERNS:
        if needle in text:
            return name
    raise ValueError(f"a game warning of no known category: {text!r}")


@dataclass(frozen=True, slots=True)
class WarningPolicy:
    """What to do with each warning category: print it, drop it or make it an error.

    ``off`` are the silenced categories, ``errors`` those made errors; ``all_errors`` makes
    every category not silenced an error; ``quiet`` drops every warning that is not made an
    error (``-q``).
    """

    known: tuple[str, ...]
    off: frozenset[str] = frozenset()
    errors: frozenset[str] = frozenset()
    all_errors: bool = False
    quiet: bool = False

    def __post_init__(self) -> None:
        unknown = (self.off | self.errors) - set(self.known)
        if unknown:
            raise ValueError(f"unknown warning categories {sorted(unknown)}")

    @classmethod
    def from_flags(cls, flags: Sequence[str], known: Iterable[str], *, strict: bool = False,
                   quiet: bool = False) -> WarningPolicy:
        """The policy of ``-W`` flags in order (a later flag wins over an earlier one).

        Raises
        ------
        HrspecError
            For a flag that names no known category.
        """
        names = tuple(known)
        off: set[str] = set()
        errors: set[str] = set()
        all_errors = strict
        for flag in flags:
            if flag in ("error", "no-error"):
                all_errors = flag == "error"
                continue
            kind, name = ("error", flag[6:]) if flag.startswith("error=") else \
                ("off", flag[3:]) if flag.startswith("no-") else ("on", flag)
            if name not in names:
                raise HrspecError(f"-W {flag}: unknown warning {name!r}; the warnings are "
                                  f"{', '.join(names)} (write -W no-NAME to silence one, "
                                  f"-W error=NAME or -W error to make them errors)")
            off.discard(name)
            errors.discard(name)
            if kind == "off":
                off.add(name)
            elif kind == "error":
                errors.add(name)
        return cls(names, frozenset(off), frozenset(errors), all_errors, quiet)

    def level(self, category: str) -> str | None:
        """``"warning"``, ``"error"`` or None (not printed) for a warning of ``category``."""
        if category not in self.known:
            raise ValueError(f"unknown warning category {category!r}")
        if category in self.off:
            return None
        if category in self.errors or self.all_errors:
            return "error"
        return None if self.quiet else "warning"


def flag_help(known: Mapping[str, str]) -> str:
    """The help text of ``-W`` for the categories ``known``."""
    return ("NAME is " + ", ".join(known) + " (the warning's category): -W no-NAME silences "
            "those warnings, -W error=NAME makes them errors (exit 2), -W error makes every "
            "warning an error")
