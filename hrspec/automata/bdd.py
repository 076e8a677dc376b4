"""The process-wide BDD manager for guards, on CUDD (``dd.cudd``, shipped in dd's wheels).

Guards of every automaton live in one manager so that products and comparisons need no
transfer. Atom names are BDD variable names; internal variables of translators use names
starting with ``#``, which no atom can have in formula syntax.

Ownership of BDD nodes
----------------------
One rule holds for every BDD in :mod:`hrspec.automata` and :mod:`hrspec.translators`:

**A node is used only while a dd ``Function`` object holding it is alive, and every such
object is owned by an acyclic structure that releases it by reference counting.**

In detail:

* *Who holds nodes.*  Only ``Function`` objects (each holds one CUDD reference).  A node id
  (``int(f)``) is never kept on its own: once the last ``Function`` of a node is gone, CUDD
  may free the node and reuse its id for another BDD.  Memo tables therefore key by the
  ``Function`` objects themselves (their hash is the node id, equality is node identity,
  and a key holds its node) or by plain data, never by ``int(f)``.
* *No reference cycles.*  Nothing that (transitively) holds a ``Function`` may be part of a
  reference cycle: no recursive closures over memo tables, no objects that point to
  themselves.  Such a ``Function`` is freed by Python's cyclic collector, which on Python
  3.11 runs inside any allocation, including the one dd.cudd (0.5.7 and 0.6.0 alike) makes
  between receiving a CUDD result and referencing it (``wrap``): when the collector frees
  the last holder of that very node (or of its only parent), CUDD counts the node as dead
  while it is returned alive, and its next garbage collection aborts the process
  (``cuddGarbageCollect: problem in table … dead count != deleted``) or leaves nodes
  referenced at shutdown.  Python 3.12 and later run the collector only between bytecodes,
  which closes this window; the rule keeps hrspec safe on 3.11 as well.
* *Managers.*  Functions of different managers never meet.  There are three kinds:

  - the shared guard manager of this module (process-wide, never freed, dynamic reordering
    on): guards of automata, held by the automata (their rows and caches) and by the
    callers that build them;
  - the LTLf translator's managers (:mod:`hrspec.translators.ltlf2dfa`, reordering off):
    one of its own per large translation, one process-wide manager shared by the small
    ones; a translation drops all of its ``Function`` objects before it returns, handing
    back only plain data (a :class:`~hrspec.automata.diagram.Diagram`), so the shared
    manager holds no ``Function`` between translations.
* *Reordering and collection.*  CUDD reorders variables and collects dead nodes only
  inside an operation that creates nodes.  Reordering keeps the meaning of every held node
  but may change its variable and children, so code that walks a BDD's structure (``low``,
  ``high``, ``var``, ``level``; :func:`cube_literals`, the translator's splitter) creates no
  node in the same manager during the walk, or runs in a manager whose reordering is off.
"""

from __future__ import annotations

import functools
import sys
import threading
import types
from collections.abc import Iterable
from typing import Any

from hrspec.imports import module_hidden
from hrspec.signals import deferred_signals

__all__ = ["manager", "var", "declare", "Guard", "BACKEND", "guard_key", "pick_letter",
           "letter_to_guard", "evaluate", "cube_literals", "cudd_module"]

#: dd's pure-Python modules that ``dd.cudd`` imports for what hrspec does not use (formula
#: parsing, copying between managers, file formats, the pure-Python BDD); they take about half
#: of dd's import time and are loaded on their first use (see :func:`_import_cudd`).
LAZY_DD_MODULES = ("dd._copy", "dd._parser", "dd._utils", "dd.autoref", "dd.bdd")


