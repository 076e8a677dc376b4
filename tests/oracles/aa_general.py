"""Brute-force oracle for Emerson–Lei games and assume-admissible synthesis on tiny arenas.

Written from the definitions, sharing no code with :mod:`hrspec.solver`:

* a condition is a nested tuple ``("inf", j)``, ``("fin", j)``, ``("and", [...])``,
  ``("or", [...])``, ``("true",)``, ``("false",)`` over vertex sets ``sets[j]``; a play
  satisfies it according to the set of vertices it visits infinitely often;
* the plays' sets of infinitely visited vertices are exactly the reachable non-trivial
  strongly connected vertex sets, searched exactly by :func:`find_cycle_set`;
* zero-sum regions: Zielonka's algorithm for Muller conditions over *vertex* sets (the
  colours are the vertices themselves), :func:`zero_sum`; :func:`positional_bounds` gives
  the definitional one-sided check by enumerating positional strategies;
* values, dominated moves, help states and ``Φ^adm`` straight from their definitions
  (``G ¬D ∧ (φ ∨ FG L ∨ GF H)``, not simplified), and AA-winning as
  ``Out(σ1) ⊆ Φ_1^adm ∧ (Φ_2^adm ⇒ φ1)`` on the outcome graph of the strategy
  (:func:`check_aa`).

Arenas are plain ``(owner list, successor lists)``.
"""

from __future__ import annotations

import itertools

SYS, ENV = 0, 1


# --------------------------------------------------------------------------- conditions


def holds(cond, sets, inf_vertices) -> bool:
    """Whether a play visiting exactly ``inf_vertices`` infinitely often satisfies ``cond``."""
    tag = cond[0]
    if tag == "inf":
        return bool(sets[cond[1]] & inf_vertices)
    if tag == "fin":
        return not sets[cond[1]] & inf_vertices
    if tag == "true":
        return True
    if tag == "false":
        return False
    if tag == "and":
        return all(holds(c, sets, inf_vertices) for c in cond[1])
    return any(holds(c, sets, inf_vertices) for c in cond[1])


# --------------------------------------------------------------------------- graphs


def _sccs(nodes, succ):
    """Strongly connected components of the graph restricted to ``nodes`` (Tarjan, iterative)."""
    nodes = set(nodes)
    index, low, on, stack, out = {}, {}, set(), [], []
    counter = [0]
    for root in nodes:
        if root in index:
            continue
        work = [(root, iter([w for w in succ(root) if w in nodes]))]
        index[root] = low[root] = counter[0]
        counter[0] += 1
        stack.append(root)
        on.add(root)
        while work:
            v, it = work[-1]
            advanced = False
            for w in it:
                if w not in index:
                    index[w] = low[w] = counter[0]
                    counter[0] += 1
                    stack.append(w)
                    on.add(w)
                    work.append((w, iter([x for x in succ(w) if x in nodes])))
                    advanced = True
                    break
                if w in on:
                    low[v] = min(low[v], index[w])
            if advanced:
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[v])
            if low[v] == index[v]:
                comp = set()
                while True:
                    w = stack.pop()
                    on.discard(w)
                    comp.add(w)
                    if w == v:
                        break
                out.append(comp)
    return out


def reachable(roots, succ):
    seen = set(roots)
    todo = list(seen)
    while todo:
        v = todo.pop()
        for w in succ(v):
            if w not in seen:
                seen.add(w)
                todo.append(w)
    return seen


def find_cycle_set(nodes, succ, key, pred):
    """A non-trivial strongly connected subset ``U`` of ``nodes`` with ``pred(key(U))``, or None.

    ``key`` maps a set of nodes to what ``pred`` judges (e.g. the arena vertices they
    project to).  Exact: a witness either has the key of its SCC or misses one key element.
    """
    for comp in _sccs(nodes, succ):
        if len(comp) == 1:
            (v,) = comp
            if v not in succ(v):
                continue
        k = key(comp)
        if pred(k):
            return comp
        for x in set(k):
            sub = {u for u in comp if x not in key({u})}
            found = find_cycle_set(sub, succ, key, pred)
            if found is not None:
                return found
    return None


