"""``solve_assume_admissible(prune_done=True)``: the product stops where a finite-word task is done.

Checked against independent constructions, never against values copied from the solver:

(a) :func:`hrspec.solver.assume_admissible.environment_always_wins` is the condition its docstring states
    (a from-scratch re-implementation: good letters by stepping every DBA state, a naive
    attractor, plain reachability) and it is sound: wherever it holds the environment wins
    its Büchi assumption from every vertex of the full product, by the solver's values and
    by the independent checker's (:mod:`tests.solver.checker`).
(b) For every concept and random games with DFA tasks, the pruned solve and the full one
    agree: realizability, reason, the product's vertices before the task is done (same
    keys, same system values, same winning status for both copy bits), the memories of
    random initial histories; the pruned strategy passes the independent checker and its
    plays against random environments stay winning in the *full* solution.
(c) The door: when the system can lock the door, ``environment_always_wins`` is False and
    AA does not prune; when the environment alone toggles the door, AA prunes and is
    realizable.
(d) Infinite-word (DBA) tasks never prune.
End to end: missions on a generated building and on the reference spec reach DONE with
and without pruning.
"""

from __future__ import annotations

import pytest
import random
from collections import Counter

from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from hrspec.games.arena import Arena
from hrspec.games.product import build_product_game
from hrspec.solver import assume_admissible as aa
from hrspec.solver.assume_admissible import CONCEPTS, Memory, solve_assume_admissible
from tests.solver import automata as AU
from tests.solver import checker as CK
from tests.solver.strategies import F_G, GF_SO, LIVE_ASSUMPTIONS, arenas, assumptions, buchi_tasks, door, door_game, door_games, game_fields, histories, tasks

SETTINGS = settings(max_examples=300, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])



# --------------------------------------------------------------------------- generators






games = st.one_of(arenas(), door_games())
door_heavy = st.one_of(arenas(), door_games(), door_games(), door_games())




# --------------------------------------------------------------------------- references


def _read_mask(arena, read):
    if not isinstance(read, str):
        return [v in read for v in range(arena.num_vertices)]
    if read == "all":
        return [True] * arena.num_vertices
    return [arena.owner[v] == (1 if read == "env" else 0) for v in range(arena.num_vertices)]


def reference_always_wins(arena, dbas, initial, exits, read):
    """The condition of ``environment_always_wins``'s docstring, from scratch."""
    dbas = list(dbas or [])
    if not dbas:
        return True
    rmask = _read_mask(arena, read)

    def good(lab):
        return all(all(d.step(q, lab) in d.accepting for q in range(d.num_states)) for d in dbas)

    attr = set(exits) | {v for v in range(arena.num_vertices) if rmask[v] and good(arena.labels[v])}
    changed = True
    while changed:
        changed = False
        for v in range(arena.num_vertices):
            if v in attr:
                continue
            succ = list(arena.successors(v))
            if (any if arena.owner[v] == 1 else all)(w in attr for w in succ):
                attr.add(v)
                changed = True
    seen = set(initial)
    todo = list(seen)
    while todo:
        v = todo.pop()
        if v in exits:
            continue
        for w in arena.successors(v):
            if w not in seen:
                seen.add(w)
                todo.append(w)
    return seen <= attr


def _key(g, p):
    """A product vertex by its meaning (numbering differs between products)."""
    return (g.base[p], g.task_state[p], tuple(s[p] for s in g.assumption_states), g.counter[p],
            g.tail[p])


def _keymap(g):
    m = {_key(g, p): p for p in range(g.num_vertices)}
    assert len(m) == g.num_vertices, "product vertices are not told apart by their meaning"
    return m


def _done_inside(g, p):
    return g.done[p] and not g.tail[p] and g.base[p] not in g.exits


def _reachable_until_done(g):
    """Full-product vertices reachable from the initial ones without passing a vertex where
    the task is done (outside exits and tails)."""
    seen = set(g.initial.values())
    todo = list(seen)
    while todo:
        p = todo.pop()
        if _done_inside(g, p):
            continue
        for q in g.arena.successors(p):
            if q not in seen:
                seen.add(q)
                todo.append(q)
    return seen


