"""The compile stage: every automaton of a loaded spec, translated once.

:func:`compile_spec` turns a :class:`~hrspec.world.LoadedSpec` into a :class:`CompiledSpec`,
the one place where the spec's formulas become automata:

* the task DFA φ^l_ν of every context (``true`` for a context without a task line); for a
  top task written ``task WORLD (ltl): ...`` its DBA instead (:meth:`CompiledSpec.task_automaton`),
  which is also the top game's specification (there is no φ·ψ above the top);
* the DBA of every assumption conjunct (:attr:`LoadedSpec.assumption_conjuncts`), and the one
  DBA of the conjunction of the conjuncts a local game is solved under
  (:func:`hrspec.world.arenas.local_assumptions`: those over the context's own variables,
  read on observed doors on a floor), or, when some conjunct has no DBA (``F G open(d)``), the
  general assumption of :func:`hrspec.world.general_aa.local_assumption`;
* the local specification φ·ψ^l_ν(ν') of every (layer, context, target) under either task
  semantics (:func:`hrspec.hierarchy.specs.local_spec`), as written by ``hrspec compile`` or,
  with ``stays=True``, as the world problem solves it (stay letters read as no letter);
* the DFA of every scenario expectation (:func:`expectation_formula`).

Entries are built on first request and kept by the :class:`CompiledSpec` they belong to (no
module-level cache); :meth:`CompiledSpec.build_all` (or ``compile_spec(spec, eager=True)``)
builds every one. Each distinct formula is translated once per :class:`CompiledSpec`: contexts
with the same task (most rooms have ``true``) share one DFA, and contexts with the same local
assumptions one DBA. The translators' size limits apply (``max_states``); a formula beyond them
raises their :class:`~hrspec.errors.LimitExceededError` when its automaton is first asked for.

>>> from hrspec.world import load_reference_spec
>>> from hrspec.world.compiled import compile_spec
>>> compiled = compile_spec(load_reference_spec())
>>> compiled.task_dfa(0, "f1.kitchen") is compiled.task_dfa(0, "f1.lab")  # both ``true``
True
>>> compiled.local_spec(0, "f1.kitchen", "f1.hall").accepts(
...     [{"ctx:f1.kitchen"}, {"ctx:f1.hall"}])
True
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, cast

from hrspec.automata.dfa import DBA, DFA
from hrspec.automata.ops import ignoring
from hrspec.errors import UnsupportedFormulaError
from hrspec.hierarchy.specs import check_semantics, context_atom, local_spec, local_spec_label
from hrspec.logic import ast as A
from hrspec.translators.ltl2dba import ltl_to_dba
from hrspec.translators.ltlf2dfa import ltlf_to_dfa
from hrspec.world import LAYERS, TOP_LAYER, LoadedSpec, ResolvedExpectation, contexts, post
from hrspec.world.arenas import STAY_ATOM, local_assumptions
from hrspec.world.renaming import renamed_automaton

if TYPE_CHECKING:
    from hrspec.solver.aa_general import Assumption

__all__ = ["CompiledSpec", "compile_spec", "expectation_formula", "EXPECTATION_KINDS"]

#: The kinds of a scenario's ``expect`` line, in the DSL's words.
EXPECTATION_KINDS = ("eventually", "always", "never")


def expectation_formula(expectation: ResolvedExpectation) -> A.Formula:
    """The LTLf formula a scenario expectation stands for on the whole play:
    ``eventually f`` is ``F f``, ``always f`` is ``G f``, ``never f`` is ``G !f``.

    Raises
    ------
    ValueError
        For a kind not in :data:`EXPECTATION_KINDS`.
    """
    f = expectation.formula
    if expectation.kind == "eventually":
        return A.eventually(f)
    if expectation.kind == "always":
        return A.always(f)
    if expectation.kind == "never":
        return A.always(A.not_(f))
    raise ValueError(f"expectation kind must be one of {', '.join(EXPECTATION_KINDS)}, not "
                     f"{expectation.kind!r}")


class _Built:
    """The automata a :class:`CompiledSpec` has built so far (owned by that object alone)."""

    __slots__ = ("tasks", "targets", "conjuncts", "dfas", "dbas", "no_dba", "local_dbas",
                 "general", "specs", "spec_shapes", "translations")

    def __init__(self) -> None:
        # per (layer, context), filled on its first request (which checks the context)
        self.tasks: dict[tuple[int, str], tuple[A.Formula, bool]] = {}  # formula, (ltl)?
        self.targets: dict[tuple[int, str], tuple[str, ...]] = {}
        self.conjuncts: dict[tuple[int, str], tuple[A.Formula, ...]] = {}
        self.dfas: dict[A.Formula, DFA] = {}  # LTLf formula -> minimal DFA
        self.dbas: dict[A.Formula, DBA] = {}  # LTL formula -> DBA
        self.no_dba: dict[A.Formula, str] = {}  # LTL without a DBA -> why
        self.local_dbas: dict[tuple[int, str], DBA | None] = {}
        self.general: dict[tuple[int, str], Assumption] = {}
        self.specs: dict[tuple[int, str, str, str, bool], DFA] = {}
        # (task formula, semantics, stays, roles of the sorted atoms) -> (atoms, the first
        # local specification of that shape built), renamed for the others
        self.spec_shapes: dict[tuple, tuple[tuple[str, ...], DFA]] = {}
        self.translations = 0


@dataclass(frozen=True, slots=True, repr=False)
class CompiledSpec:
    """Every automaton of ``spec``, each built once (see the module docstring).

    Parameters
    ----------
    spec : LoadedSpec
        The checked spec; its ``semantics`` is the default task reading of :meth:`local_spec`.
    max_states : int or None
        The translators' state limit (None: their default).

    Contexts are named as in :func:`hrspec.world.contexts` (the top layer's one context is the
    world's name); targets as in :func:`hrspec.world.post`, the context itself for "stay", or
    None for ``h^l`` (the same automaton as "stay").
    """

    spec: LoadedSpec
    max_states: int | None = None
    _built: _Built = field(default_factory=_Built, init=False, repr=False, compare=False,
                           hash=False)

    def __post_init__(self) -> None:
        if not isinstance(self.spec, LoadedSpec):
            raise TypeError(f"spec must be a LoadedSpec, not {type(self.spec).__name__}")
        if self.max_states is not None and (not isinstance(self.max_states, int)
                                            or isinstance(self.max_states, bool)
                                            or self.max_states < 1):
            raise ValueError(f"max_states must be a positive int or None, not {self.max_states!r}")

    def __repr__(self) -> str:
        built = self._built
        return (f"CompiledSpec({self.spec.name!r}: {built.translations} formulas translated, "
                f"{len(built.specs)} local specifications built)")

    # ------------------------------------------------------------------ translation
    def _dfa(self, formula: A.Formula) -> DFA:
        built = self._built
        dfa = built.dfas.get(formula)
        if dfa is None:
            dfa = built.dfas[formula] = (ltlf_to_dfa(formula) if self.max_states is None else
                                         ltlf_to_dfa(formula, max_states=self.max_states))
            built.translations += 1
        return dfa

    def _dba(self, formula: A.Formula) -> DBA:
        """The DBA of ``formula``; UnsupportedFormulaError (kept as its message, so that no
        traceback keeps this object alive) when it has none."""
        built = self._built
        dba = built.dbas.get(formula)
        if dba is not None:
            return dba
        if formula in built.no_dba:
            raise UnsupportedFormulaError(built.no_dba[formula])
        try:
            dba = (ltl_to_dba(formula) if self.max_states is None else
                   ltl_to_dba(formula, max_states=self.max_states))
        except UnsupportedFormulaError as exc:
            built.no_dba[formula] = str(exc)
            raise
        built.dbas[formula] = dba
        built.translations += 1
        return dba

    def _has_dba(self, formula: A.Formula) -> bool:
        try:
            self._dba(formula)
        except UnsupportedFormulaError:
            return False
        return True

    @property
    def translations(self) -> int:
        """How many formulas were translated so far (each distinct formula once)."""
        return self._built.translations

    def matches(self, spec: LoadedSpec) -> bool:
        """Whether this compiles ``spec`` up to its task semantics (the automata are the same;
        only the default of :meth:`local_spec` differs)."""
        return spec is self.spec or spec.with_semantics(self.spec.semantics) == self.spec

    # ------------------------------------------------------------------ contexts
    def _context(self, layer: int, context: str) -> str:
        if layer not in LAYERS:
            raise ValueError(f"layer must be one of {', '.join(map(str, LAYERS))}, not {layer!r}")
        if context not in contexts(self.spec.world, layer):
            raise ValueError(f"{context!r} is not a context of layer {layer}")
        return context

    def _task(self, layer: int, context: str) -> tuple[A.Formula, bool]:
        """The task formula of ``context`` and whether it is an ``(ltl)`` top task."""
        key = (layer, context)
        entry = self._built.tasks.get(key)
        if entry is None:
            self._context(layer, context)
            entry = (self.spec.task(context), self.spec.task_logic(context) == "ltl")
            self._built.tasks[key] = entry
        return entry

    def targets(self, layer: int, context: str) -> tuple[str, ...]:
        """The targets of ``context``: its neighbours (``Post``) and the context itself
        (stay); at the top layer the context only."""
        key = (layer, context)
        out = self._built.targets.get(key)
        if out is None:
            self._context(layer, context)
            out = ((context,) if layer >= TOP_LAYER else
                   (*post(self.spec.world, layer, context), context))
            self._built.targets[key] = out
        return out

    # ------------------------------------------------------------------ automata
    def task_formula(self, layer: int, context: str) -> A.Formula:
        """φ^layer_context as a formula (``true`` without a task line)."""
        return self._task(layer, context)[0]

    def infinite(self, layer: int, context: str) -> bool:
        """Whether ``context``'s task is an ``(ltl)`` top task (a DBA, not a DFA)."""
        return self._task(layer, context)[1]

    def task_dfa(self, layer: int, context: str) -> DFA:
        """The minimal DFA of the task of ``context``.

        Raises
        ------
        ValueError
            For an ``(ltl)`` top task (see :meth:`task_automaton`).
        """
        if self.infinite(layer, context):
            raise ValueError(f"the task of {context} is an (ltl) task: it has a DBA "
                             f"(task_automaton), not a DFA")
        return self._dfa(self.task_formula(layer, context))

    def task_automaton(self, layer: int, context: str) -> DFA | DBA:
        """The task's automaton: the DBA of an ``(ltl)`` top task, else :meth:`task_dfa`."""
        if self.infinite(layer, context):
            return self._dba(self.task_formula(layer, context))
        return self._dfa(self.task_formula(layer, context))

    def conjunct_dbas(self) -> tuple[DBA, ...]:
        """The DBA of every assumption conjunct, in the order of
        :attr:`LoadedSpec.assumption_conjuncts`.

        Raises
        ------
        UnsupportedFormulaError
            If a conjunct has no DBA (a persistence property such as ``F G open(d)``; see
            :meth:`conjunct_dba`).
        """
        return tuple(self._dba(c) for c in self.spec.assumption_conjuncts)

    def conjunct_dba(self, index: int) -> DBA | None:
        """The DBA of the ``index``-th assumption conjunct, None when it has none."""
        formula = self.spec.assumption_conjuncts[index]
        return self._dba(formula) if self._has_dba(formula) else None

    def local_assumptions(self, layer: int, context: str) -> tuple[A.Formula, ...]:
        """The assumption conjuncts the local game of ``context`` is solved under."""
        key = (layer, context)
        out = self._built.conjuncts.get(key)
        if out is None:
            out = local_assumptions(self.spec, layer, self._context(layer, context))
            self._built.conjuncts[key] = out
        return out

    def assumption_dba(self, layer: int, context: str) -> DBA | None:
        """One DBA of the conjunction of :meth:`local_assumptions` (None without any): for
        ``G F`` conjunctions it has k + 1 states, where separate DBAs would give a product of
        2^k states times a counter.

        Raises
        ------
        UnsupportedFormulaError
            If some conjunct has no DBA (see :meth:`local_assumption`).
        """
        key = (layer, context)
        built = self._built
        if key not in built.local_dbas:
            conjuncts = self.local_assumptions(layer, context)
            built.local_dbas[key] = self._dba(A.and_(*conjuncts)) if conjuncts else None
        return built.local_dbas[key]

    def local_assumption(self, layer: int, context: str) -> DBA | Assumption | None:
        """The assumption the local game of ``context`` is solved under: None without
        conjuncts, :meth:`assumption_dba` when every conjunct has a DBA, else the
        :class:`~hrspec.solver.aa_general.Assumption` of
        :func:`hrspec.world.general_aa.local_assumption` (the DBA of the recurrence conjuncts'
        conjunction, then automata of the rest).

        Raises
        ------
        UnsupportedFormulaError
            For a conjunct outside the Boolean closure of recurrence and persistence.
        """
        conjuncts = self.local_assumptions(layer, context)
        if not conjuncts or self._has_dba(A.and_(*conjuncts)):
            return self.assumption_dba(layer, context)
        key = (layer, context)
        built = self._built
        if key not in built.general:
            from hrspec.world.general_aa import local_assumption

            built.general[key] = cast("Assumption", local_assumption(conjuncts))
        return built.general[key]

    def local_spec(self, layer: int, context: str, target: str | None,
                   semantics: str | None = None, *, stays: bool = False) -> DFA:
        """φ·ψ^layer_context(target) (:func:`hrspec.hierarchy.specs.local_spec`).

        Parameters
        ----------
        layer, context
            The local game.
        target : str or None
            One of :meth:`targets`, or None (``h^l``: the task inside, never leaving).
        semantics : {"whole", "prefix"}, optional
            The task reading; default the spec's own.
        stays : bool
            Read a letter carrying :data:`hrspec.world.arenas.STAY_ATOM` as no letter
            (the arenas above layer 0 let the system stay; a stay adds no letter to the
            projected play).
        """
        semantics = check_semantics(semantics or self.spec.semantics)
        if self.infinite(layer, context):
            raise ValueError("an (ltl) top task is solved for its DBA itself "
                             "(task_automaton): it has no φ·ψ")
        target = context if target is None else target
        if target not in self.targets(layer, context):
            raise ValueError(f"{target!r} is not a target of {context!r} at layer {layer}")
        key = (layer, context, target, semantics, bool(stays))
        built = self._built
        aut = built.specs.get(key)
        if aut is None:
            aut = built.specs[key] = self._local_spec(layer, context, target, semantics,
                                                      bool(stays))
        return aut

    def _local_spec(self, layer: int, context: str, target: str, semantics: str,
                    stays: bool) -> DFA:
        """:meth:`local_spec`, built: renamed from the one of the same shape built before
        (the same task, with the context atoms, and the stay atom, at the same places among
        the sorted atoms), else built and kept as that shape's."""
        task = self.task_dfa(layer, context)
        roles = {context_atom(context): "context"}
        if target != context:
            roles[context_atom(target)] = "target"
        if stays:
            roles[STAY_ATOM] = "stay"
        shape = None
        if roles.keys().isdisjoint(task.atoms):
            atoms = tuple(sorted({*task.atoms, *roles}))
            shape = (self.task_formula(layer, context), semantics, stays,
                     tuple(roles.get(a, "") for a in atoms))
            hit = self._built.spec_shapes.get(shape)
            if hit is not None:
                names = dict(zip(hit[0], atoms))
                return renamed_automaton(hit[1], names,
                                         local_spec_label(task, context, target, semantics))
        if stays:
            aut = ignoring(self.local_spec(layer, context, target, semantics), STAY_ATOM)
        else:
            aut = local_spec(task, context, target, semantics)
        if shape is not None:
            self._built.spec_shapes[shape] = (atoms, aut)
        return aut

    def expectation_dfa(self, expectation: ResolvedExpectation) -> DFA:
        """The DFA of :func:`expectation_formula` of a scenario expectation."""
        return self._dfa(expectation_formula(expectation))

    def build_all(self, semantics: str | None = None) -> CompiledSpec:
        """Build every automaton now: tasks, conjunct DBAs, local assumptions, the local
        specifications of every (layer, context, target) under ``semantics`` (default the
        spec's own; with ``stays`` above layer 0 as well) and the scenario expectations.
        Returns ``self``."""
        for formula in self.spec.assumption_conjuncts:
            self._has_dba(formula)
        for layer in LAYERS:
            for context in contexts(self.spec.world, layer):
                self.task_automaton(layer, context)
                self.local_assumption(layer, context)
                if self.infinite(layer, context):
                    continue
                for target in self.targets(layer, context):
                    self.local_spec(layer, context, target, semantics)
                    if layer > 0:
                        self.local_spec(layer, context, target, semantics, stays=True)
        for scenario in self.spec.scenarios:
            for expectation in scenario.expectations:
                self.expectation_dfa(expectation)
        return self


def compile_spec(spec: LoadedSpec, *, eager: bool = False,
                 max_states: int | None = None) -> CompiledSpec:
    """The :class:`CompiledSpec` of ``spec``; with ``eager``, every automaton built now
    (:meth:`CompiledSpec.build_all`, under the spec's semantics)."""
    compiled = CompiledSpec(spec, max_states)
    return compiled.build_all() if eager else compiled
