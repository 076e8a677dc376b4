"""Local specifications as automata: ψ^l_ν(ν') (``equ:psi``) and the task followed by ψ
(``equ:ConcatSpec``), under either task semantics.

Letters of a local game carry, besides the world's atoms, one *context atom*
``ctx:NAME`` naming the context (state of layer l+1) their system state belongs to; an exit
of ν into ν' carries ``ctx:ν'``. A local play of ν is w = ℓ_0 … ℓ_n; when it ends at an exit,
ℓ_n is the *exit letter* (it belongs to the next context) and ℓ_0 … ℓ_{n-1} is its *inside
part*, a word over ν's own letters as the paper's φ^l_ν (``equ:PhiallR``) requires.

* ψ_ν(ν') for ν ≠ ν' is "the last letter is an exit into ν'": ``F (last & "ctx:ν'")``;
* ψ_ν(ν) is "never leave": ``G "ctx:ν"`` (read over the finite prefixes of a play);
* :func:`local_spec` is the specification a local game is solved for: the task on the inside
  part, then ψ. The exit letter never counts towards the task.

Two readings of the task (:data:`SEMANTICS`):

``"whole"`` (default)
    The inside part of the local play is in φ: the task constrains every letter the play
    spends in its context (``G !at(ward)`` keeps the robot out of the ward).
``"prefix"``
    The paper's φ·ψ = {ξ·ξ' | ξ ∈ φ, last(ξ)·ξ' ∈ ψ} with ξ a non-empty word of inside
    letters: some non-empty prefix of the inside part is in φ.

Every play accepted under ``whole`` is accepted under ``prefix`` (take ξ = the inside part),
so a strategy for the ``whole`` specification is one for the paper's.
"""

from __future__ import annotations

import functools

from hrspec.automata.dfa import DFA
from hrspec.grammar.hrs import SEMANTICS_WORDS
from hrspec.logic import ast as A

__all__ = ["SEMANTICS", "check_semantics", "context_atom", "psi_formula", "psi_dfa", "local_spec",
           "local_spec_label"]

SEMANTICS = SEMANTICS_WORDS


def check_semantics(semantics: str) -> str:
    """``semantics`` if it is one of :data:`SEMANTICS`; ValueError otherwise."""
    if semantics not in SEMANTICS:
        raise ValueError(f"task semantics must be one of {', '.join(SEMANTICS)}, "
                         f"not {semantics!r}")
    return semantics


def context_atom(context: str) -> str:
    """The atom that holds in letters whose system state belongs to ``context``."""
    return f"ctx:{context}"


def psi_formula(context: str, target: str) -> A.Formula:
    """ψ_ν(ν') as an LTLf formula over context atoms."""
    if target == context:
        return A.always(A.atom(context_atom(context)))
    return A.eventually(A.and_(A.LAST, A.atom(context_atom(target))))


@functools.lru_cache(maxsize=4096)
def psi_dfa(context: str, target: str) -> DFA:
    """The minimal DFA of :func:`psi_formula`."""
    from hrspec.translators.ltlf2dfa import ltlf_to_dfa

    return ltlf_to_dfa(psi_formula(context, target))


_START, _ACCEPT, _DEAD = "start", "accept", "dead"


@functools.lru_cache(maxsize=4096)
def local_spec(task: DFA, context: str, target: str | None, semantics: str = "whole") -> DFA:
    """The specification of the local game of ``context`` towards ``target``.

    Parameters
    ----------
    task : DFA
        The context's task φ (over the world's atoms).
    context : str
        ν.
    target : str or None
        ν' ≠ ν: the play ends with an exit letter into ν' after an inside part that meets the
        task. ν' = ν (stay) or None (``h^l``, the layer above is done): every letter is
        inside and the play meets the task; leaving the context is never accepted.
    semantics : {"whole", "prefix"}
        Whether the whole inside part must be in φ, or some non-empty prefix of it.

    Returns
    -------
    DFA
        Minimal, over the task's atoms and the context atoms read.
    """
    from hrspec.automata.bdd import manager, var
    from hrspec.automata.minimize import minimize

    check_semantics(semantics)
    prefix = semantics == "prefix"
    exit_to = None if target is None or target == context else target
    bdd = manager()
    inside = var(context_atom(context))
    leave = (~inside & var(context_atom(exit_to))) if exit_to is not None else bdd.false
    elsewhere = ~inside & ~leave
    index: dict = {}
    order: list = []

    def sid(key) -> int:
        if key not in index:
            index[key] = len(order)
            order.append(key)
        return index[key]

    def met(key) -> bool:  # the inside part read so far meets the task
        return key not in (_START, _ACCEPT, _DEAD) and (key[1] if prefix else key[0] in task.accepting)

    sid(_START)
    edges: list[tuple[tuple[int, object], ...]] = []
    i = 0
    while i < len(order):
        key = order[i]
        out: dict[int, object] = {}

        def add(t: int, guard) -> None:
            if guard != bdd.false:
                out[t] = out[t] | guard if t in out else guard

        if key in (_ACCEPT, _DEAD):
            add(sid(_DEAD), bdd.true)
        else:
            q, done = (task.initial, False) if key == _START else key
            for q2, g in task.edges[q]:
                add(sid((q2, done or q2 in task.accepting)), g & inside)
            add(sid(_ACCEPT if met(key) else _DEAD), leave)
            add(sid(_DEAD), elsewhere)
        edges.append(tuple(sorted(out.items())))
        i += 1
    if exit_to is not None:
        accepting = frozenset(n for n, key in enumerate(order) if key == _ACCEPT)
    else:
        accepting = frozenset(n for n, key in enumerate(order) if met(key))
    atoms = {context_atom(context)} | ({context_atom(exit_to)} if exit_to else set())
    return minimize(DFA(tuple(sorted(set(task.atoms) | atoms)), 0, accepting, tuple(edges),
                        local_spec_label(task, context, target, semantics)))


def local_spec_label(task: DFA, context: str, target: str | None, semantics: str) -> str:
    """The label of :func:`local_spec` ``(task, context, target, semantics)``."""
    psi = psi_formula(context, context if target is None else target)
    return f"({task.label}) · {psi} [{semantics}]"