def _first_done_prefix(g, h):
    """The shortest prefix of ``h`` whose full-product memory is done (or ``h``)."""
    p = g.initial[h[0]]
    for i, v in enumerate(h[1:], 1):
        if _done_inside(g, p):
            return h[:i]
        p = g.moves[p][v]
    return h


def _solve(arena, task, dbas, concept, exits, read, prune, initial=0, blocking=True):
    return solve_assume_admissible(arena, task, dbas, concept=concept, initial=initial, exits=exits, read=read,
                 blocking=blocking, prune_done=prune)


# --------------------------------------------------------------------------- (a)


@pytest.mark.slow
@SETTINGS
@given(games, st.one_of(assumptions(), st.sampled_from(LIVE_ASSUMPTIONS)),
       st.one_of(st.sampled_from(["all", "env", "sys"]), st.sets(st.integers(0, 7))),
       st.booleans())
def test_a_environment_always_wins_is_its_documented_condition(game, dbas, read, two_inits):
    arena, exits = game
    if not isinstance(read, str):
        read = {v for v in read if v < arena.num_vertices}
    inits = [0, arena.num_vertices - 1] if two_inits else [0]
    got = aa.environment_always_wins(arena, dbas, initial=inits, exits=exits, read=read)
    assert got == reference_always_wins(arena, dbas, inits, exits, read)


@pytest.mark.slow
@SETTINGS
@given(games, tasks(), st.one_of(assumptions(), st.sampled_from(LIVE_ASSUMPTIONS)),
       st.sampled_from(["all", "env"]))
def test_a_environment_always_wins_is_sound(game, dfa, dbas, read):
    arena, exits = game
    if not aa.environment_always_wins(arena, dbas, initial=[0], exits=exits, read=read):
        event("environment_always_wins False")
        return
    event("environment_always_wins True")
    _check_env_wins_everywhere(arena, dfa, dbas, exits, read)


def _check_env_wins_everywhere(arena, dfa, dbas, exits, read):
    full = build_product_game(arena, dfa, dbas, initial=[0], exits=exits, read=read)
    assert all(x == 1 for x in aa.environment_admissibility(full).value)
    pruned = build_product_game(arena, dfa, dbas, initial=[0], exits=exits, read=read,
                                   stop_when_done=True)
    assert all(x == 1 for x in aa.environment_admissibility(pruned).value)
    if read == "all":  # the checker reads every vertex's label
        dbl = list(dbas or [])
        cp = CK.build(arena, dfa, dbl, [CK.start_node(arena, dfa, dbl, 0)], exits)
        val = CK.compute_values(cp, bool(dbl))
        bad = [n for n, x in val.v2.items() if x != 1]
        assert not bad, f"the environment does not win its assumption at {bad[0]}"


def test_a_fixed_seed_loop_has_both_verdicts_and_is_sound():
    rng = random.Random(20261214)
    counts = Counter()
    for _ in range(300):
        arena, exits = door_game(rng.randint)
        dbas = rng.choice(LIVE_ASSUMPTIONS)
        read = rng.choice(["all", "env"])
        ok = aa.environment_always_wins(arena, dbas, initial=[0], exits=exits, read=read)
        assert ok == reference_always_wins(arena, dbas, [0], exits, read)
        counts[ok] += 1
        if ok:
            _check_env_wins_everywhere(arena, rng.choice([AU.dfa_eventually("g"),
                                                          AU.dfa_sequence("a", "b")]),
                                       dbas, exits, read)
    assert counts[True] >= 40 and counts[False] >= 40, counts


