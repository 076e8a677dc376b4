"""``solve_assume_admissible(merge=True)``: equivalent arena vertices are one product vertex.

Arena vertices with the same owner, the same read flag and the same successor list, whose
letters leave every automaton in the same states, are one product vertex
(``ProductGame.merged``); ``moves`` keeps every source vertex and
``ProductGame.entered(p, q)`` names the one a move enters.  The claim: the solution is the
same as without merging, for every concept, with and without ``prune_done``.

Checked here, on random games where merging actually happens ("world-shaped" games: an
environment vertex ``(x, y)`` per door state ``x`` and pose ``y``, all ``(·, y)`` leading to
the same system vertices, door states that differ in atoms no automaton reads or that the
automata forget at once), and on the generic random games of the other solver tests:

(a) same realizability; the same (empty) reason when realizable, non-empty reasons both
    when not (their texts may name different representatives);
(b) the merged product is a quotient of the unmerged one: walking both products along the
    same source moves pairs every reachable unmerged vertex with exactly one merged vertex,
    of the same meaning (automaton states, counter, owner, done/goal/tail/stopped, a base
    vertex with the same owner and successors), the same values, help states, dominated
    moves and winning status for both copy bits;
(c) ``moves[p]`` has every source successor of ``base[p]`` and ``entered(p, q)`` inverts it;
    every strategy-table entry is a legal move;
(d) random plays (random environment, the merged strategy or a random move for the system):
    every move the merged strategy chooses is a successor of the *actual* current vertex,
    both memories mean the same state and agree on the winning region and on blocking;
(e) merged strategies pass the independent checker of :mod:`tests.solver.checker`.
End to end: missions on the reference spec and a generated building give the same
verdicts with the world's merged local solves as with ``merge=False``.
"""

from __future__ import annotations

import pytest
import dataclasses
import random
import warnings
from collections import Counter

from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from hrspec.games.arena import Arena
from hrspec.grammar.formula import parse_formula
from hrspec.solver.assume_admissible import CONCEPTS, Memory, solve_assume_admissible
from hrspec.translators.ltl2dba import ltl_to_dba
from tests.solver import automata as AU
from tests.solver import checker as CK
from tests.solver.strategies import LIVE_ASSUMPTIONS, arenas, assumptions, buchi_tasks, door_game, door_games, histories, tasks

SYS, ENV = 0, 1
DOOR_ATOMS = ("e", "e1", "e2")
NOISE = "n"  # a door atom no automaton below reads
POSE_ATOMS = ("g", "a", "b")
GF_E_OR_E1 = ltl_to_dba(parse_formula("G F (e | e1)", logic="ltl"))
GF_E_AND_E2 = ltl_to_dba(parse_formula("G F e & G F e2", logic="ltl"))
MORE_ASSUMPTIONS = ([GF_E_OR_E1], [GF_E_AND_E2], [AU.dba_gf("e"), GF_E_OR_E1])


# --------------------------------------------------------------------------- generators