class _LazyModule(types.ModuleType):
    """A module of dd whose code runs on the first access to one of its attributes (other than
    the ``__spec__`` and ``__name__`` that the import system reads to find it in
    ``sys.modules``), with networkx hidden; from then on a plain module.  Another thread
    that uses it meanwhile waits until its code has run."""

    def __getattribute__(self, name: str) -> Any:
        if name not in ("__spec__", "__name__"):
            with _LAZY_LOCK:
                if type(self) is _LazyModule and id(self) not in _RUNNING:
                    _run_lazy_module(self)
        return types.ModuleType.__getattribute__(self, name)

    def __delattr__(self, name: str) -> None:
        self.__getattribute__("__dict__")
        types.ModuleType.__delattr__(self, name)


_LAZY_LOCK = threading.RLock()
_RUNNING: set[int] = set()  # lazy modules whose code is running (their own reads go through)


def _run_lazy_module(module: _LazyModule) -> None:
    spec = module.__spec__
    assert spec is not None and spec.loader is not None  # set by _place_lazy_modules
    _RUNNING.add(id(module))
    try:
        with module_hidden("networkx"):
            spec.loader.exec_module(module)
    except BaseException:
        if sys.modules.get(spec.name) is module:
            del sys.modules[spec.name]  # as a failed import leaves it
        raise
    finally:
        _RUNNING.discard(id(module))
    module.__class__ = types.ModuleType  # type: ignore[assignment]


def _place_lazy_modules(names: tuple[str, ...]) -> dict[str, Any]:
    """Put ``names`` (modules of the not yet imported package ``dd``) into ``sys.modules`` as
    :class:`_LazyModule` objects; returns them by name, or nothing at all when any of them
    cannot be found as a plain source module (another dd layout: then dd is imported as
    usual)."""
    import importlib.machinery
    import importlib.util

    if "dd" in sys.modules or any(name in sys.modules for name in names):
        return {}
    package = importlib.machinery.PathFinder.find_spec("dd")
    if package is None or not package.submodule_search_locations:
        return {}
    specs = {}
    for name in names:
        spec = importlib.machinery.PathFinder.find_spec(name, package.submodule_search_locations)
        if spec is None or not isinstance(spec.loader, importlib.machinery.SourceFileLoader):
            return {}
        specs[name] = spec
    placed = {}
    for name, spec in specs.items():
        module = importlib.util.module_from_spec(spec)
        module.__class__ = _LazyModule
        placed[name] = sys.modules[name] = module
    return placed


def _import_cudd(lazy: tuple[str, ...] = LAZY_DD_MODULES) -> Any:
    """``dd.cudd``, imported with networkx hidden and the modules ``lazy`` loaded on first use;
    when that fails, removes them and imports dd as usual.  Signals wait until the import
    ends: dd.cudd's module setup runs code strings whose interruption Cython reports as a
    warning and forgets."""
    try:
        placed = _place_lazy_modules(lazy)
    except Exception:  # pragma: no cover - an unusual import system: import dd as usual
        placed = {}
    with deferred_signals(), module_hidden("networkx"):
        try:
            from dd import cudd
        except Exception:
            if not placed:
                raise
            for name, module in placed.items():
                if sys.modules.get(name) is module:
                    del sys.modules[name]
            from dd import cudd
    package = sys.modules["dd"]
    for name, module in placed.items():
        if sys.modules.get(name) is module and not hasattr(package, name[3:]):
            setattr(package, name[3:], module)
    return cudd


try:
    _backend = _import_cudd()
except ImportError as exc:  # pragma: no cover - depends on the installation
    raise ImportError("hrspec needs dd with its CUDD module (dd.cudd): reinstall dd from a "
                      "wheel, or build it with CUDD") from exc

BACKEND = "cudd"

Guard = Any  # a dd Function of the manager


def cudd_module() -> Any:
    """``dd.cudd``, imported as above (for translators that need CUDD's own operations)."""
    return _backend