def test_a_trivial_assumptions():
    arena = Arena.from_csr([0, 1], [0, 1, 2], [1, 0], ["s", "e"], [frozenset(), frozenset()])
    assert aa.environment_always_wins(arena, None, initial=[0])
    assert aa.environment_always_wins(arena, [], initial=[0])
    # true as a DBA: every letter is accepting from every state
    assert aa.environment_always_wins(arena, [AU.dba_true()], initial=[0])
    # G F e with no e anywhere: the environment cannot meet it
    assert not aa.environment_always_wins(arena, [AU.dba_gf("e")], initial=[0])
    # ... unless every play ends at an exit first
    assert aa.environment_always_wins(arena, [AU.dba_gf("e")], initial=[0], exits=[1])


# --------------------------------------------------------------------------- (b)


def _compare(arena, task, dbas, concept, exits, read, hists):
    full = _solve(arena, task, dbas, concept, exits, read, False, initial=hists)
    pruned = _solve(arena, task, dbas, concept, exits, read, True, initial=hists)
    assert pruned.realizable == full.realizable
    assert pruned.reason == full.reason
    gf, gp = full.game, pruned.game
    assert not gf.stopped
    expect_stop = concept != "aa" or reference_always_wins(arena, dbas, [h[0] for h in hists],
                                                           exits, read)
    if not expect_stop:
        assert not gp.stopped and game_fields(gp) == game_fields(gf)
    # The pruned product is the full one up to where the task is done.
    kf = _keymap(gf)
    kp = _keymap(gp)
    # (every counter copy of a degeneralised product vertex is a vertex: compare without it)
    kept = _reachable_until_done(gf) if expect_stop else range(gf.num_vertices)
    assert {k[:3] + k[4:] for k in kp} == {_key(gf, p)[:3] + _key(gf, p)[4:] for p in kept}
    copies = (0, 1) if concept == "aa" else (0,)
    for key, p in kp.items():
        q = kf[key]
        stopped = bool(gp.stopped) and bool(gp.stopped[p])
        assert stopped == (expect_stop and _done_inside(gf, q)), key
        assert gp.done[p] == gf.done[q] and gp.arena.owner[p] == gf.arena.owner[q], key
        assert pruned.sys_adm.value[p] == full.sys_adm.value[q], (key, "system value")
        for c in copies:
            assert (Memory(p, c) in pruned.env_region) == (Memory(q, c) in full.env_region), (key, c)
        if stopped:
            assert set(gp.arena.successors(p)) <= {kp[k] for k in kp if k[:3] == key[:3]}
            assert gp.moves[p] == {}
            assert pruned.strategy.choose(Memory(p, 0)) is None
    # Memories of the initial histories (up to the task being done).
    for h in hists:
        mp = pruned.strategy.start(list(h))
        mf = full.strategy.start(list(h))
        assert (mp in pruned.env_region) == (mf in full.env_region), h
        pre = _first_done_prefix(gf, h)
        mp0, mf0 = pruned.strategy.start(list(pre)), full.strategy.start(list(pre))
        assert _key(gp, mp0.vertex) == _key(gf, mf0.vertex) and mp0.copy == mf0.copy, h
        if len(pre) < len(h) and gp.stopped:
            assert mp == mp0  # the memory stays where the task got done
    return full, pruned