def _world_game(pick):
    """A world-shaped game: poses ``y`` (labelled with pose atoms), door states ``x``
    (subsets of ``e, e1, e2`` and the unread ``n``).  Environment vertex ``E(x, y)``
    (label ``x | lab(y)``) picks the next door state among ``allowed(y)``: its successors
    ``S(x', y)`` do not depend on ``x``, so ``E(x1, y)`` and ``E(x2, y)`` merge whenever the
    automata end up in the same states.  System vertex ``S(x, y)`` (same label) stays
    (``E(x, y)``) or moves to an adjacent pose, some passages only when ``e`` is in ``x``.
    Sometimes a lock pose (the doors stay shut there for good) and an exit pose.
    ``pick(lo, hi)`` draws an integer in [lo, hi]."""
    xs: list[frozenset] = []
    for _ in range(pick(1, 3)):
        x = frozenset(a for a in DOOR_ATOMS if pick(0, 1))
        for y in ((x, x | {NOISE}) if pick(0, 1) else (x,)):
            if y not in xs:
                xs.append(y)
    for extra in (frozenset({NOISE}), frozenset({"e"})):
        if len(xs) < 2 and extra not in xs:
            xs.append(extra)
    lock = pick(0, 3) == 0
    if lock and frozenset() not in xs:
        xs.append(frozenset())
    ny = pick(2, 4)
    poses = ny + (1 if lock else 0)
    nx = len(xs)
    plab = [frozenset(a for a in POSE_ATOMS if pick(0, 2) == 0) for _ in range(ny)]
    allowed = []
    for _ in range(ny):
        al = [i for i in range(nx) if pick(0, 2) > 0]
        allowed.append(al or [pick(0, nx - 1)])
    adj = []  # pose -> [(pose, gated)]
    for y in range(ny):
        adj.append([(y2, pick(0, 2) == 0) for y2 in range(ny) if y2 != y and pick(0, 1)])
    if lock:
        plab.append(frozenset())
        allowed.append([xs.index(frozenset())])
        adj.append([])
        adj[pick(0, ny - 1)].append((ny, False))
    exit_pose = pick(1, ny - 1) if pick(0, 2) == 0 else None

    def env(i, y):
        return 2 * (y * nx + i)

    owners, labels, names, succs = [], [], [], []
    for y in range(poses):
        for i, x in enumerate(xs):
            lab = x | plab[y]
            owners += [ENV, SYS]
            labels += [lab, lab]
            tag = "".join(sorted(x)) or "-"
            names += [f"E{tag}@{y}", f"S{tag}@{y}"]
            succs.append(sorted(env(j, y) + 1 for j in allowed[y]))
            out = {env(i, y)} | {env(i, y2) for y2, gated in adj[y] if not gated or "e" in x}
            succs.append(sorted(out))
    off, tgt = [0], []
    for s in succs:
        tgt.extend(s)
        off.append(len(tgt))
    arena = Arena.from_csr(owners, off, tgt, names, labels)
    exits = frozenset(env(i, exit_pose) for i in range(nx)) if exit_pose is not None else frozenset()
    return arena, exits


@st.composite
def world_games(draw):
    return _world_game(lambda lo, hi: draw(st.integers(lo, hi)))


def _random_world_game(rng):
    return _world_game(rng.randint)


def _with_twins(arena, exits, pick):
    """``arena`` with 1-2 vertices copied: a twin has the original's owner and successors
    and its label plus the unread atom ``n``; each predecessor keeps the original, takes the
    twin instead, or gets both (siblings that a merge would make one successor)."""
    n = arena.num_vertices
    owners = list(arena.owner)
    labels = list(arena.labels)
    succs = [list(arena.successors(v)) for v in range(n)]
    for _ in range(pick(1, 2)):
        v = pick(0, len(owners) - 1)
        if v in exits:
            continue
        t = len(owners)
        owners.append(owners[v])
        labels.append(labels[v] | {NOISE})
        succs.append(list(succs[v]))
        for u in range(t):
            if v in succs[u]:
                mode = pick(0, 3)
                if mode in (1, 2):
                    succs[u] = [t if w == v else w for w in succs[u]]
                elif mode == 3:
                    succs[u] = succs[u] + [t]
    off, tgt = [0], []
    for sc in succs:
        tgt.extend(sorted(set(sc)))
        off.append(len(tgt))
    return Arena.from_csr(owners, off, tgt, [f"v{i}" for i in range(len(owners))], labels), exits


@st.composite
def twin_games(draw):
    arena, exits = draw(st.one_of(arenas(), door_games()))
    return _with_twins(arena, exits, lambda lo, hi: draw(st.integers(lo, hi)))


games = st.one_of(world_games(), world_games(), world_games(), door_games(), arenas(),
                  twin_games(), twin_games())