# --------------------------------------------------------------------------- zero-sum


def _attr(succ, owner, alive, player, target):
    attr = set(target)
    changed = True
    while changed:
        changed = False
        for v in alive - attr:
            out = [w for w in succ[v] if w in alive]
            if (owner[v] == player and any(w in attr for w in out)) or \
               (owner[v] != player and all(w in attr for w in out)):
                attr.add(v)
                changed = True
    return attr


def _muller(succ, owner, alive, win0):
    """``(W0, W1)`` of the Muller game on ``alive`` where player 0 wins iff ``win0(inf set)``."""
    if not alive:
        return set(), set()
    p = 0 if win0(frozenset(alive)) else 1
    items = sorted(alive)
    children = []
    for size in range(len(items) - 1, 0, -1):
        for sub in itertools.combinations(items, size):
            d = frozenset(sub)
            if (0 if win0(d) else 1) != p and not any(d < c for c in children):
                children.append(d)
    game, lost = set(alive), set()
    progress = True
    while progress and game:
        progress = False
        for d in children:
            x = _attr(succ, owner, game, p, game - d)
            w = _muller(succ, owner, game - x, win0)[1 - p]
            if w:
                b = _attr(succ, owner, game, 1 - p, w)
                lost |= b
                game -= b
                progress = True
                break
    return (game, lost) if p == 0 else (lost, game)


def zero_sum(owner, succ, win0):
    """Player 0's winning region (a set) when player 0 wins the plays with ``win0(inf set)``."""
    return _muller(succ, owner, set(range(len(owner))), win0)[0]


def cooperative(owner, succ, win):
    """Vertices from which some play satisfies ``win(inf set)``."""
    n = len(owner)
    return {v for v in range(n)
            if find_cycle_set(reachable([v], lambda x: succ[x]), lambda x: succ[x],
                              lambda s: frozenset(s), win) is not None}


def positional_bounds(owner, succ, win0, max_strategies=512):
    """``(surely 0, surely 1)``: vertices won by a positional strategy of player 0 (every
    outcome satisfies ``win0``), resp. of player 1; None when there are too many."""
    n = len(owner)
    res = []
    for p in (0, 1):
        mine = [v for v in range(n) if owner[v] == p]
        combos = 1
        for v in mine:
            combos *= len(succ[v])
        if combos > max_strategies:
            return None
        won = set()
        for choice in itertools.product(*(succ[v] for v in mine)):
            pick = dict(zip(mine, choice))
            out = [[pick[v]] if v in pick else succ[v] for v in range(n)]
            for v in range(n):
                if v in won:
                    continue
                reach = reachable([v], lambda x: out[x])
                bad = find_cycle_set(reach, lambda x: out[x], frozenset,
                                     (lambda s: not win0(s)) if p == 0 else win0)
                if bad is None:
                    won.add(v)
        res.append(won)
    return res[0], res[1]


# --------------------------------------------------------------------------- admissibility


class Adm:
    """Values and admissibility data of one player, from the definitions."""

    def __init__(self, owner, succ, player, win):
        n = len(owner)
        self.player = player
        w0 = zero_sum(owner, succ, win if player == 0 else (lambda s: not win(s)))
        alone = w0 if player == 0 else set(range(n)) - w0
        coop = cooperative(owner, succ, win)
        self.value = [1 if v in alone else 0 if v in coop else -1 for v in range(n)]
        val = self.value
        self.dominated = {(s, t) for s in range(n) if owner[s] == player for t in succ[s]
                          if val[t] < val[s]}
        self.help = {s for s in range(n) if owner[s] != player and val[s] == 0
                     and len({t for t in succ[s] if val[t] >= 0}) >= 2}
        self.losing = {v for v in range(n) if val[v] < 0}