def _random_play(arena, exits, full, pruned, rng, start=0, steps=30):
    """The pruned strategy against a random environment from ``start``: before the task is
    done every memory stays winning, in the pruned and in the full solution, and (AA,
    winning) the system never lowers its value in the full product (no dominated move)."""
    sp, sf = pruned.strategy, full.strategy
    gp, gf = pruned.game, full.game
    v = start
    mp, mf = sp.start([v]), sf.start([v])
    if mp in pruned.env_region:
        return 0
    for k in range(steps):
        if gp.done[mp.vertex] or v in exits:
            break
        assert mp not in pruned.env_region and mf not in full.env_region, (k, v)
        if arena.owner[v] == 0:
            w = sp.choose(mp)
            if w is None:  # only def:SolAA's blocking: the move would leave the prefix closure
                raw = sp.table.get((mp.vertex, mp.copy))
                assert raw is not None, (k, v, "no move in the winning region")
                assert pruned.sys_adm.value[gp.moves[mp.vertex][raw]] < 0, (k, v)
                assert full.sys_adm.value[gf.moves[mf.vertex][raw]] < 0, (k, v)
                return 1
            assert w in arena.successors(v), (k, v, w)
            if full.concept != "naive":  # naive may falsify the assumption (dominated moves)
                assert full.sys_adm.value[gf.moves[mf.vertex][w]] >= full.sys_adm.value[mf.vertex]
        else:
            w = rng.choice(list(arena.successors(v)))
        v, mp, mf = w, sp.advance(mp, w), sf.advance(mf, w)
    if gp.done[mp.vertex] and not gp.tail[mp.vertex] and v not in exits:
        assert gf.done[mf.vertex] and mf not in full.env_region
        assert sp.won(mp)
        if gp.stopped:  # the memory stays put and the strategy has no move any more
            assert gp.stopped[mp.vertex]
            assert sp.choose(mp) is None
            for w in arena.successors(v):
                assert sp.advance(mp, w) == mp
    return 1


@pytest.mark.slow
@SETTINGS
@given(door_heavy, tasks(), st.one_of(assumptions(), st.sampled_from(LIVE_ASSUMPTIONS),
                                      st.sampled_from(LIVE_ASSUMPTIONS)),
       st.sampled_from(["all", "env"]), st.data())
def test_b_pruned_solve_agrees_with_the_full_solve(game, dfa, dbas, read, data):
    arena, exits = game
    hists = data.draw(histories(arena, exits))
    rng = random.Random(data.draw(st.integers(0, 2**16)))
    for concept in CONCEPTS:
        full, pruned = _compare(arena, dfa, dbas, concept, exits, read, hists)
        event(f"{concept}: {'pruned' if any(pruned.game.stopped) else 'not pruned'}, "
              f"{'realizable' if full.realizable else 'unrealizable'}")
        if any(pruned.game.stopped) and concept != "cooperative":
            _random_play(arena, exits, full, pruned, rng, start=min(h[0] for h in hists))


@pytest.mark.slow
@SETTINGS
@given(door_heavy, tasks(), st.one_of(assumptions(), st.sampled_from(LIVE_ASSUMPTIONS)))
def test_b_pruned_strategies_pass_the_independent_checker(game, dfa, dbas):
    arena, exits = game
    for concept in CONCEPTS:
        sol = _solve(arena, dfa, dbas, concept, exits, "all", True, blocking=False)
        if not sol.realizable:
            continue
        if concept == "aa":
            rep = CK.check_aa(arena, dfa, dbas, sol.strategy, [0], exits)
        elif concept == "winning":
            rep = CK.check_implication(arena, dfa, dbas, sol.strategy, [0], exits,
                                       use_assumption=False)
        elif concept == "naive":
            rep = CK.check_implication(arena, dfa, dbas, sol.strategy, [0], exits)
        else:
            rep = CK.check_cooperative(arena, dfa, dbas, sol.strategy, [0], exits)
        assert rep.ok, (concept, rep.reason)


def test_b_fixed_seed_loop_prunes_aa_often():
    """Pruned AA solves (environment_always_wins) are common enough to be tested above, and
    they agree with the full solve."""
    rng = random.Random(5)
    counts = Counter()
    for _ in range(150):
        arena, exits = door_game(rng.randint)
        dbas = rng.choice(LIVE_ASSUMPTIONS)
        dfa = rng.choice([AU.dfa_eventually("g"), AU.dfa_sequence("a", "b")])
        full, pruned = _compare(arena, dfa, dbas, "aa", exits, "all", {(0,)})
        pruned_any = bool(pruned.game.stopped) and any(pruned.game.stopped)
        counts["pruned"] += pruned_any
        counts["pruned realizable"] += pruned_any and pruned.realizable
        counts["pruned unrealizable"] += pruned_any and not pruned.realizable
        if pruned_any:
            assert pruned.game.num_vertices < full.game.num_vertices
            played = _random_play(arena, exits, full, pruned, rng)
            counts["played"] += played
        if pruned.realizable:
            raw = _solve(arena, dfa, dbas, "aa", exits, "all", True, blocking=False)
            rep = CK.check_aa(arena, dfa, dbas, raw.strategy, [0], exits)
            assert rep.ok, rep.reason
    assert counts["pruned realizable"] >= 10 and counts["pruned unrealizable"] >= 5, counts