any_tasks = st.one_of(tasks(), tasks(), buchi_tasks())
any_assumptions = st.one_of(assumptions(), st.sampled_from(LIVE_ASSUMPTIONS),
                            st.sampled_from(MORE_ASSUMPTIONS))


# --------------------------------------------------------------------------- comparisons


def _read_flags(arena, read):
    if read == "all":
        return [True] * arena.num_vertices
    return [arena.owner[v] == (ENV if read == "env" else SYS) for v in range(arena.num_vertices)]


def _read_exits(arena, exits, read, in_hypothesis=True):
    """The exits, read or not (an unread exit once merged with its own tail:
    :func:`test_unread_exit_keeps_its_tail`)."""
    return frozenset(exits)


def _equivalent(arena, exits, flags, v, w):
    """Source vertices that a merged product may represent by one another."""
    return v == w or (arena.owner[v] == arena.owner[w] and flags[v] == flags[w]
                      and (v in exits) == (w in exits) and v not in exits
                      and list(arena.successors(v)) == list(arena.successors(w)))


def _solve(arena, task, dbas, concept, exits, read, prune, merge, initial=0, blocking=True):
    return solve_assume_admissible(arena, task, dbas, concept=concept, initial=initial, exits=exits, read=read,
                 blocking=blocking, prune_done=prune, merge=merge)


def _flag(mask, p):
    return bool(mask) and bool(mask[p])


def _check_moves(sol, arena, exits):
    """(c): ``moves`` / ``entered`` / the strategy tables of a (merged) solution."""
    g = sol.game
    for p in range(g.num_vertices):
        mv = g.moves[p]
        if not mv:
            assert g.tail[p] or _flag(g.stopped, p), (p, "no moves outside tails and stopped")
            continue
        b = g.base[p]
        succ_p = set(g.arena.successors(p))
        assert set(mv.values()) == succ_p, (p, "moves and product successors differ")
        if b in exits:
            assert set(mv) == {b}  # the exit's move into its tail
        else:
            assert sorted(mv) == sorted(arena.successors(b)), (p, "moves miss source successors")
        for q in succ_p:
            w = g.entered(p, q)
            assert mv[w] == q, (p, q, w, "entered does not invert moves")
    for (p, c), w in sol.strategy.table.items():
        if not g.moves[p]:  # a tail's or a stopped vertex's loop: the strategy says nothing
            assert sol.strategy.choose(Memory(p, c)) is None, (p, c, w)
            continue
        assert w in g.moves[p], (p, w, "strategy table entry is not a move")
    for m, w in sol.env_strategy.items():
        if g.moves[m.vertex]:  # (a tail's loop enters its exit again)
            assert w in g.moves[m.vertex], (m, w, "environment strategy entry is not a move")