def admissible_outcome(adm, win, inf_vertices, took_dominated) -> bool:
    """``Φ^adm = G ¬D ∧ (φ ∨ FG L ∨ GF H)`` of a play, given whether it took a move of ``D``."""
    return (not took_dominated) and (win(inf_vertices) or inf_vertices <= adm.losing
                                     or bool(inf_vertices & adm.help))


def check_aa(owner, succ, win1, win2, strategy, start, adm1=None, adm2=None):
    """Whether ``strategy`` (``start(v)``, ``advance(m, w)``, ``choose(m)``) is AA-winning from
    ``start``: it never takes a dominated move, and every outcome satisfies
    ``Φ_1^adm ∧ (Φ_2^adm ⇒ φ1)``.  Returns ``(ok, reason)``."""
    adm1 = adm1 or Adm(owner, succ, SYS, win1)
    adm2 = adm2 or Adm(owner, succ, ENV, win2)
    root = (start, strategy.start(start), 0)
    nodes, edges, todo = {root}, {}, [root]
    while todo:
        node = todo.pop()
        v, m, flag = node
        if owner[v] == SYS:
            w = strategy.choose(m)
            if w is None or w not in succ[v]:
                return False, f"no (valid) move at {node}: {w!r}"
            if (v, w) in adm1.dominated:
                return False, f"dominated move {v} -> {w}"
            moves = [w]
        else:
            moves = succ[v]
        out = []
        for w in moves:
            f2 = 1 if flag or (v, w) in adm2.dominated else 0
            nxt = (w, strategy.advance(m, w), f2)
            out.append(nxt)
            if nxt not in nodes:
                nodes.add(nxt)
                todo.append(nxt)
        edges[node] = out

    def bad(key):
        inf, flag = key
        phi1 = win1(inf)
        ok1 = admissible_outcome(adm1, win1, inf, False)
        ok2 = admissible_outcome(adm2, win2, inf, bool(flag))
        return not (ok1 and (not ok2 or phi1))

    # the flag never decreases, so a strongly connected set has one flag
    witness = _find_bad(nodes, edges, bad)
    if witness is not None:
        return False, f"an outcome visits {sorted(witness[0])} forever (flag {witness[1]}) and violates Ω"
    return True, ""


def _find_bad(nodes, edges, bad):
    for flag in (0, 1):
        part = {u for u in nodes if u[2] == flag}
        comp = find_cycle_set(part, lambda x: edges[x], lambda us: frozenset(u[0] for u in us),
                              lambda inf: bad((inf, flag)))
        if comp is not None:
            return frozenset(u[0] for u in comp), flag
    return None


class Positional:
    """A strategy positional on (vertex, flag): ``table[(v, flag)]``; the flag records
    that the environment took a dominated move."""

    def __init__(self, owner, table, env_dominated):
        self.owner, self.table, self.dom = owner, table, env_dominated

    def start(self, v):
        return (v, 0)

    def advance(self, m, w):
        v, f = m
        return (w, 1 if f or (self.owner[v] == ENV and (v, w) in self.dom) else 0)

    def choose(self, m):
        return self.table.get(m)


def brute_force_aa(owner, succ, win1, win2, start, max_strategies=4096):
    """An AA-winning strategy from ``start`` positional on (vertex, flag), or None; the
    string ``"too many"`` when the class is larger than ``max_strategies``."""
    adm1, adm2 = Adm(owner, succ, SYS, win1), Adm(owner, succ, ENV, win2)
    keys, options = [], []
    for v in range(len(owner)):
        if owner[v] != SYS:
            continue
        opts = [w for w in succ[v] if (v, w) not in adm1.dominated]
        for f in (0, 1):
            keys.append((v, f))
            options.append(opts)
    total = 1
    for o in options:
        total *= len(o)
    if total > max_strategies:
        return "too many"
    for combo in itertools.product(*options):
        strat = Positional(owner, dict(zip(keys, combo)), adm2.dominated)
        if check_aa(owner, succ, win1, win2, strat, start, adm1, adm2)[0]:
            return strat
    return None