# --------------------------------------------------------------------------- (c)


def _door(lock: bool):
    """``r`` (system, in front of the door) waits at ``w`` (environment), which opens the
    door (``o``, labelled ``open``) or keeps it closed (``c``); from ``o`` the robot passes to
    ``g`` (goal), or goes back.  Past the door the environment still toggles ``open``
    (``g`` <-> ``go``).  With ``lock`` the robot may also lock itself in (``lk``)."""
    names = ["r", "w", "o", "c", "g", "go"] + (["lk"] if lock else [])
    owner = [0, 1, 0, 0, 1, 1] + ([0] if lock else [])
    labels = [frozenset(), frozenset(), frozenset({"open"}), frozenset(), frozenset({"goal"}),
              frozenset({"goal", "open"})] + ([frozenset()] if lock else [])
    succ = {"r": ["w"] + (["lk"] if lock else []), "w": ["o", "c"], "o": ["r", "g"], "c": ["r"],
            "g": ["g", "go"], "go": ["g"], "lk": ["lk"]}
    idx = {nm: i for i, nm in enumerate(names)}
    off, tgt = [0], []
    for nm in names:
        tgt.extend(sorted(idx[x] for x in succ[nm]))
        off.append(len(tgt))
    return Arena.from_csr(owner, off, tgt, names, labels)


F_GOAL = AU.dfa_eventually("goal")
GF_OPEN = [AU.dba_gf("open")]


def test_c_door_prunes_and_is_realizable():
    arena = _door(lock=False)
    assert aa.environment_always_wins(arena, GF_OPEN, initial=[0], read="all")
    pruned = _solve(arena, F_GOAL, GF_OPEN, "aa", (), "all", True)
    full = _solve(arena, F_GOAL, GF_OPEN, "aa", (), "all", False)
    assert pruned.realizable and full.realizable and pruned.reason == ""
    g = pruned.game
    stopped = [p for p in range(g.num_vertices) if g.stopped[p]]
    assert stopped and {arena.names[g.base[p]] for p in stopped} == {"g"}
    assert g.num_vertices < full.game.num_vertices
    # the robot waits and passes once the door is open
    moves = {(arena.names[g.base[m.vertex]], arena.names[w]) for m, w in
             pruned.strategy.decisions(pruned.initial)}
    assert moves == {("r", "w"), ("c", "r"), ("o", "g")}
    # plain winning fails (the door may stay closed), with and without pruning
    for prune in (False, True):
        assert not _solve(arena, F_GOAL, GF_OPEN, "winning", (), "all", prune).realizable
    # a play: r w o g, then the strategy has nothing more to say
    mem = pruned.strategy.start(["r", "w", "o", "g"])
    assert pruned.strategy.won(mem) and pruned.strategy.choose(mem) is None
    assert pruned.strategy.start(["r", "w", "o", "g", "go", "g", "go"]) == mem
    rep = CK.check_aa(arena, F_GOAL, GF_OPEN, pruned.strategy, [0])
    assert rep.ok, rep.reason