def _pair_products(um, mm, arena, exits, flags, concept):
    """(b): walk both products along the same source moves; every reachable unmerged vertex
    pairs with one merged vertex of the same meaning and the same solution data."""
    gu, gm = um.game, mm.game
    assert set(gu.initial) == set(gm.initial)
    pairs: dict[int, int] = {}
    todo = []

    def add(pu, pm):
        if pu in pairs:
            assert pairs[pu] == pm, (pu, pairs[pu], pm, "one vertex, two merged images")
        else:
            pairs[pu] = pm
            todo.append((pu, pm))

    for v, pu in gu.initial.items():
        add(pu, gm.initial[v])
    edges = []
    while todo:
        pu, pm = todo.pop()
        mu, mv = gu.moves[pu], gm.moves[pm]
        if not mu:
            assert not mv, (pu, pm)
            for qu in gu.arena.successors(pu):
                qm = [q for q in gm.arena.successors(pm) if gm.counter[q] == gu.counter[qu]]
                assert len(qm) == 1, (pu, pm, qu, qm)
                add(qu, qm[0])
            continue
        assert set(mu) == set(mv), (pu, pm, "different source moves")
        for w in mu:
            add(mu[w], mv[w])
            edges.append(((pu, mu[w]), (pm, mv[w])))
    copies = (0, 1) if concept == "aa" else (0,)
    su, sm = um.sys_adm, mm.sys_adm
    eu, em = um.env_adm, mm.env_adm
    assert (eu is None) == (em is None)
    for pu, pm in pairs.items():
        key = (pu, pm, arena.names[gu.base[pu]], arena.names[gm.base[pm]])
        assert gu.arena.owner[pu] == gm.arena.owner[pm], key
        assert gu.task_state[pu] == gm.task_state[pm], key
        assert [s[pu] for s in gu.assumption_states] == [s[pm] for s in gm.assumption_states], key
        assert gu.counter[pu] == gm.counter[pm], key
        for name in ("done", "goal", "tail", "accept"):
            assert getattr(gu, name)[pu] == getattr(gm, name)[pm], (key, name)
        assert _flag(gu.stopped, pu) == _flag(gm.stopped, pm), key
        if gu.tail[pu]:
            assert gu.base[pu] == gm.base[pm], key
        else:
            assert _equivalent(arena, exits, flags, gu.base[pu], gm.base[pm]), key
        assert su.value[pu] == sm.value[pm], (key, "system value")
        assert (pu in su.help) == (pm in sm.help), (key, "system help state")
        if eu is not None:
            assert eu.value[pu] == em.value[pm], (key, "environment value")
            assert (pu in eu.help) == (pm in em.help), (key, "environment help state")
        for c in copies:
            assert (Memory(pu, c) in um.env_region) == (Memory(pm, c) in mm.env_region), (key, c)
    for eu_, em_ in edges:
        assert (eu_ in su.dominated) == (em_ in sm.dominated), (eu_, em_, "system domination")
        if eu is not None:
            assert (eu_ in eu.dominated) == (em_ in em.dominated), (eu_, em_, "env domination")
    return pairs


def _same_memory(um, mu, mm, m_m, arena, exits, flags, v):
    gu, gm = um.game, mm.game
    pu, pm = mu.vertex, m_m.vertex
    assert mu.copy == m_m.copy
    assert _flag(gu.stopped, pu) == _flag(gm.stopped, pm)
    if _flag(gu.stopped, pu):
        v = gu.base[pu]  # the memory stays where the task got done (prune_done)
    assert gu.base[pu] == v
    assert gu.tail[pu] == gm.tail[pm] and gu.task_state[pu] == gm.task_state[pm]
    assert [s[pu] for s in gu.assumption_states] == [s[pm] for s in gm.assumption_states]
    assert gu.counter[pu] == gm.counter[pm]
    if not gm.tail[pm]:
        assert _equivalent(arena, exits, flags, v, gm.base[pm]), (v, gm.base[pm])
    assert (mu in um.env_region) == (m_m in mm.env_region), (arena.names[v], "winning status")


def _play(um, mm, arena, exits, flags, rng, history, steps=30):
    """(d): one random play from ``history`` with both solutions' memories side by side."""
    su, sm = um.strategy, mm.strategy
    mu, m_m = su.start(list(history)), sm.start(list(history))
    v = history[-1]
    chosen = 0
    for _ in range(steps):
        _same_memory(um, mu, mm, m_m, arena, exits, flags, v)
        if v in exits or um.game.tail[mu.vertex]:
            break
        if _flag(um.game.stopped, mu.vertex) or (um.game.done[mu.vertex] and not um.game.infinite):
            # the task is done: both strategies are silent from here on
            assert su.choose(mu) is None and sm.choose(m_m) is None
            break
        succ = list(arena.successors(v))
        if arena.owner[v] == SYS:
            w, wu = sm.choose(m_m), su.choose(mu)
            if mm.concept != "naive":  # naive may block on a dominated move of its own choice
                assert (w is None) == (wu is None), (arena.names[v], w, wu)
            if w is None or rng.random() < 0.2:
                w = rng.choice(succ)  # still a history: the winning status must agree
            else:
                assert w in succ, (arena.names[v], arena.names[w], "illegal move")
                chosen += 1
        else:
            w = rng.choice(succ)
        mu, m_m, v = su.advance(mu, w), sm.advance(m_m, w), w
    return chosen