@functools.cache
def manager() -> Any:
    """The shared BDD manager (created on first use)."""
    # dd's default (a 1 GiB memory estimate, CUDD's default first cache) takes ~8 ms to
    # start; a small estimate and first cache start in under 1 ms, and the unique table's
    # fast-growth limit is set back to what 1 GiB gives (memory stays unlimited)
    bdd = _backend.BDD(memory_estimate=2**26, initial_cache_size=2**14)
    bdd.configure(loose_up_to=2**30 // 160)
    return bdd


def declare(names: Iterable[str]) -> None:
    """Declare BDD variables (idempotent)."""
    bdd = manager()
    new = [n for n in names if n not in bdd.vars]
    if new:
        bdd.declare(*new)


def var(name: str) -> Guard:
    """The guard that holds when atom ``name`` is true."""
    bdd = manager()
    if name not in bdd.vars:
        bdd.declare(name)
    return bdd.var(name)


def letter_to_guard(letter: Iterable[str], atoms: Iterable[str]) -> Guard:
    """The minterm over ``atoms`` of a letter (the set of true atoms)."""
    bdd = manager()
    true_set = set(letter)
    g = bdd.true
    for a in atoms:
        g &= var(a) if a in true_set else ~var(a)
    return g


def evaluate(guard: Guard, letter: frozenset[str] | set[str], atoms: Iterable[str]) -> bool:
    """Whether the letter satisfies the guard (atoms outside ``atoms`` are ignored)."""
    bdd = manager()
    values = {a: (a in letter) for a in atoms}
    support = bdd.support(guard)
    if not support <= values.keys():
        values.update({a: False for a in support - values.keys()})
    r = bdd.let({a: values[a] for a in support}, guard) if support else guard
    return r == bdd.true


def pick_letter(guard: Guard, atoms: tuple[str, ...]) -> tuple[bool, ...] | None:
    """The lexicographically least assignment (False < True, in the order of ``atoms``)
    satisfying ``guard``, or None if it is unsatisfiable."""
    bdd = manager()
    if guard == bdd.false:
        return None
    values: list[bool] = []
    g = guard
    for a in atoms:
        v = var(a)
        low = g & ~v
        if low != bdd.false:
            values.append(False)
            g = low
        else:
            values.append(True)
            g = g & v
    return tuple(values)


def guard_key(guard: Guard, atoms: tuple[str, ...]) -> tuple[bool, ...]:
    """A canonical sort key of a satisfiable guard: its least satisfying assignment.

    Disjoint guards have distinct keys, which makes edge orders deterministic.
    """
    key = pick_letter(guard, atoms)
    if key is None:
        raise ValueError("unsatisfiable guard has no key")
    return key


def cube_literals(guard: Guard) -> tuple[frozenset[str], frozenset[str]] | None:
    """``(positive, negative)`` atoms of a guard that is a conjunction of literals (``true``
    is the empty one), else None."""
    bdd = manager()
    if BACKEND != "cudd":
        return _cube_literals_by_let(guard)
    true, false = bdd.true, bdd.false
    if guard == false:
        return None
    pos: list[str] = []
    neg: list[str] = []
    u, flip = guard, False
    while u != true and u != false:
        flip ^= u.negated  # CUDD's children are those of the regular node
        lo, hi = u.low, u.high
        lo_false = lo == (true if flip else false)
        hi_false = hi == (true if flip else false)
        if lo_false == hi_false:
            return None
        (pos if lo_false else neg).append(u.var)
        u = hi if lo_false else lo
    return (frozenset(pos), frozenset(neg)) if (u == true) != flip else None


def _cube_literals_by_let(guard: Guard) -> tuple[frozenset[str], frozenset[str]] | None:
    bdd = manager()
    if guard == bdd.false:
        return None
    pos, neg = [], []
    for a in bdd.support(guard):  # a cube forces every atom it reads
        if bdd.let({a: False}, guard) == bdd.false:
            pos.append(a)
        elif bdd.let({a: True}, guard) == bdd.false:
            neg.append(a)
        else:
            return None
    return frozenset(pos), frozenset(neg)