def test_c_lock_blocks_the_environment_and_aa_does_not_prune():
    arena = _door(lock=True)
    assert not aa.environment_always_wins(arena, GF_OPEN, initial=[0], read="all")
    # the environment's value is not 1 everywhere: the lock falsifies G F open
    full = build_product_game(arena, F_GOAL, GF_OPEN, initial=[0], read="all")
    assert min(aa.environment_admissibility(full).value) < 1
    pruned = _solve(arena, F_GOAL, GF_OPEN, "aa", (), "all", True)
    assert pruned.game.stopped == b""
    assert pruned.realizable  # AA never locks: the lock is dominated
    moves = {(arena.names[pruned.game.base[m.vertex]], arena.names[w]) for m, w in
             pruned.strategy.decisions(pruned.initial)}
    assert moves == {("r", "w"), ("c", "r"), ("o", "g")}
    # other concepts still prune
    for concept in ("winning", "cooperative", "naive"):
        assert any(_solve(arena, F_GOAL, GF_OPEN, concept, (), "all", True).game.stopped)


def test_c_fixture_door_does_not_prune_for_aa():
    
    g = door()
    assert not aa.environment_always_wins(g.arena, GF_SO, initial=list(g.initial), read="all")
    sol = solve_assume_admissible(g.arena, F_G, GF_SO, concept="aa", initial=g.initial, read="all", prune_done=True)
    assert sol.realizable and sol.game.stopped == b""


# --------------------------------------------------------------------------- (d)


@pytest.mark.slow
@SETTINGS
@given(arenas(), buchi_tasks(), st.one_of(assumptions(), st.sampled_from(LIVE_ASSUMPTIONS)),
       st.sampled_from(["all", "env"]))
def test_d_infinite_word_tasks_never_prune(game, task, dbas, read):
    arena, exits = game
    g = build_product_game(arena, task, dbas, initial=[0], exits=exits, read=read,
                              stop_when_done=True)
    assert g.stopped == b""
    assert game_fields(g) == game_fields(build_product_game(arena, task, dbas, initial=[0],
                                                                 exits=exits, read=read))
    for concept in CONCEPTS:
        full = _solve(arena, task, dbas, concept, exits, read, False)
        pruned = _solve(arena, task, dbas, concept, exits, read, True)
        assert pruned.game.stopped == b""
        assert game_fields(pruned.game) == game_fields(full.game)
        assert pruned.realizable == full.realizable and pruned.reason == full.reason
        assert pruned.env_region == full.env_region


# --------------------------------------------------------------------------- end to end


def _e2e_specs():
    from hrspec.world import load_reference_spec
    from hrspec.world.generate import BuildingParams, building_spec

    return [("building", building_spec(BuildingParams(2, 2, 3, 1, 0, "reach", "adjacent"))),
            ("reference", load_reference_spec())]


def test_missions_reach_done_with_and_without_pruning(monkeypatch):
    import hrspec.world.problem as wp
    from hrspec.controller.run import run_mission

    real = wp.solve_assume_admissible
    seen = {"prune": 0, "stopped": 0}

    def spy(*args, **kwargs):
        seen["prune"] += bool(kwargs.get("prune_done"))
        sol = real(*args, **kwargs)
        seen["stopped"] += bool(sol.game.stopped) and any(sol.game.stopped)
        return sol

    def no_prune(*args, **kwargs):
        kwargs["prune_done"] = False
        return real(*args, **kwargs)

    differ = []
    for name, spec in _e2e_specs():
        for seed in range(3):
            monkeypatch.setattr(wp, "solve_assume_admissible", spy)
            a = run_mission(spec, env="random", seed=seed)
            monkeypatch.setattr(wp, "solve_assume_admissible", no_prune)
            b = run_mission(spec, env="random", seed=seed)
            monkeypatch.setattr(wp, "solve_assume_admissible", real)
            assert a.verdict_line == "verdict: DONE" and b.verdict_line == "verdict: DONE", (name, seed)
            assert a.monitors.ok and b.monitors.ok, (name, seed, a.monitors.line(), b.monitors.line())
            if a.steps != b.steps or list(a.controller.play) != list(b.controller.play):
                differ.append((name, seed, a.steps, b.steps))
    assert seen["prune"] > 0 and seen["stopped"] > 0, seen  # the world's solves do prune
    if differ:  # allowed (equally valid moves), but worth knowing
        import warnings
        warnings.warn(f"pruned and full plays differ: {differ}", stacklevel=1)