def _compare(arena, task, dbas, concept, exits, read, prune, hists, rng, plays=2):
    um = _solve(arena, task, dbas, concept, exits, read, prune, False, initial=hists)
    mm = _solve(arena, task, dbas, concept, exits, read, prune, True, initial=hists)
    assert um.realizable == mm.realizable, (concept, prune, um.reason, mm.reason)
    if um.realizable:
        assert um.reason == mm.reason == ""
    else:
        assert um.reason and mm.reason
    assert not um.game.merged
    assert mm.game.num_vertices <= um.game.num_vertices
    if not mm.game.merged:
        assert mm.game.num_vertices == um.game.num_vertices
    assert bool(um.game.stopped) == bool(mm.game.stopped)
    flags = _read_flags(arena, read)
    _check_moves(mm, arena, exits)
    _pair_products(um, mm, arena, exits, flags, concept)
    assert len(um.initial) == len(mm.initial)
    for h in hists:
        _same_memory(um, um.strategy.start(list(h)), mm, mm.strategy.start(list(h)), arena, exits,
                     flags, h[-1])
    chosen = 0
    for h in sorted(hists):
        for _ in range(plays):
            chosen += _play(um, mm, arena, exits, flags, rng, h)
    return um, mm, chosen


SETTINGS = settings(max_examples=300, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


# --------------------------------------------------------------------------- deterministic


def _arena(spec, read_labels):
    """``spec``: name -> (owner, successor names); labels from ``read_labels``."""
    names = list(spec)
    idx = {nm: i for i, nm in enumerate(names)}
    off, tgt = [0], []
    for nm in names:
        tgt.extend(idx[x] for x in spec[nm][1])
        off.append(len(tgt))
    return Arena.from_csr([spec[nm][0] for nm in names], off, tgt, names,
                          [frozenset(read_labels.get(nm, ())) for nm in names])


def test_two_doors_into_one_room_merge_and_moves_enter_the_right_vertex():
    """``a1`` and ``a2`` (system) each lead to their own environment vertex ``e1`` /
    ``e2``; these differ only in the unread atom ``n`` and have the same successors, so
    they are one product vertex.  From ``a2`` the strategy must answer ``e2``, the vertex
    it can actually enter, not the representative."""
    arena = _arena({"s0": (SYS, ["a1", "a2"]), "a1": (SYS, ["e1"]), "a2": (SYS, ["e2"]),
                    "e1": (ENV, ["s0", "g"]), "e2": (ENV, ["s0", "g"]), "g": (SYS, ["g"])},
                   {"e1": {"n"}, "g": {"g"}})
    task = AU.dfa_eventually("g")
    for concept in CONCEPTS:
        um = solve_assume_admissible(arena, task, None, concept=concept, initial="s0", read="all")
        mm = solve_assume_admissible(arena, task, None, concept=concept, initial="s0", read="all", merge=True)
        gm = mm.game
        assert gm.merged and not um.game.merged
        # by hand: s0, a1, a2, {e1, e2}, g unmerged has e1 and e2 apart
        assert um.game.num_vertices == 6 and gm.num_vertices == 5, concept
        i = arena.index
        pe = gm.moves[mm.strategy.start(["s0", "a1"]).vertex][i("e1")]
        pa2 = mm.strategy.start(["s0", "a2"]).vertex
        assert gm.moves[pa2] == {i("e2"): pe}
        assert gm.entered(pa2, pe) == i("e2")
        assert gm.base[pe] in (i("e1"), i("e2"))
        assert set(gm.moves[pe]) == {i("s0"), i("g")}
        # the environment can keep the robot away from g: only the cooperative concept wins
        assert um.realizable == mm.realizable == (concept == "cooperative"), concept
        if concept == "cooperative":
            for a in ("a1", "a2"):
                m = mm.strategy.start(["s0", a])
                assert mm.strategy.choose(m) == i("e" + a[1]), (concept, a)
        _check_moves(mm, arena, frozenset())
        _pair_products(um, mm, arena, frozenset(), [True] * 6, concept)


def test_siblings_with_the_same_successors_keep_the_help_state():
    """At ``s`` the system picks ``o`` or ``c`` (environment vertices with the same
    successors, letters the automata read alike: ``n`` is read by no automaton).  In the
    game as it is, ``s`` is a help state of the environment (two successors of
    environment value 0), so the environment looping ``s -> o -> s`` forever is admissible
    and keeps the robot from ``p``, the only way to the goal: not AA-realizable.  A product
    that made ``o`` and ``c`` one vertex would lose that help state (and AA would wrongly
    become realizable).  Worked out by hand:

    * ``Val_1`` (F g): ``p`` 1 (it moves to ``G``), ``s``, ``o``, ``c``, ``E`` 0;
    * ``Val_2`` (G F e): 0 at ``s``, ``o``, ``c``, ``p``, ``E`` (the system can avoid ``E``),
      -1 at ``G``; help states of the environment: ``s`` and ``p``;
    * verdicts: aa no (the loop), winning no (the loop), naive yes (the loop violates
      G F e; ``E`` is only reached through ``p``), cooperative yes.
    """
    arena = _arena({"s": (SYS, ["o", "c"]), "o": (ENV, ["s", "p"]), "c": (ENV, ["s", "p"]),
                    "p": (SYS, ["s", "E", "G"]), "E": (ENV, ["s"]), "G": (SYS, ["G"])},
                   {"o": {"n"}, "E": {"e"}, "G": {"g"}})
    task = AU.dfa_eventually("g")
    dbas = [AU.dba_gf("e")]
    expected = {"aa": False, "winning": False, "naive": True, "cooperative": True}
    flags = [True] * arena.num_vertices
    for concept in CONCEPTS:
        for prune in (False, True):
            um = solve_assume_admissible(arena, task, dbas, concept=concept, initial="s", read="all",
                       prune_done=prune)
            mm = solve_assume_admissible(arena, task, dbas, concept=concept, initial="s", read="all",
                       prune_done=prune, merge=True)
            assert um.realizable == expected[concept], (concept, prune, "unmerged")
            assert mm.realizable == expected[concept], (concept, prune, "merged")
            _check_moves(mm, arena, frozenset())
            _pair_products(um, mm, arena, frozenset(), flags, concept)
            s = mm.strategy.start(["s"]).vertex
            assert s in mm.env_adm.help, (concept, prune, "s lost its help state")
            if concept in ("naive", "cooperative"):
                rep = _check(concept, arena, task, dbas,
                             dataclasses.replace(mm, strategy=dataclasses.replace(
                                 mm.strategy, blocking=False)), frozenset())
                assert rep.ok, (concept, rep.reason)


def test_unread_exit_keeps_its_tail():
    """``v0`` (environment) ends the play at exit ``x`` (system, so not read with
    ``read="env"``) or moves on to ``v2 -> v3``, where ``g`` and ``e`` hold forever.

    By the exit convention the assumption counts as met at the exit, so an admissible
    environment may end the play there before ``F g`` holds: AA is *not* realizable (as
    without merge, and as with ``read="all"``).  With merge the exit loses its tail, ``G F e``
    fails there, ending the play becomes dominated for the environment, and AA wrongly
    becomes realizable.  For an infinite-word task the play that ends at ``x`` with
    ``G (a -> F b)``'s DBA accepting satisfies the task; with merge it does not."""
    arena = _arena({"v0": (ENV, ["x", "v2"]), "x": (SYS, ["x"]), "v2": (SYS, ["v3"]),
                    "v3": (ENV, ["v3"])}, {"v3": {"g", "e"}})
    verdicts = {}
    for read in ("env", "all"):
        for merge in (False, True):
            sol = solve_assume_admissible(arena, AU.dfa_eventually("g"), [AU.dba_gf("e")], concept="aa",
                        initial="v0", exits=["x"], read=read, merge=merge)
            verdicts[read, merge] = (sol.realizable, sum(sol.game.tail))
    # an exit has a tail, and the AA verdict is not realizable, whatever merge and read
    assert all(v == (False, 1) for v in verdicts.values()), verdicts
    short = _arena({"v0": (ENV, ["x"]), "x": (SYS, ["x"])}, {})
    got = [solve_assume_admissible(short, AU.dba_response("a", "b"), None, concept="winning", initial="v0",
                 exits=["x"], read="env", merge=merge).realizable for merge in (False, True)]
    assert got == [True, True], got


# --------------------------------------------------------------------------- random


@pytest.mark.slow
@SETTINGS
@given(games, any_tasks, any_assumptions, st.sampled_from(["all", "env"]), st.booleans(),
       st.data())
def test_merged_solve_agrees_with_the_unmerged_solve(game, task, dbas, read, prune, data):
    arena, exits = game
    exits = _read_exits(arena, exits, read)
    hists = data.draw(histories(arena, exits))
    rng = random.Random(data.draw(st.integers(0, 2**16)))
    for concept in CONCEPTS:
        um, mm, _ = _compare(arena, task, dbas, concept, exits, read, prune, hists, rng, plays=1)
        smaller = mm.game.num_vertices < um.game.num_vertices
        event(f"{concept}: {'merged smaller' if smaller else 'same size'}, "
              f"{'realizable' if um.realizable else 'unrealizable'}")


def _check(concept, arena, task, dbas, sol, exits):
    if concept == "aa":
        return CK.check_aa(arena, task, dbas, sol.strategy, [0], exits)
    if concept == "winning":
        return CK.check_implication(arena, task, dbas, sol.strategy, [0], exits,
                                    use_assumption=False)
    if concept == "naive":
        return CK.check_implication(arena, task, dbas, sol.strategy, [0], exits)
    return CK.check_cooperative(arena, task, dbas, sol.strategy, [0], exits)


@settings(max_examples=150, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(st.one_of(world_games(), world_games(), door_games(), twin_games()), any_tasks,
       st.one_of(assumptions(), st.sampled_from(LIVE_ASSUMPTIONS)), st.booleans())
def test_merged_strategies_pass_the_independent_checker(game, task, dbas, prune):
    arena, exits = game
    for concept in CONCEPTS:
        sol = _solve(arena, task, dbas, concept, exits, "all", prune, True, blocking=False)
        event(f"{concept}: {'merged' if sol.game.merged else 'not merged'}")
        if not sol.realizable:
            continue
        rep = _check(concept, arena, task, dbas, sol, exits)
        assert rep.ok, (concept, rep.reason)


def test_fixed_seed_loop_merges_world_and_twin_games():
    """Merging is common on world-shaped games (so the tests above exercise it), it only
    ever shrinks the product, and the merged solutions agree and pass the checker; door
    games with copied vertices (twins, often siblings) agree too."""
    rng = random.Random(20261215)
    counts = Counter()
    for k in range(200):
        twins = k % 4 == 3
        if twins:
            arena, exits = _with_twins(*door_game(rng.randint), rng.randint)
        else:
            arena, exits = _random_world_game(rng)
        dbas = rng.choice(LIVE_ASSUMPTIONS + MORE_ASSUMPTIONS)
        task = rng.choice([AU.dfa_eventually("g"), AU.dfa_sequence("a", "b"),
                           AU.dfa_eventually("b")])
        read = rng.choice(["all", "env"])
        exits = _read_exits(arena, exits, read, in_hypothesis=False)
        prune = rng.random() < 0.5
        kind = "twin" if twins else "world"
        for concept in (("aa",) if k % 3 else CONCEPTS):
            um, mm, chosen = _compare(arena, task, dbas, concept, exits, read, prune, {(0,)}, rng,
                                      plays=4)
            smaller = mm.game.num_vertices < um.game.num_vertices
            assert mm.game.merged or not smaller
            if concept == "aa":
                counts[kind] += 1
                counts[f"{kind} merged smaller"] += smaller
                counts[f"{kind} not merged"] += not mm.game.merged
                counts[f"{kind} realizable merged"] += smaller and um.realizable
                counts[f"{kind} unrealizable merged"] += smaller and not um.realizable
                counts["strategy moves checked"] += chosen
            if mm.realizable and read == "all":
                raw = _solve(arena, task, dbas, concept, exits, read, prune, True, blocking=False)
                rep = _check(concept, arena, task, dbas, raw, exits)
                assert rep.ok, (k, concept, rep.reason)
                counts["checked"] += 1
                counts["checked merged"] += raw.game.merged
    assert counts["world merged smaller"] >= 0.6 * counts["world"], counts
    assert counts["world realizable merged"] >= 15, counts
    assert counts["world unrealizable merged"] >= 15, counts
    assert counts["twin merged smaller"] >= 5, counts  # (twin siblings: see the help-state test)
    assert counts["strategy moves checked"] >= 150, counts
    assert counts["checked merged"] >= 40, counts


# --------------------------------------------------------------------------- end to end


def _e2e_specs():
    from hrspec.world import load_reference_spec
    from hrspec.world.generate import BuildingParams, building_spec

    return [("reference", load_reference_spec()),
            ("building", building_spec(BuildingParams(2, 4, 3, 1, 0, "reach", "adjacent")))]


@pytest.mark.slow
def test_missions_have_the_same_verdicts_with_and_without_merging(monkeypatch):
    import hrspec.world.problem as wp
    from hrspec.controller.run import run_mission

    real = wp.solve_assume_admissible
    seen = Counter()

    def spy(*args, **kwargs):
        sol = real(*args, **kwargs)
        seen["solves"] += 1
        seen["merge asked"] += bool(kwargs.get("merge"))
        if sol.game.merged:
            seen["merged"] += 1
            plain = real(*args, **{**kwargs, "merge": False})
            seen["smaller"] += sol.game.num_vertices < plain.game.num_vertices
            assert plain.realizable == sol.realizable
            # every exit keeps its tail (the world's exits are read environment vertices)
            assert sum(sol.game.tail) == sum(plain.game.tail)
        return sol

    def no_merge(*args, **kwargs):
        kwargs["merge"] = False
        sol = real(*args, **kwargs)
        assert not sol.game.merged
        return sol

    differ = []
    for name, spec in _e2e_specs():
        for env in ("random", "admissible"):
            for seed in range(3):
                monkeypatch.setattr(wp, "solve_assume_admissible", spy)
                a = run_mission(spec, env=env, seed=seed)
                monkeypatch.setattr(wp, "solve_assume_admissible", no_merge)
                b = run_mission(spec, env=env, seed=seed)
                monkeypatch.setattr(wp, "solve_assume_admissible", real)
                assert a.verdict_line == b.verdict_line, (name, env, seed, a.verdict_line, b.verdict_line)
                assert a.verdict_line == "verdict: DONE", (name, env, seed, a.verdict_line)
                assert a.monitors.ok and b.monitors.ok, (name, env, seed)
                if list(a.controller.play) != list(b.controller.play):
                    differ.append((name, env, seed, len(a.records), len(b.records)))
    assert seen["merge asked"] > 0 and seen["merged"] > 0 and seen["smaller"] > 0, seen
    if differ:  # allowed (equally valid moves), but worth knowing
        warnings.warn(f"merged and unmerged plays differ: {differ}", stacklevel=1)
