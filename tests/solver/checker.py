"""Independent checker of assume-admissible strategies, written from the definitions.

Shares no code with :mod:`hrspec.solver` or :mod:`hrspec.games.product`: it builds its own
product (arena × task DFA × assumption DBAs, no counter) by plain exploration, computes
values with its own naive fixpoints (attractor by iteration, generalised Büchi by the
nested fixpoint ``νZ. ∩_k μY. (B_k ∩ CPre(Z)) ∪ CPre(Y)``, cooperative values by
networkx SCCs), and analyses the graph of the outcomes of the strategy under test with
networkx SCCs.  The strategy is only used through ``start`` / ``advance`` / ``choose``.

Conventions (docs/design.md, "Assume-admissible synthesis"): the letters are the labels of every visited vertex,
starting with the initial vertex's; a finite-word task (DFA) holds once the DFA has
accepted a non-empty prefix; an infinite-word task (DBA, ``kind == "dba"``) holds when
the DBA's run visits an accepting state infinitely often (the checker's ``b1``: nodes whose
DBA state accepts); an exit ends the play, the task holds there iff its automaton is in an
accepting state, and the assumption counts as satisfied.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import networkx as nx

SYS, ENV = 0, 1


@dataclass
class CheckerProduct:
    nodes: list = field(default_factory=list)         # (v, q, ps)
    succ: dict = field(default_factory=dict)          # node -> list of nodes
    done: set = field(default_factory=set)            # the task holds for good
    b1: set = field(default_factory=set)              # the task's Büchi set
    exits: set = field(default_factory=set)
    buchi: list = field(default_factory=list)         # per DBA: set of nodes
    owner: dict = field(default_factory=dict)


def letter(arena, v):
    return arena.labels[v]


def infinite(task) -> bool:
    return getattr(task, "kind", "dfa") == "dba"


def start_node(arena, dfa, dbas, v):
    lab = letter(arena, v)
    q = dfa.step(dfa.initial, lab)
    ps = tuple(a.step(a.initial, lab) for a in dbas)
    return (v, q, ps)


def next_node(arena, dfa, dbas, node, w):
    v, q, ps = node
    lab = letter(arena, w)
    q2 = q if q in dfa.accepting and not infinite(dfa) else dfa.step(q, lab)
    return (w, q2, tuple(a.step(p, lab) for a, p in zip(dbas, ps)))


def build(arena, dfa, dbas, starts, exits) -> CheckerProduct:
    cp = CheckerProduct()
    todo = list(dict.fromkeys(starts))
    seen = set(todo)
    while todo:
        node = todo.pop()
        cp.nodes.append(node)
        v, q, ps = node
        cp.owner[node] = arena.owner[v]
        if q in dfa.accepting:
            cp.b1.add(node)
            if not infinite(dfa) or v in exits:
                cp.done.add(node)
        if v in exits:
            cp.exits.add(node)
            cp.succ[node] = [node]
            continue
        out = []
        for w in arena.successors(v):
            n2 = next_node(arena, dfa, dbas, node, w)
            out.append(n2)
            if n2 not in seen:
                seen.add(n2)
                todo.append(n2)
        cp.succ[node] = out
    for i, a in enumerate(dbas):
        cp.buchi.append({n for n in cp.nodes if n[2][i] in a.accepting} | cp.exits)
    return cp


def cpre(cp, player, target):
    out = set()
    for n in cp.nodes:
        ss = cp.succ[n]
        if cp.owner[n] == player:
            if any(s in target for s in ss):
                out.add(n)
        elif all(s in target for s in ss):
            out.add(n)
    return out


def attractor(cp, player, target):
    cur = set(target)
    while True:
        new = cur | cpre(cp, player, cur)
        if new == cur:
            return cur
        cur = new


def gen_buchi_win(cp, player, sets):
    z = set(cp.nodes)
    while True:
        znew = set(cp.nodes)
        cz = cpre(cp, player, z)
        for b in sets:
            znew &= attractor(cp, player, set(b) & cz)
        if znew == z:
            return z
        z = znew


def cooperative_gen_buchi(cp, sets):
    g = nx.DiGraph()
    g.add_nodes_from(cp.nodes)
    for n in cp.nodes:
        for s in cp.succ[n]:
            g.add_edge(n, s)
    good = set()
    for comp in nx.strongly_connected_components(g):
        nontrivial = len(comp) > 1 or any(n in cp.succ[n] for n in comp)
        if nontrivial and all(comp & set(b) for b in sets):
            good |= comp
    out = set(good)
    rev = g.reverse(copy=False)
    for n in good:
        out |= nx.descendants(rev, n)
    return out


def values(cp, win, coop):
    return {n: (1 if n in win else 0 if n in coop else -1) for n in cp.nodes}


@dataclass
class Values:
    v1: dict
    v2: dict
    l1: set
    l2: set
    h1: set
    h2: set


def compute_values(cp, has_assumption: bool, buchi_task: bool = False) -> Values:
    if buchi_task:
        v1 = values(cp, gen_buchi_win(cp, SYS, [cp.b1]), cooperative_gen_buchi(cp, [cp.b1]))
    else:
        done = cp.done
        w1 = attractor(cp, SYS, done)
        rev = {n: [] for n in cp.nodes}
        for n in cp.nodes:
            for s in cp.succ[n]:
                rev[s].append(n)
        c1 = set(done)
        todo = list(done)
        while todo:
            n = todo.pop()
            for m in rev[n]:
                if m not in c1:
                    c1.add(m)
                    todo.append(m)
        v1 = values(cp, w1, c1)
    if has_assumption:
        sets = cp.buchi
        v2 = values(cp, gen_buchi_win(cp, ENV, sets), cooperative_gen_buchi(cp, sets))
    else:
        v2 = {n: 1 for n in cp.nodes}

    def helps(v, player):
        return {n for n in cp.nodes if cp.owner[n] != player and v[n] == 0
                and len({s for s in cp.succ[n] if v[s] >= 0}) >= 2}

    return Values(v1, v2, {n for n in cp.nodes if v1[n] < 0}, {n for n in cp.nodes if v2[n] < 0},
                  helps(v1, SYS), helps(v2, ENV))


def _nontrivial_sccs(nodes, edges):
    g = nx.DiGraph()
    g.add_nodes_from(nodes)
    g.add_edges_from(edges)
    for comp in nx.strongly_connected_components(g):
        if len(comp) > 1 or any(g.has_edge(n, n) for n in comp):
            yield comp


@dataclass
class Report:
    ok: bool
    reason: str = ""
    nodes: int = 0


def outcome_graph(arena, dfa, dbas, cp, strategy, history, exits):
    """Nodes (checker node, memory); edges; failures found while exploring."""
    node = start_node(arena, dfa, dbas, history[0])
    for w in history[1:]:
        node = next_node(arena, dfa, dbas, node, w)
    root = (node, strategy.start(list(history)))
    nodes = {root}
    edges = []
    todo = [root]
    problems = []
    while todo:
        cur = todo.pop()
        n, mem = cur
        if n in cp.done or n in cp.exits:
            continue
        v = n[0]
        if arena.owner[v] == SYS:
            w = strategy.choose(mem)
            if w is None:
                problems.append(("blocks", cur))
                continue
            if w not in arena.successors(v):
                problems.append(("non-edge", cur, w))
                continue
            moves = [w]
        else:
            moves = list(arena.successors(v))
        for w in moves:
            nxt = (next_node(arena, dfa, dbas, n, w), strategy.advance(mem, w))
            edges.append((cur, nxt))
            if nxt not in nodes:
                nodes.add(nxt)
                todo.append(nxt)
    return root, nodes, edges, problems


def check_aa(arena, dfa, dbas, strategy, history, exits=frozenset()) -> Report:
    """(d): never a dominated move; every outcome admissible for the system; every outcome
    with an admissible environment satisfies the task."""
    dbas = list(dbas or [])
    cp = build(arena, dfa, dbas, [start_node(arena, dfa, dbas, history[0])], exits)
    val = compute_values(cp, bool(dbas), infinite(dfa))
    root, nodes, edges, problems = outcome_graph(arena, dfa, dbas, cp, strategy, history, exits)
    if problems:
        return Report(False, f"strategy problem {problems[0][0]} at {problems[0][1]}", len(nodes))
    for (n, _), (n2, _) in edges:
        if arena.owner[n[0]] == SYS and val.v1[n2] < val.v1[n]:
            return Report(False, f"dominated move {n} -> {n2} ({val.v1[n]} -> {val.v1[n2]})", len(nodes))
    # Φ_1^adm on every outcome: no reachable cycle avoiding B1 ∪ L1 ∪ H1 (B1 = done for a DFA).
    bad1 = {x for x in nodes if x[0] not in cp.b1 and x[0] not in cp.exits
            and x[0] not in val.l1 and x[0] not in val.h1}
    for comp in _nontrivial_sccs(bad1, [(a, b) for a, b in edges if a in bad1 and b in bad1]):
        return Report(False, f"outcome not admissible for the system: cycle through {next(iter(comp))}",
                      len(nodes))
    # Φ_2^adm ⇒ φ1: restrict to environment moves that are not dominated.
    adm_edges = [(a, b) for a, b in edges
                 if not (arena.owner[a[0][0]] == ENV and val.v2[b[0]] < val.v2[a[0]])]
    reach = {root}
    adj: dict = {}
    for a, b in adm_edges:
        adj.setdefault(a, []).append(b)
    todo = [root]
    while todo:
        x = todo.pop()
        for y in adj.get(x, []):
            if y not in reach:
                reach.add(y)
                todo.append(y)
    for x in reach:
        if x[0] in cp.exits and x[0] not in cp.done:
            return Report(False, f"admissible environment reaches exit {x[0]} before the task", len(nodes))
    # An outcome that avoids B1 from some point on stays in a cycle of nodes outside B1.
    live = {x for x in reach if x[0] not in cp.b1}
    for comp in _nontrivial_sccs(live, [(a, b) for a, b in adm_edges if a in live and b in live]):
        states = {x[0] for x in comp}
        if (states <= val.l2 or states & val.h2
                or (all(states & b for b in cp.buchi) if dbas else True)):
            return Report(False, f"admissible environment avoids the task forever through {next(iter(comp))}",
                          len(nodes))
    return Report(True, "", len(nodes))


def check_implication(arena, dfa, dbas, strategy, history, exits=frozenset(), *, use_assumption=True
                      ) -> Report:
    """Every outcome satisfies ``ζ ⇒ φ1`` (``φ1`` alone with ``use_assumption=False``)."""
    dbas = list(dbas or [])
    cp = build(arena, dfa, dbas, [start_node(arena, dfa, dbas, history[0])], exits)
    root, nodes, edges, problems = outcome_graph(arena, dfa, dbas, cp, strategy, history, exits)
    if problems:
        return Report(False, f"strategy problem {problems[0][0]} at {problems[0][1]}", len(nodes))
    for x in nodes:
        if x[0] in cp.exits and x[0] not in cp.done:
            return Report(False, f"outcome ends at exit {x[0]} before the task", len(nodes))
    live = {x for x in nodes if x[0] not in cp.b1}
    for comp in _nontrivial_sccs(live, [(a, b) for a, b in edges if a in live and b in live]):
        states = {x[0] for x in comp}
        if not use_assumption or not dbas or all(states & b for b in cp.buchi):
            return Report(False, f"outcome avoids the task forever through {next(iter(comp))}", len(nodes))
    return Report(True, "", len(nodes))


def check_cooperative(arena, dfa, dbas, strategy, history, exits=frozenset()) -> Report:
    """Some outcome of the strategy satisfies the task (the environment cooperating): it
    reaches ``done``, or (infinite-word task) a cycle of outcomes through ``b1``.  Where the
    strategy has no move the outcome just stops."""
    dbas = list(dbas or [])
    cp = build(arena, dfa, dbas, [start_node(arena, dfa, dbas, history[0])], exits)
    _, nodes, edges, problems = outcome_graph(arena, dfa, dbas, cp, strategy, history, exits)
    bad = [p for p in problems if p[0] != "blocks"]
    if bad:
        return Report(False, f"strategy problem {bad[0][0]} at {bad[0][1]}", len(nodes))
    if any(x[0] in cp.done for x in nodes):
        return Report(True, "", len(nodes))
    if infinite(dfa):
        for comp in _nontrivial_sccs(nodes, edges):
            if any(x[0] in cp.b1 for x in comp):
                return Report(True, "", len(nodes))
    return Report(False, "no outcome satisfies the task", len(nodes))
