"""Minimisation of shared diagrams (:func:`hrspec.automata.diagram.minimize_diagram`, its
Python path) against an explicit oracle: Moore classes over every letter, the canonical
numbering by least letters, and the canonical diagram of each state's transition function
built from its truth table; on random diagrams (levels sorted or not, small and large
enough for every kind of refinement round) and on products."""

from __future__ import annotations

import random
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hrspec.automata import diagram as D
from tests.oracles.minimality import moore_classes

SETTINGS = settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
ATOMS = ("a", "b", "c", "d")


def random_diagram(rng: random.Random, atoms: tuple[str, ...], n: int, kinds: int) -> D.Diagram:
    """A random diagram with ``n`` states; the states of one kind (``q % kinds``) share a
    shape whose leaves are kinds, each leaf a random state of that kind (states of a kind
    then often merge); some states are sinks."""
    table = D.NodeTable()
    kinds = min(kinds, n)
    members = [list(range(k, n, kinds)) for k in range(kinds)]

    def shape(level: int, stop: float) -> Any:
        if level == len(atoms) or rng.random() < stop:
            return rng.randrange(kinds)
        return (shape(level + 1, stop + 0.25), shape(level + 1, stop + 0.3))

    def build(s: Any, level: int) -> int:
        if isinstance(s, int):
            return ~rng.choice(members[s])
        return table.mk(level, build(s[0], level + 1), build(s[1], level + 1))

    shapes = [shape(0, 0.0) for _ in range(kinds)]
    roots = [~q if rng.random() < 0.1 else build(shapes[q % kinds], 0) for q in range(n)]
    return D.Diagram(atoms, tuple(table.nodes), tuple(roots))


def letters(order: tuple[str, ...]) -> list[frozenset[str]]:
    """Every letter, least first: as a binary number, ``order[0]`` the most significant."""
    m = len(order)
    return [frozenset(order[i] for i in range(m) if x >> (m - 1 - i) & 1) for x in range(2 ** m)]


def oracle(d: D.Diagram, initial: int, acc: list[bool], merge: bool, order: tuple[str, ...]):
    """The minimal (``merge``) or reachable automaton of ``d``, numbered breadth-first with
    new targets by least letter over ``order``, as (nodes, roots, accepting) of its
    canonical diagram: each state's function reduced and shared, nodes numbered in
    post-order, low child first, from the roots in order."""
    ls = letters(order)
    seen, todo = {initial}, [initial]
    while todo:
        q = todo.pop()
        for x in ls:
            t = d.step(q, x)
            if t not in seen:
                seen.add(t)
                todo.append(t)
    reach = sorted(seen)
    if merge:
        local = {q: i for i, q in enumerate(reach)}
        cls = moore_classes(len(reach), lambda i, x: local[d.step(reach[i], x)],
                            lambda i: acc[reach[i]], ls)
        cls_of = {q: cls[local[q]] for q in reach}
    else:
        cls_of = {q: q for q in reach}
    rep = {}
    for q in reach:
        rep.setdefault(cls_of[q], q)
    num = {cls_of[initial]: 0}
    seq = [cls_of[initial]]
    for c in seq:
        for x in ls:
            t = cls_of[d.step(rep[c], x)]
            if t not in num:
                num[t] = len(seq)
                seq.append(t)
    levels = d.atoms
    nodes: list[tuple[int, int, int]] = []
    index: dict[tuple[int, tuple[int, ...]], int] = {}

    def build(level: int, tt: tuple[int, ...]) -> int:
        while len(set(tt)) > 1 and tt[: len(tt) // 2] == tt[len(tt) // 2:]:
            level, tt = level + 1, tt[: len(tt) // 2]
        if len(set(tt)) == 1:
            return ~tt[0]
        if (level, tt) not in index:
            lo = build(level + 1, tt[: len(tt) // 2])
            hi = build(level + 1, tt[len(tt) // 2:])
            index[(level, tt)] = len(nodes)
            nodes.append((level, lo, hi))
        return index[(level, tt)]

    roots = []
    for c in seq:
        tt = tuple(num[cls_of[d.step(rep[c], x)]] for x in letters(levels))
        roots.append(build(0, tt))
    return tuple(nodes), tuple(roots), frozenset(i for i, c in enumerate(seq) if acc[rep[c]])


def check(d: D.Diagram, initial: int, acc: list[bool], merge: bool, canonical: bool,
          numbered: bool = False) -> None:
    got, final = D._minimize_py(d, initial, acc.__getitem__, merge, canonical, numbered)
    order = tuple(sorted(d.atoms)) if canonical else d.atoms
    assert (got.nodes, got.roots, final) == oracle(d, initial, acc, merge, order)
    assert got.atoms == d.atoms
    D.Diagram(got.atoms, got.nodes, got.roots)  # a valid (reduced, hash-consed) diagram


@SETTINGS
@given(st.integers(0, 2 ** 32), st.integers(1, 40), st.integers(1, 6),
       st.permutations(ATOMS), st.booleans(), st.booleans())
def test_minimisation_is_the_explicit_one(seed, n, kinds, order, merge, canonical):
    rng = random.Random(seed)
    d = random_diagram(rng, tuple(order), n, kinds)
    acc = [rng.random() < 0.5 if rng.random() < 0.2 else (q % kinds) % 2 == 0 for q in range(n)]
    check(d, rng.randrange(n), acc, merge, canonical)


@SETTINGS
@given(st.integers(0, 2 ** 32), st.integers(1, 25), st.permutations(ATOMS[:3]),
       st.booleans())
def test_minimisation_without_recursion_is_the_same(seed, n, order, canonical):
    rng = random.Random(seed)
    d = random_diagram(rng, tuple(order), n, 3)
    acc = [rng.random() < 0.5 for _ in range(n)]
    want = D._minimize_py(d, 0, acc.__getitem__, True, canonical)
    saved = D._RECURSIVE_MAX_LEVELS
    D._RECURSIVE_MAX_LEVELS = 0  # diagrams of more levels take the walk without recursion
    try:
        assert D._minimize_py(d, 0, acc.__getitem__, True, canonical) == want
    finally:
        D._RECURSIVE_MAX_LEVELS = saved


def chain(n: int, copies: int, atoms: tuple[str, ...]) -> tuple[D.Diagram, list[bool]]:
    """``copies`` chains of ``n`` states (state ``c * n + i`` steps to ``c * n + i + 1`` on
    ``a``, else to the rejecting sink ``copies * n``), all reachable from the first chain's
    head (its last state steps into the next chain on ``b``); only the chains' last states
    accept: the copies merge, one state per refinement round."""
    table = D.NodeTable()
    sink = copies * n
    roots = []
    for c in range(copies):
        for i in range(n):
            q = c * n + i
            nxt = q + 1 if i + 1 < n else sink
            if i + 1 == n and c + 1 < copies:
                roots.append(table.mk(0, table.mk(1, ~sink, ~((c + 1) * n)), ~nxt))
            else:
                roots.append(table.mk(0, ~sink, ~nxt))
    roots.append(~sink)
    acc = [q % n == n - 1 and q < sink for q in range(sink + 1)]
    return D.Diagram(atoms, tuple(table.nodes), tuple(roots)), acc


@pytest.mark.parametrize("n,copies", [(5, 3), (130, 2), (300, 1)])
@pytest.mark.parametrize("canonical", [True, False])
def test_long_chains_of_splits(n, copies, canonical):
    d, acc = chain(n, copies, ("b", "a") if canonical else ("a", "b"))
    check(d, 0, acc, True, canonical)


def random_operands(seed: int, n: int, m: int, order: tuple[str, ...]):
    """Two random diagrams with ``n`` and ``m`` states over atoms ``abc`` and ``bcd`` (in
    ``order``) and random accepting sets: ``(a, accepting of a, b, accepting of b)``."""
    rng = random.Random(seed)
    a = random_diagram(rng, tuple(x for x in order if x in "abc"), n, 3)
    b = random_diagram(rng, tuple(x for x in order if x in "bcd"), m, 2)
    acc_a = frozenset(q for q in range(n) if rng.random() < 0.5)
    acc_b = frozenset(q for q in range(m) if rng.random() < 0.5)
    return a, acc_a, b, acc_b


@SETTINGS
@given(st.integers(0, 2 ** 32), st.integers(1, 12), st.integers(1, 12),
       st.permutations(ATOMS), st.sampled_from(("and", "or", "xor")))
def test_minimised_products_are_the_explicit_ones(seed, n, m, order, op):
    a, acc_a, b, acc_b = random_operands(seed, n, m, order)
    atoms, b2 = D._product_levels(a, b, order)
    d, acc = D._product_pruned_py(a, acc_a, b2, acc_b, op, atoms, 10 ** 6)
    for canonical in (True, False):  # a product is numbered as its own minimisation
        for numbered in (True, False):
            check(d, 0, acc, True, canonical, numbered)
            check(d, 0, acc, False, canonical, numbered)


def accepts(d: D.Diagram, acc, word) -> bool:
    q = 0
    for letter in word:
        q = d.step(q, letter)
    return q in acc


@SETTINGS
@given(st.integers(0, 2 ** 32), st.integers(1, 8), st.integers(1, 8),
       st.permutations(ATOMS), st.sampled_from(("and", "or", "xor")))
def test_products_without_recursion_are_the_same(seed, n, m, order, op):
    a, acc_a, b, acc_b = random_operands(seed, n, m, order)
    atoms, b2 = D._product_levels(a, b, order)
    want = D._product_pruned_py(a, acc_a, b2, acc_b, op, atoms, 10 ** 6)
    saved = D._RECURSIVE_MAX_LEVELS
    D._RECURSIVE_MAX_LEVELS = 0  # products of more levels take the walk without recursion
    try:
        assert D._product_pruned_py(a, acc_a, b2, acc_b, op, atoms, 10 ** 6) == want
    finally:
        D._RECURSIVE_MAX_LEVELS = saved
    d, acc = want
    final = {q for q, x in enumerate(acc) if x}
    f = {"and": bool.__and__, "or": bool.__or__, "xor": bool.__xor__}[op]
    ls = letters(tuple(sorted(order)))
    for word in [()] + [(x,) for x in ls] + [(x, y) for x in ls for y in ls]:
        assert accepts(d, final, word) == f(accepts(a, acc_a, word), accepts(b, acc_b, word))
